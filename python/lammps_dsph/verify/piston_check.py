"""The elastic-plastic piston (examples/piston) against its exact answer (verify.piston): resolution and
time-step series and variants; plateau stresses and velocities, front positions and widths of the final profile."""

from __future__ import annotations

import argparse
import os
import pathlib
import tempfile
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field

import numpy as np

from ..runs import run_deck
from .common import Progress, deck_path, decorate, example_dir, pyplot, save, write_json
from .piston import COPPER, U_PISTON, PistonSolution, acoustic, front_positions, profiles, solve
from .piston import table as exact_table

L_TARGET = 0.01  # must match examples/piston/in.piston
DEFAULT_VISC = "0.6 0.6 0.1"  # the deck's default viscosity


@dataclass
class Profile:
    """Per-column means of the target at the final step (columns by initial position)."""

    column: np.ndarray
    x: np.ndarray
    sigma_xx: np.ndarray
    u: np.ndarray
    von_mises: np.ndarray
    plastic_strain: np.ndarray


def read_profile(path: str) -> Profile:
    """The last block of the fix ave/chunk file written by in.piston."""
    with open(path) as fh:
        lines = [ln for ln in fh.read().splitlines() if ln.strip() and not ln.startswith("#")]
    heads = [i for i, ln in enumerate(lines) if len(ln.split()) == 3]
    if not heads:
        raise ValueError(f"no chunk block in {path}")
    start = heads[-1]
    nchunk = int(lines[start].split()[1])
    rows = np.array([[float(v) for v in ln.split()] for ln in lines[start + 1:start + 1 + nchunk]])
    rows = rows[rows[:, 1] > 0]  # columns with atoms
    return Profile(column=rows[:, 0].astype(int), x=rows[:, 2], sigma_xx=rows[:, 3], u=rows[:, 4],
                   von_mises=rows[:, 5], plastic_strain=rows[:, 6])


def window_mean(x: np.ndarray, values: np.ndarray, lo: float, hi: float) -> tuple[float, int]:
    """Mean of the values at lo < x < hi and the number of columns used (NaN if none)."""
    inside = (x > lo) & (x < hi)
    count = int(np.count_nonzero(inside))
    return (float(np.mean(values[inside])) if count else float("nan")), count


def crossing(x: np.ndarray, values: np.ndarray, level: float, below: float | None = None) -> float:
    """The rightmost x (left of 'below' if given) at which the profile crosses 'level',
    by linear interpolation between neighbouring columns; NaN if it never does."""
    order = np.argsort(x)
    x, values = x[order], values[order]
    if below is not None:
        x, values = x[x < below], values[x < below]
    d = values - level
    idx = np.nonzero(np.sign(d[:-1]) * np.sign(d[1:]) <= 0)[0]
    idx = idx[d[idx] != d[idx + 1]]
    if idx.size == 0:
        return float("nan")
    k = idx[-1]
    return float(x[k] + (x[k + 1] - x[k]) * d[k] / (d[k] - d[k + 1]))


@dataclass
class Metrics:
    """What the piston check measures on one final profile (SI units)."""

    time: float
    sigma_hel: float
    sigma_plastic: float
    u_hel: float
    u_plastic: float
    columns_hel: int
    columns_plastic: int
    x_elastic: float
    x_plastic: float
    sigma_hel_flat: float
    width_elastic: float
    width_plastic: float
    exact: dict[str, float] = field(default_factory=dict)

    def error(self, name: str, exact: str = "") -> float:
        """A measured value relative to its exact one (of the same name, or ``exact``), minus 1."""
        return float(getattr(self, name)) / self.exact[exact or name] - 1.0

    @property
    def hel_error(self) -> float:
        return self.error("sigma_hel")

    @property
    def hel_flat_error(self) -> float:
        return self.error("sigma_hel_flat", "sigma_hel")

    @property
    def plastic_error(self) -> float:
        return self.error("sigma_plastic")

    def front_errors(self) -> tuple[float, float]:
        """Front position errors relative to the exact distance travelled."""
        return self.error("x_elastic"), self.error("x_plastic")


