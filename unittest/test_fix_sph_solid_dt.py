"""fix sph/solid/dt (adaptive time step) and runs continued with it, the
stable-time-step warning, and the degenerate configurations a run must survive
without NaN."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import assert_lammps_error, example, read_dump
from lammps_dsph.verify.materials import STEEL

BARS = example("bars", "in.bars")


def _thermo(stdout: str, first: str):
    lines = stdout.splitlines()
    start = [k for k, x in enumerate(lines) if x.split()[:1] == [first]][-1]
    rows = []
    for x in lines[start + 1:]:
        if x.startswith("Loop"):
            break
        rows.append([float(v) for v in x.split()])
    return np.array(rows)


def test_adaptive_dt_is_cfl_and_time_is_the_sum_of_steps(run_deck):
    deck = f"include {BARS}\n" + """
fix dt all sph/solid/dt cfl 0.3 accel 0.25
thermo_style custom step f_dt time f_dt[1] f_dt[2]
thermo_modify format float %.17g
thermo 1
run 50
"""
    # the contact interface: no corrected stress force, so no signal scale on c
    proc = run_deck(deck, variables={"n": "50", "scheme": "dsph_contact"})
    assert proc.returncode == 0, proc.stdout[-3000:]
    rows = _thermo(proc.stdout, "Step")
    dx = 0.05 / 50
    # step 0: sound speed c_L (linear EOS + elastic), speed 20 m/s in the striker
    assert rows[0, 1] == pytest.approx(0.3 * 1.2 * dx / (STEEL.c_long + 20.0), rel=1e-9, abs=0.0)
    # simulated time is the sum of the steps actually taken
    assert rows[-1, 2] == pytest.approx(np.sum(rows[:-1, 1]), rel=1e-12, abs=0.0)
    assert np.all(rows[:, 1] <= rows[:, 3] + 1e-30)


def test_adaptive_dt_dtmin_stops_the_run(run_deck):
    deck = f"include {BARS}\nfix dt all sph/solid/dt dtmin 1.0\nrun 10\n"
    proc = run_deck(deck, variables={"n": "20"}, timeout=60)
    assert_lammps_error(proc, "Fix sph/solid/dt", "fell below dtmin")


def test_adaptive_dt_bad_keyword(run_deck):
    proc = run_deck(f"include {BARS}\nfix dt all sph/solid/dt cfl 2\n", variables={"n": "20"}, timeout=60)
    assert_lammps_error(proc, "Fix sph/solid/dt", "cfl must be in (0,1]")


def test_too_large_fixed_dt_is_reported(run_deck):
    deck = f"include {BARS}\ntimestep 1e-6\nrun 0\n"
    proc = run_deck(deck, variables={"n": "20"}, timeout=60)
    assert proc.returncode == 0
    assert "WARNING: Fix sph/solid: the time step 1e-06 exceeds the stable estimate" in proc.stdout


def test_restart_keeps_simulated_time(run_deck):
    first = f"include {BARS}\nfix dt all sph/solid/dt\nrun 30\nprint \"T1 $(time:%.17g)\"\nwrite_restart a.restart\n"
    p1 = run_deck(first, name="in.a", variables={"n": "20"})
    assert p1.returncode == 0, p1.stdout[-2000:]
    t1 = float([x for x in p1.stdout.splitlines() if x.startswith("T1")][-1].split()[1])
    second = "units si\natom_style sph\nread_restart a.restart\nfix integrate all sph/solid\n" \
             "fix dt all sph/solid/dt\nrun 0\nprint \"T2 $(time:%.17g)\"\n"
    p2 = run_deck(second, name="in.b")
    assert p2.returncode == 0, p2.stdout[-2000:]
    t2 = float([x for x in p2.stdout.splitlines() if x.startswith("T2")][-1].split()[1])
    assert t2 == pytest.approx(t1, rel=1e-15, abs=0.0)


DEGENERATE = """units si
dimension 2
boundary {boundary}
atom_style sph
atom_modify map array
region box block 0 0.01 0 0.01 -0.0005 0.0005 units box
create_box 2 box
mass * 1e-3
{atoms}
set group all sph/rho 1000
pair_style sph/solid viscosity 0.6 0.6 0.1 energy yes
pair_coeff 1 1 rho0 1000 h 0.0012 eos linear 100 strength elastic 1e6
pair_coeff 2 2 rho0 1000 h 0.0012 eos linear 100 strength elastic 1e6
fix integrate all sph/solid
compute solid all sph/solid/atom
timestep 1e-7
variable fb equal f_integrate[1][57]
run 20
write_dump all custom out.dump id type x y vx vy c_solid[1] c_solid[2] c_solid[17] modify sort id format float %.17g
"""


@pytest.mark.parametrize("name,boundary,atoms", [
    ("isolated", "f f p", "create_atoms 1 single 0.005 0.005 0 units box\n"
                          "velocity all set 3 1 0 units box"),
    ("row", "f f p", "\n".join(f"create_atoms 1 single {0.001 * k + 0.0005} 0.005 0 units box" for k in range(8))
     + "\nvelocity all set 1 0 0 units box\nvariable vx atom 2*x\nvelocity all set v_vx 0 0 units box"),
    ("far-side-only", "f f p", "create_atoms 1 single 0.005 0.005 0 units box\n" + "\n".join(
        f"create_atoms 2 single {0.005 + 0.001 * np.cos(a)} {0.005 + 0.001 * np.sin(a)} 0 units box"
        for a in np.linspace(0, 2 * np.pi, 6, endpoint=False)) + "\nvelocity all set 0 0 0 units box\n"
        "group one type 1\nvelocity one set 2 0 0 units box"),
    ("at-rest", "p p p", "lattice sq 0.001\ncreate_atoms 1 box"),
    ("own-images", "p p p", "change_box all x final 0 0.0015 y final 0 0.0015 units box\n"
                            "create_atoms 1 single 0.0007 0.0007 0 units box\nvelocity all set 1 1 0 units box"),
])
def test_degenerate_configurations_run_without_nan(run_deck, name, boundary, atoms):
    proc = run_deck(DEGENERATE.format(boundary=boundary, atoms=atoms), timeout=60)
    assert proc.returncode == 0, proc.stdout[-3000:]
    d = read_dump(run_deck.path("out.dump"))
    for key, values in d.items():
        assert np.all(np.isfinite(values)), (name, key)
    if name == "isolated" or name == "own-images":
        # nothing acts on a lone particle (or on itself through periodic images):
        # it moves on in a straight line with zero stress
        assert np.allclose(d["c_solid[2]"], 0.0, atol=1e-6)
    if name == "at-rest":
        assert np.max(np.abs(d["vx"])) < 1e-12 and np.max(np.abs(d["c_solid[2]"])) < 1e-6
    if name == "row":
        # a row in 2D: the correction matrix is singular across the row; the
        # pseudo-inverse keeps the along-row gradient and the fallback is flagged
        assert np.all(d["c_solid[17]"] > 0)


def test_guard_rail_density_below_fraction_of_rho0(run_deck):
    # identical bars with the paper's interface: tension after the contact expands
    # the bars slightly; rhomin 0.99999 turns that into the guard-rail error
    deck = f"include {BARS}\nunfix integrate\nfix integrate all sph/solid rhomin 0.99999\nrun ${{nsteps}}\n"
    proc = run_deck(deck, variables={"n": "30", "scheme": "sph"}, timeout=120)
    assert_lammps_error(proc, "Fix sph/solid", "rhomin", "atom")


def test_guard_rail_particle_moving_more_than_h(run_deck):
    deck = f"include {BARS}\ntimestep 2e-6\nrun 20\n"
    proc = run_deck(deck, variables={"n": "20"}, timeout=120)
    assert_lammps_error(proc, "Fix sph/solid", "moved", "more than h", "reduce the time step")


START_STATE = """units lj
dimension 2
boundary s s p
atom_style sph
atom_modify map array
lattice sq 1.0
region box block 0 8 0 8 -0.5 0.5
create_box 1 box
create_atoms 1 box
pair_style sph/solid energy yes
pair_coeff 1 1 rho0 1.0 h 1.2 eos linear 1.0 strength elastic 0.5
mass 1 1.0
set group all sph/rho 1.0
set group all sph/e 0.0
velocity all create 1e-4 4928 dist gaussian
fix integrate all sph/solid
fix dt all sph/solid/dt
run 5
{bad}
run 5
"""

# atom 3 only: inf - inf is NaN there, 0 - 0 elsewhere
NAN_ON_ATOM_3 = """variable vv atom (id==3)*1e308*1e308-(id==3)*1e308*1e308
velocity all set v_vv NULL NULL sum yes"""


@pytest.mark.parametrize("nprocs", [1, 2])
@pytest.mark.parametrize("bad, fragments", [
    (NAN_ON_ATOM_3, ("atom 3 (type 1)", "non-finite state", "v = (")),
    ("set atom 3 sph/rho 0.0", ("atom 3 (type 1)", "rho = 0", "sph/rho")),
], ids=["nan-velocity", "zero-density"])
def test_a_bad_state_between_runs_names_the_atom_and_the_cause(run_deck, nprocs, bad, fragments):
    """A NaN velocity or a zero density set between two runs stops the next run before its
    first force evaluation, naming the atom and what is wrong with it (before: 'atom 1
    moved -nan', and 'the stable time step 0'), on every rank."""
    proc = run_deck(START_STATE.format(bad=bad), nprocs=nprocs, timeout=120)
    text = assert_lammps_error(proc, "Fix sph/solid:", "starts the run", *fragments)
    assert "moved" not in text and "time step" not in text, text


def test_a_density_never_set_is_named(run_deck):
    deck = START_STATE.format(bad="").replace("set group all sph/rho 1.0\n", "")
    proc = run_deck(deck, timeout=120)
    assert_lammps_error(proc, "Fix sph/solid:", "atom 1 (type 1)", "starts the run with rho = 0",
                        "create_atoms leaves it 0")


def test_fallback_warning_on_a_single_row(run_deck):
    atoms = "\n".join(f"create_atoms 1 single {0.001 * k + 0.0005} 0.005 0 units box" for k in range(8))
    deck = DEGENERATE.format(boundary="f f p", atoms=atoms).replace("run 20", "run 100")
    proc = run_deck(deck, timeout=60)
    assert proc.returncode == 0, proc.stdout[-2000:]
    assert "use the correction-matrix fallback" in proc.stdout


@pytest.mark.parametrize("nprocs", [1, 2])
def test_blow_up_stops_with_a_clear_error(run_deck, nprocs):
    """A time step above the leapfrog's stability limit (elastic bars without viscosity,
    a fixed dt = 2 dx/c_L = 1.7 h/c_L; the limit is near 1 h/c) makes the run blow up
    within a few steps: the guard rail of fix sph/solid must stop it with an ERROR that
    names the atom and the cause, on every rank (measured: step 16, atom 1, moved
    0.0041 > h = 0.003).  With the time step of fix sph/solid/dt (cfl <= 1) the same
    bars are stable (tested in test_pair_sph_solid.py)."""
    proc = run_deck(f"include {BARS}\nrun 2000\n", nprocs=nprocs,
                    variables={"n": "20", "visc": "0.0 0.0 0.1", "cfl": "2.0"}, timeout=120)
    text = assert_lammps_error(proc, "Fix sph/solid:", "moved", "more than h", "the run is unstable")
    step = int(text.split("step ")[1].split(":")[0])
    assert 5 < step < 100, text


def test_dtmin_ratio_stops_a_collapsing_step(run_deck):
    """The dtmin/ratio floor on its own: the Taylor bar's step falls by a few per cent
    at the impact (the compressed copper's sound speed grows); a floor at 0.99 of the
    first step must stop the run with its ERROR."""
    deck = f"include {example('taylor-bar', 'in.taylor-bar')}\n"
    proc = run_deck(deck, timeout=300, variables={"dx": "0.001524", "dtx": "dtmin/ratio 0.99"})
    assert_lammps_error(proc, "Fix sph/solid/dt", "dtmin/ratio")


@pytest.mark.parametrize("nprocs", [1, 2])
def test_energy_growth_stops_a_run_whose_energy_grows(run_deck, nprocs):
    """energy/growth watches K + sum m e: work done on the bars (a force pushing the
    striker) makes it grow steadily while rho, the time step and every atom's step
    stay sane, so only energy/growth can stop the run; it must, when the growth passes
    the given fraction, with an ERROR naming the fix, the energy and the fastest atom,
    on every rank."""
    deck = (f"include {BARS}\nfix push striker addforce 2e3 0 0\n"
            "fix dt all sph/solid/dt cfl 0.3 energy/growth 0.01\nrun 3000\n")
    proc = run_deck(deck, nprocs=nprocs, variables={"n": "20"}, timeout=120)
    text = assert_lammps_error(proc, "Fix sph/solid/dt", "energy/growth", "total energy", "fastest atom")
    step = int(text.split("step ")[1].split(":")[0])
    assert 10 < step < 3000, text


def test_energy_growth_bad_value(run_deck):
    proc = run_deck(f"include {BARS}\nfix dt all sph/solid/dt energy/growth -1\n", variables={"n": "20"},
                    timeout=60)
    assert_lammps_error(proc, "Fix sph/solid/dt", "energy/growth must be >= 0")


def test_energy_growth_keeps_a_stable_run(run_deck):
    # the elastic bars conserve K + sum m e (viscosity turns K into e): a tight
    # energy/growth must not stop them
    deck = f"include {BARS}\nfix dt all sph/solid/dt energy/growth 0.01\nrun 200\n"
    proc = run_deck(deck, variables={"n": "20"}, timeout=120)
    assert proc.returncode == 0 and "ERROR" not in proc.stdout, proc.stdout[-2000:]


# ---------------------------------------------------------------------------
# continued runs with the adaptive time step: a second run, `run N upto`, and a
# process killed with SIGKILL after a restart file was written, then resumed
# with read_restart, must take the same time steps as the unbroken run and end
# where it ends, bit for bit.  Steel onto aluminium at 300 m/s, 2 x 60 atoms.
#
# LAMMPS itself reorders the pair sums of a continued run unless told not to:
# every run sorts the atoms at its set-up (atom_modify sort), rebuilds the
# neighbour lists there (with `check yes` the unbroken run rebuilds them at other
# steps), and read_restart takes the margin of a shrink-wrapped box from the box
# in the file.  A different order of the sums changes the last bits (measured
# on these decks with LAMMPS's defaults and boundary s s p: 3e-16 of the box in
# x, 1e-14 of max |v| in v after 200 steps).  The decks therefore fix the order:
# no sorting, neighbour lists every step, a fixed box.

CONT_LINEAR = ("rho0 7850 h 0.006 eos linear 4500 strength elastic 80e9",
               "rho0 2700 h 0.006 eos linear 5200 strength elastic 26e9")
CONT_MGJC = ("rho0 7830 h 0.006 eos mie-gruneisen 4570 1.49 1.93 strength johnson-cook "
             "77.5e9 792e6 510e6 0.26 0.014 1.03 1793 294 cv 477",
             "rho0 2703 h 0.006 eos mie-gruneisen 5240 1.40 1.97 strength johnson-cook "
             "26e9 324e6 114e6 0.42 0.002 1.34 925 294 cv 896")
CONT_PAPER = ("density continuity scheme density dsph scheme strain dsph interface contact "
              "momentum volume viscosity 0.6 0.6 0.1")
HOLD = "fix hold held setforce 0.0 NULL NULL"
# name: (pair_style keywords, materials, fix sph/solid/dt keywords, extra fixes)
CONT_CONFIGS = {
    "defaults": ("", CONT_LINEAR, "", ""),
    "mg-jc": (CONT_PAPER, CONT_MGJC, "cfl 0.4 energy/growth 10", HOLD),
    "momentum_correction": (CONT_PAPER + " momentum_correction yes", CONT_MGJC, "", HOLD),
}
CONT_N, CONT_M = 100, 200    # continue after step N, end at step M


def _cont_fixes(config: str, dt_keys: str = None) -> str:
    pair, mats, keys, extra = CONT_CONFIGS[config]
    return f"""atom_modify sort 0 0.0
neigh_modify every 1 delay 0 check no
fix integrate all sph/solid
{extra}
fix dt all sph/solid/dt {keys if dt_keys is None else dt_keys}
thermo_style custom step time dt f_dt[1] f_dt[2] f_dt[3]
thermo_modify format float %.17g
thermo 50
"""


def _cont_setup(config: str, dt_keys: str = None) -> str:
    pair, mats, keys, extra = CONT_CONFIGS[config]
    return f"""units si
dimension 2
boundary f f p
atom_style sph
atom_modify map array
comm_modify vel yes
lattice sq 0.005 origin 0.5 0.5 0.0
region box block -12 14 -4 10 -0.5 0.5
create_box 2 box
region rs block -10 0 0 6 INF INF
region rt block 0 10 0 6 INF INF
create_atoms 1 region rs
create_atoms 2 region rt
pair_style sph/solid {pair}
pair_coeff 1 1 {mats[0]}
pair_coeff 2 2 {mats[1]}
mass 1 $(7850*0.005^2)
mass 2 $(2700*0.005^2)
set type 1 sph/rho 7850
set type 2 sph/rho 2700
group striker type 1
velocity striker set 300 0 0 units box
region rhold block 0.045 INF INF INF INF INF units box
group held region rhold
velocity held set 0.0 NULL NULL units box
""" + _cont_fixes(config, dt_keys)


CONT_RESUME = "units si\natom_style sph\nread_restart restart.{step}\n"
CONT_END = ("write_dump all custom {name}.dump id x y vx vy modify sort id format float %.17g\n"
            "print \"END $(step) $(time:%.17g) $(dt:%.17g)\"\n")


def _thermo_rows(stdout: str) -> dict:
    """Every thermo row of a log (as printed, %.17g), by step: a list, since a
    step may be printed twice (at the end of one run and the set-up of the next)."""
    rows, inside = {}, False
    for line in stdout.splitlines():
        words = line.split()
        if words[:1] == ["Step"]:
            inside = True
        elif line.startswith("Loop time"):
            inside = False
        elif inside and words and words[0].isdigit():
            rows.setdefault(int(words[0]), []).append(words)
    return rows


def _run_ok(run_deck, deck, name, nprocs):
    proc = run_deck(deck, nprocs=nprocs, name=name, timeout=300)
    assert proc.returncode == 0 and "ERROR" not in proc.stdout, proc.stdout[-3000:] + proc.stderr[-2000:]
    end = [x for x in proc.stdout.splitlines() if x.startswith("END")][-1].split()[1:]
    return proc, end, read_dump(run_deck.path(f"{name}.dump"))


def _differences(ref, got):
    """max |dx| / box size and max |dv| / max |v|, atoms matched by ID."""
    assert np.array_equal(ref["id"], got["id"])
    box = max(np.ptp(ref["x"]), np.ptp(ref["y"]))
    vmax = np.max(np.hypot(ref["vx"], ref["vy"]))
    dx = max(np.max(np.abs(ref[k] - got[k])) for k in ("x", "y")) / box
    dv = max(np.max(np.abs(ref[k] - got[k])) for k in ("vx", "vy")) / vmax
    return dx, dv


@pytest.mark.slow
@pytest.mark.parametrize("nprocs", [1, 2])
@pytest.mark.parametrize("config", list(CONT_CONFIGS))
def test_adaptive_dt_continued_runs_end_where_the_unbroken_run_ends(run_deck, config, nprocs):
    n, m = CONT_N, CONT_M
    deck = _cont_setup(config)
    p_ref, end_ref, ref = _run_ok(run_deck, deck + f"run {m}\n" + CONT_END.format(name="unbroken"),
                                  "unbroken", nprocs)
    rows_ref = {k: v[0] for k, v in _thermo_rows(p_ref.stdout).items()}
    # the test is about a changing time step: it must change over the run
    assert float(rows_ref[0][2]) != float(rows_ref[m][2])

    killed = run_deck(deck + f"restart {n} restart\nrun {n + 10}\nshell \"kill -9 $PPID\"\n"
                      "print NOT-KILLED\n", nprocs=nprocs, name="killed", timeout=300)
    assert killed.returncode != 0 and "NOT-KILLED" not in killed.stdout, killed.stdout[-2000:]
    assert "ERROR" not in killed.stdout, killed.stdout[-2000:]

    ways = {
        "split": deck + f"run {n}\nrun {m - n}\n",
        "upto": deck + f"run {n}\nrun {m} upto\n",
        "restart": CONT_RESUME.format(step=n) + _cont_fixes(config) + f"run {m} upto\n",
    }
    failures = []
    for way, text in ways.items():
        proc, end, got = _run_ok(run_deck, text + CONT_END.format(name=way), way, nprocs)
        dx, dv = _differences(ref, got)
        # the same time steps (simulated time, step size and criteria at every
        # thermo step) and the same end state
        rows = _thermo_rows(proc.stdout)
        same_steps = end == end_ref and all(row == rows_ref[k] for k in range(n, m + 1, 50)
                                            for row in rows[k])
        if not (same_steps and dx == 0.0 and dv == 0.0):
            failures.append(f"{way}: same time steps {same_steps} (end {end} vs {end_ref}), "
                            f"max |dx|/box = {dx:.3g}, max |dv|/max|v| = {dv:.3g}")
    assert not failures, f"{config}, {nprocs} ranks: " + "; ".join(failures)


def test_adaptive_dt_restart_with_a_changed_cfl_applies_it_to_the_last_steps_criteria(run_deck):
    """The keywords of the fix command in the new input apply to a continued run;
    its first step is the new safety factor times the CFL criterion of the last
    step of the old run (not of the set-up evaluation, which differs by ~1e-6)."""
    n = CONT_N
    first = _cont_setup("defaults") + f"run {n}\nwrite_restart mid.restart\n"
    p1 = run_deck(first, name="in.first", timeout=120)
    assert p1.returncode == 0, p1.stdout[-3000:]
    old = _thermo_rows(p1.stdout)[n][-1]
    second = ("units si\natom_style sph\nread_restart mid.restart\n"
              + _cont_fixes("defaults", dt_keys="cfl 0.15") + "run 10\n")
    p2 = run_deck(second, name="in.second", timeout=120)
    assert p2.returncode == 0, p2.stdout[-3000:]
    new = _thermo_rows(p2.stdout)[n][0]
    cfl_old = float(old[3]) / 0.3    # default cfl 0.3: the criterion min h/(c+|v|)
    assert float(new[3]) == pytest.approx(0.15 * cfl_old, rel=1e-14, abs=0.0)
    assert new[4] == old[4]    # accel unchanged: the same acceleration limit
    assert float(new[2]) == pytest.approx(min(0.15 * cfl_old, float(old[4])), rel=1e-14, abs=0.0)
    assert new[1] == old[1]    # simulated time at step n


@pytest.mark.parametrize("way", ["split", "restart"])
def test_adaptive_dt_energy_growth_reference_is_kept_by_a_continued_run(run_deck, way):
    """energy/growth measures the growth from the start of the unbroken run: work
    done on the striker (fix addforce) makes the total energy grow steadily (by
    0.5% at step 100, 0.9% at step 200), and a run continued at step 100 must stop
    at the step where the unbroken run stops (with the reference taken anew at
    step 100 it would not stop within 300 steps)."""
    keys = "cfl 0.4 energy/growth 0.007"
    deck = _cont_setup("mg-jc", keys) + "fix push striker addforce 5e3 0 0\n"
    ref = run_deck(deck + "run 300\n", name="in.unbroken", timeout=120)
    text = assert_lammps_error(ref, "Fix sph/solid/dt", "energy/growth")
    stop = int(text.split("step ")[1].split(":")[0])
    assert 120 < stop < 280, text
    if way == "split":
        proc = run_deck(deck + "run 100\nrun 200\n", name="in.split", timeout=120)
    else:
        p1 = run_deck(deck + "run 100\nwrite_restart mid.restart\n", name="in.first", timeout=120)
        assert p1.returncode == 0, p1.stdout[-3000:]
        resume = ("units si\natom_style sph\nread_restart mid.restart\n"
                  + _cont_fixes("mg-jc", keys)
                  + "fix push striker addforce 5e3 0 0\nrun 200\n")
        proc = run_deck(resume, name="in.second", timeout=120)
    text2 = assert_lammps_error(proc, "Fix sph/solid/dt", "energy/growth")
    assert int(text2.split("step ")[1].split(":")[0]) == stop, (text, text2)


# the other pair keywords, Mie-Gruneisen + Johnson-Cook, on 2 ranks (the interface
# between the ranks' domains is the contact): one process, `clear` between runs
CONT_KEYWORDS = [
    "density summation scheme density dsph viscosity 0.6 0.6 0.1",
    "density summation scheme density sph viscosity 0.6 0.6 0.1",
    CONT_PAPER + " interface paper",
    CONT_PAPER + " artificial_stress 0.3 4 0.005",
    CONT_PAPER + " momentum standard density_correction trace",
    "scheme density cspm scheme strain cspm scheme energy cspm momentum_correction yes bmax 1.5 "
    "viscosity 0.6 0.6 0.1",
    CONT_PAPER + " energy yes amin 0.5 rcond 0.01 contact_velocity no interface_tension yes",
    "scheme density sph scheme strain sph scheme energy dsph viscosity 0.6 0.6 0.1",
]


# a row of atoms with the 1D kernel (dim 1): an ideal-gas shock tube
CONT_ROW = """units si
dimension 2
boundary f f p
atom_style sph
atom_modify map array
comm_modify vel yes
lattice sq 0.005 origin 0.5 0.5 0.0
region box block -110 110 0 1 -0.5 0.5
create_box 2 box
region left block -100 0 0 1 INF INF
region right block 0 100 0 1 INF INF
create_atoms 1 region left
create_atoms 2 region right
mass 1 0.005
mass 2 0.00125
set type 1 sph/rho 1.0
set type 1 sph/e 2.5
set type 2 sph/rho 0.25
set type 2 sph/e 1.795
pair_style sph/solid dim 1 viscosity 1.0 1.0 0.1
pair_coeff * * rho0 1.0 h 0.0075 eos ideal-gas 1.4
region ends block -0.49 0.49 INF INF INF INF side out units box
group ends region ends
group mobile subtract all ends
"""
CONT_ROW_FIXES = """atom_modify sort 0 0.0
neigh_modify every 1 delay 0 check no
fix integrate mobile sph/solid
fix dt mobile sph/solid/dt
"""


@pytest.mark.slow
@pytest.mark.mpi
def test_adaptive_dt_continued_runs_with_every_pair_keyword(run_deck):
    n, m = CONT_N, CONT_M
    cases = []
    for pair in CONT_KEYWORDS:
        CONT_CONFIGS["sweep"] = (pair, CONT_MGJC, "", HOLD)
        cases.append((pair, _cont_setup("sweep"), "units si\natom_style sph\n", _cont_fixes("sweep")))
    del CONT_CONFIGS["sweep"]
    cases.append(("dim 1", CONT_ROW + CONT_ROW_FIXES, "units si\natom_style sph\n", CONT_ROW_FIXES))
    deck = ""
    for k, (label, setup, units, fixes) in enumerate(cases):
        dump = f"write_dump all custom {{}}{k}.dump id x y vx vy modify sort id format float %.17g\nclear\n"
        deck += setup + f"run {m}\n" + dump.format("unbroken")
        deck += setup + f"run {n}\nrun {m} upto\n" + dump.format("split")
        deck += (setup + f"run {n}\nwrite_restart sweep{k}.restart\nclear\n"
                 + units + f"read_restart sweep{k}.restart\n" + fixes + f"run {m} upto\n"
                 + dump.format("restart"))
    proc = run_deck(deck, nprocs=2, timeout=600)
    assert proc.returncode == 0 and "ERROR" not in proc.stdout, proc.stdout[-3000:] + proc.stderr[-2000:]
    failures = []
    for k, (label, *_) in enumerate(cases):
        ref = read_dump(run_deck.path(f"unbroken{k}.dump"))
        for way in ("split", "restart"):
            dx, dv = _differences(ref, read_dump(run_deck.path(f"{way}{k}.dump")))
            if dx != 0.0 or dv != 0.0:
                failures.append(f"'{label}', {way}: max |dx|/box = {dx:.3g}, max |dv|/max|v| = {dv:.3g}")
    assert not failures, "; ".join(failures)
