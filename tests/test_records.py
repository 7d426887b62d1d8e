"""Rows are records (SPEC §11): every column has a role, nothing is deleted,
poses move as poses. Files are shaped like the ones users brought (BVH
channel tables, OptiTrack Motive's multi-body CSV, PX4's ulog CSV, ArduPilot's
ATT, Sensor Logger's Orientation.csv, EuRoC, rostopic -p, TUM, KITTI);
figures are checked against scipy and numpy's 4×4 pose algebra."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tests.cli_helpers import named, ok, process, run
from tests.rotations import assert_same_rotation


def r(v: float) -> str:
    return repr(float(v))


def table(text: str) -> list[list[str]]:
    return list(csv.reader(text.strip().splitlines()))


def column(rows: list[list[str]], name: str) -> list[str]:
    i = rows[0].index(name)
    return [row[i] for row in rows[1:]]


# --- files shaped like the real ones ------------------------------------------------

def bvh_channels(n=8, seed=1):
    """A BVH take as a channel table: each joint's channels in its CHANNELS
    order (Zrotation Xrotation Yrotation: intrinsic ZXY, degrees)."""
    rng = np.random.default_rng(seed)
    joints = ["Hips", "Chest", "LeftArm"]
    names = ["Time", "Hips.Xposition", "Hips.Yposition", "Hips.Zposition"]
    for j in joints:
        names += [f"{j}.Zrotation", f"{j}.Xrotation", f"{j}.Yrotation"]
    rows = []
    angles = {j: rng.uniform(-80, 80, size=(n, 3)) for j in joints}
    pos = rng.normal(size=(n, 3)) * 50
    for i in range(n):
        row = [r(i / 30), *map(r, pos[i])]
        for j in joints:
            row += list(map(r, angles[j][i]))
        rows.append(row)
    return ",".join(names) + "\n" + "".join(",".join(row) + "\n" for row in rows), angles, pos


def motive(n=6, seed=2):
    """OptiTrack Motive's export, its header rows flattened into one
    (``RB1 Rotation X`` …): two rigid bodies, each a quaternion x,y,z,w and a position."""
    rng = np.random.default_rng(seed)
    bodies = {b: Rotation.random(n, random_state=seed + k) for k, b in enumerate(("RB1", "RB2"))}
    pos = {b: rng.normal(size=(n, 3)) for b in bodies}
    names = ["Frame", "Time (Seconds)"]
    for b in bodies:
        names += [f"{b} Rotation {a}" for a in "XYZW"] + [f"{b} Position {a}" for a in "XYZ"]
    rows = []
    for i in range(n):
        row = [str(i), f"{i / 120:.6f}"]
        for b in bodies:
            row += [f"{v:.6f}" for v in bodies[b][i].as_quat()] + [f"{v:.6f}" for v in pos[b][i]]
        rows.append(row)
    return ",".join(names) + "\n" + "".join(",".join(row) + "\n" for row in rows), bodies


def ardupilot_att(n=10, seed=3):
    rng = np.random.default_rng(seed)
    des = rng.uniform(-60, 60, size=(n, 3))
    att = des + rng.normal(size=(n, 3))
    names = "TimeUS,DesRoll,Roll,DesPitch,Pitch,DesYaw,Yaw,ErrRP,ErrYaw,AEKF"
    rows = [",".join([str(1_000_000 + 100_000 * i), f"{des[i, 0]:.2f}", f"{att[i, 0]:.2f}", f"{des[i, 1]:.2f}",
                      f"{att[i, 1]:.2f}", f"{des[i, 2]:.2f}", f"{att[i, 2]:.2f}", "0.01", "0.02", "3"])
            for i in range(n)]
    return names + "\n" + "\n".join(rows) + "\n"


def sensor_logger(n=8, seed=4):
    """Sensor Logger's Orientation.csv: ns epoch time, seconds elapsed, the
    quaternion as qz,qy,qx,qw and CoreMotion's own roll, pitch, yaw (radians)."""
    q = Rotation.random(n, random_state=seed)
    names = "time,seconds_elapsed,qz,qy,qx,qw,roll,pitch,yaw"
    rows = []
    for i in range(n):
        x, y, z, w = q[i].as_quat()
        rows.append(",".join([str(1700000000000000000 + 10_000_000 * i), f"{i * 0.01:.3f}", r(z), r(y), r(x), r(w),
                              "0.1", "0.2", "0.3"]))
    return names + "\n" + "\n".join(rows) + "\n", q


EUROC_NAMES = ("#timestamp,p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z [],"
               "v_RS_R_x [m s^-1],v_RS_R_y [m s^-1],v_RS_R_z [m s^-1]")


