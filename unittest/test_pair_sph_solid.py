"""pair sph/solid + fix sph/solid against answers that do not come from the code:
1D-strain elastic bars (exact wave solutions), separating blocks (nothing happens),
conservation of momentum and energy; invariance under MPI decomposition, newton
and restart; clear errors on bad input."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import assert_lammps_error, example, read_dump
from lammps_dsph.verify.bars import interface_columns, run_bars
from lammps_dsph.verify.materials import ALUMINIUM, STEEL, finite_strain_interface, impact_interface, shock_velocity_jump

BARS = example("bars", "in.bars")


# the bar runs that several tests read are made once (conftest.once), by the tests of the
# xdist group "bars" on one worker
BAR_RUNS = pytest.mark.xdist_group("bars")


@pytest.fixture(scope="module")
def identical_dsph(once):
    return once(run_bars, BARS, 200, target="steel", scheme="dsph")


@pytest.mark.slow
@BAR_RUNS
def test_identical_bars_dsph_exact_within_2_percent(identical_dsph):
    r = identical_dsph
    rho_c_v2 = STEEL.rho * STEEL.c_long * 20.0 / 2.0
    assert r.acoustic_interface_stress == pytest.approx(rho_c_v2, rel=1e-12)
    # the exact answer of the model (finite strain) is 7e-4 above the acoustic one
    assert r.exact_interface_stress / rho_c_v2 - 1.0 == pytest.approx(6.95e-4, rel=0.01)
    assert r.exact_interface_velocity == pytest.approx(10.0, rel=1e-12)
    assert r.stress_error < 0.02, r.summary()
    assert r.velocity_error < 0.02, r.summary()
    # after the contact time the striker is at rest and the target moves at v
    assert abs(r.striker_residual) < 0.02 * r.v, r.summary()
    assert abs(r.target_final - r.v) < 0.02 * r.v, r.summary()


@pytest.mark.slow
def test_trace_density_correction_on_the_bars():
    """density_correction trace is exact for a linear velocity field where A is
    isotropic (a plane interface): the identical-bar answer within 2 % at n = 200,
    and the bimaterial interface velocity within 2 % (measured at n = 100: stress
    492.7 MPa against 492.0 with the matrix form; exact 453.6)."""
    r = run_bars(BARS, 200, target="steel", scheme="dsph_trace")
    assert abs(r.interface_stress / r.exact_interface_stress - 1.0) < 0.02, r.summary()
    assert abs(r.striker_residual) < 0.05 * r.v, r.summary()
    a = run_bars(BARS, 100, target="aluminium", scheme="dsph_trace")
    assert abs(a.interface_velocity / a.exact_interface_velocity - 1.0) < 0.02, a.summary()


def test_identical_bars_sph_sticks():
    # standard SPH pulls the bodies together through the interface (src/SPH-DSPH/README.md)
    r = run_bars(BARS, 50, target="steel", scheme="sph")
    assert r.stress_error < 0.02
    assert r.striker_residual > 0.3 * r.v, r.summary()


@pytest.mark.slow
@BAR_RUNS
@pytest.mark.parametrize("scheme", ["dsph", "sph"])
def test_bimaterial_bars_within_2_percent(scheme, once):
    r = once(run_bars, BARS, 200, target="aluminium", scheme=scheme, tend=0.3)
    assert r.stress_error < 0.02, r.summary()
    assert r.velocity_error < 0.02, r.summary()


def test_finite_strain_answer_linearises_to_the_acoustic_one():
    """The exact bar answer of the deck's model (linear EOS in rho, hypoelastic deviator,
    two shocks) tends to Z1 Z2 v / (Z1 + Z2) as v -> 0, its excess growing like v
    (second order in the strain)."""
    excess = []
    for v in (0.2, 2.0, 20.0):
        u_f, s_f = finite_strain_interface(STEEL, ALUMINIUM, v)
        u_a, s_a = impact_interface(STEEL, ALUMINIUM, v)
        excess.append(s_f / s_a - 1.0)
        assert u_f == pytest.approx(u_a, rel=2e-3)
        # continuity of stress and velocity at the interface: the two jumps add up to v
        assert shock_velocity_jump(STEEL, -s_f) + u_f == pytest.approx(v, rel=1e-12)
    assert 0.0 < excess[0] < excess[1] < excess[2]
    assert excess[2] / excess[1] == pytest.approx(10.0, rel=0.02)
    assert excess[1] / excess[0] == pytest.approx(10.0, rel=0.02)


@pytest.mark.slow
@BAR_RUNS
def test_bimaterial_interface_stress_converges_at_first_order(once):
    """Steel onto aluminium, the default scheme: the interface stress error against the
    exact (finite-strain) answer falls at order >= 0.75 from n = 100 to 200 (measured:
    -7.27e-4, -3.76e-4, -8.86e-5 at n = 100, 200, 400, orders 0.95 and 2.1; the same
    at half the time step, so it is not a time-step error)."""
    errors = [once(run_bars, BARS, n, target="aluminium", scheme="dsph", tend=0.3) for n in (100, 200)]
    e100, e200 = (r.interface_stress / r.exact_interface_stress - 1.0 for r in errors)
    assert abs(e200) < 1.2e-3, errors[1].summary()
    assert abs(e200) < 0.6 * abs(e100), (e100, e200)


@pytest.mark.slow
@BAR_RUNS
@pytest.mark.parametrize("striker, target", [("steel", "aluminium"), ("aluminium", "steel")])
def test_bimaterial_interface_stress_l1_converges_and_beats_sph(striker, target, once):
    """The zone's column-by-column error (mean |column stress / exact - 1| within L/4 of
    the interface), which no cancellation of signs can flatter: the default converges at
    order >= 1 from n = 100 to 200 and is below plain SPH's at n = 200, heavy onto light
    and light onto heavy (measured, steel onto aluminium: 1.85e-3, 7.64e-4, 2.88e-4 at
    n = 100, 200, 400, orders 1.28 and 1.41; SPH 4.56e-3, 1.18e-3, 5.50e-4, while SPH's
    signed zone mean crosses zero, +2e-6 at n = 200.  Aluminium onto steel: 2.35e-3,
    8.21e-4, 3.38e-4; SPH 4.97e-3, 1.24e-3, 5.76e-4; the same at half the time step)."""
    l1 = [once(run_bars, BARS, n, target=target, striker=striker, scheme="dsph", tend=0.3).interface_stress_l1
          for n in (100, 200)]
    sph = once(run_bars, BARS, 200, target=target, striker=striker, scheme="sph", tend=0.3).interface_stress_l1
    assert np.log2(l1[0] / l1[1]) >= 1.0, l1
    assert l1[1] < sph, (l1, sph)


@pytest.mark.slow
@BAR_RUNS
def test_limited_viscosity_lets_the_identical_striker_stop(identical_dsph):
    """viscosity_reconstruction yes: the viscosity of same-side pairs acts on the van
    Leer limited reconstructed jump, so an elastic front is not spread by diffusion as it
    runs up and down the striker.  Against the exact answer (the striker at rest after
    the contact time) the residual is half the default's at n = 200 and falls with n
    (measured, residual / v: default 1.97e-2, 1.42e-2, 8.7e-3 at n = 100, 200, 400;
    limited 9.9e-3, 6.5e-3, 1.2e-3; at n = 200 the same to 3 digits at half the time step)."""
    limited = {"pairx": "viscosity_reconstruction yes"}
    r = [run_bars(BARS, n, target="steel", scheme="dsph", variables=limited) for n in (100, 200)]
    assert all(x.completed for x in r), [x.summary() for x in r]
    assert abs(r[1].striker_residual) < 0.6 * abs(identical_dsph.striker_residual), (
        r[1].summary(), identical_dsph.summary())
    assert abs(r[1].striker_residual) < 0.8 * abs(r[0].striker_residual), [x.summary() for x in r]
    assert abs(r[1].energy_drift) < 1e-12, r[1].summary()


@pytest.mark.slow
@BAR_RUNS
def test_stress_diffusion_removes_the_interface_odd_even_columns(once):
    """stress_diffusion kappa: the stress's linear-reconstruction residual diffused at the
    rate kappa c h.  The odd-even columns the impact writes into the first columns of
    each bar are a stress pattern no pair force can see; the diffusion removes them.
    Steel onto aluminium against the exact answer: the zone L1 is below half of the
    default's at n = 100 and below it at n = 200, and energy is kept to round-off (the
    diffusion does no work: it moves stored energy into heat).  Measured (kappa 0.05,
    since the default's deviatoric rate takes the contact pairs, 2026-12-24): 4.64e-4,
    2.68e-4, 1.79e-4 at n = 100, 200, 400, the default 1.40e-3, 5.59e-4, 2.54e-4: the
    diffusion is an O(h) term and no longer converges faster than the default."""
    diffusion = {"pairx": "stress_diffusion 0.05"}
    plain = [once(run_bars, BARS, n, target="aluminium", scheme="dsph", tend=0.3) for n in (100, 200)]
    diff = [run_bars(BARS, n, target="aluminium", scheme="dsph", tend=0.3, variables=diffusion)
            for n in (100, 200)]
    assert diff[0].interface_stress_l1 < 0.5 * plain[0].interface_stress_l1, (plain[0].summary(), diff[0].summary())
    assert diff[1].interface_stress_l1 < plain[1].interface_stress_l1, (plain[1].summary(), diff[1].summary())
    for d in diff:
        assert abs(d.energy_drift) < 1e-12, d.summary()


def _result_numbers(proc) -> list[float]:
    """The numbers of the last 'RESULT ...' line a deck printed (the deck must succeed)."""
    assert proc.returncode == 0, proc.stdout[-3000:]
    line = [x for x in proc.stdout.splitlines() if x.startswith("RESULT")][-1]
    return [float(v) for v in line.split()[1:]]


def _lj_block(ny: int, disorder: str, inner: str, pair: str) -> str:
    """The start of a deck: a 2D lj block of 20 x ny lattice atoms (h = 1.3 dx, linear
    elastic), displaced at random by ``disorder``, with the group ``inner`` (region
    ``inner``: x0 x1 y0 y1) and the pair style line ``pair``."""
    return f"""
units lj
dimension 2
boundary s s p
atom_style sph
atom_modify map array
lattice sq 1.0
region box block -2 22 -2 {ny + 2} -0.5 0.5
create_box 1 box
region rb block 0 20 0 {ny} INF INF
create_atoms 1 region rb
displace_atoms all random {disorder} {disorder} 0 4711 units box
region inner block {inner} INF INF
group inner region inner
{pair}
pair_coeff 1 1 rho0 1.0 h 1.3 eos linear 1.0 strength elastic 0.5
mass 1 1.0
"""


# a block at rest whose density is a field of x: the stress diffusion's drho/dt alone
DIFFUSION_BLOCK = """
variable r atom {rho}
set group all sph/rho v_r
set group all sph/e 0.0
velocity all set 0 0 0
fix integrate all sph/solid
compute dr all property/atom drho
variable q atom c_dr*(v_r-1.0)
variable a atom abs(c_dr)
compute all all reduce max v_a
compute in inner reduce max v_q
compute mean inner reduce ave v_a
run 0
print "RESULT $(c_all:%.17g) $(c_in:%.17g) $(c_mean:%.17g)"
"""


def _diffusion_block(run_deck, rho, disorder):
    deck = _lj_block(12, str(disorder), "3.5 16.5 3.5 8.5", "pair_style sph/solid stress_diffusion 0.5")
    return _result_numbers(run_deck(deck + DIFFUSION_BLOCK.format(rho=rho),
                                    name=f"in.sdiff-{abs(hash((rho, disorder)))}"))


def test_stress_diffusion_spares_linear_fields_and_damps_odd_even_columns(run_deck):
    """At rest (L = 0) the density rate is the diffusion's alone.  A linear density (so
    pressure) field on a disordered block gives 0 on every atom, the edges and corners
    included (the residual subtracts what the atom's corrected gradient explains, on any
    support); alternating columns on a lattice give every interior atom a rate towards
    the mean (drho (rho - 1) < 0)."""
    linear_max = _diffusion_block(run_deck, "1.0+0.01*x", 0.1)[0]
    oe_max, oe_q, oe_mean = _diffusion_block(run_deck, "1.0+0.01*cos(PI*x)", 0.0)
    assert oe_mean > 1e-4, oe_mean
    assert oe_q < 0.0, oe_q
    assert linear_max < 1e-12 * oe_mean, (linear_max, oe_mean)


def test_time_step_follows_the_stress_diffusion(run_deck):
    """The diffusion is explicit: at the bars' fixed step (CFL 0.3) stress_diffusion 3
    stops with rho < 0 within a few steps; fix sph/solid/dt at the same CFL includes its
    decay rate (doc/fix_sph_solid_dt.rst) and the run completes, its energy kept (the
    energy/growth guard rail at 1e-6)."""
    values = {"n": "60", "target": "aluminium", "cfl": "0.3", "pairx": "stress_diffusion 3"}
    fixed = run_deck("include {}\nrun 1000\n".format(BARS), variables=values)
    assert fixed.returncode != 0 and "has rho =" in fixed.stdout, fixed.stdout[-2000:]
    deck = "include {}\n".format(BARS) + """
