"""A brittle rod's fragments (examples/brittle-rod) against Grady's (1981) mean fragment size for the flaws
of the failure model, in closed form and with the failure delay by quadrature (examples/brittle-rod/README.md)."""

from __future__ import annotations

import argparse
import json
import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..dumps import Frame
from ..runs import run_deck
from .common import deck_path, decorate, example_dir, pyplot, save, write_json
from .materials import Elastic

GLASS = Elastic("glass", rho=2500.0, E=70e9, nu=0.22)


@dataclass
class Rod:
    """The material and flaws of examples/brittle-rod/in.brittle-rod (SI)."""

    material: Elastic = GLASS
    k: float = 1e19
    m: float = 6.0


def fractures_per_length_closed(rod: Rod, rate: float) -> float:
    """N of the closed form (no delay)."""
    m, ra = rod.m, rate * rod.material.M / rod.material.E
    a = m / (m + 1.0)
    n: float = (a * math.gamma(a) * (rod.k * ra ** m) ** (1.0 / (m + 1.0))
                * ((m + 1.0) / (2.0 * rod.material.c_long)) ** a)
    return n


def fractures_per_length(rod: Rod, rate: float, delay: float = 0.0, points: int = 200001) -> float:
    """N = int exp(-Phi) dn by quadrature (with the failure delay tau)."""
    m, ra, k, c = rod.m, rate * rod.material.M / rod.material.E, rod.k, rod.material.c_long
    # the time at which Phi (without delay) is 40: beyond it nothing counts
    t_end = (40.0 * (m + 1.0) / (2.0 * c * k * ra ** m)) ** (1.0 / (m + 1.0)) + delay
    s = np.linspace(0.0, t_end, points)
    n = k * (ra * s) ** m
    dn = k * m * ra ** m * s ** (m - 1.0)
    # Phi(t) = 2c int_0^{t - tau} n(s) ds
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (n[1:] + n[:-1]) * np.diff(s))])
    phi = 2.0 * c * np.interp(s - delay, s, cum, left=0.0)
    f = np.exp(-phi) * dn
    return float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(s)))


@dataclass
class Fragments:
    """The fragments of one run: maximal runs of intact (D < 1) neighbouring atoms."""

    sizes: list[float]       # initial lengths (number of atoms x dx)
    count: int
    mean_size: float
    interior_mean: float     # mean size of the fragments that touch neither end
    failed: int


def fragments_of(frame: Frame, dx: float) -> Fragments:
    """Cut the rod of a final dump (id, x0 = f_x0, x, vx, damage = c_solid[1], sxx) at
    its failed atoms."""
    damage = frame["c_solid[1]"][np.argsort(frame["f_x0"])]
    runs: list[int] = []
    current = 0
    for d in damage:
        if d >= 1.0:
            if current:
                runs.append(current)
            current = 0
        else:
            current += 1
    if current:
        runs.append(current)
    sizes = [r * dx for r in runs]
    inner = sizes[1:-1] if len(sizes) > 2 else []
    return Fragments(sizes=sizes, count=len(sizes), mean_size=float(np.mean(sizes)) if sizes else float("nan"),
                     interior_mean=float(np.mean(inner)) if inner else float("nan"),
                     failed=int(np.count_nonzero(damage >= 1.0)))


# one run of in.brittle-rod (run_rod): its fragments and the predicted mean size
RodRun = dict[str, Any]


def run_rod(rate: float, seed: int = 1, workdir: str | None = None, **variables: object) -> RodRun:
    """One run of in.brittle-rod; the fragments and the prediction."""
    var: dict[str, object] = {"rate": rate, "seed": seed, **variables}
    out = os.path.join(workdir, f"out-{rate:g}-{seed}") if workdir else None
    run = run_deck(deck_path("brittle-rod"), var, out_dir=out, label=f"brittle rod {rate:g} {seed}")
    res = run.result_line("BRITTLE_RESULT")
    assert run.final is not None
    rod = Rod(k=res.number("k"), m=res.number("m"))
    dx = res.number("dx")
    frag = fragments_of(run.final, dx)
    delay = res.number("h") / (0.4 * rod.material.c_long)   # the model's default crack speed, 0.4 c_L
    n_closed = fractures_per_length_closed(rod, rate)
    n_delay = fractures_per_length(rod, rate, delay)
    return {"rate": rate, "seed": seed, "cfl": res.number("cfl"), "dx": dx, "n": res.integer("n"),
            "wall_s": run.wall_time, "count": frag.count, "failed": frag.failed,
            "mean_size": frag.mean_size, "interior_mean_size": frag.interior_mean,
            "sizes": frag.sizes, "predicted_size": 1.0 / n_closed,
            "predicted_size_delay": 1.0 / n_delay, "delay": delay}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", default=str(example_dir("brittle-rod")))
    parser.add_argument("--seeds", type=int, default=4)


