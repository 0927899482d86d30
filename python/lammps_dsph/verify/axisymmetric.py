"""The axisymmetric (r-z) mode's jobs.  ``axisymmetric`` (examples/axisymmetric): the
breathing mode of a long elastic cylinder against the root of its Bessel-function
equation, with its resolution and time-step series and the energy error of both axis
continuations against run time, and the homologous expansion against the continuity
update's discrete answer.  ``taylor-rz`` (examples/taylor-bar): the Taylor bar in r-z,
resolution and time-step series, against the experiments and measured profiles.
``rod-plate`` (examples/rod-plate): a steel rod onto an aluminium plate, r-z against 3D
at the same spacing, and the r-z resolution series."""

from __future__ import annotations

import argparse
import json
import os
from collections.abc import Sequence

import numpy as np

from ..runs import Run, run_deck
from ..session import repo_root
from .common import decorate, pyplot, save, write_json
from .rz_exact import ElasticCylinder, breathing_mode, midpoint_homologous_density
from .taylor_profile import load_measured, profile_error, simulated_profile
from .taylor_runs import spacing

# the decks' steel (in.breathing) and the homologous medium (in.homologous)
RHO0, C0, G, RADIUS = 7850.0, 4496.7, 7.752e10, 0.01
CYLINDER = ElasticCylinder(radius=RADIUS, rho=RHO0, lam=RHO0 * C0**2 - 2.0 * G / 3.0, mu=G)
RINGS: tuple[int, ...] = (10, 20, 40, 80)
AXES: tuple[str, ...] = ("consistent", "conservative")


def _column(run: Run, name: str) -> np.ndarray:
    return np.asarray(run.thermo[-1][name], dtype=float)


def mode_period(time: np.ndarray, amplitude: np.ndarray) -> float:
    """Twice the mean spacing of the zero crossings of the mode's amplitude."""
    k = np.nonzero(amplitude[:-1] * amplitude[1:] < 0.0)[0]
    zeros = time[k] - amplitude[k] * (time[k + 1] - time[k]) / (amplitude[k + 1] - amplitude[k])
    return 2.0 * float(np.mean(np.diff(zeros)))


def breathing(deck: str, n: int, axis: str, cfl: float = 0.3) -> dict[str, object]:
    """One breathing run: its period error against the exact one, the largest energy
    error |E - E0|/E0 and the run's loop time."""
    mode = breathing_mode(CYLINDER)
    run = run_deck(deck, {"n": n, "k": repr(mode.k), "period": repr(mode.period), "axis": axis, "cfl": cfl},
                   require=(), label=f"breathing n={n} {axis} cfl={cfl}")
    row: dict[str, object] = {"n": n, "axis": axis, "cfl": cfl, "completed": run.completed}
    if not run.completed:
        row["error"] = run.error
        return row
    energy = _column(run, "c_cons[6]")
    row.update(period_error=mode_period(_column(run, "Time"), _column(run, "v_amp")) / mode.period - 1.0,
               energy_error=float(np.max(np.abs(energy / energy[0] - 1.0))), loop_time_s=run.loop_time,
               atoms=run.atoms, steps=run.steps)
    return row


def homologous(deck: str, axis: str, steps: int = 50) -> dict[str, object]:
    """The homologous expansion: every ring's density against the discrete answer."""
    run = run_deck(deck, {"n": 10, "steps": steps, "axis": axis}, require=(), label=f"homologous {axis}")
    line = run.result_line("HOMOLOGOUS")
    exact = midpoint_homologous_density(1000.0, 1000.0, 1e-6, steps, theta=1.0)
    worst = max(abs(line.number(q) / exact - 1.0) for q in ("rho_min", "rho_max"))
    return {"axis": axis, "steps": steps, "rho_exact": exact, "max_relative_error": worst}


