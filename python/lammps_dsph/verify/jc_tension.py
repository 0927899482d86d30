"""A bar in tension with Johnson-Cook damage (examples/jc-tension) against the failure strain at
triaxiality 1/3, eps_f = D1 + D2 exp(D3 / 3)."""

from __future__ import annotations

import argparse
import math
import os

from ..runs import run_deck
from .common import deck_path, example_dir, write_json


def jc_failure_strain(D1: float, D2: float, D3: float, triaxiality: float) -> float:
    """eps_f = D1 + D2 exp(D3 sigma*) (rate and temperature terms off)."""
    return D1 + D2 * math.exp(D3 * triaxiality)


def run_bar(ny: int = 6, cfl: float = 0.3, workdir: str | None = None, nprocs: int = 1,
            **variables: object) -> dict[str, float]:
    var: dict[str, object] = {"ny": ny, "cfl": cfl, **variables}
    run = run_deck(deck_path("jc-tension"), var, out_dir=workdir, nprocs=nprocs, require=(), label=f"jc ny={ny}")
    r = run.result_line("JC_RESULT")
    out = {k: r.number(k) for k in ("ny", "cfl", "rate", "D1", "D2", "D3", "epsf_exact", "nfailed", "epsp_fail",
                                    "triax_fail", "x_fail", "strain_bar", "triax", "epsp_inner")}
    out["epsf_at_measured_triaxiality"] = jc_failure_strain(out["D1"], out["D2"], out["D3"], out["triax_fail"])
    out["error"] = out["epsp_fail"] / jc_failure_strain(out["D1"], out["D2"], out["D3"], 1.0 / 3.0) - 1.0
    out["wall_s"] = run.wall_time
    out["nprocs"] = nprocs
    return out


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", default=str(example_dir("jc-tension")))


def job(args: argparse.Namespace) -> int:
    runs: list[tuple[str, dict[str, float]]] = []
    for ny in (4, 6, 10):
        runs.append(("resolution", run_bar(ny, 0.3)))
    for cfl in (0.15, 0.075):
        runs.append(("time step", run_bar(6, cfl)))
    runs.append(("other D", run_bar(6, 0.3, D2=0.6, D3=-3.0)))
    rows: list[dict[str, object]] = []
    for series, r in runs:
        rows.append(dict(r, series=series))
        print(f"{series:>10} ny {int(r['ny']):3d} cfl {r['cfl']:<5} eps_p at failure {r['epsp_fail']:.4f} "
              f"(eps_f(1/3) = {r['epsf_exact']:.4f}, {100*r['error']:+.1f} %; eps_f at the measured "
              f"triaxiality {r['triax_fail']:.3f}: {r['epsf_at_measured_triaxiality']:.4f})  bar strain "
              f"{r['strain_bar']:.4f}  {r['wall_s']:.0f} s")
    write_json(os.path.join(args.out, "results.json"), {"runs": rows})
    return 0
