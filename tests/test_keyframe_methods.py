"""slerp --method nlerp|squad|spline and --rates (SPEC §8, issue 10).

The oracles are other people's code: numpy-quaternion's ``quaternion.squad``,
scipy's ``RotationSpline`` (rotations and ``spline(t, 1)`` body rates),
``CubicHermiteSpline``, ``CubicSpline(bc_type="natural")`` and ``np.interp``
for the numeric columns. Rates without an oracle (squad, nlerp, world axes)
are checked against central differences of the interpolant's own rotations,
and smoothness by the one-sided limits at the keys."""

import numpy as np
import pytest
import quaternion as npq
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.interpolate import CubicHermiteSpline, CubicSpline
from scipy.spatial.transform import Rotation, RotationSpline

import quatcli
from quatcli.core._spline_calculus import solve_block_tridiagonal
from quatcli.core.keyframes import METHODS, Keyframes
from quatcli.core.quaternion import hamilton
from tests.cli_helpers import named, numbers, ok, run
from tests.rotations import assert_same_rotation

CONJ = np.array([1.0, -1.0, -1.0, -1.0])


def path_keys(n, seed, *, duplicates=False, step=0.6):
    """Keyframes a camera might have: uneven times, rotations a random walk
    (neighbours well under 180° apart), every key's sign random, and with
    ``duplicates`` some neighbours 1e-9 rad or exactly 0 apart."""
    rng = np.random.default_rng(seed)
    t = np.cumsum(rng.uniform(0.05, 3.0, n)) - 1.0
    steps = rng.normal(0, step, (n, 3))
    if duplicates:
        tiny = rng.random(n) < 0.4
        steps[tiny] *= rng.choice([0.0, 1e-9], tiny.sum())[:, None]
    r = Rotation.from_rotvec(np.cumsum(steps, axis=0))
    q = r.as_quat(scalar_first=True) * rng.choice([-1.0, 1.0], (n, 1))
    return t, q, r


def samples(t, count=400, seed=0):
    rng = np.random.default_rng(seed)
    return np.sort(np.concatenate((rng.uniform(t[0], t[-1], count), t)))


keyframe_cases = st.tuples(st.integers(0, 10_000), st.integers(3, 30), st.booleans())


@settings(max_examples=60)
@given(keyframe_cases)
def test_squad_equals_numpy_quaternion(case):
    seed, n, duplicates = case
    t, q, _ = path_keys(n, seed, duplicates=duplicates)
    s = samples(t, seed=seed)
    ours = Keyframes(t, q, method="squad").rotations(s)
    # numpy-quaternion wants hemisphere-continuous keys; it is given them, we are not.
    theirs = npq.as_float_array(npq.squad(npq.unflip_rotors(npq.as_quat_array(q)), t, s))
    assert_same_rotation(ours, theirs, atol=1e-9)


@settings(max_examples=60)
@given(keyframe_cases)
def test_spline_and_its_body_rates_equal_scipy_rotation_spline(case):
    seed, n, duplicates = case
    t, q, r = path_keys(n, seed, duplicates=duplicates)
    s = samples(t, seed=seed)
    path = Keyframes(t, q, method="spline")
    spline = RotationSpline(t, r)
    assert_same_rotation(path.rotations(s), spline(s).as_quat(scalar_first=True), atol=1e-9)
    np.testing.assert_allclose(path.rates(s), spline(s, 1), rtol=0, atol=1e-9)


@settings(max_examples=40)
@given(keyframe_cases)
def test_numeric_columns_follow_the_method(case):
    seed, n, _ = case
    t, q, _ = path_keys(n, seed)
    v = np.random.default_rng(seed).normal(size=(n, 3)) * 50
    s = samples(t, seed=seed)
    m = np.empty_like(v)
    m[1:-1] = (v[2:] - v[:-2]) / (t[2:] - t[:-2])[:, None]
    m[0], m[-1] = (v[1] - v[0]) / (t[1] - t[0]), (v[-1] - v[-2]) / (t[-1] - t[-2])
    expected = {
        "slerp": np.stack([np.interp(s, t, v[:, j]) for j in range(3)], axis=1),
        "nlerp": np.stack([np.interp(s, t, v[:, j]) for j in range(3)], axis=1),
        "squad": CubicHermiteSpline(t, v, m)(s),
        "spline": CubicSpline(t, v, bc_type="natural")(s),
    }
    for method in METHODS:
        got = Keyframes(t, q, v, method=method).values_at(s)
        np.testing.assert_allclose(got, expected[method], rtol=1e-12, atol=1e-9, err_msg=method)


