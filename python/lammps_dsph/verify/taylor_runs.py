"""The Taylor bar's runs: the shots, one run of in.taylor-bar or in.taylor-bar-tlsph, and series of runs."""

from __future__ import annotations

import json
import math
import pathlib
import re
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field

from .. import schemes
from ..runs import run_deck
from . import taylor_profile
from .common import Progress, example_dir, fmt

L0_MM = 25.4
D0_MM = 7.62
PEER = "tlsph"
SCHEMES: tuple[str, ...] = ("sph", "cspm", "dsph", PEER)
PEER_LABEL = "smd/tlsph (MACHDYN)"
COLORS: dict[str, str] = {"sph": "tab:blue", "cspm": "tab:orange", "dsph": "tab:green", PEER: "tab:red"}


def label(scheme: str) -> str:
    return PEER_LABEL if scheme == PEER else schemes.load().label(scheme)


def taylor_dir() -> pathlib.Path:
    return example_dir("taylor-bar")


@dataclass(frozen=True)
class Shot:
    """One Taylor shot; L_exp/D_exp in mm, None where no checked measurement exists."""

    name: str
    material: str
    velocity: float
    L_exp: float | None
    D_exp: float | None


CASES: dict[str, Shot] = {
    "cu-190": Shot("cu-190", "copper", 190.0, 16.21, 13.56),
    "cu-146": Shot("cu-146", "copper", 146.0, None, None),
    "cu-130": Shot("cu-130", "copper", 130.0, None, None),
    "steel-208": Shot("steel-208", "steel", 208.0, 22.48, 11.1),
}


@dataclass
class TaylorRun:
    """The outcome of one run; lengths in mm, wall time in s; cfl None: the deck's factor."""

    case: str
    scheme: str
    n: int
    dx_mm: float
    particles: int = 0
    steps: int = 0
    wall_time: float = 0.0
    length: float = math.nan
    diameter: float = math.nan
    t_final_us: float = math.nan
    energy_balance: float = math.nan
    completed: bool = False
    error: str = ""
    cfl: float | None = None
    profile_error: float = math.nan    # area between computed and measured r(z) / measured area
    # at the end, fractions of the initial kinetic energy (TAYLOR_ENERGY): plastic, elastic,
    # heat (the rest of U: viscous heat and other dissipation), wall, friction, kinetic
    energy: dict[str, float] = field(default_factory=dict)

    def length_error(self, case: Shot) -> float:
        """Signed relative error of L_f against the experiment (nan without one)."""
        return _rel(self.length, case.L_exp)

    def diameter_error(self, case: Shot) -> float:
        return _rel(self.diameter, case.D_exp)


def _rel(value: float, ref: float | None) -> float:
    if ref is None or not math.isfinite(value):
        return math.nan
    return (value - ref) / ref


def spacing(n: int) -> float:
    """Spacing (m) for about n particles across, with L0/dx whole: L0 / round(n L0 / D0)."""
    return L0_MM * 1e-3 / round(n * L0_MM / D0_MM)


def deck_variables(case: Shot, scheme: str, n: int, cfl: float | None = None) -> dict[str, str]:
    variables = {"material": case.material, "V": f"{case.velocity:g}", "dx": f"{spacing(n):.8g}"}
    if scheme != PEER:
        variables["scheme"] = scheme
    if cfl is not None:
        variables["cfl"] = f"{cfl:g}"
    return variables


_FINAL = re.compile(r"^TAYLOR_FINAL (.*)$", re.M)
_ENERGY = re.compile(r"^TAYLOR_ENERGY (.*)$", re.M)


def parse_final(text: str, pattern: re.Pattern[str] = _FINAL) -> dict[str, float]:
    """The key/value pairs of the deck's TAYLOR_FINAL (or another pattern's) line ({} if absent)."""
    found = pattern.findall(text)
    if not found:
        return {}
    tokens = found[-1].split()
    return {k: float(v) for k, v in zip(tokens[::2], tokens[1::2])}


