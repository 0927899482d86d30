"""Exact Riemann solver for the 1D Euler equations of an ideal gas (Toro, *Riemann Solvers and Numerical
Methods for Fluid Dynamics*, 3rd ed., 2009, Sections 4.2-4.5; equation numbers are Toro's): p_star by
Newton-Raphson from the two-rarefaction guess, sampled on S = (x - x0)/t."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["State", "sample", "star_state", "wave_positions"]


@dataclass(frozen=True)
class State:
    """Primitive state of an ideal gas: density, velocity and pressure."""

    rho: float
    u: float
    p: float


def _check_state(s: State, name: str) -> None:
    if not (math.isfinite(s.rho) and math.isfinite(s.u) and math.isfinite(s.p)):
        raise ValueError(f"{name} state must be finite, got {s}")
    if s.rho <= 0.0 or s.p <= 0.0:
        raise ValueError(f"{name} state needs rho > 0 and p > 0, got {s}")


def _check_gamma(gamma: float) -> None:
    if not (math.isfinite(gamma) and gamma > 1.0):
        raise ValueError(f"gamma must be > 1, got {gamma}")


def _sound_speed(s: State, gamma: float) -> float:
    return math.sqrt(gamma * s.p / s.rho)


def _pressure_function(p: float, s: State, gamma: float) -> tuple[float, float]:
    """f_K(p) and its derivative f_K'(p) for one side (Toro, eqs. 4.6-4.7, 4.37)."""
    a = _sound_speed(s, gamma)
    if p > s.p:  # shock
        big_a = 2.0 / ((gamma + 1.0) * s.rho)
        big_b = (gamma - 1.0) / (gamma + 1.0) * s.p
        q = math.sqrt(big_a / (p + big_b))
        f = (p - s.p) * q
        df = q * (1.0 - 0.5 * (p - s.p) / (p + big_b))
    else:  # rarefaction
        z = (gamma - 1.0) / (2.0 * gamma)
        ratio = p / s.p
        f = 2.0 * a / (gamma - 1.0) * (ratio ** z - 1.0)
        df = ratio ** (-(gamma + 1.0) / (2.0 * gamma)) / (s.rho * a)
    return f, df


def _check_vacuum(left: State, right: State, gamma: float) -> None:
    """Pressure positivity condition (Toro, eq. 4.40): no vacuum is generated."""
    a_l = _sound_speed(left, gamma)
    a_r = _sound_speed(right, gamma)
    du_crit = 2.0 * (a_l + a_r) / (gamma - 1.0)
    if du_crit <= right.u - left.u:
        raise ValueError(
            "initial data generate vacuum: pressure positivity condition "
            f"2(a_L + a_R)/(gamma - 1) = {du_crit:.6g} <= u_R - u_L = {right.u - left.u:.6g}")


def star_state(left: State, right: State, gamma: float, tol: float = 1e-12) -> tuple[float, float]:
    """``(p_star, u_star)`` by Newton-Raphson on Toro's pressure function (Section 4.3), to a relative
    change below ``tol``; ValueError when the data generate vacuum."""
    _check_state(left, "left")
    _check_state(right, "right")
    _check_gamma(gamma)
    if not tol > 0.0:
        raise ValueError(f"tol must be > 0, got {tol}")
    _check_vacuum(left, right, gamma)

    a_l = _sound_speed(left, gamma)
    a_r = _sound_speed(right, gamma)
    du = right.u - left.u
    z = (gamma - 1.0) / (2.0 * gamma)

    # two-rarefaction guess (Toro, eq. 4.46): exact when both waves are rarefactions
    num = a_l + a_r - 0.5 * (gamma - 1.0) * du
    den = a_l / left.p ** z + a_r / right.p ** z
    p = (num / den) ** (1.0 / z)

    converged = False
    for _ in range(200):
        f_l, df_l = _pressure_function(p, left, gamma)
        f_r, df_r = _pressure_function(p, right, gamma)
        p_new = p - (f_l + f_r + du) / (df_l + df_r)
        if p_new <= 0.0:
            # f is monotone increasing and concave; keep the iterate positive
            p_new = 0.5 * p
        change = 2.0 * abs(p_new - p) / (p_new + p)
        p = p_new
        if change < tol:
            converged = True
            break
    if not converged:
        raise RuntimeError("Newton iteration for p_star did not converge")

    f_l, _ = _pressure_function(p, left, gamma)
    f_r, _ = _pressure_function(p, right, gamma)
    u = 0.5 * (left.u + right.u) + 0.5 * (f_r - f_l)
    return p, u


def _star_density(s: State, p_star: float, gamma: float) -> float:
    """Density behind the wave that separates state ``s`` from the star region."""
    ratio = p_star / s.p
    if p_star > s.p:  # shock: Rankine-Hugoniot (Toro, eqs. 4.50, 4.57)
        g = (gamma - 1.0) / (gamma + 1.0)
        return float(s.rho * (ratio + g) / (g * ratio + 1.0))
    return float(s.rho * ratio ** (1.0 / gamma))  # isentropic (Toro, eqs. 4.53, 4.60)