def orders(rows: Sequence[dict[str, object]], key: str) -> list[float]:
    """Observed orders of |key| between successive resolutions."""
    values = [abs(float(str(r[key]))) for r in rows]
    return [float(np.log2(a / b)) for a, b in zip(values, values[1:]) if a > 0.0 and b > 0.0]


def figure(rows: Sequence[dict[str, object]], path: str) -> None:
    """Period and energy errors against run time, both axis continuations."""
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4), constrained_layout=True)
    for axis, marker in zip(AXES, "os"):
        mine = [r for r in rows if r["axis"] == axis and r["cfl"] == 0.3 and r["completed"]]
        t = [float(str(r["loop_time_s"])) for r in mine]
        axes[0].loglog(t, [abs(float(str(r["period_error"]))) for r in mine], marker + "-", label=f"axis {axis}")
        axes[1].loglog(t, [max(float(str(r["energy_error"])), 1e-16) for r in mine], marker + "-",
                       label=f"axis {axis}")
        for r, x in zip(mine, t):
            axes[0].annotate(str(r["n"]), (x, abs(float(str(r["period_error"])))), fontsize=7)
    decorate(axes[0], "run time (s)", "|T / T_exact - 1|", "breathing period (n rings across R)", legend=8)
    decorate(axes[1], "run time (s)", "max |E - E0| / E0", "energy", legend=8)
    save(fig, path, 110)


def run_example(example_dir: str, rings: Sequence[int] = RINGS) -> dict[str, object]:
    breathe = os.path.join(example_dir, "in.breathing")
    rows = [breathing(breathe, n, axis) for axis in AXES for n in rings]
    rows += [breathing(breathe, n, "consistent", cfl) for n in rings[1:3] for cfl in (0.15, 0.075)]
    for r in rows:
        print(f"  breathing n={r['n']:3} {r['axis']:12s} cfl={r['cfl']}: period {r.get('period_error', 0.0):+.3e}"
              f" energy {r.get('energy_error', 0.0):.2e} ({r.get('loop_time_s', 0.0):.2f} s)", flush=True)
    series = {axis: [r for r in rows if r["axis"] == axis and r["cfl"] == 0.3 and r["completed"]] for axis in AXES}
    data: dict[str, object] = {
        "breathing": rows,
        "breathing_period_order": {a: orders(s, "period_error") for a, s in series.items()},
        "breathing_energy_order": {a: orders(s, "energy_error") for a, s in series.items()},
        "homologous": [homologous(os.path.join(example_dir, "in.homologous"), a) for a in AXES],
    }
    write_json(os.path.join(example_dir, "results.json"), data)
    figure(rows, os.path.join(example_dir, "breathing.png"))
    return data


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--rings", default=",".join(map(str, RINGS)),
                        help="rings across the radius of the breathing series, comma-separated")


def job(args: argparse.Namespace) -> int:
    example = os.path.join(repo_root(), "examples", "axisymmetric")
    data = run_example(example, tuple(int(n) for n in args.rings.split(",")))
    print(json.dumps({k: v for k, v in data.items() if k != "breathing"}, indent=1))
    print(f"Figure: {os.path.join(example, 'breathing.png')}   Metrics: {os.path.join(example, 'results.json')}")
    return 0


# ------------------------------------------------------------------ Taylor bar in r-z

# material: (impact speed m/s, measured L_f mm, measured D_f mm) (examples/taylor-bar)
TAYLOR: dict[str, tuple[float, float, float]] = {"copper": (190.0, 16.21, 13.56), "steel": (208.0, 22.48, 11.1)}
TAYLOR_RINGS: tuple[int, ...] = (12, 24, 48, 96)


