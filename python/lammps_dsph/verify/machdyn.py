"""LAMMPS's own MACHDYN updated-Lagrangian SPH (pair_style smd/ulsph) as a peer in the
error-against-run-time report, on the same problems at matched resolution.

The decks are examples/bars/in.bars-ulsph and
examples/separating-blocks/in.separating-blocks-ulsph; they take the same ``-var``
options as their sph/solid counterparts (in.bars, in.separating-blocks), use the same
geometry, materials, particle spacing, kernel support (2.4 spacings) and time step,
and define the per-atom compute ``solid`` as ``smd/ulsph/stress`` (columns xx, yy, zz,
xy, xz, yz, von Mises).  MACHDYN writes its set-up banner with C ``printf``: these runs
are made with the process's standard output silenced (run_inprocess quiet).
"""

from __future__ import annotations

import os

from .bars import BarResult, run_bars

LABEL = "smd/ulsph (MACHDYN)"
ULSPH_STRESS_XX = 0       # column of sigma_xx in compute smd/ulsph/stress
ULSPH_VON_MISES = 6       # column of the von Mises stress


def bars_deck(root: str) -> str:
    return os.path.join(root, "examples", "bars", "in.bars-ulsph")


def separating_deck(root: str) -> str:
    return os.path.join(root, "examples", "separating-blocks", "in.separating-blocks-ulsph")


def run_bars_ulsph(root: str, n: int, target: str = "steel", tend: float = 1.5) -> BarResult:
    """The elastic bars of examples/bars with smd/ulsph, measured exactly as run_bars."""
    return run_bars(bars_deck(root), n, target=target, scheme=None, tend=tend,
                    stress_column=ULSPH_STRESS_XX, quiet=True)
