"""Files other tools write (issue 9, and the names of issue 13): file
arguments, rostopic and prefixed names, groups, spreadsheets with ';' and
quotes, JSON arrays, JSON lines and ROS messages as JSON, KITTI and 4×4
poses, PX4 and MAVLink names, rows that carry their own rotation. Each is
generated here and checked against scipy, with round trips where a format
is written back, and the accounting of SPEC §4 on every path."""

import json
import re

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from tests.cli_helpers import named, numbers, ok, process, run
from tests.rotations import assert_same_rotation, random_quats


def euler_of(q):
    return Rotation.from_quat(q, scalar_first=True).as_euler("ZYX", degrees=True)


def same_euler(got, q, atol=1e-8):
    assert_same_rotation(Rotation.from_euler("ZYX", got, degrees=True).as_quat(scalar_first=True), q, atol=atol)


def r(v):
    return repr(float(v))


# --- file arguments ------------------------------------------------------------

def test_a_file_argument_is_read_as_stdin_would_be(tmp_path):
    q = random_quats(20, seed=60)
    text = "qw,qx,qy,qz\n" + "".join(",".join(map(r, row)) + "\n" for row in q)
    path = tmp_path / "imu.csv"
    path.write_text(text)
    from_file = process("euler", str(path))
    from_stdin = process("euler", input=text)
    assert from_file.returncode == 0 and from_file.stdout == from_stdin.stdout
    same_euler(numbers(from_file.stdout.decode().split("\n", 1)[1]), q)


def test_several_files_one_after_another_each_with_its_own_header(tmp_path):
    q = random_quats(6, seed=61)
    (tmp_path / "a.csv").write_text("qw,qx,qy,qz\n" + "".join(",".join(map(r, row)) + "\n" for row in q[:3]))
    # The second file's columns come in another order and with a label: its own header says so.
    (tmp_path / "b.csv").write_text("x,y,z,w\n" + "".join(",".join(map(r, row[[1, 2, 3, 0]])) + "\n" for row in q[3:]))
    out = ok("convert", str(tmp_path / "a.csv"), str(tmp_path / "b.csv")).stdout.splitlines()
    assert out[0] == "qw,qx,qy,qz" and len(out) == 7
    assert_same_rotation(numbers("\n".join(out[1:])), q, atol=1e-8)  # 9 decimals printed


def test_files_whose_outputs_differ_and_bad_rows_name_the_file(tmp_path):
    (tmp_path / "a.csv").write_text("qw,qx,qy,qz\n1,0,0,0\n")
    (tmp_path / "b.csv").write_text("qw,qx,qy,qz,label\n1,0,0,0,x\n")
    (tmp_path / "c.csv").write_text("qw,qx,qy,qz\n1,0,0,0\n1,0\n")
    differ = run("convert", str(tmp_path / "a.csv"), str(tmp_path / "b.csv"))
    assert differ.exit_code == 1 and "b.csv: its rows give the columns" in differ.stderr
    bad = run("convert", str(tmp_path / "a.csv"), str(tmp_path / "c.csv"))
    assert bad.exit_code == 1 and bad.stdout == "qw,qx,qy,qz\n1,0,0,0\n1,0,0,0\n"
    assert f"{tmp_path / 'c.csv'}: line 3: expected 4 fields, found 2" in bad.stderr


def test_files_and_literals_do_not_mix_and_neither_says_so(tmp_path):
    (tmp_path / "a.csv").write_text("qw,qx,qy,qz\n1,0,0,0\n")
    mixed = run("convert", str(tmp_path / "a.csv"), "identity")
    assert mixed.exit_code == 2 and "cannot be mixed" in mixed.stderr
    neither = run("convert", str(tmp_path / "missing.csv"))
    assert neither.exit_code == 1 and "is neither a rotation" in neither.stderr and "nor a file" in neither.stderr


