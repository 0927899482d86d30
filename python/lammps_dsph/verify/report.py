"""The verification report (``make report``): error against run time of each problem and scheme over a
series of resolutions, then the piston, failure, stability and Taylor sections; report/index.md, results.json and
figures.  A failed run is a FAILED row, a failed section a FAILED section."""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import re
import traceback
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

from ..inprocess import run_inprocess
from ..session import repo_root
from . import problems as pb
from . import stability, taylor
from .common import Progress
from .workprecision import FLOOR, REPEATS, SHORT_RUN, Problem, Row, figures, pareto, problem_summary, table

BIMATERIAL_BAR_METRICS = ["interface_stress", "interface_stress_L1", "interface_velocity"]
PROBLEMS = [
    Problem("function-tests-1d", "Function tests, 1D (the paper's set-up refined)", ["value", "gradient"],
            "The paper's eq (7)/(9) tests (examples/function-tests/in.function-tests, `-var k K`): 20K "
            "particles at spacing 1/K, h = 1.5/K, the two particles after the interface displaced over a "
            "5 x 5 sweep of the paper's ranges; largest error at the interface particle (x = 10), relative "
            "to the exact value 100 and derivative 10. n = K. Run time: the whole sweep (25 evaluations).",
            spacing_label="particle spacing (1/K)"),
    Problem("function-tests-2d", "Function tests, 2D analogue (curved interface)", ["value", "gradient"],
            "Jittered particles (±0.25 spacing), a circular interface, a field constant (value test) or "
            "linear (gradient test) on each side with different constants and slopes "
            "(in.function-tests-nd -var dim 2 -var shape curved -var k K: spacing 1/K on the same domain); "
            "largest relative error over all particles (gradient: over the particles without a DSPH "
            "fallback). Run time: one evaluation including set-up.", spacing_label="particle spacing (1/K)"),
    Problem("function-tests-3d", "Function tests, 3D analogue (spherical interface)", ["value", "gradient"],
            "As the 2D analogue in 3D (in.function-tests-nd -var dim 3 -var shape curved -var k K).",
            spacing_label="particle spacing (1/K)"),
    Problem("bars-steel", "Identical elastic steel bars",
            ["interface_stress", "interface_stress_L1", "striker_residual", "interface_velocity"],
            "Steel onto steel at 20 m/s in 1D strain (examples/bars/in.bars; 2D plane strain, periodic "
            "across): interface stress 453.9 MPa and velocity v/2 at t = T/4 (T = 2L/c_L), "
            "the exact answer of the deck's model (linear EOS in ρ, hypoelastic deviator: two shocks; "
            "materials.finite_strain_interface), 7.0e-4 above the acoustic ρ c_L v/2 = 453.6 MPa; "
            "striker at rest after the contact time (residual 0) and the exact piecewise-linear striker mean "
            "velocity in time (history). Interface stress and velocity = the mean -σxx and vx of the "
            "particles within L/4 of the interface; interface stress L1 = the mean over those particle "
            "columns of |column mean / exact - 1| (the zone's error without the cancellation of errors of "
            "opposite sign that its mean allows). n = particles per bar.", spacing_label="particle spacing (m)",
            history_label="|striker mean velocity - exact| / v"),
    Problem("bars-aluminium", "Steel onto aluminium (bimaterial bars)", BIMATERIAL_BAR_METRICS,
            "Steel onto 6061 aluminium at 20 m/s: interface stress 243.3 MPa and velocity 14.639 m/s at "
            "t = T/4, the exact answer of the model (finite strain, as for the identical bars; the acoustic "
            "Z1 Z2 v/(Z1+Z2) = 243.1 MPa is 8.2e-4 below it); the errors are measured as for the "
            "identical bars.", spacing_label="particle spacing (m)"),
    Problem("bars-aluminium-steel", "Aluminium onto steel (light onto heavy)", BIMATERIAL_BAR_METRICS,
            "6061 aluminium onto steel at 20 m/s, the reverse of the problem above (the striker rebounds): "
            "interface stress and velocity at t = T/4 (T = 2L/c_L of aluminium) against the exact "
            "(finite-strain) answer, measured as for the identical bars. No smd/ulsph column: its deck has "
            "a steel striker.", spacing_label="particle spacing (m)"),
    Problem("separating-blocks", "Separating blocks (exact answer: nothing happens)",
            ["spurious_von_mises", "spurious_pressure", "target_velocity"],
            "examples/separating-blocks: an elastic steel block (20 x 10 mm) moving away at 20 m/s from an "
            "elastic aluminium block at rest, in contact at t = 0, free surfaces, run to t = L/c_L. Errors: "
            "the largest von Mises stress and |pressure| over all particles and times, relative to the stress "
            "the same blocks would carry if they collided at 20 m/s (Z1 Z2 v/(Z1+Z2) = 243.1 MPa), and the "
            "target's final mean velocity / v (exact 0). n = particles along a block (n/2 across).",
            spacing_label="particle spacing (m)",
            history_label="max von Mises stress / 243.1 MPa (exact 0)",
            history_xlabel="simulated time t / (L/c_L)"),
    Problem("shock-tube", "Shock tube, Liu & Liu (2003) set-up", ["L1_rho", "L1_u", "L1_p", "L1_rho_contact"],
            "examples/shock-tube/in.shock-tube: 400k particles of equal mass for resolution factor k (n = "
            "particles), ρ 1 / 0.25, p 1 / 0.1795; L1 errors over |x| < 0.5 at t = 0.2 against the exact "
            "Riemann solution, and of ρ within 0.05 of the exact contact (x = 0.1346). The two sides of the "
            "diaphragm are two atom types: DSPH treats the contact discontinuity as an interface. "
            "History: L1 ρ error of the finest run of each scheme against "
            "the exact solution at the same time, 10 frames.", spacing_label="1 / particles (∝ spacing)",
            history_label="L1 ρ error against the exact solution at time t", history_xlabel="simulated time t"),
    Problem("sod", "Sod (1978) shock tube", ["L1_rho", "L1_u", "L1_p", "L1_rho_contact"],
            "in.shock-tube -var problem sod: ρ 1 / 0.125, p 1 / 0.1, γ = 1.4, 720k particles of equal mass "
            "(640k on the left), dt = 0.0025/k, t = 0.2; exact p* = 0.30313, u* = 0.92745, contact at "
            "x = 0.1855. L1 errors and history as for the Liu & Liu set-up.", spacing_label="1 / particles (∝ spacing)",
            history_label="L1 ρ error against the exact solution at time t", history_xlabel="simulated time t"),
]


