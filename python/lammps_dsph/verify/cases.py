"""The paper's Section 4 impact cases: variants, metrics, figures, results.json.

``python -m lammps_dsph case NAME`` runs one case; ``make run`` runs the flagship
(case 1).  Each case folder under examples/ holds its deck, which includes the common
scene (examples/common/in.blocks2d) and writes ``history.txt`` and ``final.dump``
into ``-var out DIR``; a variant is a named scheme (examples/common/in.schemes) plus
the case's own deck variables.  This module runs them (runs.run_deck), measures and
plots.
"""

from __future__ import annotations

import argparse
import glob
import json
import os
import shutil
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from .. import schemes
from ..dumps import Array, Frame, read_dump
from ..runs import Run, run_deck
from ..session import repo_root
from .materials import AL_6061, SHOCK, STEEL_4340, ShockSolid, hugoniot_interface
from .plots import pyplot
from .progress import Progress
from .reflogs import reference_log_name, slug

DX = 0.005
HISTORY_COLUMNS = ("step", "v_striker", "v_target", "gap", "A_sxx", "A_exx", "A_p", "A_Y", "A_e", "etotal")

Runs = dict[str, Run]
Metrics = dict[str, object]


@dataclass(frozen=True)
class Variant:
    """A named scheme and the case's own deck variables."""

    scheme: str
    variables: Mapping[str, str] = field(default_factory=dict)

    def deck_variables(self) -> dict[str, str]:
        return {"scheme": self.scheme, **self.variables}

    def describe(self) -> dict[str, str]:
        return {"scheme": self.scheme, "keywords": schemes.load()[self.scheme].keywords, **self.variables}


@dataclass
class Case:
    name: str
    title: str
    deck: str
    variants: dict[str, Variant]
    figure: Callable[[Case, Runs, str], None]
    metrics: Callable[[Case, Runs], Metrics]
    common_hugoniot: float = 0.0  # 1D Hugoniot-matched interface pressure, if relevant


# ---------------------------------------------------------------- measures of the two-block scene


def steel_first_column(final: Frame, dx: float) -> Array:
    """rho/rho0 - 1 of the striker column next to the interface (initial x in (-dx, 0))."""
    striker = final["type"] == 1
    x = final["x"][striker]
    col = x >= np.max(x) - 0.5 * dx   # the rightmost striker column after the impact
    return np.asarray(final["c_solid[20]"][striker][col], dtype=float)


