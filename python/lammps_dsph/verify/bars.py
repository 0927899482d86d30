"""Elastic bars in 1D strain (examples/bars), run in process against the exact answers at t = T/4, T = 2L/c_L."""

from __future__ import annotations

import argparse
import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, field

import numpy as np

from .. import schemes
from ..inprocess import Session, run_inprocess
from ..runs import Run
from ..session import repo_root
from .common import decorate, pyplot, save, write_json
from .materials import ELASTIC, finite_strain_interface, impact_interface

L_BAR = 0.05  # bar length, m (examples/bars/in.bars)
NAN = math.nan


@dataclass
class BarMeasures:
    """What one bar run measures (velocities in m/s, stress in Pa); nan if it stopped."""

    interface_velocity: float = NAN
    interface_stress: float = NAN
    interface_stress_l1: float = NAN       # mean |column stress / exact - 1| over the zone
    velocity_jump: float = NAN
    striker_residual: float = NAN
    target_final: float = NAN
    energy_drift: float = NAN
    vy_max: float = NAN                    # the largest |v_y| of any atom at the samples (exact: 0)
    plateau_error: float = NAN             # max |interface stress / exact - 1| over 0.15-0.85 T
    steps: int = 0
    history: dict[str, list[float]] = field(default_factory=dict)


@dataclass
class BarResult(BarMeasures):
    """One bar run: the set-up, the exact answers, the run record and its measures."""

    n: int = 0
    target: str = "steel"
    striker: str = "steel"
    scheme: str = "dsph"
    v: float = 20.0
    exact_interface_velocity: float = NAN
    exact_interface_stress: float = NAN
    acoustic_interface_stress: float = NAN    # the linearised answer Z1 Z2 v / (Z1 + Z2)
    run: Run = field(default_factory=lambda: Run("", "", {}))

    @property
    def completed(self) -> bool:
        return self.run.completed

    @property
    def time(self) -> float:
        return self.run.time

    @property
    def stress_error(self) -> float:
        return abs(self.interface_stress - self.exact_interface_stress) / self.exact_interface_stress

    @property
    def velocity_error(self) -> float:
        return abs(self.interface_velocity - self.exact_interface_velocity) / self.v

    def summary(self) -> dict[str, object]:
        out: dict[str, object] = {k: v for k, v in asdict(self).items() if k not in ("history", "run")}
        out.update(stress_error=self.stress_error, velocity_error=self.velocity_error, **self.run.summary())
        out["wall_time"] = self.run.time
        return out


def _total_energy(session: Session) -> float:
    """K + sum m e of compute sph/solid/conservation (element 6)."""
    from lammps import LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR

    return float(session.lmp.extract_compute("bars_energy", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR)[5])


def column_errors(x: np.ndarray, stress: np.ndarray, dx: float, exact: float, keep: np.ndarray) -> dict[int, float]:
    """Column by column, for the particles where ``keep`` holds: the mean stress of the
    column [k dx, (k + 1) dx) relative to ``exact``, minus 1 (keys k)."""
    col = np.floor(x / dx).astype(int)
    return {int(k): float(np.mean(stress[keep & (col == k)])) / exact - 1.0 for k in np.unique(col[keep])}


def zone_column_l1(x: np.ndarray, stress: np.ndarray, dx: float, exact: float, half_width: float) -> float:
    """Mean over the columns in |x| < half_width of |column mean stress / exact - 1| (no cancellation)."""
    return float(np.mean(np.abs(list(column_errors(x, stress, dx, exact, np.abs(x) < half_width).values()))))


def _interface_stress(x: np.ndarray, types: np.ndarray, sigma_xx: np.ndarray, dx: float) -> float:
    """-sigma_xx averaged over the two particle columns on each side of the interface
    (the striker's last atoms and the target's first)."""
    x1, x2 = x[types == 1], x[types == 2]
    near = ((types == 1) & (x > x1.max() - 2.0 * dx)) | ((types == 2) & (x < x2.min() + 2.0 * dx))
    return float(-np.mean(sigma_xx[near]))


def _plateau_error(hist: dict[str, list[float]], exact_stress: float,
                   window: tuple[float, float] = (0.15, 0.85)) -> float:
    """Largest |interface stress / exact - 1| of the samples in the window of the contact time (nan if none)."""
    errs = [abs(s / exact_stress - 1.0) for t, s in zip(hist["t"], hist["interface_stress"])
            if window[0] <= t <= window[1]]
    return max(errs) if errs else NAN


