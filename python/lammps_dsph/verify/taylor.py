"""Taylor bar impact (3D, against experiment): our pair_style sph/solid schemes and
LAMMPS MACHDYN pair_style smd/tlsph side by side.

A rod (L0 = 25.4 mm, D0 = 7.62 mm) hits a rigid frictionless wall; the run stops when
the kinetic energy is below 1 % of its initial value, then continues 10 us; the final
length L_f and the impact-face diameter D_f are compared with the experiments of
Johnson & Cook (1983).  The decks are examples/taylor-bar/in.taylor-bar (any scheme of
examples/common/in.schemes) and in.taylor-bar-tlsph (the peer).  Besides the
resolution series, a time-step series runs the same shot at CFL factors 0.3, 0.15 and
0.075 (lammps_dsph.timestep).

    python -m lammps_dsph taylor [--quick] [--dt-series] [--out DIR]   # DIR/taylor.md

A run that fails is a row of the table (completed False, its error), never an exception.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import pathlib
import re
import shutil
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field

from .. import schemes
from ..dumps import read_dump
from ..runs import run_deck
from ..session import repo_root
from . import taylor_profile, timestep
from .plots import pyplot
from .progress import Progress
from .reflogs import reference_log, reference_log_name

L0_MM = 25.4
D0_MM = 7.62
PEER = "tlsph"
SCHEMES: tuple[str, ...] = ("sph", "cspm", "dsph", PEER)
PEER_LABEL = "smd/tlsph (MACHDYN)"
COLORS: dict[str, str] = {"sph": "tab:blue", "cspm": "tab:orange", "dsph": "tab:green", PEER: "tab:red"}


def label(scheme: str) -> str:
    return PEER_LABEL if scheme == PEER else schemes.load().label(scheme)


def example_dir() -> pathlib.Path:
    return pathlib.Path(repo_root()) / "examples" / "taylor-bar"


@dataclass(frozen=True)
class Case:
    """One Taylor shot; L_exp/D_exp in mm, None where no checked measurement exists."""

    name: str
    material: str
    velocity: float
    L_exp: float | None
    D_exp: float | None


CASES: dict[str, Case] = {
    "cu-190": Case("cu-190", "copper", 190.0, 16.21, 13.56),
    "cu-146": Case("cu-146", "copper", 146.0, None, None),
    "cu-130": Case("cu-130", "copper", 130.0, None, None),
    "steel-208": Case("steel-208", "steel", 208.0, 22.48, 11.1),
}


@dataclass
class TaylorRun:
    """The outcome of one run; lengths in mm, wall time in s; cfl None: the deck's factor."""

    case: str
    scheme: str
    n: int
    dx_mm: float
    particles: int = 0
    steps: int = 0
    wall_time: float = 0.0
    length: float = math.nan
    diameter: float = math.nan
    t_final_us: float = math.nan
    energy_balance: float = math.nan
    completed: bool = False
    error: str = ""
    cfl: float | None = None
    profile_error: float = math.nan    # area between computed and measured r(z) / measured area
    # at the end, fractions of the initial kinetic energy (TAYLOR_ENERGY): plastic, elastic,
    # heat (the rest of U: viscous heat and other dissipation), wall, friction, kinetic
    energy: dict[str, float] = field(default_factory=dict)

    def length_error(self, case: Case) -> float:
        """Signed relative error of L_f against the experiment (nan without one)."""
        return _rel(self.length, case.L_exp)

    def diameter_error(self, case: Case) -> float:
        return _rel(self.diameter, case.D_exp)


def _rel(value: float, ref: float | None) -> float:
    if ref is None or not math.isfinite(value):
        return math.nan
    return (value - ref) / ref


def spacing(n: int) -> float:
    """Particle spacing (m) for about n particles across the diameter, such that L0/dx is
    a whole number (the lattice's layers span L0; the deck scales the mass to the rod's):
    L0 / round(n L0 / D0), D0/dx = n exactly for n a multiple of 3."""
    return L0_MM * 1e-3 / round(n * L0_MM / D0_MM)


def deck_for(scheme: str) -> pathlib.Path:
    return example_dir() / ("in.taylor-bar-tlsph" if scheme == PEER else "in.taylor-bar")


