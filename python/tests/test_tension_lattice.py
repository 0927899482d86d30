"""The tensile instability on a periodic lattice (examples/tension-lattice).

The exact answer: an elastic body under a stress far below its moduli (here 1e-3 of K)
is stable, so a small displacement mode neither grows in tension nor in compression.
What the tests assert against it, with the growth rate of the mode's amplitude per
acoustic time dx/c_L (lammps_dsph.verify.tension_lattice.growth_rate):
- the default, like SPH, grows in tension (the tensile instability: Swegle et al. 1995)
  and not in compression: the lattice shows the instability with no free surface;
- Monaghan's artificial stress with Gray et al.'s epsilon = 0.3 removes the growth
  (Monaghan 2000), of the column mode and of the diagonal one;
- epsilon = 1 (the value that keeps examples/rubber-rings whole with hourglass 0.5)
  makes the lattice unstable, on the diagonal mode too, where the default is neutral;
- the hourglass term slows the column mode to a tenth;
- the rate is a property of the spatial scheme: the same at half the time step.

Measured with this commit (python -m lammps_dsph tension-lattice, nx = 40, strain
1e-3): default (1, 0) +0.037, (0.5, 0.5) +0.000; compression (1, 0) -0.000; epsilon 0.3
(1, 0) -0.000, (0.5, 0.5) +0.000; epsilon 1.0 (1, 0) +0.099, (0.5, 0.5) +0.075;
hourglass 0.5 (1, 0) +0.002; the default's (1, 0) at CFL 0.3 / 0.15 / 0.075: 0.0367 each.
"""

from __future__ import annotations

import pytest

from lammps_dsph.verify.common import Variant
from lammps_dsph.verify.tension_lattice import OPTIONS, Mode, run_mode

COLUMNS = Mode(1.0, 0.0)
DIAGONAL = Mode(0.5, 0.5)


def _option(name: str) -> Variant:
    return next(o for o in OPTIONS if o.label == name)


def _growth(option: str, mode: Mode, strain: float = 1e-3, cfl: float = 0.3) -> float:
    run = run_mode(_option(option), mode, strain, cfl=cfl)
    assert run.completed, run.error
    return run.growth


@pytest.mark.slow
@pytest.mark.parametrize("scheme", ["default", "SPH"])
def test_the_lattice_is_unstable_in_tension_only(scheme):
    assert _growth(scheme, COLUMNS) > 0.02
    assert abs(_growth(scheme, COLUMNS, strain=-1e-3)) < 2e-3


@pytest.mark.slow
def test_artificial_stress_of_gray_et_al_stops_the_growth():
    assert abs(_growth("default, artificial stress 0.3", COLUMNS)) < 2e-3
    assert abs(_growth("default, artificial stress 0.3", DIAGONAL)) < 2e-3


@pytest.mark.slow
def test_a_strong_artificial_stress_is_unstable_itself():
    assert _growth("default, artificial stress 1.0", COLUMNS) > 2.0 * _growth("default", COLUMNS)
    assert _growth("default, artificial stress 1.0", DIAGONAL) > 0.05
    assert abs(_growth("default", DIAGONAL)) < 2e-3


@pytest.mark.slow
def test_hourglass_term_slows_the_column_mode():
    assert 0.0 <= _growth("default, hourglass 0.5", COLUMNS) < 0.1 * _growth("default", COLUMNS)


@pytest.mark.slow
def test_growth_rate_does_not_depend_on_the_time_step():
    a = _growth("default", COLUMNS, cfl=0.3)
    b = _growth("default", COLUMNS, cfl=0.15)
    assert abs(b / a - 1.0) < 0.02, (a, b)