def poses(n=7, seed=5):
    q = Rotation.random(n, random_state=seed)
    t = np.random.default_rng(seed).normal(size=(n, 3)) * 3
    return q, t


def matrices(q: Rotation, t: np.ndarray) -> np.ndarray:
    out = np.tile(np.eye(4), (len(t), 1, 1))
    out[:, :3, :3] = q.as_matrix()
    out[:, :3, 3] = t
    return out


def tum(q, t):
    return "# timestamp tx ty tz qx qy qz qw\n" + "".join(
        " ".join(r(v) for v in [1305031102.175304 + 0.03 * i, *t[i], *q[i].as_quat()]) + "\n" for i in range(len(t)))


def euroc(q, t):
    return EUROC_NAMES + "\n" + "".join(",".join([str(1403715273262142976 + 5_000_000 * i), *map(r, t[i]),
                                                  *map(r, q[i].as_quat(scalar_first=True)), "0.1", "0.2", "0.3"]) + "\n"
                                        for i in range(len(t)))


def camera_path(q, t):
    """A camera path with its position named x, y, z after the quaternion."""
    return "frame,qw,qx,qy,qz,x,y,z,fov\n" + "".join(
        ",".join([str(i), *map(r, q[i].as_quat(scalar_first=True)), *map(r, t[i]), "45"]) + "\n"
        for i in range(len(t)))


# --- 1. nothing is deleted ------------------------------------------------------------

def test_a_second_rotation_beside_the_one_converted_is_kept():
    q = Rotation.random(5, random_state=10)
    ypr = np.random.default_rng(10).uniform(-70, 70, size=(5, 3))
    text = "t,qw,qx,qy,qz,yaw,pitch,roll\n" + "".join(
        ",".join([str(i), *map(r, q[i].as_quat(scalar_first=True)), *map(r, ypr[i])]) + "\n" for i in range(5))
    out = ok("convert", "--columns", "yaw,pitch,roll", "--to", "quat", "--precision", "exact", input=text).stdout
    rows = table(out)
    # The file's own quaternion byte for byte; the new one beside it under pandas' mark of a repeated name.
    assert rows[0] == ["t", "qw", "qx", "qy", "qz", "qw.1", "qx.1", "qy.1", "qz.1"]
    assert [row[:5] for row in rows[1:]] == [line.split(",")[:5] for line in text.splitlines()[1:]]
    assert_same_rotation(named(out, "qw.1,qx.1,qy.1,qz.1"),
                         Rotation.from_euler("ZYX", ypr, degrees=True).as_quat(scalar_first=True), atol=1e-12)


def test_motive_two_bodies_converting_one_keeps_the_other():
    text, bodies = motive()
    out = ok("convert", "--group", "RB2", "--to", "euler", input=text).stdout
    rows, before = table(out), table(text)
    names = rows[0]
    assert names[:9] == before[0][:9]                       # RB1 and its position untouched, in place
    assert [row[:9] for row in rows[1:]] == [row[:9] for row in before[1:]]
    assert names[9:12] == ["RB2 Rotation Z1", "RB2 Rotation Y2", "RB2 Rotation X3"]
    assert column(rows, "RB2 Position X") == column(before, "RB2 Position X")
    angles = named(out, names[9:12])
    np.testing.assert_allclose(Rotation.from_euler("ZYX", angles, degrees=True).as_matrix(),
                               bodies["RB2"].as_matrix(), atol=2e-5)       # 6 printed decimals


def test_ardupilot_desired_angles_convert_and_the_attitude_stays():
    text = ardupilot_att()
    out = ok("convert", "--columns", "DesRoll,DesPitch,DesYaw", "--to", "quat", input=text).stdout
    rows, before = table(out), table(text)
    for name in ("TimeUS", "Roll", "Pitch", "Yaw", "ErrRP", "ErrYaw", "AEKF"):
        assert column(rows, name) == column(before, name)
    # DesRoll, DesPitch, DesYaw are matched to X, Y, Z by their names, whatever order --columns gives.
    des = np.array([[float(column(before, n)[i]) for n in ("DesYaw", "DesPitch", "DesRoll")] for i in range(10)])
    assert_same_rotation(named(out, "qw,qx,qy,qz"), Rotation.from_euler("ZYX", des, degrees=True)
                         .as_quat(scalar_first=True), atol=1e-8)


