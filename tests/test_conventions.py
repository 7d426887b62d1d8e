"""Presets, axes, `conventions` and `identify` (SPEC §9, issue 11).

Each ecosystem is checked against a mapping it publishes itself, written
out here from its source, never against quatcli's own preset table:

- Unity's ROS bridge (ROS-TCP-Connector, ROSGeometry/CoordinateSpaces.cs):
  FLU.ConvertFromRUF: position (z, −x, y), quaternion (q.z, −q.x, q.y, −q.w),
  angular velocity −(z, −x, y); FRD.ConvertFromRUF: (z, x, −y) and
  (q.z, q.x, −q.y, −q.w).
- mavros (ftf_frame_conversions.cpp): NED/FRD to ENU/FLU is
  q ↦ NED_ENU_Q·q·AIRCRAFT_BASELINK_Q, NED_ENU_Q = rpy(π, 0, π/2),
  AIRCRAFT_BASELINK_Q = rpy(π, 0, 0), rpy = Rz(yaw)·Ry(pitch)·Rx(roll).
- MATLAB: the Aerospace Toolbox documentation's own examples,
  angle2dcm(0.7854, 0.1, 0) and angle2quat(0.7854, 0.1, 0).
- three.js Quaternion.setFromEuler for order 'XYZ'; tf2 Quaternion::setRPY;
  Blender's eul_to_mat3 (blenlib math_rotation.c): their closed forms.
"""

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import quatcli
from quatcli.core.frames import PRESET_NAMES, PRESETS, Axes, FrameChange, Preset, axes_matrix, change_matrix, preset
from quatcli.core.identify import identify, readings
from tests.cli_helpers import numbers, ok, run
from tests.rotations import assert_same_rotation, random_quats


def csv_row(a) -> str:
    return ",".join(repr(float(v)) for v in np.ravel(a))


def values(*args, input=None):
    return numbers(ok(*args, "--precision", "exact", input=input).stdout)


# Unity's ROS bridge --------------------------------------------------------


def unity_rows(n=20, seed=3):
    q = random_quats(n, seed)  # Unity's own (x, y, z, w) below
    p = np.random.default_rng(seed).normal(size=(n, 3)) * 10
    xyzw = q[:, [1, 2, 3, 0]]
    text = "tx,ty,tz,qx,qy,qz,qw\n" + "".join(
        csv_row([*p[i], *xyzw[i]]) + "\n" for i in range(n))
    return text, p, xyzw


def test_unity_to_ros_is_what_unitys_ros_bridge_does():
    text, p, xyzw = unity_rows()
    x, y, z, w = xyzw.T
    out = numbers(ok("convert", "--in-convention", "unity", "--out-convention", "ros", "--to", "quat",
                     "--precision", "exact", input=text).stdout.split("\n", 1)[1])
    np.testing.assert_allclose(out[:, :3], np.column_stack((p[:, 2], -p[:, 0], p[:, 1])), atol=1e-12)
    bridge = np.column_stack((z, -x, y, -w))  # FLU.ConvertFromRUF(q), x,y,z,w as ROS writes it
    assert_same_rotation(out[:, [6, 3, 4, 5]], bridge[:, [3, 0, 1, 2]], atol=1e-12)


def test_unity_to_frd_is_what_unitys_ros_bridge_does():
    text, p, xyzw = unity_rows(seed=4)
    x, y, z, w = xyzw.T
    out = numbers(ok("convert", "--in-convention", "unity", "--out-axes", "FRD", "--to", "quat", "--scalar-last",
                     "--precision", "exact", input=text).stdout.split("\n", 1)[1])
    np.testing.assert_allclose(out[:, :3], np.column_stack((p[:, 2], p[:, 0], -p[:, 1])), atol=1e-12)
    bridge = np.column_stack((w * -1, z, x, -y))  # FRD.ConvertFromRUF: (q.z, q.x, −q.y, −q.w) as w,x,y,z
    assert_same_rotation(out[:, [6, 3, 4, 5]], bridge, atol=1e-12)


def test_angular_velocity_turns_as_unitys_bridge_turns_it():
    omega = np.random.default_rng(1).normal(size=(10, 3))
    x, y, z = omega.T
    np.testing.assert_allclose(FrameChange("RUF", "FLU").rates(omega), -np.column_stack((z, -x, y)), atol=1e-15)


