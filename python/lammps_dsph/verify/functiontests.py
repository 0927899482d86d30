"""The paper's function tests (Sections 2-3) and their 2D/3D analogues, run in process: the SPH, CSPM and
DSPH estimates of compute sph/interp against the exact field."""

from __future__ import annotations

import argparse
import os
from dataclasses import dataclass, field

import numpy as np

from ..dumps import Array
from ..inprocess import Measured, Session, run_inprocess
from ..session import repo_root
from .common import decorate, pyplot, save, write_json

ESTIMATES = ("sph", "cspm", "dsph")   # the columns of compute sph/interp, in order


def _by_id(session: Session, compute: str, ncols: int) -> Array:
    """Per-atom array of a compute, rows sorted by atom ID (single rank)."""
    order = np.argsort(session.atoms("id"))
    return session.compute_atom(compute)[order, :ncols]


@dataclass
class PaperSweep:
    """Errors at the interface particle 10k of the 1D paper set-up refined by k over the
    (x, y) displacements of particles 10k+1 and 10k+2 (in units of the spacing 1/k)."""

    xs: Array
    ys: Array
    k: int = 1
    natoms: int = 0
    value_error: dict[str, Array] = field(default_factory=dict)
    deriv_error: dict[str, Array] = field(default_factory=dict)

    def max_errors(self) -> dict[str, dict[str, float]]:
        return {
            "value_eq7_max_abs_error": {s: float(np.max(np.abs(self.value_error[s]))) for s in ESTIMATES},
            "derivative_eq9_max_abs_error": {s: float(np.max(np.abs(self.deriv_error[s]))) for s in ESTIMATES},
        }


def paper_sweep(deck: str, xs: Array, ys: Array, k: int = 1) -> Measured[PaperSweep]:
    """The eq (7)/(9) tests for every (x, y) at resolution k (20k particles at spacing 1/k, particles 10k+1
    and 10k+2 moved by x/k and y/k, read at particle 10k); exact value 100, exact derivative 10."""

    def measure(session: Session) -> PaperSweep:
        out = PaperSweep(xs=np.asarray(xs), ys=np.asarray(ys), k=k, natoms=session.natoms())
        for s in ESTIMATES:
            out.value_error[s] = np.zeros((len(xs), len(ys)))
            out.deriv_error[s] = np.zeros((len(xs), len(ys)))
        i10 = 10 * k
        for ix, dx in enumerate(xs):
            for iy, dy in enumerate(ys):
                session.command(f"set atom {i10 + 1} x {float((i10 + 1 + dx) / k)!r}")
                session.command(f"set atom {i10 + 2} x {float((i10 + 2 + dy) / k)!r}")
                session.run(0, post=False)
                value = _by_id(session, "value", 7)[i10 - 1]
                deriv = _by_id(session, "deriv", 7)[i10 - 1]
                for c, s in enumerate(ESTIMATES):
                    out.value_error[s][ix, iy] = value[c] - 100.0
                    out.deriv_error[s][ix, iy] = deriv[3 + c] - 10.0
        return out

    return run_inprocess(deck, {"k": k}, measure, label=f"function tests 1D k={k}")


@dataclass
class AnalogueResult:
    dim: int
    shape: str
    natoms: int
    value_max_rel_error: dict[str, float]
    gradient_max_rel_error: dict[str, float]
    dsph_gradient_fallbacks: int
    near_interface: int


def exact_fields(types: Array) -> tuple[Array, Array]:
    """Exact value and gradient of the deck's two fields at each particle."""
    one = types == 1
    value = np.where(one, 3.0, -7.0)
    grad = np.zeros((len(types), 2))
    grad[one] = (2.0, -3.0)
    grad[~one] = (-5.0, 4.0)
    return value, grad


def analogue(deck: str, dim: int, shape: str, seed: int = 4928, jitter: float = 0.25,
             k: int = 1) -> Measured[AnalogueResult]:
    """The 2D/3D analogue: each estimate's largest relative error.  ``k`` refines the
    particle spacing (and h, the jitter) by k on the same domain."""

    def measure(session: Session) -> AnalogueResult:
        types = session.atoms("type")[np.argsort(session.atoms("id"))]
        ncols = 4 + 3 * dim
        value = _by_id(session, "value", ncols)
        grad = _by_id(session, "grad", ncols)
        v_exact, g_exact = exact_fields(types)
        vrel = {s: float(np.max(np.abs(value[:, c] - v_exact) / np.abs(v_exact))) for c, s in enumerate(ESTIMATES)}
        ok = (grad[:, 3 + 3 * dim].astype(int) & 2) == 0
        gnorm = np.linalg.norm(g_exact, axis=1)
        grel: dict[str, float] = {}
        for c, s in enumerate(ESTIMATES):
            g = grad[:, 3 + c * dim: 3 + c * dim + 2]
            err = np.linalg.norm(g - g_exact, axis=1) / gnorm
            if dim == 3:
                err = np.maximum(err, np.abs(grad[:, 3 + c * dim + 2]) / gnorm)
            grel[s] = float(np.max(err[ok]))
        near = int(np.sum(np.abs(value[:, 1] - v_exact) > 1e-6 * np.abs(v_exact)))
        return AnalogueResult(dim=dim, shape=shape, natoms=len(types), value_max_rel_error=vrel,
                              gradient_max_rel_error=grel, dsph_gradient_fallbacks=int(np.sum(~ok)),
                              near_interface=near)

    return run_inprocess(deck, {"dim": dim, "shape": shape, "seed": seed, "jitter": jitter, "k": k}, measure,
                         label=f"function tests {dim}D {shape} k={k}")


