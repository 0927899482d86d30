"""A free spinning elastic disk (examples/spinning-disk): the drift of energy and angular momentum (exact:
conserved) per scheme, with resolution and time-step series of the default."""

from __future__ import annotations

import argparse
import math
import os
from collections.abc import Sequence
from dataclasses import asdict, dataclass

import numpy as np

from ..runs import Run, run_deck
from .common import Variant, deck_path, decorate, example_dir, pyplot, save, write_json

HISTORY = ("step", "time", "energy_error", "angmom_error", "momentum", "rmax")
R_DISK = 0.01      # m, the deck's radius
V_RIM = 100.0      # m/s


VARIANTS = (Variant("default"), Variant("uncorrected_force", pairx="momentum_correction no"), Variant("sph", "sph"))
TITLES = {"default": "default (corrected force, bounded B)",
          "uncorrected_force": "DSPH estimates, uncorrected force", "sph": "SPH estimates and force"}


@dataclass
class DiskRun:
    variant: str
    n: int                 # R / dx
    cfl: float
    turns: float
    completed: bool
    error: str
    steps: int
    atoms: int
    loop_time_s: float
    energy_error_max: float
    energy_error_final: float
    angmom_error_max: float
    angmom_error_final: float


def run_disk(variant: Variant, n: int = 20, cfl: float = 0.3, turns: float = 0.2,
             out_dir: str | None = None) -> tuple[DiskRun, Run]:
    """One run of the deck (R/dx = n) and its drifts."""
    variables = {**variant.deck_variables(), "dx": R_DISK / n, "cfl": cfl, "turns": turns,
                 "every": max(1, 5 * n // 20)}
    run = run_deck(deck_path("spinning-disk"), variables, out_dir=out_dir, label=f"{variant.label} n={n} cfl={cfl}",
                   history=HISTORY)
    h = run.history
    done = run.completed and "energy_error" in h and len(h["energy_error"]) > 0
    e, a = (h["energy_error"], h["angmom_error"]) if done else (np.array([math.nan]), np.array([math.nan]))
    return DiskRun(variant=variant.label, n=n, cfl=cfl, turns=turns, completed=done, error=run.error,
                   steps=run.steps, atoms=run.atoms, loop_time_s=round(run.loop_time, 3),
                   energy_error_max=float(np.max(np.abs(e))), energy_error_final=float(e[-1]),
                   angmom_error_max=float(np.max(np.abs(a))), angmom_error_final=float(a[-1])), run


def _figure(histories: Sequence[tuple[str, Run]], path: str) -> None:
    fig, axes = pyplot().subplots(1, 2, figsize=(10, 4))
    for label, run in histories:
        h = run.history
        if not run.completed or "time" not in h:
            continue
        turns = h["time"] * V_RIM / R_DISK / (2 * math.pi)
        axes[0].semilogy(turns, np.abs(h["energy_error"]) + 1e-18, label=label)
        axes[1].semilogy(turns, np.abs(h["angmom_error"]) + 1e-18, label=label)
    for ax, ylabel in zip(axes, ("|E - E0| / E0", "|L - L0| / |L0|")):
        decorate(ax, "revolutions", ylabel, grid="both")
    axes[0].legend(fontsize=8)
    fig.suptitle("Free spinning steel disk, R/dx = 20, CFL 0.3")
    fig.tight_layout()
    save(fig, path, 120)


def _table(runs: Sequence[DiskRun]) -> list[str]:
    lines = ["| variant | R/dx | CFL | steps | max energy error | final energy error | max angmom error | "
             "loop time (s) |", "|---|---|---|---|---|---|---|---|"]
    for r in runs:
        status = "" if r.completed else f" (stopped: {r.error})"
        lines.append(f"| {r.variant}{status} | {r.n} | {r.cfl} | {r.steps} | {r.energy_error_max:.2e} | "
                     f"{r.energy_error_final:.2e} | {r.angmom_error_max:.2e} | {r.loop_time_s:.1f} |")
    return lines


def measure(outdir: str, quick: bool = False) -> dict[str, object]:
    """The variants at R/dx = 20, then the default's resolution and time-step series;
    writes results.json and spinning-disk.png into outdir and returns the results."""
    turns = 0.05 if quick else 0.2
    runs: list[DiskRun] = []
    histories: list[tuple[str, Run]] = []
    for v in VARIANTS:
        r, run = run_disk(v, 20, 0.3, turns, out_dir=os.path.join(outdir, "out", v.label))
        runs.append(r)
        histories.append((TITLES[v.label], run))
    series = [(10, 0.3), (40, 0.3), (20, 0.15), (20, 0.075)] if not quick else [(10, 0.3), (20, 0.15)]
    for n, cfl in series:
        runs.append(run_disk(VARIANTS[0], n, cfl, turns)[0])
    _figure(histories, os.path.join(outdir, "spinning-disk.png"))
    results: dict[str, object] = {"turns": turns, "runs": [asdict(r) for r in runs]}
    write_json(os.path.join(outdir, "results.json"), results)
    print("\n".join(_table(runs)))
    return results


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", default=str(example_dir("spinning-disk")))
    parser.add_argument("--quick", action="store_true", help="short runs (0.05 revolutions)")


def job(args: argparse.Namespace) -> int:
    os.makedirs(args.out, exist_ok=True)
    measure(args.out, quick=args.quick)
    return 0
