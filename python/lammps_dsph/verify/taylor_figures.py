"""The figures and the summary of the Taylor bar (lammps_dsph.verify.taylor): errors
against wall time and against the spacing, the final shapes and profiles."""

from __future__ import annotations

import dataclasses
import pathlib
from collections.abc import Sequence

from ..dumps import read_dump
from . import taylor_profile
from . import taylor_runs as tr
from .common import decorate, pyplot, save


def _experimental_cases(runs: Sequence[tr.TaylorRun]) -> list[str]:
    return [name for name in dict.fromkeys(r.case for r in runs) if tr.CASES[name].L_exp is not None]


def _series(runs: Sequence[tr.TaylorRun], case: str, scheme: str) -> list[tr.TaylorRun]:
    return sorted((r for r in runs if r.case == case and r.scheme == scheme and r.completed and r.cfl is None),
                  key=lambda r: r.n)


def _error(r: tr.TaylorRun, attr: str) -> float:
    case = tr.CASES[r.case]
    return r.length_error(case) if attr == "length_error" else r.diameter_error(case)


def work_precision_figure(runs: Sequence[tr.TaylorRun], path: pathlib.Path) -> None:
    """|L_f error| and |D_f error| against wall time, log-log, one line per scheme/peer."""
    cases = _experimental_cases(runs)
    fig, axes = pyplot().subplots(len(cases) or 1, 2, figsize=(11, 3.8 * max(len(cases), 1)),
                             constrained_layout=True, squeeze=False)
    for row, name in zip(axes, cases):
        for k, (attr, what) in enumerate((("length_error", "L_f"), ("diameter_error", "D_f"))):
            ax = row[k]
            for scheme in tr.SCHEMES:
                pts = [(r.wall_time, abs(_error(r, attr)), r.n) for r in _series(runs, name, scheme)]
                pts = [p for p in pts if p[1] > 0 and p[0] > 0]
                if not pts:
                    continue
                ax.loglog([p[0] for p in pts], [100 * p[1] for p in pts], "o-", color=tr.COLORS[scheme],
                          label=tr.label(scheme))
                for t, e, n in pts:
                    ax.annotate(f"n={n}", (t, 100 * e), fontsize=7, xytext=(3, 3), textcoords="offset points")
            decorate(ax, "wall time (s), 1 rank", f"|{what} - experiment| (%)",
                     f"Taylor bar {name}: work-precision, {what}", legend=7, grid="both", fontsize=9)
    save(fig, path)


def convergence_figure(runs: Sequence[tr.TaylorRun], path: pathlib.Path) -> None:
    """L_f and D_f error (signed, %) against dx, one line per scheme/peer and case."""
    fig, axes = pyplot().subplots(1, 2, figsize=(11, 4), constrained_layout=True)
    markers = dict(zip(tr.CASES, "osd^"))
    for name in _experimental_cases(runs):
        for scheme in tr.SCHEMES:
            rs = _series(runs, name, scheme)
            if not rs:
                continue
            for ax, attr in zip(axes, ("length_error", "diameter_error")):
                ax.plot([r.dx_mm for r in rs], [100 * _error(r, attr) for r in rs],
                        marker=markers[name], color=tr.COLORS[scheme], ls="-" if name == "cu-190" else "--",
                        label=f"{name} {tr.label(scheme)}")
    for ax, what in zip(axes, ("L_f", "D_f")):
        ax.axhline(0.0, color="k", lw=0.8)
        decorate(ax, "particle spacing dx (mm)", f"{what} error vs experiment (%)",
                 f"Taylor bar: {what} against resolution", legend=7, fontsize=9)
    save(fig, path)


def final_shape_figure(runs: Sequence[tr.TaylorRun], runs_dir: pathlib.Path, path: pathlib.Path) -> bool:
    """Final x-z sections of the finest completed run per scheme for copper at 190 m/s with the measured L_f
    and D_f; False if there is nothing to plot."""
    finest = [rs[-1] for rs in (_series(runs, "cu-190", s) for s in tr.SCHEMES) if rs]
    finest = [r for r in finest if (runs_dir / tr.run_folder(r.case, r.scheme, r.n) / "final.dump").exists()]
    if not finest:
        return False
    fig, axes = pyplot().subplots(1, len(finest), figsize=(max(3.0 * len(finest), 6.0), 5.0), constrained_layout=True,
                             sharey=True, squeeze=False)
    case = tr.CASES["cu-190"]
    assert case.L_exp is not None and case.D_exp is not None
    for ax, r in zip(axes[0], finest):
        d = read_dump(str(runs_dir / tr.run_folder(r.case, r.scheme, r.n) / "final.dump"))
        band = abs(d["y"]) < r.dx_mm * 1e-3
        ax.scatter(1e3 * d["x"][band], 1e3 * d["z"][band], s=6, label="final")
        ax.axhline(case.L_exp, color="r", lw=0.8, ls="--", label=f"experiment L_f {case.L_exp}")
        for sign in (-1, 1):
            ax.axvline(sign * case.D_exp / 2, color="g", lw=0.8, ls=":")
            ax.axvline(sign * tr.D0_MM / 2, color="0.6", lw=0.6)
        ax.axhline(tr.L0_MM, color="0.6", lw=0.6)
        ax.set_aspect("equal")
        ax.set_xlabel("x (mm), section |y| < dx")
        ax.set_ylim(0.0, 27.0)
        ax.set_xlim(-9.0, 9.0)
        ax.set_title(f"{tr.label(r.scheme)}, n={r.n}\nL_f {r.length:.2f}, D_f {r.diameter:.2f} mm", fontsize=8)
    axes[0][0].set_ylabel("z (mm)")
    axes[0][0].legend(fontsize=6, loc="upper right")
    fig.suptitle("copper 190 m/s, final shape; grey: initial rod, red/green: measured L_f, D_f", fontsize=8)
    save(fig, path)
    return True


