"""Taylor bar (examples/taylor-bar): the failure path of the runner and the deck's rod (the
coarse 3D run with robust physics is the quick report's, test_report.py::test_coarse_copper_190_dsph).

The bands of that test were measured (examples/taylor-bar/README.md): copper at 190 m/s, DSPH,
n = 6 particles across the diameter (640 particles, 5 s on one rank) gives L_f = 19.34 mm
(experiment 16.21; 18.64 at n = 12), D_f = 14.10 mm (experiment 13.56, D0 = 7.62), the
run ends at 61 us (at rest, K < 1 % K0, at 51 us, + 10 us) with an energy balance
(K + U + E_wall - K0)/K0 of 1.6e-3 (8.5e-4 at n = 12).  The balance measures the
wall: with a 16x stiffer penalty wall (-var kw 4) this run gives 3.0e-2, about the error
of the former fix wall/reflect, and this test fails.
"""

from __future__ import annotations

import math

import pytest

from lammps_dsph.session import run_lmp
from lammps_dsph.verify.taylor import table
from lammps_dsph.verify.taylor_runs import (
    CASES,
    D0_MM,
    L0_MM,
    Shot,
    TaylorRun,
    parse_final,
    run_case,
    spacing,
    taylor_dir,
)


def test_failed_run_is_reported_not_raised(tmp_path):
    bad = Shot("bad", "unobtanium", 190.0, 16.21, 13.56)
    run = run_case(bad, "dsph", 6, tmp_path)
    assert not run.completed
    assert run.error
    assert math.isnan(run.length)
    CASES["bad"] = bad
    try:
        text = "\n".join(table([run]))
    finally:
        del CASES["bad"]
    assert "FAILED" in text


def test_parse_final_line():
    out = "x\nTAYLOR_FINAL time 6.2e-05 step 820 length 0.0193 diam 0.0135 kerel 0.001 ebal 0.0012 natoms 1404\n"
    values = parse_final(out)
    assert values["step"] == 820 and values["natoms"] == 1404
    assert math.isclose(values["length"], 0.0193)
    assert parse_final("no result") == {}
    assert TaylorRun("cu-190", "dsph", 6, 1.27, length=17.831).length_error(CASES["cu-190"]) > 0.09


@pytest.mark.parametrize("n", [8, 10, 12, 16, 24, 32])
def test_deck_builds_the_nominal_rod(n, tmp_path):
    """The deck's rod at about n particles across: the lattice's layers span L0 (L0/dx
    whole, the spacing the job picks) and the mass is the rod's rho0 pi R^2 L0, whatever
    the lattice's cross-section (the former deck: L0 25.72 / 25.15 / 25.40 / 25.24 mm at
    n = 8 / 10 / 12 / 16 and the mass off by up to 5 %)."""
    dx = spacing(n)
    assert abs(L0_MM / (dx * 1e3) - round(L0_MM / (dx * 1e3))) < 1e-9
    assert abs(D0_MM / (dx * 1e3) - n) < 0.1 * n
    proc = run_lmp(str(taylor_dir() / "in.taylor-bar"), variables={"setup_only": 1, "dx": f"{dx:.12g}"},
                   cwd=str(tmp_path), timeout=120)
    assert proc.returncode == 0, proc.stdout[-2000:]
    line = [x for x in proc.stdout.splitlines() if x.startswith("TAYLOR_SETUP")][-1].split()
    got = dict(zip(line[1::2], map(float, line[2::2])))
    length, mass = got["length"], got["mass"]
    nominal_mass = 8960.0 * math.pi * (D0_MM * 0.5e-3) ** 2 * L0_MM * 1e-3
    assert abs(length - L0_MM * 1e-3) < 1e-9, length
    assert abs(mass - nominal_mass) < 1e-9 * nominal_mass, (mass, nominal_mass)
    assert "WARNING" not in proc.stdout
