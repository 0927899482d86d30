"""compute sph/interp against the exact fields of the paper's function tests."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import assert_lammps_error, example, read_dump
from lammps_dsph.verify import functiontests as ft


@pytest.fixture(scope="module")
def paper_sweep():
    xs, ys = ft.default_sweep_axes()
    return ft.paper_sweep(example("function-tests", "in.function-tests"), xs, ys).value()


@pytest.mark.xdist_group("sweep")    # the sweep made once
def test_paper_dsph_exact_for_every_displacement(paper_sweep):
    # Sections 2-3: DSPH error at particle 10 is zero for every (x, y)
    assert np.max(np.abs(paper_sweep.value_error["dsph"])) <= 1e-10 * 100.0
    assert np.max(np.abs(paper_sweep.deriv_error["dsph"])) <= 1e-10 * 10.0


@pytest.mark.xdist_group("sweep")    # the sweep made once
def test_paper_sph_and_cspm_errors_of_order_100(paper_sweep):
    # the paper reports SPH/CSPM errors "of order 10-100" at particle 10
    errs = paper_sweep.max_errors()
    for key in ("value_eq7_max_abs_error", "derivative_eq9_max_abs_error"):
        for scheme in ("sph", "cspm"):
            assert 10.0 < errs[key][scheme] < 300.0, (key, scheme, errs[key][scheme])


def test_paper_undisplaced_sph_value_by_hand():
    # hand value at x = y = 0: SPH f_10 = sum_j f_j W(|10-j|) with W from the
    # 1D cubic spline, h = 1.5 (norm 2/(3h)): neighbours 7..13
    h = 1.5

    def w(r):
        q = r / h
        s = 2.0 / (3.0 * h)
        return s * (1 - 1.5 * q * q + 0.75 * q ** 3) if q < 1 else (s * 0.25 * (2 - q) ** 3 if q < 2 else 0.0)

    f = {j: (100.0 if j <= 10 else -float(j * j)) for j in range(7, 14)}
    expected = sum(f[j] * w(abs(10 - j)) for j in f)
    sweep = ft.paper_sweep(example("function-tests", "in.function-tests"), np.array([0.0]), np.array([0.0])).value()
    assert sweep.value_error["sph"][0, 0] + 100.0 == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("shape", ["planar", "curved"])
def test_analogue_dsph_exact(dim, shape):
    r = ft.analogue(example("function-tests", "in.function-tests-nd"), dim, shape).value()
    assert r.value_max_rel_error["dsph"] <= 1e-10
    assert r.gradient_max_rel_error["dsph"] <= 1e-10
    # SPH and CSPM are wrong by O(1) next to the interface
    for scheme in ("sph", "cspm"):
        assert r.value_max_rel_error[scheme] > 0.1
        assert r.gradient_max_rel_error[scheme] > 0.5
    assert r.dsph_gradient_fallbacks < r.natoms // 10


@pytest.mark.mpi
def test_same_numbers_on_1_and_2_ranks(run_deck):
    deck = open(example("function-tests", "in.function-tests-nd")).read()
    out = {}
    for n in (1, 2):
        proc = run_deck(deck, nprocs=n, variables={"dim": "3", "shape": "curved", "dump": f"d{n}"})
        assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
        out[n] = read_dump(run_deck.path(f"d{n}.dump"))
    # atom IDs depend on the decomposition; match atoms by position
    order = {n: np.lexsort((out[n]["z"], out[n]["y"], out[n]["x"])) for n in out}
    assert np.array_equal(out[1]["x"][order[1]], out[2]["x"][order[2]])
    for key in out[1]:
        if key.startswith("c_"):
            a, b = out[1][key][order[1]], out[2][key][order[2]]
            assert np.allclose(a, b, rtol=1e-12, atol=1e-12 * max(1.0, np.max(np.abs(a)))), key


def test_periodic_images_match_open_box(run_deck):
    # a field that does not depend on z, on a box periodic in z: the estimates at
    # every particle equal those of a box replicated along z (ghost images are used)
    deck = open(example("function-tests", "in.function-tests-nd")).read()
    proc = run_deck(deck, variables={"dim": "3", "shape": "planar", "jitter": "0.0", "dump": "p"})
    assert proc.returncode == 0, proc.stdout[-2000:]
    d = read_dump(run_deck.path("p.dump"))
    # undisturbed lattice away from the interface: every estimate is uniform in z
    # so atoms with equal (x, y) must agree whatever their z (all z are images)
    key = np.round(d["x"], 6) * 1000 + np.round(d["y"], 6)
    for col in ("c_value[1]", "c_grad[4]"):
        for k in np.unique(key):
            vals = d[col][key == k]
            assert np.ptp(vals) <= 1e-10 * max(1.0, np.max(np.abs(vals)))


BASE = """
units lj
dimension 3
boundary f p p
atom_style {style}
region box block 0 10 -2 2 -2 2 units box
create_box 2 box
create_atoms 1 single 1 0 0 units box
create_atoms 2 single 2 0 0 units box
mass * 1.0
variable f atom x
"""


@pytest.mark.parametrize("nprocs", [1, 2])
@pytest.mark.parametrize("line,fragments", [
    ("compute c all sph/interp v_f h 1.0 bogus 1", ["sph/interp", "unknown keyword 'bogus'"]),
    ("compute c all sph/interp", ["sph/interp", "missing field"]),
    ("compute c all sph/interp v_f h -1", ["sph/interp", "h must be > 0"]),
    ("compute c all sph/interp v_f", ["sph/interp", "h <value>"]),
    ("compute c all sph/interp v_f h 1 continuous 1 5", ["Numeric index 5 is out of bounds"]),
    ("compute c all sph/interp 7 h 1", ["sph/interp", "not a per-atom reference"]),
    ("compute c all sph/interp v_nothere h 1\nrun 0", ["sph/interp", "variable 'nothere'"]),
])
def test_bad_input_gives_clear_error(run_deck, line, fragments, nprocs):
    proc = run_deck(BASE.format(style="sph") + line + "\n", nprocs=nprocs, timeout=60)
    assert_lammps_error(proc, *fragments)


def test_wrong_atom_style(run_deck):
    proc = run_deck(BASE.format(style="atomic") + "compute c all sph/interp v_f h 1\n", timeout=60)
    assert_lammps_error(proc, "sph/interp", "atom_style sph")


def test_the_venv_lmp_finds_the_styles_through_the_entry_point(run_deck):
    """The venv's lmp (the wheel's wrapper, which the other tests bypass: conftest.py)
    loads the plugin from the lammps.plugins entry point, with no plugin load."""
    import os
    import subprocess

    from lammps_dsph.session import child_env, venv_bin

    if os.environ.get("DSPH_TEST_PLUGIN"):
        pytest.skip("another LAMMPS (make test-intree): its lmp has no entry points")
    path = run_deck.path("in.auto")
    with open(path, "w") as fh:
        fh.write(BASE.format(style="sph") + "set group all sph/rho 1.0\ncompute c all sph/interp v_f h 1.0\n"
                 "thermo_style custom step c_c\nrun 0\n")
    env = {k: v for k, v in child_env().items() if k not in ("LAMMPS_PLUGIN_PATH", "DSPH_LMP")}
    proc = subprocess.run([venv_bin("lmp"), "-in", path, "-log", "none"], capture_output=True, text=True,
                          env=env, cwd=run_deck.workdir, timeout=60)
    # compute sph/interp is the plugin's: without it LAMMPS stops at an unknown style
    assert proc.returncode == 0 and "ERROR" not in proc.stdout, proc.stdout[-2000:] + proc.stderr[-2000:]


def test_plugin_load_command_works_without_auto_load(run_deck):
    # the raw lmp binary of the wheel, with no LAMMPS_PLUGIN_PATH: `plugin load` must work
    import os
    import subprocess

    import lammps

    from lammps_dsph.plugin import plugin_path
    from lammps_dsph.session import mpi_library_dir

    from lammps_dsph.session import lmp_command

    binary = os.environ.get("DSPH_LMP") or os.path.join(os.path.dirname(lammps.__file__), "lmp")
    del lmp_command
    plugin = os.environ.get("DSPH_TEST_PLUGIN") or plugin_path()
    assert os.path.exists(plugin), plugin
    deck = "plugin load {}\n".format(plugin) + BASE.format(style="sph") + \
        "set group all sph/rho 1.0\ncompute c all sph/interp v_f h 1.0\nthermo_style custom step c_c\nrun 0\n"
    path = run_deck.path("in.load")
    with open(path, "w") as fh:
        fh.write(deck)
    from lammps_dsph.session import child_env

    env = {k: v for k, v in child_env().items() if k != "LAMMPS_PLUGIN_PATH"}
    env["LD_LIBRARY_PATH"] = mpi_library_dir() or env.get("LD_LIBRARY_PATH", "")
    proc = subprocess.run([binary, "-in", path, "-log", "none"], capture_output=True, text=True,
                          env=env, cwd=run_deck.workdir, timeout=60)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    assert "Looking for LAMMPS plugins" not in proc.stdout
    assert "Loading plugin: SPH-DSPH" in proc.stdout, proc.stdout[-2000:]
