"""Command line of SPH-DSPH: ``python -m lammps_dsph JOB [options]``.

The job table below is the one list of the package's jobs: each names the module
(under lammps_dsph) whose ``job(args)`` does the work and whose ``add_arguments(parser)``,
if it has one, declares the job's options (``python -m lammps_dsph JOB --help``).  A
job's module is imported only when that job runs.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import cast


@dataclass(frozen=True)
class Job:
    """One job: its name, one line of help, and where its code is."""

    name: str
    help: str
    module: str              # under lammps_dsph
    function: str = "job"    # function(args: argparse.Namespace) -> int
    options: str = "add_arguments"


JOBS: dict[str, Job] = {j.name: j for j in (
    Job("run", "the main job (make run): case 1 of the paper, SPH vs DSPH side by side", "verify.cases",
        "flagship_job", ""),
    Job("case", "run one of the paper's Section 4 cases (or 'all'): results.json, figures, logs",
        "verify.cases"),
    Job("function-tests", "the paper's function tests and their 2D/3D analogues (examples/function-tests)",
        "verify.functiontests"),
    Job("bars", "elastic bars: convergence of the exact 1D-strain answers (examples/bars)", "verify.bars"),
    Job("report", "error against run time, the verification report (report/index.md)", "verify.report"),
    Job("stability", "the stability table on stiff and extreme cases (--examples: the example folders)",
        "verify.stability"),
    Job("taylor", "Taylor bar impact against experiment, with smd/tlsph; --dt-series adds the time-step series",
        "verify.taylor"),
    Job("axisymmetric", "the exact checks of the r-z mode: breathing cylinder (resolution and time-step "
        "series, both axis continuations) and homologous expansion (examples/axisymmetric)",
        "verify.axisymmetric"),
    Job("taylor-rz", "the Taylor bar in r-z: resolution and time-step series against the experiments and "
        "measured profiles (examples/taylor-bar/results-rz.json)", "verify.axisymmetric", "taylor_job",
        "add_taylor_arguments"),
    Job("rod-plate", "a steel rod onto an aluminium plate: r-z against 3D at the same spacing, and the r-z "
        "resolution series (examples/rod-plate)", "verify.axisymmetric", "rod_plate_job", "add_rod_plate_arguments"),
    Job("taylor-profile", "profile error of a Taylor-bar final dump against the measured profile "
        "(examples/taylor-bar)", "verify.taylor_profile"),
    Job("piston", "the elastic-plastic piston against its exact answer: resolution and time-step series, "
        "variants (examples/piston); --exact prints the exact answer", "verify.piston_check"),
    Job("spall", "symmetric plate impact with a spall limit against the acoustic answer, flat and ramp flyers "
        "(examples/spall)", "verify.spall"),
    Job("jc-tension", "a bar in tension with Johnson-Cook damage against the Johnson-Cook failure strain "
        "(examples/jc-tension)", "verify.jc_tension"),
    Job("fragments", "brittle-rod fragment sizes at two strain rates against Grady's prediction "
        "(examples/brittle-rod)", "verify.fragments"),
    Job("shock-tube", "the Liu & Liu and Sod shock tubes against the exact Riemann solution, default and SPH "
        "summation (examples/shock-tube)", "verify.shock_tube"),
    Job("spinning-disk", "energy and angular momentum of a free spinning elastic disk, per scheme, with "
        "resolution and time-step series (examples/spinning-disk)", "verify.spinning_disk"),
    Job("tension-lattice", "the tensile instability on a periodic lattice in uniform tension: growth rate of "
        "small modes per scheme and option (examples/tension-lattice)", "verify.tension_lattice"),
    Job("interface-lattice", "a loaded contact at rest: growth rate of round-off and lattice modes at a "
        "compressed interface between two types, per scheme and option (examples/interface-lattice)",
        "verify.interface_lattice"),
    Job("time-step-limit", "the stability limit of the time step against the energy argument of the "
        "linearised scheme (examples/time-step-limit)", "verify.time_step_limit"),
    Job("bench", "particle-steps per second against LAMMPS's own SPH styles (bench/results.json)",
        "verify.bench"),
    Job("unittest", "the YAML regression tests of the styles (--generate writes references)",
        "verify.unittest"),
    Job("reference-log", "name the examples' reference logs as LAMMPS does, or (--make) run a deck and write "
        "its reference log", "verify.reflogs"),
    Job("schemes", "list the named schemes of examples/common/in.schemes", "schemes"),
    Job("plugin-dir", "print the directory holding dsphplugin.so", "plugin"),
)}


def _job_list() -> str:
    width = max(len(name) for name in JOBS) + 2
    return "jobs:\n" + "\n".join(f"  {name:{width}s}{job.help}" for name, job in JOBS.items())


def main(argv: Sequence[str] | None = None) -> int:
    """Run the job named by the first argument with the options after it."""
    argv = list(sys.argv[1:] if argv is None else argv)
    parser = argparse.ArgumentParser(prog="python -m lammps_dsph", description=__doc__.splitlines()[0],
                                     epilog=_job_list(), formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("job", choices=list(JOBS), metavar="JOB", help="the job (listed below)")
    if not argv or argv[0].startswith("-"):
        parser.parse_args(argv)       # --help, or an error that names the jobs
        return 2
    job = JOBS.get(argv[0])
    if job is None:
        parser.parse_args(argv[:1])   # exits: invalid choice
        return 2
    module = importlib.import_module(f"lammps_dsph.{job.module}")
    sub = argparse.ArgumentParser(prog=f"python -m lammps_dsph {job.name}", description=job.help)
    options = getattr(module, job.options, None) if job.options else None
    if options is not None:
        cast(Callable[[argparse.ArgumentParser], None], options)(sub)
    run = cast(Callable[[argparse.Namespace], int], getattr(module, job.function))
    return int(run(sub.parse_args(argv[1:])))


if __name__ == "__main__":
    sys.exit(main())
