"""The stability table: every case (examples/<case>, stability_cases) x variant x scheme, one run at a
time, tabulated (figures: stability_plots); a stopped run is a row.  ``--examples`` writes the example folders."""

from __future__ import annotations

import argparse
import json
import os
import pathlib
import tempfile
from collections.abc import Callable, Sequence

import numpy as np

from .. import schemes
from ..runs import Run
from . import stability_measures as sm
from .common import Progress, Variant, example_dir, write_json
from .reflogs import reference_log, reference_log_name, slug
from .stability_cases import CASES, Row, StabilityCase, plate_metrics, run_name, run_variant
from .stability_plots import FIGURES, plate_convergence_figure, summary_figure


def costs(quick: bool, names: Sequence[str] | None = None) -> list[float]:
    """Expected seconds of every run of the table, in the order they are run."""
    return [CASES[n].seconds[0 if quick else 1] for n in names or CASES for _ in CASES[n].variants(quick)]


def run_case(case: StabilityCase, quick: bool, work: pathlib.Path, progress: Progress) -> list[Run]:
    runs = []
    for v in case.variants(quick):
        progress.step(f"{case.name}: {v.label}, {schemes.load().label(v.scheme)}")
        r = run_variant(case, v, work / case.name / run_name(v))
        progress.note(f"{'completed' if r.completed else 'STOPPED: ' + sm.short_error(r.error)} ({r.wall_time:.1f} s)")
        runs.append(r)
    return runs


def evaluate(quick: bool, work: pathlib.Path, progress: Progress,
             names: Sequence[str] | None = None) -> dict[str, list[Row]]:
    """Run the cases; per case the (case, run, table row, case metrics) of each variant."""
    return {name: [(CASES[name], r, sm.table_row(r), CASES[name].metrics(r))
                   for r in run_case(CASES[name], quick, work, progress)] for name in names or CASES}


def _fmt(value: object, spec: str = ".2e") -> str:
    if value is None:
        return "–"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return "nan" if not np.isfinite(value) else format(value, spec)
    return str(value)


def _num(m: sm.Metrics, key: str) -> float:
    value = m.get(key)
    return float(value) if isinstance(value, (int, float)) and not isinstance(value, bool) else float("nan")


def case_note(case: StabilityCase, m: sm.Metrics) -> str:
    """The case-specific column of the table."""
    spacing = (f"nn spacing {_num(m, 'min_nn_spacing_ratio'):.2f}-{_num(m, 'max_nn_spacing_ratio'):.2f} dx"
               if np.isfinite(_num(m, "min_nn_spacing_ratio")) else "")
    if case.name == "oscillating-plate":
        parts = [f"period {_num(m, 'period_s'):.4f} s ({100 * _num(m, 'period_rel_error'):+.1f} % vs "
                 f"{_num(m, 'period_theory_s'):.3f})"] if np.isfinite(_num(m, "period_s")) else []
        return "; ".join(parts + ([spacing] if spacing else []))
    if case.name == "rubber-rings":
        if not spacing:
            return ""
        if "ring1_velocity_end" in m:
            spacing += (f"; ring vx {_num(m, 'ring1_velocity_start'):.2f} → "
                        f"{_num(m, 'ring1_velocity_end'):.2f} m/s")
        return spacing
    key, note = NOTES.get(case.name, ("", lambda m: ""))
    return note(m) if key in m else ""


# the case-specific column of the other cases: (the metric that must be there, the text)
NOTES: dict[str, tuple[str, Callable[[sm.Metrics], str]]] = {
    "stiff-contrast": ("steel_velocity_end", lambda m: f"steel vy {_num(m, 'steel_velocity_end'):.1f} m/s; max water "
                       f"p {_num(m, 'max_water_pressure_Pa') / 1e6:.0f} MPa"),
    "whipple-shield": ("cloud_length_m", lambda m: f"cloud L {1e3 * _num(m, 'cloud_length_m'):.1f} mm, W "
                       f"{1e3 * _num(m, 'cloud_width_m'):.1f} mm, front "
                       f"{_num(m, 'front_velocity_over_impact'):.2f} v0"),
    "degenerate": ("all_finite", lambda m: "finite" if m["all_finite"] else "NaN"),
    "interface-lattice": ("vmax_peak", lambda m: f"max \\|v\\| {_num(m, 'vmax_peak'):.1e} m/s, growth "
                          f"{_num(m, 'growth_per_dx_over_cl'):+.4f} per dx/c_L"),
    "resting-block": ("kinetic_ratio_late_to_early", lambda m: f"K late/early "
                      f"{_num(m, 'kinetic_ratio_late_to_early'):.2f}, max \\|v\\| end {_num(m, 'vmax_end'):.1e} m/s"),
}


