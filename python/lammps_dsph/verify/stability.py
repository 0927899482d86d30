"""Numerical stability on stiff and extreme cases: the stability table.

Every case is a deck under ``examples/<case>/in.<case>`` that writes, into
``-var out DIR``, ``history.txt`` (fix ave/time: step, dt, energy error of compute
sph/solid/conservation, min rho/rho0, number of atoms on the correction-matrix
fallback, K, U, then case columns), ``final.dump`` and, for some cases,
``frames.dump``.  This module sets the variables of each case x variant x scheme,
runs the deck (runs.run_deck, one run at a time) and tabulates; the figures are in
lammps_dsph.stability_plots.  A run that stops with an ERROR (or times out) is a row
of the table, not an exception.

    python -m lammps_dsph stability [--quick] [--out DIR]      # DIR/stability.md
    python -m lammps_dsph stability --examples                 # full profile; writes
        examples/<case>/results.json, the figures and reference/log.*.ref
"""

from __future__ import annotations

import argparse
import json
import math
import os
import pathlib
import re
import tempfile
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from .. import schemes
from ..dumps import Frame
from ..runs import Run, run_deck
from ..session import repo_root
from .progress import Progress
from .reflogs import reference_log, reference_log_name, slug

BASE_COLUMNS = ("step", "dt", "energy_error", "min_rho_rel", "n_fallback", "K", "U")

# the schemes of the table (names of examples/common/in.schemes)
SCHEMES: tuple[str, ...] = ("sph_contact", "dsph_contact", "dsph_trace", "dsph_mcorr", "dsph")

Metrics = dict[str, object]


def examples_dir() -> pathlib.Path:
    return pathlib.Path(repo_root()) / "examples"


def scheme_label(run: Run) -> str:
    return schemes.load().label(run.scheme)


def title(run: Run) -> str:
    """'<variant>, <scheme label>': the run's name in tables, figures and results.json."""
    return f"{run.label}, {scheme_label(run)}"


# ------------------------------------------------------------------ physics helpers


def plate_period_theory(length: float = 0.2, thickness: float = 0.02, rho: float = 1000.0,
                        young: float = 2.0e6, poisson: float = 0.3975, kl: float = 1.875) -> float:
    """First-mode period of a clamped-free plate (Euler-Bernoulli, plate modulus
    E/(1-nu^2)): omega^2 = E H^2 k^4 / (12 rho (1 - nu^2)), k L = 1.875
    (Gray, Monaghan & Swift 2001, Section 6.1: 0.254 s for their plate)."""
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
    """(min, max) over particles of the nearest-neighbour distance within the same
    type, in units of the initial spacing: < 0.5 means clumping (tensile
    instability), > 1.5 an opening (a particle torn off its body)."""
    lo, hi = np.inf, 0.0
    for t in np.unique(frame["type"]):
        sel = frame["type"] == t
        if np.count_nonzero(sel) < 2:
            continue
        d = nearest_neighbour_distances(frame["x"][sel], frame["y"][sel]) / dx
        lo, hi = min(lo, float(np.min(d))), max(hi, float(np.max(d)))
    return float(lo), hi


def encloses_its_centre(x: np.ndarray, y: np.ndarray, cell: float) -> bool:
    """True when the particles of a ring-shaped body still close around their centroid:
    on a grid of the given cell size, the empty cell of the centroid is not reached
    from outside through 4-connected empty cells.  A ring cracked through its wall (an
    opening wider than about a cell) is open, whatever its nearest-neighbour spacing."""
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


# ------------------------------------------------------------------ variants and runs


@dataclass(frozen=True)
class Variant:
    """One run of a case deck: the case variant label, the scheme and the deck variables."""

    case: str
    label: str
    scheme: str
    variables: tuple[tuple[str, str], ...]

    @property
    def name(self) -> str:
        return f"{slug(self.label)}.{self.scheme}"

    def deck_variables(self) -> dict[str, str]:
        return {**dict(self.variables), "scheme": self.scheme}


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


