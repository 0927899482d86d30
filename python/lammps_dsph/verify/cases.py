"""The paper's Section 4 impact cases (examples/<case>, on examples/common/in.blocks2d): each variant is a
named scheme plus deck variables; runs, results.json and reference logs (measures and figures: case_figures)."""

from __future__ import annotations

import argparse
import os
import shutil
import time
from collections.abc import Callable
from dataclasses import dataclass, field

from ..runs import run_deck
from ..session import repo_root
from . import case_figures as cf
from .common import Case, Progress, Variant, write_json
from .reflogs import reference_log_name, slug

HISTORY_COLUMNS = ("step", "v_striker", "v_target", "gap", "A_sxx", "A_exx", "A_p", "A_Y", "A_e", "etotal")


@dataclass
class PaperCase(Case):
    """A case of the paper: its variants, its figures and its metrics."""

    variants: list[Variant] = field(default_factory=list)
    figure: Callable[[cf.Runs, str], None] = cf.case1_figure
    metrics: Callable[[cf.Runs], cf.Metrics] = cf.case1_metrics


SPH = "paper_sph"
DSPH_DENSITY_PAPER = "paper_dsph_density"
DEFAULTS = "dsph"
TOGETHER = {"vtarget": "300.0", "hold": "0"}


def variants(*specs: tuple[str, str] | tuple[str, str, dict[str, str]]) -> list[Variant]:
    """(label, scheme[, deck variables]) of each variant of a case."""
    return [Variant(s[0], s[1], variables=s[2] if len(s) > 2 else {}) for s in specs]


CASES: dict[str, PaperCase] = {c.name: c for c in (
    PaperCase("steel-aluminium-140",
              "Case 1: steel onto aluminium at 140 m/s, SPH vs DSPH density (paper Figs 4-5)",
              variants(("SPH", SPH), ("DSPH density (paper)", DSPH_DENSITY_PAPER),
                       ("DSPH (package defaults)", DEFAULTS), ("SPH, 4000 steps", SPH, {"steps": "4000"}),
                       ("DSPH (package defaults), 4000 steps", DEFAULTS, {"steps": "4000"})),
              cf.case1_figure, cf.case1_metrics),
    PaperCase("steel-aluminium-300",
              "Case 2: steel onto aluminium at 300 m/s, stress-strain at point A (paper Figs 6-7)",
              variants(("SPH", SPH), ("DSPH density (paper)", DSPH_DENSITY_PAPER),
                       ("DSPH (package defaults)", DEFAULTS)),
              cf.case2_figure, cf.case2_metrics),
    PaperCase("steel-steel-20",
              "Case 3: steel onto steel at 20 m/s, no artificial viscosity, SPH vs DSPH strain rate (paper Fig. 9)",
              variants(("SPH", SPH), ("SPH density, DSPH strain (paper)", "paper_dsph_strain"),
                       ("DSPH density and strain (paper)", "paper_dsph"),
                       ("DSPH density, SPH strain, contact", "dsph_sph_strain"),
                       ("DSPH (package defaults)", DEFAULTS)),
              cf.case3_figure, cf.case3_metrics),
    PaperCase("cspm-dsph-summation",
              "Case 4: CSPM vs DSPH summation density, set-up of case 1 (paper Fig. 8, eq. 13)",
              variants(("CSPM summation (paper)", "paper_cspm_density"),
                       ("DSPH summation (paper)", DSPH_DENSITY_PAPER),
                       ("CSPM summation, contact", "cspm_density"), ("DSPH summation, contact", DEFAULTS)),
              cf.case4_figure, cf.case1_metrics),
    PaperCase("dsph-energy", "Case 5: DSPH energy, set-up of case 2 (paper Figs 10-11)",
              variants(("DSPH density (d)", DSPH_DENSITY_PAPER),
                       ("DSPH density + energy (ed)", "paper_dsph_energy")),
              cf.case5_figure, cf.case5_metrics),
    PaperCase("same-material",
              "Case 6: same-material interface (two steel blocks) and no relative velocity (paper Section 4.1)",
              variants(("SPH", SPH), ("DSPH density (paper)", DSPH_DENSITY_PAPER),
                       ("DSPH (package defaults)", DEFAULTS), ("SPH, moving together", SPH, TOGETHER),
                       ("DSPH, moving together", DEFAULTS, TOGETHER)),
              cf.case6_figure, cf.case6_metrics),
    PaperCase("composite-beam", "Case 7: bonded composite beam under a couple (paper Section 4.2)",
              variants(("DSPH strain, discontinuous (paper)", "dsph_paper_interface", {"cont": "0"}),
                       ("DSPH strain, declared continuous", "dsph_paper_interface", {"cont": "1"}),
                       ("SPH strain, discontinuous", "dsph_sph_strain_paper_interface", {"cont": "0"}),
                       ("DSPH (package defaults), discontinuous", DEFAULTS, {"cont": "0"}),
                       ("DSPH (package defaults), declared continuous", DEFAULTS, {"cont": "1"})),
              cf.case7_figure, cf.case7_metrics),
)}


