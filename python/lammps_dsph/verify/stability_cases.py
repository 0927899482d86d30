"""The cases of the stability table (lammps_dsph.verify.stability): each example folder's
variants (a scheme of the table and the deck variables) and what its runs measure."""

from __future__ import annotations

import pathlib
import re
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..runs import Run, run_deck
from . import stability_measures as sm
from .common import Case, Variant
from .reflogs import slug


@dataclass
class StabilityCase(Case):
    """A case of the table: its history columns beyond BASE_COLUMNS, its variants (quick
    or full profile), its metrics and the expected seconds per run (quick, full)."""

    extra_columns: tuple[str, ...] = ()
    variants: Callable[[bool], list[Variant]] = lambda quick: []
    metrics: Callable[[Run], sm.Metrics] = lambda run: {}
    seconds: tuple[float, float] = (1.0, 1.0)
    timeout: float = 900.0
    results: str = "results.json"  # the file of the example folder the table's runs go to
    energy_conserved: bool = True  # False: K + sum m e is not conserved (external work, U unused)

    @property
    def figure(self) -> str:
        """The figure's file in the example folder: <case>.png, or named as the results file."""
        return f"{self.name}.png" if self.results == "results.json" else self.results.replace(".json", ".png")


def run_name(variant: Variant) -> str:
    """The folder of a variant's run: <label>.<scheme>."""
    return f"{slug(variant.label)}.{variant.scheme}"


def run_variant(case: StabilityCase, variant: Variant, out_dir: pathlib.Path, timeout: float | None = None) -> Run:
    """One variant of a case; a stopped, crashed or timed-out run is reported in the Run."""
    return run_deck(case.deck, variant.deck_variables(), out_dir=out_dir, label=variant.label,
                    history=sm.BASE_COLUMNS + case.extra_columns, timeout=timeout or case.timeout)


def _variants(case: str, labels: dict[str, dict[str, str]], common: dict[str, str]) -> list[Variant]:
    """Each label's deck variables (over the common ones) with every scheme of the table."""
    return [Variant(label, scheme, variables=dict(sorted({**common, **lv}.items())))
            for label, lv in labels.items() for scheme in sm.SCHEMES]


HOURGLASS = "hourglass 0.5"
HOURGLASS_SCHEMES = ("dsph",)
# epsilon of the artificial stress that keeps the 1 mm rubber rings whole with the
# corrected force and the hourglass term (0.3, Gray et al.'s value for SPH, does not;
# examples/rubber-rings/README.md)
STRONG_ASTRESS = 1.0


def _astress_variants(case: str, dx: float, tend: str) -> list[Variant]:
    """Without and with artificial stress (0.3, 4, dx); for the default also with the hourglass term, and with
    it and artificial stress STRONG_ASTRESS."""
    common = {"dx": str(dx), "tend": tend, "every": "1"}
    labels = {"no artificial stress": {"astress": ""},
              "artificial stress": {"astress": f"artificial_stress 0.3 4 {dx}"}}
    runs = _variants(case, labels, common)
    damped = {f"{label}, {HOURGLASS}": {**lv, "pairx": HOURGLASS} for label, lv in labels.items()}
    damped[f"artificial stress {STRONG_ASTRESS:g}, {HOURGLASS}"] = {
        "astress": f"artificial_stress {STRONG_ASTRESS:g} 4 {dx}", "pairx": HOURGLASS}
    runs += [v for v in _variants(case, damped, common) if v.scheme in HOURGLASS_SCHEMES]
    return runs


def _frame_spacing(run: Run, dx: float) -> tuple[float, float]:
    frames = run.frames + ([run.final] if run.final is not None else [])
    if not frames:
        return float("nan"), float("nan")
    ratios = [sm.spacing_ratios(f, dx) for f in frames]
    return min(r[0] for r in ratios), max(r[1] for r in ratios)


def _spacing_metrics(run: Run, out: sm.Metrics) -> sm.Metrics:
    lo, hi = _frame_spacing(run, float(run.variables["dx"]))
    out["min_nn_spacing_ratio"], out["max_nn_spacing_ratio"] = lo, hi
    out["clumping_or_fracture"] = bool(lo < 0.5 or hi > 1.5) if np.isfinite(lo) else None
    return out


def plate_metrics(run: Run) -> sm.Metrics:
    out: sm.Metrics = {}
    theory = sm.plate_period_theory()
    out["period_theory_s"] = theory
    if run.history and "ytip" in run.history:
        period = sm.oscillation_period(sm.sim_time(run), run.history["ytip"])
        out["period_s"] = period
        out["period_rel_error"] = (period - theory) / theory if np.isfinite(period) else float("nan")
        out["max_tip_displacement_m"] = float(np.nanmax(np.abs(run.history["ytip"])))
    return _spacing_metrics(run, out)