def central_rates(path, s, frame, h=1e-6):
    """ω from q̇ ≈ (q(s+h) − q(s−h))/2h: body 2·q⁻¹q̇, world 2·q̇q⁻¹."""
    before, mid, after = path.rotations(s - h), path.rotations(s), path.rotations(s + h)
    before = before * np.sign(np.sum(before * mid, axis=1))[:, None]
    after = after * np.sign(np.sum(after * mid, axis=1))[:, None]
    dq = (after - before) / (2 * h)
    product = hamilton(mid * CONJ, dq) if frame == "body" else hamilton(dq, mid * CONJ)
    return 2 * product[:, 1:]


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("frame", ["body", "world"])
def test_rates_are_the_derivative_of_the_rotations(method, frame):
    t, q, _ = path_keys(25, 7, duplicates=True)
    # Away from the keys, where piecewise methods have a corner.
    s = np.sort(np.random.default_rng(1).uniform(t[0], t[-1], 500))
    s = s[np.min(np.abs(s[:, None] - t[None, :]), axis=1) > 1e-4]
    path = Keyframes(t, q, method=method)
    np.testing.assert_allclose(path.rates(s, frame=frame), central_rates(path, s, frame), rtol=0, atol=2e-7)


def test_world_rates_are_body_rates_turned_by_the_rotation():
    t, q, r = path_keys(12, 3)
    s = samples(t)
    path = Keyframes(t, q, method="spline")
    world = Rotation.from_quat(path.rotations(s), scalar_first=True).apply(path.rates(s))
    np.testing.assert_allclose(path.rates(s, frame="world"), world, atol=1e-12)


@pytest.mark.parametrize("method", METHODS)
def test_every_method_passes_through_every_key(method):
    t, q, _ = path_keys(15, 4, duplicates=True)
    v = np.arange(45.0).reshape(15, 3) ** 1.5
    rot, values = Keyframes(t, q, v, method=method).sample(t)
    assert_same_rotation(rot, q, atol=0)
    np.testing.assert_array_equal(values, v)


def one_sided(path, at, what, h=1e-7):
    if what == "rate":
        f = lambda x: path.rates(x)  # noqa: E731
        return f(at - h), f(at + h)
    f = lambda x: path.rates(x)  # noqa: E731  (angular acceleration from the rates' slopes)
    return (f(at - h) - f(at - 2 * h)) / h, (f(at + 2 * h) - f(at + h)) / h


def jumps_at_keys(path, keys, h=1e-5):
    """The jumps of the rate and of the acceleration (from one-sided
    differences of the rates ``h`` apart) across each key."""
    left, right = one_sided(path, keys, "rate")
    rate = np.linalg.norm(left - right, axis=1)
    left, right = one_sided(path, keys, "acceleration", h=h)
    return rate, np.linalg.norm(left - right, axis=1)


def test_one_sided_differences_see_an_acceleration_jump():
    """The tool the continuity checks use: a real jump stays as h shrinks,
    a difference error shrinks with it."""
    t, q, _ = path_keys(6, 2)
    squad, spline = Keyframes(t, q, method="squad"), Keyframes(t, q, method="spline")
    coarse, fine = jumps_at_keys(squad, t[1:-1], 1e-4)[1], jumps_at_keys(squad, t[1:-1], 1e-5)[1]
    assert np.all(fine > 0.5 * coarse) and np.all(fine > 1e-2)
    coarse, fine = jumps_at_keys(spline, t[1:-1], 1e-4)[1], jumps_at_keys(spline, t[1:-1], 1e-5)[1]
    assert np.all(fine < 0.2 * coarse + 1e-6)


