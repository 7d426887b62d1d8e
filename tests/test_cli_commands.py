import json

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tests.cli_helpers import numbers, ok, run
from tests.rotations import assert_same_rotation

S = np.sqrt(0.5)


# --- rotation syntax (SPEC §2) ---------------------------------------------

@pytest.mark.parametrize("literal", [
    "aa:0,0,1,90", "axis-angle:0 0 1 90", "q:0.70710678118654757,0,0,0.70710678118654757",
    "quat:[0.70710678118654757, 0, 0, 0.70710678118654757]", "m:0,-1,0,1,0,0,0,0,1",
    "matrix:0,-1,0,0,1,0,0,0,0,0,1,0,0,0,0,1", "rv:0,0,90", "rotvec:(0, 0, 90)", "e:90,0,0", "e:ZYX:90,0,0",
    "euler:xyz:0,0,90", "E:zyz:90,0,0",
])
def test_every_kind_and_alias_reads_a_quarter_turn_about_z(literal):
    q = numbers(ok("convert", literal, "--to", "quat").output)
    if q.shape[1] == 7:  # a 4×4 is a pose (SPEC §16): its translation, zero here, is written before the rotation
        np.testing.assert_array_equal(q[:, :3], [[0, 0, 0]])
        q = q[:, 3:]
    np.testing.assert_allclose(q, [[S, 0, 0, S]], atol=1e-9)


def test_bare_numbers_by_count_and_from():
    np.testing.assert_allclose(numbers(ok("convert", "0,0,0,1").output), [[0, 0, 0, 1]])
    np.testing.assert_allclose(numbers(ok("convert", "1,0,0,0,0,-1,0,1,0").output), [[S, S, 0, 0]], atol=1e-9)
    np.testing.assert_allclose(numbers(ok("convert", "--from", "rv", "0,90,0").output), [[S, 0, S, 0]], atol=1e-9)
    np.testing.assert_allclose(numbers(ok("convert", "--from", "aa", "1 0 0 90").output), [[S, S, 0, 0]], atol=1e-9)


def test_leading_minus_is_a_number_not_an_option():
    out = numbers(ok("convert", "--from", "quat", "-0.5,0.5,0.5,0.5", "--to", "quat", "--no-canonical").output)
    np.testing.assert_allclose(out, [[-0.5, 0.5, 0.5, 0.5]])
    out = numbers(ok("convert", "-0.5,-0.5,-0.5,-0.5").output)
    np.testing.assert_allclose(out, [[0.5, 0.5, 0.5, 0.5]])


def test_three_bare_numbers_are_a_usage_error_naming_from():
    result = run("convert", "10,20,30")
    assert result.exit_code == 2
    assert "--from" in result.output


def test_identity():
    np.testing.assert_allclose(numbers(ok("convert", "identity", "--to", "rotvec").output), [[0, 0, 0]])


# --- conventions (SPEC §1) -------------------------------------------------

def test_scalar_last_in_and_out():
    out = numbers(ok("convert", "q:0,0,0.70710678118654757,0.70710678118654757", "--scalar-last").output)
    np.testing.assert_allclose(out, [[0, 0, S, S]], atol=1e-9)
    # Reading scalar-last really reads w last: 90° about z, written x,y,z,w.
    out = numbers(ok("convert", "q:0,0,0.70710678118654757,0.70710678118654757", "--scalar-last",
                     "--to", "axis-angle").output)
    np.testing.assert_allclose(out, [[0, 0, 1, 90]], atol=1e-9)


def test_canonical_sign_by_default():
    np.testing.assert_allclose(numbers(ok("convert", "q:-1,0,0,0").output), [[1, 0, 0, 0]])
    np.testing.assert_allclose(numbers(ok("convert", "q:-1,0,0,0", "--no-canonical").output), [[-1, 0, 0, 0]])


def test_radians():
    out = numbers(ok("convert", "aa:0,0,1,1.5707963267948966", "--radians", "--to", "rotvec").output)
    np.testing.assert_allclose(out, [[0, 0, np.pi / 2]], atol=1e-9)


def test_euler_sequences_against_scipy():
    angles = [10.0, 20.0, 30.0]
    for seq in ("ZYX", "xyz", "ZXZ", "yxy"):
        out = numbers(ok("convert", f"e:{seq}:10,20,30", "--to", "quat", "--precision", "exact").output)
        assert_same_rotation(out, Rotation.from_euler(seq, angles, degrees=True).as_quat(scalar_first=True), 1e-15)
        out = numbers(ok("convert", "e:10,20,30", "--in-seq", seq, "--seq", "ZYX", "--to", "euler").output)
        expected = Rotation.from_euler(seq, angles, degrees=True).as_euler("ZYX", degrees=True)
        np.testing.assert_allclose(out, [expected], atol=1e-8)


# --- convert -----------------------------------------------------------------

def test_convert_to_several_kinds_in_order():
    out = numbers(ok("convert", "aa:0,0,1,90", "--to", "rotvec,matrix").output)
    np.testing.assert_allclose(out, [[0, 0, 90, 0, -1, 0, 1, 0, 0, 0, 0, 1]], atol=1e-9)