def test_rotate_and_slerp_take_files(tmp_path):
    (tmp_path / "p.csv").write_text("name,x,y,z\ntip,1,0,0\n")
    assert ok("rotate", "aa:0,0,1,90", str(tmp_path / "p.csv")).stdout == "name,x,y,z\ntip,0,1,0\n"
    (tmp_path / "k.csv").write_text("t,qw,qx,qy,qz\n0,1,0,0,0\n2,0.7071067811865476,0,0,0.7071067811865476\n")
    out = ok("slerp", str(tmp_path / "k.csv"), "--at", "1", "--to", "rotvec").stdout
    np.testing.assert_allclose(numbers(out.splitlines()[1]), [[1, 0, 0, 45]], atol=1e-9)


# --- names as other tools write them ---------------------------------------------

def rostopic_imu(q, seed=0):
    rng = np.random.default_rng(seed)
    names = ["%time", "field.header.seq", "field.header.stamp", "field.header.frame_id",
             "field.orientation.x", "field.orientation.y", "field.orientation.z", "field.orientation.w",
             *[f"field.orientation_covariance{i}" for i in range(9)],
             "field.angular_velocity.x", "field.angular_velocity.y", "field.angular_velocity.z",
             "field.linear_acceleration.x", "field.linear_acceleration.y", "field.linear_acceleration.z"]
    rows = []
    for i, qi in enumerate(q):
        stamp = 1700000000000000000 + i * 10_000_000
        rows.append([str(stamp + 1234), str(i), str(stamp), "imu_link", *map(r, qi[[1, 2, 3, 0]]),
                     *["0"] * 9, *map(r, rng.normal(size=3)), *map(r, rng.normal(size=3))])
    return ",".join(names) + "\n" + "".join(",".join(row) + "\n" for row in rows), rows


def test_rostopic_csv_reads_the_orientation_and_keeps_everything_else():
    q = random_quats(30, seed=62)
    text, rows = rostopic_imu(q)
    out = ok("euler", input=text).stdout.splitlines()
    header = out[0].split(",")
    # SPEC §11: the group's columns are replaced in place, named with its prefix.
    assert header[4:7] == ["field.orientation.Z1", "field.orientation.Y2", "field.orientation.X3"]
    assert header[:4] == text.split(",")[:4]
    got = [line.split(",") for line in out[1:]]
    same_euler(np.array([[float(v) for v in g[4:7]] for g in got]), q)
    assert [g[:4] for g in got] == [row[:4] for row in rows]           # stamps byte for byte
    assert [g[7:] for g in got] == [row[8:] for row in rows]           # the rest in place


def test_rostopic_keyframes_use_the_header_stamp_as_time():
    q = random_quats(5, seed=63)
    text, _ = rostopic_imu(q)
    out = ok("slerp", "--at", "1700000000020000000", "--to", "quat", input=text).stdout.splitlines()
    names = out[0].split(",")
    # Every column in its place under its own name; the stamp is the time, %time a copy of it (SPEC §11).
    assert names[:8] == ["%time", "field.header.seq", "field.header.stamp", "field.header.frame_id",
                         "field.orientation.w", "field.orientation.x", "field.orientation.y", "field.orientation.z"]
    row = out[1].split(",")
    assert row[2] == "1700000000020000000" and row[0] == "1700000000020001234"   # exact, the copy's offset kept
    assert row[1] == "2" and row[3] == "imu_link"                                 # counter and text held
    assert_same_rotation(numbers(",".join(row[4:8])), q[2], atol=1e-8)


@pytest.mark.parametrize("names", [
    "orientation_w,orientation_x,orientation_y,orientation_z", "quat_w,quat_x,quat_y,quat_z",
    "rot_w,rot_x,rot_y,rot_z", "pose/orientation/w,pose/orientation/x,pose/orientation/y,pose/orientation/z",
    "Q_W,Q_X,Q_Y,Q_Z", "q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z []",
])
def test_prefixed_names_are_read_as_the_rest_says(names):
    q = random_quats(3, seed=64)
    text = f"label,{names}\n" + "".join("a," + ",".join(map(r, row)) + "\n" for row in q)
    out = ok("euler", input=text).stdout.splitlines()
    same_euler(numbers("\n".join(line.split(",", 1)[1] for line in out[1:])), q)