def _shock_speed(s: State, p_star: float, gamma: float, sign: float) -> float:
    """Shock speed; ``sign`` = -1 for the left wave, +1 for the right (Toro, eqs. 4.52, 4.59)."""
    a = _sound_speed(s, gamma)
    q = math.sqrt((gamma + 1.0) / (2.0 * gamma) * p_star / s.p + (gamma - 1.0) / (2.0 * gamma))
    return s.u + sign * a * q


def _fan_speeds(s: State, p_star: float, u_star: float, gamma: float, sign: float) -> tuple[float, float]:
    """(head, tail) speeds of a rarefaction; ``sign`` = -1 left, +1 right (Toro, eqs. 4.55, 4.62)."""
    a = _sound_speed(s, gamma)
    a_star = a * (p_star / s.p) ** ((gamma - 1.0) / (2.0 * gamma))
    return s.u + sign * a, u_star + sign * a_star


def wave_positions(left: State, right: State, gamma: float, t: float,
                   x0: float = 0.0) -> dict[str, float | None]:
    """Wave locations at time ``t`` (contact, heads/tails of fans, shocks; None where absent) and the
    star-region state."""
    if not (math.isfinite(t) and t >= 0.0):
        raise ValueError(f"t must be >= 0, got {t}")
    p_star, u_star = star_state(left, right, gamma)
    out: dict[str, float | None] = {
        "contact": x0 + u_star * t,
        "p_star": p_star,
        "u_star": u_star,
        "rho_star_left": _star_density(left, p_star, gamma),
        "rho_star_right": _star_density(right, p_star, gamma),
    }
    for side, s, sign in (("left", left, -1.0), ("right", right, 1.0)):
        if p_star > s.p:
            out[f"{side}_shock"] = x0 + _shock_speed(s, p_star, gamma, sign) * t
            out[f"{side}_head"] = None
            out[f"{side}_tail"] = None
        else:
            head, tail = _fan_speeds(s, p_star, u_star, gamma, sign)
            out[f"{side}_shock"] = None
            out[f"{side}_head"] = x0 + head * t
            out[f"{side}_tail"] = x0 + tail * t
    return out


def _sample_side(s: State, p_star: float, u_star: float, gamma: float, speed: np.ndarray,
                 sign: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One side of the contact (sign -1 left, +1 right) at similarity speeds ``speed``."""
    n = speed.shape
    rho = np.empty(n)
    u = np.empty(n)
    p = np.empty(n)
    rho_star = _star_density(s, p_star, gamma)
    if p_star > s.p:
        w = _shock_speed(s, p_star, gamma, sign)
        outside = sign * (speed - w) >= 0.0
        rho[outside], u[outside], p[outside] = s.rho, s.u, s.p
        inside = ~outside
        rho[inside], u[inside], p[inside] = rho_star, u_star, p_star
        return rho, u, p

    head, tail = _fan_speeds(s, p_star, u_star, gamma, sign)
    outside = sign * (speed - head) >= 0.0
    star = sign * (speed - tail) <= 0.0
    star &= ~outside
    fan = ~(outside | star)
    rho[outside], u[outside], p[outside] = s.rho, s.u, s.p
    rho[star], u[star], p[star] = rho_star, u_star, p_star
    if np.any(fan):
        a = _sound_speed(s, gamma)
        sf = speed[fan]
        # Toro, eqs. 4.56 (left, sign = -1) and 4.63 (right, sign = +1)
        c = 2.0 / (gamma + 1.0) - sign * (gamma - 1.0) / ((gamma + 1.0) * a) * (s.u - sf)
        rho[fan] = s.rho * c ** (2.0 / (gamma - 1.0))
        u[fan] = 2.0 / (gamma + 1.0) * (-sign * a + 0.5 * (gamma - 1.0) * s.u + sf)
        p[fan] = s.p * c ** (2.0 * gamma / (gamma - 1.0))
    return rho, u, p


def sample(left: State, right: State, gamma: float, x: np.ndarray | float, t: float,
           x0: float = 0.0) -> dict[str, np.ndarray]:
    """Exact ``rho``, ``u``, ``p`` and ``e`` at positions ``x``, time ``t > 0`` (diaphragm at ``x0``); on a
    discontinuity the outer side for the waves and the left star state at the contact."""
    if not (math.isfinite(t) and t > 0.0):
        raise ValueError(f"t must be > 0, got {t}")
    p_star, u_star = star_state(left, right, gamma)
    xa = np.asarray(x, dtype=float)
    speed = ((xa - x0) / t).ravel()

    rho = np.empty(speed.shape)
    u = np.empty(speed.shape)
    p = np.empty(speed.shape)
    on_left = speed <= u_star
    for mask, s, sign in ((on_left, left, -1.0), (~on_left, right, 1.0)):
        if np.any(mask):
            r_k, u_k, p_k = _sample_side(s, p_star, u_star, gamma, speed[mask], sign)
            rho[mask], u[mask], p[mask] = r_k, u_k, p_k

    shape = xa.shape
    out = {"rho": rho.reshape(shape), "u": u.reshape(shape), "p": p.reshape(shape)}
    out["e"] = out["p"] / ((gamma - 1.0) * out["rho"])
    return out