def profile_figure(runs: Sequence[tr.TaylorRun], runs_dir: pathlib.Path, material: str, path: pathlib.Path) -> bool:
    """The computed final profiles r(z) of the finest run of each scheme over the measured
    one (the shot of that material with a measured profile); False if none."""
    computed = []
    for name in _experimental_cases(runs):
        if tr.CASES[name].material != material:
            continue
        for scheme in tr.SCHEMES:
            done = _series(runs, name, scheme)
            if not done:
                continue
            r = done[-1]
            dump = tr._final_dump(runs_dir / tr.run_folder(name, scheme, r.n, r.cfl))
            if dump.exists():
                prof, _, err = taylor_profile.compare_dump(str(dump), material, tr.spacing(r.n))
                computed.append(dataclasses.replace(
                    prof, label=f"{tr.label(scheme)}, n = {r.n} (profile error {100 * err.error:.1f} %)"))
    if not computed:
        return False
    taylor_profile.plot_profiles(computed, taylor_profile.load_measured(material), str(path),
                                 title=f"Taylor bar, {material}: final profile against the measured one")
    return True


def summary(runs: Sequence[tr.TaylorRun]) -> list[str]:
    """Sentences drawn from the numbers: the finest completed run of each scheme/peer."""
    lines = []
    for name in dict.fromkeys(r.case for r in runs if r.cfl is None):
        c = tr.CASES[name]
        best = {s: _series(runs, name, s)[-1] for s in tr.SCHEMES if _series(runs, name, s)}
        if not best:
            lines.append(f"- {name}: no run completed.")
            continue
        parts = []
        for s, r in best.items():
            err = (f" ({tr._pct(r.length_error(c))} %, D_f {tr._fmt(r.diameter)} mm {tr._pct(r.diameter_error(c))} %)"
                   if c.L_exp else f", D_f {tr._fmt(r.diameter)} mm")
            parts.append(f"{tr.label(s)} {tr._fmt(r.length)} mm{err} at n = {r.n} in {r.wall_time:.0f} s")
        ref = f"experiment L_f {c.L_exp} mm, D_f {c.D_exp} mm" if c.L_exp else "no checked experiment"
        lines.append(f"- {name} ({ref}): " + "; ".join(parts) + ".")
        if c.L_exp and tr.PEER in best:
            lines += _versus_peer(runs, c)
    return lines


def _versus_peer(runs: Sequence[tr.TaylorRun], c: tr.Shot) -> list[str]:
    """Our schemes against smd/tlsph at the finest resolution both completed."""
    peer = {r.n: r for r in _series(runs, c.name, tr.PEER)}
    out = []
    for attr, what in (("length_error", "L_f"), ("diameter_error", "D_f")):
        pairs = [(r, peer[r.n]) for s in tr.SCHEMES if s != tr.PEER for r in _series(runs, c.name, s) if r.n in peer]
        if not pairs:
            continue
        n = max(r.n for r, _ in pairs)
        ours = {r.scheme: abs(_error(r, attr)) for r, _ in pairs if r.n == n}
        best = min(ours, key=lambda s: ours[s])
        theirs = abs(_error(peer[n], attr))
        verdict = "closer to" if ours[best] < theirs else "farther from"
        text = (f"  {what} at n = {n}: our best scheme, {tr.label(best)}, is {verdict} the experiment than "
                f"smd/tlsph ({100 * ours[best]:.1f} % against {100 * theirs:.1f} %)")
        if what == "L_f":
            mine = next(r for r, _ in pairs if r.n == n and r.scheme == best)
            text += f"; wall time {mine.wall_time:.0f} s against {peer[n].wall_time:.0f} s"
        out.append(text + ".")
    return out
