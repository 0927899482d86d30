"""Exact Riemann solver (lammps_dsph.verify.riemann) against published and independent values.

Published values: Toro (2009), 3rd ed., Tables 4.2-4.3 (tests 1-5, gamma = 1.4), and the
Liu & Liu shock-tube set-up (examples/README.md, Exact answers).
Independent checks: conservation (integral balance against boundary fluxes), mirror
symmetry, rarefaction invariants, and vacuum detection.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from lammps_dsph.verify.riemann import State, sample, star_state, wave_positions

GAMMA = 1.4

SOD = (State(1.0, 0.0, 1.0), State(0.125, 0.0, 0.1))
LIU = (State(1.0, 0.0, 1.0), State(0.25, 0.0, 0.1795))
TORO2 = (State(1.0, -2.0, 0.4), State(1.0, 2.0, 0.4))
TORO3 = (State(1.0, 0.0, 1000.0), State(1.0, 0.0, 0.01))
TORO4 = (State(1.0, 0.0, 0.01), State(1.0, 0.0, 100.0))
TORO5 = (State(5.99924, 19.5975, 460.894), State(5.99242, -6.19633, 46.0950))


def _rel(value: float, digits: int) -> float:
    """Tolerance for a published value rounded to ``digits`` significant figures."""
    return 0.6 * 10.0 ** (math.floor(math.log10(abs(value))) - digits + 1)


def _approx_sig(value: float, digits: int):
    return pytest.approx(value, abs=_rel(value, digits))


# ---------------------------------------------------------------- (a) Sod / Toro test 1

def test_sod_star_state():
    p, u = star_state(*SOD, GAMMA)
    assert p == _approx_sig(0.30313, 5)
    assert u == _approx_sig(0.92745, 5)
    w = wave_positions(*SOD, GAMMA, t=0.25)
    assert w["rho_star_left"] == _approx_sig(0.42632, 5)
    assert w["rho_star_right"] == _approx_sig(0.26557, 5)
    # left rarefaction, right shock
    assert w["left_shock"] is None and w["left_head"] is not None and w["left_tail"] is not None
    assert w["right_shock"] is not None and w["right_head"] is None and w["right_tail"] is None


def test_sod_sampled_plateaus():
    t = 0.2
    w = wave_positions(*SOD, GAMMA, t)
    x = np.array([-0.5, 0.5 * (w["left_tail"] + w["contact"]),
                  0.5 * (w["contact"] + w["right_shock"]), 0.5])
    s = sample(*SOD, GAMMA, x, t)
    np.testing.assert_allclose(s["rho"], [1.0, 0.42632, 0.26557, 0.125], atol=1e-5)
    np.testing.assert_allclose(s["u"], [0.0, 0.92745, 0.92745, 0.0], atol=1e-5)
    np.testing.assert_allclose(s["p"], [1.0, 0.30313, 0.30313, 0.1], atol=1e-5)
    np.testing.assert_allclose(s["e"], s["p"] / ((GAMMA - 1.0) * s["rho"]), rtol=1e-14)
    np.testing.assert_allclose(s["e"][[0, -1]], [2.5, 2.0], rtol=1e-14)


# ---------------------------------------------------------------- (b) Liu & Liu shock tube

def test_liu_liu_shock_tube_star_state_and_waves():
    p, u = star_state(*LIU, GAMMA)
    assert p == _approx_sig(0.42935, 5)
    assert u == _approx_sig(0.67310, 5)
    t = 0.2
    w = wave_positions(*LIU, GAMMA, t, x0=0.0)
    assert w["p_star"] == pytest.approx(p, rel=1e-14)
    assert w["u_star"] == pytest.approx(u, rel=1e-14)
    assert w["rho_star_left"] == _approx_sig(0.54666, 5)
    assert w["rho_star_right"] == _approx_sig(0.45733, 5)
    assert w["right_shock"] / t == _approx_sig(1.48474, 6)
    assert w["right_shock"] == pytest.approx(0.2969, abs=6e-5)
    assert w["contact"] == pytest.approx(0.1346, abs=6e-5)
    assert w["left_head"] == pytest.approx(-0.2366, abs=6e-5)
    assert w["left_tail"] == pytest.approx(-0.0751, abs=6e-5)
    assert w["left_shock"] is None and w["right_head"] is None and w["right_tail"] is None


def test_liu_liu_diaphragm_offset_translates_solution():
    t, x0 = 0.2, 0.3
    w0 = wave_positions(*LIU, GAMMA, t)
    w1 = wave_positions(*LIU, GAMMA, t, x0=x0)
    for key in ("contact", "left_head", "left_tail", "right_shock"):
        assert w1[key] == pytest.approx(w0[key] + x0, abs=1e-14)
    x = np.linspace(-0.6, 0.6, 1201) + 1.234e-4
    s0 = sample(*LIU, GAMMA, x, t)
    s1 = sample(*LIU, GAMMA, x + x0, t, x0=x0)
    for key in ("rho", "u", "p", "e"):
        np.testing.assert_allclose(s1[key], s0[key], rtol=1e-12)


# ---------------------------------------------------------------- (c) Toro test 2 (123 problem)

def test_toro_123_problem():
    p, u = star_state(*TORO2, GAMMA)
    assert p == _approx_sig(0.00189, 3)
    assert u == pytest.approx(0.0, abs=1e-12)
    w = wave_positions(*TORO2, GAMMA, t=0.15, x0=0.5)
    assert w["rho_star_left"] == _approx_sig(0.02185, 4)
    assert w["rho_star_right"] == _approx_sig(0.02185, 4)
    assert w["left_shock"] is None and w["right_shock"] is None  # two rarefactions
    assert w["contact"] == pytest.approx(0.5, abs=1e-12)


def _printed(ref: str):
    """A table value to its printed digits (0.6 units of the last place), but no tighter
    than 1e-5 relative: the input data of test 5 are themselves rounded to 6 figures."""
    value = float(ref)
    decimals = len(ref.split(".")[1]) if "." in ref else 0
    return pytest.approx(value, abs=max(0.6 * 10.0 ** -decimals, 1e-5 * abs(value)))


@pytest.mark.parametrize("data, p_ref, u_ref, rl_ref, rr_ref", [
    (SOD, "0.30313", "0.92745", "0.42632", "0.26557"),
    (TORO2, "0.00189", "0.00000", "0.02185", "0.02185"),
    (TORO3, "460.894", "19.5975", "0.57506", "5.99924"),
    (TORO4, "46.0950", "-6.19633", "5.99242", "0.57511"),
    (TORO5, "1691.64", "8.68975", "14.2823", "31.0426"),
], ids=["test1", "test2", "test3", "test4", "test5"])
def test_toro_tables_4_2_and_4_3(data, p_ref, u_ref, rl_ref, rr_ref):
    p, u = star_state(*data, GAMMA)
    w = wave_positions(*data, GAMMA, t=0.01)
    assert p == _printed(p_ref)
    assert u == _printed(u_ref)
    assert w["rho_star_left"] == _printed(rl_ref)
    assert w["rho_star_right"] == _printed(rr_ref)


def test_tolerance_controls_convergence():
    for data in (SOD, LIU, TORO2, TORO3, TORO4, TORO5):
        p_lo, _u_lo = star_state(*data, GAMMA, tol=1e-6)
        p_hi, _u_hi = star_state(*data, GAMMA, tol=1e-14)
        assert p_lo == pytest.approx(p_hi, rel=1e-5)
        # the root of the pressure function: f_L + f_R + du = 0 to round-off
        left, right = data
        assert _pressure_residual(left, right, p_hi) == pytest.approx(0.0, abs=1e-12 * (
            abs(right.u - left.u) + math.sqrt(GAMMA * left.p / left.rho)
            + math.sqrt(GAMMA * right.p / right.rho)))


def _pressure_residual(left: State, right: State, p: float) -> float:
    """Toro's pressure function written out independently of the module."""
    def f(s: State) -> float:
        if p > s.p:
            a_k = 2.0 / ((GAMMA + 1.0) * s.rho)
            b_k = (GAMMA - 1.0) / (GAMMA + 1.0) * s.p
            return (p - s.p) * math.sqrt(a_k / (p + b_k))
        c = math.sqrt(GAMMA * s.p / s.rho)
        return 2.0 * c / (GAMMA - 1.0) * ((p / s.p) ** ((GAMMA - 1.0) / (2.0 * GAMMA)) - 1.0)
    return f(left) + f(right) + (right.u - left.u)


