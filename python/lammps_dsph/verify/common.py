"""What the verification jobs share: an example case (its folder and deck), a variant of a run (scheme, pair
keywords, deck variables), writing results.json, figures and the progress line of the long jobs."""

from __future__ import annotations

import json
import math
import os
import pathlib
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from types import ModuleType
from typing import Any

from .. import schemes
from ..session import repo_root


def example_dir(name: str) -> pathlib.Path:
    return pathlib.Path(repo_root()) / "examples" / name


def deck_path(name: str, deck: str = "") -> str:
    """An example's deck: examples/<name>/<deck>, by default examples/<name>/in.<name>."""
    return str(example_dir(name) / (deck or f"in.{name}"))


@dataclass
class Case:
    """An example folder under examples/ and its title."""

    name: str
    title: str

    @property
    def folder(self) -> pathlib.Path:
        return example_dir(self.name)

    @property
    def deck(self) -> str:
        return deck_path(self.name)


@dataclass(frozen=True)
class Variant:
    """One way of running a deck: a named scheme of examples/common/in.schemes, more
    pair_style keywords (the decks' ``-var pairx``) and other deck variables."""

    label: str
    scheme: str = "dsph"
    pairx: str = ""
    variables: Mapping[str, object] = field(default_factory=dict)

    def deck_variables(self) -> dict[str, object]:
        out: dict[str, object] = {"scheme": self.scheme}
        if self.pairx:
            out["pairx"] = self.pairx
        out.update(self.variables)
        return out

    def describe(self) -> dict[str, object]:
        """The variant for results.json: the scheme, its keywords and the deck variables."""
        return {"scheme": self.scheme, "keywords": schemes.load()[self.scheme].keywords,
                **({"pairx": self.pairx} if self.pairx else {}), **self.variables}


def finite(obj: Any) -> Any:
    """The object with NaN and infinities replaced by None (valid JSON), numpy scalars as
    Python numbers."""
    if hasattr(obj, "item") and not isinstance(obj, (list, dict, str)):
        obj = obj.item()
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, Mapping):
        return {k: finite(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [finite(v) for v in obj]
    return obj


def fmt(value: float, spec: str) -> str:
    """A number in a table: formatted, or – if it is not finite."""
    return format(value, spec) if math.isfinite(value) else "–"


def write_json(path: str | pathlib.Path, data: object, indent: int = 1, strict: bool = False) -> None:
    """Write results (strict: NaN as null) with a final newline."""
    text = json.dumps(finite(data) if strict else data, indent=indent, default=_default)
    pathlib.Path(path).write_text(text + "\n")


def _default(value: object) -> object:
    if hasattr(value, "item"):
        return value.item()
    return str(value)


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


def _print(line: str) -> None:
    print(line, flush=True)


class Progress:
    """The progress line of a long job, ``[report 12/233] bars (steel) SPH n=25 (43 s, about 120 s left)``: the
    steps are planned with expected costs (s); the time left is the planned cost left at the rate so far."""

    def __init__(self, job: str, write: Callable[[str], None] = _print):
        self.job = job
        self.write = write
        self.start = time.perf_counter()
        self.costs: list[float] = []
        self.count = 0
        self.done = 0.0

    def plan(self, costs: Sequence[float]) -> None:
        """Add steps to the plan, with their expected costs (estimated seconds)."""
        self.costs += [max(float(c), 1e-9) for c in costs]

    def elapsed(self) -> float:
        return time.perf_counter() - self.start

    def left(self) -> str:
        if self.done <= 0.0:
            return "time left unknown"
        remaining = sum(self.costs[max(self.count - 1, 0):])  # the current step and those after it
        return f"about {self.elapsed() / self.done * remaining:.0f} s left"

    def step(self, what: str) -> None:
        """Start the next step (the previous one is done) and print its line."""
        if 0 < self.count <= len(self.costs):
            self.done += self.costs[self.count - 1]
        self.count += 1
        total = max(len(self.costs), self.count)
        self.write(f"[{self.job} {self.count}/{total}] {what} ({self.elapsed():.0f} s, {self.left()})")

    def note(self, what: str) -> None:
        """A line about the current step (its result), indented under it."""
        self.write(f"    {what}")


def silent() -> Progress:
    """A Progress that prints nothing (tests, library use)."""
    return Progress("quiet", lambda line: None)
