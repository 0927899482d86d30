"""Reference logs named as LAMMPS's examples name theirs: log.DATE.NAME.g++.N (DATE of the LAMMPS version,
e.g. 22Jul25; N the number of MPI processes)."""

from __future__ import annotations

import argparse
import glob
import os
import re
import subprocess
import tempfile
from collections.abc import Iterable

_VERSION = re.compile(r"^LAMMPS \((\d+) (\w{3})\w* (\d{4})")
_GRID = re.compile(r"^\s*(\d+) by (\d+)(?: by (\d+))? MPI processor grid")
_TASKS = re.compile(r"with (\d+) MPI tasks")


def reference_log(text: str, keep_rows: int | None = None, timing: bool = True) -> str:
    """A log for examples/*/reference: thermo blocks cut to their first and last keep_rows rows (None: all),
    without the timing breakdown unless ``timing``."""
    out: list[str] = []
    block: list[str] = []

    def flush() -> None:
        if keep_rows is not None and len(block) > 2 * keep_rows:
            out.extend([*block[:keep_rows], f"... ({len(block) - 2 * keep_rows} thermo rows omitted) ...",
                        *block[-keep_rows:]])
        else:
            out.extend(block)
        block.clear()

    skipping = False
    for line in text.splitlines():
        if not timing and line.startswith("MPI task timing breakdown"):
            skipping = True
        if skipping:
            skipping = not line.startswith(("Total # of neighbors", "Neighbor list builds"))
            continue
        words = line.split()
        if words and words[0].isdigit() and len(words) > 3:
            block.append(line)
        else:
            flush()
            out.append(line)
    flush()
    return "\n".join(out) + "\n"


def slug(text: str) -> str:
    """A file-name-safe form of a label ('DSPH (package defaults)' -> 'dsph-package-defaults')."""
    return re.sub(r"[^A-Za-z0-9._]+", "-", text).strip("-").lower()


def log_date(text: str) -> str:
    """The version date of a LAMMPS log as in LAMMPS's example log names (22Jul25)."""
    for line in text.splitlines():
        m = _VERSION.match(line)
        if m:
            return f"{int(m.group(1))}{m.group(2)}{m.group(3)[2:]}"
    raise ValueError("no 'LAMMPS (version)' line in the log")


def log_procs(text: str) -> int:
    """The number of MPI processes of a LAMMPS log (its processor grid)."""
    for line in text.splitlines():
        m = _GRID.match(line)
        if m:
            return int(m.group(1)) * int(m.group(2)) * int(m.group(3) or 1)
    m = _TASKS.search(text)
    return int(m.group(1)) if m else 1


def reference_log_name(log: str, name: str) -> str:
    """File name for the reference copy of the LAMMPS log at path log (or its text)."""
    text = open(log).read() if os.path.exists(log) else log
    return f"log.{log_date(text)}.{name}.g++.{log_procs(text)}"


def rename(paths: Iterable[str], git: bool = True) -> None:
    """Give reference logs named log.NAME.ref their LAMMPS name (git mv when git)."""
    for path in paths:
        base = os.path.basename(path)
        if not (base.startswith("log.") and base.endswith(".ref")):
            continue
        new = os.path.join(os.path.dirname(path), reference_log_name(path, base[4:-4]))
        if git:
            subprocess.check_call(["git", "mv", path, new])
        else:
            os.rename(path, new)
        print(f"{path} -> {os.path.basename(new)}")


def make_reference(deck: str, name: str, variables: dict[str, str], keep_rows: int = 5) -> str:
    """Run deck and write its log as DECK_DIR/reference/log.DATE.NAME.g++.N; RuntimeError if it stopped."""
    from ..runs import run_deck
    with tempfile.TemporaryDirectory(prefix="dsph-ref-") as out:
        run = run_deck(deck, variables, out_dir=out, require=())
        if not run.completed:
            raise RuntimeError(f"{deck}: {run.error}")
        text = run.text
    folder = os.path.join(os.path.dirname(os.path.abspath(deck)), "reference")
    os.makedirs(folder, exist_ok=True)
    path = os.path.join(folder, reference_log_name(text, name))
    with open(path, "w") as fh:
        fh.write(reference_log(text, keep_rows=keep_rows))
    return path


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("paths", nargs="*", help="default: examples/*/reference/log.*.ref")
    parser.add_argument("--no-git", action="store_true", help="rename without git mv")
    parser.add_argument("--make", nargs=2, metavar=("DECK", "NAME"),
                        help="run DECK and write DECK_DIR/reference/log.DATE.NAME.g++.1")
    parser.add_argument("--var", nargs=2, action="append", default=[], metavar=("NAME", "VALUE"),
                        help="a deck variable for --make (repeatable)")


def job(args: argparse.Namespace) -> int:
    if args.make:
        print(make_reference(args.make[0], args.make[1], dict(args.var)))
    else:
        rename(args.paths or sorted(glob.glob("examples/*/reference/log.*.ref")), git=not args.no_git)
    return 0