def test_ros_to_unity_is_the_bridges_inverse():
    q = random_quats(10, 5)
    back = FrameChange("FLU", "RUF").rotations(FrameChange("RUF", "FLU").rotations(q))
    assert_same_rotation(back, q, atol=1e-15)
    x, y, z, w = q[:, [1, 2, 3, 0]].T  # ROS (x,y,z,w); ConvertToRUF: (−q.y, q.z, q.x, −q.w)
    assert_same_rotation(FrameChange("FLU", "RUF").rotations(q), np.column_stack((-w, -y, z, x)), atol=1e-15)


# mavros ---------------------------------------------------------------------


def test_px4_ned_frd_to_enu_flu_is_what_mavros_does():
    rpy = lambda r, p, y: Rotation.from_euler("ZYX", [y, p, r]).as_quat(scalar_first=True)  # noqa: E731
    ned_enu, aircraft_baselink = rpy(np.pi, 0.0, np.pi / 2), rpy(np.pi, 0.0, 0.0)
    q = random_quats(25, 6)
    expected = quatcli.multiply(quatcli.multiply(ned_enu, q), aircraft_baselink)
    rows = "".join(csv_row(r) + "\n" for r in q)
    got = values("convert", "--in-convention", "px4", "--out-axes", "RFU/FLU", "--to", "quat", input=rows)
    assert_same_rotation(got, expected, atol=1e-12)
    assert_same_rotation(FrameChange("FRD/FRD", "RFU/FLU").rotations(q), expected, atol=1e-15)


# MATLAB, aerospace ----------------------------------------------------------


def test_matlab_eul2rotm_is_scipys_intrinsic_zyx_and_angle2dcm_its_transpose():
    angles = np.random.default_rng(2).uniform(-3, 3, (12, 3))
    text = "".join(csv_row(a) + "\n" for a in angles)
    rotm = values("convert", "--from", "euler", "--convention", "matlab", "--to", "matrix", input=text)
    np.testing.assert_allclose(rotm.reshape(-1, 3, 3), Rotation.from_euler("ZYX", angles).as_matrix(), atol=1e-14)
    dcm = values("convert", "--from", "euler", "--convention", "aerospace", "--radians", "--to", "matrix",
                 input=text)
    np.testing.assert_allclose(dcm.reshape(-1, 3, 3), np.swapaxes(rotm.reshape(-1, 3, 3), 1, 2), atol=1e-14)


def test_the_aerospace_toolboxs_own_examples():
    """mathworks.com/help/aerotbx/ug/angle2dcm.html and angle2quat.html:
    yaw = 0.7854, pitch = 0.1, roll = 0 (4 decimals as printed there)."""
    common = ("--from", "euler", "--convention", "aerospace", "--radians", "0.7854,0.1,0")
    dcm = values("convert", *common, "--to", "matrix").reshape(3, 3)
    np.testing.assert_allclose(dcm, [[0.7036, 0.7036, -0.0998], [-0.7071, 0.7071, 0], [0.0706, 0.0706, 0.9950]],
                               atol=5e-5)
    q = values("convert", *common, "--to", "quat")[0]
    np.testing.assert_allclose(q, [0.9227, -0.0191, 0.0462, 0.3822], atol=5e-5)
    # And a DCM read back passively is that attitude again.
    again = values("convert", "--convention", "aerospace", "--radians", "--from", "matrix",
                   csv_row(dcm.reshape(-1)), "--to", "euler")[0]
    np.testing.assert_allclose(again, [0.7854, 0.1, 0], atol=1e-12)


# three.js, Blender, ROS rpy --------------------------------------------------


def threejs_from_euler_xyz(x, y, z):
    """three.js Quaternion.setFromEuler, order 'XYZ' (returns w,x,y,z)."""
    c1, c2, c3 = np.cos(x / 2), np.cos(y / 2), np.cos(z / 2)
    s1, s2, s3 = np.sin(x / 2), np.sin(y / 2), np.sin(z / 2)
    return np.array([c1 * c2 * c3 - s1 * s2 * s3, s1 * c2 * c3 + c1 * s2 * s3, c1 * s2 * c3 - s1 * c2 * s3,
                     c1 * c2 * s3 + s1 * s2 * c3])


def blender_eul_to_mat3(i, j, h):
    """Blender's eul_to_mat3 (column-major mat[col][row]) as a row-major matrix."""
    ci, cj, ch, si, sj, sh = np.cos(i), np.cos(j), np.cos(h), np.sin(i), np.sin(j), np.sin(h)
    cc, cs, sc, ss = ci * ch, ci * sh, si * ch, si * sh
    return np.array([[cj * ch, sj * sc - cs, sj * cc + ss], [cj * sh, sj * ss + cc, sj * cs - sc],
                     [-sj, cj * si, cj * ci]])


