"""``distance --against FILE`` by row on a long stream: the stream's blocks
go to worker processes with FILE's partners for their rows, while the
parent reads FILE (engine/row_partners.py). Row k of the stream is measured
against row k of FILE, bad, blank and comment lines where a user's file
has them; the output, the errors and the exit status are the ones a single
process gives, and the angles are scipy's."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

Rotation = pytest.importorskip("scipy.spatial.transform").Rotation

ROWS = 60_000  # about 4.5 MB a file: many 1 MiB blocks, hence workers


def quats(seed: int, n: int = ROWS) -> np.ndarray:
    q = np.random.default_rng(seed).normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def lines_of(q: np.ndarray) -> list[str]:
    return [",".join(f"{v:.17g}" for v in row) for row in q]


def run(args, workers: int, cwd) -> subprocess.CompletedProcess:
    env = {**os.environ, "QUATCLI_WORKERS": str(workers)}
    return subprocess.run([sys.executable, "-m", "quatcli", *args], capture_output=True, text=True, env=env,
                          cwd=cwd)


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    root = tmp_path_factory.mktemp("pairs")
    truth, est = quats(1), quats(2)
    (root / "truth.csv").write_text("w,x,y,z\n" + "\n".join(lines_of(truth)) + "\n")
    (root / "est.csv").write_text("w,x,y,z\n" + "\n".join(lines_of(est)) + "\n")
    return root, truth, est


def scipy_angles(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    ra, rb = Rotation.from_quat(a[:, [1, 2, 3, 0]]), Rotation.from_quat(b[:, [1, 2, 3, 0]])
    return np.rad2deg((ra.inv() * rb).magnitude())


def angles_of(stdout: str) -> np.ndarray:
    rows = stdout.strip().splitlines()
    assert rows[0] == "angle"
    return np.array([float(r) for r in rows[1:]])


def test_each_row_is_measured_against_the_same_row_of_FILE_as_scipy_measures_it(files):
    root, truth, est = files
    done = run(["distance", "--against", "truth.csv", "est.csv"], 2, root)
    assert done.returncode == 0, done.stderr
    np.testing.assert_allclose(angles_of(done.stdout), scipy_angles(truth, est), atol=5e-9)
    assert done.stdout == run(["distance", "--against", "truth.csv", "est.csv"], 1, root).stdout


def test_the_summary_is_the_single_process_one(files):
    root, truth, est = files
    args = ["distance", "--against", "truth.csv", "est.csv", "--summary"]
    two, one = run(args, 2, root), run(args, 1, root)
    assert two.returncode == one.returncode == 0
    assert two.stdout == one.stdout
    header, values = two.stdout.strip().splitlines()
    summary = dict(zip(header.split(","), values.split(",")))
    assert int(summary["n"]) == ROWS
    assert float(summary["mean"]) == pytest.approx(scipy_angles(truth, est).mean(), abs=1e-8)


def test_blank_comment_and_bad_lines_keep_their_place_in_the_pairing(files, tmp_path):
    root, truth, est = files
    text = lines_of(est)
    # Late in the stream, in blocks the workers take: a comment and a blank
    # line (no rows, so no partner taken), and a bad row (a row, whose
    # partner is skipped with it: the pairing is by position).
    text[40_000] = text[40_000] + "\n# a comment\n"
    text[45_000] = "0.5,0.5,0.5"
    (tmp_path / "est.csv").write_text("w,x,y,z\n" + "\n".join(text) + "\n")
    (tmp_path / "truth.csv").write_text((root / "truth.csv").read_text())
    args = ["distance", "--against", "truth.csv", "est.csv", "--on-error", "skip"]
    two, one = run(args, 2, tmp_path), run(args, 1, tmp_path)
    assert two.returncode == one.returncode
    assert (two.stdout, two.stderr) == (one.stdout, one.stderr)
    assert "line 45004" in two.stderr  # the header, 45,000 rows before it, a comment and a blank line
    kept = np.ones(ROWS, dtype=bool)
    kept[45_000] = False
    np.testing.assert_allclose(angles_of(two.stdout), scipy_angles(truth[kept], est[kept]), atol=5e-9)


def test_a_bad_row_stops_the_stream_after_every_good_row_before_it(files, tmp_path):
    root, truth, est = files
    text = lines_of(est)
    text[50_000] = "1,0,0,oops"
    (tmp_path / "est.csv").write_text("w,x,y,z\n" + "\n".join(text) + "\n")
    (tmp_path / "truth.csv").write_text((root / "truth.csv").read_text())
    args = ["distance", "--against", "truth.csv", "est.csv"]
    two, one = run(args, 2, tmp_path), run(args, 1, tmp_path)
    assert two.returncode == one.returncode != 0
    assert (two.stdout, two.stderr) == (one.stdout, one.stderr)
    assert "line 50002" in two.stderr and "Traceback" not in two.stderr
    np.testing.assert_allclose(angles_of(two.stdout), scipy_angles(truth[:50_000], est[:50_000]), atol=5e-9)


@pytest.mark.parametrize("file_rows", [ROWS - 1000, ROWS + 1000])
def test_files_of_other_lengths_are_an_error_naming_both_counts(files, tmp_path, file_rows):
    root, truth, est = files
    other = quats(3, file_rows)
    (tmp_path / "truth.csv").write_text("w,x,y,z\n" + "\n".join(lines_of(other)) + "\n")
    (tmp_path / "est.csv").write_text((root / "est.csv").read_text())
    args = ["distance", "--against", "truth.csv", "est.csv"]
    two, one = run(args, 2, tmp_path), run(args, 1, tmp_path)
    assert two.returncode == one.returncode != 0
    assert (two.stdout, two.stderr) == (one.stdout, one.stderr)
    assert ("fewer rows" if file_rows < ROWS else "more row") in two.stderr
    assert "Traceback" not in two.stderr
