"""LAMMPS-style YAML regression tests of the styles: unittest/force-styles/tests/NAME.yaml (LAMMPS's
format) and unittest/sph-dsph/tests/NAME.yaml (the package's references at step 0 and after 4 steps).  ``check``
reruns a test in several ways (newton, threads, ranks, restart, data, replicate); ``generate`` writes references."""

from __future__ import annotations

import argparse
import datetime
import os
import pathlib
import re
import tempfile
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import yaml

from ..dumps import read_dump
from ..runs import Run, run_deck

RUN_STEPS = 4
# per-atom quantities stored in a reference file: name -> dump columns
QUANTITIES = {
    "forces": ["fx", "fy", "fz"],
    "drho": ["c_dsph_pa[1]"],
    "desph": ["c_dsph_pa[2]"],
    "stress_dev": [f"f_sph[{k}]" for k in range(1, 7)],
    "epsp": ["f_sph[7]"],
    "pos": ["x", "y", "z"],
    "vel": ["vx", "vy", "vz"],
}
INIT_KEYS = ["forces", "drho", "desph"]
RUN_KEYS = ["forces", "drho", "desph", "stress_dev", "epsp", "pos", "vel"]
KEY_ORDER = ["lammps_version", "date_generated", "description", "epsilon", "skip_tests", "physics",
             "peratom_compute", "global_compute", "global_size", "global_absolute", "global_since_first",
             "natoms", "init_global", "run_global"] + [f"init_{k}" for k in [*INIT_KEYS, "compute"]] + \
    [f"run_{k}" for k in [*RUN_KEYS, "compute"]]


class Literal(str):
    """A YAML block scalar."""


yaml.add_representer(Literal, lambda dumper, data: dumper.represent_scalar("tag:yaml.org,2002:str", data, style="|"))


@dataclass
class Config:
    path: str    # the test in LAMMPS's format (unittest/force-styles/tests/NAME.yaml)
    data: dict[str, Any]
    refs: dict[str, Any]   # the package's references (unittest/sph-dsph/tests/NAME.yaml)

    @property
    def folder(self) -> str:
        return os.path.dirname(os.path.abspath(self.path))

    @property
    def epsilon(self) -> float:
        return float(self.refs.get("epsilon", self.data.get("epsilon", 1e-12)))

    def lines(self, key: str) -> list[str]:
        text = self.data.get(key) or ""
        return [line for line in str(text).splitlines() if line.strip()]

    def words(self, key: str) -> list[str]:
        """A reference setting as words (skip_tests, physics, global_since_first)."""
        return str(self.refs.get(key) or "").split()

    @property
    def sph_fix(self) -> str:
        """ID of the fix sph/solid of the post commands."""
        for line in self.lines("post_commands"):
            m = re.match(r"\s*fix\s+(\S+)\s+\S+\s+sph/solid(\s|$)", line)
            if m:
                return m.group(1)
        raise ValueError(f"{self.path}: no fix sph/solid in post_commands")

    def integrator(self) -> list[str]:
        """fix nve for the steps when fix sph/solid leaves x and v to another fix,
        as LAMMPS's test_pair_style adds it."""
        for line in self.lines("post_commands"):
            if re.match(r"\s*fix\s+\S+\s+\S+\s+sph/solid\s.*\bmotion\s+no\b", line):
                return ["fix dsph_nve all nve"]
        return []

    def coefficients(self, with_style: bool = True) -> list[str]:
        """The force field: pair_style/pair_coeff of the file or its input_coeffs file."""
        if self.data.get("input_coeffs"):
            return [f"include {os.path.join(self.folder, self.data['input_coeffs'])}"]
        lines = [f"pair_style {self.data['pair_style']}"] if with_style else []
        return lines + [f"pair_coeff {c}" for c in self.lines("pair_coeff")]

    def post(self) -> list[str]:
        step = self.data.get("timestep")
        return self.lines("post_commands") + ([f"timestep {step}"] if step else [])


def _sibling(path: str, suite: str) -> str:
    return os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(path)), os.pardir, os.pardir, suite, "tests",
                                         os.path.basename(path)))


def reference_path(path: str) -> str:
    """The package's reference file of a test in LAMMPS's format."""
    return _sibling(path, "sph-dsph")


