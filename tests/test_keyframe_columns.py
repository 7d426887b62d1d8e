"""Keyframes are poses (SPEC §8, the first part of issue 10): every other
column of a keyframe stream comes out at each sample, numbers linearly
with slerp's own time weights (checked against np.interp), text from the
latest keyframe at or before the sample."""

import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation, Slerp

from tests.cli_helpers import named, numbers, ok, run
from tests.rotations import assert_same_rotation, random_quats


def keyframes(n, seed):
    rng = np.random.default_rng(seed)
    t = np.cumsum(rng.uniform(0.1, 2.0, n))  # uneven times
    q = random_quats(n, seed=seed)
    pos = rng.normal(size=(n, 3)) * 100
    fov = rng.uniform(20, 90, n)
    shot = [f"shot {i // 3}" for i in range(n)]
    lines = ["shot,t,x,y,z,qw,qx,qy,qz,fov"]
    for i in range(n):
        lines.append(",".join([shot[i], repr(float(t[i])), *map(repr, pos[i].tolist()), *map(repr, q[i].tolist()),
                               repr(float(fov[i]))]))
    return "\n".join(lines) + "\n", t, q, pos, fov, shot


@given(st.integers(0, 10_000), st.integers(2, 12))
def test_numbers_interpolate_and_text_holds(seed, n):
    text, t, q, pos, fov, shot = keyframes(n, seed)
    at = np.sort(np.random.default_rng(seed).uniform(t[0], t[-1], 7))
    out = ok("slerp", "--at", ",".join(map(repr, at.tolist())), "--precision", "exact", input=text).stdout
    lines = out.splitlines()
    # Every column in its place under its own name (SPEC §11).
    assert lines[0] == "shot,t,x,y,z,qw,qx,qy,qz,fov"
    rows = [line.split(",") for line in lines[1:]]
    np.testing.assert_array_equal(named(out, "t")[:, 0], at)
    for j, axis in enumerate("xyz"):
        np.testing.assert_allclose(named(out, axis)[:, 0], np.interp(at, t, pos[:, j]), rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(named(out, "fov")[:, 0], np.interp(at, t, fov), rtol=1e-12)
    latest = np.searchsorted(t, at, side="right") - 1
    assert [r[0] for r in rows] == [shot[i] for i in latest]
    ref = Slerp(t, Rotation.from_quat(q, scalar_first=True))
    assert_same_rotation(named(out, "qw,qx,qy,qz"), ref(at).as_quat(scalar_first=True), atol=1e-12)


def test_the_interpolant_passes_through_every_key_exactly():
    text, t, q, pos, fov, shot = keyframes(6, 1)
    out = ok("slerp", "--at", ",".join(map(repr, t.tolist())), "--precision", "exact", input=text).stdout
    np.testing.assert_array_equal(named(out, "x,y,z"), pos)
    np.testing.assert_array_equal(named(out, "fov")[:, 0], fov)


def test_a_grid_across_many_blocks_keeps_every_column():
    text, t, q, pos, fov, shot = keyframes(2000, 2)
    code = ("import sys, quatcli.io.reader as s; s.RowReader.BLOCK_BYTES = 8192; "
            "from quatcli.cli import main; main(sys.argv[1:])")
    out = subprocess.run([sys.executable, "-c", code, "slerp", "--fps", "3", "--precision", "exact", "-q"],
                         input=text.encode(), capture_output=True, timeout=120)
    assert out.returncode == 0, out.stderr
    text_out = out.stdout.decode()
    rows = [line.split(",") for line in text_out.splitlines()[1:]]
    s = named(text_out, "t")[:, 0]
    np.testing.assert_allclose(named(text_out, "x")[:, 0], np.interp(s, t, pos[:, 0]), rtol=1e-11, atol=1e-8)
    np.testing.assert_allclose(named(text_out, "fov")[:, 0], np.interp(s, t, fov), rtol=1e-11)
    latest = np.searchsorted(t, s, side="right") - 1
    assert [r[0] for r in rows] == [shot[i] for i in latest]


def test_a_later_non_number_in_a_numeric_column_is_an_error_naming_its_line():
    data = "t,qw,qx,qy,qz,fov\n0,1,0,0,0,60\n1,1,0,0,0,wide\n2,1,0,0,0,40\n"
    result = run("slerp", "--fps", "1", input=data)
    assert result.exit_code == 1 and "line 3: expected a number, found 'wide'" in result.stderr
    assert result.stdout.splitlines()[1:] == ["0,1,0,0,0,60"]


@pytest.mark.parametrize("extrapolate", ["hold"])
def test_held_beyond_the_keys(extrapolate):
    data = "t,qw,qx,qy,qz,x\n0,1,0,0,0,1\n1,1,0,0,0,3\n"
    out = ok("slerp", "--at", "-1,0.5,5", "--extrapolate", extrapolate, input=data).stdout.splitlines()[1:]
    assert [line.split(",")[-1] for line in out] == ["1", "2", "3"]


KEYS2 = "t,qw,qx,qy,qz,x\n0,1,0,0,0,0\n1,0.7071067811865476,0,0,0.7071067811865476,10\n"


def test_start_and_end_bound_the_grid():
    out = ok("slerp", "--step", "0.25", "--start", "0.5", "--to", "rotvec", input=KEYS2).stdout.splitlines()
    np.testing.assert_allclose(numbers("\n".join(out[1:])), [[0.5, 0, 0, 45, 5], [0.75, 0, 0, 67.5, 7.5],
                                                             [1, 0, 0, 90, 10]], atol=1e-9)
    out = ok("slerp", "--step", "0.3", "--end", "0.7", input=KEYS2).stdout.splitlines()
    assert [line.split(",")[0] for line in out[1:]] == ["0", "0.3", "0.6"]


def test_beyond_the_keys_only_with_hold():
    held = ok("slerp", "--step", "0.5", "--start", "-1", "--end", "2", "--extrapolate", "hold", "--to", "rotvec",
              input=KEYS2).stdout.splitlines()
    got = numbers("\n".join(held[1:]))
    np.testing.assert_array_equal(got[:, 0], [-1, -0.5, 0, 0.5, 1, 1.5, 2])
    np.testing.assert_allclose(got[:, 3], [0, 0, 0, 45, 90, 90, 90], atol=1e-9)
    np.testing.assert_allclose(got[:, 4], [0, 0, 0, 5, 10, 10, 10], atol=1e-12)
    early = run("slerp", "--step", "0.5", "--start", "-1", input=KEYS2)
    assert early.exit_code == 1 and "--start -1 is before the first keyframe" in early.stderr
    late = run("slerp", "--step", "0.5", "--end", "2", input=KEYS2)
    assert late.exit_code == 1 and "--end 2 is after the last keyframe" in late.stderr
    assert [line.split(",")[0] for line in late.stdout.splitlines()[1:]] == ["0", "0.5", "1"]  # good samples first
    assert run("slerp", "--at", "0.5", "--start", "0", input=KEYS2).exit_code == 2


@given(st.integers(0, 10_000), st.sampled_from(["body", "world"]))
def test_rates_are_the_derivative_of_the_interpolant(seed, frame):
    # Against finite differences of scipy's Slerp: body = log(q(t)⁻¹·q(t+h))/h, world = log(q(t+h)·q(t)⁻¹)/h.
    text, t, q, *_ = keyframes(6, seed)
    rng = np.random.default_rng(seed)
    inside = np.array([rng.uniform(t[i] + 0.01, t[i + 1] - 0.01) for i in range(5)])
    out = ok("slerp", "--at", ",".join(map(repr, inside.tolist())), "--rates", frame, "--radians",
             "--precision", "exact", input=text).stdout
    head = out.splitlines()[0].split(",")
    # Rates follow the rotation, per second (the time column's unit is seconds here).
    assert head[9:12] == ["wx[rad/s]", "wy[rad/s]", "wz[rad/s]"]
    rates = named(out, "wx[rad/s],wy[rad/s],wz[rad/s]")
    ref = Slerp(t, Rotation.from_quat(q, scalar_first=True))
    h = 1e-6
    a, b = ref(inside), ref(inside + h)
    fd = ((a.inv() * b) if frame == "body" else (b * a.inv())).as_rotvec() / h
    np.testing.assert_allclose(rates, fd, atol=1e-5 * (1 + np.abs(fd).max()))


def test_rates_at_the_keys_and_beyond():
    data = "t,qw,qx,qy,qz\n0,1,0,0,0\n2,0.7071067811865476,0,0,0.7071067811865476\n"
    out = ok("slerp", "--step", "1", "--end", "3", "--extrapolate", "hold", "--rates", "body", input=data).stdout
    rows = numbers("\n".join(line for line in out.splitlines()[1:]))
    np.testing.assert_allclose(rows[:, -3:], [[0, 0, 45], [0, 0, 45], [0, 0, 45], [0, 0, 0]], atol=1e-9)
    assert run("slerp", "identity", "aa:0,0,1,90", "--t", "0.5", "--rates", "body").exit_code == 2


def test_long_path_rates_turn_the_long_way():
    data = "t,qw,qx,qy,qz\n0,1,0,0,0\n1,-0.7071067811865476,0,0,0.7071067811865476\n"  # 270° about z
    short = numbers(ok("slerp", "--at", "0.5", "--rates", "world", input=data).stdout.splitlines()[1])
    long = numbers(ok("slerp", "--at", "0.5", "--rates", "world", "--long", input=data).stdout.splitlines()[1])
    np.testing.assert_allclose(short[0, -3:], [0, 0, -90], atol=1e-9)
    np.testing.assert_allclose(long[0, -3:], [0, 0, 270], atol=1e-9)
