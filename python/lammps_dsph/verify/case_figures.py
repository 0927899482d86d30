"""The measures, metrics and figures of the paper's Section 4 cases (lammps_dsph.verify.cases):
one figure and one metrics function per case, each given the case's runs by variant label."""

from __future__ import annotations

import glob
import os
from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from ..dumps import Array, Frame, read_dump
from ..runs import Run
from .common import decorate, pyplot, save
from .materials import AL_6061, SHOCK, STEEL_4340, ShockSolid, hugoniot_interface

DX = 0.005
Runs = dict[str, Run]
Metrics = dict[str, object]


def hugoniot_pressure(striker: ShockSolid, target: ShockSolid, v: float) -> float:
    return float(hugoniot_interface(striker, target, v)[1])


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


def _per_run(runs: Runs, measure: Callable[[Run], Metrics]) -> Metrics:
    """Each run's status, and for a completed run what ``measure`` gives, by variant label."""
    return {label: {**_status(r), **(measure(r) if r.completed else {})} for label, r in runs.items()}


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


def _deformation_panels(runs: Runs, path: str, title: str) -> None:
    fig, axes = pyplot().subplots(1, len(runs), figsize=(4.6 * len(runs), 3.2), constrained_layout=True, squeeze=False)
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
        decorate(ax, "x (mm)", "", label, grid="", fontsize=9)
    axes[0][0].set_ylabel("y (mm)")
    fig.suptitle(title, fontsize=10)
    save(fig, path, 110)


def _histories(runs: Runs, key: str, ylabel: str, path: str, title: str, dt_ns: float = 50.0) -> None:
    fig, ax = pyplot().subplots(figsize=(6, 3.6), constrained_layout=True)
    for label, r in runs.items():
        if "step" in r.history:
            ax.plot(r.history["step"] * dt_ns * 1e-3, r.history[key],
                    label=label + ("" if r.completed else " (stopped)"))
    decorate(ax, "time (µs)", ylabel, title, legend=8, fontsize=10)
    save(fig, path, 110)


def case1_figure(runs: Runs, folder: str) -> None:
    runs1400 = {k: v for k, v in runs.items() if "4000" not in k}
    _deformation_panels(runs1400, os.path.join(folder, "deformation.png"),
                        "Steel (blue) onto aluminium (orange) at 140 m/s, step 1400 (t = 70 µs)")
    fig, ax = pyplot().subplots(figsize=(6, 3.6), constrained_layout=True)
    for label, r in runs1400.items():
        if r.completed and r.final is not None:
            order = paper_numbering(r.final, 20, 10)
            ax.plot(np.arange(1, 61), 1.0 + r.final["c_solid[20]"][order][:60], ".-", label=label)
    decorate(ax, "steel particle number (paper's Fig. 5 order: 1-10 = column at the interface)", "ρ/ρ₀ at step 1400",
             legend=8)
    save(fig, os.path.join(folder, "steel-density.png"), 110)
    _histories(runs, "v_striker", "steel centre-of-mass velocity (m/s)",
               os.path.join(folder, "striker-velocity.png"), "Steel onto aluminium, 140 m/s")


def case1_metrics(runs: Runs) -> Metrics:
    return {label: summarize(r, DX) for label, r in runs.items()}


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
    fig, ax = pyplot().subplots(figsize=(6, 4), constrained_layout=True)
    emin = 0.0
    for label, r in runs.items():
        if "A_exx" in r.history:
            ax.plot(-r.history["A_exx"] * 100, -r.history["A_sxx"] / 1e9, label=label)
            emin = min(emin, float(np.min(r.history["A_exx"])))
    grid = np.linspace(emin * 1.05 if emin < 0 else -0.01, 0.0, 200)
    ax.plot(-grid * 100, [-material.uniaxial_stress(x) / 1e9 for x in grid], "k--",
            label=f"uniaxial strain, {material.name} (theory)")
    decorate(ax, "compressive strain −ε_xx at point A (%)", "compressive stress −σ_xx (GPa)", title, legend=8,
             fontsize=10)
    save(fig, path, 110)


def point_a_metrics(runs: Runs, material: ShockSolid, hugoniot: float) -> Metrics:
    return _per_run(runs, lambda r: {
        "stress_strain_rms_deviation": stress_strain_deviation(r, material),
        "peak_compressive_strain": float(-_loading(r)[0][-1]),
        "peak_compressive_stress_Pa": float(-np.min(r.history["A_sxx"])),
        "hugoniot_interface_pressure_Pa": hugoniot, "striker_com_velocity_end": r.last("v_striker")})


def case2_figure(runs: Runs, folder: str) -> None:
    _point_a_figure(runs, AL_6061, os.path.join(folder, "stress-strain-A.png"),
                    "Steel onto aluminium at 300 m/s: point A (target, on the axis)")
    _deformation_panels(runs, os.path.join(folder, "deformation.png"),
                        "Steel onto aluminium at 300 m/s, step 1200 (t = 6 µs)")


def case2_metrics(runs: Runs) -> Metrics:
    return point_a_metrics(runs, AL_6061, hugoniot_pressure(SHOCK["steel"], SHOCK["aluminium"], 300.0))