@pytest.mark.parametrize("uneven", [False, True])
def test_squad_is_c1_and_spline_c2_at_the_keys_and_slerp_is_not(uneven):
    t, q, _ = path_keys(10, 11)
    if not uneven:
        t = np.arange(10.0)
    inner = t[1:-1]
    paths = {method: Keyframes(t, q, method=method) for method in METHODS}
    jumps = {method: jumps_at_keys(paths[method], inner) for method in METHODS}
    # The rate of piecewise slerp jumps at every key: the check is able to fail.
    assert np.all(jumps["slerp"][0] > 1e-2) and np.all(jumps["nlerp"][0] > 1e-2)
    assert paths["slerp"].corners().tolist() == list(range(1, 9))
    assert np.all(jumps["spline"][0] < 1e-5)
    finer = jumps_at_keys(paths["spline"], inner, h=1e-6)[1]  # C2: the acceleration's jump is the differences' error
    assert np.all(finer < 0.2 * jumps["spline"][1] + 1e-6)
    assert paths["spline"].corners().size == 0
    # squad is C1 but its acceleration jumps, except at the corner that
    # these very uneven times (1.82 then 0.135) make at key 2, which
    # corners() reports and numpy-quaternion's squad has too.
    corners = paths["squad"].corners().tolist()
    assert corners == ([2] if uneven else [])
    smooth = np.setdiff1d(np.arange(8), np.array(corners, dtype=int) - 1)
    assert np.all(jumps["squad"][0][smooth] < 2e-5)
    assert np.all(jumps["squad"][0][np.array(corners, dtype=int) - 1] > 1)
    assert np.max(jumps["squad"][1][smooth]) > 1e-2
    if uneven:
        # numpy-quaternion's squad turns the same corner: its one-sided rates differ the same way.
        near = t[2] + np.array([-2e-6, -1e-6, 1e-6, 2e-6])
        theirs = npq.as_float_array(npq.squad(npq.unflip_rotors(npq.as_quat_array(q)), t, near))
        assert_same_rotation(paths["squad"].rotations(near), theirs, atol=1e-12)
        speed = [quatcli.distance(theirs[k], theirs[k + 1], degrees=False) / 1e-6 for k in (0, 2)]
        left, right = one_sided(paths["squad"], t[2:3], "rate")
        np.testing.assert_allclose(speed, [np.linalg.norm(left), np.linalg.norm(right)], rtol=1e-3)


@pytest.mark.parametrize("method", METHODS)
def test_two_keys_are_slerp_for_every_method_but_nlerp(method):
    q = np.array([[1.0, 0, 0, 0], quatcli.quat_from_axis_angle([1, 2, 3], 150)])
    s = np.linspace(0.0, 2.0, 9)
    path = Keyframes([0.0, 2.0], q, [[0.0], [4.0]], method=method)
    rot, values = path.sample(s)
    expected = quatcli.nlerp(q[0], q[1], s / 2) if method == "nlerp" else quatcli.slerp(q[0], q[1], s / 2)
    assert_same_rotation(rot, expected, atol=1e-15)
    np.testing.assert_allclose(values[:, 0], 2 * s, atol=1e-15)
    if method != "nlerp":
        np.testing.assert_allclose(np.rad2deg(path.rates(s)), np.tile(quatcli.rotvec_from_quat(q[1]) / 2, (9, 1)),
                                   atol=1e-12)


def test_nlerp_is_slerps_path_at_another_speed():
    """Same great circle, ends and midpoint as slerp; faster in the middle."""
    a, b = quatcli.identity(), quatcli.quat_from_axis_angle([0, 0, 1], 120)
    s = np.linspace(0, 1, 11)
    angles = quatcli.rotvec_from_quat(quatcli.nlerp(a, b, s))[:, 2]
    assert angles[0] == 0 and np.isclose(angles[-1], 120) and np.isclose(angles[5], 60)
    speed = np.diff(angles)
    assert speed[5] > speed[0] * 1.2
    np.testing.assert_allclose(quatcli.rotvec_from_quat(quatcli.nlerp(a, b, s))[:, :2], 0, atol=1e-14)


def test_sampling_outside_the_keys_holds_and_stops():
    t, q, _ = path_keys(5, 2)
    path = Keyframes(t, q, [[1.0]] * 5, method="spline")
    rot = path.rotations([t[0] - 5, t[-1] + 5])
    assert_same_rotation(rot, q[[0, -1]], atol=0)
    np.testing.assert_array_equal(path.rates([t[0] - 5, t[-1] + 5]), 0)
    with pytest.raises(ValueError, match="outside"):
        quatcli.interpolate_keyframes(t, q, [t[-1] + 1], method="squad")