def taylor_rz(deck: str, material: str, n: int, cfl: float = 0.3, axis: str = "consistent",
              out_dir: str | None = None) -> dict[str, object]:
    """One r-z Taylor run at D0/dx = n: L_f, D_f (mm), the energy split, the profile error
    against the measured profile, the loop time."""
    speed, l_exp, d_exp = TAYLOR[material]
    dx = spacing(n)
    run = run_deck(deck, {"material": material, "V": speed, "dx": repr(dx), "cfl": cfl, "pairx": f"axis {axis}"},
                   out_dir=out_dir, label=f"taylor-rz {material} n={n} cfl={cfl} {axis}", timeout=7200.0)
    row: dict[str, object] = {"material": material, "n": n, "cfl": cfl, "axis": axis, "completed": run.completed}
    if not run.completed:
        row["error"] = run.error
        return row
    final, energy = run.result_line("TAYLOR_FINAL"), run.result_line("TAYLOR_ENERGY")
    length, diam = 1e3 * final.number("length"), 1e3 * final.number("diam")
    row.update(L_mm=length, D_mm=diam, L_err=length / l_exp - 1.0, D_err=diam / d_exp - 1.0,
               ebal=final.number("ebal"), loop_time_s=run.loop_time, atoms=run.atoms, steps=run.steps,
               energy={k: energy.number(k) for k in ("plastic", "elastic", "heat", "friction", "kinetic")})
    if run.final is not None:
        pos = np.column_stack([run.final["x"], 0.0 * run.final["x"], run.final["y"]])
        computed = simulated_profile(pos, dx, axis=(0.0, 0.0))
        row["profile_error"] = profile_error(computed, load_measured(material)).error
    return row


def extrapolate(values: Sequence[float]) -> tuple[float, float]:
    """Richardson extrapolation of the last three values of a series at ratio 2: (limit, order)."""
    a, b, c = values[-3:]
    if (a - b) * (b - c) <= 0.0:
        return float("nan"), float("nan")
    p = float(np.log2((a - b) / (b - c)))
    return c - (b - c) / (2.0**p - 1.0), p


def taylor_job_rows(example_dir: str, rings: Sequence[int]) -> dict[str, object]:
    deck = os.path.join(example_dir, "in.taylor-bar-rz")
    rows = []
    for material in TAYLOR:
        for n in rings:
            keep = os.path.join(example_dir, "out-rz", f"{material}-{n}") if n == max(rings) else None
            rows.append(taylor_rz(deck, material, n, out_dir=keep))
            print(f"  taylor-rz {material} n={n}: {rows[-1]}", flush=True)
    for n in rings[1:3]:
        rows.append(taylor_rz(deck, "copper", n, cfl=0.15))
    rows.append(taylor_rz(deck, "copper", rings[2], axis="conservative"))
    data: dict[str, object] = {"runs": rows}
    for material in TAYLOR:
        series = [r for r in rows if r["material"] == material and r["cfl"] == 0.3 and r["axis"] == "consistent"
                  and r["completed"]]
        if len(series) >= 3:
            for q in ("L_mm", "D_mm"):
                limit, order = extrapolate([float(str(r[q])) for r in series])
                data[f"{material}_{q}_extrapolated"] = {"value": limit, "order": order}
    return data


def taylor_job(args: argparse.Namespace) -> int:
    example = os.path.join(repo_root(), "examples", "taylor-bar")
    data = taylor_job_rows(example, tuple(int(n) for n in args.rings.split(",")))
    path = os.path.join(example, "results-rz.json")
    write_json(path, data)
    print(json.dumps({k: v for k, v in data.items() if k != "runs"}, indent=1))
    print(f"Metrics: {path}")
    return 0


def add_taylor_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--rings", default=",".join(map(str, TAYLOR_RINGS)),
                        help="D0/dx of the series (ratio 2 for the extrapolation), comma-separated")


# ------------------------------------------------------------------ rod onto plate

ROD_PLATE_KEYS: tuple[str, ...] = ("rod_length", "rod_velocity", "plate_momentum", "penetration", "bulge", "ebal")