def rings_metrics(run: Run) -> sm.Metrics:
    out: sm.Metrics = {}
    if run.history and "v_ring1" in run.history:
        out["ring1_velocity_start"] = float(run.history["v_ring1"][0])
        out["ring1_velocity_end"] = float(run.history["v_ring1"][-1])
    frames = run.frames + ([run.final] if run.final is not None else [])
    if frames:
        # the fewest rings still closed around their centre in any frame (2: both whole)
        out["closed_rings_min"] = min(sm.closed_rings(f, float(run.variables["dx"])) for f in frames)
    return _spacing_metrics(run, out)


def stiff_variants(quick: bool) -> list[Variant]:
    if quick:
        common = {"dx": "0.002", "nsx": "5", "nsy": "5", "nwx": "30", "nwy": "15", "every": "1"}
    else:
        common = {"dx": "0.001", "every": "1"}
    labels = {"h = 1.2 dx": {"hfac": "1.2"}, "h = 2.0 dx": {"hfac": "2.0"}, "h = 1.0 dx": {"hfac": "1.0"},
              "h = 1.2 dx, random 0.2 dx": {"hfac": "1.2", "jitter": "0.2"}}
    return _variants("stiff-contrast", labels, common)


def stiff_metrics(run: Run) -> sm.Metrics:
    out: sm.Metrics = {}
    h = run.history
    if h and "v_steel" in h:
        out["steel_velocity_end"] = float(h["v_steel"][-1])
        out["steel_lowest_y_end_m"] = float(h["y_steel"][-1])
        out["max_water_pressure_Pa"] = float(np.nanmax(h["p_water_max"]))
    # 1D acoustic estimate of the impact pressure: Z_s Z_w v / (Z_s + Z_w) (shock speeds ignored)
    zs, zw = 7830 * 4570.0, 1000 * 1480.0
    out["acoustic_interface_pressure_Pa"] = zs * zw * 200.0 / (zs + zw)
    return out


WHIPPLE_V = 6700.0
WHIPPLE_FAILURE = "failure johnson-cook -0.77 1.45 -0.47 0.0 1.6"
WHIPPLE_FAILURE_SCHEMES = ("sph_contact", "dsph")


def whipple_variants(quick: bool) -> list[Variant]:
    labels = {"2D plane strain": {"dim": "2", "dx": "0.0005" if quick else "0.0002"}}
    if not quick:
        labels["3D coarse"] = {"dim": "3", "dx": "0.0008", "W": "0.03"}
    runs = _variants("whipple-shield", labels, {"every": "1"})
    # the same shots with Johnson-Cook ductile failure of both bodies (6061-T6), for the
    # debris cloud with and without failure: SPH and the default only
    failed = {f"{label}, JC failure": {**lv, "failure": WHIPPLE_FAILURE} for label, lv in labels.items()}
    runs += [v for v in _variants("whipple-shield", failed, {"every": "1"})
             if v.scheme in WHIPPLE_FAILURE_SCHEMES]
    return runs


def whipple_metrics(run: Run) -> sm.Metrics:
    """Debris cloud behind the plate: particles with x > t (the plate's rear face);
    length = max x - t, width = the extent in y; the front speed = max vx."""
    out: sm.Metrics = {}
    f = run.final
    if f is None:
        return out
    thick = float(run.variables.get("t", 0.0022))
    behind = f["x"] > thick
    if not behind.any():
        return out
    length = float(np.max(f["x"][behind]) - thick)
    width = float(np.max(f["y"][behind]) - np.min(f["y"][behind]))
    out["cloud_length_m"] = length
    out["cloud_width_m"] = width
    out["cloud_length_over_width"] = length / width
    out["front_velocity_over_impact"] = float(np.max(f["vx"][behind]) / WHIPPLE_V)
    out["n_particles_in_cloud"] = int(np.count_nonzero(behind))
    out["time_s"] = float(np.sum(run.history["dt"][:-1])) if run.history else float("nan")
    return out


DEGENERATE = ("isolated", "row", "farside", "atrest", "images")


def degenerate_metrics(run: Run) -> sm.Metrics:
    f = run.final
    if f is None:
        return {}
    finite = all(np.all(np.isfinite(f[k])) for k in f)
    return {"all_finite": bool(finite), "max_speed": float(np.max(np.hypot(f["vx"], f["vy"])))}


