"""A loaded contact at rest (examples/interface-lattice).

The exact answer: two bodies pressed together under a uniform stress and left alone do
not move.  The deck's state is an exact equilibrium of every scheme (the lattice keeps
its spacing, rho from the linear EOS, m/rho = dx^2), seeded with a random velocity of
1.5e-14 m/s (velocity ... loop geom) or one lattice mode of 1e-10 dx.  What the tests
assert, with the growth rate of the largest speed per acoustic time dx/c_L
(lammps_dsph.verify.interface_lattice.growth_rate):
- the default is stable in compression: the noise (every mode), equal and unequal
  materials, 300 MPa and 1 GPa, 1 and 2 ranks, and at the time step of fix sph/solid/dt
  (cfl 0.3, its default); and no single mode grows faster at the interface than in one
  body (the bulk scheme's checkerboard grows slowly in compression, interface or not);
- the test can fail: the former default (the deviatoric rate from the same side alone,
  interface_strain same) grows the transverse mode at about +0.05 per dx/c_L, and so
  it is caught here.
"""

from __future__ import annotations

import pytest

from lammps_dsph.verify.common import Variant
from lammps_dsph.verify.interface_lattice import LOADS, MODES, NOISE, OPTIONS, run_stack

DEFAULT, FORMER = OPTIONS[0], OPTIONS[1]
ONE_BODY = Variant("default, one body", variables={"bonded": 1})
STEPS = 8000
# the measured noise of a neutral run's rate over 8000 steps is a few 1e-5 per dx/c_L;
# the former default's transverse mode grows at 5e-2
STABLE = 2e-4


def _stable(run) -> None:
    assert run.completed, run.error
    assert run.growth <= STABLE, (run.option, run.load, run.perturbation, run.growth)
    # the largest speed never rises far above its level after the first sample (the noise
    # is 1.5e-14 m/s; a mode of 1e-10 dx oscillates at about 1e-9 m/s)
    v = run.history["vmax"]
    assert max(v) < 10.0 * max(v[1:4]), (run.perturbation, max(v), v[1:4])


# the third load (copper onto aluminium, 300 MPa) is run once, on two ranks, below
@pytest.mark.slow
@pytest.mark.parametrize("load", LOADS[:2], ids=lambda ld: ld.name)
def test_the_default_keeps_a_compressed_contact_at_rest(load):
    _stable(run_stack(DEFAULT, load, NOISE, nsteps=STEPS))


@pytest.mark.slow
@pytest.mark.parametrize("mode", MODES[1:], ids=lambda m: m.name)
def test_no_lattice_mode_of_the_default_grows_at_the_interface(mode):
    """Each mode on the two-type stack grows no faster than on the same lattice as one
    body (the two types bonded): the interface adds no growth.  The one body's own rate
    is the bulk scheme's: the checkerboard (1, 1) grows at +2.5e-4 per dx/c_L in
    compression with viscosity 0.5 (the same with SPH; hourglass 0.5: +0.8e-4), every
    other mode is neutral."""
    two = run_stack(DEFAULT, LOADS[0], mode, nsteps=STEPS)
    one = run_stack(ONE_BODY, LOADS[0], mode, nsteps=STEPS)
    assert two.completed and one.completed, (two.error, one.error)
    assert two.growth <= max(one.growth, 0.0) + 1e-4, (mode.name, two.growth, one.growth)
    assert one.growth <= (3e-4 if mode.name == "(1, 1) u_x" else STABLE), (mode.name, one.growth)


@pytest.mark.slow
@pytest.mark.mpi
def test_the_stack_is_at_rest_on_two_ranks():
    """Unequal materials (copper | aluminium, 300 MPa) at rest, on two ranks."""
    _stable(run_stack(DEFAULT, LOADS[2], NOISE, nsteps=STEPS, nprocs=2))


@pytest.mark.slow
def test_stable_at_the_step_of_fix_sph_solid_dt():
    _stable(run_stack(DEFAULT, LOADS[2], NOISE, nsteps=STEPS, cfl=0.3, adaptive=True))


@pytest.mark.slow
def test_the_one_sided_deviatoric_rate_grows_a_transverse_mode():
    run = run_stack(FORMER, LOADS[0], NOISE, nsteps=3000)
    assert run.growth > 0.02, run.growth
    assert run.vmax_end > 1e3 * 1.5e-14