fix dt all sph/solid/dt cfl 0.3 energy/growth 1e-6
thermo_style custom step dt
run 1000
"""
    adaptive = run_deck(deck, variables=values)
    assert adaptive.returncode == 0, adaptive.stdout[-3000:]


def test_bars_deck_rejects_an_unknown_material(run_deck):
    proc = run_deck("include {}\nrun 0\n".format(BARS), variables={"n": "10", "striker": "copper"})
    assert proc.returncode != 0
    assert "ERROR: in.bars: -var striker copper: expected steel or aluminium" in proc.stdout


def test_bimaterial_interface_columns_without_the_one_sided_bias():
    """Column by column within 2 dx of the steel/aluminium interface the default is
    within 1 % of the exact stress at n = 100 (measured: largest 4.6e-3 against the
    acoustic answer); the contact interface it replaced was +1.84 % in the mean and +8 %
    in one column at every n."""
    cols = interface_columns(BARS, 100, target="aluminium", scheme="dsph")
    assert max(abs(e) for e in cols.values()) < 0.01, cols
    assert abs(np.mean(list(cols.values()))) < 3e-3, cols


def _separating(run_deck, scheme):
    deck = "include {}\n".format(BARS) + """
compute smax all reduce max c_solid[2]
compute smin all reduce min c_solid[2]
thermo_style custom step c_vs c_vt c_smax c_smin
thermo_modify format float %.15g
thermo 10
run ${nsteps}
"""
    proc = run_deck(deck, variables={"n": "50", "v": "-20", "scheme": scheme,
                                      "tend": "0.5"})
    assert proc.returncode == 0, proc.stdout[-3000:]
    lines = proc.stdout.splitlines()
    start = [k for k, x in enumerate(lines) if x.split()[:2] == ["Step", "c_vs"]][-1]
    rows = []
    for x in lines[start + 1:]:
        if x.startswith("Loop"):
            break
        rows.append([float(v) for v in x.split()])
    rows = np.array(rows)
    peak = float(np.max(np.abs(rows[:, 3:5])))
    return rows[-1, 1], rows[-1, 2], peak


def test_separating_blocks_dsph_nothing_happens(run_deck):
    vs, vt, smax = _separating(run_deck, "dsph")
    assert vs == pytest.approx(-20.0, abs=1e-9)
    assert vt == pytest.approx(0.0, abs=1e-9)
    assert smax < 1e-6 * STEEL.rho * STEEL.c_long * 20.0


def test_separating_blocks_sph_spurious_tension(run_deck):
    vs, vt, smax = _separating(run_deck, "sph")
    assert smax > 1e8          # hundreds of MPa of spurious tension
    assert vt < -1.0           # the target is dragged along


@pytest.mark.parametrize("scheme", ["sph", "cspm", "dsph_paper_interface", "dsph"])
def test_momentum_conserved_and_sph_energy(scheme, run_deck):
    deck = "include {}\n".format(BARS) + """