# block resting on an aluminium slab under gravity (10^5 steps, 2D and 3D)

LONG_STEPS = 100000
QUICK_STEPS = 10000
LONG_LOAD_SCHEMES = ("sph_contact", "dsph_contact", "dsph")    # 10^5 steps each: SPH, contact, default


def stack_variants(quick: bool) -> list[Variant]:
    steps = str(QUICK_STEPS if quick else LONG_STEPS)
    labels = {"2D, Cu | Cu, 300 MPa": {"dim": "2"},
              "3D, Cu | Cu, 300 MPa": {"dim": "3", "ncol": "10", "nrow": "4"}}
    return [v for v in _variants("interface-lattice", labels, {"nsteps": steps, "every": "100" if quick else "500"})
            if v.scheme in LONG_LOAD_SCHEMES]


def stack_metrics(run: Run) -> sm.Metrics:
    """The largest speed (exact: 0; the perturbation is 1.5e-14 m/s) and its growth rate
    per dx/c_L (interface_lattice.growth_rate)."""
    from .interface_lattice import growth_rate
    h = run.history
    found = re.search(r"^STACK dx/cl ([-+0-9.eE]+)", run.text, re.M)
    if not h or "vmax" not in h or not found:
        return {}
    return {"vmax_peak": float(np.nanmax(h["vmax"])), "vmax_end": float(h["vmax"][-1]),
            "growth_per_dx_over_cl": growth_rate(h["time"], h["vmax"], float(found.group(1)))}


def block_variants(quick: bool) -> list[Variant]:
    common = {"nsteps": str(QUICK_STEPS if quick else LONG_STEPS), "ramp": str(2000 if quick else 20000),
              "every": "100" if quick else "500"}
    labels = {"2D": {"dim": "2"}, "3D": {"dim": "3", "nslab": "12", "nblock": "4"}}
    return [v for v in _variants("resting-block", labels, common) if v.scheme in LONG_LOAD_SCHEMES]


def block_metrics(run: Run) -> sm.Metrics:
    """The kinetic energy after gravity is ramped in: its largest value over the last
    fifth of the run over that over the first fifth after the ramp (< 1: it decays)."""
    h = run.history
    if not h or "K" not in h:
        return {}
    ramp = float(run.variables.get("ramp", 20000))
    after = h["step"] >= ramp
    k = h["K"][after]
    if len(k) < 10:
        return {}
    fifth = max(1, len(k) // 5)
    return {"kinetic_ratio_late_to_early": float(np.max(k[-fifth:]) / np.max(k[:fifth])),
            "kinetic_end_J": float(k[-1]), "vmax_end": float(h["vmax"][-1])}


CASES: dict[str, StabilityCase] = {c.name: c for c in (
    StabilityCase("oscillating-plate", "Oscillating plate (Gray et al. 2001)", ("ytip",),
         lambda quick: _astress_variants("oscillating-plate", 0.004 if quick else 0.002, "0.4"), plate_metrics,
         (3.0, 18.0)),
    StabilityCase("stiff-contrast", "Steel onto water: impedance and density contrast, h/dx, disorder",
         ("v_steel", "y_steel", "p_water_max"), stiff_variants, stiff_metrics, (0.4, 2.0)),
    StabilityCase("rubber-rings", "Colliding rubber rings (Gray et al. 2001)", ("v_ring1", "v_ring2"),
         lambda quick: _astress_variants("rubber-rings", 0.002 if quick else 0.001, "0.012"),
         rings_metrics, (2.5, 11.0)),
    StabilityCase("whipple-shield", "Whipple shield, Al onto Al at 6.7 km/s", ("x_front", "v_projectile"),
         whipple_variants, whipple_metrics, (2.0, 4.0), timeout=1800.0),
    StabilityCase("degenerate", "Degenerate configurations", (),
         lambda quick: _variants("degenerate", {c: {"config": c} for c in DEGENERATE}, {"nsteps": "200", "every": "1"}),
         degenerate_metrics, (0.2, 0.2), timeout=120.0),
    StabilityCase("interface-lattice", "A compressed two-type stack at rest (10^5 steps)", ("time", "vmax"),
         stack_variants, stack_metrics, (5.0, 45.0), results="stability.json", energy_conserved=False),
    StabilityCase("resting-block", "Steel block resting on an aluminium slab under gravity (10^5 steps)",
         ("time", "vmax", "K_block"), block_variants, block_metrics, (5.0, 50.0), energy_conserved=False),
)}


Row = tuple[StabilityCase, Run, sm.Metrics, sm.Metrics]