@dataclass(frozen=True)
class Profile:
    bars: tuple[int, ...]
    bars_peer: tuple[int, ...]
    separating: tuple[int, ...]
    ft_1d: tuple[int, ...]
    ft_nd: tuple[int, ...]
    shock: tuple[int, ...]
    sod: tuple[int, ...]


QUICK = Profile(bars=(12, 25, 50, 100), bars_peer=(12, 25, 50, 100), separating=(8, 16, 32, 64),
                ft_1d=(1, 2, 4, 8), ft_nd=(1, 2, 3, 4), shock=(1, 2, 3, 4), sod=(1, 2, 3, 4))
FULL = Profile(bars=(25, 50, 100, 200, 400), bars_peer=(25, 50, 100, 200), separating=(10, 20, 40, 80),
               ft_1d=(1, 2, 4, 8, 16), ft_nd=(1, 2, 3, 4, 5), shock=(1, 2, 3, 4, 6), sod=(1, 2, 3, 4, 6))


def costs(p: Profile, groups: Sequence[str] = ("ft", "bars", "blocks", "shock-tubes")) -> list[float]:
    """Expected seconds of every run of the problems, in the order ``problem_rows`` runs them."""
    return ((pb.function_test_costs(p.ft_1d, p.ft_nd) if "ft" in groups else [])
            + (pb.bar_costs(p.bars, p.bars_peer) if "bars" in groups else [])
            + (pb.separating_costs(p.separating) if "blocks" in groups else [])
            + (pb.shock_costs(p.shock, pb.LIU) + pb.shock_costs(p.sod, pb.SOD) if "shock-tubes" in groups else []))


