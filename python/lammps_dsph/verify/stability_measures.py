"""The measures of the stability table: each run's common row and the cases' physics."""

from __future__ import annotations

import math
import re

import numpy as np

from .. import schemes
from ..dumps import Frame
from ..runs import Run

Metrics = dict[str, object]

BASE_COLUMNS = ("step", "dt", "energy_error", "min_rho_rel", "n_fallback", "K", "U")

# the schemes of the table (names of examples/common/in.schemes)
SCHEMES: tuple[str, ...] = ("sph_contact", "dsph_contact", "dsph_trace", "dsph_mcorr", "dsph")


def scheme_label(run: Run) -> str:
    return schemes.load().label(run.scheme)


def title(run: Run) -> str:
    """'<variant>, <scheme label>': the run's name in tables, figures and results.json."""
    return f"{run.label}, {scheme_label(run)}"


def plate_period_theory(length: float = 0.2, thickness: float = 0.02, rho: float = 1000.0,
                        young: float = 2.0e6, poisson: float = 0.3975, kl: float = 1.875) -> float:
    """First-mode period of a clamped-free plate (Euler-Bernoulli, E/(1-nu^2), k L = 1.875; Gray, Monaghan
    & Swift 2001, Section 6.1)."""
    k = kl / length
    omega2 = young * thickness ** 2 * k ** 4 / (12.0 * rho * (1.0 - poisson ** 2))
    return 2.0 * math.pi / math.sqrt(omega2)


def zero_crossings(t: np.ndarray, y: np.ndarray, t_after: float = 0.0) -> list[tuple[float, int]]:
    """Times (linear interpolation) and directions (+1 up, -1 down) where y changes sign, t > t_after."""
    out: list[tuple[float, int]] = []
    for k in range(len(y) - 1):
        if t[k] <= t_after:
            continue
        if (y[k] < 0.0 <= y[k + 1]) or (y[k] > 0.0 >= y[k + 1]):
            frac = y[k] / (y[k] - y[k + 1])
            out.append((float(t[k] + frac * (t[k + 1] - t[k])), 1 if y[k + 1] > y[k] else -1))
    return out


def oscillation_period(t: np.ndarray, y: np.ndarray) -> float:
    """Period of y(t) that starts at y = 0 moving up: time of the first upward zero
    crossing after the first downward one (one full cycle); nan if not reached."""
    crossings = zero_crossings(t, y, t_after=float(t[min(5, len(t) - 1)]))
    downs = [c for c, d in crossings if d < 0]
    ups = [c for c, d in crossings if d > 0 and downs and c > downs[0]]
    return ups[0] if ups else float("nan")


def nearest_neighbour_distances(x: np.ndarray, y: np.ndarray, z: np.ndarray | None = None,
                                chunk: int = 2048) -> np.ndarray:
    """Distance from each particle to its nearest other particle (brute force, chunked)."""
    pts = np.stack([x, y] + ([z] if z is not None else []), axis=1)
    out = np.empty(len(pts))
    for s in range(0, len(pts), chunk):
        d2 = np.sum((pts[s:s + chunk, None, :] - pts[None, :, :]) ** 2, axis=2)
        idx = np.arange(s, min(s + chunk, len(pts)))
        d2[idx - s, idx] = np.inf
        out[s:s + chunk] = np.sqrt(np.min(d2, axis=1))
    return out


def spacing_ratios(frame: Frame, dx: float) -> tuple[float, float]:
    """(min, max) nearest-neighbour distance within a type / dx: < 0.5 clumping, > 1.5 a torn-off particle."""
    lo, hi = np.inf, 0.0
    for t in np.unique(frame["type"]):
        sel = frame["type"] == t
        if np.count_nonzero(sel) < 2:
            continue
        d = nearest_neighbour_distances(frame["x"][sel], frame["y"][sel]) / dx
        lo, hi = min(lo, float(np.min(d))), max(hi, float(np.max(d)))
    return float(lo), hi


