"""Particle-steps per second of sph/solid against LAMMPS's own SPH styles, interleaved in one session
(bench/in.bench, bench/in.bench-impact; sections styles, fair, threads, mpi, scaling, balance, failure in
bench/README.md); writes bench/results.json and scaling.png."""

from __future__ import annotations

import argparse
import json
import os
import re
import statistics
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from ..runs import Run, run_deck
from ..session import repo_root
from .common import Progress, decorate, pyplot, save, write_json

TAIT, ULSPH = "sph/taitwater", "smd/ulsph (linear EOS + elastic)"
FULL_DSPH = "sph/solid MG + JC, DSPH"
SECONDS_PER_PARTICLE_STEP = 2e-6   # a rough rate, for the time left only


@dataclass(frozen=True)
class Config:
    """One benchmark configuration: its label, deck variables and extra lmp arguments."""

    label: str
    variables: Mapping[str, str]
    args: tuple[str, ...] = ()


STYLES = [
    Config(TAIT, {"style": "taitwater"}),
    Config(ULSPH, {"style": "ulsph"}),
    Config("sph/solid fluid (Tait), SPH (fused pass)", {"style": "solidfluid", "scheme": "sph"}),
    Config("sph/solid fluid (Tait), DSPH", {"style": "solidfluid", "scheme": "dsph"}),
    Config("sph/solid elastic, SPH", {"style": "solidelastic", "scheme": "sph"}),
    Config("sph/solid elastic, DSPH", {"style": "solidelastic", "scheme": "dsph"}),
    Config("sph/solid MG + JC, SPH", {"style": "solidfull", "scheme": "sph"}),
    Config(FULL_DSPH, {"style": "solidfull", "scheme": "dsph"}),
    Config("sph/solid MG + JC, SPH, two bodies", {"style": "solidfull", "scheme": "sph", "bodies": "2"}),
    Config("sph/solid MG + JC, DSPH, two bodies", {"style": "solidfull", "scheme": "dsph", "bodies": "2"}),
]
# sph/solid against smd/ulsph at its own kernel support and as LAMMPS's examples run it
# (adaptive radius); smd/ulsph with newton off, as LAMMPS's MACHDYN examples: with newton
# on it drops the j-side of the pairs with a ghost atom (bench/README.md), so those rows
# are kept only to show what the former bench row measured
FAIR_SOLID = "sph/solid, default full solid"
FAIR_FLUID = "sph/solid, SPH-density Tait fluid"
FAIR_SAME = "smd/ulsph, same support"
FAIR_SAME_GC = "smd/ulsph, same support, *GRADIENT_CORRECTION"
FAIR_ADAPTIVE = "smd/ulsph, adjust_radius 1.01 10 15 (LAMMPS's examples)"
FAIR = [
    Config(FAIR_SOLID, {"style": "solidfull", "scheme": "dsph"}),
    Config(FAIR_SAME, {"style": "ulsph", "ulsph_radius": "fixed", "newton": "off"}),
    Config(FAIR_SAME_GC, {"style": "ulsph", "ulsph_radius": "fixed", "newton": "off",
                          "ulsph_gradient": "GRADIENT_CORRECTION"}),
    Config(FAIR_ADAPTIVE, {"style": "ulsph", "ulsph_radius": "adaptive", "newton": "off"}),
    Config(FAIR_SAME + ", newton on", {"style": "ulsph", "ulsph_radius": "fixed", "newton": "on"}),
    Config(FAIR_SAME_GC + ", newton on", {"style": "ulsph", "ulsph_radius": "fixed", "newton": "on",
                                          "ulsph_gradient": "GRADIENT_CORRECTION"}),
    Config(FAIR_ADAPTIVE + ", newton on", {"style": "ulsph", "ulsph_radius": "adaptive", "newton": "on"}),
    Config(TAIT, {"style": "taitwater"}),
    Config(FAIR_FLUID, {"style": "solidfluid", "scheme": "sph"}),
]
THREADS = [
    Config("sph/solid (half list), 1 thread", {"style": "solidfull", "scheme": "dsph"}),
    Config("sph/solid/omp, 1 thread", {"style": "solidfull", "scheme": "dsph"}, ("-sf", "omp", "-pk", "omp", "1")),
    Config("sph/solid/omp, 2 threads", {"style": "solidfull", "scheme": "dsph"}, ("-sf", "omp", "-pk", "omp", "2")),
]
SCALING_STYLES = [Config(TAIT, {"style": "taitwater"}), Config(ULSPH, {"style": "ulsph"}),
                  Config(FULL_DSPH, {"style": "solidfull", "scheme": "dsph"})]