def paper_numbering(final: Frame, nx: int, ny: int) -> NDArray[np.intp]:
    """Order of the striker particles as in the paper's Fig. 5: the rightmost
    column first, each column from the bottom up (1..ny, ny+1..2ny, ...)."""
    striker = np.where(final["type"] == 1)[0]
    ids = final["id"][striker]
    # the deck creates the striker row by row from the bottom-left: id = row*nx + col + 1
    row = ((ids - 1) // nx).astype(int)
    col = ((ids - 1) % nx).astype(int)
    number = (nx - 1 - col) * ny + row + 1
    return striker[np.argsort(number)]


def gap(final: Frame, dx: float) -> float:
    """Smallest distance between a striker and a target particle, minus the spacing."""
    one, two = final["type"] == 1, final["type"] == 2
    s = np.stack([final["x"][one], final["y"][one]], axis=1)
    t = np.stack([final["x"][two], final["y"][two]], axis=1)
    return float(np.min(np.linalg.norm(s[:, None, :] - t[None, :, :], axis=2)) - dx)


def _status(run: Run) -> Metrics:
    out: Metrics = {"completed": run.completed, "wall_time_s": round(run.wall_time, 3)}
    if not run.completed:
        out["error"] = run.error
    return out


def summarize(run: Run, dx: float) -> Metrics:
    out = _status(run)
    if not run.completed or run.final is None:
        return out
    out["striker_com_velocity_end"] = run.last("v_striker")
    out["target_com_velocity_end"] = run.last("v_target")
    out["gap_end_m"] = gap(run.final, dx)
    out["steel_first_column_max_abs_rho_rel"] = float(np.max(np.abs(steel_first_column(run.final, dx))))
    e = run.history["etotal"]
    out["energy_change_rel"] = float((e[-1] - e[0]) / e[0]) if e[0] else 0.0
    return out


# ---------------------------------------------------------------- figures shared by the cases


def _deformation_panels(runs: Runs, path: str, title: str) -> None:
    plt = pyplot()
    fig, axes = plt.subplots(1, len(runs), figsize=(4.6 * len(runs), 3.2), constrained_layout=True, squeeze=False)
    for ax, (label, r) in zip(axes[0], runs.items()):
        if not r.completed or r.final is None:
            ax.text(0.5, 0.5, f"{label}\nstopped:\n{r.error[:60]}", ha="center", va="center", transform=ax.transAxes)
            ax.set_axis_off()
            continue
        f = r.final
        ax.scatter(f["x"] * 1e3, f["y"] * 1e3, s=9, c=np.where(f["type"] == 1, "tab:blue", "tab:orange"))
        ax.set_aspect("equal")
        ax.set_xlim(-115, 115)
        ax.set_ylim(-25, 75)
        ax.set_title(label, fontsize=9)
        ax.set_xlabel("x (mm)")
    axes[0][0].set_ylabel("y (mm)")
    fig.suptitle(title, fontsize=10)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _histories(runs: Runs, key: str, ylabel: str, path: str, title: str, dt_ns: float = 50.0) -> None:
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6, 3.6), constrained_layout=True)
    for label, r in runs.items():
        if "step" in r.history:
            ax.plot(r.history["step"] * dt_ns * 1e-3, r.history[key],
                    label=label + ("" if r.completed else " (stopped)"))
    ax.set_xlabel("time (µs)")
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.savefig(path, dpi=110)
    plt.close(fig)


# ---------------------------------------------------------------- case 1


def case1_figure(case: Case, runs: Runs, folder: str) -> None:
    runs1400 = {k: v for k, v in runs.items() if "4000" not in k}
    _deformation_panels(runs1400, os.path.join(folder, "deformation.png"),
                        "Steel (blue) onto aluminium (orange) at 140 m/s, step 1400 (t = 70 µs)")
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6, 3.6), constrained_layout=True)
    for label, r in runs1400.items():
        if r.completed and r.final is not None:
            order = paper_numbering(r.final, 20, 10)
            ax.plot(np.arange(1, 61), 1.0 + r.final["c_solid[20]"][order][:60], ".-", label=label)
    ax.set_xlabel("steel particle number (paper's Fig. 5 order: 1-10 = column at the interface)")
    ax.set_ylabel("ρ/ρ₀ at step 1400")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.savefig(os.path.join(folder, "steel-density.png"), dpi=110)
    plt.close(fig)
    _histories(runs, "v_striker", "steel centre-of-mass velocity (m/s)",
               os.path.join(folder, "striker-velocity.png"), "Steel onto aluminium, 140 m/s")


def case1_metrics(case: Case, runs: Runs) -> Metrics:
    return {label: summarize(r, DX) for label, r in runs.items()}


# ---------------------------------------------------------------- cases 2 and 6: point A


def _loading(r: Run) -> tuple[Array, Array]:
    """Point-A history up to the largest compression: strain (compression < 0) and stress."""
    e, s = r.history["A_exx"], r.history["A_sxx"]
    k = int(np.argmin(e)) + 1
    return e[:k], s[:k]


def stress_strain_deviation(r: Run, material: ShockSolid) -> float:
    """RMS of (sigma_sim - sigma_theory(eps_sim)) over the loading, / max |sigma_theory|."""
    if not r.completed:
        return float("nan")
    e, s = _loading(r)
    theory = np.array([material.uniaxial_stress(x) for x in e])
    return float(np.sqrt(np.mean((s - theory) ** 2)) / np.max(np.abs(theory)))


