"""Plasticity that the time step does not change: every stress the forces see lies on or
inside the yield surface of its state, and a plastic problem converges in dt.

The Taylor bar (examples/taylor-bar, copper at 190 m/s, Johnson-Cook) is the plastic
problem: a coarse rod (D0/dx = 6, 640 particles) takes a few seconds.  Before the
return was part of the predictor, the forces saw sigma_vm up to ~4 Y and L_f moved by
3 % between CFL 0.3 and 0.15 (measured at D0/dx = 8: 19.31 / 18.73 mm)."""

from __future__ import annotations

import re
from typing import Dict

import pytest

from conftest import example

TAYLOR = example("taylor-bar", "in.taylor-bar")


def _lines(stdout: str, tag: str) -> list[Dict[str, float]]:
    out = []
    for line in re.findall(rf"^{tag} (.*)$", stdout, re.M):
        tokens = line.split()
        out.append({k: float(v) for k, v in zip(tokens[::2], tokens[1::2])})
    return out


def _taylor(run_deck, **variables: str) -> tuple[Dict[str, float], float]:
    v = {"material": "copper", "V": "190", "dx": f"{7.62e-3 / 6:.8g}", "out": "out"}
    v.update(variables)
    proc = run_deck(f"include {TAYLOR}\n", variables=v, timeout=600)
    assert proc.returncode == 0, proc.stdout[-3000:]
    rest = _lines(proc.stdout, "TAYLOR_REST")
    final = _lines(proc.stdout, "TAYLOR_FINAL")
    assert rest and final, proc.stdout[-2000:]
    ratio = max(rest[-1]["yield_ratio"], final[-1]["yield_ratio"])
    return final[-1], ratio


@pytest.mark.slow
@pytest.mark.parametrize("material_options", ["", "strain_rate total temperature internal_energy"])
def test_forces_see_only_stresses_on_or_inside_the_yield_surface(run_deck, material_options):
    # max sigma_vm / Y over the plastic atoms at every force evaluation of the run
    # (fix sph/solid's global vector, element 2): on the surface while the rod flows
    final, ratio = _taylor(run_deck, **({"matx": material_options} if material_options else {}))
    assert final["epmax"] > 0.5                   # the rod has yielded
    assert 0.999 < ratio <= 1.0 + 1e-12, ratio


@pytest.mark.slow
def test_taylor_length_converges_in_the_time_step(run_deck):
    # the same run at CFL 0.3 and 0.15: the final length and face diameter agree to
    # 0.3 % (a dt-dependent over-stress would make the rod longer at the larger step)
    a, _ = _taylor(run_deck, cfl="0.3")
    b, _ = _taylor(run_deck, cfl="0.15")
    assert abs(a["length"] / b["length"] - 1.0) < 3e-3, (a["length"], b["length"])
    assert abs(a["diam"] / b["diam"] - 1.0) < 1e-2, (a["diam"], b["diam"])


def test_named_outputs_match_the_default_columns(run_deck):
    # compute sph/solid/atom by name gives the same numbers as the legacy columns
    deck = (f"variable tmax index 2e-6\ninclude {TAYLOR}\n"
            "compute named all sph/solid/atom von_mises epsp stress/zz yield_ratio\n"
            "run 0\n"
            "variable d1 atom abs(c_named[1]-c_solid[8])\nvariable d2 atom abs(c_named[2]-c_solid[9])\n"
            "variable d3 atom abs(c_named[3]-c_solid[4])\n"
            "compute m all reduce max v_d1 v_d2 v_d3 c_named[4] c_named[2]\n"
            "thermo_style custom step c_m[1] c_m[2] c_m[3] c_m[4] c_m[5]\nthermo_modify format float %.17g\nrun 0\n")
    proc = run_deck(deck, variables={"dx": f"{7.62e-3 / 5:.8g}", "out": "out", "tmax": "2e-6"}, timeout=300)
    assert proc.returncode == 0, proc.stdout[-2000:]
    row = [line.split() for line in proc.stdout.splitlines() if line.strip().startswith("0 ") or
           (line.split() and line.split()[0].isdigit() and len(line.split()) == 6)][-1]
    d1, d2, d3, ratio, epmax = map(float, row[1:])
    assert d1 == 0.0 and d2 == 0.0 and d3 == 0.0
    assert epmax > 0.0 and 0.99 < ratio <= 1.0 + 1e-12


def test_unknown_output_is_an_error(run_deck):
    from conftest import assert_lammps_error
    deck = (f"variable tmax index 1e-7\ninclude {TAYLOR}\ncompute bad all sph/solid/atom stress/qq\n")
    proc = run_deck(deck, variables={"dx": f"{7.62e-3 / 5:.8g}", "out": "out"}, timeout=120)
    assert_lammps_error(proc, "Compute sph/solid/atom", "unknown output 'stress/qq'")
