"""A preset's Euler sequence holds whatever the angle columns are called
(SPEC §18, issue 30 item 1): axis-letter names only say which angle is which.
Files are shaped like the engines' dumps (900 rows); the expected numbers come
from each engine's published formula, written out here, with scipy beside it."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tests.cli_helpers import named, run
from tests.rotations import assert_same_rotation

ROWS = 900


def ok(*args, input=None):
    result = run(*args, "--precision", "exact", input=input)
    assert result.exit_code == 0, result.output
    return result


def same_xyzw(p, q, atol=1e-12):
    """The same rotations, both written x, y, z, w."""
    roll = lambda a: np.roll(np.asarray(a, float), 1, axis=-1)  # noqa: E731
    assert_same_rotation(roll(p), roll(q), atol=atol)


def csv(header, values) -> str:
    return ",".join(header) + "\n" + "".join(",".join(repr(float(v)) for v in row) + "\n" for row in values)


def hamilton(a, b):
    """Hamilton products of (N, 4) w,x,y,z quaternions, a·b."""
    aw, ax, ay, az = a.T
    bw, bx, by, bz = b.T
    return np.stack([aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw], axis=1)


def about(axis, degrees):
    """Quaternions (N, 4), w,x,y,z, of turns about one axis, as Unity's
    Quaternion.AngleAxis builds them: (cos θ/2, sin θ/2 · axis)."""
    half = np.radians(degrees) / 2
    q = np.zeros((len(degrees), 4))
    q[:, 0] = np.cos(half)
    q[:, 1 + "xyz".index(axis)] = np.sin(half)
    return q


def unity_euler(x, y, z):
    """Unity's Quaternion.Euler(x, y, z): "rotates z degrees around the z axis,
    x degrees around the x axis, and y degrees around the y axis; applied in
    that order" (docs.unity3d.com/ScriptReference/Quaternion.Euler.html), each
    about the fixed axes, so q = q_y · q_x · q_z. Returned x, y, z, w as Unity
    prints a Quaternion."""
    q = hamilton(hamilton(about("y", y), about("x", x)), about("z", z))
    return q[:, [1, 2, 3, 0]]


def unity_dump(rng):
    """Transform.eulerAngles as Unity returns them: degrees in [0, 360)."""
    return rng.uniform(0, 360, size=(ROWS, 3))


@pytest.mark.parametrize("header, flags", [
    (["eulerAngles.x", "eulerAngles.y", "eulerAngles.z"], ["--from", "euler"]),
    (["eulerAngles.x", "eulerAngles.y", "eulerAngles.z"], []),  # the prefix says Euler for sure
    (["x", "y", "z"], ["--from", "euler"]),
    (["transform.localEulerAngles.x", "transform.localEulerAngles.y", "transform.localEulerAngles.z"], []),
])
@pytest.mark.parametrize("side", ["--convention", "--in-convention"])
def test_unity_euler_columns_are_quaternion_euler_whatever_their_names(header, flags, side):
    angles = unity_dump(np.random.default_rng(30))
    result = ok("convert", side, "unity", *flags, "--to", "quat", "--scalar-last", input=csv(header, angles))
    got = named(result.stdout, [c for c in result.stdout.splitlines()[0].split(",")])
    expected = unity_euler(*angles.T)
    same_xyzw(got, expected, atol=1e-12)
    # scipy agrees with the formula: extrinsic z, x, y.
    same_xyzw(expected, Rotation.from_euler("zxy", angles[:, [2, 0, 1]], degrees=True).as_quat())
    # What the issue saw: read as intrinsic XYZ, nearly every row is off.
    wrong = Rotation.from_euler("XYZ", angles, degrees=True)
    off = np.degrees((wrong * Rotation.from_quat(got).inv()).magnitude())
    assert (off > 1e-6).sum() > 0.99 * ROWS


def test_unity_columns_in_another_order_are_matched_by_letter():
    angles = unity_dump(np.random.default_rng(31))
    shuffled = angles[:, [2, 0, 1]]  # z, x, y
    result = ok("convert", "--convention", "unity", "--from", "euler", "--to", "quat",
                input=csv(["z", "x", "y"], shuffled))
    same_xyzw(named(result.stdout, "qx,qy,qz,qw"), unity_euler(*angles.T), atol=1e-12)


def test_unity_euler_group_keeps_its_prefix_and_passes_the_rest_through():
    rng = np.random.default_rng(32)
    angles = unity_dump(rng)
    rows = np.column_stack([np.arange(ROWS) / 60.0, angles, rng.normal(size=(ROWS, 3))])
    header = ["time", "eulerAngles.x", "eulerAngles.y", "eulerAngles.z", "position.x", "position.y", "position.z"]
    result = ok("convert", "--convention", "unity", "--to", "quat", input=csv(header, rows))
    names = result.stdout.splitlines()[0].split(",")
    assert names[0] == "time" and "position.x" in names
    quat = named(result.stdout, "eulerAngles.qx,eulerAngles.qy,eulerAngles.qz,eulerAngles.qw")
    same_xyzw(quat, unity_euler(*angles.T), atol=1e-12)
    np.testing.assert_array_equal(named(result.stdout, "position.x,position.y,position.z"), rows[:, 4:])


def mathutils_xyz(x, y, z):
    """Blender's mathutils Euler((x, y, z), 'XYZ').to_quaternion(): x first,
    then y, then z, each about the fixed axes (extrinsic; pytransform3d's
    transformation ambiguities), so q = q_z · q_y · q_x; radians; w, x, y, z."""
    d = np.degrees
    return hamilton(hamilton(about("z", d(z)), about("y", d(y))), about("x", d(x)))


@pytest.mark.parametrize("side", ["--convention", "--in-convention"])
def test_blender_rotation_euler_is_extrinsic_xyz(side):
    rng = np.random.default_rng(33)
    angles = rng.uniform(-np.pi, np.pi, size=(ROWS, 3))
    header = ["rotation_euler.x", "rotation_euler.y", "rotation_euler.z"]
    result = ok("convert", side, "blender", "--to", "quat", "--scalar-first", input=csv(header, angles))
    got = named(result.stdout, [f"rotation_euler.q{c}" for c in "wxyz"])
    expected = mathutils_xyz(*angles.T)
    assert_same_rotation(got, expected, atol=1e-12)
    assert_same_rotation(expected, Rotation.from_euler("xyz", angles).as_quat(scalar_first=True), atol=1e-12)


def frotator_quaternion(pitch, yaw, roll):
    """Epic's FRotator::Quaternion (Engine/Source/Runtime/Core/Private/Math/
    UnrealMath.cpp, the scalar branch), degrees in, FQuat X, Y, Z, W out."""
    sp, cp = np.sin(np.radians(pitch) / 2), np.cos(np.radians(pitch) / 2)
    sy, cy = np.sin(np.radians(yaw) / 2), np.cos(np.radians(yaw) / 2)
    sr, cr = np.sin(np.radians(roll) / 2), np.cos(np.radians(roll) / 2)
    return np.stack([cr * sp * sy - sr * cp * cy, -cr * sp * cy - sr * cp * sy,
                     cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy], axis=1)


def unreal_rotators(rng):
    """FRotators as Unreal normalises them: pitch in [−90, 90], yaw and roll in (−180, 180]."""
    return np.column_stack([rng.uniform(-89, 89, ROWS), rng.uniform(-180, 180, ROWS), rng.uniform(-180, 180, ROWS)])


@pytest.mark.parametrize("order", [["pitch", "yaw", "roll"], ["roll", "pitch", "yaw"], ["Yaw", "Roll", "Pitch"]])
def test_unreal_pitch_yaw_roll_are_frotator_degrees(order):
    rotators = unreal_rotators(np.random.default_rng(34))  # pitch, yaw, roll
    columns = [["pitch", "yaw", "roll"].index(n.lower()) for n in order]
    result = ok("convert", "--convention", "unreal", "--to", "quat", input=csv(order, rotators[:, columns]))
    expected = frotator_quaternion(*rotators.T)
    same_xyzw(named(result.stdout, "qx,qy,qz,qw"), expected, atol=1e-12)
    # scipy: yaw about z, then pitch about y, then roll about x (intrinsic), pitch and roll negated.
    same_xyzw(expected, Rotation.from_euler("ZYX", rotators[:, [1, 0, 2]] * [1, -1, -1],
                                                       degrees=True).as_quat(), atol=1e-12)


def test_unreal_writes_pitch_yaw_roll_and_reads_them_back():
    rotators = unreal_rotators(np.random.default_rng(35))
    quats = frotator_quaternion(*rotators.T)
    result = ok("convert", "--convention", "unreal", "--to", "euler", input=csv(["qx", "qy", "qz", "qw"], quats))
    assert result.stdout.splitlines()[0] == "pitch,yaw,roll"
    np.testing.assert_allclose(named(result.stdout, "pitch,yaw,roll"), rotators, atol=1e-9)
    back = ok("convert", "--convention", "unreal", "--to", "quat", input=result.stdout)
    same_xyzw(named(back.stdout, "qx,qy,qz,qw"), quats, atol=1e-12)
    # Bare numbers under the preset are FRotator(pitch, yaw, roll) too.
    bare = ok("convert", "--convention", "unreal", "--from", "euler", "10,20,30", "--to", "quat")
    same_xyzw(np.array([float(v) for v in bare.stdout.split(",")]),
                         frotator_quaternion(*np.array([[10.0], [20.0], [30.0]]))[0], atol=1e-12)


def test_identify_reads_unreals_frotator_printout():
    rotator = np.array([[10.0, 20.0, 30.0]])
    q = frotator_quaternion(*rotator.T)[0]
    text = ",".join(f"{v:.6f}" for v in q)
    result = run("identify", "P=10.000000 Y=20.000000 R=30.000000", text)
    assert result.exit_code == 0, result.output
    import csv as csv_module

    lines = result.stdout.splitlines()
    rows = list(csv_module.reader(lines))
    assert len(rows) >= 2 and "unreal" in rows[1][3].split()
    # The labels say FRotator for sure: no other reading of the three numbers is offered.
    assert all("signs +--" in line for line in lines[1:])
    # A rotator that is not this quaternion is no match (exit 1), however the numbers are read.
    assert run("identify", "P=10 Y=20 R=31", text).exit_code == 1


def test_core_motion_roll_pitch_yaw_columns_are_its_own_axes():
    """CMAttitude's roll is about y and pitch about x: named columns are read
    as the preset's own bare numbers (roll, pitch, yaw written), in any order."""
    rng = np.random.default_rng(36)
    rpy = np.column_stack([rng.uniform(-3, 3, 50), rng.uniform(-1.5, 1.5, 50), rng.uniform(-3, 3, 50)])
    bare = ok("convert", "--in-convention", "coremotion", "--from", "euler", "--to", "quat", "--no-header",
              input="".join(",".join(map(repr, map(float, r))) + "\n" for r in rpy))
    headed = ok("convert", "--in-convention", "coremotion", "--to", "quat",
                input=csv(["yaw", "roll", "pitch"], rpy[:, [2, 0, 1]]))
    assert_same_rotation(named(headed.stdout, "qw,qx,qy,qz"),
                         np.array([[float(v) for v in line.split(",")] for line in bare.stdout.split()]), atol=1e-12)