def case6_figure(runs: Runs, folder: str) -> None:
    impact = {k: v for k, v in runs.items() if "together" not in k}
    _point_a_figure(impact, STEEL_4340, os.path.join(folder, "stress-strain-A.png"),
                    "Steel onto steel at 300 m/s: point A (target, on the axis)")
    _deformation_panels(runs, os.path.join(folder, "deformation.png"), "Same-material interface, step 1200")


def case6_metrics(runs: Runs) -> Metrics:
    out = point_a_metrics({k: v for k, v in runs.items() if "together" not in k}, STEEL_4340,
                          hugoniot_pressure(SHOCK["steel"], SHOCK["steel"], 300.0))
    a, b = runs["SPH, moving together"], runs["DSPH, moving together"]
    together: Metrics = {"completed": a.completed and b.completed}
    if a.final is not None and b.final is not None and a.completed and b.completed:
        together["final_position_max_difference_m"] = float(
            np.max(np.hypot(a.final["x"] - b.final["x"], a.final["y"] - b.final["y"])))
        together["max_abs_stress_sph_Pa"] = float(np.max(np.abs(a.final["c_solid[2]"])))
        together["max_abs_stress_dsph_Pa"] = float(np.max(np.abs(b.final["c_solid[2]"])))
    out["moving_together"] = together
    return out


def case3_figure(runs: Runs, folder: str) -> None:
    _histories(runs, "v_striker", "striker centre-of-mass velocity (m/s)",
               os.path.join(folder, "striker-velocity.png"),
               "Steel onto steel at 20 m/s, no artificial viscosity (exact: striker at rest after contact)")


def case3_metrics(runs: Runs) -> Metrics:
    # the contact ends at 2L/c_L = 34.6 us (L = 0.1 m): "after contact" is from 40 us (step 800)
    return _per_run(runs, lambda r: {
        "striker_residual_velocity": r.last("v_striker"),
        "striker_velocity_after_contact_max_abs": float(np.max(np.abs(r.history["v_striker"][
            r.history["step"] * 0.05 >= 40.0]))),
        "target_velocity_end": r.last("v_target")})


def case4_figure(runs: Runs, folder: str) -> None:
    _deformation_panels(runs, os.path.join(folder, "deformation.png"),
                        "Summation density, steel onto aluminium at 140 m/s, step 1400")


def case5_figure(runs: Runs, folder: str) -> None:
    fig, axes = pyplot().subplots(1, 3, figsize=(14, 3.8), constrained_layout=True)
    for label, r in runs.items():
        if "step" not in r.history:
            continue
        t = r.history["step"] * 5e-3
        axes[0].plot(t, r.history["A_e"] / 1e3, label=label)
        axes[1].plot(t, r.history["A_p"] / 1e9, label=label)
        axes[2].plot(t, r.history["A_Y"] / 1e6, label=label)
    for ax, yl in zip(axes, ("specific internal energy (kJ/kg)", "pressure (GPa)", "yield stress (MPa)")):
        decorate(ax, "time (µs)", yl, legend=8)
    fig.suptitle("Point A, steel onto aluminium at 300 m/s: DSPH density vs DSPH density + energy", fontsize=10)
    save(fig, os.path.join(folder, "point-A-energy.png"), 110)


def case5_metrics(runs: Runs) -> Metrics:
    d, ed = runs["DSPH density (d)"], runs["DSPH density + energy (ed)"]
    out: Metrics = {label: {k: v for k, v in _status(r).items() if k != "error"} for label, r in runs.items()}
    if d.completed and ed.completed and d.final is not None and ed.final is not None:
        for key, name in (("A_e", "energy"), ("A_p", "pressure"), ("A_Y", "yield")):
            a, b = d.history[key], ed.history[key]
            out[f"point_A_{name}_max_rel_difference"] = float(np.max(np.abs(a - b)) / max(np.max(np.abs(a)), 1e-30))
        dxy = np.hypot(d.final["x"] - ed.final["x"], d.final["y"] - ed.final["y"])
        out["final_position_max_difference_over_dx"] = float(np.max(dxy) / DX)
    return out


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


def case7_figure(runs: Runs, folder: str) -> None:
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6, 3.6), constrained_layout=True)
    for label, r in runs.items():
        s, o = beam_openings(r.out_dir)
        ax.plot(s * 0.05, o * 1e3, ".-", label=label + ("" if r.completed else " (stopped)"))
    decorate(ax, "time (µs)", "largest interface opening (mm)", "Bonded steel/aluminium beam under a couple",
             legend=7, fontsize=10)
    save(fig, os.path.join(folder, "interface-opening.png"), 110)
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
    save(fig, os.path.join(folder, "deformation.png"), 110)


def case7_metrics(runs: Runs) -> Metrics:
    out: Metrics = {}
    for label, r in runs.items():
        s, o = beam_openings(r.out_dir)
        out[label] = {**_status(r), "max_interface_opening_m": float(np.max(o)) if len(o) else float("nan"),
                      "max_interface_opening_over_dx": float(np.max(o) / DX) if len(o) else float("nan"),
                      **({} if r.completed else {"stopped_after_step": int(s[-1]) if len(s) else 0})}
    return out
