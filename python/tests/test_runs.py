"""The run layer (lammps_dsph.runs), the scheme table (examples/common/in.schemes,
lammps_dsph.schemes) and the time-step series (lammps_dsph.verify.taylor): a run that fails
is a record, never an exception, and LAMMPS and Python read the same table."""

from __future__ import annotations

import math
import subprocess

import pytest

from conftest import example
from lammps_dsph import inprocess, runs, schemes
from lammps_dsph.session import open_lammps
from lammps_dsph.verify import taylor, workprecision
from lammps_dsph.verify.common import Progress

BARS = example("bars", "in.bars")


def _deck(tmp_path, text, name="in.deck"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_lammps_reads_the_table_python_reads(tmp_path):
    # every scheme of the table, through LAMMPS itself: the deck includes the table and
    # prints the keywords LAMMPS assigned; they must be Python's, word for word
    table = schemes.load()
    deck = _deck(tmp_path, 'include ${schemes}\nprint "KEYWORDS [${scheme_keywords}]"\n')
    for name, scheme in table.schemes.items():
        run = runs.run_deck(deck, {"scheme": name}, out_dir=tmp_path / name, require=())
        assert run.completed, (name, run.error)
        printed = [x for x in run.text.splitlines() if x.startswith("KEYWORDS [")][-1]
        assert " ".join(printed[len("KEYWORDS ["):-1].split()) == scheme.keywords, name
    assert table.default == "dsph" and table["dsph"].keywords == ""


def test_unknown_scheme_is_a_lammps_error_and_a_python_error(run_deck):
    # by hand: lmp stops with the ERROR and an error status
    proc = run_deck(f"include {BARS}\n", variables={"scheme": "nonesuch", "n": "10"})
    assert proc.returncode != 0 and "ERROR: unknown scheme nonesuch" in proc.stdout
    # in this process: LAMMPS raises (the table must not 'quit', which would end Python)
    lmp = open_lammps(("-log", "none", "-screen", "none", "-var", "scheme", "nonesuch",
                       "-var", "schemes", schemes.table_path()))
    try:
        with pytest.raises(Exception, match="unknown_scheme"):
            lmp.file(BARS)
    finally:
        lmp.close()
    # the run layer: a recorded error, before any LAMMPS is started
    for run in (runs.run_deck(BARS, {"scheme": "nonesuch"}),
                inprocess.run_inprocess(BARS, {"scheme": "nonesuch"}, lambda session: 0)):
        assert not run.completed and run.error.startswith("ERROR: unknown scheme nonesuch")
    with pytest.raises(KeyError, match="unknown scheme 'nonesuch'"):
        schemes.load()["nonesuch"]


def test_adding_a_scheme_is_one_line():
    text = open(schemes.table_path()).read()
    line = 'if "${scheme} == dsph_soft" then "variable scheme_keywords string \'viscosity 1 1 0.1\'"   # soft DSPH'
    more = schemes.parse(text.replace("variable pairx  index \"\"\n", "variable pairx  index \"\"\n" + line + "\n"))
    assert more.names() == ["dsph_soft", *schemes.load().names()]
    assert more["dsph_soft"].label == "soft DSPH" and more["dsph_soft"].settings() == {"viscosity": "1 1 0.1"}
    assert schemes.load()["paper_sph"].settings() == {"scheme density": "sph", "scheme strain": "sph",
                                                      "interface": "paper", "momentum": "standard"}
    with pytest.raises(ValueError, match="not a scheme line"):
        schemes.parse(text + 'if "${scheme} == broken" then "print oops"\n')


def test_lammps_error_is_recorded_not_raised(tmp_path):
    deck = _deck(tmp_path, f"include {BARS}\npair_style sph/solid bogus yes\nrun 10\n")
    run = runs.run_deck(deck, {"n": 10}, out_dir=tmp_path / "out", label="bad keyword")
    assert not run.completed and run.label == "bad keyword"
    assert run.error.startswith("ERROR") and "bogus" in run.error
    assert run.log.endswith("log.lammps") and "bogus" in run.text


def test_timeout_is_recorded_not_raised(tmp_path):
    deck = _deck(tmp_path, f"include {BARS}\nrun 100000000\n")
    run = runs.run_deck(deck, {"n": 50}, out_dir=tmp_path / "out", timeout=3.0)
    assert not run.completed and run.error == "timeout after 3 s"
    assert 2.5 < run.wall_time < 30.0
    # the LAMMPS process (started by the venv's lmp wrapper) was ended too: nothing is left
    # running this deck
    ps = subprocess.run(["ps", "-eo", "args"], capture_output=True, text=True).stdout
    assert str(deck) not in ps


def test_completed_run_measures_loops_and_reads_its_files(tmp_path):
    deck = _deck(tmp_path, f"include {BARS}\nrun 40\nrun 60\n"
                           "write_dump all custom ${out}/final.dump id type x vx modify sort id\n")
    run = runs.run_deck(deck, {"n": 20, "scheme": "sph"}, out_dir=tmp_path / "out")
    assert run.completed, run.error
    assert [lp.steps for lp in run.loops] == [40, 60] and run.steps == 100
    assert run.atoms == 8 * 20 and len(run.final) == 160 and run.final.step == 100
    assert run.loop_time == pytest.approx(sum(lp.seconds for lp in run.loops)) and run.loop_time <= run.wall_time
    assert run.time == run.loop_time and run.scheme == "sph"
    thermo = runs.thermo_blocks(run.text)
    assert len(thermo) == 2 and thermo[-1]["Step"][-1] == 100


def test_missing_output_is_a_failed_run(tmp_path):
    run = runs.run_deck(BARS, {"n": 10}, out_dir=tmp_path)      # in.bars writes no final.dump
    assert not run.completed and run.error == "no final.dump written"


def test_inprocess_run_records_errors_and_times_run_commands():
    def measure(session: inprocess.Session) -> int:
        session.run(0, post=False)
        session.run(25, pre=False, post=False)
        return int(session.natoms())

    good = inprocess.run_inprocess(BARS, {"n": 10}, measure, label="good")
    assert good.completed and good.value() == 80 and good.steps == 25 and 0.0 < good.loop_time <= good.wall_time

    def broken(session: inprocess.Session) -> int:
        session.command("fix nope all no_such_style")
        return 0

    bad = inprocess.run_inprocess(BARS, {"n": 10}, broken, label="bad")
    assert not bad.completed and bad.result is None and bad.error.startswith("ERROR")
    with pytest.raises(RuntimeError, match="bad: ERROR"):
        bad.value()


def test_timed_repeats_only_short_completed_runs():
    calls: list[float] = []

    def make(seconds: float, ok: bool = True) -> runs.Run:
        calls.append(seconds)
        return runs.Run("r", "deck", {}, completed=ok, wall_time=seconds, loop_time=seconds)

    run, seconds, count = workprecision.timed(lambda: make(0.1))
    assert count == 3 and seconds == 0.1 and len(calls) == 3
    run, seconds, count = workprecision.timed(lambda: make(2.0))
    assert count == 1 and seconds == 2.0
    run, seconds, count = workprecision.timed(lambda: make(0.1, ok=False))
    assert count == 1 and not run.completed


def test_progress_line_and_time_left():
    lines: list[str] = []
    progress = Progress("job", lines.append)
    progress.plan([1.0, 1.0, 2.0])
    for what in ("a", "b", "c"):
        progress.step(what)
        progress.note("done")
    assert lines[0].startswith("[job 1/3] a (") and lines[0].endswith("time left unknown)")
    assert lines[2].startswith("[job 2/3] b (") and lines[2].endswith("s left)")
    assert lines[1] == "    done"


def test_time_step_series_order_of_a_known_error():
    # q(f) = 1 + 0.3 f^2: the changes against the smallest factor and the observed order 2
    points = [taylor.Point(f, int(10 / f), 1.0, True, "", {"q": 1.0 + 0.3 * f ** 2}) for f in taylor.FACTORS]
    series = taylor.Series("quadratic", points)
    assert series.order("q") == pytest.approx(2.0, rel=1e-12)
    assert series.change(points[0], "q") == pytest.approx(0.3 * (0.3 ** 2 - 0.075 ** 2), rel=1e-12)
    failed = taylor.Series("failed", [*points[:2], taylor.Point(0.075, 0, 0.0, False, "ERROR: x")])
    assert math.isnan(failed.order("q"))
    text = "\n".join(taylor.series_table([series, failed], ["q"]))
    assert "| quadratic | 0.3 |" in text and "FAILED: ERROR: x" in text and "order in the time step: q 2.00" in text


def test_cfl_variable_sets_the_time_step_of_the_bars(tmp_path):
    # in.bars: dt = cfl dx / c_L(steel); the default cfl 0.1 is the value of every result
    deck = _deck(tmp_path, f'include {BARS}\nprint "DT $(dt:%.10g)"\n')
    dts = {}
    for cfl in (None, 0.1, 0.05):
        variables = {"n": 50} if cfl is None else {"n": 50, "cfl": cfl}
        run = runs.run_deck(deck, variables, out_dir=tmp_path / str(cfl), require=())
        dts[cfl] = float([x for x in run.text.splitlines() if x.startswith("DT ")][-1].split()[1])
    assert dts[None] == dts[0.1] and dts[0.05] == pytest.approx(0.5 * dts[0.1], rel=1e-9)
    assert dts[0.1] == pytest.approx(0.1 * (0.05 / 50) / 5778.0, rel=1e-3)
