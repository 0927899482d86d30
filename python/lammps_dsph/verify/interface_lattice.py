"""A loaded contact at rest (examples/interface-lattice): the growth rate of round-off or of one lattice
mode at a compressed interface between two types; exact answer: nothing moves."""

from __future__ import annotations

import argparse
import math
import os
import re
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict, dataclass, field

import numpy as np

from ..runs import run_deck
from .common import Variant, deck_path, example_dir, write_json

HISTORY = ("step", "dt", "energy_error", "min_rho_rel", "n_fallback", "K", "U", "time", "vmax")
LINEAR_LIMIT = 1e-6     # m/s: the fit ends where the largest speed first reaches it


# the deck's variables an option (a Variant) may set: the viscosity keywords, and
# bonded 1 for pair_coeff 1 2 interface continuous (one body, no contact)
DEFAULT_VISC = "viscosity 0.5 0.5 0.1"
NO_VISC = {"visc": ""}


@dataclass(frozen=True)
class Load:
    """The two materials and the uniform pressure (Pa, > 0 compression) of the stack."""

    name: str
    mat2: str = "copper"
    pressure: float = 3e8
    pairx: str = ""           # keywords the load needs (tension: interface_tension yes)
    dim: int = 2
    ncol: int = 40            # columns of each type, and rows (in 3D also the depth)
    nrow: int = 8


@dataclass(frozen=True)
class Perturbation:
    """The noise (velocity create, every mode) or one mode u_comp = a cos(pi (kx i + ky j))."""

    name: str
    kx: float = -1.0          # < 0: the noise
    ky: float = 0.0
    comp: str = "y"

    def variables(self) -> dict[str, object]:
        if self.kx < 0.0:
            return {"mode": 0}
        return {"mode": 1, "kx": self.kx, "ky": self.ky, "comp": self.comp}


@dataclass
class StackRun:
    option: str
    load: str
    perturbation: str
    cfl: float
    adaptive: bool
    nsteps: int
    completed: bool
    error: str
    growth: float             # rate of the largest speed per dx/c_L (0: neutral, < 0: damped)
    vmax_end: float           # m/s, the largest speed at the end
    vmax_peak: float          # m/s, the largest speed of the run
    history: dict[str, list[float]] = field(default_factory=dict)


NOISE = Perturbation("noise")
MODES = (NOISE, Perturbation("(0, 1) u_x", 0.0, 1.0, "x"), Perturbation("(0, 1) u_y", 0.0, 1.0, "y"),
         Perturbation("(1, 0) u_x", 1.0, 0.0, "x"), Perturbation("(1, 0) u_y", 1.0, 0.0, "y"),
         Perturbation("(1, 1) u_x", 1.0, 1.0, "x"), Perturbation("(0.5, 0.5) u_y", 0.5, 0.5, "y"))
OPTIONS = (
    Variant("default"),
    Variant("default, interface_strain same (the default until 2026-12-24)", pairx="interface_strain same"),
    Variant("interface contact", "dsph_contact"),
    Variant("interface paper", "dsph_paper_interface"),
    Variant("SPH estimates, riemann interface", pairx="scheme density sph scheme strain sph momentum_correction no"),
    Variant("SPH (paper interface)", "sph"),
    Variant("SPH, contact interface", "sph_contact"),
    Variant("CSPM (paper interface)", "cspm"),
    Variant("paper's DSPH", "paper_dsph"),
    Variant("paper's SPH", "paper_sph"),
    Variant("default, momentum_correction no", pairx="momentum_correction no"),
    Variant("default, reconstruction no", pairx="reconstruction no"),
    Variant("default, no viscosity", variables=NO_VISC),
    Variant("default, no viscosity, one body (types bonded)", variables={**NO_VISC, "bonded": 1}),
    Variant("default, hourglass 0.5", pairx="hourglass 0.5"),
)
LOADS = (
    Load("Cu | Cu, 300 MPa"),
    Load("Cu | Cu, 1 GPa", pressure=1e9),
    Load("Cu | Al, 300 MPa", mat2="aluminium"),
    Load("Cu | Cu, 0 MPa", pressure=0.0),
    Load("Cu | Cu, -300 MPa, interface_tension yes", pressure=-3e8, pairx="interface_tension yes"),
)