def flattest(x: np.ndarray, values: np.ndarray, lo: float, hi: float) -> float:
    """The value where the 3-column running mean is flattest in lo < x < hi (the top of the precursor
    when no column is free of both fronts)."""
    order = np.argsort(x)
    x, values = x[order], values[order]
    if x.size < 5:
        return float("nan")
    smooth = np.convolve(values, np.ones(3) / 3.0, mode="same")
    slope = np.abs(np.gradient(smooth, x))
    inside = np.nonzero((x > lo) & (x < hi))[0]
    inside = inside[(inside > 0) & (inside < x.size - 1)]
    if inside.size == 0:
        return float("nan")
    k = inside[np.argmin(slope[inside])]
    return float(smooth[k])


def measure(profile: Profile, t: float, sol: PistonSolution) -> Metrics:
    """Plateaus over the central half of each exact plateau, fronts at the midpoints, widths between 25 % and
    75 % of the jump."""
    if sol.hel is None or sol.elastic_shock is None or sol.plastic_shock is None:
        raise ValueError("the measurement needs the two-wave answer")
    f = front_positions(sol, t)
    a, b, c = f["piston"], f["plastic"], f["elastic"]
    x, sxx = profile.x, profile.sigma_xx
    plastic, elastic = (a + 0.25 * (b - a), b - 0.25 * (b - a)), (b + 0.25 * (c - b), c - 0.25 * (c - b))
    s_pl, n_pl = window_mean(x, sxx, *plastic)
    s_el, n_el = window_mean(x, sxx, *elastic)
    u_pl, _ = window_mean(x, profile.u, *plastic)
    u_el, _ = window_mean(x, profile.u, *elastic)
    x_el = crossing(x, sxx, 0.5 * s_el)
    x_pl = crossing(x, sxx, 0.5 * (s_el + s_pl), below=x_el)
    s_flat = flattest(x, sxx, x_pl, x_el)
    w_el = crossing(x, sxx, 0.25 * s_el) - crossing(x, sxx, 0.75 * s_el)
    w_pl = (crossing(x, sxx, s_el + 0.25 * (s_pl - s_el), below=x_el)
            - crossing(x, sxx, s_el + 0.75 * (s_pl - s_el), below=x_el))
    exact = {"sigma_hel": sol.hel.sigma_xx, "sigma_plastic": sol.plastic.sigma_xx, "u_hel": sol.hel.u,
             "u_plastic": sol.plastic.u, "x_elastic": c, "x_plastic": b}
    return Metrics(time=t, sigma_hel=s_el, sigma_plastic=s_pl, u_hel=u_el, u_plastic=u_pl,
                   columns_hel=n_el, columns_plastic=n_pl, x_elastic=x_el, x_plastic=x_pl,
                   sigma_hel_flat=s_flat, width_elastic=w_el, width_plastic=w_pl, exact=exact)