def encloses_its_centre(x: np.ndarray, y: np.ndarray, cell: float) -> bool:
    """True when a ring's particles still close around their centroid: the centroid's empty cell is not
    reached from outside through 4-connected empty cells."""
    if len(x) < 3:
        return False
    ix = np.floor((x - x.min()) / cell).astype(int) + 1
    iy = np.floor((y - y.min()) / cell).astype(int) + 1
    full = np.zeros((ix.max() + 2, iy.max() + 2), dtype=bool)
    full[ix, iy] = True
    cx = int(np.floor((x.mean() - x.min()) / cell)) + 1
    cy = int(np.floor((y.mean() - y.min()) / cell)) + 1
    if full[cx, cy]:
        return False
    outside = np.zeros_like(full)
    stack = [(0, 0)]
    outside[0, 0] = True
    nx, ny = full.shape
    while stack:
        i, j = stack.pop()
        for a, b in ((i + 1, j), (i - 1, j), (i, j + 1), (i, j - 1)):
            if 0 <= a < nx and 0 <= b < ny and not full[a, b] and not outside[a, b]:
                outside[a, b] = True
                stack.append((a, b))
    return not bool(outside[cx, cy])


def closed_rings(frame: Frame, dx: float) -> int:
    """How many of the frame's bodies (atom types) close around their centroid
    (encloses_its_centre, cell 1.2 dx)."""
    return sum(encloses_its_centre(frame["x"][frame["type"] == t], frame["y"][frame["type"] == t], 1.2 * dx)
               for t in np.unique(frame["type"]))


def sim_time(run: Run) -> np.ndarray:
    """Simulated time at each history row (the sum of the time steps before it)."""
    return np.cumsum(np.concatenate([[0.0], run.history["dt"][:-1]]))


def short_error(error: str) -> str:
    """The ERROR line without the source location and the generic advice."""
    text = error.replace("ERROR on proc 0:", "ERROR:")
    for cut in (" (src/", "; the run is unstable", ": the run is unstable", "Abort("):
        if cut in text:
            text = text.split(cut)[0]
    return re.sub(r"(-?\d+\.\d{3})\d+", r"\1", text).strip()


def stop_step(row: Metrics) -> str:
    """The step named in the ERROR, else the last step of the history."""
    found = re.search(r"step (\d+)", str(row.get("error", "")))
    return found.group(1) if found else str(row.get("steps", "?"))


def stop_kind(error: str) -> str:
    """Which guard rail stopped a run."""
    if "fell below dtmin" in error:
        return "time step below dtmin"
    if "rhomin" in error:
        return "density below rhomin"
    if "more than h" in error or "moved" in error:
        return "atom moved more than h"
    if "not finite" in error or "nan" in error.lower():
        return "non-finite state"
    return error[:60] or "unknown"


def table_row(run: Run) -> Metrics:
    """The common metrics of the table: status, energy drift, min rho/rho0, fallbacks, dt range."""
    h = run.history
    row: Metrics = {"completed": run.completed, "wall_time_s": round(run.wall_time, 2)}
    if not run.completed:
        row["error"] = short_error(run.error)
    if h and "energy_error" in h:
        finite = np.isfinite(h["energy_error"])
        row["steps"] = int(h["step"][-1])
        row["energy_drift"] = float(h["energy_error"][finite][-1]) if finite.any() else float("nan")
        row["max_abs_energy_error"] = float(np.max(np.abs(h["energy_error"][finite]))) if finite.any() else float("nan")
        row["min_rho_rel"] = float(np.nanmin(h["min_rho_rel"]))
        row["max_fallbacks"] = int(np.nanmax(h["n_fallback"]))
        row["dt_min"] = float(np.nanmin(h["dt"]))
        row["dt_max"] = float(np.nanmax(h["dt"]))
    return row