variable px equal mass[1]*count(striker)*c_vs+mass[2]*count(target)*c_vt
compute cons all sph/solid/conservation
thermo_style custom step v_px c_cons[6]
run 0
variable p0 equal ${px}
variable e0 equal $(c_cons[6])
run 300
print "RESULT $(v_px:%.17g) ${p0} $(c_cons[6]:%.17g) ${e0}"
"""
    px, p0, et, e0 = _result_numbers(run_deck(deck, variables={"n": "50", "scheme": scheme}))
    assert px == pytest.approx(p0, rel=1e-12)
    if scheme == "sph":
        assert abs(et - e0) / e0 < 1e-4     # the SPH form conserves energy to time-step error


RUN_DUMP = """include {bars}
fix x0 all store/state 0 x y
run {steps}
write_dump all custom {name}.dump id f_x0[1] f_x0[2] x y vx vy c_solid[1] c_solid[2] c_solid[5] modify sort id format float %.17g
"""


def _dump(run_deck, name, nprocs=1, steps=100, extra_vars=None, pre="", by_id=False):
    variables = {"n": "40", "rows": "6", "scheme": "dsph"}
    variables.update(extra_vars or {})
    deck = pre + RUN_DUMP.format(bars=BARS, steps=steps, name=name)
    proc = run_deck(deck, nprocs=nprocs, name=f"in.{name}", variables=variables)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-2000:]
    d = read_dump(run_deck.path(f"{name}.dump"))
    if by_id:    # the dump is sorted by ID
        d.pop("f_x0[1]"), d.pop("f_x0[2]")
        return d
    # atom IDs depend on the decomposition that created the atoms: order by lattice site
    order = np.lexsort((d.pop("f_x0[2]"), d.pop("f_x0[1]")))
    d.pop("id")
    return {k: v[order] for k, v in d.items()}


FLOORS = {"x": 0.05, "y": 0.05, "vx": 20.0, "vy": 20.0}


def _assert_same(a, b, rel):
    """Agreement relative to each quantity's scale (a zero field is compared to its
    physical scale: box size, impact speed, 100 MPa)."""
    for key in a:
        if key == "id":
            assert np.array_equal(a[key], b[key])
            continue
        scale = max(np.max(np.abs(a[key])), FLOORS.get(key, 1e8 if key.startswith("c_") else 0.0))
        assert np.max(np.abs(a[key] - b[key])) <= rel * scale, (key, np.max(np.abs(a[key] - b[key])), scale)


# 2 ranks: 4 ranks oversubscribe the 2 cores (40 times the 2-rank run's time); the
# 2 x 2 decomposition of every configuration is the YAML tests' 4-rank stage
@pytest.mark.parametrize("nprocs", [2])
def test_same_trajectories_on_more_ranks(run_deck, nprocs):
    one = _dump(run_deck, "r1", 1)
    many = _dump(run_deck, f"r{nprocs}", nprocs)
    _assert_same(one, many, 1e-9)


@pytest.mark.mpi
def test_newton_on_off(run_deck):
    on = _dump(run_deck, "non", 1, pre="newton on\n")
    off = _dump(run_deck, "noff", 2, pre="newton off\n")
    _assert_same(on, off, 1e-9)


@pytest.mark.parametrize("scheme", ["dsph", "dsph_mcorr"])
def test_restart_continues_exactly(run_deck, scheme):
    # the pair style's settings (here momentum_correction) come back from the restart file
    straight = _dump(run_deck, "straight", 1, steps=200, by_id=True,
                     extra_vars={"scheme": scheme})    # same IDs as the restart
    first = """include {bars}
run 100
write_restart mid.restart
""".format(bars=BARS)
    proc = run_deck(first, name="in.first", variables={"n": "40", "rows": "6", "scheme": scheme})
    assert proc.returncode == 0, proc.stdout[-3000:]
    second = """units si