def test_sensor_logger_keeps_coremotions_angles_and_its_time_names():
    text, q = sensor_logger()
    result = ok("convert", "--to", "euler", input=text)
    rows, before = table(result.stdout), table(text)
    assert rows[0][:2] == ["time", "seconds_elapsed"] and rows[0][-3:] == ["roll", "pitch", "yaw"]
    for name in ("time", "seconds_elapsed", "roll", "pitch", "yaw"):
        assert column(rows, name) == column(before, name)
    assert "roll,pitch,yaw" in result.stderr and "--group" in result.stderr   # the other group is named
    angles = named(result.stdout, "Z1,Y2,X3")
    np.testing.assert_allclose(Rotation.from_euler("ZYX", angles, degrees=True).as_matrix(), q.as_matrix(), atol=1e-8)


def test_bvh_joints_converted_one_at_a_time_keep_each_other():
    text, angles, pos = bvh_channels()
    first = ok("convert", "--group", "Hips", "--to", "quat", "--precision", "exact", input=text).stdout
    second = ok("convert", "--group", "Chest", "--to", "quat", "--precision", "exact", input=first).stdout
    names = table(second)[0]
    assert names[:4] == ["Time", "Hips.Xposition", "Hips.Yposition", "Hips.Zposition"]
    assert names[4:8] == ["Hips.qw", "Hips.qx", "Hips.qy", "Hips.qz"]
    assert names[8:12] == ["Chest.qw", "Chest.qx", "Chest.qy", "Chest.qz"]
    assert names[12:] == ["LeftArm.Zrotation", "LeftArm.Xrotation", "LeftArm.Yrotation"]
    for joint in ("Hips", "Chest"):
        # BVH: the channels' order is the intrinsic sequence, here Z, X, Y.
        want = Rotation.from_euler("ZXY", angles[joint], degrees=True).as_quat(scalar_first=True)
        assert_same_rotation(named(second, [f"{joint}.q{c}" for c in "wxyz"]), want, atol=1e-12)
    np.testing.assert_array_equal(named(second, "Hips.Xposition,Hips.Yposition,Hips.Zposition"), pos)


def test_group_all_converts_every_joint_under_its_own_prefix():
    text, angles, _ = bvh_channels()
    out = ok("convert", "--group", "all", "--to", "rotvec", "--precision", "exact", input=text).stdout
    for joint in ("Hips", "Chest", "LeftArm"):
        got = named(out, [f"{joint}.r{c}" for c in "xyz"])
        np.testing.assert_allclose(got, Rotation.from_euler("ZXY", angles[joint], degrees=True)
                                   .as_rotvec(degrees=True), atol=1e-9)


# --- 2. several groups, and ambiguity, are messages -------------------------------------

def test_prefixed_groups_read_by_columns_in_slerp_and_by_axes_in_euroc():
    text = "t,a.qw,a.qx,a.qy,a.qz,b.qw,b.qx,b.qy,b.qz\n0,1,0,0,0,1,0,0,0\n1,0,0,0,1,0,0,0,1\n"
    out = ok("slerp", "--columns", "a.qw,a.qx,a.qy,a.qz", "--at", "0.5", input=text).stdout
    assert "internal error" not in out
    q, t = poses(3)
    euroc_out = ok("convert", "--in-axes", "FLU", "--out-axes", "FRD", input=euroc(q, t)).stdout
    # The position turns with the axes (FLU → FRD: y and z change sign); the velocity is a number, unchanged.
    np.testing.assert_allclose(named(euroc_out, "p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m]"), t * [1, -1, -1],
                               atol=1e-12)
    assert column(table(euroc_out), "v_RS_R_x [m s^-1]") == ["0.1"] * 3


def test_a_group_that_is_not_there_is_bad_usage_naming_the_groups():
    result = run("convert", "--group", "c", input="a.qw,a.qx,a.qy,a.qz,b.qw,b.qx,b.qy,b.qz\n1,0,0,0,1,0,0,0\n")
    assert result.exit_code == 2 and "a (quat)" in result.stderr and "b (quat)" in result.stderr
    assert "Traceback" not in result.stderr and "internal error" not in result.stderr


def test_explain_states_each_columns_role_and_stops():
    text, _ = sensor_logger()
    result = ok("convert", "--explain", input=text)
    assert result.stdout == ""
    lines = result.stderr.splitlines()
    assert any("time" in line and "ns" in line and "time," in line for line in lines)
    assert any("seconds_elapsed" in line and "time copy" in line for line in lines)
    assert sum("rotation, group" in line for line in lines) == 7
    assert any(line.strip().startswith("acts on: qw, qx, qy, qz") or "acts on:" in line for line in lines)


# --- 6. Euler columns by their axis letters -------------------------------------------

