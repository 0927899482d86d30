"""Symmetric plate impact with a spall limit (examples/spall) against linear acoustics: the flat flyer's first
failure at t = 3 d/c_L, x = d; the ramp flyer's pull-back strength rho0 c_L du / 2."""

from __future__ import annotations

import argparse
import math
import os
import tempfile
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..result_line import ResultLine
from ..runs import run_deck
from .common import deck_path, decorate, example_dir, pyplot, save, write_json

# one run's measurements (measure_run): the keys of the flat or of the ramp flyer
SpallRun = dict[str, Any]


def _run(work: str, tag: str, variables: Mapping[str, object]) -> tuple[ResultLine, NDArray[np.float64], float]:
    run = run_deck(deck_path("spall"), variables, out_dir=os.path.join(work, tag), label=f"spall {tag}",
                   require=("freesurface.txt",))
    return run.result_line("SPALL_RESULT"), np.loadtxt(os.path.join(work, tag, "freesurface.txt")), run.wall_time


def measure_run(n: int, cfl: float, limit: float = 400e6, criterion: str = "principal", v: float = 100.0,
                profile: str = "flat", workdir: str | None = None, **extra: object) -> SpallRun:
    """One run of the deck and its measurements (SI; times in d/c_L, positions in d)."""
    work = workdir or tempfile.mkdtemp(prefix="spall-")
    tag = f"{profile}-{n}-{cfl}-{criterion}"
    var: dict[str, object] = {"n": n, "cfl": cfl, "v": v, "criterion": criterion, "limit": limit, "profile": profile}
    var.update(extra)
    res, hist, wall = _run(work, tag, var)
    d, cL, rho0, dt = res.number("d"), res.number("cL"), res.number("rho0"), res.number("dt")
    K, G = res.number("K"), res.number("G")
    t = hist[:, 0] * dt * cL / d
    u, dmax, nfail, xsum = hist[:, 1], hist[:, 2], hist[:, 3], hist[:, 4]
    if not np.any(dmax >= 1.0):
        raise RuntimeError(f"no failure: {tag}")
    k = int(np.argmax(dmax >= 1.0))
    t_s, x_s = float(t[k]), float(xsum[k] / nfail[k] / d)
    y_s = 2.0 - x_s
    # the longitudinal stress that the limit means: sigma_xx (principal) or,
    # elastic in 1D strain, sigma_xx = (K + 4G/3)/K (-p) (pressure)
    sigma_s = limit if criterion == "principal" else limit * (K + 4.0 * G / 3.0) / K
    out: SpallRun = {"n": n, "cfl": cfl, "profile": profile, "criterion": criterion, "limit": limit,
                     "sigma_expected": sigma_s, "du_expected": 2.0 * sigma_s / (rho0 * cL),
                     "sigma0": rho0 * cL * v / 2.0, "t_first_failure": t_s, "x_first_failure": x_s,
                     "y_first_failure": y_s, "failed": int(nfail[-1]), "wall_s": wall}
    if profile == "flat":
        plateau = (t > 2.6) & (t < 3.6)
        u_plateau = float(np.mean(u[plateau]))
        w = np.nonzero((t > 3.4) & (t < 4.6))[0]
        j = w[np.argmin(u[w])]
        out.update({"u_plateau": u_plateau, "du_notch": u_plateau - float(u[j]), "t_notch": float(t[j])})
    else:
        w = np.nonzero(t < t_s)[0]
        j0 = w[np.argmax(u[w])]
        u_peak = float(u[j0])
        t_signal = t_s + y_s
        w = np.nonzero((t > t[j0]) & (t < t_signal + 0.25))[0]
        j = w[np.argmin(u[w])]
        du = u_peak - float(u[j])
        out.update({"u_peak": u_peak, "t_peak": float(t[j0]), "u_min": float(u[j]), "t_min": float(t[j]),
                    "t_signal": t_signal, "du": du,
                    "y_expected": sigma_s / (rho0 * cL * u_peak)})
    out["sigma_pullback"] = rho0 * cL * (out["du"] if "du" in out else out["du_notch"]) / 2.0
    dump = os.path.join(work, tag, "final.dump")
    data = np.loadtxt(dump, skiprows=9)
    xf = data[(data[:, 1] == 2) & (data[:, 5] >= 1.0), 2] / d
    out["band_min"], out["band_max"] = (float(xf.min()), float(xf.max())) if xf.size else (math.nan, math.nan)
    out["hist"] = os.path.join(work, tag, "freesurface.txt")
    return out