@dataclass
class Case:
    name: str
    title: str
    extra_columns: tuple[str, ...]
    variants: Callable[[bool], list[Variant]]
    metrics: Callable[[Run], Metrics]
    seconds: tuple[float, float]   # expected seconds per run (quick, full), for the time left
    timeout: float = 900.0
    results: str = "results.json"  # the file of the example folder the table's runs go to
    energy_conserved: bool = True  # False: K + sum m e is not conserved (external work, U unused)

    @property
    def deck(self) -> pathlib.Path:
        return examples_dir() / self.name / f"in.{self.name}"

    @property
    def figure(self) -> str:
        """The figure's file in the example folder: <case>.png, or named as the results file."""
        return f"{self.name}.png" if self.results == "results.json" else self.results.replace(".json", ".png")


def run_variant(case: Case, variant: Variant, out_dir: pathlib.Path, timeout: float | None = None) -> Run:
    """One variant of a case; a stopped, crashed or timed-out run is reported in the Run."""
    return run_deck(case.deck, variant.deck_variables(), out_dir=out_dir, label=variant.label,
                    history=BASE_COLUMNS + case.extra_columns, timeout=timeout or case.timeout)


def _variants(case: str, labels: dict[str, dict[str, str]], common: dict[str, str]) -> list[Variant]:
    return [Variant(case, label, scheme, tuple(sorted({**common, **lv}.items())))
            for label, lv in labels.items() for scheme in SCHEMES]


# -- oscillating plate and rubber rings: without and with artificial stress


HOURGLASS = "hourglass 0.5"
HOURGLASS_SCHEMES = ("dsph",)
# epsilon of the artificial stress that keeps the 1 mm rubber rings whole with the
# corrected force and the hourglass term (0.3, Gray et al.'s value for SPH, does not;
# examples/rubber-rings/README.md)
STRONG_ASTRESS = 1.0


def _astress_variants(case: str, dx: float, tend: str) -> list[Variant]:
    """The case without and with artificial stress (epsilon 0.3, n 4, dp = dx); for the
    default scheme also with the hourglass viscosity (pair_style keyword hourglass), and
    with it and the artificial stress of epsilon STRONG_ASTRESS."""
    common = {"dx": str(dx), "tend": tend, "every": "1"}
    labels = {"no artificial stress": {"astress": ""},
              "artificial stress": {"astress": f"artificial_stress 0.3 4 {dx}"}}
    runs = _variants(case, labels, common)
    damped = {f"{label}, {HOURGLASS}": {**lv, "pairx": HOURGLASS} for label, lv in labels.items()}
    damped[f"artificial stress {STRONG_ASTRESS:g}, {HOURGLASS}"] = {
        "astress": f"artificial_stress {STRONG_ASTRESS:g} 4 {dx}", "pairx": HOURGLASS}
    runs += [v for v in _variants(case, damped, common) if v.scheme in HOURGLASS_SCHEMES]
    return runs


def plate_variants(quick: bool) -> list[Variant]:
    return _astress_variants("oscillating-plate", 0.004 if quick else 0.002, "0.4")


def _frame_spacing(run: Run, dx: float) -> tuple[float, float]:
    frames = run.frames + ([run.final] if run.final is not None else [])
    if not frames:
        return float("nan"), float("nan")
    ratios = [spacing_ratios(f, dx) for f in frames]
    return min(r[0] for r in ratios), max(r[1] for r in ratios)


def _spacing_metrics(run: Run, out: Metrics) -> Metrics:
    lo, hi = _frame_spacing(run, float(run.variables["dx"]))
    out["min_nn_spacing_ratio"], out["max_nn_spacing_ratio"] = lo, hi
    out["clumping_or_fracture"] = bool(lo < 0.5 or hi > 1.5) if np.isfinite(lo) else None
    return out