def test_bvh_channels_are_read_by_their_letters_in_their_order():
    text, angles, _ = bvh_channels(n=4)
    out = ok("convert", "--group", "LeftArm", "--to", "quat", "--precision", "exact", input=text).stdout
    want = Rotation.from_euler("ZXY", angles["LeftArm"], degrees=True).as_quat(scalar_first=True)
    assert_same_rotation(named(out, "LeftArm.qw,LeftArm.qx,LeftArm.qy,LeftArm.qz"), want, atol=1e-12)
    # --in-seq that agrees with the channels' order is no contradiction.
    same = ok("convert", "--group", "LeftArm", "--in-seq", "ZXY", "--precision", "exact", input=text).stdout
    assert same == out


@pytest.mark.parametrize("seq", ["ZYX", "YXZ", "zxy", "XYZ"])
def test_in_seq_that_contradicts_bvh_channel_order_is_bad_usage_naming_both(seq):
    # BVH defines a joint's rotation order as its CHANNELS order (SPEC §11, issue 30 item 8).
    for header in ("Hips.Zrotation,Hips.Xrotation,Hips.Yrotation", "Zrotation,Xrotation,Yrotation"):
        result = run("convert", "--in-seq", seq, input=header + "\n10,20,30\n")
        assert result.exit_code == 2, result.output
        assert "ZXY" in result.stderr and f"--in-seq says {seq}" in result.stderr
        assert header.split(",")[0] in result.stderr and "Traceback" not in result.output


def test_in_seq_reorders_columns_named_by_axis_letter():
    # x,y,z names say which angle is which, not the order (Unity's eulerAngles under --in-seq ZXY).
    angles = np.array([[10.0, 20, 30], [-40, 5, 170]])
    text = "eulerAngles.x,eulerAngles.y,eulerAngles.z\n" + "".join(",".join(map(r, a)) + "\n" for a in angles)
    out = ok("convert", "--in-seq", "ZXY", "--precision", "exact", input=text).stdout
    want = Rotation.from_euler("ZXY", angles[:, [2, 0, 1]], degrees=True).as_quat(scalar_first=True)
    assert_same_rotation(named(out, "eulerAngles.qw,eulerAngles.qx,eulerAngles.qy,eulerAngles.qz"), want, atol=1e-12)


def test_numbered_names_that_contradict_in_seq_are_bad_usage():
    result = run("convert", "--in-seq", "ZYX", input="Z1,X2,Y3\n10,20,30\n")
    assert result.exit_code == 2 and "ZXY" in result.stderr and "--in-seq" in result.stderr


# --- 3. poses move as poses -------------------------------------------------------------

A = np.array([[0.0, -1, 0, 1], [1, 0, 0, 2], [0, 0, 1, 3], [0, 0, 0, 1]])
B = np.array([[1.0, 0, 0, 0.5], [0, 0, -1, 0], [0, 1, 0, -0.25], [0, 0, 0, 1]])


def literal(m):
    return "m:" + ",".join(r(v) for v in m.reshape(-1))


POSE_OPERATIONS = {
    "inverse": (("convert", "--inverse"), lambda P: np.linalg.inv(P)),
    "after-before": (("compose", "--after", literal(A), "--before", literal(B)), lambda P: A @ P @ B),
    "delta-body": (("compose", "--delta", "--body"),
                   lambda P: np.array([P[0]] + [np.linalg.inv(P[k - 1]) @ P[k] for k in range(1, len(P))])),
    "delta-world": (("compose", "--delta"),
                    lambda P: np.array([P[0]] + [P[k] @ np.linalg.inv(P[k - 1]) for k in range(1, len(P))])),
    "cumulative-body": (("compose", "--cumulative", "--body"),
                        lambda P: np.array([np.linalg.multi_dot([np.eye(4), *P[:k + 1]]) for k in range(len(P))])),
}


def read_tum(text):
    rows = np.array([[float(v) for v in line.split()] for line in text.splitlines() if not line.startswith("#")])
    return matrices(Rotation.from_quat(rows[:, 4:8]), rows[:, 1:4])


def read_euroc(text):
    p = named(text, "p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m]")
    q = [n for n in table(text)[0] if n.startswith("q_RS_")]
    return matrices(Rotation.from_quat(named(text, q), scalar_first=True), p)


def read_camera(text):
    return matrices(Rotation.from_quat(named(text, "qw,qx,qy,qz"), scalar_first=True), named(text, "x,y,z"))


@pytest.mark.parametrize("operation", POSE_OPERATIONS)
@pytest.mark.parametrize("shape", ["tum", "euroc", "camera"])
def test_poses_move_as_poses(shape, operation):
    q, t = poses()
    P = matrices(q, t)
    write, read = {"tum": (tum, read_tum), "euroc": (euroc, read_euroc), "camera": (camera_path, read_camera)}[shape]
    args, expected = POSE_OPERATIONS[operation]
    scalar = ("--scalar-last",) if shape == "tum" else ()
    out = ok(*args, *scalar, "--precision", "exact", input=write(q, t)).stdout
    np.testing.assert_allclose(read(out), expected(P), atol=1e-12)
    # Every other column stays as it was, in its place.
    if shape == "camera":
        assert column(table(out), "fov") == ["45"] * len(t) and table(out)[0][0] == "frame"


