"""Stability cases (examples/oscillating-plate, rubber-rings, stiff-contrast,
whipple-shield): fast coarse variants asserting what was measured to be robust.
Each test runs the example deck through lammps_dsph.verify.stability (one lmp at a time)."""

from __future__ import annotations

import pathlib

import numpy as np
import pytest

from lammps_dsph.runs import Run
from lammps_dsph.verify import stability_cases as st
from lammps_dsph.verify import stability_measures as sm
from lammps_dsph.verify.common import Variant


def _run(tmp_path: pathlib.Path, case: str, scheme: str, **variables: str) -> Run:
    variant = Variant("test", scheme, variables=dict(sorted(variables.items())))
    return st.run_variant(st.CASES[case], variant, tmp_path / st.run_name(variant), timeout=300)


def test_plate_period_theory_is_the_papers_value():
    # Gray, Monaghan & Swift (2001): 0.254 s for L 0.2 m, H 0.02 m, E 2 MPa, nu 0.3975
    assert sm.plate_period_theory() == pytest.approx(0.254, abs=5e-4)


def test_zero_crossing_period_of_a_sine():
    t = np.linspace(0.0, 0.4, 4001)
    assert sm.oscillation_period(t, 0.01 * np.sin(2 * np.pi * t / 0.254)) == pytest.approx(0.254, rel=1e-3)


@pytest.mark.slow
def test_oscillating_plate_period_coarse_sph(tmp_path):
    # 5 particles across the thickness (dx = 4 mm), SPH, no artificial stress: the
    # measured period is 0.284 s, 12 % above the plate-theory 0.254 s.  The SPH plates
    # are too soft, never too stiff (at dx = 2 mm: 0.371 s without, 0.304 s with
    # artificial stress; examples/oscillating-plate/README.md), so the window is
    # [-5 %, +30 %] of the theory.  Energy is conserved to 1e-4.
    run = _run(tmp_path, "oscillating-plate", "sph_contact", dx="0.004", tend="0.3", every="1")
    assert run.completed, run.error
    m = st.plate_metrics(run)
    assert -0.05 < m["period_rel_error"] < 0.30, m
    assert abs(sm.table_row(run)["energy_drift"]) < 1e-4
    assert m["min_nn_spacing_ratio"] > 0.5 and m["max_nn_spacing_ratio"] < 1.5


@pytest.mark.slow
def test_rubber_rings_artificial_stress_removes_clumping(tmp_path):
    # SPH, dx = 2 mm, to t = 3 ms: without artificial stress particles of a ring pair
    # up (tensile instability; measured nearest-neighbour distance 0.06 dx at 2 ms),
    # with artificial_stress 0.3 4 dx they stay apart (0.77 dx at 2 ms)
    plain = _run(tmp_path, "rubber-rings", "sph_contact", dx="0.002", tend="0.003", astress="", every="1")
    art = _run(tmp_path, "rubber-rings", "sph_contact", dx="0.002", tend="0.003",
               astress="artificial_stress 0.3 4 0.002", every="1")
    assert plain.completed and art.completed, (plain.error, art.error)
    lo_plain, _ = sm.spacing_ratios(plain.final, 0.002)
    lo_art, hi_art = sm.spacing_ratios(art.final, 0.002)
    assert lo_plain < 0.3, lo_plain
    assert lo_art > 0.45, lo_art
    assert hi_art < 1.5


@pytest.mark.parametrize("hfac,jitter", [("1.2", "0.0"), ("1.2", "0.2")])
def test_steel_onto_water_dsph_pressure_near_acoustic(tmp_path, hfac, jitter):
    # the DSPH defaults (Riemann interface) at dx = 2 mm: the peak water pressure is
    # within -20 %/+200 % of the 1D acoustic estimate Z_s Z_w v/(Z_s + Z_w) = 284 MPa
    # (measured 382 MPa regular, 748 MPa disordered: the peak is that of the first
    # contact of single particles; SPH gives 2900 / 8550 MPa); energy conserved to 1e-5
    run = _run(tmp_path, "stiff-contrast", "dsph", dx="0.002", nsx="5", nsy="5", nwx="30", nwy="15",
               hfac=hfac, jitter=jitter, every="1")
    assert run.completed, run.error
    m = st.stiff_metrics(run)
    ratio = m["max_water_pressure_Pa"] / m["acoustic_interface_pressure_Pa"]
    assert 0.8 < ratio < 3.0, ratio
    row = sm.table_row(run)
    assert abs(row["energy_drift"]) < 5e-5 and row["min_rho_rel"] > 0.9    # measured 6e-6 / 2.3e-5