def plate_metrics(run: Run) -> Metrics:
    out: Metrics = {}
    theory = plate_period_theory()
    out["period_theory_s"] = theory
    if run.history and "ytip" in run.history:
        period = oscillation_period(sim_time(run), run.history["ytip"])
        out["period_s"] = period
        out["period_rel_error"] = (period - theory) / theory if np.isfinite(period) else float("nan")
        out["max_tip_displacement_m"] = float(np.nanmax(np.abs(run.history["ytip"])))
    return _spacing_metrics(run, out)


def rings_variants(quick: bool) -> list[Variant]:
    return _astress_variants("rubber-rings", 0.002 if quick else 0.001, "0.012")


def rings_metrics(run: Run) -> Metrics:
    out: Metrics = {}
    if run.history and "v_ring1" in run.history:
        out["ring1_velocity_start"] = float(run.history["v_ring1"][0])
        out["ring1_velocity_end"] = float(run.history["v_ring1"][-1])
    frames = run.frames + ([run.final] if run.final is not None else [])
    if frames:
        # the fewest rings still closed around their centre in any frame (2: both whole)
        out["closed_rings_min"] = min(closed_rings(f, float(run.variables["dx"])) for f in frames)
    return _spacing_metrics(run, out)


# -- stiff contrast


def stiff_variants(quick: bool) -> list[Variant]:
    if quick:
        common = {"dx": "0.002", "nsx": "5", "nsy": "5", "nwx": "30", "nwy": "15", "every": "1"}
    else:
        common = {"dx": "0.001", "every": "1"}
    labels = {"h = 1.2 dx": {"hfac": "1.2"}, "h = 2.0 dx": {"hfac": "2.0"}, "h = 1.0 dx": {"hfac": "1.0"},
              "h = 1.2 dx, random 0.2 dx": {"hfac": "1.2", "jitter": "0.2"}}
    return _variants("stiff-contrast", labels, common)


def stiff_metrics(run: Run) -> Metrics:
    out: Metrics = {}
    h = run.history
    if h and "v_steel" in h:
        out["steel_velocity_end"] = float(h["v_steel"][-1])
        out["steel_lowest_y_end_m"] = float(h["y_steel"][-1])
        out["max_water_pressure_Pa"] = float(np.nanmax(h["p_water_max"]))
    # 1D acoustic estimate of the impact pressure: Z_s Z_w v / (Z_s + Z_w) (shock speeds ignored)
    zs, zw = 7830 * 4570.0, 1000 * 1480.0
    out["acoustic_interface_pressure_Pa"] = zs * zw * 200.0 / (zs + zw)
    return out


# -- Whipple shield

WHIPPLE_V = 6700.0
WHIPPLE_FAILURE = "failure johnson-cook -0.77 1.45 -0.47 0.0 1.6"
WHIPPLE_FAILURE_SCHEMES = ("sph_contact", "dsph")


def whipple_variants(quick: bool) -> list[Variant]:
    labels = {"2D plane strain": {"dim": "2", "dx": "0.0005" if quick else "0.0002"}}
    if not quick:
        labels["3D coarse"] = {"dim": "3", "dx": "0.0008", "W": "0.03"}
    runs = _variants("whipple-shield", labels, {"every": "1"})
    # the same shots with Johnson-Cook ductile failure of both bodies (6061-T6), for the
    # debris cloud with and without failure: SPH and the default only
    failed = {f"{label}, JC failure": {**lv, "failure": WHIPPLE_FAILURE} for label, lv in labels.items()}
    runs += [v for v in _variants("whipple-shield", failed, {"every": "1"})
             if v.scheme in WHIPPLE_FAILURE_SCHEMES]
    return runs


def whipple_metrics(run: Run) -> Metrics:
    """Debris cloud behind the plate: particles with x > t (the plate's rear face);
    length = max x - t, width = the extent in y; the front speed = max vx."""
    out: Metrics = {}
    f = run.final
    if f is None:
        return out
    thick = float(run.variables.get("t", 0.0022))
    behind = f["x"] > thick
    if not behind.any():
        return out
    length = float(np.max(f["x"][behind]) - thick)
    width = float(np.max(f["y"][behind]) - np.min(f["y"][behind]))
    out["cloud_length_m"] = length
    out["cloud_width_m"] = width
    out["cloud_length_over_width"] = length / width
    out["front_velocity_over_impact"] = float(np.max(f["vx"][behind]) / WHIPPLE_V)
    out["n_particles_in_cloud"] = int(np.count_nonzero(behind))
    out["time_s"] = float(np.sum(run.history["dt"][:-1])) if run.history else float("nan")
    return out


