"""The stability limit of the time step, against the energy argument of
lammps_dsph.verify.leapfrog_limit (numpy, independent of the C++): the linearised corrected
scheme is M u'' = -K u with K = G^T V C G, and fix sph/solid's kick-drift-kick keeps it
bounded exactly when omega_max dt < 2.  The code must be stable just below that time
step and blow up just above it (examples/time-step-limit), on lattices, disordered
periodic sets and free disordered blocks (with the bounded inverse at their edges and
corners), in 2D and 3D."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from lammps_dsph.verify.leapfrog_limit import lattice_limit, operator_max_frequency
from lammps_dsph.verify.time_step_limit import BULK, C_LONG, CASES, SHEAR, H, criterion_step, measure_case, stable_at


@pytest.mark.slow
def test_lattice_symbol_is_the_largest_frequency_of_the_assembled_operator():
    """Two derivations of omega_max (Fourier symbol, assembled G^T V C G) agree on a
    periodic lattice, whose wave vectors are the multiples of 2 pi / n."""
    for dim, n in ((2, 12), (3, 6)):
        x = np.array(list(itertools.product(range(n), repeat=dim)), dtype=float) + 0.5
        ones = np.ones(len(x))
        omega = operator_max_frequency(x, np.full(dim, float(n)), ones, ones, H, BULK, SHEAR)
        symbol = lattice_limit(dim, H, nk=n // 2 + 1)
        assert omega * H / C_LONG == pytest.approx(symbol.h_gmax, rel=1e-10)


@pytest.mark.slow
@pytest.mark.parametrize("dim, expected", [(1, 1.934), (2, 1.849), (3, 1.806)])
def test_lattice_limit_of_the_sound_speed_criterion(dim, expected):
    """dt = C h / c is stable up to C = 2 / (h max|g|): 1.93, 1.85, 1.81 in 1, 2, 3 D at
    h = 1.2 dx, and h max|g| stays below the neighbour-sum bound h sum_j V_j |W'|."""
    limit = lattice_limit(dim, H)
    assert limit.cfl_limit == pytest.approx(expected, abs=2e-3)
    assert limit.h_gmax < limit.beta_h


@pytest.mark.slow
@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_time_step_limit_is_the_energy_argument(case):
    """Stable at 0.98 x 2/omega_max (K + E_el bounded over 600 steps), unstable at 1.02 x
    (stopped by a guard rail, or grown a thousandfold); and fix sph/solid/dt's criterion
    dt = C h/(c lambda_max(B)) is stable at every allowed C (<= 1) on these sets."""
    limit = measure_case(case, 2.0)
    assert limit.below_completed, limit
    assert 0.0 < limit.below_energy_ratio < 10.0, limit
    if limit.above_completed:
        assert limit.above_energy_ratio > 1e3, limit
    else:
        assert "unstable" in limit.above_error, limit
    assert limit.criterion_cfl_limit > 1.0, limit


@pytest.mark.slow
@pytest.mark.parametrize("kappa", [0.05, 10.0])
def test_time_step_criterion_covers_the_stress_diffusion(kappa):
    """With stress_diffusion the criterion's step (cfl 1) shrinks by the damped-leapfrog
    factor of the diffusion's rate bound, and the code stays stable at twice it (the
    margin without the diffusion is 2.1-2.3x, examples/time-step-limit) while six times
    it blows up: the factor is neither missing nor grossly conservative."""
    case = CASES[3]    # the disordered free block: surfaces, corners, the bounded B
    dt = criterion_step(case, kappa)
    assert dt < criterion_step(case, 0.0)
    assert stable_at(case, kappa, 2.0 * dt)
    assert not stable_at(case, kappa, 6.0 * dt)
