"""The report's problems over series of resolutions against answers that do not come from the code: the
function tests, elastic bars, separating blocks and the Liu & Liu and Sod shock tubes, with MACHDYN's smd/ulsph
beside them; a failed run is a FAILED row."""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import partial

import numpy as np

from .. import schemes
from ..dumps import Frame
from ..inprocess import Measured, Session, run_inprocess
from ..runs import run_deck
from .bars import L_BAR, BarResult, run_bars
from .common import Progress
from .functiontests import ESTIMATES, analogue, paper_sweep
from .materials import ELASTIC, STEEL, impact_interface
from .riemann import State, sample, star_state
from .workprecision import Row, failed_row, timed

# named schemes (examples/common/in.schemes) of the solid problems and of the shock tubes
SCHEMES: tuple[str, ...] = ("sph", "cspm", "dsph_paper_interface", "dsph_contact", "dsph")
SHOCK_SCHEMES: tuple[str, ...] = ("paper_sph_summation", "paper_sph", "cspm", "dsph_paper_interface",
                                  "dsph_contact", "dsph")
# the estimates of compute sph/interp (function tests)
ESTIMATE_LABELS = {"sph": "SPH", "cspm": "CSPM", "dsph": "DSPH"}

SECONDS_PER_PARTICLE_STEP = 1.3e-6   # measured on the quick profile: for the time left only
# LAMMPS's MACHDYN smd/ulsph, the peer of the bars and the separating blocks: the decks *-ulsph take the same
# options, with compute ``solid`` = smd/ulsph/stress (xx, yy, zz, xy, xz, yz, von Mises); MACHDYN's printf
# banner is silenced (quiet runs)
PEER = "smd/ulsph (MACHDYN)"
ULSPH_STRESS_XX, ULSPH_VON_MISES = 0, 6


def label(scheme: str) -> str:
    return schemes.load().label(scheme)


def exact_striker_mean_velocity(t_over_T: np.ndarray, v: float) -> np.ndarray:
    """Identical bars, T = 2L/c: the striker's mean velocity is v (1 - t/T) in contact, 0 after."""
    t = np.asarray(t_over_T)
    return np.where(t < 1.0, v * (1.0 - t), 0.0)


def _bar_row(problem: str, scheme: str, r: BarResult, seconds: float, reps: int) -> Row:
    if not r.completed:
        return failed_row(problem, scheme, r.n, 8 * r.n, r.run.error, L_BAR / r.n)
    errors = {"interface_stress": r.stress_error, "interface_stress_L1": r.interface_stress_l1,
              "interface_velocity": r.velocity_error}
    hist: dict[str, list[float]] = {}
    if r.target == r.striker:
        errors["striker_residual"] = abs(r.striker_residual) / r.v
        exact = exact_striker_mean_velocity(np.array(r.history["t"]), r.v)
        hist = {"t": r.history["t"], "error": list(np.abs(np.array(r.history["striker"]) - exact) / r.v)}
    ok = bool(np.isfinite(list(errors.values())).all())
    return Row(problem, scheme, r.n, 8 * r.n, r.run.steps, seconds, errors, ok, "" if ok else "non-finite error",
               hist, L_BAR / r.n, reps)


def bar_problem(deck: str, resolutions: Sequence[int], target: str, progress: Progress,
                peer_root: str | None = None, peer_resolutions: Sequence[int] | None = None,
                striker: str = "steel") -> list[Row]:
    """Identical (steel onto steel) or bimaterial bars; with ``peer_root`` also smd/ulsph
    (examples/bars/in.bars-ulsph, a steel striker only) at ``peer_resolutions``."""
    if peer_root is not None and striker != PEER_STRIKER:
        raise ValueError(f"bar_problem: the smd/ulsph deck has a {PEER_STRIKER} striker, not {striker}")
    rows = []
    tend = 1.5 if target == striker else 0.3
    # bars-steel (identical), bars-aluminium (steel onto aluminium), bars-aluminium-steel
    problem = f"bars-{target}" if striker == "steel" else f"bars-{striker}-{target}"
    for scheme in SCHEMES:
        for n in resolutions:
            progress.step(f"bars ({striker} onto {target}) {label(scheme)} n={n}")
            r, seconds, reps = timed(partial(run_bars, deck, n, target=target, scheme=scheme, tend=tend,
                                             striker=striker))
            rows.append(_bar_row(problem, label(scheme), r, seconds, reps))
    if peer_root is not None:
        for n in (peer_resolutions or resolutions):
            progress.step(f"bars ({target}) {PEER} n={n}")
            peer_deck = os.path.join(peer_root, "examples", "bars", "in.bars-ulsph")
            r, seconds, reps = timed(partial(run_bars, peer_deck, n, target=target, scheme=None, tend=tend,
                                             stress_column=ULSPH_STRESS_XX, quiet=True))
            rows.append(_bar_row(problem, PEER, r, seconds, reps))
    return rows


