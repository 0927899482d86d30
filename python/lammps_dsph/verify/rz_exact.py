"""Exact answers for the axisymmetric (r-z) mode: breathing cylinder, homologous expansion, piston.

Breathing mode.  An infinitely long linear-elastic cylinder (radius R, rho, Lamé lambda,
mu), lateral surface free, u_z = 0 (periodic in z).  With u_r = U(r) cos(w t) the strains
are e_rr = U', e_tt = U/r, e_zz = 0 and the radial equation rho u_tt = d(s_rr)/dr +
(s_rr - s_tt)/r becomes (lambda + 2 mu) (U'' + U'/r - U/r^2) = -rho w^2 U, Bessel's
equation of order 1: U = A J1(k r), k = w / c_L, c_L^2 = (lambda + 2 mu)/rho.  With
x = k r, J1' = J0 - J1/x and (1/r) d(r U)/dr = A k J0:
    s_rr = A k [(lambda + 2 mu) J0(x) - 2 mu J1(x)/x],   s_tt = A k [lambda J0(x) + 2 mu J1(x)/x],
    s_zz = A k lambda J0(x),   p = -K A k J0(x).
s_rr(R) = 0 at x = k R:  (lambda + 2 mu) x J0(x) = 2 mu J1(x), i.e. with lambda/mu = 2 nu/(1-2 nu)
    f(x) = x J0(x) - beta J1(x) = 0,   beta = (1 - 2 nu)/(1 - nu)      (x J1'(x) = x J0 - J1).
Limits: nu = 0 (beta = 1): J1'(x) = 0, x = 1.8411837813; nu -> 1/2 (beta -> 0): J0 = 0,
x = j01 = 2.4048255577; a clamped surface (u_r(R) = 0) gives J1 = 0, x = j11 = 3.8317059702.
From rest with v_r(r, 0) = V J1(k r) (zero stress, as a hypoelastic code starts):
v_r = V J1 cos(w t), u_r = (V/w) J1 sin(w t), stresses as above with A = V/w (A k = V/c_L).
J0, J1 by the trapezoidal rule of Bessel's integral J_n(x) = (1/2pi) int_0^2pi cos(n t - x sin t)
dt: the integrand is periodic and entire, the N-point rule's error is the aliased J_{mN+-n}(x),
m >= 1, negligible at the N = 2 (|x| + 40) used.

Homologous expansion.  v_r = a(t) r, v_z = 0, no stress: each point coasts, r = r0 (1 + a0 t),
so a = a0/(1 + a0 t); div v = dv_r/dr + v_r/r = 2 a, rho = rho0/(1 + a0 t)^2 (the areal density
r rho, with the in-plane divergence a only, falls as 1/(1 + a0 t)).  Held at v_r = a r
(a fixed): rho = rho0 exp(-2 a t).  The package's midpoint continuity rho_{n+1} = rho_n (1-q)/(1+q),
q = dt div v / 2 = d h / (2 s) with d stretched directions (2 for rho; 1 for r rho; 3 spherical),
h = a0 dt and div v taken at t_n + theta dt (s = 1 + (n + theta) h):
(1-q)/(1+q) = g(n - d/2)/g(n + d/2), g(m) = 1 + (m + theta) h, telescopes to
    rho_N = rho0 prod_{j=0}^{d-1} g(j - d/2)/g(N + j - d/2),
second-order in dt for theta = 1/2 (rho0 (1 - h^2/4)/(s_N^2 - h^2/4) for d = 2), first-order
otherwise.  Held: rho_N = rho0 ((1 - a dt)/(1 + a dt))^N = rho0 exp(-2 N artanh(a dt)), i.e.
rho0 exp(-2 a t) (1 - (2/3) a^3 dt^2 t + ...): second order.

Piston.  A piston along z into a cylinder with a frictionless (or periodic) wall is uniaxial
strain, the same as the 1D piston (verify.piston): below yield s_zz = -rho0 c_L v_p (acoustic),
s_rr = s_tt = lambda/(lambda + 2 mu) s_zz = nu/(1 - nu) s_zz.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Literal

import numpy as np
import numpy.typing as npt

from lammps_dsph.verify.piston import Material

__all__ = ["J01", "J1P1", "J11", "BreathingMode", "ElasticCylinder", "bessel_j", "breathing_mode",
           "breathing_root", "frequency_residual", "held_density", "homologous_density", "homologous_rate",
           "midpoint_density", "midpoint_homologous_density", "piston_plateau"]

J01 = 2.404825557695773  # first zero of J0
J11 = 3.831705970207512  # first zero of J1 (x > 0)
J1P1 = 1.841183781340659  # first zero of J1'

FloatArray = npt.NDArray[np.float64]


def bessel_j(n: int, x: npt.ArrayLike) -> FloatArray:
    """J_n(x) for integer n >= 0, to round-off, by the trapezoidal rule of Bessel's integral."""
    xa = np.asarray(x, dtype=float)
    m = 2 * (int(np.max(np.abs(xa), initial=0.0)) + 40)
    tau = 2.0 * math.pi * np.arange(m) / m
    return np.asarray(np.mean(np.cos(n * tau - xa[..., None] * np.sin(tau)), axis=-1), dtype=float)


