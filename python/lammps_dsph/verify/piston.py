"""Exact answer of the elastic-perfectly-plastic piston in 1D strain (the model of pair_style
sph/solid with ``eos linear c0 strength plastic G Y``): an elastic precursor shock to the HEL and a
plastic shock behind it, each from its Rankine-Hugoniot jumps (no linearisation); one shock below the
HEL or when overdriven.  The derivation: examples/piston/README.md."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from .materials import bisect


@dataclass(frozen=True)
class Material:
    """Linear EOS (p = c0^2 (rho - rho0)) with an elastic-perfectly-plastic deviator."""

    rho0: float
    c0: float
    G: float
    Y: float

    @property
    def K(self) -> float:
        """Bulk modulus at rho0."""
        return self.rho0 * self.c0 ** 2

    @property
    def c_long(self) -> float:
        """Longitudinal (elastic) sound speed at rho0."""
        return math.sqrt(self.c0 ** 2 + 4.0 * self.G / (3.0 * self.rho0))

    @property
    def rho_hel(self) -> float:
        """Density at which the elastic branch meets the yield surface."""
        return self.rho0 * math.exp(self.Y / (2.0 * self.G))


COPPER = Material(rho0=8930.0, c0=3940.0, G=45e9, Y=90e6)
U_PISTON = 20.0


@dataclass(frozen=True)
class State:
    """A uniform 1D-strain state: density, velocity, sigma_xx = -p + S_xx, p, S_xx."""

    rho: float
    u: float
    sigma_xx: float
    p: float
    s_xx: float


@dataclass(frozen=True)
class Shock:
    """A shock: mass flux m, Eulerian speed D (dx/dt) and Lagrangian speed W (dX/dt)."""

    m: float
    D: float
    W: float


@dataclass(frozen=True)
class PistonSolution:
    """The states behind the shocks and the shocks (``hel`` and one shock None for a single shock)."""

    material: Material
    u_piston: float
    ahead: State
    hel: State | None
    plastic: State
    elastic_shock: Shock | None
    plastic_shock: Shock | None

    def summary(self) -> dict[str, object]:
        return asdict(self)


def deviator(mat: Material, rho: float) -> float:
    """S_xx on a monotone compression path from rho0 (elastic, then capped at yield)."""
    if rho <= mat.rho0:
        raise ValueError(f"only compression from rho0 is covered, got rho = {rho}")
    return -min(4.0 / 3.0 * mat.G * math.log(rho / mat.rho0), 2.0 * mat.Y / 3.0)


def state_at(mat: Material, rho: float, u: float) -> State:
    """The uniform state of density rho and velocity u reached by monotone compression."""
    p = mat.c0 ** 2 * (rho - mat.rho0)
    s = deviator(mat, rho)
    return State(rho=rho, u=u, sigma_xx=-p + s, p=p, s_xx=s)


def normal_stress(mat: Material, rho: float) -> float:
    """P = -sigma_xx after monotone compression from rho0 to rho."""
    return mat.c0 ** 2 * (rho - mat.rho0) - deviator(mat, rho)


def shock_between(mat: Material, a: State, b: State) -> Shock:
    """The shock from a (ahead) to b (behind, more compressed), from the mass and momentum jumps."""
    dP = a.sigma_xx - b.sigma_xx  # P_b - P_a > 0
    dtau = 1.0 / a.rho - 1.0 / b.rho
    if not (dtau > 0.0 and dP > 0.0):
        raise ValueError("the state behind must be more compressed than the state ahead")
    m = math.sqrt(dP / dtau)
    return Shock(m=m, D=a.u + m / a.rho, W=m / mat.rho0)


def hel_state(mat: Material) -> tuple[State, Shock]:
    """The Hugoniot elastic limit: the state behind the elastic precursor, and its shock."""
    rho_e = mat.rho_hel
    P_e = normal_stress(mat, rho_e)
    m_e = math.sqrt(P_e * mat.rho0 * rho_e / (rho_e - mat.rho0))
    u_e = P_e / m_e
    return state_at(mat, rho_e, u_e), Shock(m=m_e, D=m_e / mat.rho0, W=m_e / mat.rho0)


def _single_shock(mat: Material, u_p: float, rho_lo: float, rho_hi: float) -> State:
    """The state at velocity u_p reached from rest by one shock, rho in (rho_lo, rho_hi]."""
    def du(rho: float) -> float:
        return math.sqrt(normal_stress(mat, rho) * (1.0 / mat.rho0 - 1.0 / rho)) - u_p
    while du(rho_hi) < 0.0:
        rho_hi = mat.rho0 + 2.0 * (rho_hi - mat.rho0)
    return state_at(mat, bisect(lambda rho: -du(rho), rho_lo, rho_hi), u_p)


def solve(mat: Material = COPPER, u_p: float = U_PISTON) -> PistonSolution:
    """The exact answer of the model to a piston at u_p > 0 into material at rest."""
    if not u_p > 0.0:
        raise ValueError(f"the piston must compress (u_p > 0), got {u_p}")
    rest = State(rho=mat.rho0, u=0.0, sigma_xx=0.0, p=0.0, s_xx=0.0)
    hel, precursor = hel_state(mat)
    if u_p <= hel.u:  # below the HEL: one elastic shock
        b = _single_shock(mat, u_p, mat.rho0, hel.rho)
        return PistonSolution(mat, u_p, rest, None, b, shock_between(mat, rest, b), None)
    du = u_p - hel.u
    rho_p = hel.rho * ((du + math.sqrt(du * du + 4.0 * mat.c0 ** 2)) / (2.0 * mat.c0)) ** 2
    b = state_at(mat, rho_p, u_p)
    m_p = mat.c0 * math.sqrt(hel.rho * rho_p)
    plastic = Shock(m=m_p, D=hel.u + m_p / hel.rho, W=m_p / mat.rho0)
    if m_p < precursor.m:
        return PistonSolution(mat, u_p, rest, hel, b, precursor, plastic)
    # overdriven: one plastic shock from rest
    b = _single_shock(mat, u_p, hel.rho, rho_p)
    return PistonSolution(mat, u_p, rest, None, b, None, shock_between(mat, rest, b))


@dataclass(frozen=True)
class Acoustic:
    """Linear-acoustic approximation of the same problem (moduli at rho0)."""

    sigma_hel: float
    u_hel: float
    sigma_plastic: float
    c_elastic: float
    c_plastic: float


def acoustic(mat: Material = COPPER, u_p: float = U_PISTON) -> Acoustic:
    """The linearised answer: sigma_HEL = -Y (K + 4G/3)/(2G), plastic wave at c0."""
    eps_e = mat.Y / (2.0 * mat.G)
    M = mat.K + 4.0 * mat.G / 3.0
    sigma_hel = -M * eps_e
    u_e = mat.c_long * eps_e
    return Acoustic(sigma_hel=sigma_hel, u_hel=u_e,
                    sigma_plastic=sigma_hel - mat.rho0 * mat.c0 * (u_p - u_e),
                    c_elastic=mat.c_long, c_plastic=mat.c0)


def front_positions(sol: PistonSolution, t: float, lagrangian: bool = False) -> dict[str, float]:
    """Positions at time t of the piston face and the shocks (Eulerian from the face at t = 0, or Lagrangian)."""
    out = {"piston": 0.0 if lagrangian else sol.u_piston * t}
    for name, shock in (("plastic", sol.plastic_shock), ("elastic", sol.elastic_shock)):
        if shock is not None:
            out[name] = (shock.W if lagrangian else shock.D) * t
    return out


def profiles(sol: PistonSolution, x: np.ndarray, t: float,
             lagrangian: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Exact sigma_xx(x, t) and u(x, t), piecewise constant; NaN behind the piston face."""
    x = np.asarray(x, dtype=float)
    fronts = front_positions(sol, t, lagrangian)
    sigma = np.full(x.shape, sol.ahead.sigma_xx)
    u = np.full(x.shape, sol.ahead.u)
    # the fastest wave first: everything behind it is at least its state
    if sol.elastic_shock is not None:
        behind = sol.hel if sol.hel is not None else sol.plastic
        inside = x < fronts["elastic"]
        sigma[inside] = behind.sigma_xx
        u[inside] = behind.u
    if sol.plastic_shock is not None:
        inside = x < fronts["plastic"]
        sigma[inside] = sol.plastic.sigma_xx
        u[inside] = sol.plastic.u
    outside = x < fronts["piston"]
    sigma[outside] = np.nan
    u[outside] = np.nan
    return sigma, u


