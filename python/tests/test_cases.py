"""The paper's Section 4 cases: each case's headline claim, checked on its own run
(the cases are small: 400 particles, a few seconds each)."""

from __future__ import annotations

import os
import shutil

import pytest

from conftest import EXAMPLES
from lammps_dsph.verify.cases import run_case
from lammps_dsph.verify.common import silent


def _run(tmp_path, name):
    root = tmp_path / "root"
    for folder in ("common", name):
        shutil.copytree(os.path.join(EXAMPLES, folder), root / "examples" / folder,
                        ignore=shutil.ignore_patterns("out", "reference", "*.png", "results.json"))
    return run_case(name, str(root), silent())["metrics"]


@pytest.mark.slow
def test_case1_energy_and_interface_density(tmp_path):
    m = _run(tmp_path, "steel-aluminium-140")
    # the paper's DSPH density with the SPH strain rate, the paper interface and the
    # sigma/rho^2 momentum is unstable here once the stresses the forces see are
    # returned onto the yield surface (it blew up at step 566 of 1400; before, a
    # viscous over-stress of order dt damped it): it may stop, but with the guard
    # rail's ERROR, never with NaN or a crash
    paper = m["DSPH density (paper)"]
    if not paper["completed"]:
        assert "the run is unstable" in paper["error"], paper["error"]
    for label, v in m.items():
        if label == "DSPH density (paper)" and not v["completed"]:
            continue
        assert v["completed"], (label, v.get("error"))
        assert abs(v["energy_change_rel"]) < 1e-3       # KE + internal energy conserved
    # DSPH keeps the steel's interface column at its own density better than SPH
    assert m["DSPH (package defaults)"]["steel_first_column_max_abs_rho_rel"] < \
        m["SPH"]["steel_first_column_max_abs_rho_rel"]


@pytest.mark.slow
def test_case2_peak_stress_near_hugoniot(tmp_path):
    m = _run(tmp_path, "steel-aluminium-300")
    d = m["DSPH (package defaults)"]
    # the peak stress at point A against the 1D Hugoniot-matched interface pressure
    # (independent solution) within 15 % (measured: +12.6 % with the defaults; SPH
    # +40 %, the paper's DSPH density +183 %: the overshoot of the first contact of
    # the coarse 5 mm lattice)
    assert abs(d["peak_compressive_stress_Pa"] / d["hugoniot_interface_pressure_Pa"] - 1) < 0.15
    assert d["stress_strain_rms_deviation"] < 0.15


@pytest.mark.slow
def test_case3_dsph_density_contact_leaves_striker_at_rest(tmp_path):
    m = _run(tmp_path, "steel-steel-20")
    # exact 1D answer: the striker is at rest after the contact (20 m/s impact); the
    # coarse 2D blocks (20 x 10 atoms, free lateral faces, no viscosity) hold it only
    # approximately (measured 2026-12-24: the defaults +1.22 m/s, DSPH density with SPH
    # strain and the contact interface +1.73 m/s)
    assert abs(m["DSPH (package defaults)"]["striker_residual_velocity"]) < 0.075 * 20.0
    assert abs(m["DSPH density, SPH strain, contact"]["striker_residual_velocity"]) < 0.1 * 20.0
    # SPH sticks and rattles
    assert m["SPH"]["striker_residual_velocity"] > 0.3 * 20.0


@pytest.mark.slow
def test_case4_cspm_summation_fails_dsph_summation_runs(tmp_path):
    m = _run(tmp_path, "cspm-dsph-summation")
    assert not m["CSPM summation (paper)"]["completed"]
    assert "moved" in m["CSPM summation (paper)"]["error"]       # stopped by the guard rail
    assert m["DSPH summation (paper)"]["completed"]


@pytest.mark.slow
def test_case5_dsph_energy_changes_little_in_positions(tmp_path):
    m = _run(tmp_path, "dsph-energy")
    # the paper: energies differ, deformation the same
    assert m["final_position_max_difference_over_dx"] < 0.1


@pytest.mark.slow
def test_case6_no_relative_velocity_sph_equals_dsph(tmp_path):
    m = _run(tmp_path, "same-material")
    t = m["moving_together"]
    assert t["completed"]
    assert t["final_position_max_difference_m"] < 1e-12
    assert t["max_abs_stress_sph_Pa"] < 1.0 and t["max_abs_stress_dsph_Pa"] < 1.0


@pytest.mark.slow
def test_case7_bonded_beam_needs_continuous_pair(tmp_path):
    m = _run(tmp_path, "composite-beam")
    assert m["DSPH strain, declared continuous"]["max_interface_opening_over_dx"] < 1e-2
    assert m["DSPH strain, discontinuous (paper)"]["max_interface_opening_over_dx"] > 0.1