def markdown_table(rows: Sequence[Row]) -> str:
    head = ("| case | variant | scheme | result | energy drift | min ρ/ρ₀ | max fallbacks | dt min (s) | "
            "dt max (s) | case metric |\n|---|---|---|---|---|---|---|---|---|---|\n")
    lines = []
    for case, run, row, m in rows:
        status = "completed" if row["completed"] else f"stopped: `{row.get('error', '')}`"
        drift = _fmt(row.get('energy_drift')) if case.energy_conserved else "n/a"
        lines.append(f"| {case.name} | {run.label} | {sm.scheme_label(run)} | {status} | "
                     f"{drift} | {_fmt(row.get('min_rho_rel'), '.3f')} | "
                     f"{_fmt(row.get('max_fallbacks'))} | {_fmt(row.get('dt_min'))} | {_fmt(row.get('dt_max'))} | "
                     f"{case_note(case, m)} |")
    return head + "\n".join(lines) + "\n"


def summary_sentences(rows: Sequence[Row]) -> str:
    """A few sentences from the numbers: per case, which scheme completed and with what drift."""
    out = []
    for name in CASES:
        sel = [(r, row, m) for c, r, row, m in rows if c.name == name]
        if not sel:
            continue
        parts, verdict = [], []
        for scheme in sm.SCHEMES:
            label = schemes.load().label(scheme)
            mine = [(r, row, m) for r, row, m in sel if r.scheme == scheme]
            if not mine:
                continue
            ok = [(r, row, m) for r, row, m in mine if row["completed"]]
            failed = [(r, row) for r, row, m in mine if not row["completed"]]
            drift = [abs(_num(row, "energy_drift")) for r, row, m in ok
                     if "energy_drift" in row and CASES[name].energy_conserved]
            text = f"{label} completed {len(ok)} of {len(mine)}"
            if drift:
                rho = min(_num(row, "min_rho_rel") for r, row, m in ok)
                text += f" (largest |energy drift| {max(drift):.1e}, min ρ/ρ₀ {rho:.2f})"
            broken = [r.label for r, row, m in ok if m.get("clumping_or_fracture")]
            if broken:
                text += f", completed but clumped or fractured: {', '.join(broken)}"
            if failed:
                text += ", stopped: " + ", ".join(
                    f"{r.label} at step {sm.stop_step(row)} ({sm.stop_kind(str(row.get('error', '')))})"
                    for r, row in failed)
            parts.append(text)
            if len(ok) == len(mine) and not broken:
                verdict.append(label)
        stable = (" Stable in every variant with " + " and ".join(verdict) + "." if verdict
                  else " No scheme is stable in every variant.")
        out.append(f"- **{name}**: " + "; ".join(parts) + "." + stable)
    return "\n".join(out) + "\n"


def scheme_sentence() -> str:
    """What each scheme of the table is, from examples/common/in.schemes."""
    table = schemes.load()
    return "; ".join(f"{table.label(s)} = `{table[s].keywords or 'the package defaults'}`" for s in sm.SCHEMES)


def stability_section(quick: bool, outdir: pathlib.Path, progress: Progress) -> str:
    """Run every case x scheme (the caller has planned ``costs(quick)`` into progress),
    write the figures into outdir and return the markdown section "## Stability"."""
    start = progress.elapsed()
    with tempfile.TemporaryDirectory(prefix="dsph-stability-") as work:
        # the runs' raw output (dumps, logs) is read into memory and then discarded
        results = evaluate(quick, pathlib.Path(work), progress)
    return section_from_results(quick, results, outdir, progress, progress.elapsed() - start)


def section_from_results(quick: bool, results: dict[str, list[Row]], outdir: pathlib.Path,
                         progress: Progress, elapsed: float) -> str:
    """The markdown section "## Stability" of evaluated cases, its figures into outdir."""
    outdir = pathlib.Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    rows = [x for v in results.values() for x in v]
    figures = []
    for name, items in results.items():
        fig = outdir / f"stability-{name}.png"
        try:
            FIGURES[name]([r for _, r, _, _ in items], fig)
            figures.append(fig.name)
        except Exception as exc:  # a figure must not hide the table
            progress.note(f"figure {fig.name} failed: {exc}")
    summary_figure(rows, outdir / "stability-energy.png")
    profile = "quick (coarse, short variants)" if quick else "full (the example resolutions)"
    text = ["## Stability", "",
            f"Profile: {profile}; {len(rows)} runs, {elapsed:.0f} s on this machine, one run at a time. "
            f"Schemes (examples/common/in.schemes): {scheme_sentence()}; every other keyword is that of the deck "
            "(`examples/<case>/in.<case>`). Energy drift = "
            "the final relative total-energy error of `compute sph/solid/conservation` (K + U, U = Σ m e); "
            "min ρ/ρ₀ over all atoms and steps; max fallbacks = the largest number of atoms on the "
            "correction-matrix fallback in one step; dt from `fix sph/solid/dt` (cfl 0.3). Nearest-neighbour "
            "(nn) spacing is the min and max over particles of the distance to the nearest particle of the "
            "same body, in initial spacings, over the dumped frames (< 0.5 clumping, > 1.5 a torn-off particle).",
            "", markdown_table(rows), "What the numbers say:", "", summary_sentences(rows),
            "![energy error per run](stability-energy.png)", ""]
    text += [f"![{f}]({f})" for f in figures]
    return "\n".join(text) + "\n"