def test_block_tridiagonal_solver_matches_a_dense_solve():
    rng = np.random.default_rng(5)
    for n in (1, 2, 3, 8, 33, 100):
        lower, upper = rng.normal(size=(n, 3, 3)), rng.normal(size=(n, 3, 3))
        diag = rng.normal(size=(n, 3, 3)) + 8 * np.identity(3)
        rhs = rng.normal(size=(n, 3, 2))
        dense = np.zeros((3 * n, 3 * n))
        for i in range(n):
            dense[3 * i:3 * i + 3, 3 * i:3 * i + 3] = diag[i]
            if i:
                dense[3 * i:3 * i + 3, 3 * i - 3:3 * i] = lower[i]
            if i < n - 1:
                dense[3 * i:3 * i + 3, 3 * i + 3:3 * i + 6] = upper[i]
        expected = np.linalg.solve(dense, rhs.reshape(3 * n, 2)).reshape(n, 3, 2)
        np.testing.assert_allclose(solve_block_tridiagonal(lower, diag, upper, rhs), expected, atol=1e-12)


def test_api_rule_for_the_new_functions():
    with pytest.raises(ValueError, match="method"):
        Keyframes([0, 1], [[1.0, 0, 0, 0]] * 2, method="bezier")
    with pytest.raises(ValueError, match="increase strictly"):
        Keyframes([0, 0], [[1.0, 0, 0, 0]] * 2, method="spline")
    with pytest.raises(ValueError, match="zero"):
        quatcli.nlerp([0.0, 0, 0, 0], [1.0, 0, 0, 0], 0.5)
    out = quatcli.interpolate_keyframes([0, 1], [[0.0, 0, 0, 2], [0.0, 0, 0, -1]], [0.5], method="squad")
    np.testing.assert_allclose(out, [[0.0, 0, 0, 1]])


# The command line ---------------------------------------------------------


def rows(text):
    """The numbers of CSV output under its header line."""
    return numbers(text.split("\n", 1)[1])


def keyframe_csv(t, q, pos, label=True):
    lines = ["t,x,y,z,qx,qy,qz,qw" + (",shot" if label else "")]
    for i in range(len(t)):
        row = [repr(float(t[i])), *map(repr, pos[i].tolist()), *map(repr, q[i, [1, 2, 3, 0]].tolist())]
        lines.append(",".join(row + ([f"s{i // 4}"] if label else [])))
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("method", METHODS)
def test_cli_method_columns_and_body_rates_against_the_oracles(method):
    t, q, r = path_keys(12, 21)
    pos = np.random.default_rng(2).normal(size=(12, 3)) * 10
    result = run("slerp", "--step", "0.25", "--method", method, "--rates", "body", "--radians",
                 "--precision", "exact", input=keyframe_csv(t, q, pos))
    assert result.exit_code == 0, result.stderr
    lines = result.stdout.splitlines()
    # Read as x,y,z,w by the names; written in quatcli's own w,x,y,z, in the rotation's place;
    # rates after it, per second (SPEC §11).
    assert lines[0] == "t,x,y,z,qw,qx,qy,qz,wx[rad/s],wy[rad/s],wz[rad/s],shot"
    got = np.column_stack([named(result.stdout, "t"), named(result.stdout, "qw,qx,qy,qz"),
                           named(result.stdout, "wx[rad/s],wy[rad/s],wz[rad/s]"), named(result.stdout, "x,y,z")])
    s = got[:, 0]
    np.testing.assert_allclose(s, t[0] + 0.25 * np.arange(len(s)), atol=1e-12)
    assert s[-1] <= t[-1] < s[-1] + 0.25
    rot = got[:, 1:5]
    if method == "spline":
        spline = RotationSpline(t, r)
        assert_same_rotation(rot, spline(s).as_quat(scalar_first=True), atol=1e-9)
        np.testing.assert_allclose(got[:, 5:8], spline(s, 1), atol=1e-9)
        np.testing.assert_allclose(got[:, 8:11], CubicSpline(t, pos, bc_type="natural")(s), atol=1e-9)
    elif method == "squad":
        theirs = npq.squad(npq.unflip_rotors(npq.as_quat_array(q)), t, s)
        assert_same_rotation(rot, npq.as_float_array(theirs), atol=1e-9)
    else:
        np.testing.assert_allclose(got[:, 8:11], np.stack([np.interp(s, t, pos[:, j]) for j in range(3)], 1),
                                   atol=1e-9)
    shots = [line.rsplit(",", 1)[1] for line in lines[1:]]
    assert shots == [f"s{(np.searchsorted(t, x, side='right') - 1) // 4}" for x in s]


