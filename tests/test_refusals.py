"""Refusals instead of guesses (SPEC §18, issue 30 item 8): where names and
values do not make a reading sure, quatcli stops and says how to say it."""

import numpy as np
from scipy.spatial.transform import Rotation

from tests.cli_helpers import named, run
from tests.rotations import assert_same_rotation


def test_a_text_column_is_never_a_rotation_component():
    walk = "w,x,y,z\nwalk,0.1,0.2,0.3\nrun,0.4,0.5,0.6\n"
    result = run("convert", input=walk)
    assert result.exit_code == 1
    assert "'w' holds text ('walk')" in result.output and "--columns" in result.output
    assert "expected a number" not in result.output  # refused from the roles, not at the first bad value
    explained = run("convert", "--explain", input=walk)
    assert "w  rotation" not in explained.output


def test_a_text_column_beside_a_quaternion_passes_through_with_a_warning():
    q = Rotation.from_euler("ZYX", [30, 20, 10], degrees=True).as_quat(scalar_first=True)
    rows = "label,qw,qx,qy,qz,w,x,y,z\nfoo," + ",".join(map(repr, map(float, q))) + ",walk,1,2,3\n"
    result = run("convert", "--to", "euler", "--precision", "exact", input=rows)
    assert result.exit_code == 0, result.output
    np.testing.assert_allclose(named(result.stdout, "Z1,Y2,X3")[0], [30, 20, 10], atol=1e-12)
    assert result.stdout.splitlines()[1].endswith(",walk,1,2,3")
    assert "'w' holds text" in result.stderr


def test_three_of_four_quaternion_names_are_an_error_naming_the_missing_one():
    for header, missing in [("t,qw,qx,qy", "qz"), ("t,qx,qy,qz", "qw"), ("t,a.qw,a.qx,a.qz", "a.qy"),
                            ("stamp,q_w,q_y,q_z", "q_x")]:
        for extra in ([], ["--from", "euler"]):
            result = run("convert", *extra, input=header + "\n0,1,0,0\n")
            assert result.exit_code == 2, (header, result.output)
            assert f"no {missing}" in result.output and "--from euler" not in result.output


def test_nine_numbers_that_are_no_matrix_get_the_columns_hint():
    # A headerless row of nine fields (a ROS 2 echo of an Imu's orientation and its covariance, by position).
    row = "0,0,0.7071068,0.7071068,0.01,0,0,0,0.01\n"
    result = run("convert", input=row)
    assert result.exit_code == 1 and "--columns" in result.output and "Traceback" not in result.output
    said = run("convert", "--columns", "1,2,3,4", "--scalar-last", "--precision", "6", input=row)
    assert said.exit_code == 0, said.output
    assert_same_rotation(np.roll([float(v) for v in said.stdout.split(",")[:4]], 1),
                         Rotation.from_euler("z", 90, degrees=True).as_quat(scalar_first=True), atol=1e-6)


def test_integer_stamps_are_read_by_their_size_only_as_unix_times_of_2000_to_2100():
    rows = lambda t0, step: "time,qw,qx,qy,qz\n" + "".join(f"{t0 + i * step},1,0,0,0\n" for i in range(3))  # noqa: E731
    unix_ms = run("convert", "--explain", input=rows(1_700_000_000_000, 10))  # 2023 in ms
    assert unix_ms.exit_code == 0 and "in ms (its values)" in unix_ms.output
    boot_ns = run("convert", input=rows(500_000_000_000_000, 1_000_000))  # 5.8 days of a boot clock, in ns
    assert boot_ns.exit_code == 2 and "--time-unit" in boot_ns.output and "1986" in boot_ns.output
    told = run("convert", "--time-unit", "ns", "--explain", input=rows(500_000_000_000_000, 1_000_000))
    assert told.exit_code == 0 and "in ns (--time-unit)" in told.output
