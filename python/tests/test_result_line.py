"""The parser of the decks' one-line results (lammps_dsph.result_line)."""

from __future__ import annotations

import subprocess

import pytest

from lammps_dsph.result_line import ResultLine

OUTPUT = """LAMMPS (29 Aug 2024)
print "SPALL_RESULT d ${d} ..."
SPALL_RESULT d 0.002 steps 3000 criterion principal cL 4.7e3
Total wall time: 0:00:01
SPALL_RESULT d 9 steps 1
"""


def test_the_first_tagged_line_gives_numbers_and_text_by_key() -> None:
    res = ResultLine.parse(OUTPUT, "SPALL_RESULT")
    assert res.number("d") == 0.002          # the first tagged line, not the echoed command
    assert res.number("cL") == 4700.0
    assert res.integer("steps") == 3000
    assert res.text("criterion") == "principal"
    assert list(res.values) == ["d", "steps", "criterion", "cL"]


def test_a_missing_line_names_the_tag_and_shows_the_output_tail() -> None:
    with pytest.raises(RuntimeError, match=r"no JC_RESULT line in the output:\nTotal wall time") as err:
        ResultLine.parse(OUTPUT, "JC_RESULT", tail=50)
    assert "LAMMPS" not in str(err.value)    # only the tail
    # a longer tag that starts with the same letters is another line
    with pytest.raises(RuntimeError, match="no SPALL line"):
        ResultLine.parse(OUTPUT, "SPALL")


@pytest.mark.parametrize("key, call, message", [
    ("criterion", "number", "SPALL_RESULT: criterion is not a number: 'principal'"),
    ("d", "integer", "SPALL_RESULT: d is not a whole number: 0.002"),
    ("rho0", "number", "SPALL_RESULT: no key 'rho0'"),
    ("rho0", "text", "SPALL_RESULT: no key 'rho0'"),
])
def test_bad_values_name_the_tag_and_the_key(key: str, call: str, message: str) -> None:
    res = ResultLine.parse(OUTPUT, "SPALL_RESULT")
    with pytest.raises(RuntimeError, match=message):
        getattr(res, call)(key)


def test_a_key_without_value_is_an_error() -> None:
    with pytest.raises(RuntimeError, match="SPALL_RESULT: key 'steps' has no value"):
        ResultLine.parse("SPALL_RESULT d 1 steps\n", "SPALL_RESULT")


def test_a_failed_run_is_reported_with_its_output_not_parsed() -> None:
    ok = subprocess.CompletedProcess(["lmp"], 0, stdout=OUTPUT, stderr="")
    assert ResultLine.of_process(ok, "SPALL_RESULT").number("d") == 0.002
    failed = subprocess.CompletedProcess(["lmp"], 1, stdout=OUTPUT, stderr="ERROR: Pair sph/solid: bad\n")
    with pytest.raises(RuntimeError, match=r"(?s)the deck exited with 1:.*ERROR: Pair sph/solid: bad"):
        ResultLine.of_process(failed, "SPALL_RESULT")
