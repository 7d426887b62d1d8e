"""Layouts that survive (SPEC §18, issue 30 item 7): a quaternion group
named ``x,y,z,w`` under any prefix comes back under its own names, in the
order the switches say (SPEC §4), through convert, compose and slerp; and
``--columns a.qw,…`` names the new columns with the group's prefix, as
``--group a`` does. Numbers against scipy and numpy 4×4 algebra."""

from __future__ import annotations

import csv
import io

import numpy as np
import pytest
from scipy.spatial.transform import Rotation, Slerp

from tests.cli_helpers import named, process, run
from tests.rotations import assert_same_rotation

Q = Rotation.random(5, random_state=11)
P = "field.orientation."
OWN_WXYZ = [P + a for a in "wxyz"]
OWN_XYZW = [P + a for a in "xyzw"]


def imu_csv() -> str:
    """``rostopic echo -p`` of sensor_msgs/Imu: the orientation x, y, z, w."""
    lines = ["%time,field.header.seq,field.header.stamp," + ",".join(OWN_XYZW) + ",field.angular_velocity.x"]
    for k, q in enumerate(Q.as_quat()):
        t = 1_700_000_000_000_000_000 + k * 50_000_000
        lines.append(f"{t + 9},{k},{t}," + ",".join(repr(float(v)) for v in q) + ",0.5")
    return "\n".join(lines) + "\n"


def header(text: str) -> list[str]:
    return next(csv.reader(io.StringIO(text)))


@pytest.mark.parametrize("flags, order", [((), OWN_WXYZ), (("--scalar-last",), OWN_XYZW)])
def test_convert_to_quat_keeps_the_groups_own_names_in_the_switches_order(flags, order):
    result = run("convert", "--to", "quat", *flags, input=imu_csv())
    assert result.exit_code == 0, result.output
    names = header(result.stdout)
    assert names[3:7] == order and "field.orientation.qw" not in names
    got = named(result.stdout, OWN_XYZW)
    assert_same_rotation(got[:, [3, 0, 1, 2]], Q.as_quat(scalar_first=True), atol=1e-8)


def test_compose_keeps_the_names_and_its_numbers_are_the_matrix_product():
    a = Rotation.from_rotvec([0.3, -0.2, 1.1])
    result = run("compose", "--after", "q:" + ",".join(repr(float(v)) for v in a.as_quat(scalar_first=True)),
                 input=imu_csv())
    assert result.exit_code == 0, result.output
    assert header(result.stdout)[3:7] == OWN_WXYZ
    got = named(result.stdout, OWN_XYZW)
    expected = a.as_matrix() @ Q.as_matrix()  # A·P, numpy's own product
    np.testing.assert_allclose(Rotation.from_quat(got).as_matrix(), expected, atol=1e-8)


def test_slerp_keeps_the_names_and_matches_scipy():
    result = process("slerp", "--fps", "40", input=imu_csv())
    assert result.returncode == 0, result.stderr
    out = result.stdout.decode()
    assert header(out)[3:7] == OWN_WXYZ
    got = named(out, OWN_XYZW)
    t = np.arange(len(got)) * 0.025
    expected = Slerp(np.arange(5) * 0.05, Q)(t)
    assert_same_rotation(got[:, [3, 0, 1, 2]], expected.as_quat(scalar_first=True), atol=1e-8)


def test_the_output_reads_back_as_the_same_rotations():
    once = run("convert", "--to", "quat", input=imu_csv()).stdout
    twice = run("convert", "--to", "quat", "--scalar-last", input=once).stdout
    assert header(twice)[3:7] == OWN_XYZW
    np.testing.assert_allclose(named(twice, OWN_XYZW), named(once, OWN_XYZW), atol=1e-9)


def test_other_outputs_are_named_with_the_groups_prefix():
    result = run("convert", "--to", "euler", input=imu_csv())
    assert header(result.stdout)[3:6] == [P + "Z1", P + "Y2", P + "X3"]


TWO = "t,a.qw,a.qx,a.qy,a.qz,b.qw,b.qx,b.qy,b.qz\n" + "".join(
    f"{k}," + ",".join(repr(float(v)) for v in (*qa, *qb)) + "\n"
    for k, (qa, qb) in enumerate(zip(Q.as_quat(scalar_first=True), Q.inv().as_quat(scalar_first=True))))


@pytest.mark.parametrize("to, names", [("euler", ["a.Z1", "a.Y2", "a.X3"]), ("rotvec", ["a.rx", "a.ry", "a.rz"])])
def test_columns_by_name_name_the_new_columns_with_the_groups_prefix(to, names):
    by_columns = run("convert", "--to", to, "--columns", "a.qw,a.qx,a.qy,a.qz", input=TWO)
    by_group = run("convert", "--to", to, "--group", "a", input=TWO)
    assert by_columns.exit_code == 0, by_columns.output
    assert header(by_columns.stdout) == ["t", *names, "b.qw", "b.qx", "b.qy", "b.qz"]
    assert by_columns.stdout == by_group.stdout
    if to == "euler":
        expected = Q.as_euler("ZYX", degrees=True)
        np.testing.assert_allclose(named(by_columns.stdout, names), expected, atol=1e-8)


def test_columns_by_name_in_another_order_still_name_the_group():
    result = run("convert", "--to", "euler", "--columns", "a.qx,a.qy,a.qz,a.qw", input=TWO)
    assert header(result.stdout)[1:4] == ["a.Z1", "a.Y2", "a.X3"]
    np.testing.assert_allclose(named(result.stdout, ["a.Z1", "a.Y2", "a.X3"]), Q.as_euler("ZYX", degrees=True),
                               atol=1e-8)