def _j(n: int, x: float) -> float:
    return float(bessel_j(n, x))


def _root(f: Callable[[float], float], lo: float, hi: float) -> float:
    """A root of f in [lo, hi] (a sign change) by bisection to round-off."""
    flo = f(lo)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        fm = f(mid)
        if (fm < 0.0) == (flo < 0.0):
            lo, flo = mid, fm
        else:
            hi = mid
        if hi - lo <= 4e-16 * hi:
            break
    return 0.5 * (lo + hi)


def frequency_residual(x: float, nu: float, surface: Literal["free", "fixed"] = "free") -> float:
    """Left side of the frequency equation at x = k R: x J0 - (1-2nu)/(1-nu) J1 (free), J1 (fixed)."""
    if surface == "fixed":
        return _j(1, x)
    return x * _j(0, x) - (1.0 - 2.0 * nu) / (1.0 - nu) * _j(1, x)


def breathing_root(nu: float, n: int = 1, surface: Literal["free", "fixed"] = "free") -> float:
    """The n-th positive root x = k R of the frequency equation (scan by 0.05, then bisection)."""
    if not -1.0 < nu <= 0.5:
        raise ValueError(f"Poisson's ratio must be in (-1, 1/2], got {nu}")
    def f(x: float) -> float:
        return frequency_residual(x, nu, surface)
    lo, found = 1e-3, 0
    while True:
        hi = lo + 0.05
        if (f(lo) < 0.0) != (f(hi) < 0.0):
            found += 1
            if found == n:
                return _root(f, lo, hi)
        lo = hi


@dataclass(frozen=True)
class ElasticCylinder:
    """A linear-elastic cylinder of radius R: density and Lamé constants."""

    radius: float
    rho: float
    lam: float
    mu: float

    @property
    def nu(self) -> float:
        return self.lam / (2.0 * (self.lam + self.mu))

    @property
    def bulk(self) -> float:
        return self.lam + 2.0 * self.mu / 3.0

    @property
    def c_long(self) -> float:
        return math.sqrt((self.lam + 2.0 * self.mu) / self.rho)