def contact_time(striker: str) -> float:
    return 2.0 * L_BAR / ELASTIC[striker].c_long


def _measure(session: Session, stress_column: int, samples: int, exact_stress: float,
             period: float) -> BarMeasures:
    nsteps = int(session.equal("nsteps"))
    dt = float(session.setting("dt"))
    quarter = round(0.25 * period / dt)
    # K + sum m e at the end of each step (thermo etotal takes e at the force evaluation)
    session.command("compute bars_energy all sph/solid/conservation")
    session.command("thermo_style custom step c_bars_energy[6]")
    session.command("thermo 0")
    chunk = max(1, nsteps // samples)
    session.run(0, post=False)
    e0 = _total_energy(session)
    hist: dict[str, list[float]] = {"t": [], "striker": [], "target": [], "vy_max": [], "interface_stress": []}
    dx = float(session.equal("dx"))
    at_quarter: tuple[float, float, float, float] | None = None
    done = 0
    while done < nsteps:
        step = min(chunk, nsteps - done)
        if at_quarter is None and done + step >= quarter:
            step = quarter - done
        if step > 0:
            session.run(step, pre=False, post=False)
            done += step
        x = session.atoms("x")[:, 0]
        vx = session.atoms("v")[:, 0]
        types = session.atoms("type")
        hist["t"].append(done * dt / period)
        hist["striker"].append(float(np.mean(vx[types == 1])))
        hist["target"].append(float(np.mean(vx[types == 2])))
        hist["vy_max"].append(float(np.max(np.abs(session.atoms("v")[:, 1]))))
        sigma = session.compute_atom("solid")[:, stress_column]
        hist["interface_stress"].append(_interface_stress(x, types, sigma, dx))
        if at_quarter is None and done >= quarter:
            sol = session.compute_atom("solid")
            zone = np.abs(x) < 0.25 * L_BAR
            near = np.abs(x) < 0.1 * L_BAR
            at_quarter = (float(np.mean(vx[zone])), float(-np.mean(sol[zone, stress_column])),
                          float(np.mean(vx[near & (types == 1)]) - np.mean(vx[near & (types == 2)])),
                          zone_column_l1(x, -sol[:, stress_column], float(session.equal("dx")), exact_stress,
                                         0.25 * L_BAR))
    if at_quarter is None:
        raise RuntimeError(f"the run ended (step {done}) before t = T/4 (step {quarter})")
    return BarMeasures(interface_velocity=at_quarter[0], interface_stress=at_quarter[1],
                       interface_stress_l1=at_quarter[3], velocity_jump=at_quarter[2],
                       striker_residual=hist["striker"][-1],
                       target_final=hist["target"][-1], energy_drift=(_total_energy(session) - e0) / e0,
                       vy_max=max(hist["vy_max"]), plateau_error=_plateau_error(hist, exact_stress),
                       steps=nsteps, history=hist)


def run_bars(deck: str, n: int, target: str = "steel", scheme: str | None = "dsph", v: float = 20.0,
             tend: float = 1.5, rows: int = 4, samples: int = 30, variables: Mapping[str, object] | None = None,
             dim: int = 2, stress_column: int = 1, quiet: bool = False, striker: str = "steel") -> BarResult:
    """The bar impact of ``deck`` with a named scheme (None: the MACHDYN peer deck); ``stress_column``: the
    0-based column of sigma_xx in the deck's compute ``solid`` (1 for sph/solid/atom, 0 for smd/ulsph/stress)."""
    # the exact answer of the deck's own model (linear EOS in rho, hypoelastic deviator):
    # two shocks; the acoustic answer is its linearisation, 7e-4 (steel) and 8e-4
    # (aluminium) below it at 20 m/s, the size of the errors measured at n = 400
    u_star, sigma_star = finite_strain_interface(ELASTIC[striker], ELASTIC[target], v)
    sigma_acoustic = impact_interface(ELASTIC[striker], ELASTIC[target], v)[1]
    values: dict[str, object] = {"n": n, "target": target, "v": v, "tend": tend, "rows": rows, "dim": dim}
    if striker != "steel":  # (the MACHDYN peer deck has a steel striker only)
        values["striker"] = striker
    if scheme is not None:
        values["scheme"] = scheme
    values.update(variables or {})
    run = run_inprocess(deck, values, lambda s: _measure(s, stress_column, samples, sigma_star, contact_time(striker)),
                        label=f"bars {striker} onto {target} {scheme} n={n}", quiet=quiet)
    measured = asdict(run.result) if run.result is not None else {}
    return BarResult(n=n, target=target, striker=striker, scheme=scheme or "none", v=v,
                     exact_interface_velocity=u_star, exact_interface_stress=sigma_star,
                     acoustic_interface_stress=sigma_acoustic, run=run,
                     **measured)


def interface_columns(deck: str, n: int, target: str = "aluminium", scheme: str = "dsph", v: float = 20.0,
                      columns: int = 2) -> dict[int, float]:
    """At t = T/4, the mean -sigma_xx of each column [k dx, (k + 1) dx) within ``columns`` spacings of the
    interface relative to the exact interface stress, minus 1: what the zone mean of run_bars averages away."""
    sigma_star = finite_strain_interface(ELASTIC["steel"], ELASTIC[target], v)[1]

    def measure(session: Session) -> dict[int, float]:
        dt = float(session.setting("dt"))
        session.run(round(0.25 * contact_time("steel") / dt))
        x = session.atoms("x")[:, 0]
        sig = -session.compute_atom("solid")[:, 1]
        dx = L_BAR / n
        return column_errors(x, sig, dx, sigma_star, np.abs(x) < columns * dx)

    run = run_inprocess(deck, {"n": n, "target": target, "scheme": scheme, "v": v, "tend": 0.3}, measure,
                        label=f"interface columns {target} {scheme} n={n}", quiet=True)
    if run.result is None:
        raise RuntimeError(f"interface_columns: {run.error}")
    return run.result


BAR_SCHEMES: tuple[str, ...] = ("sph", "dsph_paper_interface", "dsph_contact", "dsph_sph_strain", "dsph")


def run_example(example_dir: str, resolutions: Sequence[int] = (50, 100, 200),
                quiet: bool = False) -> dict[str, object]:
    """Convergence of the bar answers with resolution for each scheme of BAR_SCHEMES;
    writes results.json and convergence.png in the example folder."""
    table = schemes.load()
    deck = os.path.join(example_dir, "in.bars")
    results: list[BarResult] = []
    for target, tend in (("steel", 1.5), ("aluminium", 0.5)):
        for scheme in BAR_SCHEMES:
            for n in resolutions:
                r = run_bars(deck, n, target=target, scheme=scheme, tend=tend)
                results.append(r)
                if not quiet:
                    print(f"  {target:9s} {table.label(scheme):34s} n={n:4d}  stress {r.interface_stress / 1e6:7.1f}/"
                          f"{r.exact_interface_stress / 1e6:.1f} MPa  u* {r.interface_velocity:6.3f}/"
                          f"{r.exact_interface_velocity:.3f}  residual {r.striker_residual:7.3f}  "
                          f"{r.run.time:5.1f} s" + ("" if r.completed else f"  STOPPED: {r.run.error}"), flush=True)
    data: dict[str, object] = {"resolutions": list(resolutions), "schemes": list(BAR_SCHEMES),
                               "runs": [dict(r.summary(), variant=table.label(r.scheme)) for r in results]}
    write_json(os.path.join(example_dir, "results.json"), data)
    convergence_figure(results, os.path.join(example_dir, "convergence.png"))
    return data


def convergence_figure(results: Sequence[BarResult], path: str) -> None:
    table = schemes.load()
    fig, axes = pyplot().subplots(1, 3, figsize=(14, 3.8), constrained_layout=True)
    panels = ((axes[0], "steel", "stress"), (axes[1], "aluminium", "stress"), (axes[2], "steel", "residual"))
    for scheme in dict.fromkeys(r.scheme for r in results):
        for ax, target, what in panels:
            mine = [r for r in results if r.scheme == scheme and r.target == target]
            y = [r.stress_error if what == "stress" else abs(r.striker_residual) / r.v for r in mine]
            ax.loglog([r.n for r in mine], [max(v, 1e-6) for v in y], "o-", label=table.label(scheme))
    for ax, title in zip(axes, ("identical steel bars: interface stress error",
                                "steel onto aluminium: interface stress error",
                                "identical bars: |striker residual| / v (exact 0)")):
        decorate(ax, "particles per bar", title=title, grid="both", fontsize=9)
    axes[0].set_ylabel("relative error")
    axes[2].legend(fontsize=7)
    save(fig, path, 110)


def job(args: argparse.Namespace) -> int:
    run_example(os.path.join(repo_root(), "examples", "bars"))
    print("Figure: examples/bars/convergence.png   Metrics: examples/bars/results.json")
    return 0
