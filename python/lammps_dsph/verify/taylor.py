"""Taylor bar impact (3D) against Johnson & Cook (1983): our schemes and MACHDYN smd/tlsph, a resolution
series and a time-step series (runs: taylor_runs; figures: taylor_figures).  A failed run is a row."""

from __future__ import annotations

import argparse
import dataclasses
import math
import pathlib
import shutil
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, field

from .common import Progress, fmt, write_json
from .reflogs import reference_log, reference_log_name
from .taylor_figures import convergence_figure, final_shape_figure, profile_figure, summary, work_precision_figure
from .taylor_runs import CASES, D0_MM, L0_MM, PEER, TaylorRun, _fmt, _pct, label, series, taylor_dir

# the time-step series: a variant at several factors (-var cfl) and its table; with the factors halving,
# order = log2 |q(f1) - q(f2)| / |q(f2) - q(f3)|
FACTORS: tuple[float, ...] = (0.3, 0.15, 0.075)


@dataclass
class Point:
    """One run of a series: its factor, steps, time, status and measured quantities."""

    factor: float
    steps: int
    seconds: float
    completed: bool
    error: str = ""
    values: Mapping[str, float] = field(default_factory=dict)


@dataclass
class Series:
    label: str
    points: list[Point]

    def value(self, point: Point, name: str) -> float:
        return float(point.values.get(name, math.nan)) if point.completed else math.nan

    def change(self, point: Point, name: str) -> float:
        """q(factor) - q(smallest factor)."""
        finest = min(self.points, key=lambda p: p.factor)
        return self.value(point, name) - self.value(finest, name)

    def order(self, name: str) -> float:
        """log2 of the ratio of successive changes over the three largest factors (nan
        if fewer than three completed runs or a change is zero)."""
        pts = sorted(self.points, key=lambda p: -p.factor)[:3]
        if len(pts) < 3:
            return math.nan
        q = [self.value(p, name) for p in pts]
        d1, d2 = q[0] - q[1], q[1] - q[2]
        if not all(math.isfinite(v) for v in (d1, d2)) or d1 == 0.0 or d2 == 0.0:
            return math.nan
        ratio = pts[0].factor / pts[1].factor
        return math.log(abs(d1 / d2)) / math.log(ratio)


def series_table(series: Sequence[Series], names: Sequence[str]) -> list[str]:
    """Markdown table: one row per run, then one line per series with the orders."""
    head = ["variant", "factor", "steps", "time (s)"]
    for name in names:
        head += [name, f"change of {name}"]
    head.append("note")
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for s in series:
        for p in s.points:
            cells = [s.label, f"{p.factor:g}", str(p.steps), f"{p.seconds:.1f}"]
            for name in names:
                cells += [fmt(s.value(p, name), ".4g"), fmt(s.change(p, name), ".2e")]
            cells.append("" if p.completed else "FAILED: " + p.error.replace("|", "/")[:120])
            lines.append("| " + " | ".join(cells) + " |")
    lines.append("")
    for s in series:
        orders = "; ".join(f"{name} {fmt(s.order(name), '.2f')}" for name in names)
        lines.append(f"- {s.label}: observed order in the time step: {orders}.")
    return lines


def plan(quick: bool) -> list[tuple[str, str, tuple[int, ...]]]:
    """(case, scheme, resolutions) of a profile: quick, copper at 190 m/s, n = 6 and 8; full, copper at 190,
    146 and 130 m/s and steel, n = 5-12 (about 20 min on 2 cores)."""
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
    """(case, scheme, n) of the time-step series: quick, copper 190 m/s at n = 6; full, n = 8 and the default
    at n = 12 for copper and steel."""
    if quick:
        return [("cu-190", "dsph", 6), ("cu-190", "sph", 6)]
    return [("cu-190", "dsph", 8), ("cu-190", "sph", 8), ("cu-190", "dsph", 12), ("steel-208", "dsph", 12)]


DECK_CFL = 0.3   # the deck's default cfl: the resolution run is the time-step series' run at it


def dt_factors(quick: bool, case: str, scheme: str, n: int) -> list[float]:
    """The factors of a time-step series still to run: all but the deck's own where the resolution series has it."""
    done = any((c, s) == (case, scheme) and n in ns for c, s, ns in plan(quick))
    return [f for f in FACTORS if not (done and f == DECK_CFL)]


def costs(quick: bool, dt_series: bool = False) -> list[float]:
    """Expected seconds of every run, in order (measured: about 4.5e-4 n^4 s for our
    schemes and 2.9e-3 n^4 s for smd/tlsph at cfl 0.3 / 0.1, inversely with the factor)."""
    rate = {PEER: 2.9e-3}
    out = [rate.get(s, 4.5e-4) * n ** 4 for _, s, ns in plan(quick) for n in ns]
    if dt_series:
        out += [4.5e-4 * n ** 4 * 0.3 / f for c, s, n in dt_plan(quick) for f in dt_factors(quick, c, s, n)]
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
        rows.append(Series(
            f"{case} {label(scheme)}, n = {n}",
            [Point(float(r.cfl or 0.0), r.steps, r.wall_time, r.completed, r.error,
                            {"L_f (mm)": r.length, "D_f (mm)": r.diameter, "energy balance": r.energy_balance})
             for r in mine]))
    return series_table(rows, ("L_f (mm)", "D_f (mm)", "energy balance"))


def write_results(runs: Sequence[TaylorRun], path: pathlib.Path, quick: bool, elapsed: float) -> None:
    rows = []
    for r in runs:
        c = CASES[r.case]
        row = asdict(r)
        row.update(material=c.material, velocity=c.velocity, L_exp_mm=c.L_exp, D_exp_mm=c.D_exp,
                   length_error=r.length_error(c), diameter_error=r.diameter_error(c))
        rows.append({k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in row.items()})
    write_json(path, {"profile": "quick" if quick else "full", "elapsed_s": round(elapsed, 1),
                      "runs_wall_s": round(sum(r.wall_time for r in runs), 1), "L0_mm": L0_MM, "D0_mm": D0_MM,
                      "runs": rows})


def taylor_section(quick: bool, outdir: pathlib.Path, progress: Progress, reuse: bool = False,
                   dt_series: bool = False) -> str:
    """Run the profile, write the figures, taylor-results.json and the runs into outdir, return the section
    (with reuse, completed runs in outdir/taylor-runs are not rerun)."""
    outdir = pathlib.Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    start = progress.elapsed()
    runs: list[TaylorRun] = []
    for name, scheme, resolutions in plan(quick):
        runs += series(CASES[name], scheme, resolutions, outdir / "taylor-runs", progress, reuse)
    if dt_series:
        by = {(r.case, r.scheme, r.n): r for r in runs if r.cfl is None}
        for name, scheme, n in dt_plan(quick):
            factors = dt_factors(quick, name, scheme, n)
            if DECK_CFL not in factors:
                runs.append(dataclasses.replace(by[(name, scheme, n)], cfl=DECK_CFL))
            runs += series(CASES[name], scheme, (n,), outdir / "taylor-runs", progress, reuse, factors)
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
                  f"{', '.join(f'{f:g}' for f in FACTORS)} of fix sph/solid/dt (`-var cfl`; the "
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
            shutil.copyfile(outdir / source, taylor_dir() / name)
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
        names = copy_reference_logs(out / "taylor-runs", taylor_dir() / "reference", args.reference_logs)
        print(f"wrote {len(names)} reference logs into {taylor_dir() / 'reference'}")
    return 0