def test_convert_all_without_terminal_writes_every_column():
    result = ok("convert", "aa:0,0,1,90", "--to", "all", "--header")
    head, row = result.output.strip().splitlines()
    assert head == "qw,qx,qy,qz,r11,r12,r13,r21,r22,r23,r31,r32,r33,ax,ay,az,angle,rx,ry,rz,Z1,Y2,X3"
    np.testing.assert_allclose(numbers(row)[0], [S, 0, 0, S, 0, -1, 0, 1, 0, 0, 0, 0, 1, 0, 0, 1, 90, 0, 0, 90,
                                                 90, 0, 0], atol=1e-9)


def test_convert_many_arguments_of_mixed_kinds_keep_order():
    out = numbers(ok("convert", "aa:1,0,0,180", "q:1,0,0,0", "e:0,0,180", "--to", "quat").output)
    np.testing.assert_allclose(out, [[0, 1, 0, 0], [1, 0, 0, 0], [0, 1, 0, 0]], atol=1e-12)


# --- output (SPEC §5) --------------------------------------------------------

def test_number_format_and_precision():
    assert ok("convert", "aa:0,0,1,90").output == "0.707106781,0,0,0.707106781\n"
    assert ok("convert", "aa:0,0,1,90", "--precision", "3").output == "0.707,0,0,0.707\n"
    exact = ok("convert", "aa:0,0,1,90", "--precision", "exact").output.strip().split(",")
    assert float(exact[0]) == np.cos(np.pi / 4) and exact[1] == "0"
    # No -0 and no 1e-17 noise: 180° about z has w = cos 90°.
    assert ok("convert", "aa:0,0,-1,180").output == "0,0,0,1\n"


def test_formats():
    assert ok("convert", "aa:0,0,1,90", "--format", "tsv", "--header").output == \
        "qw\tqx\tqy\tqz\n0.707106781\t0\t0\t0.707106781\n"
    assert ok("convert", "aa:0,0,1,90", "--format", "plain", "--header").output == "0.707106781 0 0 0.707106781\n"
    data = json.loads(ok("convert", "aa:0,0,1,90", "--to", "all", "--format", "json").output)
    assert len(data) == 1
    obj = data[0]
    np.testing.assert_allclose(obj["quat"], [S, 0, 0, S], atol=1e-9)
    np.testing.assert_allclose(obj["matrix"], [[0, -1, 0], [1, 0, 0], [0, 0, 1]], atol=1e-9)
    assert obj["axis_angle"]["angle"] == 90 and obj["axis_angle"]["axis"] == [0, 0, 1]
    assert obj["rotvec"] == [0, 0, 90] and obj["euler"] == {"seq": "ZYX", "angles": [90, 0, 0]}
    lines = ok("convert", "identity", "aa:1,0,0,90", "--format", "jsonl").output.splitlines()
    assert [json.loads(line)["quat"][0] for line in lines] == [1, pytest.approx(S, abs=1e-9)]


def test_table_format_has_header_and_values():
    out = ok("convert", "aa:0,0,1,90", "--format", "table").output
    assert "qw" in out and "0.707106781" in out and "\x1b[" not in out


# --- compose -----------------------------------------------------------------

def test_compose_world_and_body_order():
    # z90 then x90 about the world: x ↦ y ↦ z. About the body: the second turn is about the new x (= world y).
    world = numbers(ok("compose", "aa:0,0,1,90", "aa:1,0,0,90", "--to", "matrix").output).reshape(3, 3)
    np.testing.assert_allclose(world @ [1, 0, 0], [0, 0, 1], atol=1e-9)
    body = numbers(ok("compose", "aa:0,0,1,90", "aa:1,0,0,90", "--body", "--to", "matrix").output).reshape(3, 3)
    rz, rx = Rotation.from_euler("z", 90, degrees=True), Rotation.from_euler("x", 90, degrees=True)
    np.testing.assert_allclose(body, (rz * rx).as_matrix(), atol=1e-9)
    np.testing.assert_allclose(world, (rx * rz).as_matrix(), atol=1e-9)


def test_compose_three_matches_scipy():
    out = numbers(ok("compose", "e:10,20,30", "aa:1,2,3,40", "rv:5,-6,7", "--precision", "exact").output)
    a = Rotation.from_euler("ZYX", [10, 20, 30], degrees=True)
    b = Rotation.from_rotvec(np.radians(40) * np.array([1, 2, 3]) / np.sqrt(14))
    c = Rotation.from_rotvec([5, -6, 7], degrees=True)
    assert_same_rotation(out, (c * b * a).as_quat(scalar_first=True), atol=1e-15)


# --- slerp -------------------------------------------------------------------

def test_slerp_t_and_steps():
    out = numbers(ok("slerp", "identity", "aa:0,0,1,90", "--t", "0.5", "--to", "axis-angle").output)
    np.testing.assert_allclose(out, [[0.5, 0, 0, 1, 45]], atol=1e-9)
    out = numbers(ok("slerp", "identity", "aa:0,0,1,90", "--steps", "4", "--to", "rotvec").output)
    np.testing.assert_allclose(out, [[0, 0, 0, 0], [1 / 3, 0, 0, 30], [2 / 3, 0, 0, 60], [1, 0, 0, 90]], atol=1e-8)


