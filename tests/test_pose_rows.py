"""Rows that are poses (SPEC §16): headerless rows name their positions
with --position-columns, a step that moves poses on rows whose position it
cannot find says so, and the issue's order-of-operations findings as
classes of input, checked against numpy 4×4 algebra."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tests.cli_helpers import named, numbers, run
from tests.oracles.formulas import nerfstudio_c2w

#: ``ros2 topic echo --csv`` of a geometry_msgs/PoseStamped: sec, nanosec,
#: frame_id, position x, y, z, orientation x, y, z, w (no header).
ROS2_ROWS = ("1700000000,5,map,1,2,3,0,0,0.7071067811865476,0.7071067811865476\n"
             "1700000000,100000005,map,-4,0.5,2,0.5,0.5,0.5,0.5\n")


def pose_matrices(rows: np.ndarray, position: slice, quat_xyzw: slice) -> np.ndarray:
    out = np.tile(np.eye(4), (len(rows), 1, 1))
    out[:, :3, :3] = Rotation.from_quat(rows[:, quat_xyzw]).as_matrix()
    out[:, :3, 3] = rows[:, position]
    return out


def ros2_values() -> np.ndarray:
    return np.array([[float(v) for i, v in enumerate(line.split(",")) if i != 2]
                     for line in ROS2_ROWS.strip().splitlines()])


def test_headerless_rows_name_their_position_and_invert_whole():
    result = run("convert", "--no-header", "--columns", "7,8,9,10", "--position-columns", "4,5,6", "--scalar-last",
                 "--inverse", input=ROS2_ROWS)
    assert result.exit_code == 0, result.output
    assert result.stderr == ""
    out = numbers(result.stdout.replace("map,", ""))
    expected = np.linalg.inv(pose_matrices(ros2_values(), slice(2, 5), slice(5, 9)))
    np.testing.assert_allclose(out[:, 2:5], expected[:, :3, 3], atol=1e-9)
    np.testing.assert_allclose(pose_matrices(out, slice(2, 5), slice(5, 9))[:, :3, :3], expected[:, :3, :3],
                               atol=1e-9)
    np.testing.assert_array_equal(out[:, :2], ros2_values()[:, :2])  # the stamps pass through as written


def test_a_half_inverted_pose_is_warned_about():
    """Without --position-columns the rotation is inverted and the numbers
    beside it are left: the warning names them and the option."""
    result = run("convert", "--no-header", "--columns", "7,8,9,10", "--scalar-last", "--inverse", input=ROS2_ROWS)
    assert result.exit_code == 0
    assert "columns 1, 2, 4, 5, 6 pass through unchanged" in result.stderr
    assert "--position-columns" in result.stderr
    strict = run("convert", "--no-header", "--columns", "7,8,9,10", "--scalar-last", "--inverse", "--strict",
                 input=ROS2_ROWS)
    assert strict.exit_code == 1


def test_a_plain_conversion_of_headerless_rows_does_not_warn():
    result = run("convert", "--no-header", "--columns", "7,8,9,10", "--scalar-last", "--to", "euler",
                 input=ROS2_ROWS)
    assert result.exit_code == 0 and result.stderr == ""


@pytest.mark.parametrize("columns, message", [
    ("4,5", "a position needs 3 columns x,y,z, given 2"),
    ("6,7,8", "overlap the columns read as the rotation"),
    ("4,5,60", "column 60 does not exist"),
])
def test_position_columns_that_cannot_be_a_position_are_usage_errors(columns, message):
    result = run("convert", "--no-header", "--columns", "7,8,9,10", "--position-columns", columns, "--inverse",
                 input=ROS2_ROWS)
    assert result.exit_code == 2 and message in result.output


def test_position_columns_by_name_bind_a_position_the_header_does_not_name():
    rows = "stamp,east,north,up,qw,qx,qy,qz\n0,1,2,3,0.7071067811865476,0,0,0.7071067811865476\n"
    result = run("compose", "--after", "m:1,0,0,10,0,1,0,20,0,0,1,30,0,0,0,1", "--position-columns", "east,north,up",
                 "--header", input=rows)
    assert result.exit_code == 0, result.output
    np.testing.assert_allclose(named(result.stdout, "east,north,up"), [[11, 22, 33]])


def test_scale_is_applied_on_output_after_a_similarity():
    """compose --after S --scale 2: S moves the row's pose first, then the
    positions are doubled (the issue's (22, 44, 66), not (12, 24, 36))."""
    rows = "tx,ty,tz,qw,qx,qy,qz\n1,2,3,1,0,0,0\n"
    result = run("compose", "--after", "m:1,0,0,10,0,1,0,20,0,0,1,30,0,0,0,1", "--scale", "2", input=rows)
    assert result.exit_code == 0
    np.testing.assert_allclose(named(result.stdout, "tx,ty,tz"), [[22, 44, 66]])
    similarity = run("compose", "--after", "m:2,0,0,10,0,2,0,20,0,0,2,30,0,0,0,1", input=rows)
    np.testing.assert_allclose(named(similarity.stdout, "tx,ty,tz"), [[12, 24, 36]])
    np.testing.assert_allclose(named(similarity.stdout, "qw,qx,qy,qz"), [[1, 0, 0, 0]])


def test_before_refuses_a_similarity():
    result = run("compose", "--before", "m:2,0,0,0,0,2,0,0,0,0,2,0,0,0,0,1", input="qw,qx,qy,qz\n1,0,0,0\n")
    assert result.exit_code == 2 and "only --after" in result.output


def test_a_4x4_argument_composes_with_its_translation():
    """The issue's `compose --body m:<4×4> m:<4×4> --to pose`: no warning,
    the [R|t] product."""
    a = np.eye(4)
    a[:3, :3] = Rotation.from_euler("x", 90, degrees=True).as_matrix()
    a[:3, 3] = (0, 0, 0.333)
    text = "m:" + ",".join(repr(float(v)) for v in a.reshape(-1))
    result = run("compose", "--body", text, text, "--to", "pose", "--precision", "exact")
    assert result.exit_code == 0 and result.stderr == ""
    np.testing.assert_allclose(numbers(result.stdout).reshape(3, 4), (a @ a)[:3], atol=1e-12)


def test_colmap_to_nerfstudio_in_one_command_equals_nerfstudios_formula():
    """The issue's finding 2: --inverse comes before the axes, so the one
    command is nerfstudio's c2w (it was off by up to 6.05 in entries)."""
    rng = np.random.default_rng(5)
    q = Rotation.random(20, random_state=rng).as_quat(scalar_first=True)
    t = rng.uniform(-3, 3, (20, 3))
    lines = ["# Image list with two lines of data per image:",
             "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME", "#   POINTS2D[] as (X, Y, POINT3D_ID)"]
    for k in range(20):
        lines += [" ".join([str(k + 1), *(repr(float(v)) for v in (*q[k], *t[k])), "1", f"img{k:03d}.jpg"]), ""]
    result = run("convert", "--inverse", "--in-axes", "RDF/RDF", "--out-axes", "RFU/RUB", "--to", "pose",
                 "--precision", "exact", input="\n".join(lines) + "\n")
    assert result.exit_code == 0, result.output
    rows = [line.split() for line in result.stdout.splitlines() if line.endswith(".jpg")]
    assert [row[-1] for row in rows] == [f"img{k:03d}.jpg" for k in range(20)]
    for k, row in enumerate(rows):
        np.testing.assert_allclose(np.array(row[1:13], dtype=float).reshape(3, 4), nerfstudio_c2w(q[k], t[k])[:3],
                                   atol=1e-12)


@pytest.mark.parametrize("rows", [1, 60_000])  # one row; and enough for several blocks and the workers
def test_a_position_after_the_rotation_stays_under_its_own_names(rows):
    """qw,qx,qy,qz,tx,ty,tz with nothing passed through: the values sit
    under the header's names (they were written translation first)."""
    from tests.cli_helpers import process

    rng = np.random.default_rng(rows)
    q = Rotation.random(rows, random_state=rng).as_quat(scalar_first=True)
    t = rng.uniform(-9, 9, (rows, 3))
    text = "qw,qx,qy,qz,tx,ty,tz\n" + "".join(",".join(repr(float(v)) for v in (*q[k], *t[k])) + "\n"
                                           for k in range(rows))
    result = process("convert", "--inverse", "--precision", "exact", input=text)
    assert result.returncode == 0, result.stderr
    out = result.stdout.decode()
    assert out.splitlines()[0] == "qw,qx,qy,qz,tx,ty,tz"
    expected = -Rotation.from_quat(q, scalar_first=True).inv().apply(t)
    np.testing.assert_allclose(named(out, "tx,ty,tz"), expected, atol=1e-9)
    np.testing.assert_allclose(np.abs(np.sum(named(out, "qw,qx,qy,qz") * q * [1, -1, -1, -1], axis=1)), 1, atol=1e-9)
