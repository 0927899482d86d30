"""The progress line of the long jobs: ``[report 12/233] bars (steel) SPH n=25 (43 s, about 120 s left)``;
the time left is the remaining planned cost at the rate measured so far."""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence


def _print(line: str) -> None:
    print(line, flush=True)


class Progress:
    """Counts the planned steps of a job and prints one line per step."""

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