# -- degenerate configurations

DEGENERATE = ("isolated", "row", "farside", "atrest", "images")


def degenerate_variants(quick: bool) -> list[Variant]:
    return _variants("degenerate", {c: {"config": c} for c in DEGENERATE}, {"nsteps": "200", "every": "1"})


def degenerate_metrics(run: Run) -> Metrics:
    f = run.final
    if f is None:
        return {}
    finite = all(np.all(np.isfinite(f[k])) for k in f)
    return {"all_finite": bool(finite), "max_speed": float(np.max(np.hypot(f["vx"], f["vy"])))}


# -- loaded contacts left alone: the two-type stack at rest under 300 MPa, and a steel
# block resting on an aluminium slab under gravity (10^5 steps, 2D and 3D)

LONG_STEPS = 100000
QUICK_STEPS = 10000
LONG_LOAD_SCHEMES = ("sph_contact", "dsph_contact", "dsph")    # 10^5 steps each: SPH, contact, default


def stack_variants(quick: bool) -> list[Variant]:
    steps = str(QUICK_STEPS if quick else LONG_STEPS)
    labels = {"2D, Cu | Cu, 300 MPa": {"dim": "2"},
              "3D, Cu | Cu, 300 MPa": {"dim": "3", "ncol": "10", "nrow": "4"}}
    return [v for v in _variants("interface-lattice", labels, {"nsteps": steps, "every": "100" if quick else "500"})
            if v.scheme in LONG_LOAD_SCHEMES]


def stack_metrics(run: Run) -> Metrics:
    """The largest speed (exact: 0; the perturbation is 1.5e-14 m/s) and its growth rate
    per dx/c_L (interface_lattice.growth_rate)."""
    from .interface_lattice import growth_rate

    h = run.history
    found = re.search(r"^STACK dx/cl ([-+0-9.eE]+)", run.text, re.M)
    if not h or "vmax" not in h or not found:
        return {}
    return {"vmax_peak": float(np.nanmax(h["vmax"])), "vmax_end": float(h["vmax"][-1]),
            "growth_per_dx_over_cl": growth_rate(h["time"], h["vmax"], float(found.group(1)))}


def block_variants(quick: bool) -> list[Variant]:
    common = {"nsteps": str(QUICK_STEPS if quick else LONG_STEPS), "ramp": str(2000 if quick else 20000),
              "every": "100" if quick else "500"}
    labels = {"2D": {"dim": "2"}, "3D": {"dim": "3", "nslab": "12", "nblock": "4"}}
    return [v for v in _variants("resting-block", labels, common) if v.scheme in LONG_LOAD_SCHEMES]


