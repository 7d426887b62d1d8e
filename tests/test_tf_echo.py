"""tf2_echo's printout (SPEC §18, issue 30 item 6): one pose a transform,
its ``- Matrix:`` lines never read as four quaternions. The truth is
tf2_echo's own printout: each transform's matrix block, which it prints
beside the quaternion (ROS 2 tf2_ros/src/tf2_echo.cpp's layout, 3 decimals)."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tests.cli_helpers import named, process, run


def f3(values):
    return ", ".join(f"{v:.3f}" for v in values)


def ros2_printout(R, t, stamps):
    lines = ["[INFO] [1778580776.781914610] [tf2_echo]: Waiting for transform odom ->  base_link: Invalid frame ID"]
    for r, p, s in zip(R, t, stamps):
        q = r.as_quat()  # x, y, z, w as tf2 prints it
        M = np.eye(4)
        M[:3, :3], M[:3, 3] = r.as_matrix(), p
        lines += [f"At time {s:.9f}", f"- Translation: [{f3(p)}]", f"- Rotation: in Quaternion (xyzw) [{f3(q)}]",
                  f"- Rotation: in RPY (radian) [{f3(r.as_euler('xyz'))}]",
                  f"- Rotation: in RPY (degree) [{f3(r.as_euler('xyz', degrees=True))}]", "- Matrix:"]
        lines += [" " + " ".join(f"{v:6.3f}" for v in row) for row in M]
    return "\n".join(lines) + "\n"


def ros1_printout(R, t):
    lines = []
    for r, p in zip(R, t):
        lines += [f"- Translation: [{f3(p)}]", f"- Rotation: in Quaternion [{f3(r.as_quat())}]",
                  f"            in RPY (radian) [{f3(r.as_euler('xyz'))}]",
                  f"            in RPY (degree) [{f3(r.as_euler('xyz', degrees=True))}]"]
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("live", [False, True])
def test_tf2_echo_is_one_pose_a_transform_and_its_matrix_is_tf2_echos(live):
    R = Rotation.random(5, random_state=4)
    t = np.random.default_rng(4).normal(size=(5, 3))
    text = ros2_printout(R, t, 35.136 + np.arange(5))
    out = process("convert", "--to", "matrix", "--quiet", *(["--line-buffered"] if live else []), input=text)
    assert out.returncode == 0, out.stderr
    body = out.stdout.decode().replace("# ", "", 1)
    got = named(body, ["time", "tx", "ty", "tz"] + [f"r{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3)])
    assert len(got) == 5  # five transforms: not twenty quaternions from the matrix lines
    np.testing.assert_allclose(got[:, 0], 35.136 + np.arange(5), atol=1e-9)
    np.testing.assert_allclose(got[:, 1:4], np.round(t, 3), atol=1e-12)
    # tf2_echo's own matrix lines, to their 3 decimals (and the quaternion's 3 decimals' rounding).
    printed = np.round(R.as_matrix(), 3).reshape(5, 9)
    np.testing.assert_allclose(got[:, 4:], printed, atol=4e-3)


def test_ros1_tf_echo_without_times_or_matrix():
    R = Rotation.random(3, random_state=5)
    t = np.random.default_rng(5).normal(size=(3, 3))
    out = run("convert", "--to", "quat", "--quiet", input=ros1_printout(R, t))
    assert out.exit_code == 0, out.stderr
    got = named(out.stdout.replace("# ", "", 1), "qw,qx,qy,qz")
    want = Rotation.from_quat(np.round(R.as_quat(), 3)).as_quat(scalar_first=True)
    np.testing.assert_allclose(np.abs(np.sum(got * want, axis=1)), 1, atol=1e-9)


def test_a_bad_transform_is_named_by_its_printed_line():
    text = ros2_printout(Rotation.random(2, random_state=6), np.zeros((2, 3)), [1.0, 2.0])
    lines = text.splitlines()
    bad = next(i for i, line in enumerate(lines) if "Quaternion" in line and i > 5)
    lines[bad] = "- Rotation: in Quaternion (xyzw) [0.000, 0.000, 0.000, 0.000]"
    out = run("convert", "--to", "quat", input="\n".join(lines) + "\n")
    assert out.exit_code == 1 and f"line {bad + 1}: a quaternion must be non-zero" in out.stderr