def problem_rows(root: str, p: Profile, progress: Progress, groups: Sequence[str] = ("ft", "bars", "blocks",
                                                                                    "shock-tubes")) -> list[Row]:
    """The rows of the problems of ``groups``, in the report's order."""
    shock_deck = os.path.join(root, "examples", "shock-tube", "in.shock-tube")
    rows = pb.function_test_problems(root, p.ft_1d, p.ft_nd, progress) if "ft" in groups else []
    if "bars" in groups:
        rows += pb.bar_problems(os.path.join(root, "examples", "bars", "in.bars"), p.bars, progress, peer_root=root,
                                peer_resolutions=p.bars_peer)
    if "blocks" in groups:
        rows += pb.separating_problem(root, p.separating, progress)
    if "shock-tubes" in groups:
        rows += pb.shock_problem(shock_deck, p.shock, progress, pb.LIU) + pb.shock_problem(shock_deck, p.sod,
                                                                                           progress, pb.SOD)
    return rows


@dataclass
class Section:
    """A section of another module: its title, what it costs, and how to make it."""

    title: str
    costs: list[float]
    make: Callable[[Progress], str]


def sections(quick: bool, outdir: Path, dt_series: bool = False) -> list[Section]:
    """The stability table and the Taylor bar (with its time-step series if asked)."""
    from . import axisymmetric, failure_report, piston_check
    return [Section("Elastic-plastic piston", piston_check.costs(quick),
                    lambda progress: piston_check.piston_section(quick, outdir, progress)),
            Section("Failure models", [], lambda progress: failure_report.failure_section()),
            Section("Stability", stability.costs(quick),
                    lambda progress: stability.stability_section(quick, outdir, progress)),
            Section("Taylor bar", taylor.costs(quick, dt_series),
                    lambda progress: taylor.taylor_section(quick, outdir, progress, dt_series=dt_series)),
            Section("Axisymmetric (r-z)", [],
                    lambda progress: axisymmetric.report_section(quick))]


def run_section(section: Section, progress: Progress) -> tuple[str, str]:
    """The section's markdown; if it raises, a FAILED section that says why."""
    try:
        return section.title, section.make(progress)
    except Exception as exc:  # the report survives a broken section, and says so
        progress.note(f"section {section.title} FAILED: {type(exc).__name__}: {exc}")
        where = traceback.format_exc(limit=-3).strip().replace("\n", "\n    ")
        return section.title, (f"## {section.title}: FAILED\n\nThis section failed: {type(exc).__name__}: "
                               f"{' '.join(str(exc).split())[:300]}\n\n    {where}\n")


def machine_info() -> dict[str, str]:
    info = {"host": platform.node(), "cores": str(os.cpu_count()), "python": platform.python_version(),
            "platform": platform.platform(), "cpu": platform.processor() or platform.machine()}
    try:
        with open("/proc/cpuinfo") as fh:
            names = [x.split(":", 1)[1].strip() for x in fh if x.startswith("model name")]
        if names:
            info["cpu"] = names[0]
    except OSError:
        pass
    try:
        info["load"] = " ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        pass
    try:
        import lammps

        info["lammps_python"] = str(lammps.__version__)
    except ImportError as exc:  # the report still runs
        info["lammps_python"] = f"unknown ({exc})"
    version = run_inprocess(None, {}, lambda session: str(session.lmp.version()), label="LAMMPS version")
    info["lammps_version"] = version.result if version.result is not None else f"unknown ({version.error})"
    return info


def _toc_entry(markdown: str, fallback: str) -> tuple[str, str]:
    """Title (first heading) and summary (first paragraph line) of a markdown section."""
    title, summary = fallback, ""
    for line in markdown.splitlines():
        s = line.strip()
        if s.startswith("#") and title == fallback:
            title = s.lstrip("#").strip()
        elif s and not s.startswith(("#", "!", "|", "```", "<")) and not summary:
            summary = s
        if title != fallback and summary:
            break
    return title, (summary[:300] + ("…" if len(summary) > 300 else ""))


