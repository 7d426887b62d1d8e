"""Gimbal-lock warnings of a long stream (SPEC §6, §19): a few in words, then
one summary with the count and the worst row, whatever the chunks and the
worker processes; under --strict --on-error skip every row is failed in its
own words. The expected rows, counts and angles come from scipy's Euler
decomposition of the rows written, never from quatcli."""

from __future__ import annotations

import os
import re

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from quatcli.io.notes import Note, one_by_one, topic_notes
from tests.cli_helpers import process

N = 30000  # about 2.5 MB of rows: several chunks, handed to worker processes


@pytest.fixture(scope="module")
def locked(tmp_path_factory):
    """Rows of ZYX Euler angles, most within 0.9° of ±90° pitch, one in seven
    far from it (pitch within ±80°): (csv path, pitch of each row, near)."""
    rng = np.random.default_rng(34)
    pitch = np.where(rng.random(N) < 0.5, 1.0, -1.0) * (90.0 - rng.uniform(0.001, 0.9, N))
    pitch[::7] = rng.uniform(-80.0, 80.0, len(pitch[::7]))
    angles = np.c_[rng.uniform(-170, 170, N), pitch, rng.uniform(-170, 170, N)]
    q = Rotation.from_euler("ZYX", angles, degrees=True).as_quat()[:, [3, 0, 1, 2]]
    path = tmp_path_factory.mktemp("lock") / "lock.csv"
    with open(path, "w") as f:
        f.write("qw,qx,qy,qz\n")
        f.writelines(",".join(repr(float(x)) for x in row) + "\n" for row in q)
    # The pitch as scipy reads it back from the written quaternions.
    read = Rotation.from_quat(np.loadtxt(path, delimiter=",", skiprows=1)[:, [1, 2, 3, 0]])
    middle = read.as_euler("ZYX", degrees=True)[:, 1]
    return path, middle, 90.0 - np.abs(middle) <= 1.0


def _convert(path, *args, workers="2"):
    env = {**os.environ, "QUATCLI_WORKERS": workers}
    with open(path, "rb") as src:
        return process("convert", "--to", "euler", *args, input=src.read(), env=env)


@pytest.mark.parametrize("workers", ["1", "2"])
def test_first_five_then_one_summary_with_the_worst_row(locked, workers):
    path, middle, near = locked
    result = _convert(path, workers=workers)
    assert result.returncode == 0
    lines = result.stderr.decode().splitlines()
    rows = np.flatnonzero(near)
    shown = [int(m) for m in re.findall(r"^quatcli: warning: line (\d+): near gimbal lock", result.stderr.decode(),
                                        re.M)]
    assert shown == [int(r) + 2 for r in rows[:5]]  # line 1 is the header
    summary = lines[-1]
    count = int(re.search(r"warning: ([\d,]+) more rows were near gimbal lock", summary)[1].replace(",", ""))
    assert count == len(rows) - 5
    rest = rows[5:]
    worst = rest[np.argmax(np.abs(middle[rest]))]
    assert summary.endswith(f"at line {worst + 2}")
    stated = float(re.search(r"worst middle angle Y2 = (-?[\d.]+)°", summary)[1])
    assert stated == pytest.approx(middle[worst], abs=1e-3)


def test_strict_skip_fails_every_row_in_its_own_words(locked):
    path, middle, near = locked
    result = _convert(path, "--strict", "--on-error", "skip")
    assert result.returncode == 1
    failed = re.findall(r"^quatcli: warning: line (\d+): near gimbal lock \(ZYX\): middle angle Y2 = (-?[\d.]+)°",
                        result.stderr.decode(), re.M)
    rows = np.flatnonzero(near)
    assert [int(line) for line, _ in failed] == [int(r) + 2 for r in rows]
    stated = np.array([float(angle) for _, angle in failed])
    assert np.allclose(stated, middle[rows], atol=1e-3)
    assert f"skipped {len(rows):,} bad rows of {N:,}" in result.stderr.decode()


def test_an_aggregate_spelled_one_by_one_is_the_row_by_row_list():
    """The aggregate stands for its rows: spelled out, each row's note is the
    one it would have had alone, in row order, after the first five."""
    rows = np.array([2, 3, 5, 8, 13, 21, 34, 55])
    figures = np.array([0.1, 0.5, 0.2, 0.3, 0.9, np.nan, 0.9, 0.4])
    notes = topic_notes(rows, figures, lambda i: f"row {i}", "topic", lambda i: f"#{i}", "rows", each=True)
    assert [n.row for n in notes[:5]] == [2, 3, 5, 8, 13] and notes[5].count == 3
    assert notes[5].row == 34 and notes[5].figure == 0.9  # the worst; a NaN is never the worst
    spelled = one_by_one(notes)
    assert [(n.row, n.message, n.shown) for n in spelled] == [(int(r), f"row {r}", f"#{r}") for r in rows]
    assert all(n.count == 1 and n.each is None for n in spelled)
    assert spelled[5].figure != spelled[5].figure and spelled[7].figure == 0.4
    plain = [Note(1, "alone")]
    assert one_by_one(plain) is plain