def rod_plate(deck: str, dx: float) -> dict[str, object]:
    run = run_deck(deck, {"dx": repr(dx)}, require=(), label=f"{os.path.basename(deck)} dx={dx}", timeout=7200.0)
    row: dict[str, object] = {"deck": os.path.basename(deck), "dx": dx, "completed": run.completed}
    if run.completed:
        line = run.result_line("RODPLATE")
        row.update({k: line.number(k) for k in ROD_PLATE_KEYS}, loop_time_s=run.loop_time, atoms=run.atoms)
    else:
        row["error"] = run.error
    return row


def rod_plate_job(args: argparse.Namespace) -> int:
    example = os.path.join(repo_root(), "examples", "rod-plate")
    dx = float(args.dx)
    rz, three = (rod_plate(os.path.join(example, f"in.rod-plate-{g}"), dx) for g in ("rz", "3d"))
    series = [rz] + [rod_plate(os.path.join(example, "in.rod-plate-rz"), dx / k) for k in (2, 4)]
    data: dict[str, object] = {"rz": rz, "3d": three, "rz_series": series}
    if rz["completed"] and three["completed"]:
        data["rz_over_3d"] = {k: float(str(rz[k])) / float(str(three[k])) - 1.0 for k in ROD_PLATE_KEYS[:5]}
        data["cost_ratio_3d_over_rz"] = float(str(three["loop_time_s"])) / float(str(rz["loop_time_s"]))
    write_json(os.path.join(example, "results.json"), data)
    print(json.dumps(data, indent=1))
    return 0


def add_rod_plate_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--dx", default="0.0004", help="the spacing of the r-z and 3D pair (m)")


# ------------------------------------------------------------------ the report's section


def report_section(quick: bool) -> str:
    """The report's r-z section: the breathing series run now (10, 20 rings quick; to 80
    full) and the Taylor bar in r-z as examples/taylor-bar/results-rz.json holds it (the
    taylor-rz job makes it: 40 min at D0/dx = 96)."""
    example = os.path.join(repo_root(), "examples", "axisymmetric")
    deck = os.path.join(example, "in.breathing")
    rings = RINGS[:2] if quick else RINGS
    lines = ["## Axisymmetric (r-z)", "",
             "Breathing mode of a long elastic cylinder against the root of x J0(x) = β J1(x) "
             "(examples/axisymmetric), run now:", "",
             "| rings across R | axis | period error | max abs(E − E0)/E0 | loop time (s) |", "|---|---|---|---|---|"]
    for axis in AXES:
        for n in rings:
            r = breathing(deck, n, axis)
            if r["completed"]:
                lines.append(f"| {n} | {axis} | {float(str(r['period_error'])):.3e} | "
                             f"{float(str(r['energy_error'])):.2e} | {float(str(r['loop_time_s'])):.2f} |")
            else:
                lines.append(f"| {n} | {axis} | FAILED: {r.get('error', '')} | | |")
    path = os.path.join(repo_root(), "examples", "taylor-bar", "results-rz.json")
    if os.path.exists(path):
        with open(path) as fh:
            data = json.load(fh)
        lines += ["", "Taylor bar in r-z (examples/taylor-bar/results-rz.json, made by `python -m lammps_dsph "
                  "taylor-rz`; the 3D runs are in the Taylor section):", "",
                  "| material | D0/dx | CFL | axis | L_f (mm) | D_f (mm) | profile error | loop time (s) |",
                  "|---|---|---|---|---|---|---|---|"]
        for r in data["runs"]:
            lines.append(f"| {r['material']} | {r['n']} | {r['cfl']} | {r['axis']} | {r['L_mm']:.3f} | "
                         f"{r['D_mm']:.3f} | {100 * r['profile_error']:.1f} % | {r['loop_time_s']:.1f} |")
        for key, value in data.items():
            if key.endswith("_L_mm_extrapolated"):
                lines.append(f"\n{key.split('_')[0]}: extrapolated L_f {value['value']:.2f} mm, observed order "
                             f"{value['order']:.2f} (from D0/dx = {value.get('from_n', '')})")
    return "\n".join(lines) + "\n"