def test_of_two_groups_the_orientation_wins_and_without_one_the_first_with_a_warning():
    q = random_quats(2, seed=65)
    other = random_quats(2, seed=66)
    header = "imu.orientation.w,imu.orientation.x,imu.orientation.y,imu.orientation.z,ref.w,ref.x,ref.y,ref.z"
    text = header + "\n" + "".join(",".join(map(r, [*a, *b])) + "\n" for a, b in zip(q, other))
    out = ok("convert", "--to", "euler", input=text).stdout.splitlines()
    assert out[0] == "imu.orientation.Z1,imu.orientation.Y2,imu.orientation.X3,ref.w,ref.x,ref.y,ref.z"
    same_euler(numbers("\n".join(line.split(",")[0] + "," + ",".join(line.split(",")[1:3]) for line in out[1:])), q)
    # SPEC §11: no preferred name, so the first group is read, one warning names the others and --group.
    tie = run("convert", input="a.w,a.x,a.y,a.z,b.w,b.x,b.y,b.z\n1,0,0,0,0,0,0,1\n")
    assert tie.exit_code == 0 and tie.stdout == "a.w,a.x,a.y,a.z,b.w,b.x,b.y,b.z\n1,0,0,0,0,0,0,1\n"
    assert tie.stderr.count("warning") == 1 and "--group" in tie.stderr and "b (quat)" in tie.stderr


def test_px4_vehicle_attitude_reads_q_not_delta_q_reset():
    q = random_quats(10, seed=67)
    reset = random_quats(10, seed=68)
    header = "timestamp,q[0],q[1],q[2],q[3],delta_q_reset[0],delta_q_reset[1],delta_q_reset[2],delta_q_reset[3]," \
             "quat_reset_counter"
    rows = [f"{1000 * i},{','.join(map(r, a))},{','.join(map(r, b))},0" for i, (a, b) in enumerate(zip(q, reset))]
    out = ok("euler", input=header + "\n" + "\n".join(rows) + "\n").stdout.splitlines()
    assert out[0].startswith("timestamp,Z1,Y2,X3,delta_q_reset[0]")
    same_euler(numbers("\n".join(",".join(line.split(",")[1:4]) for line in out[1:])), q)


def test_mavlink_q1_to_q4_are_w_x_y_z_with_one_warning():
    q = random_quats(4, seed=69)
    text = "time_boot_ms,q1,q2,q3,q4\n" + "".join(f"{i},{','.join(map(r, row))}\n" for i, row in enumerate(q))
    result = ok("euler", input=text)
    assert len([w for w in result.stderr.splitlines() if "MAVLink" in w]) == 1 and "--columns" in result.stderr
    same_euler(numbers("\n".join(",".join(line.split(",")[1:]) for line in result.stdout.splitlines()[1:])), q)


# --- spreadsheets: ';' and quotes ----------------------------------------------------

def test_semicolons_and_quoted_fields_read_and_write_back():
    q = random_quats(4, seed=70)
    names = ['Shot 1; take 2', 'say "hi"', "plain", "a;b;c"]
    cells = ['"Shot 1; take 2"', '"say ""hi"""', "plain", '"a;b;c"']
    text = '"shot";"qw";"qx";"qy";"qz"\n' + "".join(f"{c};{';'.join(map(r, row))}\n" for c, row in zip(cells, q))
    out = ok("euler", "--delimiter", ";", input=text).stdout
    lines = out.splitlines()
    assert lines[0] == "shot;Z1;Y2;X3"
    import csv
    parsed = list(csv.reader(lines[1:], delimiter=";"))
    assert [p[0] for p in parsed] == names
    same_euler(np.array([[float(v) for v in p[1:]] for p in parsed]), q)
    again = ok("convert", "--delimiter", ";", input=out).stdout  # reads its own output back
    assert [p[0] for p in csv.reader(again.splitlines()[1:], delimiter=";")] == names
    assert again.splitlines()[1].startswith(cells[0] + ";")  # quoted again where it holds the delimiter


