"""SPEC §19's messages: radians read as degrees get a hint, slerp --to pose
takes the keys' translation and no header goes out before an error,
identify lists --radians, a second group is named by its columns, and the
README's align comment says what the code maps."""

from __future__ import annotations

import re

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import quatcli
from tests.cli_helpers import named, numbers, run

ROOT = __import__("pathlib").Path(__file__).resolve().parent.parent


def _stderr(result) -> str:
    return result.stderr if hasattr(result, "stderr") else result.output


@pytest.mark.parametrize("args, landmark", [
    (["euler", "e:ZYX:0,1.5708,0"], "π/2"),
    (["convert", "e:ZYX:3.1416,0.2,-0.1", "--to", "quat"], "π"),
    (["convert", "aa:0,0,1,6.2832", "--to", "quat"], "2π"),
])
def test_radian_looking_angles_read_as_degrees_get_a_hint(args, landmark):
    result = run(*args)
    assert result.exit_code == 0
    hints = [line for line in _stderr(result).splitlines() if "--radians" in line]
    assert len(hints) == 1 and f"{landmark} in radians?" in hints[0]


@pytest.mark.parametrize("args", [
    ["euler", "e:ZYX:10,1.5708,0"],        # 10 is past 2π: degrees
    ["euler", "e:ZYX:0,1.5,0"],            # no landmark to 4 digits
    ["euler", "--radians", "e:ZYX:0,1.5708,0"],
    ["convert", "aa:0,0,1,90", "--to", "quat"],
])
def test_no_hint_where_degrees_are_plausible(args):
    assert "--radians)" not in _stderr(run(*args))


def test_the_hint_is_written_once_for_a_stream():
    rows = "Z1,Y2,X3\n" + "0,1.5708,0\n" * 50 + "3.1416,0,0\n"
    result = run("convert", "--to", "quat", input=rows)
    assert _stderr(result).count("in radians?") == 1
    # The numbers are read as written (degrees): a hint, not a change.
    q = named(result.stdout, "qw,qx,qy,qz")[0]
    assert np.allclose(q, Rotation.from_euler("ZYX", [0, 1.5708, 0], degrees=True).as_quat()[[3, 0, 1, 2]])


KEYS = "t,qw,qx,qy,qz,tx,ty,tz\n0,1,0,0,0,0,0,0\n1,0.7071067811865476,0,0,0.7071067811865476,1,2,3\n"


def test_slerp_to_pose_takes_the_keys_translation():
    result = run("slerp", "--to", "pose", "--step", "0.25", input=KEYS)
    assert result.exit_code == 0, result.output
    header = result.stdout.splitlines()[0].split(",")
    assert header == ["t", "r11", "r12", "r13", "tx", "r21", "r22", "r23", "ty", "r31", "r32", "r33", "tz"]
    rows = numbers("\n".join(result.stdout.splitlines()[1:]))
    t = rows[:, 0]
    assert np.allclose(t, [0, 0.25, 0.5, 0.75, 1])
    pose = rows[:, 1:].reshape(-1, 3, 4)
    # slerp from identity to 90° about z: Rz(90°·t); translation linear in t.
    c, s = np.cos(np.pi / 2 * t), np.sin(np.pi / 2 * t)
    expected = np.zeros((len(t), 3, 3))
    expected[:, 0, 0], expected[:, 0, 1], expected[:, 1, 0], expected[:, 1, 1], expected[:, 2, 2] = c, -s, s, c, 1
    assert np.allclose(pose[:, :, :3], expected, atol=1e-9)
    assert np.allclose(pose[:, :, 3], t[:, None] * [1, 2, 3], atol=1e-9)


def test_slerp_to_pose_without_translation_writes_no_header():
    result = run("slerp", "--to", "pose", "--step", "0.5", input="t,qw,qx,qy,qz\n0,1,0,0,0\n1,0,0,0,1\n")
    assert result.exit_code == 2
    assert result.stdout == "" and "needs a translation" in _stderr(result)


@pytest.mark.parametrize("args", [["--at", "50"], ["--step", "0.5", "--start", "-3"]])
def test_slerp_errors_before_any_sample_write_no_header(args):
    result = run("slerp", *args, input=KEYS)
    assert result.exit_code == 1
    assert result.stdout == "" and "error:" in _stderr(result)


def test_a_header_alone_still_comes_out_when_there_are_no_rows():
    result = run("convert", "--to", "euler", input="qw,qx,qy,qz\n")
    assert result.exit_code == 0 and result.stdout == "Z1,Y2,X3\n"


def test_identify_help_lists_radians():
    text = run("identify", "--help").output
    assert "--radians" in text
    assert re.search(r"^\s+--radians\s+\S", text, flags=re.M), text


def test_a_second_unprefixed_group_is_named_by_its_columns():
    rows = "t,qw,qx,qy,qz,qw.1,qx.1,qy.1,qz.1\n0,1,0,0,0,1,0,0,0\n"
    warning = _stderr(run("convert", "--to", "euler", input=rows))
    assert ".1 (quat)" not in warning and "qw.1,qx.1,qy.1,qz.1 passes through" in warning


def test_readme_align_comment_says_what_align_does():
    line = next(line for line in (ROOT / "README.md").read_text(encoding="utf-8").splitlines()
                if "np.roll(np.eye(3), 1, axis=0)" in line)
    source, target = re.search(r"# (\S+) ↦ (\S+)", line).groups()
    u, v = np.eye(3), np.roll(np.eye(3), 1, axis=0)
    q, _, _ = quatcli.align(u, v)
    moved = quatcli.rotate_points(q, u)
    axis = {"x": [1, 0, 0], "y": [0, 1, 0], "z": [0, 0, 1]}
    for a, b in zip(source.split(","), target.split(",")):
        assert np.allclose(quatcli.rotate_points(q, axis[a]), axis[b])
    assert np.allclose(moved, v)
