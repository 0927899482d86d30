"""The report regenerates (the quick profile with the Taylor bar's time-step series, once
for this module) and its smallest runs give the errors the solver tests established:
function tests, bars, separating blocks, the Liu & Liu and Sod shock tubes, the MACHDYN
smd/ulsph peer.  A failing section is a visible FAILED section."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from conftest import ROOT
from lammps_dsph.verify import problems, report
from lammps_dsph.verify.common import Progress
from lammps_dsph.verify.problems import PEER
from lammps_dsph.verify.riemann import State, star_state
from lammps_dsph.verify.taylor_runs import CASES, load_run, run_folder
from lammps_dsph.verify.workprecision import Row, slope

# The tests read one quick report, made once (xdist group "report": one worker), in a
# smaller profile than `report --quick`: the two coarsest resolutions of the bars, the
# separating blocks and the function tests (the tests read the smallest), every
# resolution of the two shock tubes (the tests check each) with the schemes the tests read
# (not CSPM and the contact interface, which no test of the tubes asserts), of the stability
# table the degenerate configurations only (the stability cases are asserted by
# test_stability.py and test_interface_lattice.py on their own runs; here the section must
# render), and the Taylor bar at n = 6 with its time-step series.
SMALL = report.Profile(bars=(12, 25), bars_peer=(12, 25), separating=(8, 16), ft_1d=(1, 2), ft_nd=(1, 2),
                       shock=report.QUICK.shock, sod=report.QUICK.sod)
STABILITY_CASES = ("degenerate",)
SHOCK_SCHEMES = tuple(s for s in problems.SHOCK_SCHEMES if s not in ("cspm", "dsph_contact"))
TAYLOR_RESOLUTIONS = (6,)


def reads_the_report(test):
    """A slow test that reads the one quick report."""
    return pytest.mark.slow(pytest.mark.xdist_group("report")(test))


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    from lammps_dsph.verify import stability, taylor

    quick_plan = [(case, scheme, TAYLOR_RESOLUTIONS) for case, scheme, _ in taylor.plan(True)]

    folder = tmp_path_factory.mktemp("report")
    lines: list[str] = []
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(report, "QUICK", SMALL)
        mp.setattr(problems, "SHOCK_SCHEMES", SHOCK_SCHEMES)
        mp.setattr(stability, "CASES", {name: stability.CASES[name] for name in STABILITY_CASES})
        mp.setattr(taylor, "plan", lambda quick: quick_plan)
        path = report.main(ROOT, quick=True, dt_series=True, folder=str(folder),
                           progress=Progress("report", lines.append))
    data = json.loads((folder / "results.json").read_text())
    return Path(path).read_text(), [Row(**r) for r in data["rows"]], folder, lines


def _by(rows, problem, n):
    return {r.scheme: r for r in rows if r.problem == problem and r.n == n}


def test_exact_striker_history():
    t = np.array([0.0, 0.25, 0.5, 1.0, 1.4])
    assert np.allclose(problems.exact_striker_mean_velocity(t, 20.0), [20.0, 15.0, 10.0, 0.0, 0.0])


def test_slope_of_a_power_law():
    n = np.array([10, 20, 40, 80])
    assert slope(n, 3.0 / n ** 2) == pytest.approx(2.0, rel=1e-12)
    assert np.isnan(slope(n, np.zeros(4)))


@reads_the_report
def test_quick_report_regenerates(quick):
    text, rows, folder, lines = quick
    # the known failures: SPH with the continuity density (rho < 0 at the density jump of
    # both tubes), and on Sod at 720 particles the schemes whose forces are not the
    # adjoint of their corrected density rate (an atom leaves the box); the default
    # (Riemann interface, corrected forces) completes every run
    failed = {(r.problem, r.scheme) for r in rows if not r.completed}
    assert rows and failed <= {("shock-tube", "SPH (paper)"), ("sod", "SPH (paper)"),
                               ("sod", "DSPH (paper interface)")}, failed
    for name in ("bars-steel", "separating-blocks", "shock-tube", "sod", "function-tests-3d"):
        assert f"## {name}" in text and "Pareto-best" in text
    assert "## Stability" in text and "## Taylor bar (3D, experiment)" in text and "FAILED\n" not in text
    assert "### Time-step series" in text and "observed order in the time step" in text
    for png in ("bars-steel-interface_stress.png", "stability-energy.png", "taylor-work-precision.png"):
        assert (folder / png).exists(), png
    # one progress line per run, in one format, with the time left once a step is done
    steps = [x for x in lines if x.startswith("[report ")]
    assert steps[0].startswith("[report 1/") and "time left unknown" in steps[0]
    total = int(steps[0].split("/")[1].split("]")[0])
    assert len(steps) == total and all(f"/{total}]" in x for x in steps)
    assert all("s left)" in x for x in steps[1:])


@reads_the_report
def test_bars_smallest_runs(quick):
    by = _by(quick[1], "bars-steel", 25)
    assert by["SPH"].errors["interface_stress"] < 0.05
    assert by["SPH"].errors["striker_residual"] > 0.3          # SPH sticks (exact 0)
    assert by["DSPH (Riemann interface, defaults)"].errors["striker_residual"] < 0.2
    # MACHDYN smd/ulsph at n = 25: stress within 15 % (measured 9.5 %), the bars stick like SPH
    assert by[PEER].errors["interface_stress"] < 0.15
    assert by[PEER].errors["striker_residual"] > 0.2               # measured 0.38
    assert set(by) == {"SPH", "CSPM", "DSPH (paper interface)", "DSPH (contact interface)",
                       "DSPH (Riemann interface, defaults)", PEER}
    # light onto heavy: our schemes only (the peer's deck has a steel striker), and the
    # zone's L1 error is at least the error of its mean (the columns hold the same number
    # of particles, and the mean of |e| >= |the mean of e|)
    light = _by(quick[1], "bars-aluminium-steel", 25)
    assert set(light) == set(by) - {PEER}
    for row in list(light.values()) + list(by.values()):
        assert row.errors["interface_stress_L1"] >= row.errors["interface_stress"] * (1 - 1e-12), row


@reads_the_report
def test_function_tests_dsph_exact_sph_cspm_not(quick):
    for problem in ("function-tests-1d", "function-tests-2d", "function-tests-3d"):
        by = _by(quick[1], problem, 1)
        for error in ("value", "gradient"):
            assert by["DSPH"].errors[error] < 1e-13, (problem, error)      # round-off
            assert by["SPH"].errors[error] > 0.5, (problem, error)         # O(1): 0.85 .. 12
            assert by["CSPM"].errors[error] > 0.5, (problem, error)


@reads_the_report
def test_separating_blocks_dsph_no_spurious_stress(quick):
    by = _by(quick[1], "separating-blocks", 8)
    for scheme in ("DSPH (paper interface)", "DSPH (Riemann interface, defaults)"):
        assert by[scheme].errors["spurious_von_mises"] < 1e-9
        assert by[scheme].errors["spurious_pressure"] < 1e-9
        assert by[scheme].errors["target_velocity"] < 1e-9
    # SPH, CSPM and smd/ulsph: von Mises stress of the order of the impact stress (measured 1.6 - 2.3)
    for scheme in ("SPH", "CSPM", PEER):
        assert by[scheme].errors["spurious_von_mises"] > 0.5, scheme
        assert by[scheme].errors["target_velocity"] > 0.2, scheme     # the target is dragged along
    assert by["SPH"].history["error"] and max(by["SPH"].history["error"]) > 0.5


def _assert_gas_default_against_summation(rows, problem: str, resolutions) -> None:
    for n in resolutions:
        by = _by(rows, problem, n)
        default, summ = by["DSPH (Riemann interface, defaults)"], by["SPH summation (paper)"]
        assert default.errors["L1_rho_contact"] < summ.errors["L1_rho_contact"], (problem, n)
        assert default.errors["L1_rho"] < 1.1 * summ.errors["L1_rho"], (problem, n)


@reads_the_report
def test_shock_tube_against_exact_riemann_solution(quick):
    rows = quick[1]
    by = _by(rows, "shock-tube", 400)
    # Liu & Liu set-up, 400 particles, t = 0.2: L1 errors of a few per cent of the jump
    for scheme in ("SPH summation (paper)", "DSPH (paper interface)", "DSPH (Riemann interface, defaults)"):
        assert by[scheme].completed, by[scheme].note
        assert by[scheme].errors["L1_rho"] < 0.02 and by[scheme].errors["L1_p"] < 0.02
    assert not by["SPH (paper)"].completed          # continuity density: rho < 0 at the 4:1 jump
    assert "rho" in by["SPH (paper)"].note
    # the default for a gas (interface summation, standard momentum form), issue targets:
    # closer to the exact density within 0.05 of the contact than SPH summation, and over
    # the whole tube within 1.1x of it, at every resolution (measured with the ends held
    # over 4h: contact 8.4e-3 against 1.41e-2 at 400 particles; whole tube 0.95x / 0.97x /
    # 0.96x / 0.95x at 400 / 800 / 1200 / 1600)
    _assert_gas_default_against_summation(rows, "shock-tube", (400, 800, 1200, 1600))
    # error history against simulated time (10 frames of the finest run, each against the
    # exact solution at its own time): below 0.02 for both schemes at 1600 particles
    finest = _by(rows, "shock-tube", 1600)
    for scheme in ("SPH summation (paper)", "DSPH (paper interface)"):
        hist = finest[scheme].history
        assert len(hist["t"]) == 10 and hist["t"][-1] == pytest.approx(0.2)
        assert np.all(np.diff(hist["t"]) > 0)
        assert max(hist["error"]) < 0.02, (scheme, hist["error"])
        assert hist["error"][-1] == pytest.approx(finest[scheme].errors["L1_rho"], rel=1e-9)
    # the smeared shock and contact widen: the SPH summation error grows from t = 0.02 to 0.2
    # (measured at 1600 particles: 0.00180 to 0.00201)
    hist = finest["SPH summation (paper)"].history
    assert hist["error"][-1] > 1.05 * hist["error"][0]


@reads_the_report
def test_sod_shock_tube_against_exact_riemann_solution(quick):
    p, u = star_state(State(1.0, 0.0, 1.0), State(0.125, 0.0, 0.1), 1.4)
    assert p == pytest.approx(0.30313, abs=1e-5) and u == pytest.approx(0.92745, abs=1e-5)
    by = _by(quick[1], "sod", 720)
    # 720 particles, t = 0.2; measured L1 rho 0.0075 (SPH summation), 0.0074 (the defaults)
    default = "DSPH (Riemann interface, defaults)"
    for scheme in ("SPH summation (paper)", default):
        assert by[scheme].completed, by[scheme].note
        assert by[scheme].errors["L1_rho"] < 0.012, (scheme, by[scheme].errors)
        assert by[scheme].errors["L1_p"] < 0.02, (scheme, by[scheme].errors)
    # the targets at every resolution (measured: contact 1.00e-2 against 2.19e-2
    # at 720; whole tube 0.99x / 0.98x / 1.02x / 1.00x at 720 / 1440 / 2160 / 2880)
    _assert_gas_default_against_summation(quick[1], "sod", (720, 1440, 2160, 2880))
    assert not by["SPH (paper)"].completed          # rho < 0 at the 8:1 density jump


@reads_the_report
def test_coarse_copper_190_dsph(quick):
    # the report's Taylor run of copper at 190 m/s, DSPH, n = 6 (640 particles); the bands were measured
    # (examples/taylor-bar/README.md): L_f = 19.34 mm (experiment 16.21; 18.64 at n = 12), D_f = 14.10 mm
    # (experiment 13.56, D0 = 7.62), at rest at 51 us (K < 1 % K0) + 10 us, energy balance 1.6e-3 (8.5e-4 at
    # n = 12).  The balance measures the wall: with a 16x stiffer penalty wall (-var kw 4) this run gives
    # 3.0e-2, about the error of the former fix wall/reflect, and this test fails.
    case = CASES["cu-190"]
    run = load_run(quick[2] / "taylor-runs" / run_folder("cu-190", "dsph", 6) / "run.json")
    assert run is not None and run.completed, run
    assert run.particles == 640
    # shorter than L0, and within a band around the experiment that holds at n = 6..12
    assert run.length < 25.4 * 0.85
    assert 0.95 * case.L_exp < run.length < 1.30 * case.L_exp
    # the impact face mushrooms: well beyond D0, near the measured 13.56 mm
    assert run.diameter > 1.5 * 7.62
    assert abs(run.diameter - case.D_exp) / case.D_exp < 0.12
    # at rest within the Taylor deceleration time (stopped at K < 1 % K0, + 10 us)
    assert 35.0 < run.t_final_us < 90.0
    # kinetic + internal (plastic work, viscous heat) + wall energy = initial kinetic energy
    assert abs(run.energy_balance) < 4e-3
    # the final shape against the measured profile r(z): the runner finds the run's dump
    # (the report's column was empty while it looked in the wrong folder)
    assert 0.0 < run.profile_error < 0.5, run.profile_error
    # the time-step series' run at the deck's cfl 0.3 is this run, not a second one
    assert not (quick[2] / "taylor-runs" / run_folder("cu-190", "dsph", 6, 0.3)).exists()
    assert "| cu-190 DSPH (Riemann interface, defaults), n = 6 | 0.3 |" in quick[0]


def test_a_failing_section_is_a_visible_failed_section(tmp_path):
    def broken(progress: Progress) -> str:
        raise RuntimeError("no copper today")

    good = report.Section("Stability", [1.0], lambda progress: "## Stability\n\nAll rings bounce.\n")
    bad = report.Section("Taylor bar", [1.0], broken)
    notes: list[str] = []
    made = [report.run_section(s, Progress("t", notes.append)) for s in (good, bad)]
    assert made[1][1].startswith("## Taylor bar: FAILED")
    assert "RuntimeError: no copper today" in made[1][1]
    assert any("FAILED" in n for n in notes)
    row = Row("bars-steel", "SPH", 25, 200, 10, 0.1, {"interface_stress": 0.02, "striker_residual": 0.5})
    text = open(report.write([row], str(tmp_path), True, 0.0, made)).read()
    assert "All rings bounce." in text and "[Stability](#stability)" in text
    assert "[Taylor bar: FAILED](#taylor-bar-failed)" in text
    assert text.index("## bars-steel") < text.index("## Stability") < text.index("## Taylor bar: FAILED")


def test_failure_section_renders_the_three_examples():
    """The report's failure section is made from the examples' results.json: each of
    the three examples has its table (a missing file would be said, not skipped)."""
    from lammps_dsph.verify.failure_report import failure_section

    md = failure_section()
    for title in ("### Spall", "### Johnson-Cook ductile failure", "### Brittle fragmentation"):
        assert title in md
    assert "missing" not in md
    assert md.count("| flat |") >= 4 and md.count("| ramp |") >= 4