def run_case(case: Shot, scheme: str, n: int, workdir: pathlib.Path, timeout: float = 1800.0,
             cfl: float | None = None) -> TaylorRun:
    """Run one case with a scheme of the table or the peer 'tlsph' at n particles
    across the diameter; the run's files (log.lammps, final.dump) stay in workdir."""
    deck = taylor_dir() / ("in.taylor-bar-tlsph" if scheme == PEER else "in.taylor-bar")
    run = run_deck(deck, deck_variables(case, scheme, n, cfl), out_dir=workdir,
                   label=f"{case.name} {scheme} n={n}", timeout=timeout)
    out = TaylorRun(case.name, scheme, n, spacing(n) * 1e3, wall_time=run.wall_time, cfl=cfl)
    values = parse_final(run.text)
    out.particles = int(values.get("natoms", run.atoms))
    if not run.completed or not values:
        out.error = (run.error or "no TAYLOR_FINAL line")[:160]
        return out
    out.steps = int(values["step"])
    out.length = values["length"] * 1e3
    out.diameter = values["diam"] * 1e3
    out.t_final_us = values["time"] * 1e6
    out.energy_balance = values["ebal"]
    out.energy = parse_final(run.text, _ENERGY)
    out.completed = all(math.isfinite(v) for v in (out.length, out.diameter))
    if not out.completed:
        out.error = "non-finite length or diameter"
    out.profile_error = _profile_error(case, workdir, spacing(n))
    return out


def _final_dump(workdir: pathlib.Path) -> pathlib.Path:
    """The final dump of a run (run_case runs the deck with -var out workdir)."""
    return workdir / "final.dump"


def _profile_error(case: Shot, workdir: pathlib.Path, dx: float) -> float:
    """The profile error of the run's final shape against the measured profile
    (examples/taylor-bar/measured-profiles.csv; nan without one or without a dump)."""
    dump = _final_dump(workdir)
    if case.L_exp is None or not dump.exists() or case.material not in ("copper", "steel"):
        return math.nan
    try:
        return float(taylor_profile.compare_dump(str(dump), case.material, dx)[2].error)
    except (OSError, ValueError):
        return math.nan


def load_run(path: pathlib.Path) -> TaylorRun | None:
    """A run saved by save_run, or None."""
    try:
        return TaylorRun(**json.loads(path.read_text()))
    except (OSError, ValueError, TypeError):
        return None


def save_run(run: TaylorRun, path: pathlib.Path) -> None:
    path.write_text(json.dumps(asdict(run)))


def run_folder(case: str, scheme: str, n: int, cfl: float | None = None) -> str:
    return f"{case}-{scheme}-n{n}" + (f"-cfl{cfl:g}" if cfl is not None else "")


def series(case: Shot, scheme: str, resolutions: Sequence[int], workdir: pathlib.Path, progress: Progress,
           reuse: bool = False, cfls: Sequence[float | None] = (None,)) -> list[TaylorRun]:
    """One scheme on one case over resolutions and time-step factors (with reuse, a saved run.json is taken)."""
    runs = []
    for n in resolutions:
        for cfl in cfls:
            folder = workdir / run_folder(case.name, scheme, n, cfl)
            what = f"taylor {case.name} {scheme} n={n}" + (f" cfl {cfl:g}" if cfl is not None else "")
            saved = load_run(folder / "run.json") if reuse else None
            if saved is not None and saved.completed:
                progress.step(f"{what} (reused)")
                if math.isnan(saved.profile_error):
                    saved.profile_error = _profile_error(case, folder, spacing(n))
                    save_run(saved, folder / "run.json")
                runs.append(saved)
                continue
            progress.step(what)
            run = run_case(case, scheme, n, folder, cfl=cfl)
            progress.note(f"{'completed' if run.completed else 'FAILED: ' + run.error} ({run.wall_time:.1f} s)")
            save_run(run, folder / "run.json")
            runs.append(run)
    return runs


def _fmt(value: float, spec: str = ".2f") -> str:
    return fmt(value, spec)


def _pct(value: float) -> str:
    return fmt(100 * value, "+.1f")