@dataclass(frozen=True)
class BreathingMode:
    """The n-th radial mode: x = k R, wavenumber k, angular frequency omega, period."""

    cylinder: ElasticCylinder
    x: float
    k: float
    omega: float
    period: float

    def shape(self, r: npt.ArrayLike) -> FloatArray:
        """J1(k r): the radial displacement and velocity profile."""
        return bessel_j(1, self.k * np.asarray(r, dtype=float))

    def velocity(self, r: npt.ArrayLike, t: float, v0: float) -> FloatArray:
        """v_r(r, t) from rest, unstressed, with v_r(r, 0) = v0 J1(k r)."""
        return v0 * self.shape(r) * math.cos(self.omega * t)

    def displacement(self, r: npt.ArrayLike, t: float, v0: float) -> FloatArray:
        """u_r(r, t) = (v0/omega) J1(k r) sin(omega t) of the same motion."""
        return v0 / self.omega * self.shape(r) * math.sin(self.omega * t)

    def stress(self, r: npt.ArrayLike, t: float, v0: float) -> tuple[FloatArray, FloatArray, FloatArray]:
        """(sigma_rr, sigma_tt, sigma_zz)(r, t) of the same motion (tension positive)."""
        c = self.cylinder
        x = np.maximum(self.k * np.asarray(r, dtype=float), 1e-300)
        j0, j1x = bessel_j(0, x), bessel_j(1, x) / x
        j1x = np.where(x < 1e-8, 0.5, j1x)  # J1(x)/x -> 1/2 on the axis
        ak = v0 / c.c_long * math.sin(self.omega * t)
        return (ak * ((c.lam + 2.0 * c.mu) * j0 - 2.0 * c.mu * j1x), ak * (c.lam * j0 + 2.0 * c.mu * j1x),
                ak * c.lam * j0)


def breathing_mode(cyl: ElasticCylinder, n: int = 1, surface: Literal["free", "fixed"] = "free") -> BreathingMode:
    """The n-th breathing mode of the cylinder (n = 1: the lowest)."""
    x = breathing_root(cyl.nu, n, surface)
    k = x / cyl.radius
    omega = k * cyl.c_long
    return BreathingMode(cylinder=cyl, x=x, k=k, omega=omega, period=2.0 * math.pi / omega)


def homologous_rate(a0: float, t: npt.ArrayLike) -> FloatArray:
    """a(t) = a0/(1 + a0 t) of the ballistic expansion v_r = a(t) r."""
    return a0 / (1.0 + a0 * np.asarray(t, dtype=float))


def homologous_density(rho0: float, a0: float, t: npt.ArrayLike, d: int = 2) -> FloatArray:
    """rho0/(1 + a0 t)^d: ballistic density (d = 2), areal density r rho (d = 1)."""
    return rho0 / (1.0 + a0 * np.asarray(t, dtype=float)) ** d


def held_density(rho0: float, a: float, t: npt.ArrayLike, d: int = 2) -> FloatArray:
    """rho0 exp(-d a t) under the held field v_r = a r."""
    return rho0 * np.exp(-d * a * np.asarray(t, dtype=float))


def midpoint_density(rho0: float, div_v: npt.ArrayLike, dt: float) -> FloatArray:
    """rho_0..rho_N of rho_{n+1} = rho_n (1 - q)/(1 + q), q = dt div_v[n]/2 (the package's rule)."""
    q = 0.5 * dt * np.asarray(div_v, dtype=float)
    return rho0 * np.concatenate(([1.0], np.cumprod((1.0 - q) / (1.0 + q))))


def midpoint_homologous_density(rho0: float, a0: float, dt: float, n: int, theta: float = 0.5,
                                d: int = 2) -> float:
    """rho_N of the midpoint rule on the ballistic expansion, div v = d a(t_k + theta dt), closed form."""
    h = a0 * dt
    def g(m: float) -> float:
        return 1.0 + (m + theta) * h
    out = rho0
    for j in range(d):
        out *= g(j - d / 2) / g(n + j - d / 2)
    return out


def piston_plateau(mat: Material, v_p: float) -> tuple[float, float]:
    """(sigma_zz, sigma_rr = sigma_tt) behind an elastic piston at v_p along z (acoustic, below yield)."""
    lam = mat.K - 2.0 * mat.G / 3.0
    nu = lam / (2.0 * (lam + mat.G))
    s_zz = -mat.rho0 * mat.c_long * v_p
    return s_zz, nu / (1.0 - nu) * s_zz
