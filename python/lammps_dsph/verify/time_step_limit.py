"""The stability limit of the time step (examples/time-step-limit): omega_max of the linearised scheme
(leapfrog_limit) against runs at fixed dt around 2/omega_max, the sound-speed criterion of fix sph/solid/dt, and
with stress_diffusion the largest stable multiple of its step (bisection)."""

from __future__ import annotations

import argparse
import os
import re
import tempfile
from collections.abc import Sequence
from dataclasses import asdict, dataclass

import numpy as np

from ..runs import Run, run_deck
from .common import deck_path, example_dir, write_json
from .leapfrog_limit import largest_correction, lattice_limit, operator_max_frequency
from .reflogs import make_reference

# the deck's material and resolution (units lj)
BULK, SHEAR, H, RHO, MASS = 1.0, 0.5, 1.2, 1.0, 1.0
C_LONG = float(np.sqrt((BULK + 4.0 * SHEAR / 3.0) / RHO))
BELOW, ABOVE = 0.98, 1.02      # the runs, in units of 2/omega_max
STEPS = 600
PLAIN = 1e12                   # pair bmax for "no bound" (s = 1 unless lambda_min(A) < 1e-12)


@dataclass(frozen=True)
class ParticleSet:
    """A linear elastic particle set of the deck: dimension, lattice points per edge,
    boundary (p periodic, s free surfaces) and random displacement (in dx)."""

    name: str
    dim: int
    n: int
    bnd: str           # p: periodic, s: free surfaces
    jitter: float

    def variables(self) -> dict[str, str]:
        return {"dim": str(self.dim), "n": str(self.n), "bnd": self.bnd, "jitter": str(self.jitter)}


CASES = (
    ParticleSet("square lattice, periodic", 2, 12, "p", 0.0),
    ParticleSet("disordered (0.15 dx), periodic", 2, 12, "p", 0.15),
    ParticleSet("square block, free surfaces", 2, 12, "s", 0.0),
    ParticleSet("disordered block (0.1 dx), free surfaces", 2, 12, "s", 0.1),
    ParticleSet("cubic lattice, periodic", 3, 6, "p", 0.0),
    ParticleSet("disordered cube (0.1 dx), free surfaces", 3, 6, "s", 0.1),
)


DECK = "time-step-limit"


@dataclass
class Limit:
    case: str
    bmax: str
    atoms: int
    omega_h_over_c: float          # h omega_max / c
    dt_limit: float                # 2 / omega_max
    lambda_b_max: float            # the largest eigenvalue of B over the atoms
    criterion_cfl_limit: float     # the C of dt = C h/(c lambda_max(B)) at dt_limit
    below_completed: bool
    below_energy_ratio: float      # (K + E_el) at the end / at the start
    above_completed: bool
    above_energy_ratio: float
    above_error: str


def _printed(run: Run, key: str) -> float:
    lines = [line for line in run.text.splitlines() if line.startswith(key + " ")]
    return float(lines[-1].split()[1]) if lines else float("nan")


def positions(path: str, dim: int) -> np.ndarray:
    return np.loadtxt(path, skiprows=9)[:, 1:1 + dim]


def measure_case(case: ParticleSet, bmax: float | None) -> Limit:
    pair_bmax = PLAIN if bmax is None else bmax
    base = {**case.variables(), "bmax": str(pair_bmax)}
    with tempfile.TemporaryDirectory(prefix="dsph-dtlimit-") as out:
        probe = run_deck(deck_path(DECK), {**base, "steps": 0, "dt": 0.01}, out_dir=out,
                         require=("positions.txt",))
        if not probe.completed:
            raise RuntimeError(f"{case.name}: {probe.error}")
        x = positions(os.path.join(out, "positions.txt"), case.dim)
    box = np.full(case.dim, float(case.n)) if case.bnd == "p" else None
    ones = np.ones(len(x))
    omega = operator_max_frequency(x, box, MASS * ones, RHO * ones, H, BULK, SHEAR, bmax=bmax)
    dt = 2.0 / omega
    lam = largest_correction(x, box, (MASS / RHO) * ones, H, bmax)
    runs = [run_deck(deck_path(DECK), {**base, "steps": STEPS, "dt": f * dt}, require=())
            for f in (BELOW, ABOVE)]
    ratio = [(_printed(r, "END") / _printed(r, "START")) if r.completed else float("nan") for r in runs]
    return Limit(case.name, "2" if bmax is not None else "none", len(x), omega * H / C_LONG, dt, lam,
                 dt * C_LONG * lam / H, runs[0].completed, ratio[0], runs[1].completed, ratio[1],
                 runs[1].error)