def work_dir() -> pathlib.Path:
    return pathlib.Path(os.environ.get("DSPH_STABILITY_WORK", "/tmp/dsph-stability"))


def write_examples_from(results: dict[str, list[Row]]) -> None:
    """Each evaluated case's example folder: results.json, figure and reference logs."""
    for name, items in results.items():
        folder = example_dir(name)
        case = CASES[name]
        data: dict[str, object] = {"case": case.title, "profile": "full",
                                   "command": f"python -m lammps_dsph stability --examples --case {name}",
                                   "schemes": {s: schemes.load()[s].keywords for s in sm.SCHEMES}}
        variants: dict[str, object] = {}
        refdir = folder / "reference"
        for old in list(refdir.glob(f"log.{name}.*.ref")) + list(refdir.glob(f"log.*.{name}.*.g++.*")):
            old.unlink()
        refdir.mkdir(exist_ok=True)
        for _, run, row, m in items:
            variants[sm.title(run)] = {"variables": dict(run.variables), **row, **m}
            refname = reference_log_name(run.text or "", f"{name}.{slug(run.label)}.{run.scheme}")
            (refdir / refname).write_text(reference_log(run.text, keep_rows=12) if run.text else "(no log)\n")
        data["variants"] = variants
        old_results = folder / case.results
        if old_results.exists() and "period_convergence" in json.loads(old_results.read_text()):
            data["period_convergence"] = json.loads(old_results.read_text())["period_convergence"]
        write_json(old_results, data, indent=2)
        FIGURES[name]([r for _, r, _, _ in items], folder / case.figure)


PLATE_CONVERGENCE_DX = (0.004, 0.002, 0.001)


def plate_convergence(progress: Progress, dxs: Sequence[float] = PLATE_CONVERGENCE_DX,
                      tend: str = "0.36", names: Sequence[str] = ("sph_contact", "dsph")) -> dict[str, object]:
    """The plate's period against plate theory at several spacings, per scheme with artificial stress, into
    examples/oscillating-plate/results.json ("period_convergence"; other schemes' series are kept)."""
    case = CASES["oscillating-plate"]
    path = example_dir(case.name) / "results.json"
    data = json.loads(path.read_text())
    series: dict[str, list[sm.Metrics]] = dict(data.get("period_convergence", {}).get("series", {}))
    progress.plan([case.seconds[1] * (0.002 / dx) ** 3 for _ in names for dx in dxs])
    for scheme in names:
        series[scheme] = []
        for dx in dxs:
            v = Variant(f"artificial stress, dx {dx * 1e3:g} mm", scheme,
                        variables={"astress": f"artificial_stress 0.3 4 {dx}", "dx": str(dx), "every": "1",
                                   "tend": tend})
            progress.step(f"plate convergence: {v.label}, {schemes.load().label(scheme)}")
            run = run_variant(case, v, work_dir() / "plate-convergence" / run_name(v))
            row: sm.Metrics = {"dx_m": dx, "particles_across": round(0.02 / dx), **sm.table_row(run),
                            **plate_metrics(run)}
            progress.note(f"period {_num(row, 'period_s'):.4f} s ({run.wall_time:.0f} s)")
            series[scheme].append(row)
    out: dict[str, object] = {"command": "python -m lammps_dsph stability --plate-convergence",
                              "period_theory_s": sm.plate_period_theory(), "tend_s": float(tend), "series": series}
    data["period_convergence"] = out
    write_json(path, data, indent=2)
    plate_convergence_figure(out, example_dir(case.name) / "period-convergence.png")
    return out


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--quick", action="store_true", help="small/short variants (a few minutes)")
    parser.add_argument("--out", default="report", help="folder for stability.md and the figures")
    parser.add_argument("--examples", action="store_true",
                        help="full profile into the example folders (results.json, figures, reference logs)")
    parser.add_argument("--case", action="append", choices=list(CASES), help="only these cases (with --examples)")
    parser.add_argument("--plate-convergence", action="store_true",
                        help="the plate's period at dx 4, 2, 1 mm (examples/oscillating-plate/results.json)")
    parser.add_argument("--scheme", action="append", choices=list(sm.SCHEMES),
                        help="with --plate-convergence: only these schemes (the other series are kept)")


def job(args: argparse.Namespace) -> int:
    progress = Progress("stability")
    if args.plate_convergence:
        plate_convergence(progress, names=args.scheme or ("sph_contact", "dsph"))
        return 0
    if args.examples:
        progress.plan(costs(False, args.case))
        write_examples_from(evaluate(False, work_dir(), progress, args.case))
        return 0
    out = pathlib.Path(args.out)
    progress.plan(costs(args.quick))
    text = stability_section(args.quick, out, progress)
    (out / "stability.md").write_text(text)
    print(f"wrote {out / 'stability.md'}")
    return 0
