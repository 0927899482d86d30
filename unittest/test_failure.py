"""Failure models (spall, Johnson-Cook damage, Grady-Kipp flaws): fast variants of
examples/spall, examples/jc-tension and examples/brittle-rod against answers known
beforehand (the input spall limit, the Johnson-Cook failure strain, Grady's fragment
size), the damage in the named state (output, restart, ranks) and bad input.

Measured with the build of this commit (python -m lammps_dsph spall / jc-tension /
fragments write the full series to the examples' results.json):
  spall, flat flyer (cfl 0.15): first failure at t = 3.172 / 3.101 / 3.060 / 3.035
    d/c_L (exact 3), x = 0.975 / 0.950 / 0.975 / 0.981 d (exact d) at n = 20 / 40 / 80 /
    160 (3.017 / 0.989 d at n = 320 before the bounded same-side rate of 2026-12-16);
    n = 80, cfl 0.075: 3.060 / 0.969 d.
  spall, ramp flyer: pull-back 0.74 / 0.81 / 0.87 of the limit (400 MPa) at n = 40 /
    80 / 160 (cfl 0.15); 0.83 / 0.81 / 0.80 at cfl 0.3 / 0.15 / 0.075 (n = 80).
  jc tension: eps_p at failure 0.2632 / 0.2692 / 0.2741 at ny = 4 / 6 / 10,
    eps_f(1/3) = 0.2820; the same to 4 digits at cfl 0.3 / 0.15 / 0.075.
  brittle rod: mean fragment 3.26 / 1.03 mm at rates 1e3 / 4e3 (4 seeds; flaws drawn
    from the positions), predicted 2.74 / 0.84 mm; size ratio 0.317, predicted
    4^(-6/7) = 0.305.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import assert_lammps_error

from lammps_dsph.verify.fragments import Rod, fractures_per_length, fractures_per_length_closed, run_rod
from lammps_dsph.verify.jc_tension import jc_failure_strain, run_bar
from lammps_dsph.verify.spall import measure_run


# ---------------------------------------------------------------- spall

@pytest.mark.slow
def test_spall_plane_of_the_symmetric_plate_impact(tmp_path):
    """Flyer d onto target 2d: the tension first reaches the limit at the target's
    midplane (x = d) at t = 3 d/c_L; the same at half the time step.  The smeared
    compressive front against the sharp release of the opening interface puts the
    first failure a little towards the impact face (x = 0.975 / 0.950 / 0.975 /
    0.981 d at n = 20 / 40 / 80 / 160), so n = 80."""
    r = measure_run(80, 0.15, workdir=str(tmp_path))
    assert abs(r["t_first_failure"] / 3.0 - 1.0) < 0.03, r
    assert abs(r["x_first_failure"] - 1.0) < 0.03, r
    # the failed band stays near the midplane (within 2h = 0.06 d of it at n = 40, and a few dx)
    assert 0.85 < r["band_min"] and r["band_max"] < 1.15, r
    r2 = measure_run(80, 0.075, workdir=str(tmp_path))
    assert abs(r2["t_first_failure"] - r["t_first_failure"]) < 0.02
    assert abs(r2["x_first_failure"] - r["x_first_failure"]) < 1.5 / 80


# the runs two tests read are made once (conftest.once), by tests of one xdist group
@pytest.mark.slow
@pytest.mark.xdist_group("spall")
def test_spall_pullback_gives_the_limit_back(tmp_path, once):
    """Ramp flyer (a linear tail): sigma_s = rho0 c_L du / 2 against the input limit,
    independent of the time step; the spall plane at d sigma_s/(2 sigma_peak).  The
    pull-back converges from below as the front sharpens (0.74 / 0.81 / 0.87 of
    the limit at n = 40 / 80 / 160), so the tolerance is for n = 160 and the error
    must fall from n = 40."""
    coarse = once(measure_run, 40, 0.15, profile="ramp", workdir=str(tmp_path))
    a = measure_run(160, 0.3, profile="ramp", workdir=str(tmp_path))
    err = abs(a["sigma_pullback"] / a["sigma_expected"] - 1.0)
    assert err < 0.2, a
    assert err < abs(coarse["sigma_pullback"] / coarse["sigma_expected"] - 1.0) - 0.03, (coarse, a)
    assert abs(a["y_first_failure"] / a["y_expected"] - 1.0) < 0.15, a
    b = measure_run(160, 0.15, profile="ramp", workdir=str(tmp_path))
    assert abs(b["sigma_pullback"] / a["sigma_pullback"] - 1.0) < 0.03, (a, b)


@pytest.mark.slow
@pytest.mark.xdist_group("spall")
def test_spall_pressure_criterion_is_the_longitudinal_limit_times_K_over_M(tmp_path, once):
    """In 1D strain (elastic) sigma_xx = (K + 4G/3)/K (-p): a pressure limit
    p_s = sigma_s K/(K + 4G/3) fails where and when the principal limit sigma_s does."""
    K = 68.9e9 / (3 * (1 - 2 * 0.33))
    G = 68.9e9 / (2 * (1 + 0.33))
    p = measure_run(40, 0.15, limit=400e6 * K / (K + 4 * G / 3), criterion="pressure", profile="ramp",
                    workdir=str(tmp_path))
    s = once(measure_run, 40, 0.15, profile="ramp", workdir=str(tmp_path))
    assert p["sigma_expected"] == pytest.approx(400e6, rel=1e-12)
    assert abs(p["t_first_failure"] - s["t_first_failure"]) < 0.01
    assert abs(p["sigma_pullback"] / s["sigma_pullback"] - 1.0) < 0.02


# ---------------------------------------------------------------- Johnson-Cook

@pytest.mark.slow
@pytest.mark.xdist_group("mpi")    # with the 2-rank test below, which reads its coarse run
def test_jc_tension_fails_at_the_jc_failure_strain(once):
    """Uniaxial tension: eps_p at failure against eps_f(1/3) = D1 + D2 exp(D3/3); the
    error (from the extra triaxiality the free surfaces leave at coarse resolution)
    falls with the resolution."""
    coarse = once(run_bar, 4, 0.3)
    fine = run_bar(6, 0.3)
    exact = jc_failure_strain(0.1, 0.3, -1.5, 1.0 / 3.0)
    assert coarse["epsf_exact"] == pytest.approx(exact, rel=1e-9)
    assert abs(fine["epsp_fail"] / exact - 1.0) < 0.06, fine
    assert abs(fine["epsp_fail"] / exact - 1.0) < abs(coarse["epsp_fail"] / exact - 1.0)
    assert abs(fine["triax_fail"] - 1.0 / 3.0) < 0.04
    # with the triaxiality the failed atoms had, the formula gives their strain
    assert abs(fine["epsp_fail"] / fine["epsf_at_measured_triaxiality"] - 1.0) < 0.03
    # no failure before: the bar's strain is the plastic strain plus the elastic one
    assert fine["strain_bar"] > fine["epsp_fail"]


@pytest.mark.slow
@pytest.mark.mpi
def test_jc_tension_time_step_and_ranks(once):
    a = once(run_bar, 4, 0.3)
    b = run_bar(4, 0.15)
    c = run_bar(4, 0.3, nprocs=2)
    assert abs(b["epsp_fail"] / a["epsp_fail"] - 1.0) < 0.01
    assert abs(c["epsp_fail"] / a["epsp_fail"] - 1.0) < 1e-6


# ---------------------------------------------------------------- flaws

def test_fragment_size_prediction_quadrature_matches_the_closed_form():
    rod = Rod()
    for rate in (1e3, 4e3):
        assert fractures_per_length(rod, rate) == pytest.approx(fractures_per_length_closed(rod, rate), rel=2e-3)
    # the size falls as rate^(-m/(m+1))
    r = fractures_per_length_closed(rod, 1e3) / fractures_per_length_closed(rod, 4e3)
    assert r == pytest.approx(4.0 ** (-rod.m / (rod.m + 1.0)), rel=1e-12)


@pytest.mark.slow
def test_brittle_rod_fragments_against_grady(tmp_path):
    """Mean fragment size at two strain rates against the survival-statistics size of
    the model's flaws (measured 1.19 and 1.23 times it), and the rate exponent m/(m+1):
    the size ratio of the 4 seeds is 1.04 times 4^(-6/7), with a standard error of 7 %
    (that of the seeds' mean sizes; two seeds alone scatter by about 10 %)."""
    runs = {rate: [run_rod(rate, seed, workdir=str(tmp_path)) for seed in (1, 2, 3, 4)] for rate in (1e3, 4e3)}
    mean = {rate: np.mean([s for r in rs for s in r["sizes"][1:-1]]) for rate, rs in runs.items()}
    for rate, rs in runs.items():
        ratio = mean[rate] / rs[0]["predicted_size"]
        assert 0.8 < ratio < 1.4, (rate, ratio)
    rod = Rod()
    assert abs((mean[4e3] / mean[1e3]) / 4.0 ** (-rod.m / (rod.m + 1.0)) - 1.0) < 0.1


# ---------------------------------------------------------------- state, output, ranks

FLAW_HEAD = """units si
dimension 2
boundary s p p
atom_style sph
atom_modify map array
lattice sq 1e-4
region box block 0 20 0 6 -0.5 0.5
create_box 1 box
"""
FLAW_CREATE = "create_atoms 1 box\n"
# the same sites, the right half created first: other IDs for the same positions
FLAW_CREATE_REVERSED = """region left block INF 9.5 INF INF INF INF
region right block 9.5 INF INF INF INF INF
create_atoms 1 region right
create_atoms 1 region left
"""
FLAW_TAIL = """mass 1 $(2500*1e-8)
set group all sph/rho 2500
pair_style sph/solid
pair_coeff 1 1 rho0 2500 h 1.2e-4 eos linear 4000 strength elastic 28e9 failure grady-kipp 1e12 6 5
fix integrate all sph/solid
compute d all sph/solid/atom damage
timestep 1e-9
run 0
write_dump all custom flaws.dump id x y f_integrate[34] c_d modify sort id format float %.17g
"""
FLAW_DECK = FLAW_HEAD + FLAW_CREATE + FLAW_TAIL


def _flaw_table(run_deck, create: str, nprocs: int) -> np.ndarray:
    """Rows id, x, y, flaw strain, damage after run 0, sorted by id."""
    proc = run_deck(FLAW_HEAD + create + FLAW_TAIL, nprocs=nprocs, timeout=120)
    assert proc.returncode == 0, proc.stdout[-2000:]
    return np.loadtxt(run_deck.path("flaws.dump"), skiprows=9)


def _by_position(data: np.ndarray) -> np.ndarray:
    """The rows sorted by position (y, then x), without the ID."""
    return data[np.lexsort((data[:, 1], data[:, 2]))][:, 1:]


def test_flaw_thresholds_follow_the_weibull_law(run_deck):
    data = _flaw_table(run_deck, FLAW_CREATE, 1)
    # V = dx^2 = 1e-8, k V = 1e4: the median threshold is (ln 2 / 1e4)^(1/6)
    assert np.median(data[:, 3]) == pytest.approx((math.log(2.0) / 1e4) ** (1.0 / 6.0), rel=0.1)
    assert np.all(data[:, 4] == 0.0)
    # u = exp(-k V eps^6) is uniform: its mean is 1/2
    assert abs(np.mean(np.exp(-1e4 * data[:, 3] ** 6)) - 0.5) < 0.05
    # and the flaws of neighbouring sites are not correlated
    flaw = _by_position(data)[:, 2].reshape(6, 21)
    u = np.exp(-1e4 * flaw ** 6)
    assert abs(np.corrcoef(u[:, :-1].ravel(), u[:, 1:].ravel())[0, 1]) < 0.25


@pytest.mark.mpi
def test_flaw_thresholds_follow_the_position_not_the_ids_or_ranks(run_deck):
    """The same lattice, created on 1 and 2 ranks, in another order and renumbered by
    reset_atoms: the IDs of the sites differ, their flaws do not."""
    plain = _flaw_table(run_deck, FLAW_CREATE, 1)
    others = {
        "2 ranks": _flaw_table(run_deck, FLAW_CREATE, 2),
        "reversed creation": _flaw_table(run_deck, FLAW_CREATE_REVERSED, 1),
        "reversed creation, 2 ranks": _flaw_table(run_deck, FLAW_CREATE_REVERSED, 2),
        "reset_atoms id sort yes, 2 ranks": _flaw_table(
            run_deck, FLAW_CREATE + "mass 1 1\nreset_atoms id sort yes\n", 2),
    }
    assert len(plain) == 126
    for label, data in others.items():
        # the runs number the sites differently (else the test would show nothing) ...
        if label != "reset_atoms id sort yes, 2 ranks":
            assert not np.array_equal(data[:, 1:3], plain[:, 1:3]), label
        # ... and give each site the same flaw, to the bit
        assert np.array_equal(_by_position(data), _by_position(plain)), label


FLAW_MOVE = "displace_atoms all move 0.37e-4 0.21e-4 0 units box\n"
FLAW_WRITE = FLAW_DECK + FLAW_MOVE + "write_restart flaws.restart\n"
FLAW_READ = """read_restart flaws.restart
fix integrate all sph/solid
compute d all sph/solid/atom damage
timestep 1e-9
run 0
write_dump all custom flaws.dump id x y f_integrate[34] c_d modify sort id format float %.17g
"""


@pytest.mark.parametrize("nprocs", [1, 2])
def test_flaw_thresholds_are_restarted(run_deck, nprocs):
    """A restarted atom keeps its flaw, though it has moved since it was drawn: the flaw
    comes from the position at the first set-up only."""
    proc = run_deck(FLAW_WRITE, nprocs=nprocs, timeout=120)
    assert proc.returncode == 0, proc.stdout[-2000:]
    before = np.loadtxt(run_deck.path("flaws.dump"), skiprows=9)
    proc = run_deck(FLAW_READ, name="in.read", nprocs=nprocs, timeout=120)
    assert proc.returncode == 0, proc.stdout[-2000:]
    after = np.loadtxt(run_deck.path("flaws.dump"), skiprows=9)
    assert np.array_equal(after[:, 0], before[:, 0])
    assert np.allclose(after[:, 1] - before[:, 1], 0.37e-4, rtol=0, atol=1e-12)
    assert np.array_equal(after[:, 3], before[:, 3])
    # drawn at the moved positions, they would differ
    moved = _flaw_table(run_deck, FLAW_CREATE + FLAW_MOVE, nprocs)
    assert np.allclose(_by_position(moved)[:, :2], _by_position(after)[:, :2], rtol=0, atol=1e-12)
    assert np.count_nonzero(_by_position(moved)[:, 2] != _by_position(after)[:, 2]) > 100


SPALL_RESTART = """units si
dimension 2
boundary s p p
atom_style sph
atom_modify map array
lattice sq 1e-4 origin 0.5 0.5 0
region box block -20 40 0 4 -0.5 0.5
create_box 2 box
region f block -20 0 INF INF INF INF
region t block 0 40 INF INF INF INF
create_atoms 1 region f
create_atoms 2 region t
mass * $(2700*1e-8)
set group all sph/rho 2700
velocity all set 0 0 0
group flyer type 1
velocity flyer set 100 0 0 units box
pair_style sph/solid viscosity 0.6 0.6 0.1 momentum_correction yes
pair_coeff * * rho0 2700 h 1.2e-4 eos linear 5000 strength elastic 26e9 failure spall principal 400e6
fix integrate all sph/solid
compute d all sph/solid/atom damage stress/xx
compute dsum all reduce sum c_d[1]
thermo_style custom step c_dsum
timestep 2e-9
run 700
print "DAMAGE_SUM $(c_dsum:%.17g)"
write_restart spall.restart
"""

SPALL_READ = """read_restart spall.restart
fix integrate all sph/solid
compute d all sph/solid/atom damage
compute dsum all reduce sum c_d
variable wd atom c_d>=1
compute nfull all reduce sum v_wd
thermo_style custom step c_dsum
run 0
print "DAMAGE_SUM $(c_dsum:%.17g) FULL $(c_nfull)"
"""


def test_damage_is_restarted_and_output_by_name(run_deck):
    proc = run_deck(SPALL_RESTART, name="in.write", timeout=120)
    assert proc.returncode == 0, proc.stdout[-3000:]
    before = float(next(ln for ln in proc.stdout.splitlines() if ln.startswith("DAMAGE_SUM")).split()[1])
    assert before >= 4.0  # a column of the target has failed (4 rows)
    proc = run_deck(SPALL_READ, name="in.read", timeout=120)
    assert proc.returncode == 0, proc.stdout[-3000:]
    words = next(ln for ln in proc.stdout.splitlines() if ln.startswith("DAMAGE_SUM")).split()
    assert float(words[1]) == before
    assert float(words[3]) == before  # spall damage is 0 or 1


def test_unknown_output_names_damage(run_deck):
    deck = FLAW_DECK.replace("compute d all sph/solid/atom damage", "compute d all sph/solid/atom damages")
    proc = run_deck(deck, timeout=60)
    assert_lammps_error(proc, "Compute sph/solid/atom", "unknown output 'damages'", "damage")


# ---------------------------------------------------------------- bad input

BAD_BASE = """units si
dimension 2
boundary p p p
atom_style sph
lattice sq 0.001
region box block 0 4 0 4 -0.5 0.5
create_box 1 box
create_atoms 1 box
mass * 1.0
pair_style sph/solid
"""
EL = "pair_coeff 1 1 rho0 2700 h 0.0012 eos linear 5000 strength elastic 26e9 "
PL = "pair_coeff 1 1 rho0 2700 h 0.0012 eos linear 5000 strength plastic 26e9 300e6 "


@pytest.mark.parametrize("nprocs", [1, 2])
@pytest.mark.parametrize("line,fragments", [
    (EL + "failure spall principal 0\n", ["Pair sph/solid", "pair_coeff 1 1", "failure spall principal limit",
                                          "must be > 0, got 0"]),
    (EL + "failure spall shear 1e9\n", ["Pair sph/solid", "pressure or principal, got 'shear'"]),
    (EL + "failure glass\n", ["Pair sph/solid", "unknown failure 'glass'", "spall, johnson-cook or grady-kipp"]),
    (EL + "failure johnson-cook 0.1 0.3 -1.5 0 0\n", ["Pair sph/solid", "failure johnson-cook",
                                                       "strength plastic or johnson-cook"]),
    (PL + "failure johnson-cook -0.5 0.3 -1.5 0 0\n", ["Pair sph/solid", "D1 + D2 > 0", "got -0.5"]),
    (PL + "failure johnson-cook 0.1 -0.3 -1.5 0 0\n", ["Pair sph/solid", "D2 must be >= 0, got -0.3"]),
    (PL + "failure johnson-cook 0.1 0.3 2 0 0\n", ["Pair sph/solid", "D3 must be <= 0", "got 2"]),
    (PL + "failure johnson-cook 0.1 0.3 -1.5 -1 0\n", ["Pair sph/solid", "D4 (rate) must be >= 0, got -1"]),
    (PL + "failure johnson-cook 0.1 0.3 -1.5 0 0.6\n", ["Pair sph/solid", "D5 > 0 needs", "Tmelt, Troom"]),
    (PL + "failure johnson-cook 0.1 0.3\n", ["Pair sph/solid", "'johnson-cook' needs 5 value(s)"]),
    (EL + "failure grady-kipp 0 6 1\n", ["Pair sph/solid", "k (flaws per unit volume) must be > 0, got 0"]),
    (EL + "failure grady-kipp 1e20 -6 1\n", ["Pair sph/solid", "m (Weibull exponent) must be > 0, got -6"]),
    (EL + "failure grady-kipp 1e20 6 0.5\n", ["Pair sph/solid", "seed must be an integer >= 1, got 0.5"]),
    (EL + "failure grady-kipp 1e20 6 1 cg -3\n", ["Pair sph/solid", "cg (crack growth speed) must be > 0, got -3"]),
    ("pair_coeff 1 1 rho0 2700 h 0.0012 eos linear 5000 failure spall pressure 1e9\n",
     ["Pair sph/solid", "failure needs a strength model", "got strength none"]),
    ("pair_coeff 1 1 rho0 2700 h 0.0012 eos ideal-gas 1.4 strength elastic 1e9 failure grady-kipp 1 6 1\n",
     ["Pair sph/solid", "failure grady-kipp needs an eos with a sound speed", "ideal-gas"]),
])
def test_bad_failure_input(run_deck, line, fragments, nprocs):
    proc = run_deck(BAD_BASE + line, nprocs=nprocs, timeout=60)
    assert_lammps_error(proc, *fragments)
