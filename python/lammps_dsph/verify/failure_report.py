"""The report's section on the failure examples (spall, jc-tension, brittle-rod), read from their results.json."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from ..session import repo_root


def _load(case: str) -> dict[str, Any] | None:
    path = Path(repo_root()) / "examples" / case / "results.json"
    try:
        data: dict[str, Any] = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    return data


def _head(title: str, intro: str, columns: str) -> list[str]:
    """A subsection's title, its sentence and the head of its table (columns: 'a | b')."""
    return [f"### {title}", "", intro, "", f"| {columns} |", "|" + "---|" * (columns.count("|") + 1)]


def _spall(data: dict[str, Any]) -> list[str]:
    lines = _head("Spall (symmetric plate impact, 1D strain; examples/spall)",
                  "Flat flyer: the first failure against the acoustic answer (t = 3 d/c_L at x = d); ramp flyer: "
                  "the spall strength from the free-surface pull-back, ρ0 c_L Δu / 2, against the input limit "
                  "(400 MPa).", "flyer | series | n | cfl | t error | x error | pull-back / limit − 1 | wall (s)")
    for r in data.get("runs", []):
        flat = r["profile"] == "flat"
        terr = f"{r['t_first_failure'] / 3.0 - 1.0:+.2%}" if flat else "–"
        xerr = f"{r['x_first_failure'] - 1.0:+.2%}" if flat else "–"
        pull = "–" if flat else f"{r['sigma_pullback'] / r['sigma_expected'] - 1.0:+.1%}"
        lines.append(f"| {r['profile']} | {r.get('series', '')} | {r['n']} | {r['cfl']:g} | {terr} | {xerr} | "
                     f"{pull} | {r['wall_s']:.1f} |")
    return [*lines, ""]


def _jc(data: dict[str, Any]) -> list[str]:
    lines = _head("Johnson-Cook ductile failure (bar in tension; examples/jc-tension)",
                  "The equivalent plastic strain at failure against ε_f(η = 1/3) of the Johnson-Cook formula.",
                  "series | ny | cfl | ε_p at failure | ε_f(1/3) | error | wall (s)")
    rows = [f"| {r.get('series', '')} | {int(r['ny'])} | {r['cfl']:g} | {r['epsp_fail']:.4f} | "
            f"{r['epsf_exact']:.4f} | {r['error']:+.1%} | {r['wall_s']:.1f} |" for r in data.get("runs", [])]
    return [*lines, *rows, ""]


def _fragments(data: dict[str, Any]) -> list[str]:
    lines = _head("Brittle fragmentation (Grady-Kipp flaws; examples/brittle-rod)",
                  "Mean fragment size (all seeds) against Grady's survival-statistics size.",
                  "strain rate (1/s) | fragments | mean size (mm) | predicted (mm) | ratio")
    summary = data.get("summary", {})
    for rate in ("1000", "4000"):
        s = summary.get(rate)
        if s:
            lines.append(f"| {float(rate):g} | {s['fragments']} | {1e3 * s['mean_size']:.2f} | "
                         f"{1e3 * s['predicted_size']:.2f} | {s['mean_size'] / s['predicted_size']:.2f} |")
    if "size_ratio" in summary:
        lines += ["", f"Size ratio between the two rates {summary['size_ratio']:.3f}, predicted "
                      f"{summary['size_ratio_predicted']:.3f}."]
    return [*lines, ""]


def failure_section() -> str:
    """The markdown section "## Failure models" (a missing example is said, not skipped)."""
    lines = ["## Failure models (verification)", "",
             "The series of the three failure examples, read from their results.json (regenerate with "
             "`python -m lammps_dsph spall`, `jc-tension`, `fragments`; the figures and the discussion are "
             "in the examples' READMEs). Errors are against answers known beforehand; wall = the run's "
             "time as the job measured it, 1 rank.", ""]
    for case, render in (("spall", _spall), ("jc-tension", _jc), ("brittle-rod", _fragments)):
        data = _load(case)
        lines += render(data) if data is not None else [f"examples/{case}/results.json: missing", ""]
    return "\n".join(lines)
