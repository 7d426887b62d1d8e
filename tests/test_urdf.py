"""URDF joint origins as poses (SPEC §18): one row a joint, its origin's
xyz and rpy, the rpy read as ROS reads them: fixed axes, R =
Rz(yaw)·Ry(pitch)·Rx(roll), checked against tf2's ``Quaternion::setRPY``
formula (LinearMath/Quaternion.h, written out here), numpy's matrix product
and scipy's extrinsic "xyz"; a real file (ros/urdf_tutorial's
06-flexible.urdf, BSD, tests/data) and a Franka Panda chain (its published
DH table, Franka Control Interface docs) composed to its flange."""

import csv
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tests.cli_helpers import run
from tests.oracles.formulas import rx, ry, rz

DATA = Path(__file__).parent / "data"


def rows(text):
    return list(csv.DictReader(text.splitlines()))


def set_rpy(roll, pitch, yaw):
    """tf2 Quaternion::setRPY, as x, y, z, w."""
    hr, hp, hy = roll / 2, pitch / 2, yaw / 2
    cr, sr, cp, sp, cy, sy = np.cos(hr), np.sin(hr), np.cos(hp), np.sin(hp), np.cos(hy), np.sin(hy)
    return np.array([sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
                     cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy])


def urdf(joints):
    body = "".join(f'  <joint name="{n}" type="revolute"><parent link="{p}"/><child link="{c}"/>'
                   f'<origin xyz="{" ".join(map(repr, xyz))}" rpy="{" ".join(map(repr, rpy))}"/></joint>\n'
                   for n, p, c, xyz, rpy in joints)
    return f'<?xml version="1.0"?>\n<robot name="test">\n{body}</robot>\n'


def quat(row):
    return np.array([float(row[k]) for k in ("qx", "qy", "qz", "qw")])


def test_rpy_are_fixed_axes_roll_pitch_yaw(tmp_path):
    rng = np.random.default_rng(60)
    rpys = rng.uniform(-np.pi, np.pi, (8, 3))
    rpys[0] = [0.0, np.pi / 2, 0.3]  # gimbal lock: still one rotation
    joints = [(f"j{i}", f"l{i}", f"l{i + 1}", rng.normal(size=3).tolist(), r.tolist()) for i, r in enumerate(rpys)]
    path = tmp_path / "robot.urdf"
    path.write_text(urdf(joints))
    out = run("convert", "--in-format", "urdf", "--precision", "exact", str(path))
    assert out.exit_code == 0, out.stderr
    got = rows(out.stdout)
    assert list(got[0]) == ["joint", "type", "parent", "child", "tx", "ty", "tz", "qw", "qx", "qy", "qz"]
    for row, (name, parent, child, xyz, (r, p, y)) in zip(got, joints):
        assert (row["joint"], row["type"], row["parent"], row["child"]) == (name, "revolute", parent, child)
        assert [float(row[k]) for k in ("tx", "ty", "tz")] == xyz
        q = quat(row)
        assert abs(np.dot(q, set_rpy(r, p, y))) == pytest.approx(1, abs=1e-14)
        np.testing.assert_allclose(Rotation.from_quat(q).as_matrix(), rz(y) @ ry(p) @ rx(r), atol=1e-14)
        np.testing.assert_allclose(Rotation.from_quat(q).as_matrix(),
                                   Rotation.from_euler("xyz", [r, p, y]).as_matrix(), atol=1e-14)
    # Not the intrinsic reading (Rx·Ry·Rz) somebody might guess.
    r, p, y = rpys[3]
    assert not np.allclose(Rotation.from_quat(quat(got[3])).as_matrix(), rx(r) @ ry(p) @ rz(y), atol=1e-3)


