"""Trajectories by name (SPEC §12, first part): TUM in is TUM out, and
--format tum|kitti|euroc write what evo reads by position. Where evo is
installed it is the oracle (its own file readers); the figures are also
checked against numpy's 4×4 algebra and the rows written."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tests.cli_helpers import run
from tests.rotations import assert_same_rotation


def ok(*args, input=None):
    result = run(*args, input=input)
    assert result.exit_code == 0, (result.stdout, result.stderr)
    return result.stdout


def tum_file(n=6, seed=1, header=True):
    q = Rotation.random(n, random_state=seed)
    t = np.random.default_rng(seed).normal(size=(n, 3))
    stamps = [f"{1305031102.175304 + 0.033 * i:.6f}" for i in range(n)]
    lines = (["# timestamp tx ty tz qx qy qz qw"] if header else []) + [
        " ".join([stamps[i], *(f"{v:.6f}" for v in t[i]), *(f"{v:.7f}" for v in q[i].as_quat())]) for i in range(n)]
    return "\n".join(lines) + "\n", stamps, q, t


def by_position(text):
    """A TUM file as evo reads it: by position, t x y z qx qy qz qw."""
    rows = np.array([[float(v) for v in line.split()] for line in text.splitlines() if not line.startswith("#")])
    return rows[:, 0], rows[:, 1:4], Rotation.from_quat(rows[:, 4:8])


@pytest.mark.parametrize("command", [["convert"], ["compose", "--after", "identity"], ["slerp", "--step", "0.033"]])
def test_tum_in_is_tum_out(command):
    text, stamps, q, t = tum_file()
    out = ok(*command, "--precision", "exact", "--quiet", input=text)
    assert out.splitlines()[0] == "# timestamp tx ty tz qx qy qz qw"
    times, position, rotation = by_position(out)
    np.testing.assert_allclose(times, [float(s) for s in stamps], atol=1e-6)
    np.testing.assert_allclose(position, t, atol=1e-5)
    assert_same_rotation(rotation.as_quat(scalar_first=True), q.as_quat(scalar_first=True), atol=2e-6)


@pytest.mark.parametrize("command", [["convert"], ["compose", "--after", "identity"], ["slerp", "--step", "0.033"]])
def test_evo_reads_tum_out_as_it_read_tum_in(command, tmp_path):
    file_interface = pytest.importorskip("evo.tools.file_interface")   # the oracle, where it is installed
    text, *_ = tum_file()
    out = ok(*command, "--precision", "exact", "--quiet", input=text)
    (tmp_path / "out.txt").write_text(out)
    (tmp_path / "in.txt").write_text(text)
    theirs, ours = (file_interface.read_tum_trajectory_file(str(tmp_path / n)) for n in ("in.txt", "out.txt"))
    np.testing.assert_allclose(ours.timestamps, theirs.timestamps, atol=1e-6)
    np.testing.assert_allclose(np.array(ours.poses_se3), np.array(theirs.poses_se3), atol=2e-6)


def test_tum_out_of_a_euler_conversion_is_not_tum():
    text, *_ = tum_file()
    # Euler angles are not a TUM trajectory: the rows keep their spaces and comment header, with angles.
    assert ok("convert", "--to", "euler", "--quiet", input=text).splitlines()[0] == "# timestamp tx ty tz Z1 Y2 X3"


def test_format_kitti_writes_R_and_t():
    text, _, q, t = tum_file(seed=2)
    out = ok("convert", "--format", "kitti", "--precision", "exact", "--quiet", input=text)
    rows = np.array([[float(v) for v in line.split()] for line in out.splitlines()])
    want = np.concatenate((q.as_matrix(), t[:, :, None]), axis=2).reshape(-1, 12)
    np.testing.assert_allclose(rows, want, atol=2e-6)


def test_evo_reads_kitti_and_euroc_out(tmp_path):
    file_interface = pytest.importorskip("evo.tools.file_interface")   # the oracle, where it is installed
    text, _, q, t = tum_file(seed=2)
    (tmp_path / "k.txt").write_text(ok("convert", "--format", "kitti", "--precision", "exact", "--quiet", input=text))
    want = np.concatenate((q.as_matrix(), t[:, :, None]), axis=2)
    np.testing.assert_allclose(np.array(file_interface.read_kitti_poses_file(str(tmp_path / "k.txt")).poses_se3)[:, :3],
                               want, atol=2e-6)
    (tmp_path / "e.csv").write_text(ok("convert", "--format", "euroc", "--quiet", input=text))
    theirs = file_interface.read_euroc_csv_trajectory(str(tmp_path / "e.csv"))
    np.testing.assert_allclose(theirs.positions_xyz, t, atol=1e-6)
    assert_same_rotation(theirs.orientations_quat_wxyz, q.as_quat(scalar_first=True), atol=2e-6)


def test_format_euroc_writes_exact_ns_and_reads_back_as_tum():
    text, stamps, q, t = tum_file(seed=3)
    out = ok("convert", "--format", "euroc", "--quiet", input=text)
    lines = out.splitlines()
    assert lines[0] == "#timestamp,p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z []"
    assert [line.split(",")[0] for line in lines[1:]] == [s.replace(".", "") + "000" for s in stamps]
    back = ok("convert", "--format", "tum", "--quiet", input=out)
    assert [line.split()[0] for line in back.splitlines()[1:]] == stamps     # seconds again, digit for digit
    rows = np.array([[float(v) for v in line.split(",")[1:]] for line in lines[1:]])
    np.testing.assert_allclose(rows[:, :3], t, atol=1e-6)
    assert_same_rotation(rows[:, 3:], q.as_quat(scalar_first=True), atol=2e-6)


def test_in_format_tum_reads_rows_without_a_header():
    text, stamps, q, t = tum_file(seed=4, header=False)
    bare = run("convert", input=text)
    assert bare.exit_code == 1 and "--in-format tum" in bare.stderr          # the error names the way out
    out = ok("convert", "--in-format", "tum", "--quiet", input=text)
    times, position, rotation = by_position(out)
    np.testing.assert_allclose(position, t, atol=1e-6)
    assert_same_rotation(rotation.as_quat(scalar_first=True), q.as_quat(scalar_first=True), atol=2e-6)


def test_a_trajectory_format_needs_a_time_and_a_position():
    kitti = "1 0 0 0 0 1 0 0 0 0 1 0\n"
    result = run("convert", "--format", "tum", input=kitti)
    assert result.exit_code == 2 and "time column" in result.stderr
    assert run("convert", "--format", "tum", "aa:0,0,1,90").exit_code == 2
    assert run("convert", "--format", "tum", "--to", "euler", input=tum_file()[0]).exit_code == 2


def test_kitti_float32_matrices_are_read_as_their_nearest_rotation():
    # SPEC §12: a matrix that passes the check is read as the rotation nearest it (Frobenius), as evo
    # and scipy read KITTI's float32 rows; read as written, they were 6.5e-6° off (issue 19, item 5).
    q = Rotation.random(500, random_state=11)
    m = q.as_matrix().astype(np.float32).astype(np.float64)
    text = "".join(" ".join(f"{v:e}" for v in np.concatenate((r, np.zeros((3, 1))), axis=1).reshape(-1)) + "\n"
                   for r in m)
    out = ok("convert", "--precision", "exact", "--quiet", input=text)
    ours = Rotation.from_quat(np.array([[float(v) for v in line.split()][-4:] for line in out.splitlines()]),
                              scalar_first=True)
    written = np.array([[float(v) for v in line.split()] for line in text.splitlines()]).reshape(-1, 3, 4)[:, :, :3]
    assert np.degrees((ours * Rotation.from_matrix(written).inv()).magnitude().max()) < 1e-9
