"""What the verification jobs share: an example case (its folder and deck), a variant
of a run (scheme, pair keywords, deck variables) and writing results.json."""

from __future__ import annotations

import json
import math
import pathlib
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from .. import schemes
from ..session import repo_root


def example_dir(name: str) -> pathlib.Path:
    """examples/<name> of the checkout."""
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


def write_json(path: str | pathlib.Path, data: object, indent: int = 1, strict: bool = False) -> None:
    """Write results (strict: NaN as null) with a final newline."""
    text = json.dumps(finite(data) if strict else data, indent=indent, default=_default)
    pathlib.Path(path).write_text(text + "\n")


def _default(value: object) -> object:
    if hasattr(value, "item"):
        return value.item()
    return str(value)
