"""Under ``--on-error skip`` a stream's messages come in the order of the
lines they name: a row skipped is said among the warnings of the rows
around it, not after every warning of its block. Where the blocks are
cut (the reader's 1 MiB, the JSON paths' last line, a worker's chunk) then
changes nothing on stderr."""

from __future__ import annotations

import re

import pytest

from tests.cli_helpers import run


def lines_named(stderr: str) -> list[int]:
    return [int(m.group(1)) for m in re.finditer(r"line (\d+):", stderr)]


ROWS = "w,x,y,z\n1,0,0,0\n2,0,0,0\n0.5,oops,0.5,0.5\n0,0,0,3\nnot,a,row\n0,2,0,0\n"


@pytest.mark.parametrize("command", [["convert", "--to", "euler"], ["convert", "--to", "quat"], ["euler"]])
def test_skipped_rows_and_warnings_are_said_in_line_order(command):
    result = run(*command, "--on-error", "skip", input=ROWS)
    assert result.exit_code == 0, result.stderr
    named = lines_named(result.stderr)
    # line 3: norm 2 (a warning); 4: a word (skipped); 5: norm 3; 6: skipped; 7: norm 2
    assert named == [3, 4, 5, 6, 7], result.stderr
    assert "skipped 2 bad rows of 6" in result.stderr


def test_a_json_stream_says_the_same_whether_its_last_line_ends_or_not():
    """The JSON fast paths read a last line without a line break as a block
    of its own: its warning and the row skipped before it keep their order."""
    body = '{"quat": [1, 0, 0, 0]}\n{"quat": "no"}\n{"quat": [0, 0, 0, 2]}'
    ended, unended = run("convert", "--to", "euler", "--on-error", "skip", input=body + "\n"), \
        run("convert", "--to", "euler", "--on-error", "skip", input=body)
    assert ended.exit_code == unended.exit_code == 0
    assert lines_named(ended.stderr) == lines_named(unended.stderr) == [2, 3], (ended.stderr, unended.stderr)
    assert ended.stderr == unended.stderr


@pytest.mark.parametrize("command", [["distance", "q:1,0,0,0"], ["mean"]])
def test_commands_that_use_the_rows_say_them_in_line_order_too(command):
    result = run(*command, "--on-error", "skip", input=ROWS)
    assert result.exit_code == 0, result.stderr
    assert lines_named(result.stderr) == [3, 4, 5, 6, 7], result.stderr