def test_cli_world_rates_in_degrees():
    t, q, r = path_keys(8, 5)
    out = run("slerp", "--fps", "10", "--method", "spline", "--rates", "world", "--precision", "exact",
              input=keyframe_csv(t, q, np.zeros((8, 3)), label=False))
    assert out.exit_code == 0, out.stderr
    assert out.stdout.splitlines()[0] == "t,x,y,z,qw,qx,qy,qz,wx[deg/s],wy[deg/s],wz[deg/s]"
    s = named(out.stdout, "t")[:, 0]
    spline = RotationSpline(t, r)
    np.testing.assert_allclose(named(out.stdout, "wx[deg/s],wy[deg/s],wz[deg/s]"),
                               np.rad2deg(spline(s).apply(spline(s, 1))), atol=1e-7)


def test_cli_between_two_rotations_squad_and_spline_are_slerp():
    outs = {m: numbers(run("slerp", "identity", "aa:1,2,3,150", "--steps", "7", "--method", m,
                           "--precision", "exact").stdout) for m in METHODS}
    np.testing.assert_array_equal(outs["squad"], outs["slerp"])
    np.testing.assert_array_equal(outs["spline"], outs["slerp"])
    assert not np.array_equal(outs["nlerp"], outs["slerp"])
    np.testing.assert_allclose(outs["nlerp"][[0, 3, 6]], outs["slerp"][[0, 3, 6]], atol=1e-15)


def test_cli_long_is_slerps_alone():
    result = run("slerp", "identity", "z:90", "--t", "0.5", "--long", "--method", "squad")
    assert result.exit_code == 2 and "--long" in result.stderr and "squad" in result.stderr


@pytest.mark.parametrize("method", ["squad", "spline"])
def test_cli_neighbours_180_apart_still_warn(method):
    text = "t,qw,qx,qy,qz\n0,1,0,0,0\n1,0,0,0,1\n2,0,1,0,0\n"
    result = run("slerp", "--fps", "2", "--method", method, input=text)
    assert result.exit_code == 0
    assert "180° apart" in result.stderr and "lines 2–3" in result.stderr


@pytest.mark.parametrize("method", ["squad", "spline"])
def test_cli_a_bad_row_stops_after_the_good_samples(method):
    text = "t,x,qw,qx,qy,qz\n0,0,1,0,0,0\n1,1,1,0,0,0\n2,2,1,0,0,0\n3,oops,1,0,0,0\n4,4,1,0,0,0\n"
    result = run("slerp", "--fps", "1", "--method", method, input=text)
    assert result.exit_code == 1 and "line 5" in result.stderr
    np.testing.assert_array_equal(rows(result.stdout)[:, 0], [0, 1, 2])
    skipped = run("slerp", "--fps", "1", "--method", method, "--on-error", "skip", input=text)
    assert skipped.exit_code == 0
    np.testing.assert_array_equal(rows(skipped.stdout)[:, 0], [0, 1, 2, 3, 4])


def test_cli_names_the_keyframe_where_squad_has_a_corner():
    t, q, _ = path_keys(10, 11)  # the corner at key 2 of the continuity test above
    text = keyframe_csv(t, q, np.zeros((10, 3)))
    squad = run("slerp", "--fps", "10", "--method", "squad", input=text)
    assert squad.exit_code == 0
    assert "line 4: squad's angular rate jumps" in squad.stderr and squad.stderr.count("warning") == 1
    assert run("slerp", "--fps", "10", "--method", "spline", input=text).stderr == ""


