"""Figures (matplotlib, Agg backend, PNG files)."""

from __future__ import annotations

import os
from types import ModuleType
from typing import Any


def pyplot() -> ModuleType:
    """matplotlib.pyplot on the Agg backend (no display needed)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def decorate(ax: Any, xlabel: str = "", ylabel: str = "", title: str = "", legend: float = 0.0,
         grid: str = "major", fontsize: float | None = None) -> None:
    """Label an axes (title at ``fontsize``); a legend of font size ``legend`` (0: none) and a grid ('' for none)."""
    if xlabel:
        ax.set_xlabel(xlabel)
    if ylabel:
        ax.set_ylabel(ylabel)
    if title:
        ax.set_title(title, **({} if fontsize is None else {"fontsize": fontsize}))
    if legend and ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=legend)
    if grid:
        ax.grid(alpha=0.3, which=grid)


def save(fig: Any, path: str | os.PathLike[str], dpi: int = 100) -> None:
    """Write the figure and free it."""
    fig.savefig(path, dpi=dpi)
    pyplot().close(fig)