def test_cumulative_undoes_delta_on_poses_across_blocks():
    q, t = poses(n=50, seed=9)
    text = tum(q, t)
    code = ("import sys, quatcli.io.reader as s; s.RowReader.BLOCK_BYTES = 1024; "
            "from quatcli.cli import main; main(sys.argv[1:])")
    import subprocess
    import sys

    def piped(data, *args):
        done = subprocess.run([sys.executable, "-c", code, *args, "--scalar-last", "--precision", "exact"],
                              input=data, capture_output=True, text=True, timeout=60)
        assert done.returncode == 0, done.stderr
        return done.stdout

    for body in ((), ("--body",)):
        back = piped(piped(text, "compose", "--delta", *body), "compose", "--cumulative", *body)
        np.testing.assert_allclose(read_tum(back), matrices(q, t), atol=1e-11)


def test_kitti_relative_poses_are_evos_relative_poses():
    q, t = poses(n=6, seed=12)
    P = matrices(q, t)
    text = "".join(" ".join(r(v) for v in m[:3].reshape(-1)) + "\n" for m in P)
    out = ok("compose", "--delta", "--body", "--to", "pose", "--precision", "exact", input=text).stdout
    got = np.array([[float(v) for v in line.split()] for line in out.splitlines()])   # KITTI's spaces kept
    want = np.array([P[0]] + [np.linalg.inv(P[k - 1]) @ P[k] for k in range(1, len(P))])[:, :3].reshape(-1, 12)
    np.testing.assert_allclose(got, want, atol=1e-12)


def test_to_pose_works_from_named_positions():
    q, t = poses(n=4)
    out = ok("convert", "--to", "pose", "--precision", "exact", input=camera_path(q, t)).stdout
    rows = table(out)
    assert rows[0][0] == "frame" and rows[0][-1] == "fov"
    got = named(out, ["r11", "r12", "r13", "tx", "r21", "r22", "r23", "ty", "r31", "r32", "r33", "tz"])
    np.testing.assert_allclose(got, matrices(q, t)[:, :3].reshape(-1, 12), atol=1e-12)


def test_a_pipe_of_pose_operations_through_real_processes():
    q, t = poses(n=5, seed=14)
    inverse = process("convert", "--inverse", "--scalar-last", "--precision", "exact", input=tum(q, t))
    back = process("convert", "--inverse", "--scalar-last", "--precision", "exact", input=inverse.stdout)
    assert back.returncode == 0, back.stderr
    np.testing.assert_allclose(read_tum(back.stdout.decode()), matrices(q, t), atol=1e-12)


# --- 4. time has a unit ------------------------------------------------------------------

def px4_attitude(n=6, seed=20):
    """PX4's ulog2csv vehicle_attitude: µs since boot, q[0..3] w first."""
    q = Rotation.random(n, random_state=seed)
    names = "timestamp,q[0],q[1],q[2],q[3],delta_q_reset[0],delta_q_reset[1],delta_q_reset[2],delta_q_reset[3]," \
            "quat_reset_counter"
    stamps = [8_574_396 + 20_000 * i for i in range(n)]          # 50 Hz, µs
    rows = [",".join([str(s), *map(r, q[i].as_quat(scalar_first=True)), "1", "0", "0", "0", "0"])
            for i, s in enumerate(stamps)]
    return names + "\n" + "\n".join(rows) + "\n", stamps, q


def test_px4_microseconds_are_read_as_microseconds():
    text, stamps, q = px4_attitude()
    result = run("slerp", "--fps", "100", "--rates", "body", input=text)
    assert result.exit_code == 0, result.stderr
    assert "in µs" in result.stderr and "PX4" in result.stderr
    times = [int(v) for v in column(table(result.stdout), "timestamp")]
    assert times == [stamps[0] + 10_000 * k for k in range(11)]   # 100 samples a second, not 100 a µs
    # Rates per second: against scipy's RotationSpline's slerp-equivalent, finite differences per second.
    rates = named(result.stdout, "wx[deg/s],wy[deg/s],wz[deg/s]")
    seconds = (np.array(stamps) - stamps[0]) / 1e6
    step = (q[:-1].inv() * q[1:]).as_rotvec(degrees=True) / np.diff(seconds)[:, None]
    np.testing.assert_allclose(rates[:-1:2], step, atol=1e-6)
    # The other quaternion group is interpolated as a rotation; the counter is held, as written.
    assert column(table(result.stdout), "quat_reset_counter") == ["0"] * 11


