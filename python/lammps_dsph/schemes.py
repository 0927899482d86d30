"""The named schemes of pair_style sph/solid, read from the table the decks include.

examples/common/in.schemes is the one source of truth: each of its scheme lines

    if "${scheme} == NAME" then "variable scheme_keywords string 'KEYWORDS'"   # LABEL

maps a name (``-var scheme NAME``) to the pair_style keywords it sets on top of the
package defaults, and gives the label used in tables and figures.  LAMMPS reads the
lines when a deck includes the file; this module parses the same lines.
"""

from __future__ import annotations

import argparse
import functools
import os
import re
from collections.abc import Mapping
from dataclasses import dataclass

from .session import repo_root

TABLE_NAME = os.path.join("examples", "common", "in.schemes")

_SCHEME = re.compile(r'^if\s+"\$\{scheme\}\s*==\s*(\w+)"\s+then\s+'
                     r"\"variable\s+scheme_keywords\s+string\s+'([^']*)'\"\s*#\s*(.+?)\s*$")
_DEFAULT = re.compile(r"^variable\s+scheme\s+index\s+(\w+)")
_NVALUES = {"viscosity": 3, "artificial_stress": 3}   # pair_style keywords with more than one value


@dataclass(frozen=True)
class Scheme:
    """One named scheme: ``-var scheme name`` gives pair_style sph/solid ``keywords``."""

    name: str
    label: str
    keywords: str

    def settings(self) -> dict[str, str]:
        """The keywords as a keyword -> value(s) map ('scheme density' -> 'sph',
        'viscosity' -> '1 1 0.1')."""
        words = self.keywords.split()
        out: dict[str, str] = {}
        k = 0
        while k < len(words):
            if words[k] == "scheme":
                out[f"scheme {words[k + 1]}"] = words[k + 2]
                k += 3
                continue
            n = _NVALUES.get(words[k], 1)
            out[words[k]] = " ".join(words[k + 1:k + 1 + n])
            k += 1 + n
        return out


@dataclass(frozen=True)
class Table:
    """The schemes of in.schemes, in the file's order, and the default name."""

    path: str
    default: str
    schemes: Mapping[str, Scheme]

    def __getitem__(self, name: str) -> Scheme:
        try:
            return self.schemes[name]
        except KeyError:
            raise KeyError(f"unknown scheme '{name}'; the names in {self.path} are: "
                           f"{', '.join(self.schemes)}") from None

    def __contains__(self, name: object) -> bool:
        return name in self.schemes

    def names(self) -> list[str]:
        return list(self.schemes)

    def label(self, name: str) -> str:
        return self[name].label

    def labels(self) -> list[str]:
        return [s.label for s in self.schemes.values()]


def table_path(root: str | None = None) -> str:
    """examples/common/in.schemes of the checkout (or of ``root``)."""
    return os.path.join(root or repo_root(), TABLE_NAME)


def parse(text: str, path: str = TABLE_NAME) -> Table:
    """The schemes of a table's text; a line that looks like a scheme line but does not
    parse is an error (it would be a scheme that Python does not know)."""
    schemes: dict[str, Scheme] = {}
    default = ""
    for number, line in enumerate(text.splitlines(), start=1):
        found = _DEFAULT.match(line)
        if found:
            default = found.group(1)
            continue
        if not line.startswith('if "${scheme}'):
            continue
        match = _SCHEME.match(line)
        if match is None:
            raise ValueError(f"{path}:{number}: not a scheme line: {line}")
        name, keywords, label = match.groups()
        if name in schemes:
            raise ValueError(f"{path}:{number}: scheme '{name}' defined twice")
        schemes[name] = Scheme(name, label, " ".join(keywords.split()))
    if default not in schemes:
        raise ValueError(f"{path}: the default scheme '{default}' is not in the table")
    return Table(path, default, schemes)


@functools.lru_cache(maxsize=4)
def _load(path: str) -> Table:
    with open(path) as fh:
        return parse(fh.read(), path)


def load(root: str | None = None) -> Table:
    """The scheme table of the checkout (read once per path)."""
    return _load(table_path(root))


def job(args: argparse.Namespace) -> int:
    """Print the table (python -m lammps_dsph schemes)."""
    table = load()
    print(f"Named schemes of pair_style sph/solid ({table.path}; -var scheme NAME, default {table.default}):")
    for s in table.schemes.values():
        print(f"  {s.name:34s} {s.label:44s} {s.keywords or '(the package defaults)'}")
    return 0