def test_whipple_sph_2d_coarse_debris_cloud(tmp_path):
    # SPH at dx = 0.5 mm, 8 µs after contact: a debris cloud forms behind the plate
    # whose front moves at about the impact speed (measured 1.01 v0)
    run = _run(tmp_path, "whipple-shield", "sph_contact", dx="0.0005", every="1")
    assert run.completed, run.error
    m = st.whipple_metrics(run)
    assert 0.9 < m["front_velocity_over_impact"] < 1.1, m
    assert m["cloud_length_m"] > 0.03 and m["cloud_width_m"] > 0.02
    assert abs(sm.table_row(run)["energy_drift"]) < 1e-3


@pytest.mark.slow
def test_unstable_run_stops_with_a_guard_rail(tmp_path):
    # the paper's interface (tension across the type pair, no contact velocity) on a
    # compressed two-type stack at rest goes unstable from round-off (measured: an atom
    # moved more than h at step 1789, examples/interface-lattice); a guard rail must stop
    # it with an ERROR, not a NaN state, a crash or a hung run.  (The contact interface
    # on the coarse rubber rings, used here before, is stable since 2026-12-24.)  If this
    # variant becomes stable, move the test to another unstable deck.
    run = _run(tmp_path, "interface-lattice", "dsph_paper_interface", nsteps="4000", every="50")
    assert not run.completed
    assert "ERROR" in run.error and ("rhomin" in run.error or "dtmin" in run.error
                                     or "moved" in run.error or "energy/growth" in run.error
                                     or "non-finite" in run.error), run.error
    assert "Segmentation" not in run.error


@pytest.mark.slow
def test_amin_keeps_the_dsph_whipple_run_stable(tmp_path):
    # the completeness floor `amin 0.4` (pair_style sph/solid): particles whose
    # correction matrix has tr(A)/D < 0.4 (fragments, particles leaving a surface) keep
    # the uncorrected estimate.  With the defaults (corrected forces) the coarse
    # Whipple run completes with it as without it; with the contact interface (the
    # earlier default) it no longer saves the run under the leapfrog integrator (rho < 0
    # at step 403)
    run = _run(tmp_path, "whipple-shield", "dsph", dx="0.0005", every="1", dtmin="1e-11",
               pairx="amin 0.4")
    assert run.completed, run.error
    assert abs(sm.table_row(run)["energy_drift"]) < 1e-3


# (the Whipple shield with density_correction trace completed while the forces saw
# stresses outside the yield surface; with the return in every stress update it
# stops at step 282, rho < 0, and is no longer claimed here)
@pytest.mark.slow
@pytest.mark.parametrize("case,variables", [
    ("rubber-rings", {"dx": "0.002", "every": "1", "tend": "0.006"}),
])
def test_trace_density_correction_keeps_dsph_stable(tmp_path, case, variables):
    # the DSPH continuity density with div v = D tr(G)/tr(A) (pair_style sph/solid
    # density_correction trace): the two runs where the default matrix form stops
    # (Whipple: step 263, energy error 15 at step 200; rings: rho < 0 at step 1029)
    # complete; measured energy errors 1.9e-4 (Whipple) and 8.4e-4 (rings at step 1000)
    run = _run(tmp_path, case, "dsph_trace", **variables)
    assert run.completed, run.error
    assert abs(sm.table_row(run)["energy_drift"]) < 3e-3


