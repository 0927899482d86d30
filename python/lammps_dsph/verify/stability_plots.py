"""The figures of the stability table (lammps_dsph.verify.stability): one per case, the
energy error of every run, and the plate's period convergence."""

from __future__ import annotations

import pathlib
import textwrap
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from ..dumps import Frame
from ..runs import Run
from .common import decorate, pyplot, save
from .stability_cases import Row
from .stability_measures import SCHEMES, plate_period_theory, short_error, sim_time, title


def _snapshot(ax: Any, frame: Frame, text: str, scale: float = 1e3, s: float = 3.0) -> None:
    colors = np.where(frame["type"] == 1, "tab:blue", "tab:orange")
    ax.scatter(frame["x"] * scale, frame["y"] * scale, s=s, c=colors, linewidths=0)
    ax.set_aspect("equal")
    ax.set_title(textwrap.fill(text, 44), fontsize=7)
    ax.tick_params(labelsize=7)


def _last_frame(run: Run) -> Frame | None:
    if run.final is not None:
        return run.final
    return run.frames[-1] if run.frames else None


def _status(run: Run) -> str:
    return "completed" if run.completed else "STOPPED"


def plate_figure(runs: Sequence[Run], path: pathlib.Path) -> None:
    ncol = len(SCHEMES)
    nrow = 1 + (len(runs) + ncol - 1) // ncol
    fig = pyplot().figure(figsize=(3.4 * ncol, 2.6 * nrow + 1.0), constrained_layout=True)
    gs = fig.add_gridspec(nrow, ncol)
    ax = fig.add_subplot(gs[0, :])
    theory = plate_period_theory()
    for r in runs:
        if r.history and "ytip" in r.history:
            ax.plot(sim_time(r), r.history["ytip"] * 1e3, label=f"{title(r)} ({_status(r)})")
    tt = np.linspace(0, 0.4, 400)
    amp = max((float(np.nanmax(np.abs(r.history["ytip"]))) for r in runs if r.history and r.completed), default=0.0)
    ax.plot(tt, amp * 1e3 * np.sin(2 * np.pi * tt / theory), "k:", label=f"sine with theory period {theory:.3f} s")
    decorate(ax, "time (s)", "tip displacement (mm)", grid="")
    ax.set_ylim(-40, 40)
    ax.legend(fontsize=7, ncol=2)
    ax.grid(alpha=0.3)
    for k, r in enumerate(runs):
        axk = fig.add_subplot(gs[1 + k // ncol, k % ncol])
        f = _last_frame(r)
        if f is not None:
            when = "end" if r.completed else f"last frame, step {f.step}"
            _snapshot(axk, f, f"{title(r)}: {_status(r)} ({when})")
            axk.set_xlim(-15, 215)
            axk.set_ylim(-50, 70)
    fig.suptitle("Oscillating plate (Gray et al. 2001), 2D plane strain; positions in mm", fontsize=10)
    save(fig, path)


def rings_figure(runs: Sequence[Run], path: pathlib.Path) -> None:
    ncol = len(SCHEMES)
    nsnap = (len(runs) + ncol - 1) // ncol
    fig = pyplot().figure(figsize=(3.2 * ncol, 2.6 * (nsnap + 1) + 0.6), constrained_layout=True)
    gs = fig.add_gridspec(nsnap + 1, ncol)
    vel_ax = fig.add_subplot(gs[nsnap, : ncol // 2])
    err_ax = fig.add_subplot(gs[nsnap, ncol // 2:])
    for k, r in enumerate(runs):
        ax = fig.add_subplot(gs[k // ncol, k % ncol])
        f = _last_frame(r)
        if f is not None:
            _snapshot(ax, f, f"{title(r)}: {_status(r)} (step {f.step})", s=2.0)
            ax.set_xlim(-100, 100)
            ax.set_ylim(-60, 60)
    for r in runs:
        if r.history and "v_ring1" in r.history:
            t = sim_time(r)
            vel_ax.plot(t * 1e3, r.history["v_ring1"], label=title(r))
            err_ax.semilogy(t * 1e3, np.abs(r.history["energy_error"]) + 1e-16, label=title(r))
    vel_ax.set_xlabel("time (ms)")
    vel_ax.set_ylabel("left ring mean vx (m/s)")
    vel_ax.legend(fontsize=6, ncol=2)
    decorate(err_ax, "time (ms)", "|energy error|", grid="")
    err_ax.set_ylim(1e-7, 1e3)
    fig.suptitle("Colliding rubber rings (Gray et al. 2001), 2D plane strain; positions in mm", fontsize=10)
    save(fig, path)


def _grid(runs: Sequence[Run], width: float, height: float, extra: float = 0.0) -> tuple[Any, Any]:
    """A figure of one panel per run, a column per scheme of the table."""
    ncol = len(SCHEMES)
    nrow = max(1, (len(runs) + ncol - 1) // ncol)
    fig, axes = pyplot().subplots(nrow, ncol, figsize=(width * ncol, height * nrow + extra),
                                  constrained_layout=True, squeeze=False)
    return fig, axes


def stiff_figure(runs: Sequence[Run], path: pathlib.Path) -> None:
    ncol = len(SCHEMES)
    fig, axes = _grid(runs, 3.3, 2.6, 0.4)
    for k, r in enumerate(runs):
        f = _last_frame(r)
        if f is not None:
            _snapshot(axes[k // ncol, k % ncol], f, f"{title(r)}: {_status(r)}", s=2.0)
    fig.suptitle("Steel (blue) onto water (orange) at 200 m/s, t = 100 µs; positions in mm", fontsize=10)
    save(fig, path)


def whipple_figure(runs: Sequence[Run], path: pathlib.Path) -> None:
    fig, axes = _grid(runs, 4.0, 4.0)
    for ax in axes.flat[len(runs):]:
        ax.set_axis_off()
    for ax, r in zip(axes.flat, runs):
        f = _last_frame(r)
        if f is None:
            step = int(r.history["step"][-1]) if r.history else 0
            err = short_error(r.error)
            ax.text(0.5, 0.5, f"{title(r)}\nstopped at step {step}:\n{err[:70]}\n{err[70:140]}",
                    ha="center", va="center", fontsize=7, transform=ax.transAxes)
            ax.set_axis_off()
            continue
        three = r.variables.get("dim") == "3"
        g = f.select(np.abs(f["z"]) < 1.5 * float(r.variables["dx"])) if three else f
        _snapshot(ax, g, f"{title(r)}: {_status(r)}" + (" (slab |z| < 1.5 dx)" if three else ""),
                  s=1.5 if not three else 4.0)
        ax.set_xlim(-15, 75)
        ax.set_ylim(-35, 35)
        ax.set_xlabel("x (mm)")
    fig.suptitle("Aluminium projectile (blue) through a 2.2 mm aluminium plate (orange) at 6.7 km/s", fontsize=10)
    save(fig, path)


def degenerate_figure(runs: Sequence[Run], path: pathlib.Path) -> None:
    fig, ax = pyplot().subplots(figsize=(6.5, 3.6), constrained_layout=True)
    for r in runs:
        if r.history:
            ax.semilogy(r.history["step"], np.abs(r.history["energy_error"]) + 1e-17, label=title(r))
    ax.set_xlabel("step")
    ax.set_ylabel("|energy error| (+1e-17)")
    ax.legend(fontsize=6, ncol=2)
    ax.grid(alpha=0.3)
    save(fig, path)


def _history_figure(column: str, ylabel: str) -> Callable[[Sequence[Run], pathlib.Path], None]:
    """A history column of every run against the step, on a log scale (the long loads)."""
    def figure(runs: Sequence[Run], path: pathlib.Path) -> None:
        fig, ax = pyplot().subplots(figsize=(6.5, 3.6), constrained_layout=True)
        for r in runs:
            if r.history and column in r.history:
                ax.semilogy(r.history["step"], np.abs(r.history[column]) + 1e-30, label=title(r))
        decorate(ax, "step", ylabel, legend=6)
        save(fig, path)
    return figure


FIGURES: dict[str, Callable[[Sequence[Run], pathlib.Path], None]] = {
    "oscillating-plate": plate_figure, "rubber-rings": rings_figure, "stiff-contrast": stiff_figure,
    "whipple-shield": whipple_figure, "degenerate": degenerate_figure,
    "interface-lattice": _history_figure("vmax", "largest speed (m/s)"),
    "resting-block": _history_figure("K", "kinetic energy (J, per m in 2D)")}


def summary_figure(rows: Sequence[Row], path: pathlib.Path) -> None:
    fig, ax = pyplot().subplots(figsize=(9, 0.22 * len(rows) + 1.5), constrained_layout=True)
    labels, values, colors = [], [], []
    for case, run, row, _ in rows:
        labels.append(f"{case.name}: {title(run)}")
        d = row.get("max_abs_energy_error", float("nan"))
        values.append(d if isinstance(d, float) and np.isfinite(d) and d > 0 else 1e-16)
        colors.append("tab:green" if row["completed"] else "tab:red")
    y = np.arange(len(rows))
    ax.barh(y, values, color=colors)
    ax.set_xscale("log")
    ax.set_yticks(y)
    ax.set_yticklabels(labels, fontsize=6)
    ax.invert_yaxis()
    ax.set_xlabel("max |energy error| over the run (green: completed, red: stopped with an ERROR)")
    save(fig, path)


def plate_convergence_figure(data: Mapping[str, Any], path: pathlib.Path) -> None:
    """Relative period error against the spacing, log-log, one line per scheme."""
    from .. import schemes

    table = schemes.load()
    fig, ax = pyplot().subplots(figsize=(5.5, 3.8), constrained_layout=True)
    for scheme, rows in data["series"].items():
        pts = [(r["dx_m"] * 1e3, abs(r["period_rel_error"])) for r in rows
               if np.isfinite(r.get("period_rel_error", float("nan")))]
        if pts:
            ax.loglog(*zip(*pts), "o-", label=table.label(scheme) if scheme in table else scheme)
    decorate(ax, "particle spacing dx (mm)", f"|period - {data['period_theory_s']:.4f} s| / theory",
             "Oscillating plate with artificial stress: period error", legend=8, grid="both", fontsize=9)
    save(fig, path)
