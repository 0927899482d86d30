"""pair_style sph/solid axisymmetric yes (r-z) against answers that do not come from the
code: the homologous radial expansion (the continuity update's discrete answer), a
uniform stress (no force), the breathing mode of a long elastic cylinder (the root of
its Bessel-function frequency equation); conservation with axis conservative; 1 and 2
ranks, newton on/off and restart; clear errors on bad input."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import assert_lammps_error, example, read_dump
from lammps_dsph.verify.rz_exact import ElasticCylinder, breathing_mode, midpoint_homologous_density

BREATHING = example("axisymmetric", "in.breathing")
HOMOLOGOUS = example("axisymmetric", "in.homologous")
# the deck's steel: c0 = 4496.7 m/s (bulk), G = 77.52 GPa, rho0 = 7850
RHO0, C0, G, R = 7850.0, 4496.7, 7.752e10, 0.01
CYLINDER = ElasticCylinder(radius=R, rho=RHO0, lam=RHO0 * C0**2 - 2.0 * G / 3.0, mu=G)


def _thermo(stdout: str) -> np.ndarray:
    rows, on = [], False
    for line in stdout.splitlines():
        words = line.split()
        if words[:2] == ["Step", "Time"]:
            on = True
        elif on and words and words[0] == "Loop":
            on = False
        elif on:
            rows.append([float(w) for w in words])
    return np.array(rows)


def _breathing(run_deck, n: int, axis: str = "consistent", nprocs: int = 1, **extra: str):
    mode = breathing_mode(CYLINDER)
    variables = {"n": str(n), "k": repr(mode.k), "period": repr(mode.period), "axis": axis, **extra}
    proc = run_deck(f"include {BREATHING}\n", nprocs=nprocs, variables=variables)
    assert proc.returncode == 0, proc.stdout[-3000:]
    return _thermo(proc.stdout), mode


def _period(table: np.ndarray) -> float:
    """Twice the mean spacing of the zero crossings of the mode amplitude A(t)."""
    t, a = table[:, 1], table[:, 2]
    k = np.nonzero(a[:-1] * a[1:] < 0.0)[0]
    zeros = t[k] - a[k] * (t[k + 1] - t[k]) / (a[k + 1] - a[k])
    return 2.0 * float(np.mean(np.diff(zeros)))


@pytest.mark.parametrize("axis", ["consistent", "conservative"])
def test_homologous_expansion_follows_the_discrete_continuity_answer(run_deck, axis):
    """v_r = a0 R in a pressure-free medium: the corrected velocity gradient is exact for a
    linear field (also at the axis, through its images), so every ring's density is the
    continuity update's rho_{n+1} = rho_n (1 - dt a)/(1 + dt a), a = a0/(1 + a0 t_{n+1})
    (rz_exact.midpoint_homologous_density, theta = 1), to round-off; 50 steps (5 %
    expansion: beyond ~7 % the outer ring's bounded correction, bmax, is no longer exact)."""
    proc = run_deck(f"include {HOMOLOGOUS}\n", variables={"n": "10", "steps": "50", "axis": axis})
    assert proc.returncode == 0, proc.stdout[-3000:]
    line = next(x for x in proc.stdout.splitlines() if x.startswith("HOMOLOGOUS"))
    words = line.split()
    rho_min, rho_max = float(words[words.index("rho_min") + 1]), float(words[words.index("rho_max") + 1])
    exact = midpoint_homologous_density(1000.0, 1000.0, 1e-6, 50, theta=1.0)
    assert abs(rho_min / exact - 1.0) < 1e-13 and abs(rho_max / exact - 1.0) < 1e-13, (rho_min, rho_max, exact)


UNIFORM = """
set group all sph/rho {rho}
velocity all set 0 0 0 units box
variable ar atom fx/mass
run 0
write_dump all custom uniform.dump id x y v_ar modify sort id format float %.17g
"""


@pytest.mark.parametrize("axis", ["consistent", "conservative"])
def test_uniform_pressure_exerts_no_force_near_the_axis(run_deck, axis):
    """A uniform pressure p is in equilibrium away from the free surface: with the
    consistent axis images every ring within 4 h of the axis has |a_r| below 1e-12 of
    p/(rho dx); the conservative images (even continuation of R sigma) push the axis ring
    with an acceleration of order p/(rho dx), the price of their exact conservation."""
    rho = 1.001 * RHO0
    deck = f"include {BREATHING}\n" + UNIFORM.format(rho=rho)
    proc = run_deck(deck, variables={"n": "10", "periods": "0", "axis": axis, "V": "0"})
    assert proc.returncode == 0, proc.stdout[-3000:]
    d = read_dump(run_deck.path("uniform.dump"))
    dx = R / 10
    scale = C0**2 * (rho - RHO0) / (rho * dx)
    near = d["x"] < 4 * 1.3 * dx
    worst = float(np.max(np.abs(d["v_ar"][near]))) / scale
    if axis == "consistent":
        assert worst < 1e-12, worst
    else:
        assert worst > 0.1, worst


def test_breathing_period_converges_to_the_bessel_root(run_deck):
    """The lowest breathing mode's period within 0.5 % at 10 rings across the radius and
    0.2 % at 20, converging at an order >= 1.5 (measured: 0.43 % and 0.13 %, then 0.035 %
    at 40; CFL 0.15 changes them by < 2e-5)."""
    errors = []
    for n in (10, 20):
        table, mode = _breathing(run_deck, n)
        errors.append(abs(_period(table) / mode.period - 1.0))
    assert errors[0] < 5e-3 and errors[1] < 2e-3, errors
    assert np.log2(errors[0] / errors[1]) > 1.5, errors


def test_axis_conservative_keeps_energy_and_axial_momentum(run_deck):
    """With axis conservative the pairs of an atom and an image are antisymmetric
    under the reflection: K + sum m e and the axial momentum are kept to round-off (here
    with a random velocity field on top of the breathing mode); the consistent images
    keep them to second order in dx (measured on the breathing mode: |dE|/E 1.4 %, 0.30 %,
    0.069 % at 10, 20, 40 rings)."""
    pre = "velocity all create 1e-3 4928459 loop geom dist uniform sum yes mom no rot no units box\n"
    deck = f"include {BREATHING}\n"
    variables = {"n": "10", "axis": "conservative", "periods": "1.0"}
    text = open(BREATHING).read().replace("velocity all set v_vr 0 0 units box",
                                         "velocity all set v_vr 0 0 units box\n" + pre)
    path = run_deck.path("in.breathing-random")
    with open(path, "w") as fh:
        fh.write(text)
    proc = run_deck(deck.replace(BREATHING, path), variables=variables)
    assert proc.returncode == 0, proc.stdout[-3000:]
    table = _thermo(proc.stdout)
    energy, pz = table[:, 5], table[:, 3]
    assert np.max(np.abs(energy / energy[0] - 1.0)) < 1e-11, energy[[0, -1]]
    mass = RHO0 * np.pi * R**2 * 6 * R / 10
    assert np.max(np.abs(pz - pz[0])) < 1e-12 * mass * 1e-3, pz[[0, -1]]


DUMP = """
write_dump all custom rz.dump id x y vx vy c_s[1] c_s[2] c_s[3] modify sort id format float %.17g
"""


def _rz_dump(run_deck, name: str, nprocs: int = 1, pre: str = "") -> dict:
    hoop = "compute s all sph/solid/atom hoop_stress stress/xx hoop_strain"
    text = pre + open(BREATHING).read().replace("fix int all sph/solid", "fix int all sph/solid\n" + hoop)
    path = run_deck.path(f"in.{name}")
    with open(path, "w") as fh:
        fh.write(text)
    proc = run_deck(f"include {path}\n" + DUMP.replace("rz.dump", f"{name}.dump"), nprocs=nprocs,
                    variables={"n": "12", "periods": "0.5", "every": "100"})
    assert proc.returncode == 0, proc.stdout[-3000:]
    d = read_dump(run_deck.path(f"{name}.dump"))
    order = np.lexsort((d["y"], d["x"]))
    return {k: v[order] for k, v in d.items() if k != "id"}


# the physical scale of each column (a field zero by symmetry, v_z, is compared to it)
FLOORS = {"x": R, "y": R, "vx": 1.0, "vy": 1.0, "c_s[1]": 1e6, "c_s[2]": 1e6, "c_s[3]": 1e-6}


def _assert_close(a: dict, b: dict, rel: float) -> None:
    for key in a:
        scale = max(float(np.max(np.abs(a[key]))), FLOORS[key])
        assert np.max(np.abs(a[key] - b[key])) <= rel * scale, key


@pytest.mark.parametrize("nprocs", [2])
def test_axisymmetric_same_on_two_ranks_and_newton_off(run_deck, nprocs):
    """1 and 2 ranks (the axis images of one rank's ghosts) and newton off give the same
    rings to 1e-9 of each quantity's scale; the hoop stress is not zero."""
    one = _rz_dump(run_deck, "one")
    two = _rz_dump(run_deck, "two", nprocs=nprocs, pre="processors 2 1 1\n")
    off = _rz_dump(run_deck, "off", nprocs=nprocs, pre="newton off\n")
    assert np.max(np.abs(one["c_s[1]"])) > 1e5
    _assert_close(one, two, 1e-9)
    _assert_close(one, off, 1e-9)


def test_axisymmetric_restart_is_exact(run_deck):
    straight = _rz_dump(run_deck, "straight")
    first = open(BREATHING).read().replace("run ${steps}", "run $(floor(v_steps/2))\nwrite_restart mid.restart")
    with open(run_deck.path("in.first"), "w") as fh:
        fh.write(first)
    proc = run_deck(f"include {run_deck.path('in.first')}\n", variables={"n": "12", "periods": "0.5", "every": "100"})
    assert proc.returncode == 0, proc.stdout[-3000:]
    steps = int(next(x for x in proc.stdout.splitlines() if x.startswith("BREATHING")).split()[4])
    second = f"""units si
atom_style sph
read_restart mid.restart
fix rings all property/atom rmass ghost yes
fix int all sph/solid
compute s all sph/solid/atom hoop_stress stress/xx hoop_strain
run {steps - steps // 2}
""" + DUMP.replace("rz.dump", "cont.dump")
    proc = run_deck(second, name="in.second")    # the time step comes from the restart file
    assert proc.returncode == 0, proc.stdout[-3000:]
    d = read_dump(run_deck.path("cont.dump"))
    order = np.lexsort((d["y"], d["x"]))
    cont = {k: v[order] for k, v in d.items() if k != "id"}
    _assert_close(straight, cont, 0.0)


RZ_BASE = """units si
dimension {dim}
boundary {bnd}
atom_style sph
lattice {lat} 0.001 origin 0.5 0.5 {oz}
region box block 0 4 0 4 {zr} units lattice
create_box 1 box
create_atoms 1 box
{mass}
set group all sph/rho 1000
"""
RZ_MASS = "fix m all property/atom rmass ghost yes\nset group all mass 1.0"
RZ_PAIR = "pair_coeff 1 1 rho0 1000 h 0.0013 eos linear 100\nfix i all sph/solid\nrun 0\n"


def _rz_deck(pair: str, dim: int = 2, bnd: str = "s p p", mass: str = RZ_MASS, pre: str = "") -> str:
    lat, zr, oz = ("sq", "-0.5 0.5", 0.0) if dim == 2 else ("sc", "0 4", 0.5)
    return RZ_BASE.format(dim=dim, bnd=bnd, lat=lat, zr=zr, oz=oz, mass=mass) + pre + pair + "\n" + RZ_PAIR


@pytest.mark.parametrize("nprocs", [1, 2])
@pytest.mark.parametrize("deck,fragments", [
    (_rz_deck("pair_style sph/solid axisymmetric yes", dim=3, bnd="s p p"),
     ["axisymmetric yes needs a 2D box"]),
    (_rz_deck("pair_style sph/solid axisymmetric yes", bnd="p p p"), ["non-periodic x boundary"]),
    (_rz_deck("pair_style sph/solid axisymmetric yes", mass="mass 1 1.0"), ["per-atom masses", "rmass"]),
    (_rz_deck("pair_style sph/solid axisymmetric yes", pre="displace_atoms all move -0.002 0 0 units box\n"),
     ["axisymmetric: atom", "must have R > 0"]),
    (_rz_deck("pair_style sph/solid axisymmetric yes density summation"), ["needs density continuity"]),
    (_rz_deck("pair_style sph/solid axisymmetric yes scheme density sph"), ["scheme density cspm or dsph"]),
    (_rz_deck("pair_style sph/solid axisymmetric yes momentum standard"), ["needs momentum volume"]),
    (_rz_deck("pair_style sph/solid axis conservative"), ["axis conservative needs axisymmetric yes"]),
    (_rz_deck("pair_style sph/solid axisymmetric yes axis both"), ["axis 'both' unknown",
                                                                 "consistent or conservative"]),
    (_rz_deck("pair_style sph/solid/omp axisymmetric yes"), ["sph/solid/omp does not support it"]),
])
def test_axisymmetric_bad_input_gives_clear_error(run_deck, deck, fragments, nprocs):
    proc = run_deck(deck, nprocs=nprocs, timeout=60)
    assert_lammps_error(proc, "Pair sph/solid", *fragments)


def test_uniaxial_piston_along_the_axis_matches_the_plane_strain_answer(run_deck):
    """A symmetric elastic impact along the axis: before the lateral release arrives the
    rings near the axis carry the 1D-strain plateau sigma_zz = -rho0 c_L up and
    sigma_rr = sigma_thetatheta = nu/(1 - nu) sigma_zz within 1.5 % (measured with axis
    consistent: -0.67 %, +0.46 %, +0.52 %; axis conservative: -1.7 %, -1.6 %, -4.2 %)."""
    from lammps_dsph.verify.piston import Material
    from lammps_dsph.verify.rz_exact import piston_plateau

    proc = run_deck(f"include {example('axisymmetric', 'in.piston-rz')}\n")
    assert proc.returncode == 0, proc.stdout[-3000:]
    words = next(x for x in proc.stdout.splitlines() if x.startswith("PISTON_RZ")).split()
    got = {k: float(words[words.index(k) + 1]) for k in ("szz", "srr", "stt")}
    s_zz, s_rr = piston_plateau(Material(rho0=RHO0, c0=C0, G=G, Y=1e30), 5.0)
    for key, exact in (("szz", s_zz), ("srr", s_rr), ("stt", s_rr)):
        assert abs(got[key] / exact - 1.0) < 0.015, (key, got[key], exact)


@pytest.mark.parametrize("n", [12, 24, 64])
def test_taylor_rz_deck_builds_the_nominal_rod(run_deck, n):
    """examples/taylor-bar/in.taylor-bar-rz: L0 = 25.4 mm and the mass rho0 pi R^2 L0 of the
    copper rod exact at D0/dx = n (the rings' masses scaled to it where R/dx is not whole)."""
    from lammps_dsph.verify.taylor_runs import spacing

    deck = example("taylor-bar", "in.taylor-bar-rz")
    proc = run_deck(f"include {deck}\n", variables={"dx": repr(spacing(n)), "setup_only": "1"})
    assert proc.returncode == 0, proc.stdout[-3000:]
    words = next(x for x in proc.stdout.splitlines() if x.startswith("TAYLOR_SETUP")).split()
    got = {k: float(words[words.index(k) + 1]) for k in ("mass", "length", "diameter")}
    assert got["mass"] == pytest.approx(8960 * np.pi * 0.00381**2 * 0.0254, rel=1e-9)
    assert got["length"] == pytest.approx(0.0254, rel=1e-9)
    assert abs(got["diameter"] / 0.00762 - 1.0) < 1.0 / n