def block_metrics(run: Run) -> Metrics:
    """The kinetic energy after gravity is ramped in: its largest value over the last
    fifth of the run over that over the first fifth after the ramp (< 1: it decays)."""
    h = run.history
    if not h or "K" not in h:
        return {}
    ramp = float(run.variables.get("ramp", 20000))
    after = h["step"] >= ramp
    k = h["K"][after]
    if len(k) < 10:
        return {}
    fifth = max(1, len(k) // 5)
    return {"kinetic_ratio_late_to_early": float(np.max(k[-fifth:]) / np.max(k[:fifth])),
            "kinetic_end_J": float(k[-1]), "vmax_end": float(h["vmax"][-1])}


CASES: dict[str, Case] = {c.name: c for c in (
    Case("oscillating-plate", "Oscillating plate (Gray et al. 2001)", ("ytip",), plate_variants, plate_metrics,
         (3.0, 18.0)),
    Case("stiff-contrast", "Steel onto water: impedance and density contrast, h/dx, disorder",
         ("v_steel", "y_steel", "p_water_max"), stiff_variants, stiff_metrics, (0.4, 2.0)),
    Case("rubber-rings", "Colliding rubber rings (Gray et al. 2001)", ("v_ring1", "v_ring2"), rings_variants,
         rings_metrics, (2.5, 11.0)),
    Case("whipple-shield", "Whipple shield, Al onto Al at 6.7 km/s", ("x_front", "v_projectile"),
         whipple_variants, whipple_metrics, (2.0, 4.0), timeout=1800.0),
    Case("degenerate", "Degenerate configurations", (), degenerate_variants, degenerate_metrics, (0.2, 0.2),
         timeout=120.0),
    Case("interface-lattice", "A compressed two-type stack at rest (10^5 steps)", ("time", "vmax"),
         stack_variants, stack_metrics, (5.0, 45.0), results="stability.json", energy_conserved=False),
    Case("resting-block", "Steel block resting on an aluminium slab under gravity (10^5 steps)",
         ("time", "vmax", "K_block"), block_variants, block_metrics, (5.0, 50.0), energy_conserved=False),
)}


# ------------------------------------------------------------------ driving


def costs(quick: bool, names: Sequence[str] | None = None) -> list[float]:
    """Expected seconds of every run of the table, in the order they are run."""
    out: list[float] = []
    for name in names or list(CASES):
        case = CASES[name]
        out += [case.seconds[0 if quick else 1]] * len(case.variants(quick))
    return out


def run_case(case: Case, quick: bool, work: pathlib.Path, progress: Progress) -> list[Run]:
    runs = []
    for v in case.variants(quick):
        progress.step(f"{case.name}: {v.label}, {schemes.load().label(v.scheme)}")
        r = run_variant(case, v, work / case.name / v.name)
        progress.note(f"{'completed' if r.completed else 'STOPPED: ' + short_error(r.error)} ({r.wall_time:.1f} s)")
        runs.append(r)
    return runs


Row = tuple[Case, Run, Metrics, Metrics]


def evaluate(quick: bool, work: pathlib.Path, progress: Progress,
             names: Sequence[str] | None = None) -> dict[str, list[Row]]:
    """Run the cases; per case the (case, run, table row, case metrics) of each variant."""
    results = {}
    for name in names or list(CASES):
        case = CASES[name]
        results[name] = [(case, r, table_row(r), case.metrics(r)) for r in run_case(case, quick, work, progress)]
    return results


def _fmt(value: object, spec: str = ".2e") -> str:
    if value is None:
        return "–"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, (int, np.integer)):
        return str(value)
    if isinstance(value, float):
        return "nan" if not np.isfinite(value) else format(value, spec)
    return str(value)


def _num(m: Metrics, key: str) -> float:
    value = m.get(key)
    return float(value) if isinstance(value, (int, float)) and not isinstance(value, bool) else float("nan")