@pytest.mark.parametrize("method", METHODS)
def test_workers_write_what_one_process_writes(method, tmp_path):
    """Long grids are computed and rendered by worker processes: the same
    bytes on stdout and the same warnings, in the same order (keys that pass
    near gimbal lock make warnings in many blocks)."""
    import os
    import subprocess
    import sys

    t = np.arange(6.0) * 10
    q = quatcli.quat_from_euler([[0, 0, 0], [40, 89.9, 0], [80, 0, 10], [120, -89.95, 0], [160, 10, 0], [0, 0, 0]])
    path = tmp_path / "keys.csv"
    path.write_text(keyframe_csv(t, q, np.arange(18.0).reshape(6, 3)))
    outs = []
    for workers in ("1", "2"):
        outs.append(subprocess.run([sys.executable, "-m", "quatcli", "slerp", "--fps", "2000", "--method", method,
                                    "--to", "euler", "--rates", "world", str(path)], capture_output=True,
                                   env={**os.environ, "QUATCLI_WORKERS": workers}, timeout=120))
    assert outs[0].returncode == outs[1].returncode == 0
    assert outs[0].stdout.count(b"\n") == 50 * 2000 + 2
    assert outs[0].stdout == outs[1].stdout
    assert outs[0].stderr == outs[1].stderr and b"gimbal" in outs[0].stderr


@pytest.mark.parametrize("method", METHODS)
def test_keys_read_a_few_at_a_time_give_the_same_samples(method, monkeypatch):
    """slerp and nlerp stream the keys chunk by chunk (a segment spans two
    chunks at each seam); squad and spline join the chunks first."""
    import quatcli.io.reader

    t, q, _ = path_keys(20, 9)
    text = keyframe_csv(t, q, np.random.default_rng(1).normal(size=(20, 3)))
    args = ("slerp", "--step", "0.1", "--method", method, "--rates", "world", "--precision", "exact")
    whole = ok(*args, input=text).stdout
    monkeypatch.setattr(quatcli.io.reader.RowReader.__init__, "__kwdefaults__",
                        {**quatcli.io.reader.RowReader.__init__.__kwdefaults__, "chunk_rows": 3, "line_buffered": False})
    assert ok(*args, input=text).stdout == whole


@pytest.mark.parametrize("method", ["squad", "spline"])
def test_start_end_and_hold_for_the_smooth_methods(method):
    t, q, _ = path_keys(6, 3)
    text = keyframe_csv(t, q, np.zeros((6, 3)), label=False)
    text_out = ok("slerp", "--step", "0.5", "--method", method, "--start", repr(float(t[0] - 1)), "--end",
                  repr(float(t[-1] + 1)), "--extrapolate", "hold", "--rates", "body", "--precision", "exact",
                  input=text).stdout
    s = named(text_out, "t")[:, 0]
    before, after = s < t[0], s > t[-1]
    assert before.sum() == 2 and after.sum() >= 1
    assert_same_rotation(named(text_out, "qw,qx,qy,qz")[before], np.repeat(q[:1], 2, axis=0), atol=0)
    np.testing.assert_array_equal(named(text_out, "wx[deg/s],wy[deg/s],wz[deg/s]")[before | after], 0)
    refused = run("slerp", "--step", "0.5", "--method", method, "--end", repr(float(t[-1] + 1)), input=text)
    assert refused.exit_code == 1 and "--extrapolate hold" in refused.stderr


def test_a_grid_from_tum_stamps_writes_them_with_their_microseconds():
    """TUM's epoch seconds have 16 digits (1305031102.213354): the grid's
    times are the decimals a user means, not 1305031103.9133542."""
    text = ("# timestamp tx ty tz qx qy qz qw\n1305031102.213354 0 0 0 0 0 0 1\n"
            "1305031103.913354 1 0 0 0 0 0.7071068 0.7071068\n")
    lines = ok("slerp", "--fps", "100", "--method", "spline", input=text).stdout.splitlines()[1:]
    times = [line.split(" ")[0] for line in lines]
    assert len(times) == 171 and times[0] == "1305031102.213354" and times[-1] == "1305031103.913354"
    assert all(len(t.partition(".")[2]) <= 6 for t in times)
    assert len(set(times)) == len(times)


@pytest.mark.parametrize("call", ["sample", "rotations", "values_at", "rates"])
def test_nan_or_two_dimensional_query_times_raise(call):
    # SPEC §7: a NaN parameter raises, and no array is flattened silently (issue 21, item 5).
    path = Keyframes([0.0, 1.0, 2.0], Rotation.random(3, random_state=9).as_quat(scalar_first=True), method="spline")
    with pytest.raises(ValueError, match="finite query times"):
        getattr(path, call)([0.5, np.nan])
    with pytest.raises(ValueError, match=r"shape \(M,\), got \(2, 2\)"):
        getattr(path, call)([[0.5, 1.0], [1.5, 2.0]])