SCALING_SIZES = {3: (22, 46, 100), 2: (100, 316, 1000)}
MPI_N = 46    # 97,336 particles


@dataclass
class Sample:
    """What one run measured: the last run loop, its breakdown, neighbours, memory."""

    time: float
    procs: int
    steps: int
    atoms: int
    psteps_per_s: float
    breakdown_s: dict[str, dict[str, float]] = field(default_factory=dict)
    neighbours: int = 0
    ns_per_pair: float = 0.0
    memory_MB_per_rank: float = 0.0
    memory_bytes_per_particle: float = 0.0

    def as_dict(self) -> dict[str, Any]:
        return dict(self.__dict__)


def sample(run: Run) -> Sample | None:
    """The measurements of a completed run's log (the last run loop), None if it stopped."""
    if not run.completed or not run.loops:
        return None
    loop = run.loops[-1]
    s = Sample(time=loop.seconds, procs=loop.procs, steps=loop.steps, atoms=loop.atoms,
               psteps_per_s=loop.atoms * loop.steps / loop.seconds)
    for name in ("Pair", "Neigh", "Comm", "Modify"):
        m = re.findall(rf"^{name}\s+\|\s+([0-9.eE+-]+)\s+\|\s+([0-9.eE+-]+)\s+\|\s+([0-9.eE+-]+)", run.text, re.M)
        if m:
            s.breakdown_s[name] = dict(zip(("min", "avg", "max"), map(float, m[-1])))
    m = re.findall(r"Total # of neighbors = (\d+)", run.text)
    if m:
        s.neighbours = int(m[-1])
        s.ns_per_pair = 1e9 * s.time / (s.steps * max(1, s.neighbours))
    m = re.findall(r"Per MPI rank memory allocation \(min/avg/max\) = [0-9.]+ \| ([0-9.]+) \| [0-9.]+ Mbytes", run.text)
    if m:
        s.memory_MB_per_rank = float(m[-1])
        s.memory_bytes_per_particle = float(m[-1]) * 2**20 * s.procs / s.atoms
    return s


def measure(progress: Progress, what: str, variables: Mapping[str, str], nprocs: int = 1,
            args: Sequence[str] = (), name: str = "in.bench") -> tuple[Run, Sample | None]:
    progress.step(what)
    run = run_deck(os.path.join(repo_root(), "bench", name), variables, nprocs=nprocs, args=args, require=(),
                   label=what)
    s = sample(run)
    progress.note(f"FAILED: {run.error}" if s is None else
                  f"{s.psteps_per_s / 1e6:7.3f} M particle-steps/s, loop {s.time:.2f} s")
    return run, s


def _cost(variables: Mapping[str, str], n: int, steps: int, dim: int = 3) -> float:
    return float(n ** dim * steps) * SECONDS_PER_PARTICLE_STEP * (2.0 if variables.get("bodies") == "2" else 1.0)


def interleaved(progress: Progress, configs: Sequence[Config], repeat: int,
                common: Mapping[str, str]) -> dict[str, Any]:
    """Every configuration once per round; the median over rounds."""
    samples: dict[str, list[Sample]] = {c.label: [] for c in configs}
    for rep in range(repeat):
        for c in configs:
            _, s = measure(progress, f"round {rep + 1} {c.label}", {**c.variables, **common}, args=c.args)
            if s is not None:
                samples[c.label].append(s)
    out: dict[str, Any] = {}
    for label, ss in samples.items():
        if not ss:
            out[label] = {"failed": True}
            continue
        rates = [s.psteps_per_s for s in ss]
        out[label] = dict(ss[-1].as_dict(), psteps_per_s=statistics.median(rates), best_psteps_per_s=max(rates),
                          samples=rates)
    return out