# ---------------------------------------------------------------- (d) conservation

def _conserved(s: dict) -> np.ndarray:
    rho, u, e = s["rho"], s["u"], s["e"]
    return np.stack([rho, rho * u, rho * (e + 0.5 * u * u)])


def _flux(s: dict) -> np.ndarray:
    rho, u, p, e = s["rho"], s["u"], s["p"], s["e"]
    energy = rho * (e + 0.5 * u * u)
    return np.stack([rho * u, rho * u * u + p, u * (energy + p)])


def _midpoints(a: float, b: float, n: int) -> np.ndarray:
    edges = np.linspace(a, b, n + 1)
    return 0.5 * (edges[:-1] + edges[1:])


def _space_integral(left, right, a, b, t, x0, n=2_000_000):
    """Midpoint-rule integrals of (rho, rho u, rho(e + u^2/2)) and of their moduli over [a, b]."""
    x = _midpoints(a, b, n)
    q = _conserved(sample(left, right, GAMMA, x, t, x0=x0))
    dx = (b - a) / n
    return q.sum(axis=1) * dx, np.abs(q).sum(axis=1) * dx


def _initial_integral(left: State, right: State, a, b, x0) -> np.ndarray:
    def u_of(s: State) -> np.ndarray:
        return np.array([s.rho, s.rho * s.u, s.p / (GAMMA - 1.0) + 0.5 * s.rho * s.u ** 2])
    return (x0 - a) * u_of(left) + (b - x0) * u_of(right)