def case_note(case: Case, m: Metrics) -> str:
    """The case-specific column of the table."""
    spacing = (f"nn spacing {_num(m, 'min_nn_spacing_ratio'):.2f}-{_num(m, 'max_nn_spacing_ratio'):.2f} dx"
               if np.isfinite(_num(m, "min_nn_spacing_ratio")) else "")
    if case.name == "oscillating-plate":
        parts = []
        if np.isfinite(_num(m, "period_s")):
            parts.append(f"period {_num(m, 'period_s'):.4f} s ({100 * _num(m, 'period_rel_error'):+.1f} % vs "
                         f"{_num(m, 'period_theory_s'):.3f})")
        return "; ".join(parts + ([spacing] if spacing else []))
    if case.name == "rubber-rings":
        if not spacing:
            return ""
        if "ring1_velocity_end" in m:
            spacing += (f"; ring vx {_num(m, 'ring1_velocity_start'):.2f} → "
                        f"{_num(m, 'ring1_velocity_end'):.2f} m/s")
        return spacing
    if case.name == "stiff-contrast" and "steel_velocity_end" in m:
        return (f"steel vy {_num(m, 'steel_velocity_end'):.1f} m/s; max water p "
                f"{_num(m, 'max_water_pressure_Pa') / 1e6:.0f} MPa")
    if case.name == "whipple-shield" and "cloud_length_m" in m:
        return (f"cloud L {1e3 * _num(m, 'cloud_length_m'):.1f} mm, W {1e3 * _num(m, 'cloud_width_m'):.1f} mm, "
                f"front {_num(m, 'front_velocity_over_impact'):.2f} v0")
    if case.name == "degenerate" and "all_finite" in m:
        return "finite" if m["all_finite"] else "NaN"
    if case.name == "interface-lattice" and "vmax_peak" in m:
        return (f"max \\|v\\| {_num(m, 'vmax_peak'):.1e} m/s, growth {_num(m, 'growth_per_dx_over_cl'):+.4f} "
                f"per dx/c_L")
    if case.name == "resting-block" and "kinetic_ratio_late_to_early" in m:
        return (f"K late/early {_num(m, 'kinetic_ratio_late_to_early'):.2f}, "
                f"max \\|v\\| end {_num(m, 'vmax_end'):.1e} m/s")
    return ""


def markdown_table(rows: Sequence[Row]) -> str:
    head = ("| case | variant | scheme | result | energy drift | min ρ/ρ₀ | max fallbacks | dt min (s) | "
            "dt max (s) | case metric |\n|---|---|---|---|---|---|---|---|---|---|\n")
    lines = []
    for case, run, row, m in rows:
        status = "completed" if row["completed"] else f"stopped: `{row.get('error', '')}`"
        drift = _fmt(row.get('energy_drift')) if case.energy_conserved else "n/a"
        lines.append(f"| {case.name} | {run.label} | {scheme_label(run)} | {status} | "
                     f"{drift} | {_fmt(row.get('min_rho_rel'), '.3f')} | "
                     f"{_fmt(row.get('max_fallbacks'))} | {_fmt(row.get('dt_min'))} | {_fmt(row.get('dt_max'))} | "
                     f"{case_note(case, m)} |")
    return head + "\n".join(lines) + "\n"


def summary_sentences(rows: Sequence[Row]) -> str:
    """A few sentences from the numbers: per case, which scheme completed and with what drift."""
    out = []
    for name in CASES:
        sel = [(r, row, m) for c, r, row, m in rows if c.name == name]
        if not sel:
            continue
        parts, verdict = [], []
        for scheme in SCHEMES:
            label = schemes.load().label(scheme)
            mine = [(r, row, m) for r, row, m in sel if r.scheme == scheme]
            if not mine:
                continue
            ok = [(r, row, m) for r, row, m in mine if row["completed"]]
            failed = [(r, row) for r, row, m in mine if not row["completed"]]
            drift = [abs(_num(row, "energy_drift")) for r, row, m in ok
                     if "energy_drift" in row and CASES[name].energy_conserved]
            text = f"{label} completed {len(ok)} of {len(mine)}"
            if drift:
                rho = min(_num(row, "min_rho_rel") for r, row, m in ok)
                text += f" (largest |energy drift| {max(drift):.1e}, min ρ/ρ₀ {rho:.2f})"
            broken = [r.label for r, row, m in ok if m.get("clumping_or_fracture")]
            if broken:
                text += f", completed but clumped or fractured: {', '.join(broken)}"
            if failed:
                text += ", stopped: " + ", ".join(
                    f"{r.label} at step {stop_step(row)} ({stop_kind(str(row.get('error', '')))})"
                    for r, row in failed)
            parts.append(text)
            if len(ok) == len(mine) and not broken:
                verdict.append(label)
        stable = (" Stable in every variant with " + " and ".join(verdict) + "." if verdict
                  else " No scheme is stable in every variant.")
        out.append(f"- **{name}**: " + "; ".join(parts) + "." + stable)
    return "\n".join(out) + "\n"


