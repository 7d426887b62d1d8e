"""rotate with poses (SPEC §16): points moved as R·p + t by a pose argument
and by rows that carry a pose, Rᵀ·(p − t) with --inverse, R·p alone with
--rotation-only; checked against numpy's 4×4 algebra and scipy. A point
before its rotation says the rotation comes first (SPEC §19)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings as hsettings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from quatcli.core.poses import transform_points
from tests.cli_helpers import named, numbers, process, run


def text(values) -> str:
    return ",".join(repr(float(v)) for v in np.ravel(values))


def homogeneous(R, t) -> np.ndarray:
    M = np.eye(4)
    M[:3, :3], M[:3, 3] = R, t
    return M


def moved(*args, input=None) -> np.ndarray:
    result = run("rotate", *args, "--precision", "exact", input=input)
    assert result.exit_code == 0, result.output
    assert result.stderr == "", result.stderr  # a pose's translation is used, never warned about
    return numbers(result.stdout)


def wxyz(r: Rotation) -> np.ndarray:
    return np.roll(r.as_quat(), 1, axis=-1)


coords = st.floats(-1e3, 1e3, allow_nan=False)
points = st.lists(st.lists(coords, min_size=3, max_size=3), min_size=1, max_size=4).map(np.array)
positions = st.lists(coords, min_size=3, max_size=3).map(np.array)
seeds = st.integers(0, 2**32 - 1)


@hsettings(max_examples=25)
@given(seed=seeds, t=positions, p=points, literal=st.sampled_from(["m16", "m12", "pose"]))
def test_a_pose_argument_moves_points_as_the_4x4_does(seed, t, p, literal):
    r = Rotation.random(random_state=seed)
    M = homogeneous(r.as_matrix(), t)
    arg = {"m16": f"m:{text(M)}", "m12": f"m:{text(M[:3])}", "pose": f"pose:{text(t)},{text(wxyz(r))}"}[literal]
    ph = np.hstack([p, np.ones((len(p), 1))])
    scale = 1 + np.abs(p).max() + np.abs(t).max()
    pts = [text(x) for x in p]
    np.testing.assert_allclose(moved(arg, *pts), (ph @ M.T)[:, :3], atol=1e-12 * scale)
    np.testing.assert_allclose(moved(arg, *pts, "--inverse"), (ph @ np.linalg.inv(M).T)[:, :3], atol=1e-11 * scale)
    np.testing.assert_allclose(moved(arg, *pts, "--rotation-only"), r.apply(p), atol=1e-12 * scale)
    np.testing.assert_allclose(moved(arg, *pts, "--rotation-only", "--inverse"), r.inv().apply(p),
                               atol=1e-12 * scale)


def test_a_camera_point_into_base_link_as_tf2_do_transform():
    # A camera optical frame (z forward, x right, y down; REP 103) mounted 0.1 m ahead and
    # 0.5 m up on base_link (x forward, z up): static_transform_publisher's
    # x y z yaw pitch roll = 0.1 0 0.5 -π/2 0 -π/2, i.e. SDF's roll pitch yaw -π/2 0 -π/2.
    # A point 2 m in front of the lens, (0, 0, 2) optical, is (2.1, 0, 0.5) in base_link.
    h = np.pi / 2
    out = moved(f"pose:0.1,0,0.5,{-h!r},0,{-h!r}", "0,0,2", "0.2,-0.1,2", "--convention", "ros")
    np.testing.assert_allclose(out, [[2.1, 0, 0.5], [2.1, -0.2, 0.6]], atol=1e-15)
    back = moved(f"pose:0.1,0,0.5,{-h!r},0,{-h!r}", "2.1,0,0.5", "--convention", "ros", "--inverse")
    np.testing.assert_allclose(back, [[0, 0, 2]], atol=1e-15)


def test_about_a_pivot_conjugates_the_pose():
    # p ↦ R·(p − c) + c + t: the pose applied in axes centred on the pivot.
    r = Rotation.from_euler("z", 90, degrees=True)
    t, c, p = np.array([1.0, 2, 3]), np.array([1.0, 0, 0]), np.array([2.0, 0, 0])
    out = moved(f"m:{text(homogeneous(r.as_matrix(), t)[:3])}", text(p), "--about", text(c))
    np.testing.assert_allclose(out, [r.apply(p - c) + c + t], atol=1e-15)


def test_a_pose_argument_moves_rows_of_points_on_stdin():
    rows = "name,x,y,z\ntip,1,0,0\nbase,0,2,0\n"
    result = run("rotate", "m:0,-1,0,10,1,0,0,20,0,0,1,30", input=rows)
    assert result.exit_code == 0, result.output
    assert result.stdout == "name,x,y,z\ntip,10,21,30\nbase,8,20,30\n"


# --- rows that carry their own pose -----------------------------------------------

def pose_rows(seed: int, n: int = 6):
    rng = np.random.default_rng(seed)
    r = Rotation.random(n, random_state=seed)
    t = rng.normal(scale=10, size=(n, 3))
    p = rng.normal(scale=5, size=(n, 3))
    return r, t, p


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_rows_with_a_position_beside_the_rotation_are_poses(seed):
    r, t, p = pose_rows(seed)
    q = wxyz(r)
    body = "".join(f"frame{i},{text(t[i])},{text(q[i])},{text(p[i])}\n" for i in range(len(p)))
    rows = "label,tx,ty,tz,qw,qx,qy,qz,x,y,z\n" + body
    M = np.array([homogeneous(R, ti) for R, ti in zip(r.as_matrix(), t)])
    ph = np.hstack([p, np.ones((len(p), 1))])
    expected = np.einsum("nij,nj->ni", M, ph)[:, :3]
    result = run("rotate", "--precision", "exact", input=rows)
    assert result.exit_code == 0, result.output
    np.testing.assert_allclose(named(result.stdout, "x,y,z"), expected, atol=1e-12)
    # the pose's columns pass through as they were
    np.testing.assert_array_equal(named(result.stdout, "tx,ty,tz,qw,qx,qy,qz"), np.hstack([t, q]))
    assert [line.split(",")[0] for line in result.stdout.splitlines()[1:]] == [f"frame{i}" for i in range(len(p))]
    inverse = named(run("rotate", "--precision", "exact", "--inverse", input=rows).stdout, "x,y,z")
    np.testing.assert_allclose(inverse, np.einsum("nij,nj->ni", np.linalg.inv(M), ph)[:, :3], atol=1e-12)
    only = named(run("rotate", "--precision", "exact", "--rotation-only", input=rows).stdout, "x,y,z")
    np.testing.assert_allclose(only, r.apply(p), atol=1e-12)
    only_inverse = named(run("rotate", "--precision", "exact", "--rotation-only", "--inverse", input=rows).stdout,
                         "x,y,z")
    np.testing.assert_allclose(only_inverse, r.inv().apply(p), atol=1e-12)


def test_rows_of_a_12_number_pose_and_a_point():
    r, t, p = pose_rows(7)
    M = np.array([homogeneous(R, ti) for R, ti in zip(r.as_matrix(), t)])
    names = "r11,r12,r13,tx,r21,r22,r23,ty,r31,r32,r33,tz"
    rows = f"{names},x,y,z\n" + "".join(f"{text(M[i, :3])},{text(p[i])}\n" for i in range(len(p)))
    ph = np.hstack([p, np.ones((len(p), 1))])
    result = run("rotate", "--precision", "exact", input=rows)
    assert result.exit_code == 0 and result.stderr == "", result.output
    np.testing.assert_allclose(named(result.stdout, "x,y,z"), np.einsum("nij,nj->ni", M, ph)[:, :3], atol=1e-12)
    inverse = run("rotate", "--precision", "exact", "--inverse", input=rows)
    np.testing.assert_allclose(named(inverse.stdout, "x,y,z"), np.einsum("nij,nj->ni", np.linalg.inv(M), ph)[:, :3],
                               atol=1e-12)


def test_a_camera_path_s_only_x_y_z_is_still_the_point_turned():
    # examples/camera_path.csv: t,x,y,z,qw,qx,qy,qz; its x,y,z is turned by its own rotation
    # (README), not read as a position too.
    rows = "t,x,y,z,qw,qx,qy,qz\n0,1,0,0,0.70710678118654757,0,0,0.70710678118654757\n"
    result = run("rotate", input=rows)
    assert result.exit_code == 0, result.output
    assert result.stdout == "t,x,y,z,qw,qx,qy,qz\n0,0,1,0,0.70710678118654757,0,0,0.70710678118654757\n"


def test_a_row_whose_position_is_not_finite_is_an_error_naming_its_line():
    rows = "tx,ty,tz,qw,qx,qy,qz,x,y,z\n1,2,3,1,0,0,0,1,0,0\n1,inf,3,1,0,0,0,1,0,0\n"
    result = process("rotate", input=rows)
    assert result.returncode == 1 and b"line 3" in result.stderr and b"position must be finite" in result.stderr
    assert b"Traceback" not in result.stderr


# --- the point first ------------------------------------------------------------------

@pytest.mark.parametrize("args, which", [
    (["1,0,0", "aa:0,0,1,90"], "argument 2 ('aa:0,0,1,90')"),
    (["1,0,0", "0,1,0", "0,0,0.70710678118654757,0.70710678118654757"], "argument 3"),
    (["1,0,0", "pose:1,2,3,0,0,0,1"], "argument 2"),
])
def test_a_point_before_its_rotation_says_the_rotation_comes_first(args, which):
    result = process("rotate", *args)
    err = result.stderr.decode()
    assert result.returncode == 2 and result.stdout == b""
    assert "the rotation comes first" in err and "quatcli rotate ROTATION POINT" in err and which in err
    assert "Traceback" not in err


def test_three_bare_numbers_and_a_point_keep_the_ambiguity_message():
    result = run("rotate", "1,0,0", "2,0,0")
    assert result.exit_code == 2 and "--from euler or --from rotvec" in result.output


# --- the core function ---------------------------------------------------------------

@hsettings(max_examples=50)
@given(seed=seeds, t=positions, p=points)
def test_transform_points_is_the_4x4_product_and_its_inverse(seed, t, p):
    r = Rotation.random(random_state=seed)
    M = homogeneous(r.as_matrix(), t)
    ph = np.hstack([p, np.ones((len(p), 1))])
    scale = 1 + np.abs(p).max() + np.abs(t).max()
    np.testing.assert_allclose(transform_points(wxyz(r), t, p), (ph @ M.T)[:, :3], atol=1e-12 * scale)
    np.testing.assert_allclose(transform_points(wxyz(r), t, p, inverse=True), (ph @ np.linalg.inv(M).T)[:, :3],
                               atol=1e-11 * scale)
    many = np.tile(wxyz(r), (len(p), 1))  # one pose a point broadcasts the same
    np.testing.assert_allclose(transform_points(many, np.tile(t, (len(p), 1)), p), (ph @ M.T)[:, :3],
                               atol=1e-12 * scale)
