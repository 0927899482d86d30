"""A free spinning elastic disk (examples/spinning-disk): no viscosity, no external
force, so the exact answer conserves the energy and the angular momentum.

Measured with this commit (python -m lammps_dsph spinning-disk --quick, 0.05 turns):
default at R/dx = 20, CFL 0.3: max |dE/E0| 2.8e-8, max |dL/L0| 3.0e-15; CFL 0.15:
6.4e-9 (second order in dt); with momentum_correction no the angular momentum drifts
by 2.2e-7, with the SPH estimates by 4e-2 (non-central pair forces of the
uncorrected gradient).
"""

from __future__ import annotations

from lammps_dsph.spinning_disk import VARIANTS, run_disk


def test_default_conserves_energy_and_angular_momentum():
    """The corrected forces with the bounded B: angular momentum to round-off, energy to
    the integrator's second-order error, which falls ~4x when dt halves."""
    a, _ = run_disk(VARIANTS[0], n=10, cfl=0.3, turns=0.05)
    b, _ = run_disk(VARIANTS[0], n=10, cfl=0.15, turns=0.05)
    assert a.completed and b.completed, (a, b)
    assert a.angmom_error_max < 1e-12, a
    assert b.angmom_error_max < 1e-12, b
    assert a.energy_error_max < 1e-6, a
    assert b.energy_error_max < a.energy_error_max / 2.5, (a, b)