def default_sweep_axes() -> tuple[Array, Array]:
    """The paper's ranges: x in [-0.5, 0.5), y in [-0.5, 1), step 0.05."""
    return (np.round(np.arange(-0.5, 0.5 - 1e-9, 0.05), 10), np.round(np.arange(-0.5, 1.0 - 1e-9, 0.05), 10))


def run_example(example_dir: str, quiet: bool = False) -> dict[str, object]:
    """Run every function test of ``examples/function-tests``; write results.json and the figure."""
    xs, ys = default_sweep_axes()
    sweep = paper_sweep(os.path.join(example_dir, "in.function-tests"), xs, ys).value()
    results: dict[str, object] = {"paper_1d": sweep.max_errors(),
                                  "sweep": {"x": [float(xs[0]), float(xs[-1]), len(xs)],
                                            "y": [float(ys[0]), float(ys[-1]), len(ys)]}}
    sweep_error_maps(sweep, os.path.join(example_dir, "function-tests.png"))
    deck_nd = os.path.join(example_dir, "in.function-tests-nd")
    for dim in (2, 3):
        for shape in ("planar", "curved"):
            r = analogue(deck_nd, dim, shape).value()
            results[f"{dim}d_{shape}"] = {
                "natoms": r.natoms, "value_max_rel_error": r.value_max_rel_error,
                "gradient_max_rel_error": r.gradient_max_rel_error,
                "dsph_gradient_fallbacks": r.dsph_gradient_fallbacks,
            }
    write_json(os.path.join(example_dir, "results.json"), results, indent=2)
    if not quiet:
        print_summary(sweep.max_errors(), {k: v for k, v in results.items() if k[0].isdigit()})
    return results


def print_summary(paper: dict[str, dict[str, float]], analogues: dict[str, object]) -> None:
    """The table `python -m lammps_dsph function-tests` prints: each estimate's largest error."""
    def row(label: str, errors: dict[str, float]) -> None:
        print(f"  {label:28s} " + " ".join(f"{errors[s]:12.4g}" for s in ESTIMATES))

    print("Function tests (Yan, Xu & Zhang 2013, Sections 2-3): largest error at particle 10")
    print(f"  {'test':28s} {'SPH':>12s} {'CSPM':>12s} {'DSPH':>12s}")
    row("value, eq (7), exact 100", paper["value_eq7_max_abs_error"])
    row("derivative, eq (9), exact 10", paper["derivative_eq9_max_abs_error"])
    print("2D/3D analogues (jittered particles): largest relative error over all particles")
    for key, entry in analogues.items():
        assert isinstance(entry, dict)
        row(key + " value", entry["value_max_rel_error"])
        row(key + " gradient", entry["gradient_max_rel_error"])


def sweep_error_maps(sweep: PaperSweep, path: str) -> None:
    """|error| at particle 10 over the (x, y) displacements, one panel per estimate and test."""
    xs, ys = sweep.xs, sweep.ys
    fig, axes = pyplot().subplots(2, len(ESTIMATES), figsize=(4.0 * len(ESTIMATES), 6.6), constrained_layout=True)
    extent = (ys[0], ys[-1], xs[0], xs[-1])
    for row, (label, errs) in enumerate((("value, eq (7)", sweep.value_error),
                                         ("derivative, eq (9)", sweep.deriv_error))):
        vmax = max(float(np.max(np.abs(e))) for e in errs.values()) or 1.0
        im = None
        for col, s in enumerate(ESTIMATES):
            ax = axes[row, col]
            im = ax.imshow(np.abs(errs[s]), origin="lower", aspect="auto", extent=extent, vmin=0.0,
                           vmax=vmax, cmap="viridis")
            ax.set_title(f"{s.upper()} {label}\nmax |error| = {np.max(np.abs(errs[s])):.3g}")
            decorate(ax, "y (shift of particle 12)", "x (shift of particle 11)", grid="")
        fig.colorbar(im, ax=axes[row, :], label="|error| at particle 10")
    save(fig, path, 110)


def job(args: argparse.Namespace) -> int:
    example = os.path.join(repo_root(), "examples", "function-tests")
    run_example(example)
    print(f"Figure: {os.path.join(example, 'function-tests.png')}")
    print(f"Metrics: {os.path.join(example, 'results.json')}")
    return 0
