"""The pair-work energy of fix sph/solid (doc/fix_sph_solid.rst, "Energy"): with the
SPH energy form the internal energy takes exactly the work the kicks of the leapfrog
give to the kinetic energy, so that K + sum m e of a closed system is conserved to
round-off at every step, at any time step, on any number of ranks, newton on or off.
Work done by another force (here a body force) goes to K alone.

Before (the pair work booked at the predicted velocity v + dt a) the degenerate
farside set-up drifted by 8.4e-3 at CFL 0.3 and 1.1e-3 at CFL 0.15, the spinning
disk by 4.4e-8."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import example

DEGENERATE = example("degenerate", "in.degenerate")
BARS = example("bars", "in.bars")


def _history(path: str) -> np.ndarray:
    return np.loadtxt(path)


@pytest.mark.parametrize("cfl", ["0.3", "0.9"])
def test_farside_contact_keeps_energy_to_round_off(run_deck, cfl):
    """One particle driven into six of another material: a stiff contact with the
    time step changing every step; the energy error is round-off at CFL 0.3 and 0.9."""
    proc = run_deck(f"include {DEGENERATE}\n",
                    variables={"config": "farside", "cfl": cfl, "nsteps": "200",
                               "out": run_deck.path("out")})
    assert proc.returncode == 0, proc.stdout[-3000:]
    h = _history(run_deck.path("out/history.txt"))
    # the collision happened: the internal energy took a share of the kinetic one
    assert h[:, 6].max() > 0.05 * h[0, 5], h[:, 5:7].max(axis=0)
    assert np.abs(h[:, 2]).max() < 1e-12, np.abs(h[:, 2]).max()


BARS_ENERGY = """
compute cons all sph/solid/conservation
fix eh all ave/time 1 1 1 c_cons[6] c_cons[5] file {out} format " %.16g"
run ${{nsteps}}
"""


@pytest.mark.parametrize("nprocs,newton", [(1, "on"), (2, "on"), (2, "off")])
def test_bar_impact_energy_on_ranks_and_newton(run_deck, nprocs, newton):
    """Steel striker onto aluminium (the riemann interface, viscosity): the ghosts'
    part of the final kick's pair work is summed onto the owners with newton on, and
    computed on both ranks with newton off; either way K + sum m e is kept."""
    out = run_deck.path("e.txt")
    deck = f"newton {newton}\ninclude {BARS}\n" + BARS_ENERGY.format(out=out)
    proc = run_deck(deck, nprocs=nprocs,
                    variables={"n": "40", "target": "aluminium", "tend": "1.0", "cfl": "0.3"})
    assert proc.returncode == 0, proc.stdout[-3000:]
    e = _history(out)
    total, internal = e[:, 1], e[:, 2]
    assert internal.max() > 0.1 * total[0]    # a real impact: much of K went into e
    assert np.abs(total / total[0] - 1.0).max() < 1e-12, np.abs(total / total[0] - 1.0).max()


FREE_FALL = """
units si
dimension 2
boundary f f p
atom_style sph
atom_modify map array
region box block -0.01 0.01 -1 0.01 -0.0005 0.0005 units box
create_box 1 box
lattice sq 0.001
region blk block -0.003 0.003 0 0.004 INF INF units box
create_atoms 1 region blk
mass * 1e-3
set group all sph/rho 1000
pair_style sph/solid viscosity 0.6 0.6 0.1 energy yes
pair_coeff 1 1 rho0 1000 h 0.0012 eos linear 100 strength elastic 1e6
fix integrate all sph/solid
fix g all addforce 0 -1.0 0
fix dt all sph/solid/dt cfl 0.3
compute cons all sph/solid/conservation
variable ke equal c_cons[4]
variable ie equal c_cons[5]
variable yc equal xcm(all,y)
fix eh all ave/time 1 1 1 v_ke v_ie v_yc file {out} format " %.16g"
run 2000
"""


def test_body_force_work_goes_to_kinetic_energy(run_deck):
    """A free block under a body force (1 N on each 1 g particle): no stress, so
    its internal energy stays 0 up to the reversible half-kick term
    dt^2/8 |F|^2/m^2 (1e-13 J here), while K grows by the work m g dy; a final kick
    that booked its own acceleration into e would drift by dt g^2 t / 2 per unit mass."""
    out = run_deck.path("e.txt")
    proc = run_deck(FREE_FALL.format(out=out))
    assert proc.returncode == 0, proc.stdout[-3000:]
    h = _history(out)
    natoms = 35
    work = natoms * 1.0 * (h[0, 3] - h[-1, 3])
    assert h[-1, 1] == pytest.approx(work, rel=1e-9)
    assert work > 1e-6
    assert np.abs(h[:, 2]).max() < 1e-6 * h[-1, 1], (np.abs(h[:, 2]).max(), h[-1, 1])


TAYLOR = example("taylor-bar", "in.taylor-bar")


def _taylor_balance(run_deck, cfl: str) -> float:
    proc = run_deck(f"include {TAYLOR}\n", timeout=300,
                    variables={"dx": "0.001524", "cfl": cfl, "out": run_deck.path(f"out{cfl}")})
    assert proc.returncode == 0, proc.stdout[-3000:]
    line = [x for x in proc.stdout.splitlines() if x.startswith("TAYLOR_FINAL")][-1]
    return float(line.split(" ebal ")[1].split()[0])


@pytest.mark.slow
def test_taylor_bar_energy_balance_with_friction(run_deck):
    """The Taylor bar on the friction anvil (copper, 190 m/s, D0/dx = 5): K + sum m e +
    the wall's spring energy + the friction work, against K0, once the rod is at rest.
    fix sph/solid/wall books the friction's work at the full-step velocity, like the
    pair work; at the step's v_half (before) the balance was off by O(dt), -2.9e-4 /
    -1.5e-4 at CFL 0.3 / 0.15 (D0/dx = 8), now 1.7e-5 / 3.6e-6."""
    coarse = _taylor_balance(run_deck, "0.3")
    fine = _taylor_balance(run_deck, "0.15")
    assert abs(coarse) < 5e-5, coarse
    assert abs(fine) < 0.6 * abs(coarse), (coarse, fine)
