"""Command line of SPH-DSPH: ``python -m lammps_dsph JOB [options]`` (``JOB --help``
for a job's options)."""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Callable, Sequence

from .session import repo_root


def _run(args: argparse.Namespace) -> int:
    from .cases import flagship

    return flagship(repo_root())


def _case(args: argparse.Namespace) -> int:
    from .cases import CASES, run_case

    names = list(CASES) if args.name == "all" else [args.name]
    for name in names:
        if name not in CASES:
            print(f"unknown case '{name}'; known: {', '.join(CASES)}")
            return 2
        print(CASES[name].title)
        run_case(name, repo_root())
        print(f"  results: examples/{name}/results.json")
    return 0


def _function_tests(args: argparse.Namespace) -> int:
    from .functiontests import run_example

    example = os.path.join(repo_root(), "examples", "function-tests")
    run_example(example)
    print(f"Figure: {os.path.join(example, 'function-tests.png')}")
    print(f"Metrics: {os.path.join(example, 'results.json')}")
    return 0


def _bars(args: argparse.Namespace) -> int:
    from .bars import run_example

    run_example(os.path.join(repo_root(), "examples", "bars"))
    print("Figure: examples/bars/convergence.png   Metrics: examples/bars/results.json")
    return 0


def _report(args: argparse.Namespace) -> int:
    from .report import main, refresh

    if args.only:
        print(f"Report: {refresh(repo_root(), args.only)}")
        return 0
    print(f"Report: {main(repo_root(), quick=args.quick, dt_series=args.dt_series)}")
    return 0


def _stability(args: argparse.Namespace) -> int:
    from .stability import main

    return main(args)


def _taylor(args: argparse.Namespace) -> int:
    from .taylor import main

    return main(args)


def _bench(args: argparse.Namespace) -> int:
    from .bench import main

    return main(args)


def _schemes(args: argparse.Namespace) -> int:
    from .schemes import load

    table = load()
    print(f"Named schemes of pair_style sph/solid ({table.path}; -var scheme NAME, default {table.default}):")
    for s in table.schemes.values():
        print(f"  {s.name:34s} {s.label:44s} {s.keywords or '(the package defaults)'}")
    return 0


def _unittest(args: argparse.Namespace) -> int:
    from .unittest import job

    return job(args)


def _piston(args: argparse.Namespace) -> int:
    from .piston_check import job

    return job(args)


def _taylor_profile(args: argparse.Namespace) -> int:
    from .taylor_profile import job

    return job(args)


def _spall(args: argparse.Namespace) -> int:
    from .spall import job

    return job(args)


def _jc_tension(args: argparse.Namespace) -> int:
    from .jc_tension import job

    return job(args)


def _fragments(args: argparse.Namespace) -> int:
    from .fragments import job

    return job(args)


def _shock_tube(args: argparse.Namespace) -> int:
    from .shock_tube import job

    return job(args)


def _spinning_disk(args: argparse.Namespace) -> int:
    from .spinning_disk import job

    return job(args)


def _tension_lattice(args: argparse.Namespace) -> int:
    from .tension_lattice import job

    return job(args)


def _interface_lattice(args: argparse.Namespace) -> int:
    from .interface_lattice import job

    return job(args)


def _time_step_limit(args: argparse.Namespace) -> int:
    from .time_step_limit import job

    return job(args)


def _plugin_dir(args: argparse.Namespace) -> int:
    from .plugin import plugin_dir

    print(plugin_dir())
    return 0


def _no_options(parser: argparse.ArgumentParser) -> None:
    return None


def _case_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("name", help="case folder name under examples/, or 'all'")


def _options(module: str) -> Callable[[argparse.ArgumentParser], None]:
    def add(parser: argparse.ArgumentParser) -> None:
        import importlib

        importlib.import_module(f".{module}", __package__).add_arguments(parser)
    return add


# job: (one line of help, its options, what it does)
JOBS: dict[str, tuple[str, Callable[[argparse.ArgumentParser], None], Callable[[argparse.Namespace], int]]] = {
    "run": ("the main job (make run): case 1 of the paper, SPH vs DSPH side by side", _no_options, _run),
    "case": ("run one of the paper's Section 4 cases (or 'all'): results.json, figures, logs",
             _case_options, _case),
    "function-tests": ("the paper's function tests and their 2D/3D analogues (examples/function-tests)",
                       _no_options, _function_tests),
    "bars": ("elastic bars: convergence of the exact 1D-strain answers (examples/bars)", _no_options, _bars),
    "report": ("error against run time, the verification report (report/index.md)", _options("report"), _report),
    "stability": ("the stability table on stiff and extreme cases (--examples: the example folders)",
                  _options("stability"), _stability),
    "taylor": ("Taylor bar impact against experiment, with smd/tlsph; --dt-series adds the time-step series",
               _options("taylor"), _taylor),
    "taylor-profile": ("profile error of a Taylor-bar final dump against the measured profile (examples/taylor-bar)",
                       _options("taylor_profile"), _taylor_profile),
    "piston": ("the elastic-plastic piston against its exact answer: resolution and time-step series, variants "
               "(examples/piston)", _options("piston_check"), _piston),
    "spall": ("symmetric plate impact with a spall limit against the acoustic answer, flat and ramp flyers "
              "(examples/spall)", _options("spall"), _spall),
    "jc-tension": ("a bar in tension with Johnson-Cook damage against the Johnson-Cook failure strain "
                   "(examples/jc-tension)", _options("jc_tension"), _jc_tension),
    "fragments": ("brittle-rod fragment sizes at two strain rates against Grady's prediction (examples/brittle-rod)",
                  _options("fragments"), _fragments),
    "shock-tube": ("the Liu & Liu and Sod shock tubes against the exact Riemann solution, default and SPH "
                   "summation (examples/shock-tube)", _options("shock_tube"), _shock_tube),
    "spinning-disk": ("energy and angular momentum of a free spinning elastic disk, per scheme, with resolution and "
                      "time-step series (examples/spinning-disk)", _options("spinning_disk"), _spinning_disk),
    "tension-lattice": ("the tensile instability on a periodic lattice in uniform tension: growth rate of "
                        "small modes per scheme and option (examples/tension-lattice)", _options("tension_lattice"),
                        _tension_lattice),
    "interface-lattice": ("a loaded contact at rest: growth rate of round-off and lattice modes at a "
                          "compressed interface between two types, per scheme and option "
                          "(examples/interface-lattice)", _options("interface_lattice"), _interface_lattice),
    "time-step-limit": ("the stability limit of the time step against the energy argument of the linearised "
                        "scheme (examples/time-step-limit)", _options("time_step_limit"), _time_step_limit),
    "bench": ("particle-steps per second against LAMMPS's own SPH styles (bench/results.json)",
              _options("bench"), _bench),
    "schemes": ("list the named schemes of examples/common/in.schemes", _no_options, _schemes),
    "unittest": ("the YAML regression tests of the styles (--generate writes references)",
                 _options("unittest"), _unittest),
    "plugin-dir": ("print the directory holding dsphplugin.so", _no_options, _plugin_dir),
}


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m lammps_dsph", description=__doc__)
    sub = parser.add_subparsers(dest="job", required=True, metavar="JOB")
    for name, (text, options, _) in JOBS.items():
        options(sub.add_parser(name, help=text, description=text))
    args = parser.parse_args(argv)
    return JOBS[args.job][2](args)


if __name__ == "__main__":
    sys.exit(main())