def _point_a_figure(runs: Runs, material: ShockSolid, path: str, title: str) -> None:
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
    emin = 0.0
    for label, r in runs.items():
        if "A_exx" in r.history:
            ax.plot(-r.history["A_exx"] * 100, -r.history["A_sxx"] / 1e9, label=label)
            emin = min(emin, float(np.min(r.history["A_exx"])))
    grid = np.linspace(emin * 1.05 if emin < 0 else -0.01, 0.0, 200)
    ax.plot(-grid * 100, [-material.uniaxial_stress(x) / 1e9 for x in grid], "k--",
            label=f"uniaxial strain, {material.name} (theory)")
    ax.set_xlabel("compressive strain −ε_xx at point A (%)")
    ax.set_ylabel("compressive stress −σ_xx (GPa)")
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _point_a_metrics(case: Case, runs: Runs, material: ShockSolid) -> Metrics:
    out: Metrics = {}
    for label, r in runs.items():
        m = _status(r)
        if r.completed:
            m["stress_strain_rms_deviation"] = stress_strain_deviation(r, material)
            e, _ = _loading(r)
            m["peak_compressive_strain"] = float(-e[-1])
            m["peak_compressive_stress_Pa"] = float(-np.min(r.history["A_sxx"]))
            m["hugoniot_interface_pressure_Pa"] = case.common_hugoniot
            m["striker_com_velocity_end"] = r.last("v_striker")
        out[label] = m
    return out


def case2_figure(case: Case, runs: Runs, folder: str) -> None:
    _point_a_figure(runs, AL_6061, os.path.join(folder, "stress-strain-A.png"),
                    "Steel onto aluminium at 300 m/s: point A (target, on the axis)")
    _deformation_panels(runs, os.path.join(folder, "deformation.png"),
                        "Steel onto aluminium at 300 m/s, step 1200 (t = 6 µs)")


def case2_metrics(case: Case, runs: Runs) -> Metrics:
    return _point_a_metrics(case, runs, AL_6061)


def case6_figure(case: Case, runs: Runs, folder: str) -> None:
    impact = {k: v for k, v in runs.items() if "together" not in k}
    _point_a_figure(impact, STEEL_4340, os.path.join(folder, "stress-strain-A.png"),
                    "Steel onto steel at 300 m/s: point A (target, on the axis)")
    _deformation_panels(runs, os.path.join(folder, "deformation.png"), "Same-material interface, step 1200")


def case6_metrics(case: Case, runs: Runs) -> Metrics:
    out = _point_a_metrics(case, {k: v for k, v in runs.items() if "together" not in k}, STEEL_4340)
    a, b = runs["SPH, moving together"], runs["DSPH, moving together"]
    together: Metrics = {"completed": a.completed and b.completed}
    if a.final is not None and b.final is not None and a.completed and b.completed:
        together["final_position_max_difference_m"] = float(
            np.max(np.hypot(a.final["x"] - b.final["x"], a.final["y"] - b.final["y"])))
        together["max_abs_stress_sph_Pa"] = float(np.max(np.abs(a.final["c_solid[2]"])))
        together["max_abs_stress_dsph_Pa"] = float(np.max(np.abs(b.final["c_solid[2]"])))
    out["moving_together"] = together
    return out


# ---------------------------------------------------------------- case 3


def case3_figure(case: Case, runs: Runs, folder: str) -> None:
    _histories(runs, "v_striker", "striker centre-of-mass velocity (m/s)",
               os.path.join(folder, "striker-velocity.png"),
               "Steel onto steel at 20 m/s, no artificial viscosity (exact: striker at rest after contact)")


def case3_metrics(case: Case, runs: Runs) -> Metrics:
    out: Metrics = {}
    for label, r in runs.items():
        m = _status(r)
        if r.completed:
            after = r.history["step"] * 0.05 >= 40.0    # contact ends at 2L/c_L = 34.6 us (L = 0.1 m)
            m["striker_residual_velocity"] = r.last("v_striker")
            m["striker_velocity_after_contact_max_abs"] = float(np.max(np.abs(r.history["v_striker"][after])))
            m["target_velocity_end"] = r.last("v_target")
        out[label] = m
    return out