def test_a_quoted_field_holding_the_delimiter_keeps_comma_detection():
    out = ok("convert", "--to", "rotvec", input='name,qw,qx,qy,qz\n"tip, left",1,0,0,0\n').stdout
    assert out == 'name,rx,ry,rz\n"tip, left",0,0,0\n'


# --- JSON in ------------------------------------------------------------------------

@pytest.mark.parametrize("fmt", ["json", "jsonl"])
@pytest.mark.parametrize("to", ["quat", "matrix", "axis-angle", "rotvec", "euler", "all"])
def test_quatcli_reads_its_own_json(fmt, to):
    q = random_quats(5, seed=71)
    text = "t,qw,qx,qy,qz\n" + "".join(f"{i * 0.5},{','.join(map(r, row))}\n" for i, row in enumerate(q))
    written = ok("convert", "--to", to, "--format", fmt, "--precision", "exact", input=text).stdout
    back = ok("convert", "--precision", "exact", "--quiet", "--format", "csv", input=written).stdout
    # The quaternion is read and written in place; every other key passes through (SPEC §11).
    assert back.splitlines()[0].startswith("t,qw,qx,qy,qz")
    got = named(back, "t,qw,qx,qy,qz")
    np.testing.assert_array_equal(got[:, 0], np.arange(5) * 0.5)
    assert_same_rotation(got[:, 1:], q, atol=1e-14)


def test_ros_messages_as_json_lines_are_found_by_name():
    q = random_quats(4, seed=72)
    lines = [json.dumps({"header": {"stamp": {"sec": 10 + i, "nanosec": 5}, "frame_id": "base, link"},
                         "orientation": dict(zip("xyzw", q[i, [1, 2, 3, 0]].tolist())),
                         "angular_velocity": {"x": 0.1, "y": 0.2, "z": 0.3}}) for i in range(4)]
    out = ok("euler", "--format", "csv", input="\n".join(lines) + "\n").stdout.splitlines()
    header = out[0].split(",")
    assert header[:3] == ["header.stamp.sec", "header.stamp.nanosec", "header.frame_id"]
    import csv
    rows = list(csv.reader(out[1:]))
    assert [row[2] for row in rows] == ["base, link"] * 4
    same_euler(np.array([[float(v) for v in row[3:6]] for row in rows]), q)


def test_json_array_spread_over_lines_names_the_line_of_a_bad_object():
    text = '[\n  {"quat": [1, 0, 0, 0]},\n  {"quat": [0, 0, 0, 0]},\n  {"quat": [0, 0, 0, 1]}\n]\n'
    fail = run("convert", "--to", "rotvec", "--format", "csv", input=text)
    assert fail.exit_code == 1 and fail.stdout == "rx,ry,rz\n0,0,0\n" and "line 3: a quaternion must be non-zero" \
        in fail.stderr
    skip = ok("convert", "--to", "rotvec", "--on-error", "skip", "--format", "csv", input=text)
    assert skip.stdout == "rx,ry,rz\n0,0,0\n0,0,180\n" and "skipped 1 bad row of 3" in skip.stderr


def test_json_lines_with_bad_lines_keep_the_accounting():
    text = '{"quat": [1,0,0,0]}\nnot json\n{"quat": [0,0,0,1], "extra": 1}\n[1,2]\n{"quat": [0,1,0,0]}\n'
    skip = ok("convert", "--to", "rotvec", "--on-error", "skip", "--format", "csv", input=text)
    assert skip.stdout == "rx,ry,rz\n0,0,0\n180,0,0\n"
    assert [int(n) for n in re.findall(r"line (\d+):", skip.stderr)] == [2, 3, 4]
    assert "skipped 3 bad rows of 5" in skip.stderr