def deck_variables(case: Case, scheme: str, n: int, cfl: float | None = None) -> dict[str, str]:
    variables = {"material": case.material, "V": f"{case.velocity:g}", "dx": f"{spacing(n):.8g}"}
    if scheme != PEER:
        variables["scheme"] = scheme
    if cfl is not None:
        variables["cfl"] = f"{cfl:g}"
    return variables


_FINAL = re.compile(r"^TAYLOR_FINAL (.*)$", re.M)
_ENERGY = re.compile(r"^TAYLOR_ENERGY (.*)$", re.M)


def parse_final(text: str, pattern: re.Pattern[str] = _FINAL) -> dict[str, float]:
    """The key/value pairs of the deck's TAYLOR_FINAL (or another pattern's) line ({} if absent)."""
    found = pattern.findall(text)
    if not found:
        return {}
    tokens = found[-1].split()
    return {k: float(v) for k, v in zip(tokens[::2], tokens[1::2])}


def run_case(case: Case, scheme: str, n: int, workdir: pathlib.Path, timeout: float = 1800.0,
             cfl: float | None = None) -> TaylorRun:
    """Run one case with a scheme of the table or the peer 'tlsph' at n particles
    across the diameter; the run's files (log.lammps, final.dump) stay in workdir."""
    run = run_deck(deck_for(scheme), deck_variables(case, scheme, n, cfl), out_dir=workdir,
                   label=f"{case.name} {scheme} n={n}", timeout=timeout)
    out = TaylorRun(case.name, scheme, n, spacing(n) * 1e3, wall_time=run.wall_time, cfl=cfl)
    values = parse_final(run.text)
    out.particles = int(values.get("natoms", run.atoms))
    if not run.completed or not values:
        out.error = (run.error or "no TAYLOR_FINAL line")[:160]
        return out
    out.steps = int(values["step"])
    out.length = values["length"] * 1e3
    out.diameter = values["diam"] * 1e3
    out.t_final_us = values["time"] * 1e6
    out.energy_balance = values["ebal"]
    out.energy = parse_final(run.text, _ENERGY)
    out.completed = all(math.isfinite(v) for v in (out.length, out.diameter))
    if not out.completed:
        out.error = "non-finite length or diameter"
    out.profile_error = _profile_error(case, workdir, spacing(n))
    return out


def _final_dump(workdir: pathlib.Path) -> pathlib.Path:
    """The final dump of a run (run_case runs the deck with -var out workdir)."""
    return workdir / "final.dump"


def _profile_error(case: Case, workdir: pathlib.Path, dx: float) -> float:
    """The profile error of the run's final shape against the measured profile
    (examples/taylor-bar/measured-profiles.csv; nan without one or without a dump)."""
    dump = _final_dump(workdir)
    if case.L_exp is None or not dump.exists() or case.material not in ("copper", "steel"):
        return math.nan
    try:
        return float(taylor_profile.compare_dump(str(dump), case.material, dx)[2].error)
    except (OSError, ValueError):
        return math.nan


def load_run(path: pathlib.Path) -> TaylorRun | None:
    """A run saved by save_run, or None."""
    try:
        return TaylorRun(**json.loads(path.read_text()))
    except (OSError, ValueError, TypeError):
        return None


def save_run(run: TaylorRun, path: pathlib.Path) -> None:
    path.write_text(json.dumps(asdict(run)))


def run_folder(case: str, scheme: str, n: int, cfl: float | None = None) -> str:
    return f"{case}-{scheme}-n{n}" + (f"-cfl{cfl:g}" if cfl is not None else "")


def series(case: Case, scheme: str, resolutions: Sequence[int], workdir: pathlib.Path, progress: Progress,
           reuse: bool = False, cfls: Sequence[float | None] = (None,)) -> list[TaylorRun]:
    """One scheme on one case at several resolutions (n across the diameter) and time-step
    factors.  With reuse, a completed run saved in its folder (run.json) is taken instead
    of rerun."""
    runs = []
    for n in resolutions:
        for cfl in cfls:
            folder = workdir / run_folder(case.name, scheme, n, cfl)
            what = f"taylor {case.name} {scheme} n={n}" + (f" cfl {cfl:g}" if cfl is not None else "")
            saved = load_run(folder / "run.json") if reuse else None
            if saved is not None and saved.completed:
                progress.step(f"{what} (reused)")
                if math.isnan(saved.profile_error):
                    saved.profile_error = _profile_error(case, folder, spacing(n))
                    save_run(saved, folder / "run.json")
                runs.append(saved)
                continue
            progress.step(what)
            run = run_case(case, scheme, n, folder, cfl=cfl)
            progress.note(f"{'completed' if run.completed else 'FAILED: ' + run.error} ({run.wall_time:.1f} s)")
            save_run(run, folder / "run.json")
            runs.append(run)
    return runs