def tf2_set_rpy(roll, pitch, yaw):
    """tf2 Quaternion::setRPY (w,x,y,z)."""
    cr, cp, cy = np.cos(roll / 2), np.cos(pitch / 2), np.cos(yaw / 2)
    sr, sp, sy = np.sin(roll / 2), np.sin(pitch / 2), np.sin(yaw / 2)
    return np.array([cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
                     cr * cp * sy - sr * sp * cy])


@pytest.mark.parametrize("seed", range(5))
def test_threejs_xyz_is_intrinsic_blender_xyz_extrinsic_and_ros_rpy_fixed_axis(seed):
    a = np.random.default_rng(seed).uniform(-3, 3, 3)
    text = csv_row(a)
    three = values("convert", "--from", "euler", "--convention", "threejs", "--to", "quat", "--scalar-first", text)
    assert_same_rotation(three, threejs_from_euler_xyz(*a)[None], atol=1e-14)
    blender = values("convert", "--from", "euler", "--convention", "blender", "--to", "matrix", text)
    np.testing.assert_allclose(blender.reshape(3, 3), blender_eul_to_mat3(*a), atol=1e-14)
    ros = values("convert", "--from", "euler", "--convention", "ros", "--to", "quat", "--scalar-first", text)
    assert_same_rotation(ros, tf2_set_rpy(*a)[None], atol=1e-14)
    # The two "XYZ"s differ: the check could fail.
    assert quatcli.distance(three[0], ros[0]) > 1e-3


def test_unity_euler_is_z_then_x_then_y_about_the_fixed_axes():
    """Quaternion.Euler(x, y, z): z about the fixed axes first, then x, then y."""
    x, y, z = 30.0, -50.0, 75.0
    expected = Rotation.from_euler("y", y, degrees=True) * Rotation.from_euler("x", x, degrees=True) * \
        Rotation.from_euler("z", z, degrees=True)
    got = values("convert", "--from", "euler", "--convention", "unity", "--to", "quat", f"{x},{y},{z}")
    assert_same_rotation(got[:, [3, 0, 1, 2]], expected.as_quat(scalar_first=True)[None], atol=1e-14)
    back = values("convert", "--convention", "unity", "--to", "euler", "--from", "quat", csv_row(got[0]))
    np.testing.assert_allclose(back[0], [x, y, z], atol=1e-12)
    header = ok("convert", "--convention", "unity", "--to", "euler", "--header", "identity").stdout.splitlines()[0]
    assert header == "x2,y3,z1"  # written x, y, z; each name says where it comes in the sequence


# Presets and flags -----------------------------------------------------------


def test_every_pair_of_presets_round_trips():
    q = random_quats(6, 11)
    for a, b in itertools.product(PRESET_NAMES, repeat=2):
        # The input is read as its preset writes it (flags beside --in-convention set the output only).
        own = "".join(csv_row(r) + "\n" for r in (np.roll(q, -1, axis=1) if preset(a).scalar_last else q))
        forward = ok("convert", "--from", "quat", "--in-convention", a, "--out-convention", b,
                     "--to", "euler", "--precision", "exact", input=own).stdout
        back = values("convert", "--in-convention", b, "--out-convention", a, "--from", "euler", "--to", "quat",
                      "--scalar-first", input=forward)
        assert_same_rotation(back, q, atol=1e-9)


def test_flags_beside_a_preset_win():
    ros_degrees = values("convert", "--convention", "ros", "--degrees", "--from", "euler", "90,0,0",
                         "--to", "quat", "--scalar-first")
    assert_same_rotation(ros_degrees, quatcli.quat_from_axis_angle([1, 0, 0], 90)[None], atol=1e-15)
    unity_seq = ok("convert", "--convention", "unity", "--seq", "ZYX", "--to", "euler", "--header",
                   "identity").stdout.splitlines()[0]
    assert unity_seq == "Z1,Y2,X3"  # an explicit sequence drops the preset's written order too
    first = ok("convert", "--convention", "ros", "--scalar-first", "--header", "identity").stdout.splitlines()[0]
    assert first == "qw,qx,qy,qz"