def table(sol: PistonSolution) -> str:
    """The exact and the acoustic numbers as text (MPa, m/s, kg/m^3)."""
    lin = acoustic(sol.material, sol.u_piston)
    lines = [f"piston u_p = {sol.u_piston:g} m/s into rho0 = {sol.material.rho0:g} kg/m^3, "
             f"c0 = {sol.material.c0:g} m/s, G = {sol.material.G / 1e9:g} GPa, "
             f"Y = {sol.material.Y / 1e6:g} MPa (c_L = {sol.material.c_long:.3f} m/s)"]
    for name, s in (("HEL", sol.hel), ("plastic", sol.plastic)):
        if s is not None:
            lines.append(f"{name:8s} rho {s.rho:.4f}  u {s.u:.4f}  sigma_xx {s.sigma_xx / 1e6:.4f} MPa  "
                         f"p {s.p / 1e6:.4f} MPa  S_xx {s.s_xx / 1e6:.4f} MPa")
    for name, w in (("elastic", sol.elastic_shock), ("plastic", sol.plastic_shock)):
        if w is not None:
            lines.append(f"{name} shock: D {w.D:.3f} m/s (Eulerian), W {w.W:.3f} m/s (Lagrangian), "
                         f"m {w.m:.6g} kg/m^2/s")
    lines.append(f"acoustic: sigma_HEL {lin.sigma_hel / 1e6:.4f} MPa, u_e {lin.u_hel:.4f} m/s, "
                 f"sigma_p {lin.sigma_plastic / 1e6:.4f} MPa, speeds {lin.c_elastic:.3f} / "
                 f"{lin.c_plastic:.3f} m/s")
    return "\n".join(lines)