def _in_series(run: SpallRun, series: str) -> SpallRun:
    run["series"] = series
    return run


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", default=str(example_dir("spall")))


def job(args: argparse.Namespace) -> int:
    work = tempfile.mkdtemp(prefix="spall-")
    rows: list[SpallRun] = []
    for profile in ("flat", "ramp"):
        for n in (20, 40, 80, 160):
            rows.append(_in_series(measure_run(n, 0.15, profile=profile, workdir=work), "resolution"))
        for cfl in (0.3, 0.075):
            rows.append(_in_series(measure_run(80, cfl, profile=profile, workdir=work), "time step"))
    K = 68.9e9 / (3 * (1 - 2 * 0.33))
    G = 68.9e9 / (2 * (1 + 0.33))
    rows.append(_in_series(measure_run(80, 0.15, limit=400e6 * K / (K + 4 * G / 3), criterion="pressure",
                                       profile="ramp", workdir=work), "pressure criterion"))
    for r in rows:
        line = (f"{r['profile']:>4} {r['series']:>18} n {r['n']:4d} cfl {r['cfl']:<5} first failure "
                f"t {r['t_first_failure']:.3f} x {r['x_first_failure']:.3f} d ")
        if r["profile"] == "flat":
            line += f"notch {r['du_notch']:.2f} m/s "
        else:
            line += (f"y {r['y_first_failure']:.3f} d (expected {r['y_expected']:.3f}) du {r['du']:.2f} m/s "
                     f"-> {r['sigma_pullback']/1e6:.1f} MPa (limit {r['sigma_expected']/1e6:.1f}) ")
        print(line + f"band {r['band_min']:.3f}..{r['band_max']:.3f} d  {r['wall_s']:.1f} s")
    _plot(rows, os.path.join(args.out, "spall.png"))
    for r in rows:
        r.pop("hist", None)
    write_json(os.path.join(args.out, "results.json"),
               {"exact": {"flat": {"t_first_failure": 3.0, "x_first_failure": 1.0},
                          "ramp": {"sigma_s": 400e6, "du": rows[0]["du_expected"]}}, "runs": rows})
    return 0


def _plot(rows: Sequence[SpallRun], path: str) -> None:
    fig, ax = pyplot().subplots(1, 3, figsize=(14, 4))
    for r in rows:
        if r["series"] != "resolution":
            continue
        a = np.loadtxt(r["hist"])
        t = a[:, 0] * r["cfl"] / r["n"]    # steps x dt (= cfl dx / c_L, dx = d/n) in d/c_L
        i = 0 if r["profile"] == "flat" else 1
        ax[i].plot(t, a[:, 1], lw=1, label=f"n {r['n']}")
        ax[i].plot([r["t_first_failure"]], [np.interp(r["t_first_failure"], t, a[:, 1])], "k.")
    ax[0].set_xlim(1.5, 6.0)
    ax[1].set_xlim(1.8, 4.0)
    for a, title in zip(ax[:2], ("flat flyer: free face (dots: first failure)",
                                 f"ramp flyer: free face; du exact = 2 sigma_s/(rho0 c_L) = "
                                 f"{rows[0]['du_expected']:.1f} m/s")):
        decorate(a, "t c_L / d", "free-face velocity (m/s)", title, legend=7, grid="", fontsize=9)
    res = [r for r in rows if r["series"] == "resolution" and r["profile"] == "ramp"]
    ax[2].plot([r["n"] for r in res], [r["sigma_pullback"] / 1e6 for r in res], "o-", label="ramp: rho0 c_L du/2")
    flat = [r for r in rows if r["series"] == "resolution" and r["profile"] == "flat"]
    ax[2].plot([r["n"] for r in flat], [r["sigma_pullback"] / 1e6 for r in flat], "s:",
               label="flat: notch (not a measurement)")
    ax[2].axhline(400.0, color="k", ls="--", label="input limit")
    ax[2].set_xscale("log")
    decorate(ax[2], "particles across the flyer", "spall strength (MPa)", legend=8, grid="")
    fig.tight_layout()
    save(fig, path)
