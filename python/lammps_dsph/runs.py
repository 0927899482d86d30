"""The run layer: ``run_deck`` runs a deck in a child ``lmp`` and returns a ``Run`` with
its log, thermo tables, result lines and dumps.  A run that stops with a LAMMPS ERROR,
fails to start or times out is a Run with ``completed`` False and the first error line
in ``error``; it is never raised.  (``lammps_dsph.inprocess`` runs a deck in this
process instead.)

Times: ``wall_time`` is the whole run (start of lmp to its end); ``loop_time`` is the
time LAMMPS spends in its run loops (the sum of the log's "Loop time of" lines).
``Run.time`` is the loop time where there is one, else the wall time.

A deck writes its files into ``-var out DIR``; ``run_deck`` reads ``history.txt`` (fix
ave/time), ``final.dump`` and ``frames.dump`` from there; the log is ``DIR/log.lammps``.

    from lammps_dsph.runs import run_deck
    run = run_deck("examples/bars/in.bars", {"n": 50, "scheme": "dsph"}, require=())
    run.completed, run.thermo[-1]["Step"], run.final
"""

from __future__ import annotations

import contextlib
import os
import re
import shutil
import subprocess
import tempfile
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from . import schemes
from .dumps import Columns, Frame, read_frame, read_frames, read_history
from .result_line import ResultLine
from .session import run_lmp

DEFAULT_TIMEOUT = 1800.0   # s

_LOOP = re.compile(r"^Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", re.M)


@dataclass(frozen=True)
class Loop:
    """One "Loop time of ..." line of a LAMMPS log."""

    seconds: float
    procs: int
    steps: int
    atoms: int


@dataclass
class Run:
    """One run of a deck: what was asked, whether it completed, and what it wrote."""

    label: str
    deck: str
    variables: dict[str, str]
    completed: bool = False
    error: str = ""
    wall_time: float = 0.0
    loop_time: float = 0.0
    steps: int = 0
    atoms: int = 0
    loops: list[Loop] = field(default_factory=list)
    history: Columns = field(default_factory=dict)
    final: Frame | None = None
    frames: list[Frame] = field(default_factory=list)
    log: str = ""
    out_dir: str = ""
    text: str = field(default="", repr=False)

    @property
    def time(self) -> float:
        """The run's cost in seconds: LAMMPS's loop time, else the wall time."""
        return self.loop_time if self.loop_time > 0.0 else self.wall_time

    @property
    def scheme(self) -> str:
        return self.variables.get("scheme", "")

    @property
    def thermo(self) -> list[Columns]:
        """The thermo tables of the log, one per run command, columns keyed by header."""
        return thermo_blocks(self.text)

    def result_line(self, tag: str) -> ResultLine:
        """The deck's result line that starts with ``tag`` (lammps_dsph.result_line);
        RuntimeError with the run's error if it stopped or printed none."""
        if not self.completed:
            raise RuntimeError(f"{self.label or self.deck}: {self.error}")
        return ResultLine.parse(self.text, tag)

    def last(self, column: str) -> float:
        """The last value of a history column (nan if the run stopped or has none)."""
        if not self.completed or column not in self.history or not len(self.history[column]):
            return float("nan")
        return float(self.history[column][-1])

    def summary(self) -> dict[str, object]:
        """The record's scalars, for results.json."""
        out: dict[str, object] = {"completed": self.completed, "wall_time_s": round(self.wall_time, 3),
                                  "loop_time_s": round(self.loop_time, 3), "steps": self.steps,
                                  "atoms": self.atoms}
        if not self.completed:
            out["error"] = self.error
        return out


# ------------------------------------------------------------------ parsing


def loops(text: str) -> list[Loop]:
    return [Loop(float(t), int(p), int(s), int(a)) for t, p, s, a in _LOOP.findall(text)]


def first_error(text: str) -> str:
    """The first line of a LAMMPS output that starts with ERROR ('' if there is none)."""
    for line in text.splitlines():
        if line.lstrip().startswith("ERROR"):
            return line.strip()
    return ""


def thermo_blocks(text: str) -> list[Columns]:
    """The thermo tables of a LAMMPS log, each as columns keyed by the header names."""
    blocks: list[Columns] = []
    lines = text.splitlines()
    k = 0
    while k < len(lines):
        head = lines[k].split()
        if not head or head[0] != "Step":
            k += 1
            continue
        rows: list[list[float]] = []
        k += 1
        while k < len(lines):
            try:
                row = [float(v) for v in lines[k].split()]
            except ValueError:
                break
            if len(row) != len(head):
                break
            rows.append(row)
            k += 1
        data = np.array(rows).reshape(-1, len(head))
        blocks.append({name: data[:, j] for j, name in enumerate(head)})
    return blocks