def test_json_lines_read_as_one_block_keep_each_lines_number():
    """A block of good lines is decoded at once, a block with a blank line,
    a comment or a bad line line by line: rows, their line numbers and the
    accounting are the same either way (scipy as the oracle)."""
    q = random_quats(300, seed=41)
    lines = [json.dumps({"label": f"row {i}", "quat": row.tolist()}) for i, row in enumerate(q)]
    want = Rotation.from_quat(q, scalar_first=True).as_rotvec(degrees=True)
    whole = ok("convert", "--to", "rotvec", "--format", "csv", input="\n".join(lines) + "\n")
    np.testing.assert_allclose(named(whole.stdout, "rx,ry,rz"), want, atol=1e-7)
    bad = list(lines)
    bad[150] = '{"label": "row 150", "quat": [0, 0, 0, 0]}'
    spaced = bad[:100] + ["", "# a comment"] + bad[100:]
    skip = ok("convert", "--to", "rotvec", "--on-error", "skip", "--format", "csv", input="\n".join(spaced) + "\n")
    np.testing.assert_allclose(named(skip.stdout, "rx,ry,rz"), np.delete(want, 150, axis=0), atol=1e-7)
    assert re.findall(r"line (\d+):", skip.stderr) == ["153"] and "skipped 1 bad row of 300" in skip.stderr


# --- poses ---------------------------------------------------------------------------

def kitti(n=20, seed=73, homogeneous=False):
    R = Rotation.random(n, random_state=seed)
    t = np.random.default_rng(seed).normal(size=(n, 3)) * 50
    M = np.concatenate([R.as_matrix(), t[:, :, None]], axis=2)
    if homogeneous:
        M = np.concatenate([M, np.tile([[[0, 0, 0, 1.0]]], (n, 1, 1))], axis=1)
    return "".join(" ".join(f"{v:.12e}" for v in m.ravel()) + "\n" for m in M), R, t


@pytest.mark.parametrize("homogeneous", [False, True])
def test_poses_give_the_translation_then_the_rotation(homogeneous):
    text, R, t = kitti(homogeneous=homogeneous)
    got = numbers(ok("convert", "--to", "quat", input=text).stdout)
    np.testing.assert_allclose(got[:, :3], t, atol=1e-9)
    assert_same_rotation(got[:, 3:], R.as_quat(scalar_first=True), atol=1e-8)


def test_kitti_round_trip_through_quaternions():
    text, R, t = kitti(seed=74)
    as_quat = ok("convert", "--to", "quat", "--header", "--precision", "exact", input=text).stdout
    assert as_quat.splitlines()[0] == "tx ty tz qw qx qy qz"
    back = ok("convert", "--to", "pose", "--precision", "exact", input=as_quat).stdout.splitlines()
    assert back[0] == "r11 r12 r13 tx r21 r22 r23 ty r31 r32 r33 tz"
    np.testing.assert_allclose(numbers("\n".join(back[1:])), numbers(text), atol=1e-12)
    direct = ok("convert", "--to", "pose", input=text).stdout
    np.testing.assert_allclose(numbers(direct), numbers(text), atol=1e-9)


def test_a_4x4_pose_needs_its_last_row_and_pose_output_needs_a_translation():
    bad = run("convert", input="1 0 0 1 0 1 0 2 0 0 1 3 0 0 0 2\n")
    assert bad.exit_code == 1 and "last row 0,0,0,1" in bad.stderr
    assert run("convert", "--to", "pose", input="qw,qx,qy,qz\n1,0,0,0\n").exit_code == 2
    assert run("convert", "identity", "--to", "pose").exit_code == 2


def test_a_change_of_frame_turns_the_positions_too():
    text, R, t = kitti(n=5, seed=75)
    A = Rotation.from_euler("ZYX", [90, 0, 0], degrees=True)
    out = numbers(ok("compose", "--after", "e:ZYX:90,0,0", "--to", "pose", input=text).stdout)
    np.testing.assert_allclose(out[:, [3, 7, 11]], A.apply(t), atol=1e-9)
    np.testing.assert_allclose(out[:, [0, 1, 2, 4, 5, 6, 8, 9, 10]].reshape(-1, 3, 3), (A * R).as_matrix(), atol=1e-9)