def test_bad_axes_and_names_are_usage_errors():
    for args, says in [(["--in-axes", "FLX"], "three letters"), (["--in-axes", "FFU"], "once"),
                       (["--in-axes", "FLU/RUF"], "handedness"), (["--convention", "houdini"], "houdini")]:
        result = run("convert", *args, "--out-axes", "FLU", "identity")
        assert result.exit_code == 2 and says in result.stderr, result.stderr


def test_no_axes_on_one_side_re_express_nothing():
    q = "0.5,0.5,0.5,0.5"
    plain = values("convert", q)
    assert np.array_equal(values("convert", "--in-axes", "RUF", q), plain)
    assert np.array_equal(values("convert", "--in-convention", "unity", "--out-convention", "scipy",
                                 "--scalar-first", "--from", "quat", "0.5,0.5,0.5,0.5"), plain)


def test_points_follow_the_world_axes():
    out = values("rotate", "--in-convention", "unity", "--out-convention", "ros", "q:0,0,0,1", "1,2,3")
    np.testing.assert_array_equal(out, [[3, -1, 2]])  # the bridge's FLU world: (z, −x, y)


# Axes as mathematics ---------------------------------------------------------


ALL_AXES = ["".join(p) for p in itertools.product("FB", "LR", "UD")]
ALL_AXES = [a[i] + a[j] + a[k] for a in ALL_AXES for i, j, k in itertools.permutations(range(3))]


def test_there_are_48_axes_sets_half_of_them_left_handed():
    assert len(set(ALL_AXES)) == 48
    dets = [np.linalg.det(axes_matrix(a)) for a in ALL_AXES]
    assert sorted(set(np.round(dets).astype(int))) == [-1, 1] and sum(d > 0 for d in dets) == 24


@settings(max_examples=60)
@given(st.sampled_from(ALL_AXES), st.sampled_from(ALL_AXES), st.integers(0, 1000))
def test_axes_changes_preserve_angles_and_agree_with_matrices(a, b, seed):
    q = random_quats(8, seed)
    change = FrameChange(a, b)
    moved = change.rotations(q)
    for i, j in itertools.combinations(range(8), 2):
        assert abs(quatcli.distance(q[i], q[j]) - quatcli.distance(moved[i], moved[j])) < 1e-10
    c = change_matrix(a, b)
    np.testing.assert_allclose(quatcli.matrix_from_quat(moved), c @ quatcli.matrix_from_quat(q) @ c.T, atol=1e-14)
    # A rotated point, re-expressed, is the re-expressed rotation of the re-expressed point.
    p = np.random.default_rng(seed).normal(size=(8, 3))
    np.testing.assert_allclose(change.points(quatcli.rotate_points(q, p)),
                               quatcli.rotate_points(moved, change.points(p)), atol=1e-13)


def test_frames_api_without_the_cli():
    assert preset("Unity").axes == "RUF" and Axes.parse("rfu/flu") == Axes("RFU", "FLU")
    q_unity = [np.sqrt(0.5), 0, np.sqrt(0.5), 0]  # 90° about Unity's up
    assert_same_rotation(quatcli.frames.convert_between(q_unity, "unity", "ros"),
                         [np.sqrt(0.5), 0, 0, -np.sqrt(0.5)], atol=1e-15)
    with pytest.raises(ValueError, match="one of"):
        preset("houdini")


# conventions ------------------------------------------------------------------


def test_conventions_lists_every_preset_and_shows_one_with_sources():
    listing = ok("conventions").stdout.splitlines()
    assert listing[0] == "name,quaternion,euler,unit,matrices,axes,what"
    assert [line.split(",")[0] for line in listing[1:]] == list(PRESET_NAMES)
    for name in ("quatcli", "scipy", "ros", "eigen", "matlab", "aerospace", "px4", "unity", "unreal", "blender",
                 "threejs", "gltf", "opencv"):
        assert name in PRESET_NAMES
    unity = ok("conventions", "unity").stdout
    assert "RUF (left-handed)" in unity and "CoordinateSpaces.cs" in unity and "--scalar-last" in unity
    assert run("conventions", "houdini").exit_code == 2
    assert all(p.sources for p in PRESETS)


# identify ---------------------------------------------------------------------


def written(q, p, kind, decimals):
    """Rotation q written as preset p writes ``kind``, rounded."""
    return ok("convert", "--from", "quat", "--in-convention", "quatcli", "--out-convention", p.name, "--to", kind,
              "--precision", str(decimals), csv_row(q)).stdout.strip()