def test_path(path: str) -> str:
    """The test in LAMMPS's format of a reference file (or path itself if it is one)."""
    if not os.path.exists(reference_path(path)) and os.path.exists(_sibling(path, "force-styles")):
        return _sibling(path, "force-styles")
    return path


def load(path: str) -> Config:
    with open(path) as fh:
        data = yaml.safe_load(fh)
    refs: dict[str, Any] = {}
    if os.path.exists(reference_path(path)):
        with open(reference_path(path)) as fh:
            refs = yaml.safe_load(fh) or {}
    return Config(path, data, refs)


def _setup_lines(cfg: Config, newton: str, replicate: bool = False) -> list[str]:
    lines = [f"variable newton_pair index {newton}", f"variable input_dir index {cfg.folder}",
             *cfg.lines("pre_commands")]
    lines.append(f"include {os.path.join(cfg.folder, cfg.data['input_file'])}")
    if replicate:
        lines.append("replicate 2 1 1")
    return lines + cfg.coefficients() + cfg.post()


def _output_lines(tag: str, cfg: Config) -> list[str]:
    extra = f" c_{cfg.refs['peratom_compute']}[*]" if cfg.refs.get("peratom_compute") else ""
    # the dump names the fix columns f_ID[k]; QUANTITIES calls the fix "sph"
    columns = "id mass x y z vx vy vz fx fy fz c_dsph_pa[1] c_dsph_pa[2] " + " ".join(
        f"f_{cfg.sph_fix}[{k}]" for k in range(1, 8))
    lines = [f"write_dump all custom {tag}.dump {columns}{extra} modify sort id format float %.17g",
             f'print "PE_{tag} $(pe:%.17g)"']
    if cfg.refs.get("global_compute"):
        cid, size = cfg.refs["global_compute"], int(cfg.refs["global_size"])
        values = " ".join(f"$(c_{cid}[{k}]:%.17g)" for k in range(1, size + 1))
        lines.append(f'print "GLOBAL_{tag} {values}"')
    return lines


MEASURE = ["compute dsph_pa all property/atom drho desph", "thermo_style custom step pe", "thermo 0"]


def _run(deck: list[str], workdir: str, name: str, nprocs: int = 1, extra: Sequence[str] = ()) -> Run:
    path = os.path.join(workdir, name)
    pathlib.Path(path).write_text("\n".join(deck) + "\n")
    run = run_deck(path, out_dir=workdir, nprocs=nprocs, timeout=300, args=extra, require=(), label=name)
    if not run.completed:
        raise RuntimeError(f"{name} failed: {run.error}")
    return run


def _globals(runs: Iterable[Run], tag: str) -> np.ndarray | None:
    for run in runs:
        found = [x for x in run.text.splitlines() if x.startswith(f"GLOBAL_{tag} ")]
        if found:
            return np.array([float(v) for v in found[-1].split()[1:]])
    return None


def _read(workdir: str, tag: str, cfg: Config) -> dict[str, np.ndarray]:
    columns = read_dump(os.path.join(workdir, f"{tag}.dump"))
    prefix = f"f_{cfg.sph_fix}["
    return {("f_sph[" + c[len(prefix):] if c.startswith(prefix) else c): v for c, v in columns.items()}


def evaluate(cfg: Config, variant: str = "plain", workdir: str | None = None) -> dict[str, dict[str, np.ndarray]]:
    """Per-atom values at init and after RUN_STEPS steps for one way of running."""
    workdir = workdir or tempfile.mkdtemp(prefix="dsph-yaml-")
    nprocs = {"mpi2": 2, "mpi4": 4}.get(variant, 1)
    newton = "off" if variant == "newton_off" else "on"
    extra = ["-sf", "omp", "-pk", "omp", "2"] if variant == "omp" else []
    steps = [*cfg.integrator(), f"run {RUN_STEPS} post no", *_output_lines("run", cfg)]
    first = _setup_lines(cfg, newton, replicate=(variant == "replicate")) + MEASURE + \
        ["run 0 post no"] + _output_lines("init", cfg)
    if variant == "restart":
        procs = [_run([*first, "write_restart mid.restart"], workdir, "in.first")]
        second = ["read_restart mid.restart", *cfg.post(), *MEASURE, *steps]
        procs.append(_run(second, workdir, "in.second"))
    elif variant == "data":
        procs = [_run([*first, "write_data mid.data"], workdir, "in.first")]
        # the input file with the data file written after step 0 (LAMMPS's data-file stage)
        second = ["variable newton_pair index on", f"variable input_dir index {cfg.folder}",
                  "variable data_file index mid.data"]
        if not cfg.data.get("input_coeffs"):
            second.append(f"variable pair_style index '{cfg.data['pair_style']}'")
        second += [*cfg.lines("pre_commands"), f"include {os.path.join(cfg.folder, cfg.data['input_file'])}",
                   *cfg.coefficients(with_style=False), *cfg.post(), *MEASURE, *steps]
        procs.append(_run(second, workdir, "in.second"))
    else:
        procs = [_run(first + steps, workdir, "in.deck", nprocs=nprocs, extra=extra)]
    out = {"init": _read(workdir, "init", cfg), "run": _read(workdir, "run", cfg)}
    for tag in ("init", "run"):
        g = _globals(procs, tag)
        if g is not None:
            out[tag]["__global__"] = g
    return out