def bar_costs(resolutions: Sequence[int], peer_resolutions: Sequence[int]) -> list[float]:
    """Expected seconds of the runs of bar_problems: 8n particles x 30n (identical bars,
    tend 1.5) or 6n (bimaterial, tend 0.3) steps; smd/ulsph about 3 times dearer."""
    out: list[float] = []
    for striker, target in BAR_PAIRS:
        per_step = 240.0 if striker == target else 48.0
        out += [per_step * n * n * SECONDS_PER_PARTICLE_STEP for n in resolutions] * len(SCHEMES)
        if striker == PEER_STRIKER:
            out += [3 * per_step * n * n * SECONDS_PER_PARTICLE_STEP for n in peer_resolutions]
    return out


# the report's bar problems, (striker, target): identical, heavy onto light, light onto heavy
BAR_PAIRS: tuple[tuple[str, str], ...] = (("steel", "steel"), ("steel", "aluminium"), ("aluminium", "steel"))
PEER_STRIKER = "steel"   # the only striker of the smd/ulsph deck (examples/bars/in.bars-ulsph)


def bar_problems(deck: str, resolutions: Sequence[int], progress: Progress, peer_root: str | None = None,
                 peer_resolutions: Sequence[int] | None = None) -> list[Row]:
    """The rows of the bar problems of BAR_PAIRS (the peer smd/ulsph for a steel striker)."""
    return [row for striker, target in BAR_PAIRS
            for row in bar_problem(deck, resolutions, target, progress, striker=striker,
                                   peer_root=peer_root if striker == PEER_STRIKER else None,
                                   peer_resolutions=peer_resolutions)]


SEP_L = 0.02  # block length, m (examples/separating-blocks)


@dataclass
class Separation:
    """Largest spurious stresses over the run (relative to the reference stress), the
    final velocities, and the history of the largest von Mises stress."""

    errors: dict[str, float]
    history: dict[str, list[float]]
    natoms: int
    steps: int