@pytest.mark.slow
@pytest.mark.parametrize("case,variables", [
    ("oscillating-plate", {"dx": "0.004", "every": "1", "astress": ""}),
    ("rubber-rings", {"dx": "0.002", "every": "1", "tend": "0.012", "astress": ""}),
    ("whipple-shield", {"dx": "0.0005", "every": "1", "dtmin": "1e-11"}),
])
def test_corrected_momentum_keeps_dsph_stable(tmp_path, case, variables):
    # the default (Riemann interface, corrected stress forces: the forces do exactly
    # the work sigma : L that the stress and density updates see) on the coarse
    # tensile runs where the earlier default stopped (plate without artificial stress,
    # rings: rho < 0, Whipple: dt below dtmin; the contact interface, which stopped on
    # the rings until it admitted the pairs in compression, 2026-12-24, completes them).  Measured: energy errors
    # 7.6e-6 (plate, 0.4 s), 6.9e-4 (rings, 12 ms), 1.2e-4 (Whipple, 8 us after contact).
    run = _run(tmp_path, case, "dsph", **variables)
    assert run.completed, run.error
    row = sm.table_row(run)
    assert abs(row["energy_drift"]) < 5e-3, row
    assert row["min_rho_rel"] > 0.5, row
    if case == "oscillating-plate":
        # the period of the first mode against plate theory (0.2541 s), within the
        # coarse resolution's error (5 particles across; SPH with artificial stress +26 %)
        period = st.plate_metrics(run)["period_s"]
        assert abs(period / sm.plate_period_theory() - 1.0) < 0.35, period
    if case == "rubber-rings":
        # the rings bounce: the left ring moves back (its approach velocity is +6.95 m/s)
        assert st.rings_metrics(run)["ring1_velocity_end"] < 0.0


@pytest.mark.slow
def test_default_with_hourglass_and_artificial_stress_keeps_the_1mm_rings_whole_and_bouncing(tmp_path):
    # the 1 mm rubber rings with the default scheme, `hourglass 0.5` and
    # `artificial_stress 1.0 4 dx` (stability.STRONG_ASTRESS; with Gray et al.'s 0.3 the
    # walls crack, README): measured to t = 12 ms an energy error of 3.0e-3, both rings
    # closed around their centre in every frame, and ring 1 leaving at -4.89 m/s
    # (it approached at +6.95; SPH with artificial stress 0.3: -5.03)
    run = _run(tmp_path, "rubber-rings", "dsph", dx="0.001", tend="0.012",
               astress=f"artificial_stress {st.STRONG_ASTRESS:g} 4 0.001", pairx=st.HOURGLASS, every="20")
    assert run.completed, run.error
    assert abs(sm.table_row(run)["energy_drift"]) < 1e-2
    metrics = st.rings_metrics(run)
    assert metrics["closed_rings_min"] == 2, metrics
    assert metrics["ring1_velocity_end"] < -4.0, metrics


def test_closed_ring_test_tells_a_ring_from_a_cracked_one():
    # an annulus of particles on a square lattice of spacing 1 (radii 10 and 15), and
    # the same with a radial slot cut through its wall (3 rows of particles)
    g = np.arange(-16.0, 16.5, 1.0)
    x, y = [a.ravel() for a in np.meshgrid(g, g)]
    r = np.hypot(x, y)
    ring = (r >= 10.0) & (r <= 15.0)
    assert sm.encloses_its_centre(x[ring], y[ring], 1.2)
    slot = ring & ~((np.abs(y) < 1.5) & (x > 0))
    assert not sm.encloses_its_centre(x[slot], y[slot], 1.2)
    # a disordered (jittered by 0.2) or stretched (by 1.15 in y) ring stays closed
    rng = np.random.default_rng(7)
    assert sm.encloses_its_centre(x[ring] + rng.uniform(-0.2, 0.2, ring.sum()),
                                  y[ring] + rng.uniform(-0.2, 0.2, ring.sum()), 1.2)
    assert sm.encloses_its_centre(x[ring], 1.15 * y[ring], 1.2)