# ---------------------------------------------------------------- case 4


def case4_figure(case: Case, runs: Runs, folder: str) -> None:
    _deformation_panels(runs, os.path.join(folder, "deformation.png"),
                        "Summation density, steel onto aluminium at 140 m/s, step 1400")


# ---------------------------------------------------------------- case 5


def case5_figure(case: Case, runs: Runs, folder: str) -> None:
    plt = pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(14, 3.8), constrained_layout=True)
    for label, r in runs.items():
        if "step" not in r.history:
            continue
        t = r.history["step"] * 5e-3
        axes[0].plot(t, r.history["A_e"] / 1e3, label=label)
        axes[1].plot(t, r.history["A_p"] / 1e9, label=label)
        axes[2].plot(t, r.history["A_Y"] / 1e6, label=label)
    for ax, yl in zip(axes, ("specific internal energy (kJ/kg)", "pressure (GPa)", "yield stress (MPa)")):
        ax.set_xlabel("time (µs)")
        ax.set_ylabel(yl)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("Point A, steel onto aluminium at 300 m/s: DSPH density vs DSPH density + energy", fontsize=10)
    fig.savefig(os.path.join(folder, "point-A-energy.png"), dpi=110)
    plt.close(fig)


def case5_metrics(case: Case, runs: Runs) -> Metrics:
    d, ed = runs["DSPH density (d)"], runs["DSPH density + energy (ed)"]
    out: Metrics = {label: {"completed": r.completed, "wall_time_s": round(r.wall_time, 3)}
                    for label, r in runs.items()}
    if d.completed and ed.completed and d.final is not None and ed.final is not None:
        for key, name in (("A_e", "energy"), ("A_p", "pressure"), ("A_Y", "yield")):
            a, b = d.history[key], ed.history[key]
            out[f"point_A_{name}_max_rel_difference"] = float(np.max(np.abs(a - b)) / max(np.max(np.abs(a)), 1e-30))
        dxy = np.hypot(d.final["x"] - ed.final["x"], d.final["y"] - ed.final["y"])
        out["final_position_max_difference_over_dx"] = float(np.max(dxy) / DX)
    return out


# ---------------------------------------------------------------- case 7


def beam_openings(out_dir: str, nx: int = 40) -> tuple[Array, Array]:
    """Largest interface opening (steel bottom minus aluminium top minus dx, over the
    columns) in each snapshot of the composite beam."""
    steps, opening = [], []
    files = sorted(glob.glob(os.path.join(out_dir, "beam.*.dump")), key=lambda s: int(s.split(".")[-2]))
    for f in files:
        d = read_dump(f)
        col = ((d["id"] - 1) % nx).astype(int)
        gaps = [np.min(d["y"][(d["type"] == 1) & (col == c)]) - np.max(d["y"][(d["type"] == 2) & (col == c)]) - DX
                for c in range(nx)]
        steps.append(int(f.split(".")[-2]))
        opening.append(float(np.max(gaps)))
    return np.array(steps, dtype=float), np.array(opening)


def case7_figure(case: Case, runs: Runs, folder: str) -> None:
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6, 3.6), constrained_layout=True)
    for label, r in runs.items():
        s, o = beam_openings(r.out_dir)
        ax.plot(s * 0.05, o * 1e3, ".-", label=label + ("" if r.completed else " (stopped)"))
    ax.set_xlabel("time (µs)")
    ax.set_ylabel("largest interface opening (mm)")
    ax.set_title("Bonded steel/aluminium beam under a couple", fontsize=10)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.savefig(os.path.join(folder, "interface-opening.png"), dpi=110)
    plt.close(fig)
    done = {k: v for k, v in runs.items() if v.completed and v.final is not None}
    if not done:
        return
    fig, axes = plt.subplots(len(done), 1, figsize=(7, 1.6 * len(done)), constrained_layout=True, squeeze=False)
    for ax, (label, r) in zip(axes[:, 0], done.items()):
        assert r.final is not None
        f = r.final
        ax.scatter(f["x"] * 1e3, f["y"] * 1e3, s=6, c=np.where(f["type"] == 1, "tab:blue", "tab:orange"))
        ax.set_aspect("equal")
        ax.set_title(label, fontsize=8)
    axes[-1, 0].set_xlabel("x (mm)")
    fig.savefig(os.path.join(folder, "deformation.png"), dpi=110)
    plt.close(fig)