def _anchor(title: str) -> str:
    return re.sub(r"[^a-z0-9 -]", "", title.lower()).strip().replace(" ", "-")


def write(rows: Sequence[Row], folder: str, quick: bool, elapsed: float,
          extra: Sequence[tuple[str, str]] = (), info: dict[str, str] | None = None) -> str:
    os.makedirs(folder, exist_ok=True)
    info = info or {}
    specs = [p for p in PROBLEMS if any(r.problem == p.name for r in rows)]
    lines = ["# SPH-DSPH verification report: error against run time", "",
             f"Generated {datetime.datetime.now().isoformat(timespec='seconds')} "
             f"on {info.get('host', platform.node())} "
             f"({info.get('cores', os.cpu_count())} cores, {info.get('cpu', platform.machine())}), "
             f"1 MPI rank, profile {'quick' if quick else 'full'}, {elapsed:.0f} s in all.",
             f"LAMMPS {info.get('lammps_version', '?')} (Python module {info.get('lammps_python', '?')}), "
             f"the same `lmp`/wheel for sph/solid (plugin) and MACHDYN smd/ulsph; load average at the start "
             f"{info.get('load', '?')}.", "",
             "Run time = LAMMPS's loop time (the function tests: the whole evaluation, set-up included); it is "
             "noisy: the machine has 2 cores shared with other jobs. Runs shorter than "
             f"{SHORT_RUN:g} s are repeated {REPEATS} times and the median is reported. An error of exactly 0 is "
             f"plotted at {FLOOR:g}. A failed run is a row of its table (FAILED) and has no point. The schemes "
             "are those of examples/common/in.schemes.", ""]
    lines += ["## Summary", ""]
    lines += [f"- {problem_summary(rows, spec)}" for spec in specs]
    lines += [""] + [f"- **{t}** (section below): {s}" for t, s in (_toc_entry(md, name) for name, md in extra)]
    lines += ["", "## Contents", ""]
    lines += [f"- [{spec.title}](#{_anchor(spec.name)})" for spec in specs]
    for name, md in extra:
        title, summary = _toc_entry(md, name)
        lines.append(f"- [{title}](#{_anchor(title)})" + (f": {summary}" if summary else ""))
    lines.append("")
    for spec in specs:
        lines += [f"## {spec.name}", "", f"*{spec.title}.* {spec.intro}", ""]
        shown = set()
        for error in spec.errors:
            for name in figures(rows, spec.name, error, folder, spec):
                if name not in shown:
                    lines.append(f"![{name}]({name})")
                    shown.add(name)
            best = pareto(rows, spec.name, error)
            lines += ["", f"Pareto-best for {error.replace('_', ' ')}: {', '.join(best) or 'none'}.", ""]
        lines += [*table(rows, spec), ""]
    for _, md in extra:
        lines += [md.rstrip(), ""]
    path = os.path.join(folder, "index.md")
    with open(path, "w") as fh:
        fh.write("\n".join(lines))
    with open(os.path.join(folder, "results.json"), "w") as fh:
        json.dump({"machine": info, "quick": quick, "elapsed_s": elapsed, "rows": [asdict(r) for r in rows]},
                  fh, indent=1)
    return path


def main(root: str, quick: bool = False, dt_series: bool = False, folder: str | None = None,
         progress: Progress | None = None) -> str:
    """Run the report on the examples of ``root`` into ``folder`` (default root/report)."""
    prof = QUICK if quick else FULL
    folder = folder or os.path.join(root, "report")
    os.makedirs(folder, exist_ok=True)
    extra = sections(quick, Path(folder), dt_series)
    progress = progress or Progress("report")
    progress.plan(costs(prof) + [c for s in extra for c in s.costs])
    info = machine_info()
    rows = problem_rows(root, prof, progress)
    made = [run_section(s, progress) for s in extra]
    return write(rows, folder, quick, progress.elapsed(), made, info)