def _block(ids: np.ndarray, values: np.ndarray) -> Literal:
    return Literal("".join(f"{i:4d} " + " ".join(f"{v: .17e}" for v in np.atleast_1d(row)) + "\n"
                           for i, row in zip(ids.astype(int), values)))


def _parse_block(text: str) -> dict[int, np.ndarray]:
    rows = [line.split() for line in str(text).splitlines() if line.split()]
    return {int(r[0]): np.array([float(v) for v in r[1:]]) for r in rows}


def _table(res: dict[str, np.ndarray], key: str) -> np.ndarray:
    if key == "compute":
        cols = sorted((c for c in res if c.startswith("c_") and "[" in c and not c.startswith("c_dsph_pa[")),
                      key=lambda c: int(c.split("[")[1].rstrip("]")))
    else:
        cols = QUANTITIES[key]
    return np.stack([res[c] for c in cols], axis=1)


def _keys(cfg: Config, stage: str) -> list[str]:
    keys = list(INIT_KEYS if stage == "init" else RUN_KEYS)
    if cfg.refs.get("peratom_compute"):
        keys.append("compute")
    return keys


def _vector(text: object) -> np.ndarray:
    """A global vector of a reference file: "N v1 ... vN"."""
    words = str(text).split()
    return np.array([float(v) for v in words[1:1 + int(words[0])]])


def generate(path: str, lammps_version: str = "22 Jul 2025") -> None:
    """Write the package's references of a test (its file in unittest/sph-dsph/tests)
    from the plain run (1 rank, newton on)."""
    cfg = load(path)
    res = evaluate(cfg)
    data = dict(cfg.refs)
    data["lammps_version"] = lammps_version
    data["date_generated"] = datetime.date.today().isoformat()
    data["natoms"] = len(res["init"]["id"])
    for tag in ("init", "run"):
        for key in _keys(cfg, tag):
            data[f"{tag}_{key}"] = _block(res[tag]["id"], _table(res[tag], key))
        if "__global__" in res[tag]:
            g = res[tag]["__global__"]
            data[f"{tag}_global"] = " ".join([str(len(g))] + [f"{float(x):.17e}" for x in g])
    for k, v in list(data.items()):
        if isinstance(v, str) and "\n" in v:
            data[k] = Literal(v)
    # the order of the package's tester (unittest/sph-dsph/dsph_references.cpp)
    data = {k: data[k] for k in sorted(data, key=lambda k: KEY_ORDER.index(k) if k in KEY_ORDER else len(KEY_ORDER))}
    with open(reference_path(path), "w") as fh:
        fh.write("---\n")
        yaml.dump(data, fh, sort_keys=False, width=200)