def case7_metrics(case: Case, runs: Runs) -> Metrics:
    out: Metrics = {}
    for label, r in runs.items():
        s, o = beam_openings(r.out_dir)
        m: Metrics = {"completed": r.completed, "wall_time_s": round(r.wall_time, 3),
                      "max_interface_opening_m": float(np.max(o)) if len(o) else float("nan"),
                      "max_interface_opening_over_dx": float(np.max(o) / DX) if len(o) else float("nan")}
        if not r.completed:
            m["error"] = r.error
            m["stopped_after_step"] = int(s[-1]) if len(s) else 0
        out[label] = m
    return out


# ---------------------------------------------------------------- the cases


def hugoniot_pressure(striker: ShockSolid, target: ShockSolid, v: float) -> float:
    return float(hugoniot_interface(striker, target, v)[1])


SPH = Variant("paper_sph")
DSPH_DENSITY_PAPER = Variant("paper_dsph_density")
DEFAULTS = Variant("dsph")
TOGETHER = {"vtarget": "300.0", "hold": "0"}

CASES: dict[str, Case] = {c.name: c for c in (
    Case("steel-aluminium-140",
         "Case 1: steel onto aluminium at 140 m/s, SPH vs DSPH density (paper Figs 4-5)",
         "in.steel-aluminium-140",
         {"SPH": SPH, "DSPH density (paper)": DSPH_DENSITY_PAPER, "DSPH (package defaults)": DEFAULTS,
          "SPH, 4000 steps": Variant("paper_sph", {"steps": "4000"}),
          "DSPH (package defaults), 4000 steps": Variant("dsph", {"steps": "4000"})},
         case1_figure, case1_metrics),
    Case("steel-aluminium-300",
         "Case 2: steel onto aluminium at 300 m/s, stress-strain at point A (paper Figs 6-7)",
         "in.steel-aluminium-300",
         {"SPH": SPH, "DSPH density (paper)": DSPH_DENSITY_PAPER, "DSPH (package defaults)": DEFAULTS},
         case2_figure, case2_metrics, hugoniot_pressure(SHOCK["steel"], SHOCK["aluminium"], 300.0)),
    Case("steel-steel-20",
         "Case 3: steel onto steel at 20 m/s, no artificial viscosity, SPH vs DSPH strain rate (paper Fig. 9)",
         "in.steel-steel-20",
         {"SPH": SPH, "SPH density, DSPH strain (paper)": Variant("paper_dsph_strain"),
          "DSPH density and strain (paper)": Variant("paper_dsph"),
          "DSPH density, SPH strain, contact": Variant("dsph_sph_strain"), "DSPH (package defaults)": DEFAULTS},
         case3_figure, case3_metrics),
    Case("cspm-dsph-summation",
         "Case 4: CSPM vs DSPH summation density, set-up of case 1 (paper Fig. 8, eq. 13)",
         "in.cspm-dsph-summation",
         {"CSPM summation (paper)": Variant("paper_cspm_density"), "DSPH summation (paper)": DSPH_DENSITY_PAPER,
          "CSPM summation, contact": Variant("cspm_density"), "DSPH summation, contact": DEFAULTS},
         case4_figure, case1_metrics),
    Case("dsph-energy", "Case 5: DSPH energy, set-up of case 2 (paper Figs 10-11)", "in.dsph-energy",
         {"DSPH density (d)": DSPH_DENSITY_PAPER, "DSPH density + energy (ed)": Variant("paper_dsph_energy")},
         case5_figure, case5_metrics),
    Case("same-material",
         "Case 6: same-material interface (two steel blocks) and no relative velocity (paper Section 4.1)",
         "in.same-material",
         {"SPH": SPH, "DSPH density (paper)": DSPH_DENSITY_PAPER, "DSPH (package defaults)": DEFAULTS,
          "SPH, moving together": Variant("paper_sph", TOGETHER),
          "DSPH, moving together": Variant("dsph", TOGETHER)},
         case6_figure, case6_metrics, hugoniot_pressure(SHOCK["steel"], SHOCK["steel"], 300.0)),
    Case("composite-beam", "Case 7: bonded composite beam under a couple (paper Section 4.2)",
         "in.composite-beam",
         {"DSPH strain, discontinuous (paper)": Variant("dsph_paper_interface", {"cont": "0"}),
          "DSPH strain, declared continuous": Variant("dsph_paper_interface", {"cont": "1"}),
          "SPH strain, discontinuous": Variant("dsph_sph_strain_paper_interface", {"cont": "0"}),
          "DSPH (package defaults), discontinuous": Variant("dsph", {"cont": "0"}),
          "DSPH (package defaults), declared continuous": Variant("dsph", {"cont": "1"})},
         case7_figure, case7_metrics),
)}


