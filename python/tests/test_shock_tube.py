"""The shock-tube example's runner (lammps_dsph.verify.shock_tube) against the exact Riemann
solution, and the report's refresh of one group of problems."""

from __future__ import annotations

import json
import os
import shutil

import pytest

from conftest import EXAMPLES
from lammps_dsph.verify import report, shock_tube


def test_example_writes_its_metrics_and_meets_the_gas_targets(tmp_path):
    # a copy of the example (and the scheme table its deck includes) so that the run
    # writes its results.json, figure and reference log there
    shutil.copytree(os.path.join(EXAMPLES, "shock-tube"), tmp_path / "shock-tube",
                    ignore=shutil.ignore_patterns("results.json", "profiles.png", "reference"))
    shutil.copytree(os.path.join(EXAMPLES, "common"), tmp_path / "common")
    data = shock_tube.run_example(str(tmp_path / "shock-tube"), scales=(1,))
    on_disk = json.loads((tmp_path / "shock-tube" / "results.json").read_text())
    assert on_disk["default_over_sph_summation"] == data["default_over_sph_summation"]
    assert (tmp_path / "shock-tube" / "profiles.png").stat().st_size > 10_000
    logs = list((tmp_path / "shock-tube" / "reference").glob("log.*.shock-tube-dsph.1"))
    assert len(logs) == 1 and "Loop time" in logs[0].read_text()
    for row in on_disk["runs"]:
        assert row["completed"], row
        # a few per cent of the density jump (measured 7.3e-3 .. 7.7e-3)
        assert row["L1_rho"] < 0.012, row
    # the targets for a gas at the coarsest resolution, measured 0.94 (Liu & Liu)
    # and 0.99 (Sod) over the tube, 0.59 and 0.46 within 0.05 of the contact
    for tube in ("liu", "sod"):
        ratio = on_disk["default_over_sph_summation"][f"{tube}_k1"]
        assert ratio["L1_rho"] < 1.1, (tube, ratio)
        assert ratio["L1_rho_contact"] < 1.0, (tube, ratio)


def test_refresh_names_its_groups(tmp_path):
    with pytest.raises(ValueError, match=r"unknown group 'piston'.*bars.*shock-tubes.*taylor"):
        report.refresh(str(tmp_path), "piston")
    # a folder without a report stops before any run
    with pytest.raises(FileNotFoundError, match="no report to refresh"):
        report.refresh(str(tmp_path), "taylor")
    assert not any(report.REFRESH_GROUPS["taylor"](p) for p in ("bars-steel", "sod"))
    assert report.REFRESH_GROUPS["shock-tubes"]("sod") and report.REFRESH_GROUPS["shock-tubes"]("shock-tube")
    assert not report.REFRESH_GROUPS["shock-tubes"]("bars-steel")
    assert report.REFRESH_GROUPS["bars"]("bars-aluminium") and not report.REFRESH_GROUPS["bars"]("sod")
    # the stability group keeps every problem's rows (it remakes its section only)
    assert not any(report.REFRESH_GROUPS["stability"](p) for p in ("bars-steel", "sod", "function-tests-1d"))
