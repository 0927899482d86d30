"""Running a deck in this process through the LAMMPS Python module: ``run_inprocess``
opens a LAMMPS with the SPH-DSPH styles, reads the deck and calls a measurement with a
``Session``, which times the run loops and reads the atoms' state.  The outcome is a
``Measured`` (a ``runs.Run`` with the measurement's ``result``); a LAMMPS ERROR, a
timeout or a failed measurement is a Measured with ``completed`` False, never raised.

    from lammps_dsph.inprocess import run_inprocess
    run = run_inprocess("examples/bars/in.bars", {"n": 50}, lambda s: s.atoms("x").shape)
"""

from __future__ import annotations

import contextlib
import os
import sys
import time
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from typing import Any, Generic, TypeVar

import numpy as np

from .dumps import Array
from .runs import DEFAULT_TIMEOUT, Run, unknown_scheme, with_table
from .session import open_lammps

T = TypeVar("T")


@dataclass
class Measured(Run, Generic[T]):
    """An in-process run and what its measurement returned (None if it stopped)."""

    result: T | None = None

    def value(self) -> T:
        """The measurement; raises RuntimeError with the run's error if it stopped."""
        if self.result is None:
            raise RuntimeError(f"{self.label or self.deck}: {self.error or 'no result'}")
        return self.result


class RunTimeout(Exception):
    """The in-process run went past its time limit."""


class Session:
    """The in-process LAMMPS of one run.  ``command`` and ``run`` time the run loops and
    stop the run once it is past its deadline; the other methods read the state of the
    atoms owned by this process."""

    def __init__(self, lmp: Any, deadline: float, timeout: float):
        self.lmp = lmp
        self.deadline = deadline
        self.timeout = timeout
        self.loop_time = 0.0
        self.steps = 0

    def command(self, line: str) -> None:
        if time.perf_counter() > self.deadline:
            raise RunTimeout(f"timeout after {self.timeout:.0f} s")
        words = line.split()
        steps = int(float(words[1])) if len(words) > 1 and words[0] == "run" else 0
        start = time.perf_counter()
        self.lmp.command(line)
        if steps > 0:
            self.loop_time += time.perf_counter() - start
            self.steps += steps

    def run(self, steps: int, pre: bool = True, post: bool = True) -> None:
        self.command(f"run {steps}" + ("" if pre else " pre no") + ("" if post else " post no"))

    def file(self, path: str) -> None:
        self.lmp.file(path)

    def equal(self, name: str) -> float:
        """The value of an equal-style variable."""
        return float(self.lmp.extract_variable(name))

    def setting(self, name: str) -> Any:
        """A global setting (extract_global: dt, nlocal, ...)."""
        return self.lmp.extract_global(name)

    def natoms(self) -> int:
        return int(self.lmp.get_natoms())

    def thermo(self, keyword: str) -> float:
        return float(self.lmp.get_thermo(keyword))

    def atoms(self, name: str) -> Array:
        """A per-atom property of the owned atoms (x, v, type, id, mass, ...)."""
        nlocal = int(self.lmp.extract_global("nlocal"))
        return np.array(self.lmp.numpy.extract_atom(name))[:nlocal]

    def compute_atom(self, compute: str) -> Array:
        """The per-atom array of a compute, for the owned atoms."""
        from lammps import LMP_STYLE_ATOM, LMP_TYPE_ARRAY

        nlocal = int(self.lmp.extract_global("nlocal"))
        return np.array(self.lmp.numpy.extract_compute(compute, LMP_STYLE_ATOM, LMP_TYPE_ARRAY))[:nlocal]


@contextlib.contextmanager
def quiet_stdout() -> Iterator[None]:
    """Send file descriptor 1 to /dev/null for the duration (C-level printf included:
    MACHDYN writes its set-up banner with printf)."""
    sys.stdout.flush()
    saved = os.dup(1)
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        yield
    finally:
        with contextlib.suppress(Exception):
            sys.stdout.flush()
        os.dup2(saved, 1)
        os.close(saved)
        os.close(devnull)


def run_inprocess(deck: str | os.PathLike[str] | None, variables: Mapping[str, object] | None,
                  measure: Callable[[Session], T], *, label: str = "", quiet: bool = False,
                  timeout: float = DEFAULT_TIMEOUT) -> Measured[T]:
    """Open a LAMMPS in this process with ``-var`` settings, read the deck (if any), and
    call ``measure`` with the Session; its return value is the run's ``result``."""
    deck = os.path.abspath(os.fspath(deck)) if deck is not None else ""
    values = with_table(variables)
    run: Measured[T] = Measured(label=label, deck=deck,
                                variables={k: v for k, v in values.items() if k != "schemes"})
    run.error = unknown_scheme(values)
    if run.error:
        return run
    args = ["-log", "none", "-screen", "none"]
    for key, value in values.items():
        args += ["-var", key, value]
    start = time.perf_counter()
    with quiet_stdout() if quiet else contextlib.nullcontext():
        try:
            lmp = open_lammps(args)
        except Exception as exc:
            run.error = _exception_line(exc)
            run.wall_time = time.perf_counter() - start
            return run
        session = Session(lmp, start + timeout, timeout)
        try:
            if deck:
                session.file(deck)
            run.result = measure(session)
            run.completed = True
            run.atoms = session.natoms()
        except Exception as exc:  # a LAMMPS ERROR, a timeout or a failed measurement is a result
            run.error = _exception_line(exc)
        finally:
            lmp.close()
    run.wall_time = time.perf_counter() - start
    run.loop_time, run.steps = session.loop_time, session.steps
    return run


def _exception_line(exc: BaseException) -> str:
    lines = [x.strip() for x in str(exc).splitlines() if x.strip()]
    return lines[0] if lines else type(exc).__name__