def _boundary_flux_integral(left, right, xb, t, x0, n=200_000) -> np.ndarray:
    """int_0^t F(U(xb, tau)) dtau by the midpoint rule; U(xb, tau) = U((xb - x0)/tau)."""
    tau = _midpoints(0.0, t, n)
    speed = (xb - x0) / tau
    # the solution is self-similar: sample at unit time at x = x0 + speed
    return _flux(sample(left, right, GAMMA, x0 + speed, 1.0, x0=x0)).sum(axis=1) * t / n


def _check_balance(left, right, a, b, t, x0):
    """int U(t) dx - int U(0) dx = int_0^t (F(a) - F(b)) dtau, to 1e-4 relative; the scale
    is the largest of the three terms and int |U(t)| dx (momentum can integrate to 0)."""
    total_t, modulus_t = _space_integral(left, right, a, b, t, x0)
    total_0 = _initial_integral(left, right, a, b, x0)
    inflow = (_boundary_flux_integral(left, right, a, t, x0)
              - _boundary_flux_integral(left, right, b, t, x0))
    scale = np.maximum.reduce([np.abs(total_t), np.abs(total_0), np.abs(inflow), modulus_t])
    resid = np.abs(total_t - total_0 - inflow) / scale
    assert np.all(resid < 1e-4), resid
    return total_t, total_0, inflow


@pytest.mark.parametrize("data, t", [(SOD, 0.2), (LIU, 0.2), (TORO2, 0.15), (TORO5, 0.035)],
                         ids=["sod", "liu", "toro2", "toro5"])
def test_conservation_waves_inside(data, t):
    # interval large enough that no wave reaches the ends: boundary states are the
    # initial states, so the integrals change at the constant rates F(U_L) - F(U_R)
    left, right = data
    w = wave_positions(left, right, GAMMA, t, x0=0.0)
    xs = [v for k, v in w.items() if k in ("left_head", "left_shock", "right_head", "right_shock")
          and v is not None]
    a, b = min(xs) - 0.1, max(xs) + 0.1
    total_t, total_0, inflow = _check_balance(left, right, a, b, t, 0.0)
    f_l = _flux(sample(left, right, GAMMA, np.array([a]), t))[:, 0]
    f_r = _flux(sample(left, right, GAMMA, np.array([b]), t))[:, 0]
    np.testing.assert_allclose(inflow, t * (f_l - f_r), rtol=1e-12, atol=1e-12)
    if left.u == 0.0 and right.u == 0.0:
        # mass and energy are exactly conserved (zero boundary flux); momentum
        # grows at the rate p_L - p_R
        scale = np.abs(total_0)
        assert abs(total_t[0] - total_0[0]) < 1e-4 * scale[0]
        assert abs(total_t[2] - total_0[2]) < 1e-4 * scale[2]
        assert total_t[1] == pytest.approx(t * (left.p - right.p), rel=1e-4)


