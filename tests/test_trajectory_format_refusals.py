"""``--format tum|kitti|euroc`` writes poses by position (SPEC §12). A
command whose rows are measures or Euler angles has none to write: asking
for one is a usage error naming the format and what to ask for instead
(it was an internal error, KeyError 'tx' or StopIteration, exit 1)."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.cli_helpers import ok, run

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
TRUTH, ESTIMATE = str(EXAMPLES / "truth.tum"), (EXAMPLES / "estimate.tum").read_text()


@pytest.mark.parametrize("fmt", ["tum", "kitti", "euroc"])
@pytest.mark.parametrize("args", [
    ["distance", "--against", TRUTH, "--in-format", "tum"],
    ["distance", "--against", TRUTH, "--in-format", "tum", "--match-time", "10ms"],
    ["distance", "q:1,0,0,0", "--in-format", "tum"],
    ["euler", "--in-format", "tum"],
    ["euler", "q:1,0,0,0"],
])
def test_a_command_without_poses_to_write_refuses_a_trajectory_format(args, fmt):
    result = run(*args, "--format", fmt, input=ESTIMATE)
    assert result.exit_code == 2, (result.stdout, result.stderr)
    assert f"--format {fmt} writes poses" in result.stderr
    assert "--format csv" in result.stderr
    assert result.stdout == ""


def test_the_rows_poses_are_still_written_as_tum_by_the_commands_that_have_them():
    result = ok("convert", "--in-format", "tum", "--format", "tum", input=ESTIMATE)
    first = next(line for line in result.stdout.splitlines() if not line.startswith("#"))
    assert len(first.split()) == 8  # timestamp tx ty tz qx qy qz qw
