"""Refusals instead of guesses (SPEC §18, issue 30 item 8): where names and
values do not make a reading sure, quatcli stops and says how to say it."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tests.cli_helpers import named, run
from tests.rotations import assert_same_rotation


def test_a_text_column_is_never_a_rotation_component():
    walk = "w,x,y,z\nwalk,0.1,0.2,0.3\nrun,0.4,0.5,0.6\n"
    result = run("convert", input=walk)
    assert result.exit_code == 1
    assert "'w' holds text ('walk')" in result.output and "--columns" in result.output
    assert "expected a number" not in result.output  # refused from the roles, not at the first bad value
    explained = run("convert", "--explain", input=walk)
    assert "w  rotation" not in explained.output


def test_a_text_column_beside_a_quaternion_passes_through_with_a_warning():
    q = Rotation.from_euler("ZYX", [30, 20, 10], degrees=True).as_quat(scalar_first=True)
    rows = "label,qw,qx,qy,qz,w,x,y,z\nfoo," + ",".join(map(repr, map(float, q))) + ",walk,1,2,3\n"
    result = run("convert", "--to", "euler", "--precision", "exact", input=rows)
    assert result.exit_code == 0, result.output
    np.testing.assert_allclose(named(result.stdout, "Z1,Y2,X3")[0], [30, 20, 10], atol=1e-12)
    assert result.stdout.splitlines()[1].endswith(",walk,1,2,3")
    assert "'w' holds text" in result.stderr


def test_three_of_four_quaternion_names_are_an_error_naming_the_missing_one():
    for header, missing in [("t,qw,qx,qy", "qz"), ("t,qx,qy,qz", "qw"), ("t,a.qw,a.qx,a.qz", "a.qy"),
                            ("stamp,q_w,q_y,q_z", "q_x")]:
        for extra in ([], ["--from", "euler"]):
            result = run("convert", *extra, input=header + "\n0,1,0,0\n")
            assert result.exit_code == 2, (header, result.output)
            assert f"no {missing}" in result.output and "--from euler" not in result.output


def test_nine_numbers_that_are_no_matrix_get_the_columns_hint():
    # A headerless row of nine fields (a ROS 2 echo of an Imu's orientation and its covariance, by position).
    row = "0,0,0.7071068,0.7071068,0.01,0,0,0,0.01\n"
    result = run("convert", input=row)
    assert result.exit_code == 1 and "--columns" in result.output and "Traceback" not in result.output
    said = run("convert", "--columns", "1,2,3,4", "--scalar-last", "--precision", "6", input=row)
    assert said.exit_code == 0, said.output
    assert_same_rotation(np.roll([float(v) for v in said.stdout.split(",")[:4]], 1),
                         Rotation.from_euler("z", 90, degrees=True).as_quat(scalar_first=True), atol=1e-6)


def test_integer_stamps_are_read_by_their_size_only_as_unix_times_of_2000_to_2100():
    rows = lambda t0, step: "time,qw,qx,qy,qz\n" + "".join(f"{t0 + i * step},1,0,0,0\n" for i in range(3))  # noqa: E731
    unix_ms = run("convert", "--explain", input=rows(1_700_000_000_000, 10))  # 2023 in ms
    assert unix_ms.exit_code == 0 and "in ms (its values)" in unix_ms.output
    boot_ns = run("convert", input=rows(500_000_000_000_000, 1_000_000))  # 5.8 days of a boot clock, in ns
    assert boot_ns.exit_code == 2 and "--time-unit" in boot_ns.output and "1986" in boot_ns.output
    told = run("convert", "--time-unit", "ns", "--explain", input=rows(500_000_000_000_000, 1_000_000))
    assert told.exit_code == 0 and "in ns (--time-unit)" in told.output


def _echo_csv(*fields) -> str:
    """A row as ``ros2 topic echo --csv`` writes it: rosidl_runtime_py's
    message_to_csv, each field flattened in .msg order by str(), no header."""
    return ",".join(str(f) for f in fields)


ROS_POSES = Rotation.random(3, random_state=30)
ROS_POSITIONS = np.array([[1.0, 2.0, 3.0], [-0.5, 0.25, 9.0], [0.0, 0.0, 0.0]])


@pytest.mark.parametrize("message,frames", [("geometry_msgs/PoseStamped", ["map"]),
                                            ("geometry_msgs/TransformStamped", ["odom", "base_link"]),
                                            ("geometry_msgs/PoseStamped, empty frame_id", [""])])
def test_headerless_ros2_echo_rows_are_refused_with_the_columns_to_give(message, frames):
    # header.stamp.sec, header.stamp.nanosec, header.frame_id[, child_frame_id], position, orientation x,y,z,w
    rows = "".join(_echo_csv(1700000000 + k, 500000000, *frames, *map(float, p), *map(float, q)) + "\n"
                   for k, (p, q) in enumerate(zip(ROS_POSITIONS, ROS_POSES.as_quat())))
    result = run("convert", input=rows)
    assert result.exit_code == 1 and "reflection" not in result.output and "Traceback" not in result.output
    assert "ros2 topic echo --csv" in result.stderr and result.stdout == ""
    hint = result.stderr.split("say it: ")[1].split()
    said = run("convert", *hint, "--to", "euler", "--inverse", "--precision", "exact", input=rows)
    assert said.exit_code == 0, said.output
    out = np.array([line.split(",") for line in said.stdout.splitlines()])
    # stamps and frames pass through; the pose is inverted as (Rᵀ, −Rᵀt): numpy against scipy
    assert list(out[:, 0]) == ["1700000000", "1700000001", "1700000002"]
    at = 2 + len(frames)
    np.testing.assert_allclose(out[:, at:at + 3].astype(float),
                               -np.einsum("nji,nj->ni", ROS_POSES.as_matrix(), ROS_POSITIONS), atol=1e-12)
    assert_same_rotation(Rotation.from_euler("ZYX", out[:, at + 3:at + 6].astype(float), degrees=True)
                         .as_quat(scalar_first=True), ROS_POSES.inv().as_quat(scalar_first=True), atol=1e-9)


def test_headerless_ros2_quaternion_stamped_rows_name_their_four_columns():
    q = ROS_POSES.as_quat()[0]
    result = run("convert", input=_echo_csv(12, 5, "imu_link", *map(float, q)) + "\n")
    assert result.exit_code == 1 and "--columns 4,5,6,7 --scalar-last" in result.stderr


COLMAP_HEAD = (b"# Image list with two lines of data per image:\n"
               b"#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
               b"#   POINTS2D[] as (X, Y, POINT3D_ID)\n"
               b"1 0.8 0.6 0 0 1 2 3 1 a.jpg\n\n")


@pytest.mark.parametrize("args,head,said", [
    (("convert", "--explain"), b"w,x,y,z\n1,0,0,0\n", "acts on: w, x, y, z (quat)"),
    (("euler", "--explain"), b"w,x,y,z\n1,0,0,0\n", "acts on: w, x, y, z (quat)"),
    (("mean", "--explain"), b"w,x,y,z\n1,0,0,0\n", "acts on: w, x, y, z (quat)"),
    (("distance", "--explain", "identity"), b"w,x,y,z\n1,0,0,0\n", "acts on: w, x, y, z (quat)"),
    # a format found by several head lines (COLMAP's comment header) is still found
    (("convert", "--explain"), COLMAP_HEAD, "acts on: QW, QX, QY, QZ (quat)"),
])
def test_explain_on_a_live_pipe_reads_the_head_and_returns(args, head, said):
    # SPEC §18: the header and first row are on the pipe, whose writer is still alive (a sensor, a
    # `(printf …; sleep 30) |`): the roles are said without waiting for the end of the stream.
    import subprocess
    import sys

    child = subprocess.Popen([sys.executable, "-m", "quatcli", *args], stdin=subprocess.PIPE,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        child.stdin.write(head)
        child.stdin.flush()
        # Generous for a loaded machine; a reader that waits for EOF never returns while stdin is open.
        code = child.wait(timeout=20)
        told = child.stderr.read().decode()
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()
        child.stdin.close()
        child.stdout.close()
        child.stderr.close()
    assert code == 0, told
    assert said in told and "rotation" in told