@pytest.mark.parametrize("data, t, a, b", [
    (SOD, 0.2, -0.1, 0.3),       # left end inside the fan, right end in the star region
    (LIU, 0.2, -0.6, 0.25),      # right end between contact and shock
    (TORO5, 0.035, 0.0, 0.1),    # right shock leaves through the right end
], ids=["sod-fan", "liu-star", "toro5-shocks"])
def test_conservation_waves_through_ends(data, t, a, b):
    # waves have crossed the ends: the boundary fluxes vary in time and are integrated
    _check_balance(*data, a, b, t, 0.0)


# ---------------------------------------------------------------- (e) mirror symmetry

def _mirror(left: State, right: State):
    return State(right.rho, -right.u, right.p), State(left.rho, -left.u, left.p)


@pytest.mark.parametrize("data", [SOD, LIU, TORO2, TORO4, TORO5],
                         ids=["sod", "liu", "toro2", "toro4", "toro5"])
def test_mirror_symmetry(data):
    left, right = data
    m_left, m_right = _mirror(left, right)
    p, u = star_state(left, right, GAMMA)
    pm, um = star_state(m_left, m_right, GAMMA)
    assert pm == pytest.approx(p, rel=1e-13)
    assert um == pytest.approx(-u, rel=1e-13, abs=1e-14)

    t = 0.03
    w = wave_positions(left, right, GAMMA, t)
    wm = wave_positions(m_left, m_right, GAMMA, t)
    assert wm["contact"] == pytest.approx(-w["contact"], abs=1e-13)
    assert wm["rho_star_left"] == pytest.approx(w["rho_star_right"], rel=1e-13)
    assert wm["rho_star_right"] == pytest.approx(w["rho_star_left"], rel=1e-13)
    for a, b in (("left", "right"), ("right", "left")):
        for kind in ("shock", "head", "tail"):
            va, vb = wm[f"{a}_{kind}"], w[f"{b}_{kind}"]
            assert (va is None) == (vb is None)
            if va is not None:
                assert va == pytest.approx(-vb, abs=1e-13)

    x = np.linspace(-1.0, 1.0, 4001) + 3.7e-5
    s = sample(left, right, GAMMA, x, t)
    sm = sample(m_left, m_right, GAMMA, -x, t)
    for key in ("rho", "p", "e"):
        np.testing.assert_allclose(sm[key], s[key], rtol=1e-12)
    np.testing.assert_allclose(sm["u"], -s["u"], rtol=1e-12, atol=1e-12)


# ---------------------------------------------------------------- rarefaction fan interior

