"""LAMMPS-style YAML regression tests (unittest/force-styles/tests/*.yaml with the
package's references in unittest/sph-dsph/tests) with the invariance checks: newton
on/off, threads, 1 and 4 MPI ranks, restart, data file, replicate; plus the
conservation checks every configuration must pass (net force, net power); and the
format LAMMPS's own testers need."""

from __future__ import annotations

import glob
import os
import re

import pytest
import yaml

from conftest import ROOT
from lammps_dsph.verify import unittest as yamltests

TESTS = os.path.join(ROOT, "unittest", "force-styles", "tests")
REFERENCES = os.path.join(ROOT, "unittest", "sph-dsph", "tests")
FILES = sorted(glob.glob(os.path.join(TESTS, "*.yaml")))

# the keys LAMMPS's TestConfigReader (unittest/force-styles/test_config_reader.cpp,
# 4 Jul 2026) consumes; its YamlReader accepts a flat mapping of scalars only
LAMMPS_KEYS = {
    "lammps_version", "tags", "date_generated", "epsilon", "skip_tests", "prerequisites",
    "pre_commands", "post_commands", "input_file", "input_coeffs", "extract", "natoms",
    "init_stress", "run_stress", "init_forces", "run_forces", "run_pos", "run_vel", "run_torque",
    "init_mag_forces", "run_mag_forces", "run_spin", "timestep", "pair_style", "pair_coeff",
    "init_vdwl", "init_coul", "run_vdwl", "run_coul", "global_scalar", "global_vector",
    "bond_style", "bond_coeff", "angle_style", "angle_coeff", "dihedral_style", "dihedral_coeff",
    "improper_style", "improper_coeff", "init_energy", "run_energy", "equilibrium"}
# test names of test_pair_style and test_fix_timestep (what skip_tests may name)
HARNESS_TESTS = {"plain", "omp", "kokkos_omp", "kokkos_serial", "kokkos_gpu", "gpu", "intel", "opt",
                 "single", "extract", "extract_omp", "static"}
# the CMake globs of LAMMPS's unittest/force-styles and the package's own tests
GLOBS = ("manybody-pair-", "fix-timestep-", "compute-")


def test_every_style_has_a_yaml():
    text = " ".join(open(f).read() for f in FILES)
    for style in ("pair sph/solid", "sph/solid motion no", "sph/solid carry no", "sph/solid/dt",
                  "compute sph/interp", "compute sph/solid/atom", "compute sph/solid/conservation"):
        assert style in text, style


@pytest.mark.parametrize("path", FILES, ids=[os.path.basename(f)[:-5] for f in FILES])
def test_lammps_format(path):
    """What LAMMPS's reader and testers need: known keys, scalar values, a name that
    a CMake glob registers, harness test names in skip_tests, the SPH-DSPH tag (ctest
    label), and the package's reference file next to the package's tester."""
    data = yaml.safe_load(open(path))
    name = os.path.basename(path)
    assert name.startswith(GLOBS), name
    assert set(data) <= LAMMPS_KEYS, sorted(set(data) - LAMMPS_KEYS)
    for key, value in data.items():
        assert isinstance(value, (str, int, float)) or value is None, f"{key} is not a scalar"
    assert set(str(data.get("skip_tests") or "").split()) <= HARNESS_TESTS
    assert "SPH-DSPH" in str(data["tags"]).split()
    assert os.path.exists(os.path.join(REFERENCES, name)), "no package reference file"
    if name.startswith("fix-timestep-"):
        assert data.get("input_coeffs") and data.get("timestep")
        assert re.search(r"^fix test ", data["post_commands"], re.M), "fix ID test"
    else:
        assert re.search(r"sph/solid motion no", data["post_commands"]), \
            "test_pair_style adds its own fix nve"


def test_input_files_follow_the_harness():
    for name in ("in.sph_solid_2d", "in.sph_solid_3d"):
        text = open(os.path.join(TESTS, name)).read()
        for line in ("variable    input_dir   index .", "pair_style  ${pair_style}", "read_data   ${data_file}",
                     "newton      ${newton_pair}"):
            assert line in text, (name, line)


def test_every_reference_has_a_test():
    for ref in glob.glob(os.path.join(REFERENCES, "*.yaml")):
        assert os.path.exists(os.path.join(TESTS, os.path.basename(ref))), ref


# the ways of running a test, each compared with the references: the plain run (with the
# physics checks) is the quick tier; the invariance stages, one serial and one MPI test
# per file, are slow.  Of the runner's two MPI stages the 4-rank one is run (as ctest's
# SPH-DSPH:NAME:mpi4 in-tree): its 2 x 2 decomposition of the 2D sets has the cut of the
# 2-rank one and a second one across it, so the 2-rank run checks nothing more
SERIAL_STAGES = ["newton_off", "omp", "restart", "data", "replicate"]
MPI_STAGES = ["mpi4"]
NOT_RUN = ["mpi2"]
IDS = [os.path.basename(f)[:-5] for f in FILES]


def test_the_stages_are_every_stage_once():
    assert sorted(["plain", *SERIAL_STAGES, *MPI_STAGES, *NOT_RUN]) == sorted(yamltests.VARIANTS)


@pytest.mark.parametrize("path", FILES, ids=IDS)
def test_yaml(path):
    problems = yamltests.check(path, ["plain"])
    assert not problems, "\n".join(problems[:20])


@pytest.mark.slow
@pytest.mark.parametrize("path", FILES, ids=IDS)
def test_yaml_invariance(path):
    """newton off, threads, restart, data file, replicate: the same references."""
    problems = yamltests.check(path, SERIAL_STAGES)
    assert not problems, "\n".join(problems[:20])


@pytest.mark.slow
@pytest.mark.mpi
@pytest.mark.parametrize("path", FILES, ids=IDS)
def test_yaml_mpi(path):
    """4 MPI ranks: the same references."""
    problems = yamltests.check(path, MPI_STAGES)
    assert not problems, "\n".join(problems[:20])