# --- rows that carry their own rotation --------------------------------------------

@given(st.integers(0, 10_000))
def test_rotate_turns_each_rows_point_by_its_own_rotation(seed):
    q = random_quats(6, seed=seed)
    p = np.random.default_rng(seed).normal(size=(6, 3)) * 10
    text = "id,qw,qx,qy,qz,x,y,z\n" + "".join(f"n{i},{','.join(map(r, a))},{','.join(map(r, b))}\n"
                                            for i, (a, b) in enumerate(zip(q, p)))
    out = ok("rotate", "--precision", "exact", input=text).stdout.splitlines()
    assert out[0] == "id,qw,qx,qy,qz,x,y,z"
    rows = [line.split(",") for line in out[1:]]
    assert [row[:5] for row in rows] == [line.split(",")[:5] for line in text.splitlines()[1:]]
    got = np.array([[float(v) for v in row[5:]] for row in rows])
    np.testing.assert_allclose(got, Rotation.from_quat(q, scalar_first=True).apply(p), atol=1e-12)
    inverse = numbers("\n".join(",".join(line.split(",")[5:]) for line in
                                ok("rotate", "--inverse", input=text).stdout.splitlines()[1:]))
    np.testing.assert_allclose(inverse, Rotation.from_quat(q, scalar_first=True).inv().apply(p), atol=1e-8)


def test_rotate_per_row_needs_a_point_and_a_rotation():
    assert run("rotate", input="qw,qx,qy,qz\n1,0,0,0\n").exit_code == 1
    assert run("rotate", input="name,x,y,z\na,1,0,0\n").exit_code == 1


def test_inverse_inverts_rotations_and_poses():
    q = random_quats(8, seed=76)
    text = "qw,qx,qy,qz\n" + "".join(",".join(map(r, row)) + "\n" for row in q)
    got = numbers(ok("convert", "--inverse", "--precision", "exact", input=text).stdout.split("\n", 1)[1])
    assert_same_rotation(got, Rotation.from_quat(q, scalar_first=True).inv().as_quat(scalar_first=True), atol=1e-15)
    angles = numbers(ok("euler", "e:ZYX:10,20,30", "--inverse").stdout)
    expected = Rotation.from_euler("ZYX", [10, 20, 30], degrees=True).inv().as_euler("ZYX", degrees=True)
    np.testing.assert_allclose(angles[0], expected, atol=1e-8)
    poses, R, t = kitti(n=6, seed=77)
    inv = numbers(ok("convert", "--inverse", "--to", "pose", input=poses).stdout)
    np.testing.assert_allclose(inv[:, [3, 7, 11]], -R.inv().apply(t), atol=1e-8)
    np.testing.assert_allclose(inv[:, [0, 1, 2, 4, 5, 6, 8, 9, 10]].reshape(-1, 3, 3), R.inv().as_matrix(), atol=1e-9)


def test_an_unclosed_quote_spoils_only_its_own_row():
    text = 'name,qw,qx,qy,qz\n"a",1,0,0,0\n"b,1,0,0,0\n"c",0,0,0,1\n'
    result = run("convert", "--to", "rotvec", "--on-error", "skip", input=text)
    assert result.stdout == 'name,rx,ry,rz\na,0,0,0\nc,0,0,180\n'
    assert "line 3" in result.stderr and "skipped 1 bad row of 3" in result.stderr


def test_a_header_alone_gives_the_pose_header():
    # A header and no rows answers with the output's header, --to pose included.
    assert ok("convert", "--to", "pose", input="tx,ty,tz,qw,qx,qy,qz\n").stdout == \
        "r11,r12,r13,tx,r21,r22,r23,ty,r31,r32,r33,tz\n"