def growth_rate(time: np.ndarray, vmax: np.ndarray, dx_cl: float, limit: float = LINEAR_LIMIT) -> float:
    """Exponential rate of the largest speed per dx/c_L: the log ratio of its maxima over the last and the first
    fifth of the linear part of the run (up to ``limit``), over the time between their middles."""
    above = np.nonzero(~(vmax < limit))[0]    # (a non-finite speed counts as above)
    end = int(above[0]) + 1 if len(above) else len(time)
    t, v = time[:end] / dx_cl, np.where(np.isfinite(vmax[:end]), vmax[:end], limit)
    if end < 10:
        return math.nan
    k = max(2, end // 5)
    early, late = v[1:1 + k], v[end - k:end]   # (row 0 is the start: no speed yet with a mode)
    if not (early.max() > 0.0 and late.max() > 0.0):
        return math.nan
    span = 0.5 * (t[end - k] + t[end - 1]) - 0.5 * (t[1] + t[k])
    return float(math.log(late.max() / early.max()) / span)


def run_stack(option: Variant, load: Load, perturbation: Perturbation = NOISE, nsteps: int = 20000,
              cfl: float = 0.3, adaptive: bool = False, nprocs: int = 1, every: int = 50,
              variables: dict[str, object] | None = None) -> StackRun:
    """One run of the deck and its growth rate."""
    values: dict[str, object] = {"visc": DEFAULT_VISC, "bonded": 0, **option.deck_variables(),
                                 "pairx": f"{option.pairx} {load.pairx}".strip(), "mat2": load.mat2,
                                 "pressure": load.pressure, "dim": load.dim, "ncol": load.ncol, "nrow": load.nrow,
                                 "nsteps": nsteps, "cfl": cfl, "adaptive": int(adaptive), "every": every,
                                 **perturbation.variables(), **(variables or {})}
    run = run_deck(deck_path("interface-lattice"), values, history=HISTORY, nprocs=nprocs,
                   label=f"{option.label} | {load.name} | {perturbation.name}")
    h = run.history
    found = re.search(r"^STACK dx/cl ([-+0-9.eE]+)", run.text, re.M)
    out = StackRun(option=option.label, load=load.name, perturbation=perturbation.name, cfl=cfl, adaptive=adaptive,
                   nsteps=nsteps, completed=run.completed, error=run.error, growth=math.nan, vmax_end=math.nan,
                   vmax_peak=math.nan)
    if found and h.get("step") is not None and len(h["step"]):
        out.growth = growth_rate(np.asarray(h["time"]), np.asarray(h["vmax"]), float(found.group(1)))
        out.vmax_end, out.vmax_peak = float(h["vmax"][-1]), float(np.max(h["vmax"]))
        out.history = {k: [float(x) for x in h[k]] for k in ("step", "vmax")}
    return out


def cell(r: StackRun) -> str:
    """A table cell: the rate, and the largest speed at the end (the run's outcome)."""
    rate = "–" if math.isnan(r.growth) else f"{r.growth:+.4f}"
    end = "stopped" if not r.completed else f"{r.vmax_end:.0e}"
    return f"{rate} ({end})"


def table(runs: Sequence[StackRun], rows: Sequence[str], columns: Sequence[str], row_of: str,
          column_of: str, title: str) -> list[str]:
    lines = [f"| {title} | " + " | ".join(columns) + " |", "|---|" + "---|" * len(columns)]
    for row in rows:
        cells = []
        for col in columns:
            hit = [r for r in runs if getattr(r, row_of) == row and getattr(r, column_of) == col]
            cells.append(cell(hit[0]) if hit else "–")
        lines.append(f"| {row} | " + " | ".join(cells) + " |")
    return lines


def _map(jobs: Sequence[tuple[object, ...]], workers: int) -> list[StackRun]:
    with ThreadPoolExecutor(max_workers=workers) as pool:
        return list(pool.map(lambda a: run_stack(*a), jobs))


def measure(outdir: str, nsteps: int = 12000, workers: int = 2, long_steps: int = 100000) -> dict[str, object]:
    """The tables of the README: every option on every load (the noise), the default's
    and the former default's modes, the time-step series and the long runs."""
    out: dict[str, object] = {"nsteps": nsteps}
    loads = _map([(o, ld, NOISE, nsteps) for o in OPTIONS for ld in LOADS], workers)
    default, former = OPTIONS[0], OPTIONS[1]
    modes = _map([(o, LOADS[0], m, nsteps) for o in (default, former) for m in MODES[1:]], workers)
    steps = _map([(o, LOADS[0], NOISE, round(nsteps * 0.3 / c), c) for o in (default, former)
                  for c in (0.3, 0.15, 0.075)], workers)
    adaptive = _map([(default, ld, NOISE, nsteps, c, True) for ld in LOADS[:3] for c in (0.3, 1.0)], workers)
    long_loads = (LOADS[0], LOADS[1], LOADS[2], Load("Cu | Cu, 300 MPa, 3D", dim=3, ncol=20, nrow=4))
    longs = _map([(o, ld, NOISE, long_steps, 0.3, False, 1, 500)
                  for o in (default, OPTIONS[2]) for ld in long_loads], workers)
    out.update(loads=[asdict(r) for r in loads], modes=[asdict(r) for r in modes],
               time_steps=[asdict(r) for r in steps], adaptive=[asdict(r) for r in adaptive],
               long=[asdict(r) for r in longs])
    write_json(os.path.join(outdir, "results.json"), out)
    print("\nEvery option on every load (noise), growth rate per dx/c_L (largest speed at the end, m/s):")
    print("\n".join(table(loads, [o.label for o in OPTIONS], [ld.name for ld in LOADS], "option", "load", "option")))
    print("\nOne mode at a time, Cu | Cu 300 MPa:")
    print("\n".join(table(modes, [default.label, former.label], [m.name for m in MODES[1:]], "option",
                          "perturbation", "option")))
    for r in steps + adaptive:
        print(f"{r.option} | {r.load} | cfl {r.cfl}{' fix sph/solid/dt' if r.adaptive else ''}: {cell(r)}")
    for r in longs:
        print(f"long: {r.option} | {r.load} | {r.nsteps} steps: {cell(r)}, peak {r.vmax_peak:.2e} m/s")
    return out


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", default=str(example_dir("interface-lattice")))
    parser.add_argument("--steps", type=int, default=12000, help="steps of each run of the tables")
    parser.add_argument("--workers", type=int, default=2, help="runs at a time")
    parser.add_argument("--long-steps", type=int, default=100000, help="steps of the long runs")


def job(args: argparse.Namespace) -> int:
    os.makedirs(args.out, exist_ok=True)
    measure(args.out, nsteps=args.steps, workers=args.workers, long_steps=args.long_steps)
    return 0