def _rate(res: Mapping[str, Any], label: str) -> float | None:
    value = res.get(label, {}).get("psteps_per_s")
    return float(value) if value else None


def styles_section(progress: Progress, args: argparse.Namespace) -> dict[str, Any]:
    res = interleaved(progress, STYLES, args.repeat, {"N": str(args.N), "steps": str(args.steps)})
    base_t, base_u = _rate(res, TAIT), _rate(res, ULSPH)
    print(f"\n{'style':42s} {'M p-steps/s':>12s} {'/ taitwater':>12s} {'/ ulsph':>10s} {'Pair %':>8s}")
    for label, r in res.items():
        if r.get("failed"):
            print(f"{label:42s} FAILED")
            continue
        r["ratio_to_taitwater"] = r["psteps_per_s"] / base_t if base_t else None
        r["ratio_to_ulsph"] = r["psteps_per_s"] / base_u if base_u else None
        pair = r["breakdown_s"].get("Pair", {}).get("avg", 0.0) / r["time"] * 100
        print(f"{label:42s} {r['psteps_per_s'] / 1e6:12.3f} {r['ratio_to_taitwater'] or 0:12.2f} "
              f"{r['ratio_to_ulsph'] or 0:10.2f} {pair:8.1f}")

    ratios = {}
    for key, sph, dsph in (("one_body", "sph/solid MG + JC, SPH", FULL_DSPH),
                           ("two_bodies", "sph/solid MG + JC, SPH, two bodies", "sph/solid MG + JC, DSPH, two bodies")):
        a, b = _rate(res, sph), _rate(res, dsph)
        if a and b:
            ratios[f"dsph_over_sph_cost_{key}"] = a / b
    print("cost ratios:", {k: round(v, 3) for k, v in ratios.items()})
    return {"runs": res, "cost_ratios": ratios}


def fair_section(progress: Progress, args: argparse.Namespace) -> dict[str, Any]:
    """sph/solid's ratio to smd/ulsph at the same support (with and without gradient
    correction) and with the adaptive radius, and the fluids' to sph/taitwater: the best
    of the interleaved rounds."""
    load_before = _load_average()
    res = interleaved(progress, FAIR, args.repeat, {"N": str(args.N), "steps": str(args.steps)})

    def best(key: str) -> float | None:
        value = res.get(key, {}).get("best_psteps_per_s")
        return float(value) if value else None

    solid, tait = best(FAIR_SOLID), best(TAIT)
    print(f"\n{'run (best of ' + str(args.repeat) + ')':62s} {'M p-steps/s':>12s} {'neighbours':>11s} "
          f"{'ratio':>16s}")
    ratios: dict[str, float] = {}
    for c in FAIR:
        r, rate = res.get(c.label, {}), best(c.label)
        if rate is None:
            print(f"{c.label:62s} FAILED")
            continue
        text = ""
        if c.variables["style"] == "ulsph" and solid:
            ratios[f"sph/solid / {c.label}"] = solid / rate
            text = f"{solid / rate:.2f}x (sph/solid)"
        elif c.label == FAIR_FLUID and tait:
            ratios[f"{c.label} / {TAIT}"] = rate / tait
            text = f"{rate / tait:.2f}x of taitwater"
        print(f"{c.label:62s} {rate / 1e6:12.3f} {r.get('neighbours', 0):11d} {text:>16s}")
    load_after = _load_average()
    print(f"load average (1, 5, 15 min) before {load_before}, after {load_after}")
    return {"runs": res, "ratios_best": ratios, "load_average_before": load_before,
            "load_average_after": load_after}


