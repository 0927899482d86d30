"""The job table of ``python -m lammps_dsph`` (lammps_dsph.__main__): every job's module
has its function and options, ``--help`` lists every job, and each job's own ``--help``
works; no job runs here."""

from __future__ import annotations

import importlib

import pytest

from lammps_dsph.__main__ import JOBS, main
from lammps_dsph.plugin import plugin_dir


@pytest.mark.parametrize("name", list(JOBS))
def test_every_job_has_its_function_and_its_help(name, capsys):
    job = JOBS[name]
    module = importlib.import_module(f"lammps_dsph.{job.module}")
    assert callable(getattr(module, job.function))
    with pytest.raises(SystemExit) as stop:
        main([name, "--help"])
    assert stop.value.code == 0
    assert f"python -m lammps_dsph {name}" in capsys.readouterr().out


def test_help_lists_every_job(capsys):
    with pytest.raises(SystemExit):
        main(["--help"])
    out = capsys.readouterr().out
    assert all(f"  {name} " in out for name in JOBS)


def test_an_unknown_job_is_an_error_that_names_the_jobs(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["nonesuch"])
    assert stop.value.code == 2
    assert "plugin-dir" in capsys.readouterr().err


def test_the_cheap_jobs_run(capsys):
    assert main(["plugin-dir"]) == 0
    assert capsys.readouterr().out.strip() == plugin_dir()
    assert main(["schemes"]) == 0
    assert "dsph" in capsys.readouterr().out
    assert main(["piston", "--exact"]) == 0
    assert "HEL" in capsys.readouterr().out
