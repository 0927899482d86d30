"""Error against run time: the rows of the report's problems, their convergence slopes,
Pareto fronts, tables, summaries and figures (lammps_dsph.verify.report)."""

from __future__ import annotations

import os
import statistics
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Protocol, TypeVar

import numpy as np

from .common import decorate, pyplot, save

FLOOR = 1e-16        # an error of exactly 0 is plotted at this value
PEERS = ("smd/ulsph (MACHDYN)",)
SHORT_RUN = 0.5      # s: runs whose time is below this are repeated by ``timed``
REPEATS = 3


@dataclass
class Row:
    """One run of a problem: its errors against the exact answer and its time."""

    problem: str
    scheme: str
    n: int
    particles: int
    steps: int
    wall_time: float
    errors: dict[str, float]
    completed: bool = True
    note: str = ""
    history: dict[str, list[float]] = field(default_factory=dict)
    spacing: float = float("nan")
    repeats: int = 1


def failed_row(problem: str, scheme: str, n: int, particles: int, error: str, spacing: float = float("nan")) -> Row:
    return Row(problem, scheme, n, particles, 0, 0.0, {}, False, " ".join(error.split())[:140] or "failed",
               spacing=spacing)


@dataclass
class Problem:
    name: str
    title: str
    errors: list[str]
    intro: str
    spacing_label: str = "particle spacing"
    history_label: str = ""
    history_xlabel: str = ""


def slope(ns: Sequence[float], errs: Sequence[float], spacing: Sequence[float] | None = None) -> float:
    """Least-squares slope of log(error) against log(spacing) (spacing = 1/n by default)."""
    n, e = np.asarray(ns, float), np.asarray(errs, float)
    dx = 1.0 / n if spacing is None else np.asarray(spacing, float)
    ok = np.isfinite(e) & (e > 0) & np.isfinite(dx)
    if ok.sum() < 2:
        return float("nan")
    return float(np.polyfit(np.log(dx[ok]), np.log(e[ok]), 1)[0])


def _spacing(r: Row) -> float:
    return r.spacing if np.isfinite(r.spacing) else 1.0 / r.n


def schemes_of(rows: Sequence[Row], problem: str) -> list[str]:
    """The schemes of a problem in the order their rows were made."""
    return list(dict.fromkeys(r.scheme for r in rows if r.problem == problem))


def series(rows: Sequence[Row], problem: str, error: str) -> dict[str, list[Row]]:
    out: dict[str, list[Row]] = {}
    for scheme in schemes_of(rows, problem):
        rs = [r for r in rows if r.problem == problem and r.scheme == scheme and r.completed and error in r.errors]
        if rs:
            out[scheme] = sorted(rs, key=lambda r: r.n)
    return out


def figures(rows: Sequence[Row], problem: str, error: str, folder: str, spec: Problem | None = None) -> list[str]:
    """Work-precision and convergence figures of one error, and the error history of each scheme's finest run."""
    plt = pyplot()
    names = []
    fig, axes = plt.subplots(1, 2, figsize=(11, 4), constrained_layout=True)
    for scheme, rs in series(rows, problem, error).items():
        style = "s--" if scheme in PEERS else "o-"
        t = [max(r.wall_time, 1e-4) for r in rs]
        e = [max(r.errors[error], FLOOR) for r in rs]
        axes[0].loglog(t, e, style, label=scheme)
        for r, ti, ei in zip(rs, t, e):
            axes[0].annotate(str(r.n), (ti, ei), fontsize=7, textcoords="offset points", xytext=(3, 3))
        dx = [_spacing(r) for r in rs]
        axes[1].loglog(dx, e, style, label=f"{scheme} (slope {slope([r.n for r in rs], e, dx):.2f})")
    for ax, xlabel, title in ((axes[0], "run time (s)", f"{problem}: work-precision (labels: resolution)"),
                              (axes[1], spec.spacing_label if spec else "particle spacing",
                               f"{problem}: convergence (exact 0 plotted at {FLOOR:g})")):
        decorate(ax, xlabel, f"{error.replace('_', ' ')} error", title, legend=7, grid="both", fontsize=9)
    name = f"{problem}-{error}.png"
    save(fig, os.path.join(folder, name))
    names.append(name)
    hist = [r for r in rows if r.problem == problem and r.history and r.completed]
    if hist:
        fig, ax = plt.subplots(figsize=(6.5, 3.8), constrained_layout=True)
        for scheme in dict.fromkeys(r.scheme for r in hist):
            finest = max((r for r in hist if r.scheme == scheme), key=lambda r: r.n)
            ax.semilogy(finest.history["t"], np.maximum(finest.history["error"], FLOOR),
                        "--" if scheme in PEERS else "-", label=f"{scheme}, n={finest.n}")
        decorate(ax, spec.history_xlabel if spec and spec.history_xlabel else "simulated time t / (2L/c_L)",
                 spec.history_label if spec and spec.history_label else "|striker mean velocity - exact| / v",
                 f"{problem}: error against simulated time", legend=7, fontsize=9)
        name = f"{problem}-history.png"
        save(fig, os.path.join(folder, name))
        names.append(name)
    return names


