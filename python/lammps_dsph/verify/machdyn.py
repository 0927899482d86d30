"""LAMMPS's MACHDYN smd/ulsph as the report's peer on the bars and separating blocks (decks *-ulsph with
the same options; compute ``solid`` = smd/ulsph/stress); MACHDYN's printf banner is silenced."""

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
