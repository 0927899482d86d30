"""The elastic-plastic piston: the exact answer against independent checks, and one
fast run of examples/piston/in.piston against it."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lammps_dsph.verify.piston import COPPER, Material, acoustic, front_positions, profiles, solve

SOL = solve(COPPER, 20.0)


# ---------------------------------------------------------------- exact answer

def _jumps(a, b, D):
    """Mass flux on both sides and the momentum jump residual, from the definitions."""
    ma = a.rho * (D - a.u)
    mb = b.rho * (D - b.u)
    # d(rho u)/dt + d(rho u^2 - sigma)/dx = 0  =>  D [rho u] = [rho u^2 - sigma]
    mom = D * (b.rho * b.u - a.rho * a.u) - ((b.rho * b.u ** 2 - b.sigma_xx) - (a.rho * a.u ** 2 - a.sigma_xx))
    return ma, mb, mom


def test_rankine_hugoniot_of_both_shocks():
    for a, b, w in ((SOL.ahead, SOL.hel, SOL.elastic_shock), (SOL.hel, SOL.plastic, SOL.plastic_shock)):
        ma, mb, mom = _jumps(a, b, w.D)
        assert ma == pytest.approx(mb, rel=1e-12)
        assert abs(mom) < 1e-12 * abs(b.sigma_xx - a.sigma_xx) * 1e3
        assert ma == pytest.approx(w.m, rel=1e-12)
        assert w.W == pytest.approx(w.m / COPPER.rho0, rel=1e-14)


def test_states_lie_on_the_constitutive_curve():
    for s in (SOL.hel, SOL.plastic):
        assert s.p == pytest.approx(COPPER.c0 ** 2 * (s.rho - COPPER.rho0), rel=1e-12)
        assert s.sigma_xx == pytest.approx(-s.p + s.s_xx, rel=1e-14)
        # von Mises of the 1D-strain deviator (S_xx, -S_xx/2, -S_xx/2) is at yield
        dev = np.array([s.s_xx, -0.5 * s.s_xx, -0.5 * s.s_xx])
        assert math.sqrt(1.5 * np.sum(dev ** 2)) == pytest.approx(COPPER.Y, rel=1e-12)
    assert SOL.plastic.u == 20.0


def test_hel_against_an_incremental_hypoelastic_integration():
    """Compress in small steps with the 3D deviatoric tensor update and radial return
    (the fix's algorithm, written out here), and find where it first yields."""
    mat = COPPER
    rho, S = mat.rho0, np.zeros(3)  # diagonal deviator xx, yy, zz
    dlnrho = 1e-7
    while True:
        d_xx = -dlnrho  # strain increment du/dx dt = -dln(rho)
        e = np.array([d_xx, 0.0, 0.0])
        S = S + 2.0 * mat.G * (e - e.sum() / 3.0)
        rho *= math.exp(dlnrho)
        vm = math.sqrt(1.5 * np.sum(S ** 2))
        if vm >= mat.Y:
            break
    assert rho == pytest.approx(SOL.hel.rho, abs=1.5 * dlnrho * mat.rho0)
    sigma = -mat.c0 ** 2 * (rho - mat.rho0) + S[0] * mat.Y / vm
    # within one step of the integration (it stops at the first step past yield)
    assert sigma == pytest.approx(SOL.hel.sigma_xx, abs=1.5 * mat.c0 ** 2 * dlnrho * mat.rho0)
    # and the closed form of the text: ln(rho_e/rho0) = Y / (2 G)
    assert math.log(SOL.hel.rho / mat.rho0) == pytest.approx(mat.Y / (2.0 * mat.G), rel=1e-13)


def test_plastic_state_against_bisection_on_the_hugoniot():
    """Solve (P(rho) - P_e)(1/rho_e - 1/rho) = (u_p - u_e)^2 by bisection, independently."""
    mat, e = COPPER, SOL.hel

    def P(rho: float) -> float:
        return mat.c0 ** 2 * (rho - mat.rho0) + 2.0 * mat.Y / 3.0

    def f(rho: float) -> float:
        return (P(rho) - (-e.sigma_xx)) * (1.0 / e.rho - 1.0 / rho) - (20.0 - e.u) ** 2

    lo, hi = e.rho * (1 + 1e-12), 1.1 * e.rho
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if f(mid) < 0 else (lo, mid)
    assert SOL.plastic.rho == pytest.approx(lo, rel=1e-13)


def test_two_waves_and_lax_conditions():
    el, pl = SOL.elastic_shock, SOL.plastic_shock
    assert pl.W < el.W and pl.D < el.D
    mat = COPPER
    # Lagrangian impedance rho^2 dP/drho: below m ahead of a shock, above behind it
    z_el = lambda rho: rho * math.sqrt(mat.c0 ** 2 + 4.0 * mat.G / (3.0 * rho))  # noqa: E731
    assert z_el(mat.rho0) < el.m < z_el(SOL.hel.rho)
    assert SOL.hel.rho * mat.c0 < pl.m < SOL.plastic.rho * mat.c0


def test_eulerian_and_lagrangian_fronts_are_kinematically_consistent():
    """A point at X moves at u_e from X/W_e on; where the plastic shock meets it,
    x = X + u_e (X/W_p - X/W_e) must be D_p t."""
    t = 1e-6
    lag = front_positions(SOL, t, lagrangian=True)
    eul = front_positions(SOL, t)
    X = lag["plastic"]
    x = X + SOL.hel.u * (X / SOL.plastic_shock.W - X / SOL.elastic_shock.W)
    assert x == pytest.approx(eul["plastic"], rel=1e-12)
    assert eul["elastic"] == pytest.approx(lag["elastic"], rel=1e-15)


def test_profiles_piecewise_constant():
    t = 1e-6
    f = front_positions(SOL, t)
    x = np.array([0.5 * f["piston"], 0.5 * (f["piston"] + f["plastic"]),
                  0.5 * (f["plastic"] + f["elastic"]), 1.01 * f["elastic"]])
    sig, u = profiles(SOL, x, t)
    assert math.isnan(sig[0]) and math.isnan(u[0])
    assert list(sig[1:]) == [SOL.plastic.sigma_xx, SOL.hel.sigma_xx, 0.0]
    assert list(u[1:]) == [20.0, SOL.hel.u, 0.0]


def test_acoustic_limit():
    """Far below the HEL one elastic shock of the linear answer sigma = -rho0 c_L u_p."""
    mat = COPPER
    for u_p in (1e-3, 1e-2):
        s = solve(mat, u_p)
        assert s.hel is None and s.plastic_shock is None
        assert s.plastic.sigma_xx == pytest.approx(-mat.rho0 * mat.c_long * u_p, rel=2e-5)
        assert s.elastic_shock.D == pytest.approx(mat.c_long, rel=2e-5)
    # the two-wave answer tends to the acoustic one as the strains go to zero
    weak = Material(mat.rho0, mat.c0, mat.G, mat.Y * 1e-3)
    s, lin = solve(weak, 0.02), acoustic(weak, 0.02)
    assert s.hel.sigma_xx == pytest.approx(lin.sigma_hel, rel=1e-5)
    assert s.plastic.sigma_xx == pytest.approx(lin.sigma_plastic, rel=1e-5)
    assert s.plastic_shock.D == pytest.approx(mat.c0, rel=1e-5)
    # and at 20 m/s the nonlinear answer departs from the acoustic one by O(strain)
    lin = acoustic(mat, 20.0)
    assert abs(SOL.plastic.sigma_xx / lin.sigma_plastic - 1.0) < 5e-3


def test_overdriven_single_plastic_shock():
    s = solve(COPPER, 3000.0)
    assert s.hel is None and s.elastic_shock is None
    ma, mb, _mom = _jumps(s.ahead, s.plastic, s.plastic_shock.D)
    assert ma == pytest.approx(mb, rel=1e-12)
    assert s.plastic_shock.W > solve(COPPER, 20.0).elastic_shock.W


# ---------------------------------------------------------------- the deck
#
# Runs of in.piston (4 rows, periodic): n = 400 (3200 atoms, 1200 steps, ~4 s) and
# n = 200 (1600 atoms, 600 / 2400 steps at cfl 0.3 / 0.075, ~1 s / ~4 s).  Measured
# with the build of this commit (DSPH, package defaults unless said):
#   plastic plateau -740.98 MPa (exact -738.04, +0.40 %) at n = 200, 400, 800 and any
#     dt.  The cause: the corrected (CSPM/DSPH) strain rate and density rate are exact
#     for a linear velocity field, but the momentum equation uses the plain kernel
#     gradient, which transmits the stress times A_xx = -sum_j V_j x_ij d_x W_ij =
#     0.9908 (cubic spline, h = 1.2 dx, square lattice; computed below), so the
#     plastic wave runs at sqrt(A_xx) c and the plateau is high by 1/sqrt(A_xx) - 1 =
#     +0.46 %.  With momentum_correction yes: -738.03 MPa.
#   HEL at the flattest point between the fronts: -198.89 MPa (+0.10 %) at n = 400.
#   Front widths (25-75 % of the jump) at n = 200: elastic 0.492 / 0.493 mm at cfl
#     0.3 / 0.075, plastic 0.505 / 0.469 mm (+7.7 %, first order in dt); with
#     G = 0.1 GPa, Y = 1 kPa (a fluid) the plastic front is 0.453 / 0.455 mm.


def _a_xx(hfac: float) -> float:
    """-sum_j x_j d_x W(r_j) over a unit square lattice (2D cubic spline, h = hfac)."""
    i = np.arange(-5, 6, dtype=float)
    x, y = (a.ravel() for a in np.meshgrid(i, i))
    r = np.hypot(x, y)
    q = r / hfac
    dwdq = np.where(q < 1, -3 * q + 2.25 * q * q, np.where(q < 2, -0.75 * (2 - q) ** 2, 0.0))
    dwdr = dwdq * 10.0 / (7.0 * math.pi * hfac ** 3)
    m = r > 0
    return float(-np.sum(x[m] ** 2 / r[m] * dwdr[m]))


@pytest.fixture(scope="module")
def piston_runs():
    from lammps_dsph.verify.piston_check import run_piston
    return {"default": run_piston(400, sol=SOL),
            "corrected": run_piston(200, sol=SOL, pairx="momentum_correction yes")}


# the two tests that read the module's runs: slow, on one worker (the runs made once)
@pytest.mark.slow
@pytest.mark.xdist_group("piston")
def test_deck_plateaus(piston_runs):
    m = piston_runs["default"].metrics
    assert m is not None, piston_runs["default"].error
    # the default scheme's whole allowance is its kernel-sum error at h = 1.2 dx
    bias = 1.0 / math.sqrt(_a_xx(1.2)) - 1.0
    assert 0.004 < bias < 0.005
    assert abs(m.plastic_error) < bias + 0.0015
    assert abs(m.u_plastic - 20.0) < 0.01
    # the top of the precursor, between two fronts ~14 dx wide: within 1 %
    assert abs(m.hel_flat_error) < 0.01
    c = piston_runs["corrected"].metrics
    assert c is not None, piston_runs["corrected"].error
    assert abs(c.plastic_error) < 1e-3
    assert abs(c.u_plastic - 20.0) < 0.01


@pytest.mark.slow
@pytest.mark.xdist_group("piston")
def test_deck_precursor_is_present(piston_runs):
    m, p = piston_runs["default"].metrics, piston_runs["default"].profile
    # two separate fronts, each within 2 % of its exact position
    assert abs(m.front_errors()[0]) < 0.02 and abs(m.front_errors()[1]) < 0.02
    assert m.x_elastic - m.x_plastic > 0.5 * (m.exact["x_elastic"] - m.exact["x_plastic"])
    # ahead of the plastic front, columns at the HEL (within 2 %) and at yield
    ahead = (p.x > m.x_plastic) & (p.x < m.x_elastic)
    at_hel = ahead & (np.abs(p.sigma_xx / SOL.hel.sigma_xx - 1.0) < 0.02) & (p.von_mises > 0.99 * COPPER.Y)
    assert np.count_nonzero(at_hel) >= 5
    # and elastic ahead of the precursor's midpoint: no plastic strain there
    assert np.all(p.plastic_strain[p.x > m.x_elastic] < 1e-6)


@pytest.mark.slow
def test_deck_plastic_front_converges_in_dt():
    """Between cfl 0.3 and 0.075 the plastic front of an elastic-plastic material must
    change by less than 3 % (a fluid's changes by 0.4 %).  With the return applied only
    in the corrector it changed by +7.7 % at n = 200 (0.505 / 0.482 / 0.469 mm at cfl
    0.3 / 0.15 / 0.075); with the return in every stress update 0.455 / 0.457 / 0.457 mm.
    The elastic precursor's width then moves by 1.1 % (0.487 / 0.490 / 0.492 mm, first
    order: the kink of the yield transition at its top is integrated to O(dt) once per
    particle); the plateaus and the front positions do not move."""
    from lammps_dsph.verify.piston_check import run_piston
    coarse, fine = run_piston(200, cfl=0.3, sol=SOL), run_piston(200, cfl=0.075, sol=SOL)
    assert coarse.metrics is not None and fine.metrics is not None
    assert abs(coarse.metrics.width_elastic / fine.metrics.width_elastic - 1.0) < 0.02
    assert abs(coarse.metrics.width_plastic / fine.metrics.width_plastic - 1.0) < 0.03
