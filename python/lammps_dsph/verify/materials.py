"""Elastic constants of the verification decks and their exact 1D-strain wave answers (Z = rho c_L)."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass


def bisect(f: Callable[[float], float], lo: float, hi: float) -> float:
    """The root of f on [lo, hi] (f > 0 below it, <= 0 above) by 200 halvings."""
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if f(mid) > 0 else (lo, mid)
    return 0.5 * (lo + hi)


@dataclass(frozen=True)
class Elastic:
    name: str
    rho: float
    E: float
    nu: float

    @property
    def K(self) -> float:
        return self.E / (3.0 * (1.0 - 2.0 * self.nu))

    @property
    def G(self) -> float:
        return self.E / (2.0 * (1.0 + self.nu))

    @property
    def c_bulk(self) -> float:
        return math.sqrt(self.K / self.rho)

    @property
    def M(self) -> float:
        """The 1D-strain (P-wave) modulus K + 4G/3."""
        return self.K + 4.0 * self.G / 3.0

    @property
    def c_long(self) -> float:
        return math.sqrt(self.M / self.rho)

    @property
    def impedance(self) -> float:
        return self.rho * self.c_long


STEEL = Elastic("steel", 7850.0, 200e9, 0.29)
ALUMINIUM = Elastic("aluminium", 2700.0, 68.9e9, 0.33)
ELASTIC = {"steel": STEEL, "aluminium": ALUMINIUM}


def impact_interface(striker: Elastic, target: Elastic, v: float) -> tuple[float, float]:
    """Exact 1D-strain interface velocity and (compressive) normal stress magnitude."""
    z1, z2 = striker.impedance, target.impedance
    return z1 * v / (z1 + z2), z1 * z2 * v / (z1 + z2)


def compression_stress(m: Elastic, rho: float) -> float:
    """sigma_xx (tension > 0) of the deck's model in 1D strain at density rho: linear EOS and the
    hypoelastic deviator S_xx = -(4/3) G ln(rho/rho0)."""
    return -m.c_bulk ** 2 * (rho - m.rho) - 4.0 / 3.0 * m.G * math.log(rho / m.rho)


def shock_velocity_jump(m: Elastic, sigma: float) -> float:
    """|u| behind a compressive shock into m at rest that reaches the stress sigma < 0
    (Rankine-Hugoniot: [sigma] = -rho0 W [u], rho0 W^2 = -[sigma]/[1/rho] rho0)."""
    rho1 = bisect(lambda rho: compression_stress(m, rho) - sigma, m.rho, 2.0 * m.rho)   # sigma(rho1) = sigma
    return math.sqrt(-sigma * (1.0 / m.rho - 1.0 / rho1))


def finite_strain_interface(striker: Elastic, target: Elastic, v: float) -> tuple[float, float]:
    """Exact interface velocity and compressive stress of the deck's model (two shocks, no linearisation)."""
    sigma = bisect(lambda s: v - shock_velocity_jump(target, -s) - shock_velocity_jump(striker, -s), 0.0,
                   10.0 * striker.impedance * v)
    return shock_velocity_jump(target, -sigma), sigma


@dataclass(frozen=True)
class ShockSolid:
    """Mie-Gruneisen + Johnson-Cook parameters (as in examples/common/in.blocks2d)."""

    name: str
    rho0: float
    c0: float
    s: float
    gamma0: float
    G: float
    A: float
    B: float
    n: float

    def pressure(self, rho: float, e: float = 0.0) -> float:
        """Polynomial Mie-Gruneisen (doc/pair_sph_solid.rst, Equations of state)."""
        eta = rho / self.rho0 - 1.0
        a0 = self.rho0 * self.c0 ** 2
        if eta > 0:
            b0 = a0 * (1 + 2 * (self.s - 1))
            c3 = a0 * (2 * (self.s - 1) + 3 * (self.s - 1) ** 2)
            ph = a0 * eta + b0 * eta ** 2 + c3 * eta ** 3
        else:
            ph = a0 * eta
        return (1 - 0.5 * self.gamma0 * eta) * ph + self.gamma0 * rho * e

    def uniaxial_stress(self, eps: float) -> float:
        """Theoretical sigma_xx in uniaxial strain eps_xx (< 0 in compression), elastic-
        plastic with Johnson-Cook hardening, no rate or thermal terms, e = 0."""
        rho = self.rho0 / (1.0 + eps)
        p = self.pressure(rho)
        s_el = 4.0 / 3.0 * self.G * eps
        eps_y = self.A / (2.0 * self.G)
        if abs(eps) <= eps_y:
            sxx = s_el
        else:
            ep = 2.0 / 3.0 * (abs(eps) - eps_y)
            y = self.A + self.B * ep ** self.n
            sxx = 2.0 / 3.0 * y * (1.0 if eps > 0 else -1.0)
        return -p + sxx


STEEL_4340 = ShockSolid("4340 steel", 7830.0, 4570.0, 1.49, 1.93, 77.5e9, 792e6, 510e6, 0.26)
AL_6061 = ShockSolid("6061-T6 aluminium", 2703.0, 5240.0, 1.40, 1.97, 26e9, 324e6, 114e6, 0.42)
SHOCK = {"steel": STEEL_4340, "aluminium": AL_6061}


def hugoniot_interface(striker: ShockSolid, target: ShockSolid, v: float) -> tuple[float, float]:
    """Interface velocity and pressure of a 1D impact of two Hugoniot materials (U_s = c0 + s u_p),
    by bisection (strength neglected)."""
    def mismatch(u: float) -> float:
        du = v - u
        return striker.rho0 * (striker.c0 + striker.s * du) * du - target.rho0 * (target.c0 + target.s * u) * u

    u = bisect(mismatch, 0.0, v)
    return u, target.rho0 * (target.c0 + target.s * u) * u
