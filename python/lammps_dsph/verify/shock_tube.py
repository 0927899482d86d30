"""The shock-tube example: the Liu & Liu and Sod tubes at t = 0.2 against the exact Riemann solution,
default and SPH summation, a resolution series; results.json, profiles.png, the default's reference log."""

from __future__ import annotations

import argparse
import datetime
import os
import shutil
from collections.abc import Sequence

import numpy as np

from .. import schemes
from ..dumps import Frame
from ..runs import run_deck
from ..session import repo_root
from .common import decorate, pyplot, save, write_json
from .problems import LIU, SOD, T_END, Tube, shock_errors
from .riemann import State, sample, star_state

SCHEMES: tuple[str, ...] = ("paper_sph_summation", "dsph")
SCALES: tuple[int, ...] = (1, 2, 3)


def run_tube(deck: str, tube: Tube, scheme: str, scale: int,
             out_dir: str | None = None) -> tuple[dict[str, object], Frame | None]:
    """One run of the deck: its errors (problems.shock_errors) and final frame."""
    run = run_deck(deck, {"scheme": scheme, "scale": scale, "problem": tube.problem, "frames": 0},
                   out_dir=out_dir, label=f"{tube.problem} {scheme} k={scale}")
    row: dict[str, object] = {"problem": tube.problem, "scheme": scheme, "scale": scale,
                              "particles": round((tube.nleft + 80) * scale), "completed": run.final is not None}
    if run.final is None:
        row["error"] = run.error
        return row, None
    row.update(shock_errors(run.final, State(*tube.left), State(*tube.right), T_END))
    return row, run.final


def profiles_figure(finals: dict[tuple[str, str], Frame], path: str) -> None:
    """Density at t = 0.2 of the coarsest runs against the exact solution, both tubes."""
    table = schemes.load()
    fig, axes = pyplot().subplots(1, 2, figsize=(12, 4), constrained_layout=True)
    for ax, tube in zip(axes, (LIU, SOD)):
        left, right = State(*tube.left), State(*tube.right)
        x = np.linspace(-0.5, 0.5, 2001)
        ax.plot(x, sample(left, right, 1.4, x, T_END)["rho"], "k-", lw=1, label="exact")
        for scheme in SCHEMES:
            frame = finals.get((tube.problem, scheme))
            if frame is None:
                continue
            order = np.argsort(frame["x"])
            ax.plot(frame["x"][order], frame["c_rhoa"][order], ".", ms=3, label=table.label(scheme))
        ax.axvline(T_END * star_state(left, right, 1.4)[1], color="0.7", lw=0.8, ls=":")
        ax.set_xlim(-0.5, 0.5)
        decorate(ax, "x", "ρ", f"{'Liu & Liu' if tube is LIU else 'Sod'}: {tube.nleft + 80} particles, t = 0.2",
                 legend=8, grid="", fontsize=9)
    save(fig, path, 110)


def _ratio(mine: dict[str, object], base: dict[str, object], q: str) -> float:
    a, b = mine[q], base[q]
    assert isinstance(a, float) and isinstance(b, float)
    return a / b


def run_example(example_dir: str, scales: Sequence[int] = SCALES) -> dict[str, object]:
    """Both tubes, SCHEMES at each scale; results.json, profiles.png and reference/ in
    the example folder."""
    deck = os.path.join(example_dir, "in.shock-tube")
    rows: list[dict[str, object]] = []
    finals: dict[tuple[str, str], Frame] = {}
    keep = os.path.join(example_dir, "out-reference")
    for tube in (LIU, SOD):
        for scheme in SCHEMES:
            for k in scales:
                reference = tube is LIU and scheme == "dsph" and k == 1
                row, final = run_tube(deck, tube, scheme, k, out_dir=keep if reference else None)
                rows.append(row)
                if final is not None and k == min(scales):
                    finals[(tube.problem, scheme)] = final
                errors = " ".join(f"{q} {row[q]:.3e}" for q in ("L1_rho", "L1_u", "L1_p", "L1_rho_contact")
                                  if q in row)
                print(f"  {tube.problem:4s} {scheme:20s} k={k}  {errors or row.get('error', '')}", flush=True)
                if reference:
                    os.makedirs(os.path.join(example_dir, "reference"), exist_ok=True)
                    stamp = datetime.date.today().strftime("%d%b%y")
                    shutil.copy(os.path.join(keep, "log.lammps"),
                                os.path.join(example_dir, "reference", f"log.{stamp}.shock-tube-dsph.1"))
    shutil.rmtree(keep, ignore_errors=True)
    done = {(r["problem"], r["scheme"], r["scale"]): r for r in rows if r["completed"]}
    ratios = {}
    for tube in (LIU, SOD):
        for k in scales:
            mine, base = done.get((tube.problem, "dsph", k)), done.get((tube.problem, SCHEMES[0], k))
            if mine and base:
                ratios[f"{tube.problem}_k{k}"] = {q: _ratio(mine, base, q) for q in ("L1_rho", "L1_rho_contact")}
    data: dict[str, object] = {"scales": list(scales), "schemes": list(SCHEMES), "runs": rows,
                               "default_over_sph_summation": ratios}
    write_json(os.path.join(example_dir, "results.json"), data)
    profiles_figure(finals, os.path.join(example_dir, "profiles.png"))
    return data


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--scales", default=",".join(map(str, SCALES)),
                        help="resolution factors k (400k / 720k particles), comma-separated")


def job(args: argparse.Namespace) -> int:
    example = os.path.join(repo_root(), "examples", "shock-tube")
    run_example(example, tuple(int(k) for k in args.scales.split(",")))
    print(f"Figure: {os.path.join(example, 'profiles.png')}   Metrics: {os.path.join(example, 'results.json')}")
    return 0
