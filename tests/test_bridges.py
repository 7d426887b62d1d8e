"""Conventions corrected (issue 20, SPEC §9): three.js's axes, flags beside
--in-convention, ROS's ENU world, NED/ENU names, the published converters
a pair follows (bridges), and the warning when only one side has axes.
Each expected number is computed here from the engine's or driver's own
formula (cited beside it), never from quatcli."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from quatcli.core.frames import BRIDGES, PRESET_NAMES, Axes, FrameChange, pair_axes
from tests.cli_helpers import run
from tests.rotations import assert_same_rotation, random_quats

Q = random_quats(20, seed=31)
XYZW = np.roll(Q, -1, axis=1)  # x, y, z, w: how every engine here writes them


def rows(a) -> str:
    return "".join(",".join(repr(float(v)) for v in r) + "\n" for r in np.atleast_2d(a))


def out(*args, input=None) -> np.ndarray:
    result = run(*args, "--precision", "exact", input=input)
    assert result.exit_code == 0, result.output
    return np.array([[float(v) for v in line.split(",")] for line in result.stdout.strip().splitlines()])


def unity_gltf(xyzw: np.ndarray) -> np.ndarray:
    """UnityGLTF SchemaExtensions.ToUnityQuaternionConvert (and its inverse,
    the same): the axis scaled by CoordinateSpaceConversionScale (−1, 1, 1),
    negated because that scale flips handedness: (x, −y, −z, w)."""
    return xyzw * [1, -1, -1, 1]


def test_threejs_has_gltfs_axes_so_it_converts_to_unity_as_unitygltf():
    # The case: 90° about z in three.js is (0, 0, −0.7071, 0.7071) in Unity.
    got = out("convert", "--in-convention", "threejs", "--out-convention", "unity", "--from", "quat",
              "0,0,0.7071067811865476,0.7071067811865476")
    np.testing.assert_allclose(got, [[0, 0, -np.sqrt(0.5), np.sqrt(0.5)]], atol=1e-15)
    got = out("convert", "--in-convention", "threejs", "--out-convention", "unity", "--from", "quat", input=rows(XYZW))
    assert_same_rotation(np.roll(got, 1, axis=1), np.roll(unity_gltf(XYZW), 1, axis=1), atol=1e-15)
    same = out("convert", "--in-convention", "threejs", "--out-convention", "gltf", "--from", "quat", input=rows(XYZW))
    assert_same_rotation(np.roll(same, 1, axis=1), Q, atol=1e-15)  # GLTFLoader: node.quaternion.fromArray(rotation)


def test_flags_beside_in_convention_set_the_output_only():
    # Unity's Quaternion.Euler(10, 20, 30): z, then x, then y about the fixed axes (scipy's extrinsic "zxy").
    unity = Rotation.from_euler("zxy", [30, 10, 20], degrees=True).as_quat()
    gltf = Rotation.from_quat(unity_gltf(unity))
    expected = gltf.as_euler("XYZ", degrees=True)
    np.testing.assert_allclose(expected, [10.63, -19.68, -26.38], atol=5e-3)  # the figures
    got = out("convert", "--in-convention", "unity", "--out-convention", "gltf", "--from", "euler", "10,20,30",
              "--to", "euler", "--seq", "XYZ")
    np.testing.assert_allclose(got[0], expected, atol=1e-12)
    radians = out("convert", "--in-convention", "unity", "--out-convention", "gltf", "--from", "euler", "10,20,30",
                  "--to", "euler", "--seq", "XYZ", "--radians")
    np.testing.assert_allclose(radians[0], np.radians(expected), atol=1e-14)  # Unity's degrees still read as degrees
    # --convention (both sides) with a flag still sets both.
    both = out("convert", "--convention", "ros", "--degrees", "--from", "euler", "90,0,0", "--to", "quat")
    np.testing.assert_allclose(both, [[np.sqrt(0.5), 0, 0, np.sqrt(0.5)]], atol=1e-15)


def test_in_seq_still_changes_the_input_beside_in_convention():
    got = out("convert", "--in-convention", "ros", "--in-seq", "ZYX", "--out-convention", "ros", "--from", "euler",
              "0.3,0.2,0.1", "--to", "quat")
    np.testing.assert_allclose(got[0], Rotation.from_euler("ZYX", [0.3, 0.2, 0.1]).as_quat(canonical=True), atol=1e-15)


def mavros(q_px4_wxyz: np.ndarray) -> Rotation:
    """mavros ftf_frame_conversions.cpp: NED_ENU_Q = quaternion_from_rpy(π, 0, π/2),
    AIRCRAFT_BASELINK_Q = quaternion_from_rpy(π, 0, 0) (rpy: Rz(y)·Ry(p)·Rx(r));
    transform_orientation_ned_enu then _aircraft_baselink: NED_ENU_Q · q · AIRCRAFT_BASELINK_Q."""
    rpy = lambda r, p, y: Rotation.from_euler("ZYX", [y, p, r])  # noqa: E731
    return rpy(np.pi, 0, np.pi / 2) * Rotation.from_quat(q_px4_wxyz, scalar_first=True) * rpy(np.pi, 0, 0)


def test_px4_to_ros_is_what_mavros_gives():
    got = out("convert", "--in-convention", "px4", "--out-convention", "ros", "--from", "quat", input=rows(Q))
    assert_same_rotation(np.roll(got, 1, axis=1), mavros(Q).as_quat(scalar_first=True), atol=1e-14)
    # A heading of 33.74° in NED is 90° − 33.74° in ENU.
    yaw = out("convert", "--in-convention", "px4", "--out-convention", "ros", "--from", "euler",
              f"{float(np.radians(33.74))!r},0,0", "--to", "euler", "--seq", "ZYX", "--degrees")
    np.testing.assert_allclose(yaw[0], [56.26, 0, 0], atol=1e-9)


@pytest.mark.parametrize("named, letters", [("NED", "FRD"), ("ENU", "RFU"), ("NWU", "FLU"), ("NED/FRD", "FRD/FRD"),
                                            ("ENU/FLU", "RFU/FLU"), ("enu/flu", "RFU/FLU")])
def test_geographic_names_are_their_axes_letters(named, letters):
    assert Axes.parse(named) == Axes.parse(letters)
    a = out("convert", "--in-axes", named, "--out-axes", "FLU", "--from", "quat", input=rows(Q[:3]))
    b = out("convert", "--in-axes", letters, "--out-axes", "FLU", "--from", "quat", input=rows(Q[:3]))
    np.testing.assert_array_equal(a, b)


def test_ned_to_enu_turns_points_as_north_east_down_to_east_north_up():
    got = out("rotate", "--in-axes", "NED", "--out-axes", "ENU", "identity", "1,2,3")  # 1 m north, 2 east, 3 down
    np.testing.assert_array_equal(got, [[2, 1, -3]])


def epic_import(xyzw: np.ndarray) -> np.ndarray:
    """Epic's GLTFConversions ConvertQuat: glTF (x, y, z, w) → Unreal (−x, −z, −y, w); its exporter is
    the same map (it is its own inverse)."""
    x, y, z, w = xyzw.T
    return np.stack([-x, -z, -y, w], axis=1)


def test_gltf_and_unreal_follow_epics_importer_and_round_trip():
    got = out("convert", "--in-convention", "gltf", "--out-convention", "unreal", "--from", "quat", input=rows(XYZW))
    assert_same_rotation(np.roll(got, 1, axis=1), np.roll(epic_import(XYZW), 1, axis=1), atol=1e-15)
    back = out("convert", "--in-convention", "unreal", "--out-convention", "gltf", "--from", "quat", input=rows(got))
    assert_same_rotation(np.roll(back, 1, axis=1), Q, atol=1e-14)  # was 120° away for a UE roll
    point = out("rotate", "--in-convention", "gltf", "--out-convention", "unreal", "identity", "1,2,3")
    np.testing.assert_array_equal(point, [[100, 300, 200]])  # ConvertVec3: (x, z, y), metres × 100 to cm
    back = out("rotate", "--in-convention", "unreal", "--out-convention", "gltf", "identity", "100,300,200")
    np.testing.assert_array_equal(back, [[1, 2, 3]])


def test_scale_multiplies_positions_once_more_and_never_rotations():
    rows = "tx,ty,tz,qw,qx,qy,qz\n1,2,3,0.5,0.5,0.5,0.5\n"
    result = run("convert", "--scale", "1000", "--precision", "exact", input=rows)  # metres to millimetres
    assert result.stdout.splitlines()[1] == "1000,2000,3000,0.5,0.5,0.5,0.5"
    both = run("rotate", "--in-convention", "gltf", "--out-convention", "unreal", "--scale", "0.5", "identity", "1,2,3")
    assert both.stdout.strip() == "50,150,100"


def test_unity_to_ros_keeps_the_connectors_flu_world():
    # ROS-TCP-Connector To<FLU>(): position (z, −x, y), quaternion (q.z, −q.x, q.y, −q.w).
    got = out("convert", "--in-convention", "unity", "--out-convention", "ros", "--from", "quat", input=rows(XYZW))
    x, y, z, w = XYZW.T
    assert_same_rotation(np.roll(got, 1, axis=1), np.stack([-w, z, -x, y], axis=1), atol=1e-15)


def test_every_bridge_agrees_with_its_reverse():
    for b in BRIDGES:
        forward = FrameChange(*pair_axes(b.source, b.target))
        backward = FrameChange(*pair_axes(b.target, b.source))
        assert_same_rotation(backward.rotations(forward.rotations(Q)), Q, atol=1e-15)
        np.testing.assert_allclose(backward.points(forward.points([1.0, 2.0, 3.0])), [1, 2, 3])


@pytest.mark.parametrize("args, says", [
    (["--in-convention", "unity", "--out-convention", "scipy"], "--out-axes"),
    (["--in-convention", "scipy", "--out-convention", "ros"], "--in-axes"),
    (["--in-convention", "aerospace"], "--out-axes"),
])
def test_one_side_without_axes_warns_once_and_names_the_flag(args, says):
    result = run("convert", *args, "identity")
    assert result.exit_code == 0 and result.stderr.count("warning") == 1
    assert "nothing is re-expressed" in result.stderr and says in result.stderr
    strict = run("convert", *args, "--strict", "identity")
    assert strict.exit_code == 1
    given = run("convert", *args, "--in-axes", "FLU", "--out-axes", "FLU", "identity")
    assert given.stderr == ""


def test_no_warning_where_neither_side_or_both_have_axes():
    for args in (["--in-convention", "scipy", "--out-convention", "eigen"], ["--convention", "unity"],
                 ["--in-convention", "unity", "--out-convention", "ros"], []):
        assert run("convert", *args, "identity").stderr == "", args


def test_conventions_of_a_pair_names_its_converter():
    gltf_unreal = run("conventions", "gltf", "unreal")
    assert gltf_unreal.exit_code == 0 and "GLTFConversions" in gltf_unreal.stdout
    assert "(x, y, z) ↦ (x, z, y)" in gltf_unreal.stdout and "would differ" in gltf_unreal.stdout
    assert "mavros" in run("conventions", "px4", "ros").stdout
    assert "To<FLU>()" in run("conventions", "unity", "ros").stdout
    assert "nothing is re-expressed" in run("conventions", "scipy", "ros").stdout
    for a in PRESET_NAMES:  # every pair can be asked
        for b in PRESET_NAMES:
            assert run("conventions", a, b).exit_code == 0


PX4_ATTITUDE = ("timestamp,q[0],q[1],q[2],q[3],rollspeed,pitchspeed,yawspeed,delta_q_reset[0],delta_q_reset[1],"
                "delta_q_reset[2],delta_q_reset[3],gyro_x,gyro_y,gyro_z\n"
                "1,0.9545906,0.041478634,0.0481749,-0.29105952,0.1,0.2,0.3,1,0,0,0,0.4,0.5,0.6\n")


def test_named_vectors_that_pass_through_a_change_of_axes_are_named_in_a_warning():
    """PX4's body rates (FRD) beside quaternions re-expressed for ROS (FLU)
    would silently mix two sets of axes: SPEC §4 passes them through
    unchanged, so one warning names each such group."""
    result = run("convert", "--in-convention", "px4", "--out-convention", "ros", "--to", "quat", input=PX4_ATTITUDE)
    assert result.exit_code == 0
    warnings = [line for line in result.stderr.splitlines() if "pass through unchanged" in line]
    assert len(warnings) == 1
    assert "rollspeed, pitchspeed, yawspeed; gyro_x, gyro_y, gyro_z" in warnings[0]
    assert "delta_q_reset" not in warnings[0]  # four parts: no vector of three
    assert "(FRD)" in warnings[0] and "RFU/FLU" in warnings[0]
    # The values themselves are passed through as they were.
    assert result.stdout.splitlines()[1].split(",")[5:8] == ["0.1", "0.2", "0.3"]


def test_no_warning_about_vectors_when_no_axes_change():
    result = run("convert", "--to", "euler", input=PX4_ATTITUDE)
    assert result.exit_code == 0 and "pass through unchanged" not in result.stderr
