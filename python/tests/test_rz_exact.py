"""The exact answers of the r-z mode (verify.rz_exact) against tabulated values and
independent checks: Bessel functions and zeros, the breathing cylinder's frequency
equation, limits and equation of motion, the homologous expansion's continuum and
discrete (midpoint-rule) densities, and the uniaxial-strain piston."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lammps_dsph.verify.piston import COPPER, acoustic
from lammps_dsph.verify.rz_exact import (
    J01,
    J1P1,
    J11,
    ElasticCylinder,
    bessel_j,
    breathing_mode,
    breathing_root,
    frequency_residual,
    held_density,
    homologous_density,
    homologous_rate,
    midpoint_density,
    midpoint_homologous_density,
    piston_plateau,
)

pytestmark = pytest.mark.quick

# Abramowitz & Stegun table 9.1 / 9.5 (and any CAS): x, J0(x), J1(x)
TABLE = [(0.0, 1.0, 0.0), (1.0, 0.7651976865579666, 0.4400505857449335),
         (2.5, -0.0483837764681979, 0.4970941024642741), (5.0, -0.1775967713143383, -0.3275791375914652),
         (10.0, -0.2459357644513483, 0.0434727461688614), (30.0, -0.0863679835810403, -0.1187510626166229)]

STEEL = ElasticCylinder(radius=0.01, rho=7800.0, lam=115e9, mu=77e9)


def test_bessel_against_table():
    for x, j0, j1 in TABLE:
        assert abs(float(bessel_j(0, x)) - j0) < 1e-12, x
        assert abs(float(bessel_j(1, x)) - j1) < 1e-12, x
    # odd/even symmetry and an array argument
    x = np.linspace(-20.0, 20.0, 41)
    assert np.allclose(bessel_j(0, -x), bessel_j(0, x), atol=1e-15, rtol=0.0)
    assert np.allclose(bessel_j(1, -x), -bessel_j(1, x), atol=1e-15, rtol=0.0)


def test_bessel_against_series_and_identities():
    x = np.linspace(0.0, 4.0, 17)
    series0 = sum((-1) ** m * (x / 2) ** (2 * m) / math.factorial(m) ** 2 for m in range(30))
    series1 = sum((-1) ** m * (x / 2) ** (2 * m + 1) / (math.factorial(m) * math.factorial(m + 1)) for m in range(30))
    assert np.max(np.abs(bessel_j(0, x) - series0)) < 1e-14
    assert np.max(np.abs(bessel_j(1, x) - series1)) < 1e-14
    # J0' = -J1 (central difference), and J0^2 + 2 sum_n J_n^2 = 1
    x, h = np.linspace(0.3, 12.0, 40), 1e-5
    assert np.max(np.abs((bessel_j(0, x + h) - bessel_j(0, x - h)) / (2 * h) + bessel_j(1, x))) < 1e-9
    total = bessel_j(0, x) ** 2 + 2 * sum(bessel_j(n, x) ** 2 for n in range(1, 60))
    assert np.max(np.abs(total - 1.0)) < 1e-13


def test_tabulated_zeros():
    assert J01 == pytest.approx(2.4048255577, abs=1e-10)
    assert J11 == pytest.approx(3.8317059702, abs=1e-10)
    assert J1P1 == pytest.approx(1.8411837813, abs=1e-10)
    assert abs(float(bessel_j(0, J01))) < 1e-15 and abs(float(bessel_j(1, J11))) < 1e-15
    assert float(bessel_j(0, J1P1)) == pytest.approx(float(bessel_j(1, J1P1)) / J1P1, abs=1e-15)


def test_frequency_equation_limits():
    # nu = 0: x J0 = J1, i.e. J1'(x) = 0; nu = 1/2: J0 = 0; clamped surface: J1 = 0
    assert breathing_root(0.0) == pytest.approx(J1P1, abs=1e-12)
    assert breathing_root(0.5) == pytest.approx(J01, abs=1e-12)
    assert breathing_root(0.5 - 1e-9) == pytest.approx(J01, abs=1e-8)
    assert breathing_root(0.3, surface="fixed") == pytest.approx(J11, abs=1e-12)
    assert breathing_root(0.3, n=2, surface="fixed") == pytest.approx(7.0155866698, abs=1e-9)
    # the root grows monotonically from nu = -1 to 1/2 and stays below j01
    roots = [breathing_root(nu) for nu in np.linspace(-0.9, 0.5, 15)]
    assert all(b > a for a, b in zip(roots, roots[1:])) and roots[-1] <= J01 + 1e-12
    with pytest.raises(ValueError):
        breathing_root(0.6)


def test_frequency_residual_vanishes_at_the_root():
    for nu in (-0.5, 0.0, 0.25, 0.3, 0.45, 0.49):
        for n in (1, 2, 3):
            x = breathing_root(nu, n)
            assert abs(frequency_residual(x, nu)) < 1e-14 * max(1.0, x), (nu, n)


def test_breathing_mode_satisfies_equation_of_motion_and_free_surface():
    m = breathing_mode(STEEL)
    c = STEEL
    assert c.nu == pytest.approx(115.0 / (2 * 192.0))
    assert m.omega == pytest.approx(m.x * c.c_long / c.radius, rel=1e-15)
    assert m.period == pytest.approx(2 * math.pi / m.omega, rel=1e-15)
    v0, t = 1.0, 0.3 * m.period
    srr, _, _ = m.stress(c.radius, t, v0)
    assert abs(float(srr)) < 1e-12 * c.rho * c.c_long * v0
    # rho d2u/dt2 = d(srr)/dr + (srr - stt)/r, by central differences in r and t
    r, h = np.linspace(0.1, 0.95, 12) * c.radius, 1e-6 * c.radius
    dt = 1e-4 * m.period
    acc = (m.displacement(r, t + dt, v0) - 2 * m.displacement(r, t, v0) + m.displacement(r, t - dt, v0)) / dt ** 2
    srr, stt, _ = m.stress(r, t, v0)
    dsrr = (m.stress(r + h, t, v0)[0] - m.stress(r - h, t, v0)[0]) / (2 * h)
    scale = c.rho * v0 * m.omega
    assert np.max(np.abs(c.rho * acc - dsrr - (srr - stt) / r)) < 1e-5 * scale
    # the velocity history is the time derivative of the displacement
    dudt = (m.displacement(r, t + dt, v0) - m.displacement(r, t - dt, v0)) / (2 * dt)
    assert np.allclose(dudt, m.velocity(r, t, v0), rtol=1e-6, atol=1e-9)
    # on the axis: srr = stt, finite; szz = lambda/(lambda+mu) srr there
    srr0, stt0, szz0 = m.stress(0.0, t, v0)
    assert float(srr0) == pytest.approx(float(stt0), rel=1e-14)
    assert float(szz0) == pytest.approx(c.lam / (c.lam + c.mu) * float(srr0), rel=1e-14)


def test_homologous_continuum():
    a0, t = 2.0, np.linspace(0.0, 3.0, 7)
    a = homologous_rate(a0, t)
    r = 1.0 + a0 * t  # a coasting point from r0 = 1
    assert np.allclose(a * r, a0, rtol=1e-15)  # its velocity a(t) r is constant
    assert np.allclose(homologous_density(5.0, a0, t), 5.0 / r ** 2, rtol=1e-15)
    assert np.allclose(held_density(5.0, 0.5, t), 5.0 * np.exp(-t), rtol=1e-15)


def test_midpoint_rule_closed_forms_match_the_recursion():
    rho0, a0, dt, n = 3.0, 1.7, 0.01, 250
    for d in (1, 2, 3):
        for theta in (0.0, 0.5, 1.0, 0.3):
            tk = (np.arange(n) + theta) * dt
            rec = midpoint_density(rho0, d * homologous_rate(a0, tk), dt)[-1]
            assert midpoint_homologous_density(rho0, a0, dt, n, theta, d) == pytest.approx(rec, rel=1e-13)
    h, s = a0 * dt, 1.0 + a0 * n * dt
    assert midpoint_homologous_density(rho0, a0, dt, n) == pytest.approx(rho0 * (1 - h * h / 4) / (s * s - h * h / 4),
                                                                          rel=1e-14)
    # held velocity field: ((1 - a dt)/(1 + a dt))^N
    held = midpoint_density(rho0, np.full(n, 2 * 0.8), dt)
    assert held[-1] == pytest.approx(rho0 * ((1 - 0.8 * dt) / (1 + 0.8 * dt)) ** n, rel=1e-13)


def test_midpoint_rule_convergence_orders():
    rho0, a0, a, T = 1.0, 1.0, 0.8, 2.0

    def errs(theta):
        out = []
        for n in (100, 200):
            dt = T / n
            out.append(abs(midpoint_homologous_density(rho0, a0, dt, n, theta) / float(homologous_density(rho0, a0, T))
                           - 1.0))
        return out

    e = errs(0.5)
    assert e[0] / e[1] == pytest.approx(4.0, rel=0.01)
    e = errs(0.0)
    assert e[0] / e[1] == pytest.approx(2.0, rel=0.02)
    n, dt = 200, T / 200
    held = midpoint_density(rho0, np.full(n, 2 * a), dt)[-1] / float(held_density(rho0, a, T)) - 1.0
    assert held == pytest.approx(-2.0 / 3.0 * a ** 3 * dt ** 2 * T, rel=1e-3)


def test_piston_plateau_is_the_uniaxial_strain_acoustic_answer():
    s_zz, s_rr = piston_plateau(COPPER, 5.0)
    assert s_zz == pytest.approx(-COPPER.rho0 * COPPER.c_long * 5.0, rel=1e-15)
    lam = COPPER.K - 2 * COPPER.G / 3
    assert s_rr == pytest.approx(lam / (lam + 2 * COPPER.G) * s_zz, rel=1e-14)
    # the 1D piston's acoustic HEL: sigma_zz at u_e, and the deviator there is at yield
    lin = acoustic(COPPER)
    s_zz, s_rr = piston_plateau(COPPER, lin.u_hel)
    assert s_zz == pytest.approx(lin.sigma_hel, rel=1e-14)
    assert s_rr - s_zz == pytest.approx(COPPER.Y, rel=1e-14)
