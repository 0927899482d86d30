"""The tensile instability on a periodic lattice in uniform tension (examples/tension-lattice): the growth
rate of one small mode per scheme and option; exact answer: stable."""

from __future__ import annotations

import argparse
import math
import os
from collections.abc import Sequence
from dataclasses import asdict, dataclass

import numpy as np

from ..runs import run_deck
from .common import Variant, deck_path, example_dir, write_json

HISTORY = ("step", "kinetic", "energy_error")
HFAC = 1.3              # h/dx, passed to the deck (the growth rate's unit uses it)
# the two windows of the growth rate, in steps at CFL 0.3 (scaled by 0.3/cfl, so that
# they cover the same time at any step): the kinetic energy's largest value in each,
# so that an oscillating mode's phase does not count; the slowest mode (0.2, 0)
# oscillates with a period of about 26 steps at CFL 0.3
EARLY = (50, 150)
LATE = (500, 600)
CFL = 0.3


@dataclass(frozen=True)
class Mode:
    """u_x = a cos(pi (kx i + ky j)) on lattice site (i, j): (1, 0) alternates column by column."""

    kx: float
    ky: float

    @property
    def name(self) -> str:
        return f"({self.kx:g}, {self.ky:g})"


@dataclass
class ModeRun:
    option: str
    mode: str
    strain: float
    completed: bool
    error: str
    growth: float          # amplitude growth rate per dx / c_L (0: neutral)
    kinetic_early: float   # J/m, the largest in the window EARLY
    kinetic_late: float    # J/m, the largest in the window LATE
    energy_error_max: float


DX = 0.001


def astress(eps: float) -> dict[str, str]:
    """The deck variable of Gray et al.'s artificial stress of epsilon eps (n 4, dp = dx)."""
    return {"astress": f"artificial_stress {eps:g} 4 {DX:g}"}


OPTIONS = (
    Variant("default"),
    Variant("default, artificial stress 0.3", variables=astress(0.3)),
    Variant("default, artificial stress 1.0", variables=astress(1.0)),
    Variant("default, hourglass 0.5", pairx="hourglass 0.5"),
    Variant("default, hourglass 0.5, artificial stress 0.3", pairx="hourglass 0.5", variables=astress(0.3)),
    Variant("default, hourglass 0.5, artificial stress 1.0", pairx="hourglass 0.5", variables=astress(1.0)),
    Variant("SPH", "sph"),
    Variant("SPH, artificial stress 0.3", "sph", variables=astress(0.3)),
)
MODES = (Mode(1.0, 0.0), Mode(0.5, 0.0), Mode(1.0, 1.0), Mode(0.5, 0.5), Mode(0.2, 0.0))


def window_max(steps: np.ndarray, kinetic: np.ndarray, window: tuple[int, int]) -> float:
    inside = (steps >= window[0]) & (steps <= window[1])
    return float(np.max(kinetic[inside])) if np.any(inside) else math.nan


def scaled(window: tuple[int, int], cfl: float) -> tuple[int, int]:
    return (round(window[0] * CFL / cfl), round(window[1] * CFL / cfl))


def growth_rate(steps: np.ndarray, kinetic: np.ndarray, cfl: float) -> float:
    """The amplitude's exponential rate per acoustic time dx/c_L between the windows
    EARLY and LATE (K ~ amplitude^2; one step is cfl h/c_L; 0 for a neutral mode)."""
    early, late = scaled(EARLY, cfl), scaled(LATE, cfl)
    k1, k2 = window_max(steps, kinetic, early), window_max(steps, kinetic, late)
    if not (k1 > 0.0 and k2 > 0.0):
        return math.nan
    span = 0.5 * (late[0] + late[1] - early[0] - early[1])
    return math.log(k2 / k1) / (2.0 * span * cfl * HFAC)


def run_mode(option: Variant, mode: Mode, strain: float = 1e-3, cfl: float = CFL, nx: int = 40) -> ModeRun:
    """One run of the deck (nx x nx atoms, to the end of the window LATE) and its growth rate."""
    early, late = scaled(EARLY, cfl), scaled(LATE, cfl)
    variables = {**option.deck_variables(), "strain": strain, "kx": mode.kx, "ky": mode.ky, "nsteps": late[1],
                 "cfl": cfl, "dx": DX, "hfac": HFAC, "nx": nx, "every": max(1, round(2 * CFL / cfl))}
    run = run_deck(deck_path("tension-lattice"), variables, label=f"{option.label} {mode.name} strain {strain:g}",
                   history=HISTORY)
    h = run.history
    if not (run.completed and len(h.get("step", [])) > 0):
        return ModeRun(option.label, mode.name, strain, False, run.error, *[math.nan] * 4)
    return ModeRun(option=option.label, mode=mode.name, strain=strain, completed=True, error=run.error,
                   growth=growth_rate(h["step"], h["kinetic"], cfl),
                   kinetic_early=window_max(h["step"], h["kinetic"], early),
                   kinetic_late=window_max(h["step"], h["kinetic"], late),
                   energy_error_max=float(np.max(np.abs(h["energy_error"]))))


def markdown(runs: Sequence[ModeRun], strain: float) -> list[str]:
    """Growth rate per option (rows) and mode (columns) at one strain."""
    modes = [m.name for m in MODES]
    lines = ["| option | " + " | ".join(f"mode {m}" for m in modes) + " |",
             "|---|" + "---|" * len(modes)]
    for option in OPTIONS:
        cells = []
        for m in modes:
            row = [r for r in runs if r.option == option.label and r.mode == m and r.strain == strain]
            cells.append("–" if not row else ("stopped" if not row[0].completed else f"{row[0].growth:+.3f}"))
        lines.append(f"| {option.label} | " + " | ".join(cells) + " |")
    return lines


def measure(outdir: str, strains: Sequence[float] = (1e-3, 1e-2, -1e-3)) -> list[ModeRun]:
    """Every option and mode at each strain; writes results.json and prints the tables."""
    runs = [run_mode(o, m, s) for s in strains for o in OPTIONS for m in MODES]
    write_json(os.path.join(outdir, "results.json"), {"windows": [EARLY, LATE], "runs": [asdict(r) for r in runs]})
    for s in strains:
        print(f"\nstrain {s:g} ({'tension' if s > 0 else 'compression'}): growth rate per dx/c_L")
        print("\n".join(markdown(runs, s)))
    return runs


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", default=str(example_dir("tension-lattice")))


def job(args: argparse.Namespace) -> int:
    os.makedirs(args.out, exist_ok=True)
    measure(args.out)
    return 0