atom_style sph
read_restart mid.restart
comm_modify vel yes
group striker type 1
group target type 2
fix integrate all sph/solid
fix x0 all store/state 0 x y
compute solid all sph/solid/atom
timestep {dt}
run 100
write_dump all custom cont.dump id f_x0[1] f_x0[2] x y vx vy c_solid[1] c_solid[2] c_solid[5] modify sort id format float %.17g
"""
    dt = 0.1 * (0.05 / 40) / STEEL.c_long
    proc = run_deck(second.format(dt=repr(dt)), name="in.second")
    assert proc.returncode == 0, proc.stdout[-3000:]
    cont = read_dump(run_deck.path("cont.dump"))
    cont.pop("f_x0[1]"), cont.pop("f_x0[2]")
    _assert_same(straight, cont, 1e-12)


def test_split_run_equals_one_run(run_deck):
    one = _dump(run_deck, "one", 1, steps=200)
    split = _dump(run_deck, "split", 1, steps=100, pre="")
    # the split deck runs 100 + 100
    deck = RUN_DUMP.format(bars=BARS, steps="100\nrun 100", name="split2")
    proc = run_deck(deck, name="in.split2", variables={"n": "40", "rows": "6", "scheme": "dsph"})
    assert proc.returncode == 0
    two = read_dump(run_deck.path("split2.dump"))
    order = np.lexsort((two.pop("f_x0[2]"), two.pop("f_x0[1]")))
    two.pop("id")
    _assert_same(one, {k: v[order] for k, v in two.items()}, 0.0)
    del split


@pytest.mark.slow
@pytest.mark.parametrize("scheme", ["dsph", "sph_contact"])
def test_omp_variant_matches_plain_style(run_deck, scheme):
    """pair_style sph/solid/omp (full list on threads, via `suffix omp`) gives the
    plain style's trajectories to round-off, and the same bits on 1 and 2 threads
    (each atom sums its own pairs in the same order whatever the thread count)."""
    v = {"scheme": scheme}
    plain = _dump(run_deck, f"plain-{scheme}", 1, extra_vars=v)
    one = _dump(run_deck, f"omp1-{scheme}", 1, extra_vars=v, pre="package omp 1\nsuffix omp\n")
    two = _dump(run_deck, f"omp2-{scheme}", 1, extra_vars=v, pre="package omp 2\nsuffix omp\n")
    _assert_same(plain, two, 1e-9)
    _assert_same(one, two, 0.0)
    # the suffix picked the threaded style (full list) and 2 threads
    proc = run_deck("package omp 2\nsuffix omp\ninclude {}\nrun 0\n".format(BARS), name="in.ompcheck",
                    variables={"n": "40", "rows": "6", "scheme": scheme})
    assert proc.returncode == 0, proc.stdout[-3000:]
    assert "pair sph/solid/omp, perpetual" in proc.stdout and "attributes: full" in proc.stdout
    assert "set 2 OpenMP thread(s) per MPI task" in proc.stdout


BALANCE = """include {bars}
fix x0 all store/state 0 x y
comm_style tiled
fix bal all balance 25 1.0 rcb
run 100
write_dump all custom {name}.dump id f_x0[1] f_x0[2] x y vx vy c_solid[1] c_solid[2] c_solid[5] modify sort id format float %.17g
"""


@pytest.mark.parametrize("nprocs", [2])    # as above
def test_load_balance_rcb_keeps_the_trajectories(run_deck, nprocs):
    """fix balance (rcb, every 25 steps) during the bar impact: the per-atom solid
    state migrates with its atoms, so the trajectories equal the 1-rank run."""
    one = _dump(run_deck, "bal1", 1)
    name = f"bal{nprocs}"
    deck = BALANCE.format(bars=BARS, name=name)
    proc = run_deck(deck, nprocs=nprocs, name=f"in.{name}",
                    variables={"n": "40", "rows": "6", "scheme": "dsph"})
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-2000:]
    d = read_dump(run_deck.path(f"{name}.dump"))
    order = np.lexsort((d.pop("f_x0[2]"), d.pop("f_x0[1]")))
    d.pop("id")
    _assert_same(one, {k: v[order] for k, v in d.items()}, 1e-9)


BASE = """units si
dimension 2
boundary p p p
atom_style {style}
lattice sq 0.001
region box block 0 4 0 4 -0.5 0.5
create_box 2 box
create_atoms 1 box
mass * 1.0
"""
GOOD_PAIR = "pair_style sph/solid\npair_coeff 1 1 rho0 7850 h 0.0012 eos linear 4500\n" \
            "pair_coeff 2 2 rho0 2700 h 0.0012 eos linear 5000\n"


@pytest.mark.parametrize("nprocs", [1, 2])
@pytest.mark.parametrize("lines,fragments", [
    ("pair_style sph/solid bogus 1\n", ["Pair sph/solid", "unknown keyword 'bogus'"]),
    # numbers as LAMMPS reads them: no hex; messages show the value as given
    ("pair_style sph/solid\npair_coeff 1 1 rho0 7850 h 0.0012 eos linear 0x10\n",
     ["Pair sph/solid", "pair_coeff 1 1", "c0 must be a number, got '0x10'"]),
    ("pair_style sph/solid\npair_coeff 1 1 rho0 -1e-300 h 0.0012 eos linear 10\n",
     ["Pair sph/solid", "rho0 must be > 0, got -1e-300"]),
    ("pair_style sph/solid\npair_coeff 1 1 rho0 7850 h 0.0012 eos linear 10 strength plastic 1e9 90e6 "
     "strain_rate fast\n", ["Pair sph/solid", "'strain_rate' needs plastic or total, got 'fast'"]),
    ("pair_style sph/solid\npair_coeff 1 1 rho0 7850 h 0.0012 eos linear 10 temperature plastic_work 2\n",
     ["Pair sph/solid", "Taylor-Quinney", "[0,1], got 2"]),
    ("pair_style sph/solid interface glue\n", ["Pair sph/solid", "interface 'glue' unknown",
                                               "paper or contact or riemann"]),
    ("pair_style sph/solid scheme density foo\n", ["Pair sph/solid", "estimate 'foo'"]),
    ("pair_style sph/solid scheme speed sph\n", ["Pair sph/solid", "quantity 'speed'"]),
    ("pair_style sph/solid viscosity 1 1\n", ["Pair sph/solid", "viscosity needs"]),
    ("pair_style sph/solid\npair_coeff 1 1 rho0 -5 h 1 eos linear 1\n", ["Pair sph/solid", "rho0 must be > 0"]),
    ("pair_style sph/solid\npair_coeff 1 1 h 1 eos linear 1\n", ["Pair sph/solid", "missing 'rho0"]),
    ("pair_style sph/solid\npair_coeff 1 1 rho0 1 h 1 eos steam 1\n", ["Pair sph/solid", "unknown eos 'steam'"]),
    ("pair_style sph/solid\npair_coeff 1 2 rho0 1 h 1 eos linear 1\n", ["Pair sph/solid", "for I = J only"]),
    ("pair_style sph/solid\npair_coeff 1 1 rho0 1 h 1 eos linear 1 strength johnson-cook 1 1 1 1 1 1 900 300\n",
     ["Pair sph/solid", "needs 'cv"]),
    ("pair_style sph/solid\npair_coeff 1 1 rho0 1 h 0.0012 eos linear 1\nfix i all sph/solid\nrun 0\n",
     ["Pair sph/solid", "type 2 has no material"]),
    (GOOD_PAIR + "run 0\n", ["Pair sph/solid", "requires fix sph/solid"]),
    (GOOD_PAIR + "fix i all sph/solid carry maybe\n", ["Expected boolean"]),
    ("pair_style sph/solid energy no\npair_coeff * * rho0 1 h 0.0012 eos ideal-gas 1.4\n"
     "fix i all sph/solid\nrun 0\n", ["Pair sph/solid", "energy no"]),
    (GOOD_PAIR + "pair_coeff 1 2 interface glued\n", ["Pair sph/solid", "discontinuous or continuous"]),
    ("pair_style sph/solid amin 1.5\n", ["Pair sph/solid", "amin must be in [0,1)"]),
    ("pair_style sph/solid density_correction diagonal\n",
     ["Pair sph/solid", "density_correction 'diagonal' unknown", "matrix or trace"]),
    ("pair_style sph/solid bmax 0.5\n", ["Pair sph/solid", "bmax must be >= 1"]),
    ("pair_style sph/solid reconstruction maybe\n", ["Pair sph/solid", "reconstruction 'maybe' unknown"]),
    ("pair_style sph/solid interface contact reconstruction yes\n"
     "pair_coeff * * rho0 1 h 0.0012 eos linear 1\nfix i all sph/solid\nrun 0\n",
     ["Pair sph/solid", "reconstruction yes needs interface riemann"]),
    ("pair_style sph/solid interface_strain both\n", ["Pair sph/solid", "interface_strain 'both' unknown",
                                                     "same or contact"]),
    ("pair_style sph/solid interface paper interface_strain same\n"
     "pair_coeff * * rho0 1 h 0.0012 eos linear 1\nfix i all sph/solid\nrun 0\n",
     ["Pair sph/solid", "interface_strain needs contact pairs"]),
    ("pair_style sph/solid density sum\n", ["Pair sph/solid", "density 'sum' unknown",
                                             "continuity or summation or interface_summation"]),
    ("pair_style sph/solid viscosity_reconstruction maybe\n",
     ["Pair sph/solid", "viscosity_reconstruction 'maybe' unknown", "yes or no"]),
    ("pair_style sph/solid viscosity_reconstruction yes\n"
     "pair_coeff * * rho0 1 h 0.0012 eos linear 1\nfix i all sph/solid\nrun 0\n",
     ["Pair sph/solid", "viscosity_reconstruction yes needs a viscosity"]),
    ("pair_style sph/solid viscosity_switch cullen\n",
     ["Pair sph/solid", "viscosity_switch 'cullen' unknown", "none or balsara or compression"]),
    ("pair_style sph/solid viscosity_switch balsara -1e-4\n",
     ["Pair sph/solid", "viscosity_switch balsara eps must be > 0, got -1e-4"]),
    ("pair_style sph/solid hourglass -1\n", ["Pair sph/solid", "hourglass needs a coefficient >= 0, got -1"]),
    ("pair_style sph/solid stress_diffusion -0.1\n",
     ["Pair sph/solid", "stress_diffusion needs a coefficient >= 0, got -0.1"]),
    ("pair_style sph/solid stress_diffusion\n", ["Pair sph/solid", "keyword stress_diffusion needs"]),
    ("pair_style sph/solid hourglass\n", ["Pair sph/solid", "keyword hourglass needs"]),
    ("pair_style sph/solid momentum_correction maybe\n",
     ["Pair sph/solid", "momentum_correction 'maybe' unknown", "yes or no"]),
    ("pair_style sph/solid interface contact momentum_correction yes scheme strain sph\n"
     "pair_coeff * * rho0 1 h 0.0012 eos linear 1\nfix i all sph/solid\nrun 0\n",
     ["Pair sph/solid", "momentum_correction yes", "needs the strain estimate cspm or dsph"]),
    (GOOD_PAIR + "fix i all sph/solid\nfix dt all sph/solid/dt dtmin/ratio 2\n",
     ["Fix sph/solid/dt", "dtmin/ratio must be in [0,1)"]),
])
def test_bad_input_gives_clear_error(run_deck, lines, fragments, nprocs):
    proc = run_deck(BASE.format(style="sph") + lines, nprocs=nprocs, timeout=60)
    assert_lammps_error(proc, *fragments)


def test_wrong_atom_style(run_deck):
    proc = run_deck(BASE.format(style="atomic") + GOOD_PAIR + "fix i all sph/solid\nrun 0\n", timeout=60)
    assert_lammps_error(proc, "sph/solid", "atom_style sph")


@pytest.mark.slow
def test_bars_in_3d_match_the_1d_strain_answer_and_2d():
    # the same 1D-strain problem in 3D (periodic in y and z) and in 2D plane strain
    r3 = run_bars(BARS, 50, target="steel", dim=3, rows=3, tend=1.0)
    r2 = run_bars(BARS, 50, target="steel", dim=2, rows=4, tend=1.0)
    assert r3.velocity_error < 0.03, r3.summary()
    assert abs(r3.interface_stress / r2.interface_stress - 1) < 0.05
    assert abs(r3.energy_drift) < 1e-4


@pytest.mark.parametrize("scheme", ["sph", "dsph"])
def test_conservation_compute_in_thermo(run_deck, scheme):
    deck = "include {}\n".format(BARS) + """