@dataclass
class PistonRun:
    n: int
    scheme: str
    cfl: float
    join: str
    visc: str
    pairx: str
    extra_vars: dict[str, str] = field(default_factory=dict)
    steps: int = 0
    wall_time: float = 0.0
    metrics: Metrics | None = None
    profile: Profile | None = None
    error: str = ""

    @property
    def label(self) -> str:
        body = "" if self.join == "continuous" else f", {self.join}"
        extra = f", {self.pairx}" if self.pairx else ""
        more = "".join(f", {k} {v}" for k, v in self.extra_vars.items())
        visc = "" if self.visc == DEFAULT_VISC else f", visc {self.visc}"
        return f"{self.scheme} n={self.n} cfl={self.cfl:g}{body}{extra}{more}{visc}"

    def summary(self) -> dict[str, object]:
        d: dict[str, object] = {"n": self.n, "scheme": self.scheme, "cfl": self.cfl, "join": self.join,
                                "visc": self.visc, "pairx": self.pairx, "extra_vars": self.extra_vars,
                                "steps": self.steps,
                                "wall_time_s": round(self.wall_time, 3), "error": self.error}
        if self.metrics is not None:
            m = self.metrics
            e_el, e_pl = m.front_errors()
            d.update({"time_s": m.time, "sigma_hel_Pa": m.sigma_hel, "sigma_plastic_Pa": m.sigma_plastic,
                      "u_hel_m_s": m.u_hel, "u_plastic_m_s": m.u_plastic,
                      "hel_error": m.hel_error, "plastic_error": m.plastic_error,
                      "x_elastic_m": m.x_elastic, "x_plastic_m": m.x_plastic,
                      "x_elastic_error": e_el, "x_plastic_error": e_pl,
                      "x_elastic_error_dx": (m.x_elastic - m.exact["x_elastic"]) * self.n / L_TARGET,
                      "x_plastic_error_dx": (m.x_plastic - m.exact["x_plastic"]) * self.n / L_TARGET,
                      "sigma_hel_flat_Pa": m.sigma_hel_flat, "hel_flat_error": m.hel_flat_error,
                      "width_elastic_m": m.width_elastic, "width_plastic_m": m.width_plastic,
                      "width_elastic_dx": m.width_elastic * self.n / L_TARGET,
                      "width_plastic_dx": m.width_plastic * self.n / L_TARGET,
                      "columns_hel": m.columns_hel, "columns_plastic": m.columns_plastic,
                      "exact": m.exact})
        return d


def run_piston(n: int, scheme: str = "dsph", cfl: float = 0.3, join: str = "continuous",
               visc: str | None = None, pairx: str = "", workdir: str | None = None,
               sol: PistonSolution | None = None, extra_vars: dict[str, str] | None = None,
               timeout: float = 1800.0) -> PistonRun:
    """Run in.piston in workdir (a temporary folder if None) and measure its final profile."""
    sol = sol or solve(COPPER, U_PISTON)
    run = PistonRun(n=n, scheme=scheme, cfl=cfl, join=join, visc=visc or DEFAULT_VISC, pairx=pairx,
                    extra_vars=dict(extra_vars or {}))
    variables: dict[str, str] = {"n": str(n), "scheme": scheme, "cfl": str(cfl), "join": join}
    if visc is not None:
        variables["visc"] = visc  # one argument: LAMMPS substitutes it as the text "a b eta"
    if pairx:
        variables["pairx"] = pairx
    variables.update(extra_vars or {})
    with tempfile.TemporaryDirectory(prefix="piston-") as tmp:
        out = run_deck(deck_path("piston"), variables, out_dir=workdir or tmp, require=("profile.txt",),
                       label=run.label, timeout=timeout)
        run.wall_time = out.wall_time
        if not out.completed:
            run.error = out.error
            return run
        result = out.result_line("PISTON_RESULT")
        run.steps = result.integer("steps")
        run.profile = read_profile(os.path.join(out.out_dir, "profile.txt"))
        run.metrics = measure(run.profile, result.number("time"), sol)
    return run


def plan(quick: bool) -> dict[str, list[dict[str, object]]]:
    """The resolution and time-step series and (full) the variants: SPH, momentum_correction, two bodies,
    h = 1.5 dx, a lower viscosity."""
    if quick:
        return {"resolution": [{"n": n} for n in (100, 200)],
                "timestep": [{"n": 100, "cfl": c} for c in (0.3, 0.15)],
                "variants": []}
    variants: list[dict[str, object]] = []
    for n in (400, 800):
        variants += [{"n": n, "scheme": "sph"},
                     {"n": n, "pairx": "momentum_correction yes"},
                     {"n": n, "join": "discontinuous"},
                     {"n": n, "extra_vars": {"hfac": "1.5"}},
                     {"n": n, "visc": "0.2 0.2 0.1"}]
    return {"resolution": [{"n": n} for n in (100, 200, 400, 800)],
            "timestep": [{"n": 400, "cfl": c} for c in (0.3, 0.15, 0.075)],
            "variants": variants}