def plan(quick: bool) -> list[tuple[str, str, tuple[int, ...]]]:
    """(case, scheme, resolutions) of a profile.  Quick: copper at 190 m/s, n = 6 and 8,
    DSPH, SPH and smd/tlsph.  Full (about 20 min on an idle 2-core machine): copper at
    190 m/s with DSPH and SPH at n = 5-12, CSPM at 6-10 and smd/tlsph at 5-10; steel
    with DSPH at 5-10, SPH and smd/tlsph at 5-8; copper at 146 and 130 m/s with DSPH at
    5-10 and SPH and smd/tlsph at 6."""
    if quick:
        return [("cu-190", s, (6, 8)) for s in ("dsph", "sph", PEER)]
    full: list[tuple[str, str, tuple[int, ...]]] = [("cu-190", "dsph", (5, 6, 8, 10, 12, 16)),
                                                    ("cu-190", "sph", (5, 6, 8, 10, 12))]
    full += [("cu-190", "cspm", (6, 8, 10)), ("cu-190", PEER, (5, 6, 8, 10))]
    full += [("steel-208", "dsph", (5, 6, 8, 10, 12)), ("steel-208", "sph", (5, 6, 8)),
             ("steel-208", PEER, (5, 6, 8))]
    for name in ("cu-146", "cu-130"):
        full += [(name, "dsph", (5, 6, 8, 10)), (name, "sph", (6,)), (name, PEER, (6,))]
    return full


def dt_plan(quick: bool) -> list[tuple[str, str, int]]:
    """(case, scheme, n) of the time-step series, each at the CFL factors of
    lammps_dsph.timestep: quick, copper at 190 m/s with DSPH and SPH at n = 6; full, the
    same at n = 8 and, at the resolution of the targets (n = 12), copper and steel with
    the default."""
    if quick:
        return [("cu-190", "dsph", 6), ("cu-190", "sph", 6)]
    return [("cu-190", "dsph", 8), ("cu-190", "sph", 8), ("cu-190", "dsph", 12), ("steel-208", "dsph", 12)]


def costs(quick: bool, dt_series: bool = False) -> list[float]:
    """Expected seconds of every run, in order (measured: about 4.5e-4 n^4 s for our
    schemes and 2.9e-3 n^4 s for smd/tlsph at cfl 0.3 / 0.1, inversely with the factor)."""
    rate = {PEER: 2.9e-3}
    out = [rate.get(s, 4.5e-4) * n ** 4 for _, s, ns in plan(quick) for n in ns]
    if dt_series:
        out += [4.5e-4 * n ** 4 * 0.3 / f for _, _, n in dt_plan(quick) for f in timestep.FACTORS]
    return out


def left_out(quick: bool) -> str:
    if quick:
        return ("Quick profile: copper at 190 m/s only, n = 6 and 8 across the diameter, DSPH, SPH and "
                "smd/tlsph; CSPM, the other shots and finer resolutions are in the full profile.")
    return ("Full profile, left out for time (2 shared cores): resolutions above n = 12 (4480 "
            "particles); smd/tlsph at n = 12 (~5 min per run); CSPM at n = 5 and 12 and for the other "
            "shots (for one body without interfaces the CSPM and DSPH estimates coincide: identical to "
            "all printed digits); SPH and smd/tlsph beyond n = 8 for steel and beyond n = 6 for copper at 146 and "
            "130 m/s.  These two copper shots have no checked experimental L_f, D_f (none was found): "
            "their rows carry no error.")


def _fmt(value: float, spec: str = ".2f") -> str:
    return format(value, spec) if math.isfinite(value) else "–"


def _pct(value: float) -> str:
    return f"{100 * value:+.1f}" if math.isfinite(value) else "–"