def scheme_sentence() -> str:
    """What each scheme of the table is, from examples/common/in.schemes."""
    table = schemes.load()
    return "; ".join(f"{table.label(s)} = `{table[s].keywords or 'the package defaults'}`" for s in SCHEMES)


def stability_section(quick: bool, outdir: pathlib.Path, progress: Progress) -> str:
    """Run every case x scheme (the caller has planned ``costs(quick)`` into progress),
    write the figures into outdir and return the markdown section "## Stability"."""
    start = progress.elapsed()
    with tempfile.TemporaryDirectory(prefix="dsph-stability-") as work:
        # the runs' raw output (dumps, logs) is read into memory and then discarded
        results = evaluate(quick, pathlib.Path(work), progress)
    return section_from_results(quick, results, outdir, progress, progress.elapsed() - start)


def section_from_results(quick: bool, results: dict[str, list[Row]], outdir: pathlib.Path,
                         progress: Progress, elapsed: float) -> str:
    """The markdown section "## Stability" of evaluated cases, its figures into outdir."""
    from .stability_plots import FIGURES, summary_figure

    outdir = pathlib.Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    rows = [x for v in results.values() for x in v]
    figures = []
    for name, items in results.items():
        fig = outdir / f"stability-{name}.png"
        try:
            FIGURES[name]([r for _, r, _, _ in items], fig)
            figures.append(fig.name)
        except Exception as exc:  # a figure must not hide the table
            progress.note(f"figure {fig.name} failed: {exc}")
    summary_figure(rows, outdir / "stability-energy.png")
    profile = "quick (coarse, short variants)" if quick else "full (the example resolutions)"
    text = ["## Stability", "",
            f"Profile: {profile}; {len(rows)} runs, {elapsed:.0f} s on this machine, one run at a time. "
            f"Schemes (examples/common/in.schemes): {scheme_sentence()}; every other keyword is that of the deck "
            "(`examples/<case>/in.<case>`). Energy drift = "
            "the final relative total-energy error of `compute sph/solid/conservation` (K + U, U = Σ m e); "
            "min ρ/ρ₀ over all atoms and steps; max fallbacks = the largest number of atoms on the "
            "correction-matrix fallback in one step; dt from `fix sph/solid/dt` (cfl 0.3). Nearest-neighbour "
            "(nn) spacing is the min and max over particles of the distance to the nearest particle of the "
            "same body, in initial spacings, over the dumped frames (< 0.5 clumping, > 1.5 a torn-off particle).",
            "", markdown_table(rows), "What the numbers say:", "", summary_sentences(rows),
            "![energy error per run](stability-energy.png)", ""]
    text += [f"![{f}]({f})" for f in figures]
    return "\n".join(text) + "\n"


def work_dir() -> pathlib.Path:
    return pathlib.Path(os.environ.get("DSPH_STABILITY_WORK", "/tmp/dsph-stability"))


def write_examples(progress: Progress, names: Sequence[str] | None = None) -> None:
    """Full profile: each example folder's results.json, figure and reference logs
    (the caller has planned ``costs(False, names)``)."""
    write_examples_from(evaluate(False, work_dir(), progress, names))


def write_examples_from(results: dict[str, list[Row]]) -> None:
    """Each evaluated case's example folder: results.json, figure and reference logs."""
    from .stability_plots import FIGURES

    for name, items in results.items():
        folder = examples_dir() / name
        case = CASES[name]
        data: dict[str, object] = {"case": case.title, "profile": "full",
                                   "command": f"python -m lammps_dsph stability --examples --case {name}",
                                   "schemes": {s: schemes.load()[s].keywords for s in SCHEMES}}
        variants: dict[str, object] = {}
        refdir = folder / "reference"
        for old in list(refdir.glob(f"log.{name}.*.ref")) + list(refdir.glob(f"log.*.{name}.*.g++.*")):
            old.unlink()
        refdir.mkdir(exist_ok=True)
        for _, run, row, m in items:
            variants[title(run)] = {"variables": dict(run.variables), **row, **m}
            refname = reference_log_name(run.text or "", f"{name}.{slug(run.label)}.{run.scheme}")
            (refdir / refname).write_text(reference_log(run.text, keep_rows=12) if run.text else "(no log)\n")
        data["variants"] = variants
        old_results = folder / case.results
        if old_results.exists() and "period_convergence" in json.loads(old_results.read_text()):
            data["period_convergence"] = json.loads(old_results.read_text())["period_convergence"]
        old_results.write_text(json.dumps(data, indent=2, default=_json_default) + "\n")
        FIGURES[name]([r for _, r, _, _ in items], folder / case.figure)