def test_yaw_pitch_roll_under_a_preset_that_names_no_angles_is_refused_with_the_way_out():
    result = run("convert", "--convention", "unity", "--to", "quat", input="yaw,pitch,roll\n10,20,30\n")
    assert result.exit_code == 2
    assert "unity" in result.output and "--in-seq" in result.output and "Traceback" not in result.output
    # Said with --in-seq, it is read so: yaw about z, pitch y, roll x.
    said = ok("convert", "--convention", "unity", "--in-seq", "ZYX", "--to", "quat", input="yaw,pitch,roll\n10,20,30\n")
    same_xyzw(named(said.stdout, "qx,qy,qz,qw")[0],
                         Rotation.from_euler("ZYX", [10, 20, 30], degrees=True).as_quat(),
                         atol=1e-12)


def test_bvh_channels_without_a_preset_keep_the_files_order():
    """Nothing says otherwise: the file's order is the sequence (BVH)."""
    result = ok("convert", "--to", "quat", input="Hips.Zrotation,Hips.Xrotation,Hips.Yrotation\n10,20,30\n")
    assert_same_rotation(named(result.stdout, "Hips.qw,Hips.qx,Hips.qy,Hips.qz")[0],
                         Rotation.from_euler("ZXY", [10, 20, 30], degrees=True).as_quat(scalar_first=True),
                         atol=1e-12)