# the groups ``refresh`` can run again: the problems of each (rows of results.json), or
# for "stability" and "taylor" no problem but the report's section of that title
REFRESH_GROUPS: dict[str, Callable[[str], bool]] = {
    "bars": lambda problem: problem.startswith("bars-"),
    "blocks": lambda problem: problem == "separating-blocks",
    "shock-tubes": lambda problem: problem in ("shock-tube", "sod"),
    "stability": lambda problem: False,
    "taylor": lambda problem: False,
}


def refresh(root: str, group: str, folder: str | None = None, progress: Progress | None = None) -> str:
    """Run one group of ``REFRESH_GROUPS`` again (full profile) and rewrite the report in ``folder``, keeping
    the other rows (results.json) and sections (index.md)."""
    if group not in REFRESH_GROUPS:
        raise ValueError(f"report refresh: unknown group {group!r}; expected one of {sorted(REFRESH_GROUPS)}")
    from . import failure_report

    folder = folder or os.path.join(root, "report")
    for name in ("results.json", "index.md"):
        if not os.path.isfile(os.path.join(folder, name)):
            raise FileNotFoundError(f"report refresh: no report to refresh in {folder} (no {name}); "
                                    "make it first with `python -m lammps_dsph report`")
    progress = progress or Progress(f"report {group}")
    # the failure section reads the failure examples' results.json: always current
    remade: dict[str, str] = {"Failure models": failure_report.failure_section()}
    if group == "stability":
        # the full profile is that of the examples: one evaluation writes the report's
        # section and the examples' results.json, figures and logs
        progress.plan(stability.costs(False))
        start = progress.elapsed()
        results = stability.evaluate(False, stability.work_dir(), progress)
        stability.write_examples_from(results)
        remade["Stability"] = stability.section_from_results(False, results, Path(folder), progress,
                                                             progress.elapsed() - start)
        fresh: list[Row] = []
    elif group == "taylor":
        # with the time-step series; the example keeps a copy of the results and figures
        progress.plan(taylor.costs(False, True))
        remade["Taylor bar"] = taylor.taylor_section(False, Path(folder), progress, dt_series=True)
        taylor.copy_to_example(Path(folder))
        fresh = []
    else:
        progress.plan(costs(FULL, (group,)))
        fresh = problem_rows(root, FULL, progress, (group,))
    # read after the runs, so that a refresh of another group in the meantime is kept
    with open(os.path.join(folder, "results.json")) as fh:
        old = json.load(fh)
    with open(os.path.join(folder, "index.md")) as fh:
        text = fh.read()
    kept = [Row(**r) for r in old["rows"] if not REFRESH_GROUPS[group](r["problem"])]
    order = [spec.name for spec in PROBLEMS]
    rows = sorted(kept + fresh, key=lambda r: order.index(r.problem))
    extra = []
    titles = ("Elastic-plastic piston", "Failure models", "Stability", "Taylor bar")
    for title in titles:
        start = text.find(f"\n## {title}")
        if start < 0:
            continue
        nxt = [text.find(f"\n## {t}", start + 1) for t in titles[1:]]
        ends = [e for e in nxt if e > start]
        extra.append((title, remade.get(title, text[start + 1:min(ends) if ends else len(text)])))
    return write(rows, folder, bool(old.get("quick")), float(old.get("elapsed_s", 0.0)), extra,
                 old.get("machine"))


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--quick", action="store_true", help="the quick profile (coarse resolutions, a few minutes)")
    parser.add_argument("--dt-series", action="store_true",
                        help="add the time-step series (CFL 0.3, 0.15, 0.075) of the Taylor bar")
    parser.add_argument("--only", choices=sorted(REFRESH_GROUPS),
                        help="run only this group of problems again and rewrite the report with the rest as it is")


def job(args: argparse.Namespace) -> int:
    if args.only:
        print(f"Report: {refresh(repo_root(), args.only)}")
    else:
        print(f"Report: {main(repo_root(), quick=args.quick, dt_series=args.dt_series)}")
    return 0