def _fmt_row(run: PistonRun) -> str:
    if run.metrics is None:
        return f"| {run.label} | failed: {run.error} | | | | | | | | |"
    m = run.metrics
    e_el, e_pl = m.front_errors()
    return (f"| {run.label} | {m.sigma_hel / 1e6:.2f} ({100 * m.hel_error:+.2f} %) | "
            f"{m.sigma_hel_flat / 1e6:.2f} ({100 * m.hel_flat_error:+.2f} %) | "
            f"{m.sigma_plastic / 1e6:.2f} ({100 * m.plastic_error:+.2f} %) | "
            f"{m.u_hel:.3f} / {m.u_plastic:.3f} | {1e3 * m.x_elastic:.4f} ({100 * e_el:+.2f} %) | "
            f"{1e3 * m.x_plastic:.4f} ({100 * e_pl:+.2f} %) | "
            f"{1e3 * m.width_elastic:.3f} / {1e3 * m.width_plastic:.3f} | {run.steps} | {run.wall_time:.1f} |")


def table(runs: Sequence[PistonRun], sol: PistonSolution) -> list[str]:
    """A markdown table of the runs, with the exact row first."""
    f = front_positions(sol, runs[0].metrics.time) if runs and runs[0].metrics else None
    assert sol.hel is not None
    head = ["| run | sigma_HEL window (MPa) | sigma_HEL flattest (MPa) | sigma_plastic (MPa) | "
            "u_HEL / u_plastic (m/s) | elastic front (mm) | plastic front (mm) | "
            "widths el. / pl. (mm) | steps | wall (s) |",
            "|---|---|---|---|---|---|---|---|---|---|"]
    exact = (f"| exact | {sol.hel.sigma_xx / 1e6:.2f} | {sol.hel.sigma_xx / 1e6:.2f} | "
             f"{sol.plastic.sigma_xx / 1e6:.2f} | "
             f"{sol.hel.u:.3f} / {sol.plastic.u:.3f} | "
             + (f"{1e3 * f['elastic']:.4f} | {1e3 * f['plastic']:.4f} |" if f else " | |") + " 0 / 0 | | |")
    return head + [exact] + [_fmt_row(r) for r in runs]


def figure(runs: Sequence[PistonRun], sol: PistonSolution, path: str, title: str = "") -> None:
    """sigma_xx and u against x for each run over the exact profiles, and sigma_xx
    around the two fronts (the precursor) enlarged."""
    fig, (ax_s, ax_u, ax_z) = pyplot().subplots(3, 1, figsize=(8, 10))
    done = [(r, r.profile, r.metrics) for r in runs if r.profile is not None and r.metrics is not None]
    for r, prof, _ in done:
        for ax, y in ((ax_s, prof.sigma_xx / 1e6), (ax_u, prof.u), (ax_z, prof.sigma_xx / 1e6)):
            ax.plot(1e3 * prof.x, y, lw=1.0, label=r.label)
    if done:
        t = done[-1][2].time
        x = np.linspace(0.0, L_TARGET, 4001)
        sig, u = profiles(sol, x, t)
        for ax, y in ((ax_s, sig / 1e6), (ax_u, u), (ax_z, sig / 1e6)):
            ax.plot(1e3 * x, y, "k--", lw=1.2, label=f"exact, t = {1e6 * t:.3f} us")
        f = front_positions(sol, t)
        ax_z.set_xlim(1e3 * (f["plastic"] - 0.12 * L_TARGET), 1e3 * (f["elastic"] + 0.06 * L_TARGET))
        assert sol.hel is not None
        ax_z.set_ylim(1.3 * sol.hel.sigma_xx / 1e6, 0.05 * abs(sol.hel.sigma_xx) / 1e6)
        lin = acoustic(sol.material, sol.u_piston)
        ax_z.axhline(lin.sigma_hel / 1e6, color="0.6", lw=0.6, ls=":", label="acoustic HEL")
    ax_s.set_ylabel("sigma_xx (MPa)")
    ax_u.set_ylabel("u (m/s)")
    decorate(ax_z, "x (mm); piston face at u_p t", "sigma_xx (MPa), precursor", grid="")
    ax_s.legend(fontsize=7, loc="lower right")
    ax_z.legend(fontsize=7, loc="lower right")
    ax_s.set_title(title or "copper piston at 20 m/s, 1D strain")
    for ax in (ax_s, ax_u, ax_z):
        ax.grid(alpha=0.3)
    fig.tight_layout()
    save(fig, path, 120)


