"""The exact checks of the axisymmetric (r-z) mode (examples/axisymmetric): the breathing
mode of a long elastic cylinder against the root of its Bessel-function equation, with
its resolution and time-step series and the energy error of both axis continuations
against run time, and the homologous expansion against the continuity update's discrete
answer; writes results.json and breathing.png."""

from __future__ import annotations

import argparse
import json
import os
from collections.abc import Sequence

import numpy as np

from ..runs import Run, run_deck
from ..session import repo_root
from .plots import decorate, pyplot, save
from .rz_exact import ElasticCylinder, breathing_mode, midpoint_homologous_density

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
    with open(os.path.join(example_dir, "results.json"), "w") as fh:
        json.dump(data, fh, indent=1)
        fh.write("\n")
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
