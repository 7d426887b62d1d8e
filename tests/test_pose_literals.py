"""Pose literals (SPEC §16): ``m:`` of 12 ([R|t]) or 16 numbers (4×4),
``pose:X,Y,Z,Q1..Q4`` and ``pose:X,Y,Z,A,B,C``, read as (R, t, s) by
``read_poses`` and checked against numpy's 4×4 algebra and scipy; quatcli's
own ``--to pose`` output reads back as ``m:``; similarities where asked,
and clear errors for scales, uneven scales and reflections."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings as hsettings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from quatcli.engine.runtime import DataError, Reporter, Settings, read_poses, read_rotations
from quatcli.io.kinds import Conventions
from tests.cli_helpers import named, numbers, process, run
from tests.rotations import assert_same_rotation

ROS = Conventions(seq="xyz", degrees=False, scalar_last=True)


def settings_for(conv: Conventions = Conventions(), *, strict: bool = False, source_kind=None) -> Settings:
    return Settings(conv=conv, source_kind=source_kind, fmt="csv", precision=None, header=False, quiet=True,
                    strict=strict)


def poses(texts, conv=Conventions(), similarity=False, **kw):
    s = settings_for(conv, **kw)
    return read_poses(list(texts), s, Reporter(s), similarity=similarity)


def text(values) -> str:
    return ",".join(repr(float(v)) for v in np.ravel(values))


def homogeneous(R: np.ndarray, t: np.ndarray, s: float = 1.0) -> np.ndarray:
    M = np.eye(4)
    M[:3, :3] = s * R
    M[:3, 3] = t
    return M


def scipy_wxyz(r: Rotation) -> np.ndarray:
    x, y, z, w = r.as_quat()
    return np.array([w, x, y, z])


positions = st.lists(st.floats(-1e4, 1e4, allow_nan=False), min_size=3, max_size=3).map(np.array)
seeds = st.integers(0, 2**32 - 1)


@hsettings(max_examples=60)
@given(seed=seeds, t=positions)
def test_4x4_and_its_12_numbers_are_the_pose_numpy_builds(seed, t):
    r = Rotation.random(random_state=seed)
    M = homogeneous(r.as_matrix(), t)
    q, t16, s = poses([f"m:{text(M)}", f"m:{text(M[:3])}", text(M[:3])])  # 16, 12, bare 12
    assert_same_rotation(q, np.tile(scipy_wxyz(r), (3, 1)), atol=1e-12)
    np.testing.assert_array_equal(t16, np.tile(t, (3, 1)))
    np.testing.assert_array_equal(s, [1, 1, 1])


def test_bare_12_numbers_with_from_matrix_are_r_t():
    r = Rotation.from_euler("z", 90, degrees=True)
    M = homogeneous(r.as_matrix(), [1.0, 2.0, 3.0])
    q, t, _ = poses([text(M[:3])], source_kind="matrix")
    assert_same_rotation(q, [scipy_wxyz(r)])
    np.testing.assert_array_equal(t, [[1, 2, 3]])


@hsettings(max_examples=60)
@given(seed=seeds, t=positions)
def test_pose_literal_with_a_quaternion_in_the_conventions_order(seed, t):
    r = Rotation.random(random_state=seed)
    xyzw = r.as_quat()
    # ROS (static_transform_publisher, TUM): x y z qx qy qz qw.
    q, got_t, _ = poses([f"pose:{text(t)},{text(xyzw)}"], ROS)
    assert_same_rotation(q, [scipy_wxyz(r)], atol=1e-12)
    np.testing.assert_array_equal(got_t, [t])
    # quatcli's own default is scalar first: x y z qw qx qy qz.
    q, got_t, _ = poses([f"pose:{text(t)},{text(scipy_wxyz(r))}"])
    assert_same_rotation(q, [scipy_wxyz(r)], atol=1e-12)
    np.testing.assert_array_equal(got_t, [t])


@hsettings(max_examples=60)
@given(angles=st.lists(st.floats(-3.1, 3.1), min_size=3, max_size=3), t=positions)
def test_pose_literal_with_euler_angles_sdf_roll_pitch_yaw_under_ros(angles, t):
    # SDF <pose>x y z roll pitch yaw</pose>: fixed-axis x, y, z (REP 103), radians.
    q, got_t, _ = poses([f"pose:{text(t)},{text(angles)}"], ROS)
    assert_same_rotation(q, [scipy_wxyz(Rotation.from_euler("xyz", angles))], atol=1e-12)
    np.testing.assert_array_equal(got_t, [t])


def test_pose_literal_euler_in_the_default_sequence_and_unit():
    q, t, _ = poses(["pose:1,2,3,30,20,10"])  # ZYX intrinsic, degrees
    assert_same_rotation(q, [scipy_wxyz(Rotation.from_euler("ZYX", [30, 20, 10], degrees=True))])
    np.testing.assert_array_equal(t, [[1, 2, 3]])


def test_rotations_are_poses_that_move_nothing():
    q, t, s = poses(["aa:0,0,1,90", "identity", "q:1,0,0,0"])
    assert_same_rotation(q[0], scipy_wxyz(Rotation.from_rotvec([0, 0, np.pi / 2])))
    np.testing.assert_array_equal(t, np.zeros((3, 3)))
    np.testing.assert_array_equal(s, [1, 1, 1])


def test_conv_overrides_the_settings_conventions_for_reading():
    # The lead passes the input's conventions (no frame) for reading: here scalar last over scalar first.
    s = settings_for(Conventions())
    q, t, _ = read_poses(["pose:1,2,3,0,0,0.6,0.8"], s, Reporter(s), conv=ROS)
    assert_same_rotation(q, [[0.8, 0, 0, 0.6]])  # read as x,y,z,w
    np.testing.assert_array_equal(t, [[1, 2, 3]])


# --- similarities ---------------------------------------------------------------

@hsettings(max_examples=40)
@given(seed=seeds, t=positions, scale=st.floats(1e-3, 1e3))
def test_a_uniformly_scaled_block_is_a_similarity_where_asked(seed, t, scale):
    r = Rotation.random(random_state=seed)
    M = homogeneous(r.as_matrix(), t, scale)
    q, got_t, s = poses([f"m:{text(M)}"], similarity=True)
    assert_same_rotation(q, [scipy_wxyz(r)], atol=1e-12)
    np.testing.assert_allclose(s, [scale], rtol=1e-12)
    np.testing.assert_array_equal(got_t, [t])
    # x ↦ s·R·x + t is the 4×4 product
    x = np.array([0.3, -2.0, 5.0, 1.0])
    R = Rotation.from_quat(np.roll(q[0], -1)).as_matrix()
    np.testing.assert_allclose(s[0] * R @ x[:3] + got_t[0], (M @ x)[:3], rtol=1e-9, atol=1e-9 * scale * 10)


SCALED = "m:0,-2,0,5,2,0,0,6,0,0,2,7"  # 2·Rz(90°), t = (5, 6, 7)


def test_a_scaled_block_where_a_rotation_is_expected_is_an_error_naming_the_scale():
    result = process("rotate", SCALED, "1,0,0")
    assert result.returncode == 1 and result.stdout == b""
    err = result.stderr.decode()
    assert err.startswith("quatcli: error: argument 1: ") and "2·R" in err and "scale 2" in err
    assert "--orthonormalize" in err and "Traceback" not in err


def test_orthonormalize_takes_the_rotation_of_a_scaled_block_and_keeps_t():
    result = run("rotate", SCALED, "1,0,0", "--orthonormalize")
    assert result.exit_code == 0, result.output
    np.testing.assert_allclose(numbers(result.stdout), [[5, 7, 7]], atol=1e-12)  # Rz(90°)·x + t
    assert "scale 2 dropped" in result.stderr


@pytest.mark.parametrize("literal, words", [
    ("m:1,0,0,5,0,2,0,6,0,0,3,7", ["scales unevenly", "singular values 3, 2, 1"]),
    ("m:1,0,0,5,0,1,0,6,0,0,-1,7,0,0,0,1", ["det = -1", "reflection"]),
    ("m:-2,0,0,0,0,-2,0,0,0,0,-2,0", ["det = -8", "reflection"]),  # −2·I: a scale with a mirror
    ("m:1,0,0,0,0,1,0,0,0,0,0,0", ["singular"]),
    ("m:1,0,0,0,0,1,0,0,0,0,1,0,0,0,1,1", ["last row 0,0,0,1, found 0,0,1,1"]),
    ("m:1,0,0,nan,0,1,0,0,0,0,1,0", ["finite"]),
])
def test_uneven_scales_reflections_and_bad_rows_are_errors_saying_so(literal, words):
    for similarity in ([], ["--orthonormalize"]) if "unevenly" not in words[0] else ([],):
        result = process("rotate", literal, "1,0,0", *similarity)
        err = result.stderr.decode()
        assert result.returncode == 1, err
        assert err.startswith("quatcli: error: argument 1: ") and "Traceback" not in err
        for word in words:
            assert word in err, err
    with pytest.raises(DataError) as caught:  # a similarity is no excuse for any of these
        poses([literal], similarity=True)
    assert caught.value.message.startswith("argument 1: ") and all(word in caught.value.message for word in words)


def test_orthonormalize_projects_an_uneven_block_as_it_does_a_3x3():
    result = run("rotate", "m:1,0,0,5,0,2,0,6,0,0,3,7", "1,0,0", "--orthonormalize")
    assert result.exit_code == 0, result.output
    np.testing.assert_allclose(numbers(result.stdout), [[6, 6, 7]], atol=1e-12)  # nearest rotation: I
    assert "--orthonormalize moved the matrix" in result.stderr


@pytest.mark.parametrize("args, message", [
    (["aa:0,0,1,90", "m:1,2,3,4,5,6,7,8,9,10"],
     'argument 2: matrix needs 9, 12 or 16 numbers, found 10 ("m:1,2,3,4,5,6,7,8,9,10")'),
    (["pose:1,2,3,4,5"], 'argument 1: pose needs 6 numbers (x,y,z then 3 Euler angles) or 7 (x,y,z then a '
                         'quaternion), found 5 ("pose:1,2,3,4,5")'),
    (["1,2,3,4,5,6,7,8,9,10,11"], "argument 1: expected a rotation (4 numbers for a quaternion, 9 for a matrix, "
                                  "12 or 16 for a pose [R|t], or KIND:NUMBERS), found 11 numbers"),
    (["pose:nan,2,3,0,0,0"], "argument 1: a position must be finite"),
])
def test_counts_are_errors_naming_the_argument_and_what_was_expected(args, message):
    result = process("convert", *args)
    assert result.returncode == 1 and message in result.stderr.decode(), result.stderr
    assert b"Traceback" not in result.stderr


def test_an_unknown_kind_names_pose_among_the_kinds():
    result = run("convert", "poses:1,2,3,0,0,0")
    assert result.exit_code == 2 and "or pose" in result.output


# --- rotations-only readers ------------------------------------------------------

@pytest.mark.parametrize("literal, warning", [
    ("m:0,-1,0,5,1,0,0,6,0,0,1,7,0,0,0,1", "argument 1: 4×4 matrix: translation 5,6,7 ignored"),
    ("m:0,-1,0,5,1,0,0,6,0,0,1,7", "argument 1: 3×4 [R|t] matrix: translation 5,6,7 ignored"),
    ("pose:5,6,7,0.70710678118654757,0,0,0.70710678118654757", "argument 1: pose: position 5,6,7 ignored"),
])
def test_a_rotation_reader_warns_that_a_pose_translation_is_ignored(literal, warning):
    # slerp between two rotations reads rotations only (convert and compose carry the pose).
    result = process("slerp", literal, "aa:0,0,1,90", "--steps", "2", "--to", "axis-angle")
    assert result.returncode == 0
    np.testing.assert_allclose(numbers(result.stdout.decode())[:, 1:], [[0, 0, 1, 90]] * 2, atol=1e-9)
    assert f"quatcli: warning: {warning}" in result.stderr.decode()
    strict = process("slerp", literal, "aa:0,0,1,90", "--steps", "2", "--strict")
    assert strict.returncode == 1 and strict.stdout == b""


def test_a_pose_without_translation_reads_as_its_rotation_without_a_warning():
    s = settings_for(strict=True)  # any warning would be an error
    q = read_rotations(["m:0,-1,0,0,1,0,0,0,0,0,1,0", "pose:0,0,0,90,0,0"], s, Reporter(s))  # ZYX: yaw first
    assert_same_rotation(q, np.tile(scipy_wxyz(Rotation.from_euler("z", 90, degrees=True)), (2, 1)))


# --- quatcli's own --to pose output, read back ----------------------------------

def test_to_pose_output_reads_back_as_m_12():
    r = Rotation.from_euler("ZYX", [30, -40, 75], degrees=True)
    t = np.array([1.5, -2.25, 10.0])
    rows = f"tx,ty,tz,qw,qx,qy,qz\n{text(t)},{text(scipy_wxyz(r))}\n"
    written = process("convert", "--to", "pose", "--precision", "exact", "--header", input=rows)
    assert written.returncode == 0, written.stderr
    pose = named(written.stdout.decode(), "r11,r12,r13,tx,r21,r22,r23,ty,r31,r32,r33,tz")[0]
    np.testing.assert_allclose(pose.reshape(3, 4), homogeneous(r.as_matrix(), t)[:3], atol=1e-15)
    p = np.array([0.5, 4.0, -3.0])
    moved = process("rotate", "m:" + text(pose), text(p), "--precision", "exact")
    assert moved.returncode == 0 and moved.stderr == b""
    np.testing.assert_allclose(numbers(moved.stdout.decode())[0], r.apply(p) + t, atol=1e-13)
