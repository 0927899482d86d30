"""Shared helpers and the test tiers of the SPH-DSPH test suite: unittest/ (the C++
styles) and python/tests/ (the verification jobs of lammps_dsph).

Tiers (markers registered in pyproject.toml): ``slow`` marks the long physics runs and
the quick report; every other test is ``quick`` (``make test-quick``: unit tests, YAML
regression, short physics).  ``mpi`` marks a test that runs LAMMPS on more than one rank (added here to a test
parametrized with ``nprocs`` > 1);
under pytest-xdist (``--dist loadgroup``) those run on one worker, one at a time, so that
two MPI jobs never share the two cores with each other."""

from __future__ import annotations

import inspect
import os
import subprocess
from typing import Dict, Optional

import numpy as np
import pytest

from lammps_dsph.dumps import read_dump  # noqa: F401 (used by the tests)
from lammps_dsph.runs import with_table
from lammps_dsph.session import run_lmp

ROOT = os.path.dirname(os.path.abspath(__file__))


def _lammps_binary_directly() -> None:
    """Run the wheel's LAMMPS binary itself, not the venv's ``lmp`` (a Python wrapper that
    finds libmpi and the ``lammps.plugins`` entry points, then starts the binary: about
    half a second per run, and per rank under mpiexec, over the many short runs of the
    suite).  The wrapper's environment is set here once, as it would set it: libmpi of the
    mpich wheel on LD_LIBRARY_PATH and the entry points' plugin folders on
    LAMMPS_PLUGIN_PATH.  A run that sets DSPH_LMP (make test-intree) keeps its LAMMPS;
    test_compute_sph_interp.py runs the wrapper itself."""
    if os.environ.get("DSPH_LMP"):
        return
    from importlib import metadata

    import lammps

    from lammps_dsph.session import mpi_library_dir

    binary = os.path.join(os.path.dirname(lammps.__file__), "lmp")
    if not os.access(binary, os.X_OK):
        return
    plugins = [ep.load()() for ep in metadata.entry_points(group="lammps.plugins")]
    mpi = mpi_library_dir()
    for key, values in (("LD_LIBRARY_PATH", [mpi] if mpi else []), ("LAMMPS_PLUGIN_PATH", plugins)):
        old = [x for x in os.environ.get(key, "").split(":") if x]
        os.environ[key] = ":".join(dict.fromkeys([*values, *old]))
    os.environ["DSPH_LMP"] = binary


_lammps_binary_directly()
EXAMPLES = os.path.join(ROOT, "examples")


def example(*parts: str) -> str:
    return os.path.join(EXAMPLES, *parts)


class DeckRunner:
    """Write a deck into a temporary folder and run it with lmp (optionally under MPI),
    its output on the screen (proc.stdout); the decks of examples/ it includes find the
    scheme table through -var schemes (runs.with_table)."""

    def __init__(self, workdir: str):
        self.workdir = workdir

    def __call__(self, text: str, nprocs: int = 1, name: str = "in.test",
                 variables: Optional[Dict[str, str]] = None, timeout: float = 600.0) -> subprocess.CompletedProcess:
        path = os.path.join(self.workdir, name)
        with open(path, "w") as fh:
            fh.write(text)
        return run_lmp(path, nprocs=nprocs, variables=with_table(variables), cwd=self.workdir, timeout=timeout)

    def path(self, name: str) -> str:
        return os.path.join(self.workdir, name)


def pytest_collection_modifyitems(config, items):
    for item in items:
        if item.get_closest_marker("slow") is None:
            item.add_marker(pytest.mark.quick)
        params = getattr(item, "callspec", None)
        if params is not None and int(params.params.get("nprocs", 1)) > 1:
            item.add_marker(pytest.mark.mpi)
        if item.get_closest_marker("mpi") is not None:
            item.add_marker(pytest.mark.xdist_group("mpi"))


class Once:
    """One run per distinct call: ``once(fn, *args, **kwargs)`` returns the result of the
    first call of fn with the same arguments (defaults bound; a ``workdir`` argument does
    not count) in this process.  The tests that share a run are put in one xdist group, so
    that the run is made once in the whole session."""

    def __init__(self) -> None:
        self.results: Dict[tuple, object] = {}

    def __call__(self, fn, *args, **kwargs):
        bound = inspect.signature(fn).bind(*args, **kwargs)
        bound.apply_defaults()
        key = (fn.__module__, fn.__qualname__,
               repr(sorted((k, v) for k, v in bound.arguments.items() if k != "workdir")))
        if key not in self.results:
            self.results[key] = fn(*args, **kwargs)
        return self.results[key]


@pytest.fixture(scope="session")
def once() -> Once:
    return Once()


@pytest.fixture
def run_deck(tmp_path) -> DeckRunner:
    return DeckRunner(str(tmp_path))


def assert_lammps_error(proc: subprocess.CompletedProcess, *fragments: str) -> str:
    """The run stopped with a LAMMPS ERROR whose text contains all fragments."""
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0, f"run should have failed:\n{out[-2000:]}"
    errors = [line for line in out.splitlines() if "ERROR" in line]
    assert errors, f"no ERROR line in output:\n{out[-2000:]}"
    text = " ".join(errors)
    for frag in fragments:
        assert frag in text, f"expected '{frag}' in error: {text}"
    assert "Segmentation" not in out and "signal" not in out.lower(), out[-2000:]
    return text