PLATE_CONVERGENCE_DX = (0.004, 0.002, 0.001)


def plate_convergence(progress: Progress, dxs: Sequence[float] = PLATE_CONVERGENCE_DX,
                      tend: str = "0.36", names: Sequence[str] = ("sph_contact", "dsph")) -> dict[str, object]:
    """The plate's period against plate theory at several spacings, for each scheme with the
    artificial stress of Gray et al. (the variants that complete): written into
    examples/oscillating-plate/results.json as "period_convergence", keyed by scheme
    name (the series of other schemes already there are kept)."""
    from .stability_plots import plate_convergence_figure

    case = CASES["oscillating-plate"]
    path = examples_dir() / case.name / "results.json"
    data = json.loads(path.read_text())
    series: dict[str, list[Metrics]] = dict(data.get("period_convergence", {}).get("series", {}))
    progress.plan([case.seconds[1] * (0.002 / dx) ** 3 for _ in names for dx in dxs])
    for scheme in names:
        series[scheme] = []
        for dx in dxs:
            v = Variant(case.name, f"artificial stress, dx {dx * 1e3:g} mm", scheme,
                        tuple(sorted({"dx": str(dx), "tend": tend, "every": "1",
                                      "astress": f"artificial_stress 0.3 4 {dx}"}.items())))
            progress.step(f"plate convergence: {v.label}, {schemes.load().label(scheme)}")
            run = run_variant(case, v, work_dir() / "plate-convergence" / v.name)
            row: Metrics = {"dx_m": dx, "particles_across": round(0.02 / dx), **table_row(run),
                            **plate_metrics(run)}
            progress.note(f"period {_num(row, 'period_s'):.4f} s ({run.wall_time:.0f} s)")
            series[scheme].append(row)
    out: dict[str, object] = {"command": "python -m lammps_dsph stability --plate-convergence",
                              "period_theory_s": plate_period_theory(), "tend_s": float(tend), "series": series}
    data["period_convergence"] = out
    path.write_text(json.dumps(data, indent=2, default=_json_default) + "\n")
    plate_convergence_figure(out, examples_dir() / case.name / "period-convergence.png")
    return out


def _json_default(value: object) -> object:
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating):
        return float(value)
    if isinstance(value, np.bool_):
        return bool(value)
    return str(value)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--quick", action="store_true", help="small/short variants (a few minutes)")
    parser.add_argument("--out", default="report", help="folder for stability.md and the figures")
    parser.add_argument("--examples", action="store_true",
                        help="full profile into the example folders (results.json, figures, reference logs)")
    parser.add_argument("--case", action="append", choices=list(CASES), help="only these cases (with --examples)")
    parser.add_argument("--plate-convergence", action="store_true",
                        help="the plate's period at dx 4, 2, 1 mm (examples/oscillating-plate/results.json)")
    parser.add_argument("--scheme", action="append", choices=list(SCHEMES),
                        help="with --plate-convergence: only these schemes (the other series are kept)")


def job(args: argparse.Namespace) -> int:
    progress = Progress("stability")
    if args.plate_convergence:
        plate_convergence(progress, names=args.scheme or ("sph_contact", "dsph"))
        return 0
    if args.examples:
        progress.plan(costs(False, args.case))
        write_examples(progress, args.case)
        return 0
    out = pathlib.Path(args.out)
    progress.plan(costs(args.quick))
    text = stability_section(args.quick, out, progress)
    (out / "stability.md").write_text(text)
    print(f"wrote {out / 'stability.md'}")
    return 0