def truth(p, kind):
    def matches(r):
        if kind == "quat":
            return r.kind == "quat" and r.scalar_last == bool(p.scalar_last)  # not fixed: quatcli's w first
        if kind == "euler":
            return r.kind == "euler" and r.seq == p.euler and r.degrees == p.degrees and \
                (r.order or None) == p.angle_order
        if kind == "rotvec":
            return r.kind == "rotvec" and r.degrees == p.degrees
        # A column-major active matrix (gltf, threejs, webxr) reads as a row-major passive one.
        return r.kind == "matrix" and r.passive == (p.passive != (p.matrix_order == "column"))
    return matches


def texts_of(q, p: Preset, decimals):
    """A rotation as preset p writes it: its quaternion, its Euler angles (or
    rotation vector, for those that write one), its matrix; with the check
    that picks out the true reading of each."""
    kinds = ["quat", "euler" if p.euler else ("rotvec" if p.rotvec else None), "matrix"]
    return [(written(q, p, k, decimals), truth(p, k)) for k in kinds if k]


@pytest.mark.parametrize("decimals", [4, 6, 9])
@pytest.mark.parametrize("name", PRESET_NAMES)
def test_identify_finds_each_presets_own_reading_first_or_tied(name, decimals):
    p = preset(name)
    for seed in range(3):
        q = random_quats(1, seed + 10 * decimals)[0]
        written_texts = texts_of(q, p, decimals)
        parsed = [(np.array(t.replace(",", " ").split(), dtype=float), decimals) for t, _ in written_texts]
        matches = identify(parsed)
        assert matches, written_texts
        true = [m for m in matches if all(want(r) for (_, want), r in zip(written_texts, m.readings))]
        assert true, ([t for t, _ in written_texts], [[r.label for r in m.readings] for m in matches[:5]])
        assert true[0].residual <= matches[0].residual + 1e-12
        # Each reading names the preset, where the preset fixes that kind (maya fixes no quaternion order).
        assert all(p.name in r.presets() for r in true[0].readings if not (r.kind == "quat" and p.scalar_last is None))


@pytest.mark.parametrize("decimals", [4, 6, 9])
@pytest.mark.parametrize("pair", [("scipy", "unity"), ("matlab", "ros"), ("aerospace", "threejs"),
                                  ("quatcli", "blender"), ("px4", "unity")])
def test_identify_tells_two_ecosystems_apart(pair, decimals):
    """One rotation as two ecosystems print it (the question identify answers)."""
    a, b = preset(pair[0]), preset(pair[1])
    for seed in range(3):
        q = random_quats(1, seed + 10 * decimals)[0]
        texts = [texts_of(q, a, decimals)[0], texts_of(q, b, decimals)[1]]
        parsed = [(np.array(t.replace(",", " ").split(), dtype=float), decimals) for t, _ in texts]
        matches = identify(parsed)
        true = [m for m in matches if all(want(r) for (_, want), r in zip(texts, m.readings))]
        assert true and true[0].residual <= matches[0].residual + 1e-12


def test_identify_cli_best_first_exit_1_when_none():
    s = np.sqrt(0.5)
    out = ok("identify", f"0 0 {s:.7f} {s:.7f}", "0,0,90").stdout.splitlines()
    assert out[0].startswith("rank,residual,reading 1,presets 1,reading 2,presets 2")
    assert '"quaternion x,y,z,w"' in out[1]
    # Unity's reading of both texts, its Euler angles in its own order: one handedness a row (SPEC §18).
    assert out[2] == '2,0,"quaternion x,y,z,w",unity unreal,"euler zxy (extrinsic) written x,y,z, degrees",unity'
    none = run("identify", "0.5,0.5,0.5,0.5", "0,0,1,0")
    assert none.exit_code == 1 and "no reading" in none.stderr
    assert run("identify", "1,2").exit_code == 2


def test_identify_tolerance_comes_from_the_digits():
    q = quatcli.quat_from_euler([10, 20, 30], seq="ZYX")
    coarse = ",".join(f"{v:.2f}" for v in q)
    assert identify([(np.array(coarse.split(","), dtype=float), 2), (np.array([10.0, 20, 30]), 6)])
    # Half a degree off: within reach of a 2-decimal quaternion (±0.005 a
    # component), out of reach of an 8-decimal one.
    off = np.array([10.0, 20, 30.5])
    assert [m for m in identify([(np.array(coarse.split(","), dtype=float), 2), (off, 6)])
            if m.readings[1].seq == "ZYX" and m.readings[1].degrees]
    fine = ",".join(f"{v:.8f}" for v in q)
    assert not [m for m in identify([(np.array(fine.split(","), dtype=float), 8), (np.array([10.0, 20, 30.5]), 6)])
                if m.readings[1].seq == "ZYX" and m.readings[1].degrees]
    assert readings([1, 0, 0], 6)  # 3 numbers read many ways