def _load_average() -> list[float] | None:
    """The machine's load average over 1, 5 and 15 minutes (None where unknown)."""
    try:
        with open("/proc/loadavg") as fh:
            return [float(x) for x in fh.read().split()[:3]]
    except OSError:
        return None


def threads_section(progress: Progress, args: argparse.Namespace) -> dict[str, Any]:
    res = interleaved(progress, THREADS, args.repeat, {"N": str(args.N), "steps": str(args.steps)})
    half, one, two = (_rate(res, c.label) for c in THREADS)
    out: dict[str, Any] = {"runs": res}
    if one and two:
        out["speedup_2_threads"] = two / one
        out["omp2_over_plain"] = two / half if half else None
        print(f"2 threads / 1 thread = {two / one:.2f}"
              + (f"; 2 threads / sph/solid = {two / half:.2f}" if half else ""))
    return out


def mpi_section(progress: Progress, args: argparse.Namespace) -> dict[str, Any]:
    rates: dict[int, list[float]] = {1: [], 2: []}
    for _ in range(args.repeat):
        for nprocs in (1, 2):
            _, s = measure(progress, f"mpi {nprocs} rank(s), {MPI_N}^3 particles",
                           {"style": "solidfull", "scheme": "dsph", "N": str(MPI_N), "steps": "40"}, nprocs=nprocs)
            if s is not None:
                rates[nprocs].append(s.psteps_per_s)
    out: dict[str, Any] = {"N": MPI_N, "rates": rates}
    if rates[1] and rates[2]:
        out["speedup_2_ranks"] = statistics.median(rates[2]) / statistics.median(rates[1])
        print(f"2 ranks / 1 rank = {out['speedup_2_ranks']:.2f}")
    return out


def _scaling_steps(natoms: int) -> int:
    return max(5, min(100, int(4e6 / natoms)))


def scaling_section(progress: Progress, args: argparse.Namespace) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for dim, ns in SCALING_SIZES.items():
        for n in ns:
            natoms = n ** dim
            if natoms > args.scaling_max:
                continue
            for c in SCALING_STYLES:
                key = f"{c.label} | {dim}D | {natoms}"
                _, s = measure(progress, f"scaling {key}", {**c.variables, "N": str(n),
                                                              "steps": str(_scaling_steps(natoms)), "dim": str(dim)})
                out[key] = (dict(s.as_dict(), dim=dim, style=c.label) if s is not None else
                            {"failed": True, "dim": dim, "atoms": natoms, "style": c.label})
    return out


def balance_section(progress: Progress, args: argparse.Namespace) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for nprocs in (2, 4):
        for bal in (0, 1):
            key = f"{nprocs} ranks, {'fix balance rcb' if bal else 'no balance'}"
            run, s = measure(progress, f"balance {key}", {"balance": str(bal)}, nprocs=nprocs, name="in.bench-impact")
            if s is None:
                out[key] = {"failed": True}
                continue
            entry = s.as_dict()
            pair = s.breakdown_s.get("Pair", {})
            entry["pair_max_over_avg"] = pair.get("max", 0.0) / pair.get("avg", 1.0) if pair else None
            if bal:
                rows = re.findall(r"^\s*(\d+)\s+(\d+)\s+([0-9.eE+-]+)\s+([0-9.eE+-]+)\s*$", run.text, re.M)
                if rows:
                    entry["imbalance_after"] = float(rows[-1][2])
                    entry["imbalance_before"] = float(rows[-1][3])
            out[key] = entry
    return out


FAILURES = (
    Config("MG + JC, DSPH, no failure", {"style": "solidfull", "scheme": "dsph"}),
    Config("MG + JC, DSPH, failure johnson-cook", {"style": "solidfull", "scheme": "dsph",
                                                   "failure": "failure johnson-cook 0.05 3.44 -2.12 0.002 0.61"}),
    Config("MG + JC, DSPH, failure spall", {"style": "solidfull", "scheme": "dsph",
                                            "failure": "failure spall pressure 1e9"}),
)