@pytest.mark.parametrize("name, unit, tick", [("TimeUS", "us", 1e-6), ("timestamp_us", "us", 1e-6),
                                              ("t_ns", "ns", 1e-9), ("time [ms]", "ms", 1e-3),
                                              ("time (ms)", "ms", 1e-3)])
def test_the_time_unit_comes_from_the_name(name, unit, tick):
    text = f"{name},qw,qx,qy,qz\n1000,1,0,0,0\n{1000 + round(1 / tick)},0.7071067811865476,0,0,0.7071067811865476\n"
    result = run("slerp", "--fps", "4", input=text)
    assert result.exit_code == 0, result.stderr
    assert f"in {'µs' if unit == 'us' else unit} (from its name)" in result.stderr
    assert len(result.stdout.splitlines()) == 1 + 5           # one second of keys at 4 a second, both ends
    assert "quatcli: note:" in result.stderr and run("slerp", "--fps", "4", "--strict", input=text).exit_code == 0


def test_step_takes_a_unit_and_a_step_below_one_tick_is_bad_usage():
    text = "TimeUS,qw,qx,qy,qz\n0,1,0,0,0\n1000000,0,0,0,1\n"
    out = ok("slerp", "--step", "250ms", "--quiet", input=text).stdout
    assert column(table(out), "TimeUS") == ["0", "250000", "500000", "750000", "1000000"]
    assert column(table(ok("slerp", "--step", "500000", "--quiet", input=text).stdout), "TimeUS") == \
        ["0", "500000", "1000000"]
    small = run("slerp", "--step", "100ns", input=text)
    assert small.exit_code == 2 and "below one tick" in small.stderr


def test_time_unit_overrides_and_explain_says_where_the_unit_came_from():
    text = "stamp,qw,qx,qy,qz\n100,1,0,0,0\n200,0,0,0,1\n"
    assert column(table(ok("slerp", "--fps", "20", "--time-unit", "ms", input=text).stdout), "stamp") == \
        ["100", "150", "200"]
    explained = ok("slerp", "--fps", "20", "--explain", input=text).stderr
    assert "'stamp' in s (assumed" in explained


# --- 5. resampling treats each role by its kind -----------------------------------------

def test_a_heading_is_blended_the_short_way_round_in_the_inputs_range():
    text = "t,qw,qx,qy,qz,heading\n0,1,0,0,0,359.99\n1,1,0,0,0,0.01\n2,1,0,0,0,20\n"
    out = ok("slerp", "--at", "0.5,0.75,1.5", input=text).stdout
    np.testing.assert_allclose(named(out, "heading")[:, 0], [0, 0.005, 10.005], atol=1e-9)
    signed = "t,qw,qx,qy,qz,yaw\n0,1,0,0,0,179\n1,1,0,0,0,-179\n"
    got = named(ok("slerp", "--at", "0.25,0.5,0.75", input=signed).stdout, "yaw")[:, 0]
    np.testing.assert_allclose(got, [179.5, 180, -179.5], atol=1e-9)    # through ±180, in (−180, 180]


def test_a_second_quaternion_group_is_interpolated_as_a_rotation():
    a = Rotation.random(4, random_state=30)
    b = Rotation.random(4, random_state=31)
    t = np.array([0.0, 1.0, 2.5, 3.0])
    text = "t,a.qw,a.qx,a.qy,a.qz,b.x,b.y,b.z,b.w\n" + "".join(
        ",".join([r(t[i]), *map(r, a[i].as_quat(scalar_first=True)), *map(r, b[i].as_quat())]) + "\n"
        for i in range(4))
    at = np.array([0.3, 1.7, 2.9])
    for method in ("slerp", "spline"):
        out = ok("slerp", "--at", ",".join(map(r, at)), "--method", method, "--precision", "exact", "--quiet",
                 input=text).stdout
        assert table(out)[0] == ["t", "a.qw", "a.qx", "a.qy", "a.qz", "b.x", "b.y", "b.z", "b.w"]
        got = named(out, "b.x,b.y,b.z,b.w")
        np.testing.assert_allclose(np.linalg.norm(got, axis=1), 1, atol=1e-12)        # a rotation, not a blend
        from scipy.spatial.transform import RotationSpline, Slerp
        ref = Slerp(t, b) if method == "slerp" else RotationSpline(t, b)
        assert_same_rotation(got[:, [3, 0, 1, 2]], ref(at).as_quat(scalar_first=True), atol=1e-9)