def test_blender_to_gltf_is_the_exporters_axis_matrix_and_unreal_to_ros_flips_y():
    """glTF exporter: [[1,0,0],[0,0,1],[0,−1,0]] (atteneder's gist of Blender's
    io_scene_gltf2); carla ros-bridge transforms.py: Unreal to ROS is y ↦ −y."""
    np.testing.assert_array_equal(change_matrix(preset("blender").axes, preset("gltf").axes),
                                  [[1, 0, 0], [0, 0, 1], [0, -1, 0]])
    # CARLA's API gives Unreal's axes in metres, not the engine's centimetres: --scale 100 undoes the preset's
    # cm → m, so only the axes change, into ROS's body (FLU) axes, as carla's bridge does.
    out = values("rotate", "--in-convention", "unreal", "--out-convention", "ros", "--out-axes", "FLU", "--scale",
                 "100", "identity", "1,2,3")
    np.testing.assert_allclose(out, [[1, -2, 3]], atol=1e-13)


def test_input_gimbal_warnings_read_the_angles_as_the_input_writes_them():
    """Unity writes x, y, z of z-x-y: x is the middle angle, in degrees."""
    clear = run("euler", "--in-convention", "unity", "--out-convention", "ros", "--from", "euler", "0,90,0")
    assert clear.exit_code == 0 and clear.stderr == ""
    locked = run("euler", "--in-convention", "unity", "--out-convention", "ros", "--from", "euler", "90,0,0")
    assert "input near gimbal lock (zxy): middle angle x2 = 90°" in locked.stderr
    assert "1.5708 rad" in locked.stderr  # the output's own warning, in the output's unit


@pytest.mark.parametrize("fmt", ["csv", "jsonl"])
def test_unity_euler_written_and_read_back_is_the_same_rotation(fmt):
    """Columns named x2,y3,z1 (or JSON's seq and angles) say the sequence's
    order themselves: reading them back must not reorder them again."""
    a = ok("convert", "--convention", "unity", "--from", "euler", "10,20,30", "--to", "euler", "--header",
           "--format", fmt).stdout
    back = ok("convert", "--convention", "unity", "--to", "euler", "--format", "csv", input=a).stdout
    assert back.splitlines()[-1] == "10,20,30"
    plain = ok("convert", "--to", "euler", "--seq", "zxy", "--format", "csv", input=a).stdout
    assert plain.splitlines()[-1] == "30,10,20"  # z, x, y: the sequence's own order
    if fmt == "jsonl":
        assert '"seq": "zxy", "angles": [30, 10, 20]' in a


def test_a_position_x_y_z_beside_the_rotation_turns_with_the_axes_too():
    """examples/camera.csv is a Unity-style shot list: x,y,z position and
    qw,qx,qy,qz. Into ROS the position is (z, −x, y), as the bridge has it,
    under its own names, in convert, euler and slerp alike."""
    from pathlib import Path

    text = (Path(__file__).resolve().parent.parent / "examples" / "camera.csv").read_text()
    src = np.array([[0, 0, 2], [4, 0, 2], [4, 4, 1]], dtype=float)
    expected = np.column_stack((src[:, 2], -src[:, 0], src[:, 1]))
    for command in (["convert"], ["euler"], ["slerp", "--fps", "1"]):
        out = ok(*command, "--in-convention", "unity", "--out-convention", "ros", input=text).stdout.splitlines()
        names = out[0].split(",")
        assert [n for n in names if n in ("x", "y", "z", "tx", "ty", "tz")] == ["x", "y", "z"], out[0]
        cols = [names.index(n) for n in ("x", "y", "z")]
        got = np.array([[float(line.split(",")[c]) for c in cols] for line in out[1:]])
        np.testing.assert_allclose(got, expected, atol=1e-12, err_msg=" ".join(command))
    # Without an axes change the columns pass through untouched.
    assert ok("convert", input=text).stdout.splitlines()[1].startswith("wide,0,0,0,2,")
