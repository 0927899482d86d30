"""A free spinning elastic disk (examples/spinning-disk): no viscosity, no external
force, so the exact answer conserves the energy and the angular momentum.

Measured with this commit (python -m lammps_dsph spinning-disk --quick, 0.05 turns):
default at R/dx = 20, CFL 0.3 and 0.9: max |dE/E0| 4e-15 (the pair-work energy of fix
sph/solid; 2.8e-8 at CFL 0.3 when the pair work was booked at the predicted
velocity), max |dL/L0| 3.0e-15; with momentum_correction no the angular momentum
drifts by 2.2e-7, with the SPH estimates by 4e-2 (non-central pair forces of the
uncorrected gradient).
"""

from __future__ import annotations

from lammps_dsph.verify.spinning_disk import VARIANTS, run_disk


def test_default_conserves_energy_and_angular_momentum():
    """The corrected forces with the bounded B: angular momentum to round-off; the
    energy to round-off too, at CFL 0.3 and at 0.9 (the internal energy takes the
    exact work of the leapfrog's kicks)."""
    a, _ = run_disk(VARIANTS[0], n=10, cfl=0.3, turns=0.05)
    b, _ = run_disk(VARIANTS[0], n=10, cfl=0.9, turns=0.05)
    assert a.completed and b.completed, (a, b)
    assert a.angmom_error_max < 1e-12, a
    assert b.angmom_error_max < 1e-12, b
    assert a.energy_error_max < 1e-12, a
    assert b.energy_error_max < 1e-12, b
