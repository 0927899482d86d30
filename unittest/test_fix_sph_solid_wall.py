"""fix sph/solid/wall: the penalty wall with Coulomb friction against the exact answer of
a block sliding on it: pressed onto the wall by a body force m g and moving at v0
along it, the block decelerates at mu g and stops at t = v0 / (mu g); the friction
dissipates its kinetic energy; without friction it slides on at v0."""

from __future__ import annotations

import re

import numpy as np
import pytest

from conftest import assert_lammps_error

SLIDE = """units si
dimension 3
boundary p p f
atom_style sph
atom_modify map array
lattice sc 0.001 origin 0.5 0.5 0.5
region box block 0 6 0 6 0 4
create_box 1 box
region blk block 0 6 0 6 0 3
create_atoms 1 region blk
mass 1 1e-6
set group all sph/rho 1000
pair_style sph/solid viscosity 0.5 0.5 0.1
pair_coeff 1 1 rho0 1000 h 0.0013 eos linear 100 strength elastic 1e6
fix integrate all sph/solid
# weight: g = 1000 m/s^2 on every atom
fix g all addforce 0 0 -1e-3
fix wall all sph/solid/wall zlo 0.0 stiffness 20 cutoff 0.0005 friction {mu}
compute vx all reduce ave vx
variable ke equal 0.5*mass[1]*count(all)*c_vx^2
timestep 2e-6
run 1500
velocity all set 1.0 0 0 sum yes units box
thermo 25
thermo_style custom step time c_vx f_wall[2] f_wall[3]
thermo_modify format float %.12g
run 6500
"""


def _history(stdout: str) -> np.ndarray:
    block = stdout.split("Step          Time")[-1]
    rows = [line.split() for line in block.splitlines()[1:]]
    return np.array([[float(x) for x in r] for r in rows if len(r) == 5 and re.match(r"^\d+$", r[0])])


@pytest.mark.slow
@pytest.mark.parametrize("mu", [0.1, 0.2])
def test_sliding_block_stops_at_v0_over_mu_g(run_deck, mu):
    proc = run_deck(SLIDE.format(mu=mu), timeout=120)
    assert proc.returncode == 0, proc.stdout[-2000:]
    h = _history(proc.stdout)
    t = h[:, 1] - h[0, 1]
    v = h[:, 2]
    t_stop_exact = 1.0 / (mu * 1000.0)
    assert np.any(np.abs(v) < 0.01), v[-5:]
    stopped = t[np.argmax(np.abs(v) < 0.01)]
    assert abs(stopped / t_stop_exact - 1.0) < 0.1, (stopped, t_stop_exact)
    # the mean deceleration before the stop is mu g (the normal force oscillates as the
    # block settles on the penalty spring; its mean is the weight)
    moving = t < 0.8 * t_stop_exact
    slope = np.polyfit(t[moving], v[moving], 1)[0]
    assert abs(-slope / (mu * 1000.0) - 1.0) < 0.1, slope
    # the kinetic energy 1/2 M v0^2 (M = 108 atoms of 1e-6 kg) went into friction work
    assert abs(h[-1, 3] / (0.5 * 108e-6 * 1.0) - 1.0) < 0.02, h[-1, 3]


@pytest.mark.slow
def test_frictionless_block_slides_on(run_deck):
    proc = run_deck(SLIDE.format(mu=0.0), timeout=120)
    assert proc.returncode == 0, proc.stdout[-2000:]
    h = _history(proc.stdout)
    assert np.all(np.abs(h[:, 2] - 1.0) < 1e-6)
    assert h[-1, 3] == 0.0


@pytest.mark.parametrize("args,fragments", [
    ("wlo 0 stiffness 1 cutoff 1", ["Fix sph/solid/wall", "face 'wlo' unknown"]),
    ("zlo 0 stiffness -1 cutoff 1", ["Fix sph/solid/wall", "stiffness must be > 0", "-1"]),
    ("zlo 0 stiffness 1 cutoff 1 friction -0.1", ["Fix sph/solid/wall", "friction", ">= 0"]),
    ("zlo 0 stiffness 1", ["Fix sph/solid/wall", "stiffness K (or stiffness/mass k) and cutoff delta"]),
    ("zlo 0 stiffness 1 stiffness/mass 1 cutoff 1", ["Fix sph/solid/wall", "one of stiffness and stiffness/mass"]),
    ("zlo 0 stiffness/mass 0 cutoff 1", ["Fix sph/solid/wall", "stiffness/mass must be > 0", "0"]),
])
def test_bad_input(run_deck, args, fragments):
    deck = SLIDE.format(mu=0.1).replace("fix wall all sph/solid/wall zlo 0.0 stiffness 20 cutoff 0.0005 friction 0.1",
                                        f"fix wall all sph/solid/wall {args}")
    assert_lammps_error(run_deck(deck, timeout=60), *fragments)


def test_stiffness_per_mass_is_the_spring_times_the_mass(run_deck):
    """stiffness/mass k on atoms of mass m is the wall of stiffness K = k m: the same
    sliding history to round-off (the block's atoms have m = 1e-6 kg)."""
    k_wall = SLIDE.format(mu=0.1).replace("run 6500", "run 500")
    per_mass = k_wall.replace("stiffness 20 cutoff", "stiffness/mass 2e7 cutoff")
    a, b = run_deck(k_wall, name="in.k"), run_deck(per_mass, name="in.kpm")
    assert a.returncode == 0 and b.returncode == 0, (a.stdout[-2000:], b.stdout[-2000:])
    ha, hb = _history(a.stdout), _history(b.stdout)
    assert ha.shape == hb.shape and np.allclose(ha, hb, rtol=1e-12, atol=0.0), (ha[-1], hb[-1])