def run_separating(deck: str, n: int, variables: Mapping[str, object], peer: bool = False,
                   samples: int = 40) -> Measured[Separation]:
    """Run the separating blocks in process, tracking the largest von Mises stress and
    |pressure| over all particles against time; exact answer 0 (and velocities v, 0)."""
    target = str(variables.get("target", "aluminium"))
    v = abs(float(str(variables.get("v", -20.0))))
    sref = impact_interface(STEEL, ELASTIC[target], v)[1]   # the stress scale: the blocks colliding at |v|

    def measure(session: Session) -> Separation:
        nsteps = int(session.equal("nsteps"))
        dt = float(session.setting("dt"))
        t_unit = SEP_L / STEEL.c_long
        session.command("thermo 0")
        chunk = max(1, nsteps // samples)
        session.run(0, post=False)
        hist: dict[str, list[float]] = {"t": [], "error": [], "pressure": []}
        vm_max = p_max = 0.0
        done = 0
        while done < nsteps:
            step = min(chunk, nsteps - done)
            session.run(step, pre=False, post=False)
            done += step
            sol = session.compute_atom("solid")
            if peer:
                vm = sol[:, ULSPH_VON_MISES]
                p = -(sol[:, 0] + sol[:, 1] + sol[:, 2]) / 3.0
            else:
                vm, p = sol[:, 7], sol[:, 0]
            vmt, pt = float(np.max(np.abs(vm))), float(np.max(np.abs(p)))
            if not (np.isfinite(vmt) and np.isfinite(pt)):
                raise RuntimeError(f"non-finite stress at step {done}")
            vm_max, p_max = max(vm_max, vmt), max(p_max, pt)
            hist["t"].append(done * dt / t_unit)
            hist["error"].append(vmt / sref)
            hist["pressure"].append(pt / sref)
        vx = session.atoms("v")[:, 0]
        types = session.atoms("type")
        return Separation({"spurious_von_mises": vm_max / sref, "spurious_pressure": p_max / sref,
                           "target_velocity": abs(float(np.mean(vx[types == 2]))) / v,
                           "striker_velocity": abs(float(np.mean(vx[types == 1])) + v) / v},
                          hist, session.natoms(), nsteps)

    return run_inprocess(deck, {"n": n, **variables}, measure, label=f"separating blocks n={n}", quiet=peer)


def separating_problem(root: str, resolutions: Sequence[int], progress: Progress, peer: bool = True,
                       target: str = "aluminium") -> list[Row]:
    """examples/separating-blocks: steel moving away at 20 m/s from a target at rest."""
    deck = os.path.join(root, "examples", "separating-blocks", "in.separating-blocks")
    cases: list[tuple[str, str, dict[str, object], bool]] = [
        (label(s), deck, {"scheme": s}, False) for s in SCHEMES]
    if peer:
        cases.append((PEER, deck.replace("in.separating-blocks", "in.separating-blocks-ulsph"), {}, True))
    rows = []
    for name, path, var, is_peer in cases:
        for n in resolutions:
            progress.step(f"separating blocks {name} n={n}")
            variables = {**var, "target": target, "v": "-20.0"}
            run, seconds, reps = timed(partial(run_separating, path, n, variables, peer=is_peer))
            if run.result is None:
                rows.append(failed_row("separating-blocks", name, n, n * (n // 2) * 2, run.error, SEP_L / n))
                continue
            out = run.result
            rows.append(Row("separating-blocks", name, n, out.natoms, out.steps, seconds, out.errors,
                            True, "", out.history, SEP_L / n, reps))
    return rows


def separating_costs(resolutions: Sequence[int], peer: bool = True) -> list[float]:
    out = [10.0 * n ** 3 * SECONDS_PER_PARTICLE_STEP for n in resolutions] * len(SCHEMES)
    return out + ([20.0 * n ** 3 * SECONDS_PER_PARTICLE_STEP for n in resolutions] if peer else [])


FT_SWEEP = (np.array([-0.5, -0.25, 0.0, 0.25, 0.45]), np.array([-0.5, -0.25, 0.0, 0.5, 0.95]))


def function_test_problems(root: str, ks_1d: Sequence[int], ks_nd: Sequence[int], progress: Progress) -> list[Row]:
    """Value and gradient errors of SPH, CSPM and DSPH: the paper's 1D set-up over a 5 x 5 sweep and the
    jittered 2D/3D analogues with a curved interface, refined by k."""
    folder = os.path.join(root, "examples", "function-tests")
    rows: list[Row] = []
    for k in ks_1d:
        progress.step(f"function tests 1D k={k}")
        run1, seconds, reps = timed(partial(paper_sweep, os.path.join(folder, "in.function-tests"), *FT_SWEEP,
                                            k=k))
        for est, name in ESTIMATE_LABELS.items():
            if run1.result is None:
                rows.append(failed_row("function-tests-1d", name, k, 20 * k, run1.error, 1.0 / k))
                continue
            p, m = run1.result, run1.result.max_errors()
            rows.append(Row("function-tests-1d", name, k, p.natoms, len(FT_SWEEP[0]) * len(FT_SWEEP[1]), seconds,
                            {"value": m["value_eq7_max_abs_error"][est] / 100.0,
                             "gradient": m["derivative_eq9_max_abs_error"][est] / 10.0}, True, "", {}, 1.0 / k,
                            reps))
    for dim in (2, 3):
        problem = f"function-tests-{dim}d"
        for k in ks_nd:
            progress.step(f"function tests {dim}D curved k={k}")
            run2, seconds, reps = timed(partial(analogue, os.path.join(folder, "in.function-tests-nd"), dim,
                                                "curved", k=k))
            for est, name in ESTIMATE_LABELS.items():
                if run2.result is None:
                    rows.append(failed_row(problem, name, k, 0, run2.error, 1.0 / k))
                    continue
                a = run2.result
                note = f"{a.dsph_gradient_fallbacks} DSPH fallbacks excluded" if a.dsph_gradient_fallbacks else ""
                rows.append(Row(problem, name, k, a.natoms, 1, seconds,
                                {"value": a.value_max_rel_error[est], "gradient": a.gradient_max_rel_error[est]},
                                True, note, {}, 1.0 / k, reps))
    assert set(ESTIMATE_LABELS) == set(ESTIMATES)
    return rows


def function_test_costs(ks_1d: Sequence[int], ks_nd: Sequence[int]) -> list[float]:
    return [0.1] * (len(ks_1d) + 2 * len(ks_nd))


@dataclass(frozen=True)
class Tube:
    left: tuple[float, float, float]
    right: tuple[float, float, float]
    nleft: int
    problem: str        # the deck's -var problem
    name: str           # the report's problem name


LIU = Tube(left=(1.0, 0.0, 1.0), right=(0.25, 0.0, 0.1795), nleft=320, problem="liu", name="shock-tube")
SOD = Tube(left=(1.0, 0.0, 1.0), right=(0.125, 0.0, 0.1), nleft=640, problem="sod", name="sod")
CONTACT_WINDOW = 0.05   # half-width of the window around the exact contact for L1_rho_contact
T_END = 0.2


def shock_errors(d: Frame, left: State, right: State, t: float) -> dict[str, float]:
    """L1 errors of rho, u, p over |x| < 0.5 of one dump frame at time t against the exact
    Riemann solution, and of rho within CONTACT_WINDOW of the exact contact."""
    m = np.abs(d["x"]) < 0.5
    exact = sample(left, right, 1.4, d["x"][m], t)
    errors = {f"L1_{q}": float(np.mean(np.abs(sim[m] - exact[q])))
              for q, sim in (("rho", d["c_rhoa"]), ("u", d["vx"]), ("p", d["c_solid[1]"]))}
    near = np.abs(d["x"][m] - t * star_state(left, right, 1.4)[1]) < CONTACT_WINDOW
    errors["L1_rho_contact"] = float(np.mean(np.abs(d["c_rhoa"][m][near] - exact["rho"][near])))
    return errors


def shock_problem(deck: str, scales: Sequence[int], progress: Progress, tube: Tube = LIU,
                  frames: int = 10) -> list[Row]:
    """L1 errors of rho, u, p (|x| < 0.5) and of rho near the contact at t = 0.2 against the exact Riemann
    solution; the finest run of each scheme dumps ``frames`` frames for the error history."""
    left, right = State(*tube.left), State(*tube.right)
    rows = []
    for scheme in SHOCK_SCHEMES:
        for k in scales:
            progress.step(f"{tube.name} {label(scheme)} scale={k}")
            n = round((tube.nleft + 80) * k)
            sampled = frames > 0 and k == max(scales)
            variables = {"scheme": scheme, "scale": k, "problem": tube.problem, "frames": frames if sampled else 0}
            run, seconds, reps = timed(partial(run_deck, deck, variables, label=f"{tube.name} {scheme} k={k}"))
            if not run.completed or run.final is None:
                rows.append(failed_row(tube.name, label(scheme), n, n, run.error, 1.0 / n))
                continue
            history: dict[str, list[float]] = {}
            if sampled and run.frames:
                hist = [(T_END * f.step / run.steps, shock_errors(f, left, right, T_END * f.step / run.steps)["L1_rho"])
                        for f in run.frames if f.step > 0]
                history = {"t": [t for t, _ in hist], "error": [e for _, e in hist]}
            rows.append(Row(tube.name, label(scheme), n, n, run.steps, seconds,
                            shock_errors(run.final, left, right, T_END), True, "", history, 1.0 / n, reps))
    return rows


def shock_costs(scales: Sequence[int], tube: Tube = LIU) -> list[float]:
    per = 16000.0 if tube is LIU else 57600.0
    return [per * k * k * SECONDS_PER_PARTICLE_STEP for k in scales] * len(SHOCK_SCHEMES)