def failure_section(progress: Progress, args: argparse.Namespace) -> dict[str, Any]:
    """The cost of the damage bookkeeping: the same block without and with a failure model (nothing fails)."""
    res = interleaved(progress, FAILURES, args.repeat, {"N": str(args.N), "steps": str(args.steps)})
    base = _rate(res, FAILURES[0].label)
    out: dict[str, Any] = {"runs": res, "cost_ratios": {}}
    for c in FAILURES[1:]:
        r = _rate(res, c.label)
        if base and r:
            out["cost_ratios"][c.label] = base / r
            print(f"{c.label}: time / no failure = {base / r:.3f}")
    return out


SECTIONS = {"styles": styles_section, "fair": fair_section, "threads": threads_section, "mpi": mpi_section,
            "scaling": scaling_section, "balance": balance_section, "failure": failure_section}


def costs(args: argparse.Namespace, names: Sequence[str]) -> list[float]:
    """Expected seconds of every run of the sections, in order."""
    out: list[float] = []
    rounds = {"styles": STYLES, "fair": FAIR, "threads": THREADS, "failure": FAILURES}
    for name in names:
        if name in rounds:
            out += [_cost(c.variables, args.N, args.steps) for _ in range(args.repeat) for c in rounds[name]]
        elif name == "mpi":
            out += [_cost({}, MPI_N, 40) / p for _ in range(args.repeat) for p in (1, 2)]
        elif name == "scaling":
            out += [_cost({}, n, _scaling_steps(n ** d), d) for d, ns in SCALING_SIZES.items() for n in ns
                    if n ** d <= args.scaling_max for _ in SCALING_STYLES]
        elif name == "balance":
            out += [_cost({}, 60, 400, 2) * 6.5 / p for p in (2, 4) for _ in (0, 1)]
    return out


def scaling_figure(scaling: Mapping[str, Any], path: str) -> None:
    fig, axes = pyplot().subplots(1, 2, figsize=(10, 4))
    for ax, metric, ylabel in ((axes[0], "psteps_per_s", "M particle-steps/s"),
                               (axes[1], "ns_per_pair", "ns per neighbour pair (half list)")):
        for c in SCALING_STYLES:
            for dim, marker in ((3, "o-"), (2, "s--")):
                pts = sorted((r["atoms"], r[metric]) for r in scaling.values()
                             if not r.get("failed") and r["style"] == c.label and r["dim"] == dim and metric in r)
                if pts:
                    scale = 1e-6 if metric == "psteps_per_s" else 1.0
                    ax.plot([p[0] for p in pts], [p[1] * scale for p in pts], marker, label=f"{c.label} {dim}D")
        ax.set_xscale("log")
        decorate(ax, "particles", ylabel)
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    save(fig, path, 120)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--N", type=int, default=30, help="particles per side of the 3D block")
    parser.add_argument("--steps", type=int, default=200)
    parser.add_argument("--repeat", type=int, default=2, help="rounds of the interleaved sections")
    parser.add_argument("--sections", default="styles,fair,threads,mpi,scaling,balance")
    parser.add_argument("--scaling-max", type=int, default=1_000_000, help="largest particle count of 'scaling'")


def job(args: argparse.Namespace) -> int:
    names = args.sections.split(",")
    unknown = [n for n in names if n not in SECTIONS]
    if unknown:
        print(f"unknown section(s) {', '.join(unknown)}; known: {', '.join(SECTIONS)}")
        return 2
    folder = os.path.join(repo_root(), "bench")
    path = os.path.join(folder, "results.json")
    results: dict[str, Any] = {}
    if os.path.exists(path):
        with open(path) as fh:
            results = {k: v for k, v in json.load(fh).items() if k in SECTIONS}
    results["settings"] = {"N": args.N, "steps": args.steps, "repeat": args.repeat}
    progress = Progress("bench")
    progress.plan(costs(args, names))
    for name in names:
        results[name] = SECTIONS[name](progress, args)
        write_json(path, results)
    if "scaling" in results:
        scaling_figure(results["scaling"], os.path.join(folder, "scaling.png"))
    return 0