def costs(quick: bool) -> list[float]:
    """Estimated seconds of each run of the plan (for the report's progress line)."""
    return [0.00002 * float(str(spec["n"])) ** 2 / float(str(spec.get("cfl", 0.3))) * 0.3
            for runs in plan(quick).values() for spec in runs]


def run_series(quick: bool, sol: PistonSolution, progress: Progress) -> dict[str, list[PistonRun]]:
    series: dict[str, list[PistonRun]] = {}
    for name, specs in plan(quick).items():
        series[name] = []
        for spec in specs:
            progress.step(f"piston {name} {spec}")
            run = run_piston(sol=sol, **spec)  # type: ignore[arg-type]
            progress.note(f"{run.label}: {run.wall_time:.1f} s {run.error}")
            series[name].append(run)
    return series


def piston_section(quick: bool, outdir: pathlib.Path, progress: Progress) -> str:
    """The report's section: the exact answer, then the resolution series, the time-step
    series and the variants against it, with the wall time of each run."""
    sol = solve(COPPER, U_PISTON)
    assert sol.hel is not None
    series = run_series(quick, sol, progress)
    figure(series["resolution"], sol, str(outdir / "piston.png"),
           title="copper piston at 20 m/s, 1D strain: DSPH (package defaults)")
    lines = ["## Elastic-plastic piston (exact, 1D strain)", "",
             "A copper slab (rho0 8930, linear EOS c0 3940 m/s, G 45 GPa, perfectly plastic with "
             "Y 90 MPa) driven at 20 m/s (examples/piston: the symmetry plane of a 40 m/s impact of "
             "two copper slabs).  The exact answer of the model is an elastic precursor shock to the "
             f"Hugoniot elastic limit, sigma_HEL = {sol.hel.sigma_xx / 1e6:.2f} MPa, followed by a "
             f"plastic shock to sigma = {sol.plastic.sigma_xx / 1e6:.2f} MPa (lammps_dsph.verify.piston: "
             "Rankine-Hugoniot jumps of the model, no linearisation).  Errors are relative to it; "
             "'window' is the mean over the central half of the exact precursor plateau, "
             "'flattest' the value where the profile is flattest between the fronts.", ""]
    for name, title in (("resolution", "Resolution series (cfl 0.3)"),
                        ("timestep", "Time-step series"), ("variants", "Variants")):
        if series.get(name):
            lines += [f"### {title}", "", *table(series[name], sol), ""]
    lines += ["![piston](piston.png)", ""]
    return "\n".join(lines)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--quick", action="store_true", help="n = 100, 200 and two time steps only")
    parser.add_argument("--exact", action="store_true", help="print the exact answer (no run)")
    parser.add_argument("--out", default=str(example_dir("piston")))


def job(args: argparse.Namespace) -> int:
    sol = solve(COPPER, U_PISTON)
    if args.exact:
        print(exact_table(sol))
        return 0
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    progress = Progress("piston")
    progress.plan(costs(args.quick))
    series = run_series(args.quick, sol, progress)
    for name, done in series.items():
        if done:
            print(f"\n{name}:")
            print("\n".join(table(done, sol)))
    write_json(out / "results.json", {"exact": sol.summary(), "acoustic": asdict(acoustic(sol.material, sol.u_piston)),
                                      "quick": args.quick, "elapsed_s": round(progress.elapsed(), 1),
                                      "series": {k: [r.summary() for r in v] for k, v in series.items()}},
               strict=True)
    figure(series["resolution"], sol, str(out / "piston.png"),
           title="copper piston at 20 m/s, 1D strain: DSPH (package defaults), cfl 0.3")
    print(f"\nwrote {out / 'results.json'} and {out / 'piston.png'}")
    return 0