def table(runs: Sequence[TaylorRun]) -> list[str]:
    lines = ["| case | scheme / peer | n across | dx (mm) | particles | steps | wall (s) | L_f (mm) | "
             "L_f err % | D_f (mm) | D_f err % | profile error % | energy balance | note |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in runs:
        c = CASES[r.case]
        lines.append(f"| {r.case} | {label(r.scheme)} | {r.n} | {r.dx_mm:.3f} | {r.particles} | {r.steps} | "
                     f"{r.wall_time:.1f} | {_fmt(r.length)} | {_pct(r.length_error(c))} | {_fmt(r.diameter)} | "
                     f"{_pct(r.diameter_error(c))} | {_fmt(100 * r.profile_error, '.1f')} | "
                     f"{_fmt(r.energy_balance, '.1e')} | "
                     f"{'' if r.completed else 'FAILED: ' + r.error.replace('|', '/')} |")
    return lines


def dt_table(runs: Sequence[TaylorRun]) -> list[str]:
    """The time-step series beside the resolution series: L_f, D_f and the energy balance
    at each CFL factor, their change against the smallest factor, and the observed order."""
    rows = []
    for (case, scheme, n) in dict.fromkeys((r.case, r.scheme, r.n) for r in runs):
        mine = sorted((r for r in runs if (r.case, r.scheme, r.n) == (case, scheme, n) and r.cfl is not None),
                      key=lambda r: -float(r.cfl or 0.0))
        rows.append(timestep.Series(
            f"{case} {label(scheme)}, n = {n}",
            [timestep.Point(float(r.cfl or 0.0), r.steps, r.wall_time, r.completed, r.error,
                            {"L_f (mm)": r.length, "D_f (mm)": r.diameter, "energy balance": r.energy_balance})
             for r in mine]))
    return timestep.table(rows, ("L_f (mm)", "D_f (mm)", "energy balance"))


def _experimental_cases(runs: Sequence[TaylorRun]) -> list[str]:
    return [name for name in dict.fromkeys(r.case for r in runs) if CASES[name].L_exp is not None]


def _series(runs: Sequence[TaylorRun], case: str, scheme: str) -> list[TaylorRun]:
    return sorted((r for r in runs if r.case == case and r.scheme == scheme and r.completed and r.cfl is None),
                  key=lambda r: r.n)


def _error(r: TaylorRun, attr: str) -> float:
    case = CASES[r.case]
    return r.length_error(case) if attr == "length_error" else r.diameter_error(case)


def work_precision_figure(runs: Sequence[TaylorRun], path: pathlib.Path) -> None:
    """|L_f error| and |D_f error| against wall time, log-log, one line per scheme/peer."""
    plt = pyplot()
    cases = _experimental_cases(runs)
    fig, axes = plt.subplots(len(cases) or 1, 2, figsize=(11, 3.8 * max(len(cases), 1)),
                             constrained_layout=True, squeeze=False)
    for row, name in zip(axes, cases):
        for k, (attr, what) in enumerate((("length_error", "L_f"), ("diameter_error", "D_f"))):
            ax = row[k]
            for scheme in SCHEMES:
                pts = [(r.wall_time, abs(_error(r, attr)), r.n) for r in _series(runs, name, scheme)]
                pts = [p for p in pts if p[1] > 0 and p[0] > 0]
                if not pts:
                    continue
                ax.loglog([p[0] for p in pts], [100 * p[1] for p in pts], "o-", color=COLORS[scheme],
                          label=label(scheme))
                for t, e, n in pts:
                    ax.annotate(f"n={n}", (t, 100 * e), fontsize=7, xytext=(3, 3), textcoords="offset points")
            ax.set_xlabel("wall time (s), 1 rank")
            ax.set_ylabel(f"|{what} - experiment| (%)")
            ax.set_title(f"Taylor bar {name}: work-precision, {what}", fontsize=9)
            ax.grid(alpha=0.3, which="both")
            ax.legend(fontsize=7)
    fig.savefig(path, dpi=100)
    plt.close(fig)


def convergence_figure(runs: Sequence[TaylorRun], path: pathlib.Path) -> None:
    """L_f and D_f error (signed, %) against dx, one line per scheme/peer and case."""
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4), constrained_layout=True)
    markers = dict(zip(CASES, "osd^"))
    for name in _experimental_cases(runs):
        for scheme in SCHEMES:
            rs = _series(runs, name, scheme)
            if not rs:
                continue
            for ax, attr in zip(axes, ("length_error", "diameter_error")):
                ax.plot([r.dx_mm for r in rs], [100 * _error(r, attr) for r in rs],
                        marker=markers[name], color=COLORS[scheme], ls="-" if name == "cu-190" else "--",
                        label=f"{name} {label(scheme)}")
    for ax, what in zip(axes, ("L_f", "D_f")):
        ax.axhline(0.0, color="k", lw=0.8)
        ax.set_xlabel("particle spacing dx (mm)")
        ax.set_ylabel(f"{what} error vs experiment (%)")
        ax.set_title(f"Taylor bar: {what} against resolution", fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.savefig(path, dpi=100)
    plt.close(fig)


def final_shape_figure(runs: Sequence[TaylorRun], runs_dir: pathlib.Path, path: pathlib.Path) -> bool:
    """Final particle positions (the x-z section |y| < dx) of the finest completed run of
    each scheme/peer for copper at 190 m/s, with the measured L_f and D_f; False if there
    is nothing to plot."""
    finest = [rs[-1] for rs in (_series(runs, "cu-190", s) for s in SCHEMES) if rs]
    finest = [r for r in finest if (runs_dir / run_folder(r.case, r.scheme, r.n) / "final.dump").exists()]
    if not finest:
        return False
    plt = pyplot()
    fig, axes = plt.subplots(1, len(finest), figsize=(max(3.0 * len(finest), 6.0), 5.0), constrained_layout=True,
                             sharey=True, squeeze=False)
    case = CASES["cu-190"]
    assert case.L_exp is not None and case.D_exp is not None
    for ax, r in zip(axes[0], finest):
        d = read_dump(str(runs_dir / run_folder(r.case, r.scheme, r.n) / "final.dump"))
        band = abs(d["y"]) < r.dx_mm * 1e-3
        ax.scatter(1e3 * d["x"][band], 1e3 * d["z"][band], s=6, label="final")
        ax.axhline(case.L_exp, color="r", lw=0.8, ls="--", label=f"experiment L_f {case.L_exp}")
        for sign in (-1, 1):
            ax.axvline(sign * case.D_exp / 2, color="g", lw=0.8, ls=":")
            ax.axvline(sign * D0_MM / 2, color="0.6", lw=0.6)
        ax.axhline(L0_MM, color="0.6", lw=0.6)
        ax.set_aspect("equal")
        ax.set_xlabel("x (mm), section |y| < dx")
        ax.set_ylim(0.0, 27.0)
        ax.set_xlim(-9.0, 9.0)
        ax.set_title(f"{label(r.scheme)}, n={r.n}\nL_f {r.length:.2f}, D_f {r.diameter:.2f} mm", fontsize=8)
    axes[0][0].set_ylabel("z (mm)")
    axes[0][0].legend(fontsize=6, loc="upper right")
    fig.suptitle("copper 190 m/s, final shape; grey: initial rod, red/green: measured L_f, D_f", fontsize=8)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return True


def profile_figure(runs: Sequence[TaylorRun], runs_dir: pathlib.Path, material: str, path: pathlib.Path) -> bool:
    """The computed final profiles r(z) of the finest run of each scheme over the measured
    one (the shot of that material with a measured profile); False if none."""
    computed = []
    for name in _experimental_cases(runs):
        if CASES[name].material != material:
            continue
        for scheme in SCHEMES:
            done = _series(runs, name, scheme)
            if not done:
                continue
            r = done[-1]
            dump = _final_dump(runs_dir / run_folder(name, scheme, r.n, r.cfl))
            if dump.exists():
                prof, _, err = taylor_profile.compare_dump(str(dump), material, spacing(r.n))
                computed.append(dataclasses.replace(
                    prof, label=f"{label(scheme)}, n = {r.n} (profile error {100 * err.error:.1f} %)"))
    if not computed:
        return False
    taylor_profile.plot_profiles(computed, taylor_profile.load_measured(material), str(path),
                                 title=f"Taylor bar, {material}: final profile against the measured one")
    return True


def summary(runs: Sequence[TaylorRun]) -> list[str]:
    """Sentences drawn from the numbers: the finest completed run of each scheme/peer."""
    lines = []
    for name in dict.fromkeys(r.case for r in runs if r.cfl is None):
        c = CASES[name]
        best = {s: _series(runs, name, s)[-1] for s in SCHEMES if _series(runs, name, s)}
        if not best:
            lines.append(f"- {name}: no run completed.")
            continue
        parts = []
        for s, r in best.items():
            err = (f" ({_pct(r.length_error(c))} %, D_f {_fmt(r.diameter)} mm {_pct(r.diameter_error(c))} %)"
                   if c.L_exp else f", D_f {_fmt(r.diameter)} mm")
            parts.append(f"{label(s)} {_fmt(r.length)} mm{err} at n = {r.n} in {r.wall_time:.0f} s")
        ref = f"experiment L_f {c.L_exp} mm, D_f {c.D_exp} mm" if c.L_exp else "no checked experiment"
        lines.append(f"- {name} ({ref}): " + "; ".join(parts) + ".")
        if c.L_exp and PEER in best:
            lines += _versus_peer(runs, c)
    return lines


def _versus_peer(runs: Sequence[TaylorRun], c: Case) -> list[str]:
    """Our schemes against smd/tlsph at the finest resolution both completed."""
    peer = {r.n: r for r in _series(runs, c.name, PEER)}
    out = []
    for attr, what in (("length_error", "L_f"), ("diameter_error", "D_f")):
        pairs = [(r, peer[r.n]) for s in SCHEMES if s != PEER for r in _series(runs, c.name, s) if r.n in peer]
        if not pairs:
            continue
        n = max(r.n for r, _ in pairs)
        ours = {r.scheme: abs(_error(r, attr)) for r, _ in pairs if r.n == n}
        best = min(ours, key=lambda s: ours[s])
        theirs = abs(_error(peer[n], attr))
        verdict = "closer to" if ours[best] < theirs else "farther from"
        text = (f"  {what} at n = {n}: our best scheme, {label(best)}, is {verdict} the experiment than "
                f"smd/tlsph ({100 * ours[best]:.1f} % against {100 * theirs:.1f} %)")
        if what == "L_f":
            mine = next(r for r, _ in pairs if r.n == n and r.scheme == best)
            text += f"; wall time {mine.wall_time:.0f} s against {peer[n].wall_time:.0f} s"
        out.append(text + ".")
    return out


def write_results(runs: Sequence[TaylorRun], path: pathlib.Path, quick: bool, elapsed: float) -> None:
    rows = []
    for r in runs:
        c = CASES[r.case]
        row = asdict(r)
        row.update(material=c.material, velocity=c.velocity, L_exp_mm=c.L_exp, D_exp_mm=c.D_exp,
                   length_error=r.length_error(c), diameter_error=r.diameter_error(c))
        rows.append({k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in row.items()})
    path.write_text(json.dumps({"profile": "quick" if quick else "full", "elapsed_s": round(elapsed, 1),
                                "runs_wall_s": round(sum(r.wall_time for r in runs), 1),
                                "L0_mm": L0_MM, "D0_mm": D0_MM, "runs": rows}, indent=1) + "\n")


def taylor_section(quick: bool, outdir: pathlib.Path, progress: Progress, reuse: bool = False,
                   dt_series: bool = False) -> str:
    """Run the profile (the caller has planned ``costs(quick, dt_series)``), write the
    figures, taylor-results.json and the runs' files into outdir, and return the markdown
    section "## Taylor bar (3D, experiment)".  With reuse, completed runs already in
    outdir/taylor-runs are not rerun (their wall time is the one measured then)."""
    outdir = pathlib.Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    start = progress.elapsed()
    runs: list[TaylorRun] = []
    for name, scheme, resolutions in plan(quick):
        runs += series(CASES[name], scheme, resolutions, outdir / "taylor-runs", progress, reuse)
    if dt_series:
        for name, scheme, n in dt_plan(quick):
            runs += series(CASES[name], scheme, (n,), outdir / "taylor-runs", progress, reuse, timestep.FACTORS)
    elapsed = progress.elapsed() - start
    write_results(runs, outdir / "taylor-results.json", quick, elapsed)
    resolution = [r for r in runs if r.cfl is None]
    lines = ["## Taylor bar (3D, experiment)", "",
             f"Rod L0 = {L0_MM} mm, D0 = {D0_MM} mm onto a rigid wall with Coulomb friction (fix "
             "sph/solid/wall, mu of the deck; smd/tlsph: the frictionless fix wall/harmonic), "
             "Mie-Grüneisen + Johnson-Cook (examples/taylor-bar/README.md); stopped when the kinetic energy is "
             "below 1 % of its initial value, plus 10 µs. L_f = axial extent, D_f = diameter of the layer "
             "touching the wall (particle extent, + dx). Experiments: Johnson & Cook (1983). n = particles "
             "across D0. Profile error = the area between the computed and the measured final r(z) over the "
             "measured area (examples/taylor-bar/measured-profiles.csv). Energy balance = (K + U + E_wall + "
             "W_friction − K0)/K0 at the end. "
             f"Profile {'quick' if quick else 'full'}: {sum(r.wall_time for r in runs):.0f} s of runs "
             f"(this call {elapsed:.0f} s{', completed runs reused' if reuse else ''}), 1 MPI rank.", ""]
    lines += [*table(resolution), ""]
    if dt_series:
        lines += ["### Time-step series", "",
                  "The same shot at the CFL factors "
                  f"{', '.join(f'{f:g}' for f in timestep.FACTORS)} of fix sph/solid/dt (`-var cfl`; the "
                  "resolution series above uses 0.3). Change = the value minus that at the smallest factor; "
                  "order = log2 of the ratio of the successive changes (the time-step error's order, if the "
                  "series is in its asymptotic range).", ""]
        lines += [*dt_table([r for r in runs if r.cfl is not None]), ""]
    try:
        work_precision_figure(resolution, outdir / "taylor-work-precision.png")
        convergence_figure(resolution, outdir / "taylor-convergence.png")
        lines += ["![Taylor bar work-precision](taylor-work-precision.png)", "",
                  "![Taylor bar convergence](taylor-convergence.png)", ""]
        if final_shape_figure(resolution, outdir / "taylor-runs", outdir / "taylor-final-shape.png"):
            lines += ["![Taylor bar final shape](taylor-final-shape.png)", ""]
        for material in ("copper", "steel"):
            if profile_figure(resolution, outdir / "taylor-runs", material, outdir / f"taylor-profile-{material}.png"):
                lines += [f"![Taylor bar profile, {material}](taylor-profile-{material}.png)", ""]
    except Exception as exc:  # a missing plotting backend must not lose the table
        lines += [f"(figures not written: {exc})", ""]
    lines += ["Summary:", "", *summary(resolution), "", left_out(quick), ""]
    return "\n".join(lines)


EXAMPLE_COPIES = {"taylor-results.json": "results.json", "taylor-convergence.png": "taylor-convergence.png",
                  "taylor-work-precision.png": "taylor-work-precision.png",
                  "taylor-final-shape.png": "taylor-final-shape.png"}


def copy_to_example(outdir: pathlib.Path) -> list[str]:
    """Copy the full profile's results and figures from outdir into examples/taylor-bar
    (its results.json is the report's taylor-results.json)."""
    written = []
    for source, name in EXAMPLE_COPIES.items():
        if (outdir / source).is_file():
            shutil.copyfile(outdir / source, example_dir() / name)
            written.append(name)
    return written


def copy_reference_logs(runs_dir: pathlib.Path, dest: pathlib.Path, pattern: str = "*") -> list[str]:
    """The logs (input echo, thermo, result lines; no timing breakdown) of the runs in
    runs_dir whose folder matches pattern, as dest/log.DATE.<run>.g++.N."""
    dest.mkdir(parents=True, exist_ok=True)
    written = []
    for log in sorted(runs_dir.glob(f"{pattern}/log.lammps")):
        name = reference_log_name(str(log), log.parent.name)
        (dest / name).write_text(reference_log(log.read_text(), timing=False))
        written.append(name)
    return written


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--quick", action="store_true", help="copper 190 m/s, 2 coarse resolutions (< 3 min)")
    parser.add_argument("--out", default="report", help="output folder (default: report)")
    parser.add_argument("--reuse", action="store_true", help="keep completed runs found in OUT/taylor-runs")
    parser.add_argument("--dt-series", action="store_true",
                        help="add the time-step series (CFL 0.3, 0.15, 0.075) beside the resolution series")
    parser.add_argument("--reference-logs", metavar="PATTERN",
                        help="then copy the logs of the runs matching PATTERN (e.g. 'cu-190-*') into "
                             "examples/taylor-bar/reference")


def job(args: argparse.Namespace) -> int:
    out = pathlib.Path(args.out)
    progress = Progress("taylor")
    progress.plan(costs(args.quick, args.dt_series))
    text = taylor_section(args.quick, out, progress, reuse=args.reuse, dt_series=args.dt_series)
    (out / "taylor.md").write_text(text)
    print(f"wrote {out / 'taylor.md'}")
    if args.reference_logs:
        names = copy_reference_logs(out / "taylor-runs", example_dir() / "reference", args.reference_logs)
        print(f"wrote {len(names)} reference logs into {example_dir() / 'reference'}")
    return 0