# the stress diffusion: coefficients, sets, and the bisection of the stable multiple
KAPPAS = (0.0, 0.05, 0.3, 10.0)
DIFFUSION_CASES = (CASES[1], CASES[3], CASES[5])
MARGIN_LO, MARGIN_HI, MARGIN_ITER = 1.0, 8.0, 6


@dataclass
class Margin:
    case: str
    kappa: float
    criterion_dt: float            # fix sph/solid/dt's step at cfl 1
    stable: float                  # the largest multiple of it found stable (600 steps)
    unstable: float                # the smallest found unstable


def stable_at(case: ParticleSet, kappa: float, dt: float) -> bool:
    """600 steps at the fixed step dt complete with K + E_el bounded (< 10x the start)."""
    run = run_deck(deck_path(DECK), {**case.variables(), "kappa": kappa, "steps": STEPS, "dt": dt}, require=())
    return run.completed and _printed(run, "END") < 10.0 * _printed(run, "START")


def criterion_step(case: ParticleSet, kappa: float) -> float:
    """fix sph/solid/dt's step at cfl 1 on the set-up state."""
    run = run_deck(deck_path(DECK), {**case.variables(), "kappa": kappa, "steps": 0, "criterion": "yes"},
                   require=())
    if not run.completed:
        raise RuntimeError(f"{case.name}, kappa {kappa}: {run.error}")
    return _printed(run, "CRITERION")


def diffusion_margin(case: ParticleSet, kappa: float) -> Margin:
    """Bisection, between MARGIN_LO and MARGIN_HI times the criterion's step, of where
    the code becomes unstable."""
    dt = criterion_step(case, kappa)
    lo, hi = MARGIN_LO, MARGIN_HI
    if not stable_at(case, kappa, lo * dt):
        return Margin(case.name, kappa, dt, 0.0, lo)
    if stable_at(case, kappa, hi * dt):
        return Margin(case.name, kappa, dt, hi, float("inf"))
    for _ in range(MARGIN_ITER):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if stable_at(case, kappa, mid * dt) else (lo, mid)
    return Margin(case.name, kappa, dt, lo, hi)


def diffusion_markdown(margins: Sequence[dict[str, object]]) -> str:
    lines = ["| set | stress_diffusion κ | criterion step (cfl 1) | stable at | unstable at |", "|---|---|---|---|---|"]
    lines += [f"| {m['case']} | {m['kappa']:g} | {m['criterion_dt']:.4g} | {m['stable']:.2f}× | {m['unstable']:.2f}× |"
              for m in margins]
    return "\n".join(lines)


def lattice_table() -> list[dict[str, float]]:
    return [{"dim": dim, "h_over_dx": hdx, "h_gmax": lim.h_gmax, "cfl_limit": lim.cfl_limit, "beta_h": lim.beta_h}
            for dim in (1, 2, 3) for hdx in (1.2, 1.3, 1.5) for lim in (lattice_limit(dim, hdx),)]


def markdown(results: dict[str, object]) -> str:
    lines = ["| set | bmax | atoms | h ω_max / c | λ_max(B) | C of the criterion at the limit | "
             "at 0.98 (K+E_el)/start | at 1.02 |",
             "|---|---|---|---|---|---|---|---|"]
    for row in results["limits"]:  # type: ignore[attr-defined]
        step = re.search(r"step (\d+)", row["above_error"])
        above = (f"grew {row['above_energy_ratio']:.2g}×" if row["above_completed"]
                 else f"stopped at step {step.group(1)}" if step else "stopped")
        below = f"{row['below_energy_ratio']:.3f}" if row["below_completed"] else "stopped"
        lines.append(f"| {row['case']} | {row['bmax']} | {row['atoms']} | {row['omega_h_over_c']:.3f} | "
                     f"{row['lambda_b_max']:.2f} | {row['criterion_cfl_limit']:.2f} | {below} | {above} |")
    return "\n".join(lines)


def measure(out: str) -> dict[str, object]:
    limits = [asdict(measure_case(case, bmax)) for case in CASES for bmax in (2.0, None)]
    margins = [asdict(diffusion_margin(case, kappa)) for case in DIFFUSION_CASES for kappa in KAPPAS]
    results: dict[str, object] = {"below": BELOW, "above": ABOVE, "steps": STEPS, "h_over_dx": H,
                                  "lattice": lattice_table(), "limits": limits, "diffusion": margins}
    write_json(os.path.join(out, "results.json"), results)
    make_reference(deck_path(DECK), "time-step-limit", {"bnd": "s", "jitter": "0.1", "dt": "1.0"})
    print(markdown(results))
    print(diffusion_markdown(margins))
    return results


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", default=str(example_dir(DECK)))


def job(args: argparse.Namespace) -> int:
    os.makedirs(args.out, exist_ok=True)
    measure(args.out)
    return 0
