"""The one-line results that the example decks print.

Decks that measure something themselves end with a line such as

    SPALL_RESULT d 0.005 cL 6183.2 rho0 8930 dt 1.2e-09 ...

(a tag, then key/value pairs).  ``ResultLine.parse(stdout, "SPALL_RESULT")`` finds it
and gives the values by key: numbers as floats, anything else as text.
"""

from __future__ import annotations

import subprocess
from dataclasses import dataclass, field


@dataclass(frozen=True)
class ResultLine:
    """The key/value pairs of one tagged result line of a deck's output."""

    tag: str
    values: dict[str, float | str] = field(default_factory=dict)

    @classmethod
    def parse(cls, stdout: str, tag: str, tail: int = 3000) -> ResultLine:
        """The first line of ``stdout`` that starts with ``tag``.

        Raises RuntimeError (with the last ``tail`` characters of the output) when there is
        none, and when a key has no value."""
        line = next((ln for ln in stdout.splitlines() if ln.split()[:1] == [tag]), None)
        if line is None:
            raise RuntimeError(f"no {tag} line in the output:\n" + stdout[-tail:])
        words = line.split()[1:]
        if len(words) % 2:
            raise RuntimeError(f"{tag}: key {words[-1]!r} has no value in {line!r}")
        values: dict[str, float | str] = {}
        for key, text in zip(words[0::2], words[1::2]):
            try:
                values[key] = float(text)
            except ValueError:
                values[key] = text
        return cls(tag, values)

    @classmethod
    def of_process(cls, proc: subprocess.CompletedProcess[str], tag: str) -> ResultLine:
        """The result line of a finished deck run; RuntimeError with the tails of its output
        and error streams when it did not exit with 0."""
        if proc.returncode != 0:
            raise RuntimeError(f"the deck exited with {proc.returncode}:\n"
                               + proc.stdout[-3000:] + proc.stderr[-2000:])
        return cls.parse(proc.stdout, tag)

    def _value(self, key: str) -> float | str:
        if key not in self.values:
            raise RuntimeError(f"{self.tag}: no key {key!r} (keys: {', '.join(self.values)})")
        return self.values[key]

    def number(self, key: str) -> float:
        """A numeric value; RuntimeError naming the tag and key if it is missing or text."""
        value = self._value(key)
        if not isinstance(value, float):
            raise RuntimeError(f"{self.tag}: {key} is not a number: {value!r}")
        return value

    def integer(self, key: str) -> int:
        """A numeric value that must be a whole number (a count, a step)."""
        value = self.number(key)
        if not value.is_integer():
            raise RuntimeError(f"{self.tag}: {key} is not a whole number: {value!r}")
        return int(value)

    def text(self, key: str) -> str:
        """A value as the deck printed it (numbers in Python's float form)."""
        value = self._value(key)
        return value if isinstance(value, str) else repr(value)