def job(args: argparse.Namespace) -> int:
    rows: list[RodRun] = []
    for rate in (1e3, 4e3):
        for seed in range(1, args.seeds + 1):
            rows.append(run_rod(rate, seed))
            r = rows[-1]
            print(f"rate {rate:g} seed {seed}: {r['count']} fragments, mean {r['interior_mean_size']*1e3:.3f} mm "
                  f"(predicted {r['predicted_size']*1e3:.3f}, "
                  f"with the failure delay {r['predicted_size_delay']*1e3:.3f})")
    # the summary: per rate ("1000", "4000"), then the series and the size ratios
    per_rate: dict[str, dict[str, float]] = {}
    for rate in (1e3, 4e3):
        sel = [r for r in rows if r["rate"] == rate]
        sizes = [s for r in sel for s in r["sizes"][1:-1]]
        per_rate[f"{rate:g}"] = {"mean_size": float(np.mean(sizes)), "fragments": len(sizes),
                                 "predicted_size": sel[0]["predicted_size"],
                                 "predicted_size_delay": sel[0]["predicted_size_delay"]}
    # the same at half the time step and at half the spacing (seeds 1-2)
    series: dict[str, dict[str, float]] = {}
    variants: tuple[tuple[str, dict[str, object]], ...] = (("cfl 0.15", {"cfl": 0.15}),
                                                           ("dx/2", {"n": 8800, "dx": 2.5e-5}))
    for label, kw in variants:
        for rate in (1e3, 4e3):
            sizes = []
            for seed in (1, 2):
                sizes += run_rod(rate, seed, None, **kw)["sizes"][1:-1]
            base = [s for r in rows if r["rate"] == rate and r["seed"] <= 2 for s in r["sizes"][1:-1]]
            series[f"{label} rate {rate:g}"] = {"mean_size": float(np.mean(sizes)), "fragments": len(sizes),
                                                "mean_size_default": float(np.mean(base))}
            print(f"{label}, rate {rate:g}: mean {np.mean(sizes)*1e3:.3f} mm over {len(sizes)} "
                  f"(default, same seeds: {np.mean(base)*1e3:.3f} mm)")
    lo, hi = per_rate["1000"], per_rate["4000"]
    m = Rod().m
    summary: dict[str, object] = {**per_rate, "series": series, "size_ratio": hi["mean_size"] / lo["mean_size"],
                                  "size_ratio_predicted": 4.0 ** (-m / (m + 1.0))}
    write_json(os.path.join(args.out, "results.json"), {"summary": summary, "runs": rows})
    _plot(rows, per_rate, os.path.join(args.out, "fragments.png"))
    print(json.dumps(summary, indent=1))
    return 0


def _plot(rows: Sequence[RodRun], per_rate: Mapping[str, Mapping[str, float]], path: str) -> None:
    fig, ax = pyplot().subplots(figsize=(6, 4))
    for rate, colour in ((1e3, "C0"), (4e3, "C1")):
        sizes = np.sort([s for r in rows if r["rate"] == rate for s in r["sizes"][1:-1]])[::-1] * 1e3
        if sizes.size == 0:
            continue
        ax.step(sizes, np.arange(1, sizes.size + 1) / sizes.size, where="post", color=colour,
                label=f"rate {rate:g}/s: mean {sizes.mean():.2f} mm")
        s = per_rate[f"{rate:g}"]
        ax.axvline(s["predicted_size"] * 1e3, color=colour, ls="--")
        ax.axvline(s["predicted_size_delay"] * 1e3, color=colour, ls=":")
    ax.set_xscale("log")
    decorate(ax, "fragment size (mm)", "fraction of fragments larger",
             "brittle rod: fragments (steps) and predicted mean (--, : with the failure delay)", legend=8, grid="",
             fontsize=8)
    fig.tight_layout()
    save(fig, path)