def pareto(rows: Sequence[Row], problem: str, error: str) -> list[str]:
    """Schemes with a run that no other scheme beats in both error and time."""
    pts = [(r.wall_time, r.errors[error], r.scheme) for r in rows
           if r.problem == problem and r.completed and error in r.errors and np.isfinite(r.errors[error])]
    best = {s for t, e, s in pts if not any(t2 <= t and e2 < e for t2, e2, _ in pts)}
    return [s for s in schemes_of(rows, problem) if s in best]


def problem_summary(rows: Sequence[Row], spec: Problem) -> str:
    """From the numbers, per error: the Pareto-best schemes, the most accurate run at the
    finest resolution, and whether a DSPH variant wins against SPH."""
    lines = [f"**{spec.name}**:"]
    lines += [f"  - {_error_summary(rows, spec, error)}" for error in spec.errors]
    failed = [s for s in schemes_of(rows, spec.name)
              if any(not r.completed for r in rows if r.problem == spec.name and r.scheme == s)]
    if failed:
        lines.append("  - failed runs (see the table): " + ", ".join(failed))
    return "\n".join(lines)


def _error_summary(rows: Sequence[Row], spec: Problem, error: str) -> str:
    best = pareto(rows, spec.name, error)
    fin = {s: rs[-1] for s, rs in series(rows, spec.name, error).items()}   # the finest run of each scheme
    if not fin:
        return f"{error.replace('_', ' ')}: no completed run."
    top = min(fin.values(), key=lambda r: r.errors[error])
    parts = [f"{error.replace('_', ' ')}: Pareto-best {', '.join(best) or 'none'}; "
             f"most accurate at the finest resolution {top.scheme} ({top.errors[error]:.3g}, n={top.n}, "
             f"{top.wall_time:.2f} s)"]
    dsph = [r for s, r in fin.items() if s.startswith("DSPH")]
    sph = [r for s, r in fin.items() if s.startswith("SPH")]
    if dsph and sph:
        d = min(dsph, key=lambda r: r.errors[error])
        s = min(sph, key=lambda r: r.errors[error])
        verdict = "DSPH wins" if d.errors[error] < s.errors[error] else "DSPH does not win"
        parts.append(f"{verdict}: {d.scheme} {d.errors[error]:.3g} against {s.scheme} {s.errors[error]:.3g}")
    parts += [f"{peer} {fin[peer].errors[error]:.3g} (n={fin[peer].n})" for peer in PEERS if peer in fin]
    return "; ".join(parts) + "."


def table(rows: Sequence[Row], spec: Problem) -> list[str]:
    errors = spec.errors
    lines = ["| scheme | n | particles | steps | run time (s) | " + " | ".join(errors) + " | note |",
             "|---|---|---|---|---|" + "---|" * len(errors) + "---|"]
    for r in rows:
        if r.problem != spec.name:
            continue
        errs = " | ".join(f"{r.errors[e]:.3e}" if e in r.errors else "–" for e in errors)
        rep = f" (median of {r.repeats})" if r.repeats > 1 else ""
        note = r.note if r.completed else "FAILED: " + r.note
        lines.append(f"| {r.scheme} | {r.n} | {r.particles} | {r.steps} | {r.wall_time:.3f}{rep} | {errs} | {note} |")
    for error in errors:
        slopes = []
        for scheme, rs in series(rows, spec.name, error).items():
            if all(r.errors[error] == 0.0 for r in rs):
                slopes.append(f"{scheme} exact (0 at every resolution)")
                continue
            s = slope([r.n for r in rs], [r.errors[error] for r in rs], [_spacing(r) for r in rs])
            slopes.append(f"{scheme} {s:.2f}")
        lines.append(f"\nConvergence slope of the {error.replace('_', ' ')} error in the spacing: "
                     + ("; ".join(slopes) or "–") + ".")
    return lines


class Timed(Protocol):
    """What ``timed`` needs of a run: whether it completed and its time (runs.Run, bars.BarResult)."""

    @property
    def completed(self) -> bool: ...

    @property
    def time(self) -> float: ...


R = TypeVar("R", bound=Timed)


def timed(make: Callable[[], R], short: float = SHORT_RUN, repeats: int = REPEATS) -> tuple[R, float, int]:
    """Run once, repeated up to ``repeats`` runs if shorter than ``short`` s: the first run, median time, count."""
    run = make()
    times = [run.time]
    while run.completed and times[0] < short and len(times) < repeats:
        times.append(make().time)
    return run, statistics.median(times), len(times)