def test_time_copies_move_with_the_grid_and_counters_hold():
    text = ("%time,field.header.seq,field.header.stamp,field.orientation.x,field.orientation.y,"
            "field.orientation.z,field.orientation.w,seconds_elapsed\n"
            "1700000000000001234,7,1700000000000000000,0,0,0,1,0.500\n"
            "1700000000100001234,8,1700000000100000000,0,0,0.7071067811865476,0.7071067811865476,0.600\n")
    out = ok("slerp", "--fps", "20", "--quiet", input=text).stdout
    rows = table(out)
    assert column(rows, "field.header.stamp") == ["1700000000000000000", "1700000000050000000", "1700000000100000000"]
    assert column(rows, "%time") == ["1700000000000001234", "1700000000050001234", "1700000000100001234"]
    assert column(rows, "field.header.seq") == ["7", "7", "8"]
    assert column(rows, "seconds_elapsed") == ["0.5", "0.55", "0.6"]


def test_a_dense_grid_read_slowly_stays_in_flat_memory():
    """SPEC §11: a slow consumer keeps quatcli's memory at what a fast one does."""
    import subprocess
    import sys
    import time

    code = ("import resource, sys\n"
            "from quatcli.cli import main\n"
            "try:\n    main(sys.argv[1:])\n"
            "finally:\n    sys.stderr.write('peak %d\\n' % resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)\n")
    keys = "t,qw,qx,qy,qz\n0,1,0,0,0\n1,0,0,0,1\n"

    def peak(slow: bool) -> int:
        proc = subprocess.Popen([sys.executable, "-c", code, "slerp", "--fps", "400000"], stdin=subprocess.PIPE,
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        proc.stdin.write(keys.encode())
        proc.stdin.close()
        while proc.stdout.read(1 << 16 if not slow else 1 << 12):
            if slow:
                time.sleep(0.0005)
        err = proc.stderr.read().decode()
        proc.wait()
        return int(err.rsplit("peak ", 1)[1].split()[0])

    fast, slow = peak(False), peak(True)
    assert slow <= 1.5 * fast, (slow, fast)


# --- Motive's own export: a header over five rows -------------------------------------

def motive_export(q1, q2, labelled=True):
    """Motive's CSV as it writes it: metadata, a blank line, the type, name,
    ID and role rows (labelled ``Type``, ``Name``, ``ID`` since 1.23), then the
    axis row and one row a frame; a frame the cameras lost has empty fields."""
    lead = ("Type,", "Name,", "ID,") if labelled else (",", ",", ",")
    lines = ["Format Version,1.23,Take Name,t,Capture Frame Rate,120.000000,Export Frame Rate,120.000000,"
             "Rotation Type,Quaternion,Length Units,Meters,Coordinate Space,Global", "",
             lead[0] + "," + ",".join(["Rigid Body"] * 16),
             lead[1] + "," + ",".join(["RB1"] * 8 + ["RB2"] * 8),
             lead[2] + "," + ",".join(["1"] * 8 + ["2"] * 8),
             ",," + ",".join((["Rotation"] * 4 + ["Position"] * 3 + ["Mean Marker Error"]) * 2),
             "Frame,Time (Seconds)," + ",".join(["X", "Y", "Z", "W", "X", "Y", "Z", ""] * 2)]
    for i in range(len(q1)):
        lines.append(",".join([str(i), f"{i / 120:.6f}", *(f"{v:.7f}" for v in q1[i].as_quat()), "0.1", "0.2", "0.3",
                               "0.0001", *(f"{v:.7f}" for v in q2[i].as_quat()), "1", "2", "3", "0.0002"]))
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("labelled", [True, False])
def test_motives_own_export_keeps_every_body_and_its_line_numbers(labelled):
    q1, q2 = Rotation.random(4, random_state=40), Rotation.random(4, random_state=41)
    text = motive_export(q1, q2, labelled)
    out = ok("convert", "--group", "RB2", "--to", "euler", input=text).stdout
    rows = table(out)
    assert rows[0][:10] == ["Frame", "Time (Seconds)", "RB1 Rotation X", "RB1 Rotation Y", "RB1 Rotation Z",
                            "RB1 Rotation W", "RB1 Position X", "RB1 Position Y", "RB1 Position Z",
                            "RB1 Mean Marker Error"]
    assert [row[:10] for row in rows[1:]] == [line.split(",")[:10] for line in text.splitlines()[7:]]
    angles = named(out, "RB2 Rotation Z1,RB2 Rotation Y2,RB2 Rotation X3")
    np.testing.assert_allclose(Rotation.from_euler("ZYX", angles, degrees=True).as_matrix(), q2.as_matrix(),
                               atol=1e-6)
    lost = text.splitlines()
    lost[9] = "2,0.016667" + "," * 16                      # a frame the cameras lost, line 10 of the file
    result = run("convert", input="\n".join(lost) + "\n")
    assert result.exit_code == 1 and "line 10:" in result.stderr


def test_json_nests_each_groups_keys_and_reads_back():
    import json

    text, angles, _ = bvh_channels(n=3)
    out = ok("convert", "--group", "all", "--to", "quat,rotvec", "--format", "json", "--precision", "exact",
             input=text).stdout
    objects = json.loads(out)
    assert set(objects[0]) >= {"Time", "Hips", "Chest", "LeftArm", "Hips.Xposition"}
    assert set(objects[0]["Chest"]) == {"quat", "rotvec"}                  # no key twice in one object
    back = ok("convert", "--group", "Chest", "--to", "euler", "--seq", "ZXY", "--precision", "exact", "--format", "csv",
              input=out).stdout
    np.testing.assert_allclose(named(back, "Chest.Z1,Chest.X2,Chest.Y3"), angles["Chest"], atol=1e-9)


def test_axis_named_columns_with_from_euler_are_read_by_their_letters():
    # bvh-converter writes a joint's rotations as Hips.z, Hips.x, Hips.y (its channel order, ZXY).
    zxy = np.array([[30.0, 20.0, 10.0], [-40.0, 5.0, 60.0]])
    text = "Time,Hips.z,Hips.x,Hips.y\n" + "".join(f"{i},{a},{b},{c}\n" for i, (a, b, c) in enumerate(zxy))
    out = ok("convert", "--from", "euler", "--to", "quat", "--precision", "exact", input=text).stdout
    assert_same_rotation(named(out, "Hips.qw,Hips.qx,Hips.qy,Hips.qz"),
                         Rotation.from_euler("ZXY", zxy, degrees=True).as_quat(scalar_first=True), atol=1e-12)


def test_a_passed_through_column_keeps_its_bytes():
    # Not UTF-8 (Latin-1 é): passed through byte for byte, never as U+FFFD.
    data = b"name,qw,qx,qy,qz\ncaf\xe9,1,0,0,0\nbar,0,0,0,1\n"
    done = process("convert", "--to", "rotvec", input=data)
    assert done.returncode == 0 and done.stdout == b"name,rx,ry,rz\ncaf\xe9,0,0,0\nbar,0,0,180\n"


@pytest.mark.parametrize("args", [["convert", "--to", "rotvec"], ["convert", "--to", "rotvec", "--format", "tsv"],
                                  ["slerp", "--step", "0.5"]])
def test_bytes_that_are_not_utf8_survive_the_row_by_row_path(args):
    # A quoted field and a comment send the rows through the row-by-row parse
    # (not the byte path above); a slerp sample holds the key's text.
    data = b't,name,qw,qx,qy,qz\n0,"caf\xe9, bar",1,0,0,0\n# \xff comment\n1,na\xefve,0,0,0,1\n'
    done = process(*args, input=data)
    assert done.returncode == 0, done.stderr
    assert b"caf\xe9, bar" in done.stdout and b"na\xefve" in done.stdout
    assert "\ufffd".encode() not in done.stdout


def test_json_escapes_bytes_that_are_not_utf8_and_reads_them_back():
    data = b"name,qw,qx,qy,qz\ncaf\xe9,1,0,0,0\n"
    as_json = process("convert", "--format", "json", input=data)
    assert as_json.returncode == 0
    assert json.loads(as_json.stdout)[0]["name"].encode("utf-8", "surrogateescape") == b"caf\xe9"
    as_json.stdout.decode("ascii")  # valid JSON text: the byte is an escape, not itself
    back = process("convert", "--format", "csv", input=as_json.stdout)
    assert back.returncode == 0 and back.stdout == data


@pytest.mark.parametrize("name", ["seq", "heading", "fov", "time"])
def test_a_column_of_known_meaning_is_never_read_as_a_rotation_component(name):
    # Found by test_fuzz: `seq,a.x,a.y,a.z` was read by position as w,x,y,z and seq lost.
    # Such a column keeps its meaning: three unknown columns are then not enough to guess.
    result = run("convert", "--to", "euler", input=f"{name},a.x,a.y,a.z\n3,0,0,1\n")
    assert result.exit_code == 2 and "rows of 3 numbers" in result.output
    four = run("convert", "--to", "euler", input=f"{name},a,b,c,d\n3,0.7071068,0,0,0.7071068\n")
    assert four.exit_code == 0, four.output
    assert four.output.splitlines()[0] == f"{name},Z1,Y2,X3" and four.output.splitlines()[1] == "3,90,0,0"
