"""Time-step series: a variant at several factors (``-var cfl``) and its table; order = log2 |q(f1) - q(f2)|
/ |q(f2) - q(f3)| with factors halving."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

from .common import fmt

FACTORS: tuple[float, ...] = (0.3, 0.15, 0.075)


@dataclass
class Point:
    """One run of a series: its factor, steps, time, status and measured quantities."""

    factor: float
    steps: int
    seconds: float
    completed: bool
    error: str = ""
    values: Mapping[str, float] = field(default_factory=dict)


@dataclass
class Series:
    label: str
    points: list[Point]

    def value(self, point: Point, name: str) -> float:
        return float(point.values.get(name, math.nan)) if point.completed else math.nan

    def change(self, point: Point, name: str) -> float:
        """q(factor) - q(smallest factor)."""
        finest = min(self.points, key=lambda p: p.factor)
        return self.value(point, name) - self.value(finest, name)

    def order(self, name: str) -> float:
        """log2 of the ratio of successive changes over the three largest factors (nan
        if fewer than three completed runs or a change is zero)."""
        pts = sorted(self.points, key=lambda p: -p.factor)[:3]
        if len(pts) < 3:
            return math.nan
        q = [self.value(p, name) for p in pts]
        d1, d2 = q[0] - q[1], q[1] - q[2]
        if not all(math.isfinite(v) for v in (d1, d2)) or d1 == 0.0 or d2 == 0.0:
            return math.nan
        ratio = pts[0].factor / pts[1].factor
        return math.log(abs(d1 / d2)) / math.log(ratio)


def table(series: Sequence[Series], names: Sequence[str]) -> list[str]:
    """Markdown table: one row per run, then one line per series with the orders."""
    head = ["variant", "factor", "steps", "time (s)"]
    for name in names:
        head += [name, f"change of {name}"]
    head.append("note")
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for s in series:
        for p in s.points:
            cells = [s.label, f"{p.factor:g}", str(p.steps), f"{p.seconds:.1f}"]
            for name in names:
                cells += [fmt(s.value(p, name), ".4g"), fmt(s.change(p, name), ".2e")]
            cells.append("" if p.completed else "FAILED: " + p.error.replace("|", "/")[:120])
            lines.append("| " + " | ".join(cells) + " |")
    lines.append("")
    for s in series:
        orders = "; ".join(f"{name} {fmt(s.order(name), '.2f')}" for name in names)
        lines.append(f"- {s.label}: observed order in the time step: {orders}.")
    return lines