def unknown_scheme(values: Mapping[str, str]) -> str:
    """The ERROR of a run whose -var scheme is not a name of the table ('' if it is)."""
    name = values.get("scheme")
    if name is None or name in schemes.load():
        return ""
    return f"ERROR: unknown scheme {name} (the names are in examples/common/in.schemes)"


def with_table(variables: Mapping[str, object] | None) -> dict[str, str]:
    """The deck variables as strings, with the path of the scheme table (so that a deck
    run from any folder includes examples/common/in.schemes)."""
    out = {"schemes": schemes.table_path()}
    out.update({str(k): str(v) for k, v in (variables or {}).items()})
    return out


# ------------------------------------------------------------------ a child lmp


def run_deck(deck: str | os.PathLike[str], variables: Mapping[str, object] | None = None, *,
             out_dir: str | os.PathLike[str] | None = None, label: str = "", history: Sequence[str] = (),
             require: Sequence[str] = ("final.dump",), nprocs: int = 1, timeout: float = DEFAULT_TIMEOUT,
             args: Sequence[str] = ()) -> Run:
    """Run ``lmp -in deck`` in the deck's folder with ``-var out out_dir`` and read what it
    wrote: the log, ``history.txt`` (columns named ``history``), ``final.dump`` and
    ``frames.dump``.  ``require``: the files (in out_dir) a completed run has written.
    Without ``out_dir`` the run's files go to a temporary folder removed afterwards."""
    deck = os.path.abspath(os.fspath(deck))
    values = with_table(variables)
    run = Run(label=label, deck=deck, variables={k: v for k, v in values.items() if k != "schemes"})
    run.error = unknown_scheme(values)
    if run.error:
        return run
    keep = out_dir is not None
    out = os.path.abspath(os.fspath(out_dir)) if out_dir is not None else tempfile.mkdtemp(prefix="dsph-run-")
    os.makedirs(out, exist_ok=True)
    for stale in ("history.txt", "final.dump", "frames.dump", "log.lammps", *require):
        with contextlib.suppress(FileNotFoundError):
            os.remove(os.path.join(out, stale))
    values["out"] = out
    log = os.path.join(out, "log.lammps")
    if keep:
        run.log, run.out_dir = log, out
    start = time.perf_counter()
    output = ""
    returncode: int | None = None
    try:
        proc = run_lmp(deck, nprocs=nprocs, variables=values, cwd=os.path.dirname(deck),
                       extra=["-log", log, "-screen", "none", *args], timeout=timeout)
        output, returncode = proc.stdout + proc.stderr, proc.returncode
    except subprocess.TimeoutExpired:
        run.error = f"timeout after {timeout:.0f} s"
    except OSError as exc:
        run.error = f"could not start lmp: {exc}"
    run.wall_time = time.perf_counter() - start
    if os.path.exists(log):
        with open(log, errors="replace") as fh:
            run.text = fh.read()
    _read_outputs(run, out, history)
    if returncode is not None:
        missing = [f for f in require if not os.path.exists(os.path.join(out, f))]
        run.error = first_error(run.text) or first_error(output)
        run.completed = returncode == 0 and not run.error and not missing
        if not run.completed and not run.error:
            tail = [x for x in output.splitlines() if x.strip()][-1:]
            run.error = (f"exit code {returncode}" + (f": {tail[0].strip()}" if tail else "")
                         if returncode else f"no {', '.join(missing)} written")
    if not keep:
        shutil.rmtree(out, ignore_errors=True)
    return run


def _read_outputs(run: Run, out: str, history: Sequence[str]) -> None:
    run.loops = loops(run.text)
    run.loop_time = sum(lp.seconds for lp in run.loops)
    run.steps = sum(lp.steps for lp in run.loops)
    run.atoms = run.loops[-1].atoms if run.loops else 0
    if history and os.path.exists(os.path.join(out, "history.txt")):
        run.history = read_history(os.path.join(out, "history.txt"), history)
    if os.path.exists(os.path.join(out, "final.dump")):
        try:
            run.final = read_frame(os.path.join(out, "final.dump"))
        except ValueError:
            run.final = None
    run.frames = read_frames(os.path.join(out, "frames.dump"))