def compare(cfg: Config, res: dict[str, dict[str, np.ndarray]], variant: str,
            replicated: bool = False) -> list[str]:
    """Differences from the stored references beyond epsilon, as readable lines."""
    problems = []
    natoms = int(cfg.data["natoms"])
    eps = cfg.epsilon
    absolute = str(cfg.refs.get("global_absolute", "")).lower() in ("yes", "true", "1", "on")
    for tag in ("init", "run"):
        if f"{tag}_global" in cfg.refs and not replicated:
            ref = _vector(cfg.refs[f"{tag}_global"])
            got = res[tag].get("__global__")
            if got is None:
                raise ValueError(f"{reference_path(cfg.path)}: {tag}_global given but the {variant} run printed "
                                 "no global values (global_compute missing?)")
            scale = np.maximum(np.abs(ref), 1e-300)
            # conserved-quantity errors are round-off sized: compare them absolutely
            bad = np.abs(got - ref) > eps * np.maximum(scale, 1.0 if absolute else 0.0)
            # values relative to the compute's first evaluation start again in a new input
            if variant in ("restart", "data"):
                for since_first in cfg.words("global_since_first"):
                    bad[int(since_first) - 1] = False
            for k in np.where(bad)[0]:
                problems.append(f"{variant}: {tag}_global value {k + 1}: expected {ref[k]:.16e}, got {got[k]:.16e}")
    for stage in ("init", "run"):
        keys = _keys(cfg, stage)
        got_ids = res[stage]["id"].astype(int)
        for key in keys:
            ref_rows = _parse_block(cfg.refs[f"{stage}_{key}"])
            got = _table(res[stage], key)
            scale = max(np.max(np.abs(np.array(list(ref_rows.values())))), 1e-300)
            if key == "compute":   # per column: each estimate has its own scale
                scale = np.maximum(np.max(np.abs(np.array(list(ref_rows.values()))), axis=0), 1e-300)
            if key in ("pos",):
                scale = max(scale, 1e-3)
            for row, i in enumerate(got_ids):
                base = (i - 1) % natoms + 1 if replicated else i
                expected = ref_rows[base]
                if key == "pos" and replicated and i > natoms:
                    continue   # the copy sits one box length away
                diff = np.abs(got[row] - expected)
                k = int(np.argmax(diff / scale))
                sk = float(np.atleast_1d(scale)[k] if np.ndim(scale) else scale)
                if diff[k] > eps * sk:
                    problems.append(f"{variant}: {stage}_{key} atom {i} component {k + 1}: "
                                    f"expected {expected[k]:.16e}, got {got[row][k]:.16e} "
                                    f"(|diff| {diff[k]:.2e} > {eps:g} x scale {sk:.3e})")
    return problems


def physics_checks(cfg: Config, res: dict[str, dict[str, np.ndarray]]) -> list[str]:
    """Zero net force at step 0 and, with the energy equation on (physics: energy), zero net power."""
    problems = []
    init = res["init"]
    f = _table(init, "forces")
    total = np.abs(f.sum(axis=0))
    if np.max(total) > 1e-10 * np.sum(np.abs(f)):
        problems.append(f"net force {total} is not zero (momentum not conserved)")
    if "energy" in cfg.words("physics"):
        v = _table(init, "vel")
        power = np.sum(f * v) + np.sum(init["mass"] * init["c_dsph_pa[2]"])
        scale = np.sum(np.abs(f * v)) + np.sum(np.abs(init["mass"] * init["c_dsph_pa[2]"]))
        if abs(power) > 1e-10 * scale:
            problems.append(f"net power {power:.3e} (scale {scale:.3e}): total energy not conserved")
    return problems


# the tests of test_sph_dsph (whose names skip_tests of a reference file takes) and
# the MPI decompositions
VARIANTS = ["plain", "newton_off", "omp", "mpi2", "mpi4", "restart", "data", "replicate"]


def check(path: str, variants: list[str] | None = None) -> list[str]:
    """Problems of a test (its file in LAMMPS's format, or its reference file)."""
    path = test_path(path)
    cfg = load(path)
    if not cfg.refs:
        return [f"{path}: no reference file {reference_path(path)}"]
    problems: list[str] = []
    for variant in variants or VARIANTS:
        if variant in cfg.words("skip_tests"):
            continue
        res = evaluate(cfg, variant)
        if variant == "plain":
            problems += physics_checks(cfg, res)
        problems += compare(cfg, res, variant, replicated=(variant == "replicate"))
    return problems


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("files", nargs="+")
    parser.add_argument("--generate", action="store_true", help="write the reference values (deliberate)")


def job(args: argparse.Namespace) -> int:
    status = 0
    for path in map(test_path, args.files):
        if args.generate:
            generate(path)
            print(f"wrote references into {reference_path(path)}")
        else:
            problems = check(path)
            print(f"{path}: {'ok' if not problems else str(len(problems)) + ' problems'}")
            for p in problems[:20]:
                print("  " + p)
            status |= bool(problems)
    return status