def run_variants(case: Case, folder: str, progress: Progress) -> Runs:
    """Every variant of a case, one run at a time, its files in folder/out/<variant>."""
    progress.plan([1.0] * len(case.variants))
    runs: Runs = {}
    for label, variant in case.variants.items():
        progress.step(f"{case.name}: {label}")
        run = run_deck(os.path.join(folder, case.deck), variant.deck_variables(),
                       out_dir=os.path.join(folder, "out", slug(label)), label=label, history=HISTORY_COLUMNS)
        progress.note(f"{'ok' if run.completed else 'FAILED (' + run.error + ')'}, {run.wall_time:.1f} s")
        runs[label] = run
    return runs


def run_case(name: str, root: str, progress: Progress | None = None) -> dict[str, object]:
    """Run a case's variants; write its figures, results.json and reference logs."""
    case = CASES[name]
    folder = os.path.join(root, "examples", name)
    runs = run_variants(case, folder, progress or Progress(f"case {name}"))
    case.figure(case, runs, folder)
    results: dict[str, object] = {"case": case.title,
                                  "variants": {k: v.describe() for k, v in case.variants.items()},
                                  "metrics": case.metrics(case, runs)}
    with open(os.path.join(folder, "results.json"), "w") as fh:
        json.dump(results, fh, indent=2)
        fh.write("\n")
    refdir = os.path.join(folder, "reference")
    shutil.rmtree(refdir, ignore_errors=True)
    os.makedirs(refdir)
    for label, r in runs.items():
        if os.path.exists(r.log):
            shutil.copy(r.log, os.path.join(refdir, reference_log_name(r.log, slug(label))))
    return results


def flagship(root: str) -> int:
    """Case 1 of the paper with SPH and DSPH side by side, and a table of its metrics."""
    start = time.perf_counter()
    name = "steel-aluminium-140"
    print(CASES[name].title)
    metrics = run_case(name, root)["metrics"]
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
        cells = []
        for lab in labels:
            value = metrics[lab].get(key)
            cells.append(fmt.format(value * scale) if value is not None else
                         "stopped" if not metrics[lab]["completed"] else "-")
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
    """python -m lammps_dsph case NAME|all"""
    names = list(CASES) if args.name == "all" else [args.name]
    for name in names:
        if name not in CASES:
            print(f"unknown case '{name}'; known: {', '.join(CASES)}")
            return 2
        print(CASES[name].title)
        run_case(name, repo_root())
        print(f"  results: examples/{name}/results.json")
    return 0


def flagship_job(args: argparse.Namespace) -> int:
    """python -m lammps_dsph run (make run)"""
    return flagship(repo_root())