@pytest.mark.parametrize("data", [SOD, TORO2, TORO4], ids=["sod-left", "toro2-both", "toro4-right"])
def test_fan_interior_invariants_and_continuity(data):
    left, right = data
    t = 0.1
    w = wave_positions(left, right, GAMMA, t)
    for side, s, sign in (("left", left, -1.0), ("right", right, 1.0)):
        if w[f"{side}_shock"] is not None:
            continue
        head, tail = w[f"{side}_head"], w[f"{side}_tail"]
        x = np.linspace(head, tail, 401)[1:-1]
        f = sample(left, right, GAMMA, x, t)
        c = np.sqrt(GAMMA * f["p"] / f["rho"])
        # isentropic, constant Riemann invariant u -/+ 2c/(gamma-1) of the *other* family,
        # and characteristic of its own family: (x - x0)/t = u -/+ c (+ for right fans)
        np.testing.assert_allclose(f["p"] / f["rho"] ** GAMMA, s.p / s.rho ** GAMMA, rtol=1e-12)
        c_k = math.sqrt(GAMMA * s.p / s.rho)
        np.testing.assert_allclose(f["u"] - sign * 2.0 * c / (GAMMA - 1.0),
                                   s.u - sign * 2.0 * c_k / (GAMMA - 1.0), rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(x / t, f["u"] + sign * c, rtol=1e-12, atol=1e-12)
        # continuous at head (initial state) and tail (star state)
        eps = 1e-9 * t
        at_head = sample(left, right, GAMMA, np.array([head - sign * eps, head + sign * eps]), t)
        at_tail = sample(left, right, GAMMA, np.array([tail - sign * eps, tail + sign * eps]), t)
        for key, k_val, star_val in (("rho", s.rho, w[f"rho_star_{side}"]), ("u", s.u, w["u_star"]),
                                     ("p", s.p, w["p_star"])):
            np.testing.assert_allclose(at_head[key], k_val, rtol=1e-6, atol=1e-8)
            np.testing.assert_allclose(at_tail[key], star_val, rtol=1e-6, atol=1e-8)


def test_shock_rankine_hugoniot_independent():
    # mass and momentum jump conditions across the Sod right shock, in the lab frame
    left, right = SOD
    w = wave_positions(left, right, GAMMA, 1.0)
    s_sh = w["right_shock"]
    rho1, u1, p1 = w["rho_star_right"], w["u_star"], w["p_star"]
    rho0, u0, p0 = right.rho, right.u, right.p
    assert rho1 * (u1 - s_sh) == pytest.approx(rho0 * (u0 - s_sh), rel=1e-12)
    assert rho1 * u1 * (u1 - s_sh) + p1 == pytest.approx(rho0 * u0 * (u0 - s_sh) + p0, rel=1e-12)
    e1 = p1 / (GAMMA - 1.0) + 0.5 * rho1 * u1 ** 2
    e0 = p0 / (GAMMA - 1.0) + 0.5 * rho0 * u0 ** 2
    assert (e1 + p1) * u1 - s_sh * e1 == pytest.approx((e0 + p0) * u0 - s_sh * e0, rel=1e-12)


def test_sample_shapes_and_scalar_input():
    left, right = LIU
    x = np.linspace(-0.5, 0.5, 12).reshape(3, 4)
    s = sample(left, right, GAMMA, x, 0.2)
    for key in ("rho", "u", "p", "e"):
        assert s[key].shape == (3, 4)
    s0 = sample(left, right, GAMMA, 0.0, 0.2)
    assert s0["rho"].shape == ()


def test_trivial_problem_is_uniform():
    st = State(1.3, 0.4, 2.0)
    p, u = star_state(st, st, GAMMA)
    assert p == pytest.approx(2.0, rel=1e-12)
    assert u == pytest.approx(0.4, rel=1e-12)
    s = sample(st, st, GAMMA, np.linspace(-1.0, 1.0, 101), 0.3)
    np.testing.assert_allclose(s["rho"], 1.3, rtol=1e-12)
    np.testing.assert_allclose(s["u"], 0.4, rtol=1e-12)
    np.testing.assert_allclose(s["p"], 2.0, rtol=1e-12)


# ---------------------------------------------------------------- (f) vacuum and bad input

def test_vacuum_generation_raises():
    left, right = State(1.0, -5.0, 0.4), State(1.0, 5.0, 0.4)
    # 2 (a_L + a_R) / (gamma - 1) = 7.48 < u_R - u_L = 10
    with pytest.raises(ValueError, match="vacuum"):
        star_state(left, right, GAMMA)
    with pytest.raises(ValueError, match="vacuum"):
        sample(left, right, GAMMA, np.linspace(-1, 1, 11), 0.1)
    with pytest.raises(ValueError, match="vacuum"):
        wave_positions(left, right, GAMMA, 0.1)
    # just below the critical velocity difference there is a (tiny) positive p*
    c = math.sqrt(GAMMA * 0.4)
    du_crit = 2.0 * 2.0 * c / (GAMMA - 1.0)
    p, _ = star_state(State(1.0, -0.49 * du_crit, 0.4), State(1.0, 0.49 * du_crit, 0.4), GAMMA)
    assert 0.0 < p < 1e-6


@pytest.mark.parametrize("left, right, gamma", [
    (State(0.0, 0.0, 1.0), State(1.0, 0.0, 1.0), 1.4),
    (State(1.0, 0.0, -1.0), State(1.0, 0.0, 1.0), 1.4),
    (State(1.0, 0.0, 1.0), State(1.0, 0.0, 1.0), 1.0),
])
def test_invalid_input_raises(left, right, gamma):
    with pytest.raises(ValueError):
        star_state(left, right, gamma)


def test_nonpositive_time_raises():
    with pytest.raises(ValueError):
        sample(*SOD, GAMMA, np.zeros(3), 0.0)