compute cons all sph/solid/conservation
compute eatom all property/atom esph
thermo_style custom step c_cons[1] c_cons[7] c_cons[8]
thermo_modify format float %.17g
thermo 100
run 0
write_dump all custom first.dump id mass vx vy c_eatom modify sort id format float %.17g
run 600
write_dump all custom last.dump id mass vx vy c_eatom modify sort id format float %.17g
print "TOTAL $(c_cons[6]:%.17g) $(c_cons[8]:%.17g) $(c_cons[7]:%.17g)"
"""
    proc = run_deck(deck, variables={"n": "50", "scheme": scheme})
    assert proc.returncode == 0, proc.stdout[-3000:]
    total, err_e, err_p = (float(v) for v in [x for x in proc.stdout.splitlines() if x.startswith("TOTAL")][-1].split()[1:])

    def energy(d):
        return float(np.sum(0.5 * d["mass"] * (d["vx"] ** 2 + d["vy"] ** 2) + d["mass"] * d["c_eatom"]))

    e_first, e_last = energy(read_dump(run_deck.path("first.dump"))), energy(read_dump(run_deck.path("last.dump")))
    # the compute's total energy and its error against sums over the dumped atoms
    assert total == pytest.approx(e_last, rel=1e-12)
    assert err_e == pytest.approx((e_last - e_first) / e_first, abs=1e-12)
    assert abs(err_e) < 1e-4
    assert err_p < 1e-12       # momentum conserved to round-off


# -- momentum_correction: the corrected kernel gradient in the stress terms

CORRECTED = {"scheme": "dsph_mcorr"}


@pytest.mark.slow
@pytest.mark.mpi
def test_momentum_correction_same_on_more_ranks_and_newton_off(run_deck):
    """The corrected momentum needs each neighbour's B (forward communication):
    1 rank, 2 ranks and newton off give the same trajectories."""
    one = _dump(run_deck, "c1", 1, extra_vars=CORRECTED)
    two = _dump(run_deck, "c2", 2, extra_vars=CORRECTED)
    off = _dump(run_deck, "coff", 2, extra_vars=CORRECTED, pre="newton off\n")
    _assert_same(one, two, 1e-9)
    _assert_same(one, off, 1e-9)
    # and it is a different scheme: the bar ends and the interface feel the correction
    plain = _dump(run_deck, "c0", 1)
    assert np.max(np.abs(plain["vx"] - one["vx"])) > 1e-3


@pytest.mark.slow
def test_momentum_correction_omp_matches_plain_style(run_deck):
    plain = _dump(run_deck, "cplain", 1, extra_vars=CORRECTED)
    two = _dump(run_deck, "comp2", 1, extra_vars=CORRECTED, pre="package omp 2\nsuffix omp\n")
    _assert_same(plain, two, 1e-9)


@pytest.mark.slow
def test_momentum_correction_keeps_the_bar_answers():
    """The identical-bar exact answer (DSPH, contact interface) holds with the corrected
    momentum: inside the periodic bars B = I, so only the ends and the interface change."""
    r = run_bars(BARS, 200, target="steel", scheme="dsph_mcorr")
    assert r.stress_error < 0.02, r.summary()
    assert abs(r.striker_residual) < 0.02 * r.v, r.summary()


BLOCK = """units si
dimension 2
boundary s s p
atom_style sph
atom_modify map array
lattice sq 1.0 origin 0.5 0.5 0.0
region box block -2 14 -2 14 -0.5 0.5
create_box 1 box
region rb block 0 12 0 12 INF INF
create_atoms 1 region rb
displace_atoms all random 0.1 0.1 0 4711 units box
pair_style sph/solid energy yes scheme energy {energy} momentum_correction {corr}
pair_coeff 1 1 rho0 1.0 h 1.3 eos linear 1.0 strength elastic 0.5
mass 1 1.0
set group all sph/rho 1.0
set group all sph/e 0.0
velocity all create 1e-3 4928 dist gaussian mom yes rot yes
fix integrate all sph/solid
timestep 0.02
compute cons all sph/solid/conservation
thermo_style custom step c_cons[8] c_cons[1] c_cons[2]
thermo_modify format float %.17g
run 400
print "RESULT $(c_cons[8]:%.17g) $(c_cons[1]:%.17g) $(c_cons[2]:%.17g)"
"""


# the same block in two types (halves) with CSPM estimates: L sums over both types
BLOCK2 = BLOCK.replace("create_box 1 box", "create_box 2 box").replace(
    "create_atoms 1 region rb\n", "create_atoms 1 region rb\nregion rr block 6 12 0 12 INF INF\nset region rr type 2\n").replace(
    "pair_coeff 1 1 rho0 1.0 h 1.3 eos linear 1.0 strength elastic 0.5\n",
    "pair_coeff * * rho0 1.0 h 1.3 eos linear 1.0 strength elastic 0.5\n").replace(
    "momentum_correction {corr}", "momentum_correction {corr} interface paper scheme density cspm scheme strain cspm").replace(
    "mass 1 1.0", "mass * 1.0")


def _block(run_deck, energy, corr, deck=BLOCK):
    return _result_numbers(run_deck(deck.format(energy=energy, corr=corr),
                                    name=f"in.block-{energy}-{corr}-{len(deck)}"))


@pytest.mark.slow
def test_momentum_correction_does_the_work_of_the_corrected_strain_rate(run_deck):
    """A free, disordered elastic block with random velocities, no viscosity.  The
    energy equation in the DSPH form, de/dt = sigma : L / rho with the DSPH L, is
    conserved with the forces only when the momentum uses the same corrected gradient:
    K + sum m e drifts by 15 % without momentum_correction (measured 0.154) and by
    time-step error with it.  With the correction the pair-sum (SPH-form) energy rate
    is the same number at a force evaluation: sum_i V_i sigma_i : L_i is the work of
    the pair forces (net power sum f.v + sum m de/dt = 0, checked at step 0; in a run
    the two forms book it at different stages of the leapfrog, so only their
    conservation is compared)."""
    plain = _block(run_deck, "dsph", "no")
    corr = _block(run_deck, "dsph", "yes")
    corr_sph = _block(run_deck, "sph", "yes")
    assert abs(plain[0]) > 0.05
    assert abs(corr[0]) < 1e-3
    assert abs(corr_sph[0]) < 1e-3
    power = BLOCK.replace("set group all sph/rho 1.0\n", "variable rr atom 1.0+0.01*random(-1,1,8123)\n"
                          "set group all sph/rho v_rr\n").replace("run 400\n", "compute de all property/atom desph\n"
                          "variable pw atom fx*vx+fy*vy+mass*c_de\nvariable pa atom abs(fx*vx+fy*vy)\n"
                          "compute pw all reduce sum v_pw v_pa\nrun 0\n").replace(
        "$(c_cons[8]:%.17g) $(c_cons[1]:%.17g) $(c_cons[2]:%.17g)", "$(c_pw[1]:%.17g) $(c_pw[2]:%.17g) 0")
    for energy in ("dsph", "sph"):
        net, scale, _ = _block(run_deck, energy, "yes", power)
        assert abs(net) < 1e-10 * scale, (energy, net, scale)
    # with the artificial stress (an extra pair force) the SPH form includes its work
    corr_as = _block(run_deck, "sph", "yes artificial_stress 0.3 4 1.0")
    assert abs(corr_as[0]) < 1e-3
    # CSPM across a type interface (no clamp: interface paper): the cross-type pairs are
    # in CSPM's L, so they take the corrected gradient too
    cspm_plain = _block(run_deck, "cspm", "no", BLOCK2)
    cspm_corr = _block(run_deck, "cspm", "yes", BLOCK2)
    assert abs(cspm_plain[0]) > 0.05
    assert abs(cspm_corr[0]) < 1e-3
    # linear momentum stays zero (the pair force is antisymmetric), relative to m v ~ 1e-3 * 144
    assert abs(corr[1]) < 1e-12 and abs(corr[2]) < 1e-12


# two free, disordered elastic blocks (types 1, 2) 1.5 spacings apart, so that the
# atoms of the facing surfaces (corners included) have neighbours on the other side,
# moving apart with random velocities (linear EOS K = 1, G = 0.5); E_el is the strain
# energy of the stress state, sum V (p^2 / 2K + sigma_vm^2 / 6G)
TWO_BLOCKS = """units si
dimension 2
boundary s s p
atom_style sph
atom_modify map array
lattice sq 1.0 origin 0.5 0.5 0.0
region box block -2 22 -2 14 -0.5 0.5
create_box 2 box
region r1 block 0 9 0 12 INF INF
region r2 block 10.5 19.5 0 12 INF INF
create_atoms 1 region r1
create_atoms 2 region r2
displace_atoms all random 0.1 0.1 0 4711 units box
pair_style sph/solid energy yes 
pair_coeff * * rho0 1.0 h 1.3 eos linear 1.0 strength elastic 0.5
mass * 1.0
set group all sph/rho 1.0
set group all sph/e 0.0
group b1 type 1
group b2 type 2
variable vx atom 0.003*(2*(type-1.5))+0.002*random(-1,1,811)
variable vy atom 0.002*random(-1,1,812)
velocity all set v_vx v_vy 0 units box
fix integrate all sph/solid
timestep 0.02
compute cons all sph/solid/conservation
compute s all sph/solid/atom pressure von_mises
compute r all property/atom rho
variable eel atom mass/c_r*(c_s[1]^2/2.0+c_s[2]^2/(6*0.5))
compute eel all reduce sum v_eel
thermo_style custom step c_cons[8] c_cons[4] c_cons[5] c_eel
thermo_modify format float %.10g
thermo 100
run 400
print "RESULT $(c_cons[5]:%.17g) $(c_eel:%.17g) $(c_cons[8]:%.17g)"
"""


def test_riemann_deviatoric_rate_pairs_with_the_forces_next_to_the_other_body(run_deck):
    """The stress a step loads must be the one whose work the forces book: the internal
    energy (the pair work, SPH energy form) equals the strain energy of the stress state.
    Measured after 400 steps: U / E_el - 1 = -1.2e-3 (the same at dt / 2 and at half the
    amplitude); with the unbounded same-side inverse in the deviatoric rate (the code
    before) -1.35e-2, the rate of the edge and corner atoms next to the gap being up to
    1/s times the one the corrected force pairs with."""
    u, e_el, drift = _result_numbers(run_deck(TWO_BLOCKS, name="in.two-blocks"))
    assert u > 1e-4                       # the blocks vibrate: K turned into strain energy
    assert abs(u / e_el - 1.0) < 5e-3, (u, e_el)
    assert abs(drift) < 1e-4, drift       # K + U


# a free disordered block whose velocity is v = G x (+ noise): at the set-up force
# evaluation the stress is 0 (rho = rho0, S = 0), so each atom's de/dt is the heat of the
# viscosity terms alone
HG_BLOCK = """
set group all sph/rho 1.0
set group all sph/e 0.0
variable vx atom -0.010*x+0.004*y+{noise}*random(-1,1,811)
variable vy atom -0.002*x+0.006*y+{noise}*random(-1,1,812)
velocity all set v_vx v_vy 0 units box
fix integrate all sph/solid
compute de all property/atom desph
variable heat atom mass*c_de
variable pw atom fx*vx+fy*vy+mass*c_de
variable pa atom abs(fx*vx+fy*vy)+abs(mass*c_de)
compute hin inner reduce sum v_heat
compute pw all reduce sum v_pw v_pa
run 0
print "RESULT $(c_hin:%.17g) $(c_pw[1]:%.17g) $(c_pw[2]:%.17g)"
"""


def _hg_block(run_deck, keywords, noise):
    deck = _lj_block(20, "0.1", "5.5 14.5 5.5 14.5", f"pair_style sph/solid energy yes {keywords}")
    return _result_numbers(run_deck(deck + HG_BLOCK.format(noise=noise),
                                    name=f"in.hg-{abs(hash((keywords, noise)))}"))


def test_limited_viscosity_spares_linear_fields_and_conserves_energy(run_deck):
    """viscosity_reconstruction yes: Monaghan's viscosity on the limited reconstructed
    jump.  The corrected gradient is exact for a linear field, so the reconstruction
    explains the whole jump of every interior pair and no heat is made there, while the
    plain viscosity heats the same atoms; noise on the velocities is damped (heat > 0);
    the forces do exactly the work booked as heat."""
    av = "viscosity 1.0 0 0.1"
    lim_lin = _hg_block(run_deck, av + " viscosity_reconstruction yes", 0.0)
    av_lin = _hg_block(run_deck, av, 0.0)
    lim_noise = _hg_block(run_deck, av + " viscosity_reconstruction yes", 1e-3)
    assert av_lin[0] > 1e-3, av_lin
    assert abs(lim_lin[0]) < 1e-12 * av_lin[0], (lim_lin, av_lin)
    assert lim_noise[0] > 1e-6, lim_noise
    for net, scale, name in ((lim_lin[1], lim_lin[2], "linear"), (lim_noise[1], lim_noise[2], "noise")):
        assert abs(net) < 1e-10 * scale, (name, net, scale)


def test_hourglass_viscosity_spares_linear_fields_and_conserves_energy(run_deck):
    """hourglass a: a viscosity on v_ij - (L_i + L_j) x_ij / 2 of same-side pairs.  A
    linear velocity field (compression, shear and rotation) gives it nothing to act on:
    away from the block's edges (where the bounded B scales L down) the heat is 0 to
    round-off, while Monaghan's viscosity of the same coefficient heats the same atoms.
    With noise on the velocities it dissipates (heat > 0).  In every case the pair
    forces do exactly the work booked as heat: sum f.v + sum m de/dt = 0."""
    hg_lin = _hg_block(run_deck, "hourglass 1.0", 0.0)
    av_lin = _hg_block(run_deck, "viscosity 1.0 0 0.1", 0.0)
    hg_noise = _hg_block(run_deck, "hourglass 1.0", 1e-3)
    # measured: interior heat 4.2e-3 (Monaghan), -9.6e-20 (hourglass), 4.9e-5 (hourglass,
    # noise 1e-3); net power <= 3e-20 against a power scale of 1e-3 .. 6e-2
    assert av_lin[0] > 1e-3, av_lin
    assert abs(hg_lin[0]) < 1e-14 * av_lin[0], (hg_lin, av_lin)
    assert hg_noise[0] > 1e-6, hg_noise
    for net, scale, name in ((hg_lin[1], hg_lin[2], "linear"), (hg_noise[1], hg_noise[2], "noise")):
        assert abs(net) < 1e-10 * scale, (name, net, scale)


@pytest.mark.slow
@pytest.mark.mpi
@pytest.mark.parametrize("scheme,pairx", [("dsph", "hourglass 0.5"), ("dsph_contact", "hourglass 0.5"),
                                          ("dsph", "density interface_summation"),
                                          ("dsph", "viscosity 0.6 0.6 0.1 viscosity_reconstruction yes"),
                                          ("dsph", "stress_diffusion 0.1"),
                                          ("dsph", "viscosity_switch balsara")])
def test_hourglass_and_interface_summation_same_on_more_ranks_newton_off_and_threads(run_deck, scheme, pairx):
    """The hourglass term needs each neighbour's L (forward communication, with B for the
    default's corrected force, alone for the contact interface), the interface summation
    the foreign neighbours' volumes: 1 rank, 2 ranks, newton off and the OMP variant give
    the same trajectories, and the option does act."""
    hg = {"scheme": scheme, "pairx": pairx}
    tag = f"{scheme}{len(pairx)}"
    one = _dump(run_deck, f"hg1{tag}", 1, extra_vars=hg)
    two = _dump(run_deck, f"hg2{tag}", 2, extra_vars=hg)
    off = _dump(run_deck, f"hgoff{tag}", 2, extra_vars=hg, pre="newton off\n")
    omp = _dump(run_deck, f"hgomp{tag}", 1, extra_vars=hg, pre="package omp 2\nsuffix omp\n")
    for other in (two, off, omp):
        _assert_same(one, other, 1e-9)
    plain = _dump(run_deck, f"hg0{tag}", 1, extra_vars={"scheme": scheme})
    assert np.max(np.abs(plain["vx"] - one["vx"])) > 1e-4


# two bodies at rest on one square lattice, densities 1 and 3 (masses 1 and 3 per site):
# the density of the first force evaluation (run 0) from the kernel sums
TWO_DENSITIES = """
units lj
dimension 2
boundary p p p
atom_style sph
atom_modify map array
lattice sq 1.0
region box block 0 20 0 6 -0.5 0.5
create_box 2 box
create_atoms 1 box
region right block 10 20 INF INF INF INF
set region right type 2
pair_style sph/solid {keywords}
pair_coeff 1 1 rho0 1.0 h 1.3 eos linear 1.0
pair_coeff 2 2 rho0 3.0 h 1.3 eos linear 1.0
mass 1 1.0
mass 2 3.0
set type 1 sph/rho 1.0
set type 2 sph/rho 3.0
fix integrate all sph/solid
compute rho all property/atom rho
run 0
write_dump all custom rho.dump id type x c_rho modify sort id format float %.17g
"""


def test_interface_summation_keeps_each_side_its_own_density(run_deck):
    """density interface_summation: a neighbour of the other body counts with its volume
    filled with the atom's own density.  At rest on one lattice every atom of a body then
    gets the density of that body's interior, up to the lattice sum S = sum V W (the
    relative spread is f (S - 1)/(1 - f), f the foreign volume fraction; measured 1.7e-5,
    the level -5.3e-5), where the SPH sum smears the 1:3 jump over the kernel (interface
    atoms +47 % and -16 % off).  Inside a body it is the SPH sum."""
    out = {}
    for name, kw in (("iface", "density interface_summation"), ("sph", "density summation scheme density sph")):
        proc = run_deck(TWO_DENSITIES.format(keywords=kw), name=f"in.twod-{name}")
        assert proc.returncode == 0, proc.stdout[-3000:]
        out[name] = read_dump(run_deck.path("rho.dump"))
    a, b = out["iface"], out["sph"]
    for t, rho0 in ((1, 1.0), (2, 3.0)):
        m = a["type"] == t
        spread = np.max(a["c_rho"][m]) / np.min(a["c_rho"][m]) - 1.0
        assert spread < 1e-4, (t, spread)
        assert abs(np.median(a["c_rho"][m]) / rho0 - 1.0) < 1e-3
        # far from both interfaces (x = 0|20 periodic and x = 10) it is the SPH sum
        far = m & (np.abs(a["x"] - (5.0 if t == 1 else 15.0)) < 1.5)
        assert np.allclose(a["c_rho"][far], b["c_rho"][far], rtol=1e-13)
        smeared = np.max(np.abs(b["c_rho"][m] / rho0 - 1.0))
        assert smeared > 0.1, (t, smeared)


# a free elastic block in simple shear, v = (gamma y, 0): isochoric, no pressure work, so
# that what the internal energy takes in the first steps is the viscosity's heat
SHEAR_BLOCK = """
units si
dimension 2
boundary s s p
atom_style sph
atom_modify map array
comm_modify vel yes
lattice sq 1.0e-3 origin 0.5 0.5 0.0
region box block 0 30 0 12 -0.5 0.5
create_box 1 box
create_atoms 1 box
mass 1 $(7850*1.0e-6)
set type 1 sph/rho 7850
pair_style sph/solid energy yes viscosity 1.0 1.0 0.1 {keywords}
pair_coeff 1 1 rho0 7850 h 1.2e-3 eos linear 4600 strength elastic 80e9
variable vx atom 200.0*(y-6.0e-3)
velocity all set v_vx 0 0
fix integrate all sph/solid
compute cons all sph/solid/conservation
timestep 1.0e-8
thermo_style custom step c_cons[4] c_cons[5] c_cons[6]
thermo_modify format float %.15g
run 20
print "SHEAR K $(c_cons[4]:%.15g) U $(c_cons[5]:%.15g) E $(c_cons[6]:%.15g)"
"""


def _shear_energy(run_deck, keywords: str) -> tuple[float, float, float]:
    proc = run_deck(SHEAR_BLOCK.format(keywords=keywords), name=f"in.shear{len(keywords)}", timeout=120)
    assert proc.returncode == 0, proc.stdout[-3000:]
    line = [x for x in proc.stdout.splitlines() if x.startswith("SHEAR ")][-1].split()
    return float(line[2]), float(line[4]), float(line[6])


def test_viscosity_switches_spare_simple_shear(run_deck):
    """In simple shear (isochoric, rotational) Monaghan's constant-alpha viscosity acts on
    every approaching pair and heats the block; the compression and Balsara switches
    (L exact for a linear field with the corrected estimate: div v = 0) leave it out. The
    elastic shear work is the same in all three, so U differs by the viscous heat alone,
    and K + U is kept to round-off in all three."""
    k0 = 0.5 * 7850 * 1.0e-6 * sum((200.0 * ((j + 0.5) * 1e-3 - 6e-3)) ** 2 for j in range(12)) * 30
    _, u_none, e_none = _shear_energy(run_deck, "")
    _, u_comp, e_comp = _shear_energy(run_deck, "viscosity_switch compression")
    _, u_bals, e_bals = _shear_energy(run_deck, "viscosity_switch balsara")
    for e in (e_none, e_comp, e_bals):
        assert abs(e - k0) < 1e-10 * k0, (e, k0)
    heat = u_none - u_comp
    assert heat > 1e-6 * k0, (u_none, u_comp, k0)    # the constant alpha heats the shear
    # the switches differ from each other by far less than the heat they leave out
    assert abs(u_bals - u_comp) < 1e-3 * heat, (u_bals, u_comp, heat)