def run_variants(case: PaperCase, folder: str, progress: Progress) -> cf.Runs:
    """Every variant of a case, one run at a time, its files in folder/out/<variant>."""
    progress.plan([1.0] * len(case.variants))
    runs: cf.Runs = {}
    for v in case.variants:
        progress.step(f"{case.name}: {v.label}")
        run = runs[v.label] = run_deck(case.deck, v.deck_variables(), label=v.label, history=HISTORY_COLUMNS,
                                       out_dir=os.path.join(folder, "out", slug(v.label)))
        progress.note(f"{'ok' if run.completed else 'FAILED (' + run.error + ')'}, {run.wall_time:.1f} s")
    return runs


def run_case(name: str, root: str, progress: Progress | None = None) -> dict[str, object]:
    """Run a case's variants; write its figures, results.json and reference logs."""
    case = CASES[name]
    folder = os.path.join(root, "examples", name)
    runs = run_variants(case, folder, progress or Progress(f"case {name}"))
    case.figure(runs, folder)
    results: dict[str, object] = {"case": case.title,
                                  "variants": {v.label: v.describe() for v in case.variants},
                                  "metrics": case.metrics(runs)}
    write_json(os.path.join(folder, "results.json"), results, indent=2)
    refdir = os.path.join(folder, "reference")
    shutil.rmtree(refdir, ignore_errors=True)
    os.makedirs(refdir)
    for label, r in runs.items():
        if os.path.exists(r.log):
            shutil.copy(r.log, os.path.join(refdir, reference_log_name(r.log, slug(label))))
    return results


def flagship_job(args: argparse.Namespace) -> int:
    """Case 1 of the paper with SPH and DSPH side by side, and a table of its metrics (make run)."""
    start = time.perf_counter()
    name = "steel-aluminium-140"
    print(CASES[name].title)
    metrics = run_case(name, repo_root())["metrics"]
    assert isinstance(metrics, dict)
    rows = [("steel centre-of-mass velocity at step 1400 (m/s)", "striker_com_velocity_end", "{:.2f}", 1.0),
            ("aluminium centre-of-mass velocity (m/s)", "target_com_velocity_end", "{:.2f}", 1.0),
            ("gap between the blocks (mm)", "gap_end_m", "{:.3f}", 1e3),
            ("max |rho/rho0 - 1|, steel column at the interface", "steel_first_column_max_abs_rho_rel", "{:.2e}", 1.0),
            ("total energy change (relative)", "energy_change_rel", "{:.1e}", 1.0),
            ("wall time (s)", "wall_time_s", "{:.2f}", 1.0)]
    labels = [lab for lab in metrics if "4000" not in lab]
    print()
    print(f"{'metric':52s}" + "".join(f"{lab[:24]:>26s}" for lab in labels))
    for title, key, fmt, scale in rows:
        cells = [fmt.format(metrics[lab][key] * scale) if metrics[lab].get(key) is not None else
                 "stopped" if not metrics[lab]["completed"] else "-" for lab in labels]
        print(f"{title:52s}" + "".join(f"{c:>26s}" for c in cells))
    print()
    print("Pictures: " + ", ".join(os.path.join("examples", name, p) for p in
                                  ("deformation.png", "steel-density.png", "striker-velocity.png")))
    print(f"Metrics:  examples/{name}/results.json   (total {time.perf_counter() - start:.1f} s)")
    late = {lab: metrics[lab].get("striker_com_velocity_end") for lab in metrics if "4000" in lab}
    print("Steel centre-of-mass velocity at step 4000 (200 us): " +
          ", ".join(f"{lab.replace(', 4000 steps', '')}: {v:.2f} m/s" for lab, v in late.items() if v is not None))
    print("Paper (Fig. 4): SPH - the steel sticks to the aluminium, which fractures at the interface;")
    print("DSPH - the steel rebounds.  See examples/README.md for what we measure, case by case.")
    return 0


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("name", help="case folder name under examples/, or 'all'")


def job(args: argparse.Namespace) -> int:
    names = list(CASES) if args.name == "all" else [args.name]
    for name in names:
        if name not in CASES:
            print(f"unknown case '{name}'; known: {', '.join(CASES)}")
            return 2
        print(CASES[name].title)
        run_case(name, repo_root())
        print(f"  results: examples/{name}/results.json")
    return 0