def test_slerp_shortest_and_long():
    out = numbers(ok("slerp", "identity", "aa:0,0,1,270", "--t", "0.5", "--to", "rotvec").output)
    np.testing.assert_allclose(out, [[0.5, 0, 0, -45]], atol=1e-9)
    out = numbers(ok("slerp", "identity", "aa:0,0,1,270", "--t", "0.5", "--long", "--to", "rotvec").output)
    np.testing.assert_allclose(out, [[0.5, 0, 0, 135]], atol=1e-9)


def test_slerp_warns_when_180_apart():
    result = run("slerp", "identity", "aa:1,1,0,180", "--t", "0.5")
    assert result.exit_code == 0
    assert "quatcli: warning:" in result.stderr and "180° apart" in result.stderr
    assert run("slerp", "identity", "aa:1,1,0,180", "--t", "0.5", "--strict").exit_code == 1


def test_slerp_needs_t_or_steps():
    assert run("slerp", "identity", "aa:0,0,1,90").exit_code == 2
    assert run("slerp", "identity", "aa:0,0,1,90", "--t", "0.5", "--steps", "3").exit_code == 2


# --- rotate ------------------------------------------------------------------

def test_rotate_points_inverse_and_pivot():
    np.testing.assert_allclose(numbers(ok("rotate", "aa:0,0,1,90", "1,0,0", "0,1,0").output),
                               [[0, 1, 0], [-1, 0, 0]], atol=1e-9)
    np.testing.assert_allclose(numbers(ok("rotate", "aa:0,0,1,90", "1,0,0", "--inverse").output), [[0, -1, 0]],
                               atol=1e-9)
    np.testing.assert_allclose(numbers(ok("rotate", "aa:0,0,1,180", "2,0,0", "--about", "1,0,0").output),
                               [[0, 0, 0]], atol=1e-9)
    np.testing.assert_allclose(numbers(ok("rotate", "aa:0,0,1,90", "-1,0,0").output), [[0, -1, 0]], atol=1e-9)


def test_rotate_bad_point():
    result = run("rotate", "aa:0,0,1,90", "1,0")
    assert result.exit_code == 1
    assert 'argument 2: a point needs 3 numbers x,y,z, found 2 ("1,0")' in result.stderr


# --- euler -------------------------------------------------------------------

def test_euler_default_zyx_and_other_sequences():
    np.testing.assert_allclose(numbers(ok("euler", "aa:0,0,1,30").output), [[30, 0, 0]], atol=1e-9)
    out = numbers(ok("euler", "e:XYZ:10,20,30", "--seq", "ZYX").output)
    expected = Rotation.from_euler("XYZ", [10, 20, 30], degrees=True).as_euler("ZYX", degrees=True)
    np.testing.assert_allclose(out, [expected], atol=1e-8)


def test_euler_all_seqs_lists_24_against_scipy():
    result = ok("euler", "e:ZYX:10,20,30", "--all-seqs", "--header")
    lines = result.output.strip().splitlines()
    assert lines[0] == "seq,angle1,angle2,angle3"
    assert len(lines) == 25
    r = Rotation.from_euler("ZYX", [10, 20, 30], degrees=True)
    for line in lines[1:]:
        seq, *angles = line.split(",")
        assert_same_rotation(Rotation.from_euler(seq, np.array(angles, float), degrees=True).as_quat(
            scalar_first=True), r.as_quat(scalar_first=True), atol=1e-8)


def test_gimbal_lock_warning_names_argument_and_middle_angle():
    result = run("euler", "identity", "aa:0,1,0,89.5")
    assert result.exit_code == 0
    assert result.stderr.count("quatcli: warning:") == 1
    assert "argument 2" in result.stderr and "gimbal lock" in result.stderr and "89.5" in result.stderr
    np.testing.assert_allclose(numbers(result.stdout), [[0, 0, 0], [0, 89.5, 0]], atol=1e-9)


def test_gimbal_tolerance_only_decides_the_warning():
    wide = run("euler", "aa:0,1,0,85", "--gimbal-tol", "10")
    narrow = run("euler", "aa:0,1,0,85", "--gimbal-tol", "1")
    assert "gimbal lock" in wide.stderr and "gimbal lock" not in narrow.stderr
    assert wide.stdout == narrow.stdout


def test_gimbal_input_and_exact_lock():
    result = run("euler", "e:ZYX:10,90,20")
    assert result.stderr.count("gimbal lock") == 1
    assert "argument 1: input near gimbal lock (ZYX)" in run("euler", "e:ZYX:10,90,20", "--seq", "XYZ").stderr
    assert "third angle is set to 0" in result.stderr
    np.testing.assert_allclose(numbers(result.stdout), [[-10, 90, 0]], atol=1e-9)
    proper = run("euler", "identity", "--seq", "ZXZ")
    assert "gimbal lock" in proper.stderr and "0° or 180°" in proper.stderr
    assert run("euler", "identity", "--seq", "ZXZ", "--quiet").stderr == ""