def test_urdf_tutorial_flexible_robot():
    out = run("convert", "--to", "quat", "--precision", "exact", str(DATA / "urdf_tutorial_06-flexible.urdf"))
    assert out.exit_code == 0, out.stderr
    got = rows(out.stdout)
    assert [r["joint"] for r in got] == [
        "base_to_right_leg", "right_base_joint", "right_front_wheel_joint", "right_back_wheel_joint",
        "base_to_left_leg", "left_base_joint", "left_front_wheel_joint", "left_back_wheel_joint",
        "gripper_extension", "left_gripper_joint", "left_tip_joint", "right_gripper_joint", "right_tip_joint",
        "head_swivel", "tobox"]
    by = {r["joint"]: r for r in got}
    assert (by["gripper_extension"]["type"], by["gripper_extension"]["parent"], by["gripper_extension"]["child"]) \
        == ("prismatic", "base_link", "gripper_pole")
    assert [float(by["right_front_wheel_joint"][k]) for k in ("tx", "ty", "tz")] == [0.133333333333, 0, -0.085]
    assert [float(by["tobox"][k]) for k in ("tx", "ty", "tz")] == [0.1814, 0, 0.1414]
    # No <origin>: the identity at the parent's origin (the links' visual origins are not joints').
    assert [float(by["left_tip_joint"][k]) for k in ("tx", "ty", "tz", "qw", "qx", "qy", "qz")] == [0, 0, 0, 1, 0, 0, 0]


# Franka Panda's DH table (Craig's convention: T = Rx(α)·Tx(a)·Rz(θ)·Tz(d)), from the Franka
# Control Interface documentation; franka_description's URDF writes each row as an origin xyz = (a, −d·sin α,
# d·cos α), rpy = (α, 0, 0). Joints 1–7, then the flange.
PANDA_DH = [(0, 0.333, 0), (0, 0, -np.pi / 2), (0, 0.316, np.pi / 2), (0.0825, 0, np.pi / 2),
            (-0.0825, 0.384, -np.pi / 2), (0, 0, np.pi / 2), (0.088, 0, np.pi / 2), (0, 0.107, 0)]


def test_a_panda_chain_composes_to_its_flange(tmp_path):
    joints = [(f"panda_joint{i + 1}", f"panda_link{i}", f"panda_link{i + 1}",
               [float(a), float(-d * np.sin(alpha) + 0.0), float(d * np.cos(alpha))], [float(alpha), 0.0, 0.0])
              for i, (a, d, alpha) in enumerate(PANDA_DH)]
    path = tmp_path / "panda.urdf"
    path.write_text(urdf(joints))
    out = run("convert", "--in-format", "urdf", "--to", "pose", "--precision", "exact", str(path))
    assert out.exit_code == 0, out.stderr
    chain, dh = np.eye(4), np.eye(4)
    for row, (a, d, alpha) in zip(rows(out.stdout), PANDA_DH):
        M = np.eye(4)
        M[:3, :] = np.array([float(row[k]) for k in ("r11", "r12", "r13", "tx", "r21", "r22", "r23", "ty",
                                                    "r31", "r32", "r33", "tz")]).reshape(3, 4)
        chain = chain @ M
        X, Z = np.eye(4), np.eye(4)
        X[:3, :3], X[0, 3] = rx(alpha), a
        Z[2, 3] = d
        dh = dh @ X @ Z
    np.testing.assert_allclose(chain, dh, atol=1e-12)
    # The flange at all joints zero: 0.088 m forward, 0.926 m up, pointing down (Franka's documented home).
    np.testing.assert_allclose(chain[:3, 3], [0.088, 0, 0.926], atol=1e-12)
    np.testing.assert_allclose(chain[:3, :3], np.diag([1, -1, -1]), atol=1e-12)


@pytest.mark.parametrize("text,says", [
    ('<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro"><xacro:property name="a" value="1"/></robot>',
     "xacro"),
    ('<robot name="r"><joint name="j"><parent link="a"/></joint></robot>', "child link"),
    ('<robot name="r"><joint name="j"><parent link="a"/><child link="b"/><origin xyz="1 2"/></joint></robot>',
     "three numbers"),
    ('<robot name="r"><link name="a"/></robot>', "no <joint>"),
    ('<robot name="r"><joint name="j">', "not XML"),
])
def test_what_is_no_urdf_is_refused(tmp_path, text, says):
    path = tmp_path / "bad.urdf"
    path.write_text(text)
    out = run("convert", "--in-format", "urdf", str(path))
    assert out.exit_code == 1 and says in out.stderr and "Traceback" not in out.stderr, out.stderr
