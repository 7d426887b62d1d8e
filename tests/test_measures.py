"""Series and measures (issue 12): compose --cumulative/--delta, distance,
mean, align, random, against scipy's Rotation on random inputs, and a
statistical test of uniformity that a biased sampler would fail."""

import warnings

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy import stats
from scipy.spatial.transform import Rotation

import quatcli as qc
from tests.cli_helpers import numbers, ok, process, run
from tests.rotations import assert_same_rotation, random_quats


def rows(q, header="qw,qx,qy,qz", extra=None):
    lines = [header]
    for i, row in enumerate(q):
        cells = [repr(float(v)) for v in row]
        if extra is not None:
            cells.append(repr(float(extra[i])))
        lines.append(",".join(cells))
    return "\n".join(lines) + "\n"


def body(text):
    return numbers(text.split("\n", 1)[1])


# --- API against scipy ------------------------------------------------------------

@given(st.integers(0, 10_000), st.booleans())
def test_mean_is_scipys_rotation_mean(seed, weighted):
    q = random_quats(50, seed=seed)
    w = np.random.default_rng(seed).uniform(0.1, 3, 50) if weighted else None
    ours = qc.mean(q, w)
    theirs = Rotation.from_quat(q, scalar_first=True).mean(weights=w).as_quat(scalar_first=True)
    assert_same_rotation(ours, theirs, atol=1e-12)


def test_mean_of_a_tight_cluster_near_180_and_one_rotation():
    base = Rotation.from_rotvec([0, 0, np.pi - 1e-6])
    cluster = (Rotation.from_rotvec(np.random.default_rng(1).normal(size=(20, 3)) * 1e-3) * base)
    q = cluster.as_quat(scalar_first=True) * np.random.default_rng(2).choice([-1, 1], size=(20, 1))  # signs mixed
    assert_same_rotation(qc.mean(q), cluster.mean().as_quat(scalar_first=True), atol=1e-12)
    assert_same_rotation(qc.mean(q[:1]), q[0], atol=1e-15)


@given(st.integers(0, 10_000), st.booleans())
def test_align_is_scipys_align_vectors(seed, weighted):
    rng = np.random.default_rng(seed)
    u = rng.normal(size=(30, 3))
    truth = Rotation.random(random_state=seed)
    v = truth.apply(u) + 0.05 * rng.normal(size=(30, 3))
    w = rng.uniform(0.1, 2, 30) if weighted else None
    q, rmsd, unique = qc.align(u, v, w)
    rot, rssd = Rotation.align_vectors(v, u, weights=w)
    assert unique
    assert_same_rotation(q, rot.as_quat(scalar_first=True), atol=1e-12)
    assert rmsd == pytest.approx(rssd / np.sqrt(np.sum(w) if weighted else 30), rel=1e-9)


def test_align_says_when_vectors_do_not_fix_the_rotation():
    _, _, unique = qc.align([[1, 0, 0], [2, 0, 0]], [[0, 1, 0], [0, 3, 0]])
    assert not unique
    _, rmsd, unique = qc.align([[1, 0, 0], [0, 1, 0]], [[0, 1, 0], [-1, 0, 0]])
    assert unique and rmsd < 1e-15


@given(st.integers(0, 10_000), st.booleans())
def test_cumulative_undoes_delta_and_matches_the_product(seed, body_axes):
    q = random_quats(40, seed=seed)
    c = qc.cumulative(q, body=body_axes)
    assert_same_rotation(qc.delta(c, body=body_axes), q, atol=1e-13)
    assert_same_rotation(qc.cumulative(qc.delta(q, body=body_axes), body=body_axes), q, atol=1e-13)
    r = Rotation.from_quat(q, scalar_first=True)
    product = r[0]
    for k in range(1, 40):
        product = product * r[k] if body_axes else r[k] * product
    assert_same_rotation(c[-1], product.as_quat(scalar_first=True), atol=1e-13)
    # In chunks, carried across: the same series.
    first = qc.cumulative(q[:17], body=body_axes)
    rest = qc.cumulative(q[17:], body=body_axes, previous=first[-1])
    assert_same_rotation(np.concatenate([first, rest]), c, atol=1e-13)


def test_random_is_uniform_on_so3():
    # The rotation angle of a uniform rotation has density (1 − cos θ)/π on [0, π],
    # CDF (θ − sin θ)/π: a sampler that is uniform in (angle, axis), or in Euler angles, fails this.
    q = qc.random(20000, seed=5)
    theta = qc.angle(q, degrees=False)
    assert stats.kstest(theta, lambda t: (t - np.sin(t)) / np.pi).pvalue > 1e-3
    biased = Rotation.from_rotvec(qc.random(20000, seed=6)[:, 1:] / np.linalg.norm(qc.random(20000, seed=6)[:, 1:],
                                  axis=1, keepdims=True) * np.random.default_rng(7).uniform(0, np.pi, (20000, 1)))
    assert stats.kstest(biased.magnitude(), lambda t: (t - np.sin(t)) / np.pi).pvalue < 1e-6
    # The axis is uniform on the sphere: each coordinate of it is uniform on [-1, 1].
    axis = q[:, 1:] / np.linalg.norm(q[:, 1:], axis=1, keepdims=True)
    assert stats.kstest(axis[:, 2], "uniform", args=(-1, 2)).pvalue > 1e-3


def test_random_is_reproducible_and_prefix_stable():
    np.testing.assert_array_equal(qc.random(5, seed=3), qc.random(5, seed=3))
    assert (qc.random(5, seed=3)[:, 0] >= 0).all()
    a = numbers(ok("random", "-n", "5", "--seed", "9", "--precision", "exact").stdout)
    b = numbers(ok("random", "-n", "70000", "--seed", "9", "--precision", "exact").stdout)
    np.testing.assert_array_equal(a, b[:5])
    assert len(b) == 70000


# --- the commands ---------------------------------------------------------------------

def test_compose_cumulative_and_delta_on_rows_round_trip():
    q = random_quats(300, seed=10)
    cum = ok("compose", "--cumulative", "--precision", "exact", input=rows(q)).stdout
    assert_same_rotation(body(cum), qc.cumulative(q), atol=1e-13)
    back = ok("compose", "--delta", "--precision", "exact", input=cum).stdout
    assert_same_rotation(body(back), q, atol=1e-12)
    bodies = ok("compose", "--cumulative", "--body", input=rows(q)).stdout
    assert_same_rotation(body(bodies), qc.cumulative(q, body=True), atol=1e-8)
    assert run("compose", "--cumulative", "--delta", input=rows(q)).exit_code == 2


def test_compose_cumulative_across_many_blocks():
    q = random_quats(5000, seed=11)
    code = ("import sys, quatcli.io.reader as s; s.RowReader.BLOCK_BYTES = 8192; "
            "from quatcli.cli import main; main(sys.argv[1:])")
    import subprocess
    import sys
    out = subprocess.run([sys.executable, "-c", code, "compose", "--cumulative", "--precision", "exact"],
                         input=rows(q).encode(), capture_output=True, timeout=120)
    assert out.returncode == 0
    assert_same_rotation(body(out.stdout.decode()), qc.cumulative(q), atol=1e-12)


def test_distance_of_two_arguments_and_the_relative_rotation():
    out = ok("distance", "aa:0,0,1,90", "e:ZYX:80,0,0", "--to", "rotvec", "--header").stdout
    assert out == "angle,rx,ry,rz\n10,0,0,-10\n"
    assert ok("distance", "q:1,0,0,0", "q:-1,0,0,0").stdout == "0\n"
    assert ok("distance", "identity", "aa:1,0,0,1", "--radians").stdout == "1\n"


def test_distance_against_a_file_row_by_row_matches_scipy(tmp_path):
    truth = Rotation.random(500, random_state=12)
    est = Rotation.from_rotvec(np.random.default_rng(13).normal(size=(500, 3)) * 0.02) * truth
    t = np.arange(500) * 0.01
    path = tmp_path / "truth.csv"
    path.write_text(rows(np.column_stack((t, truth.as_quat(scalar_first=True))), "time,qw,qx,qy,qz"))
    estimate = rows(np.column_stack((t, est.as_quat(scalar_first=True))), "time,qw,qx,qy,qz")
    expected = np.degrees((est * truth.inv()).magnitude())
    out = ok("distance", "--against", str(path), "--precision", "exact", input=estimate).stdout.splitlines()
    assert out[0] == "time,angle"
    got = numbers("\n".join(out[1:]))
    np.testing.assert_array_equal(got[:, 0], t)
    np.testing.assert_allclose(got[:, 1], expected, atol=1e-10)
    summary = ok("distance", "--against", str(path), "--summary", "--precision", "exact", input=estimate).stdout
    head, values = summary.splitlines()
    assert head == "n,mean,rms,median,p95,min,max,std,max_line"
    v = [float(x) for x in values.split(",")]
    assert v[0] == 500 and v[8] == np.argmax(expected) + 2
    # evo's statistics (evo.core.metrics: np.std, the population's).
    np.testing.assert_allclose(v[1:8], [expected.mean(), np.sqrt(np.mean(expected ** 2)), np.median(expected),
                                        np.percentile(expected, 95), expected.min(), expected.max(),
                                        np.std(expected)], rtol=1e-10)


def test_distance_against_needs_the_same_count(tmp_path):
    path = tmp_path / "truth.csv"
    path.write_text(rows(random_quats(3, seed=14)))
    short = run("distance", "--against", str(path), input=rows(random_quats(5, seed=15)))
    # The whole chunk fails before any row is written: no header alone either (SPEC §19).
    assert short.exit_code == 1 and "fewer rows" in short.stderr and short.stdout == ""
    long = run("distance", "--against", str(path), input=rows(random_quats(2, seed=16)))
    assert long.exit_code == 1 and "1 more row" in long.stderr


def test_distance_match_time_pairs_by_nearest_time_and_counts_the_unmatched(tmp_path):
    truth = Rotation.random(100, random_state=17)
    t = np.arange(100) * 0.1
    path = tmp_path / "truth.csv"
    path.write_text(rows(np.column_stack((t, truth.as_quat(scalar_first=True))), "t,qw,qx,qy,qz"))
    # The estimate runs at another rate, slightly late; its last rows run past the truth.
    te = np.arange(0, 11, 0.25) + 0.004
    est = Rotation.from_rotvec(np.random.default_rng(18).normal(size=(len(te), 3)) * 0.01)
    estimate = rows(np.column_stack((te, est.as_quat(scalar_first=True))), "t,qw,qx,qy,qz")
    result = ok("distance", "--against", str(path), "--match-time", "0.01", "--precision", "exact", input=estimate)
    got = numbers(result.stdout.split("\n", 1)[1])
    nearest = np.rint(te / 0.1).astype(int)
    matched = (np.abs(te - nearest * 0.1) <= 0.01) & (nearest < 100)
    np.testing.assert_array_equal(got[:, 0], te[matched])
    expected = np.degrees((est[matched] * truth[nearest[matched]].inv()).magnitude())
    np.testing.assert_allclose(got[:, 1], expected, atol=1e-10)
    unmatched = int((~matched).sum())
    assert f"{unmatched - 5:,} more rows had no partner in time" in result.stderr


def test_mean_command_matches_scipy_with_weights():
    q = random_quats(200, seed=19)
    w = np.random.default_rng(20).uniform(0, 2, 200)
    out = ok("mean", "--weights", "w8", "--precision", "exact", input=rows(q, "qw,qx,qy,qz,w8", w)).stdout
    head, line = out.splitlines()
    assert head == "qw,qx,qy,qz,n,rms,max"
    got = numbers(line)[0]
    ref = Rotation.from_quat(q, scalar_first=True).mean(weights=w)
    assert_same_rotation(got[:4], ref.as_quat(scalar_first=True), atol=1e-12)
    angles = np.degrees((Rotation.from_quat(q, scalar_first=True) * ref.inv()).magnitude())
    assert got[4] == 200
    np.testing.assert_allclose(got[5:], [np.sqrt(np.mean(angles ** 2)), angles.max()], rtol=1e-10)


def test_mean_of_nothing_is_an_error_and_bad_weights_are_bad_rows():
    assert run("mean", input="qw,qx,qy,qz\n").exit_code == 1
    bad = run("mean", "--weights", "w8", "--on-error", "skip", input="qw,qx,qy,qz,w8\n1,0,0,0,1\n1,0,0,0,-1\n")
    assert bad.exit_code == 0 and "line 3: a weight must be finite and not negative" in bad.stderr


def test_align_command_matches_scipy_and_warns_when_not_unique():
    rng = np.random.default_rng(21)
    u = rng.normal(size=(100, 3))
    truth = Rotation.random(random_state=22)
    v = truth.apply(u) + 0.01 * rng.normal(size=(100, 3))
    w = rng.uniform(0.5, 1.5, 100)
    text = "ux,uy,uz,vx,vy,vz,weight\n" + "".join(",".join(map(repr, [*a, *b, c])) + "\n"
                                                for a, b, c in zip(u.tolist(), v.tolist(), w.tolist()))
    head, line = ok("align", "--precision", "exact", input=text).stdout.splitlines()
    assert head == "qw,qx,qy,qz,n,rmsd"
    got = numbers(line)[0]
    rot, rssd = Rotation.align_vectors(v, u, weights=w)
    assert_same_rotation(got[:4], rot.as_quat(scalar_first=True), atol=1e-12)
    assert got[4] == 100 and got[5] == pytest.approx(rssd / np.sqrt(w.sum()), rel=1e-9)
    bare = ok("align", "--no-header", input="1 0 0 0 1 0\n0 1 0 -1 0 0\n").stdout
    np.testing.assert_allclose(numbers(bare)[0, :4], [np.sqrt(0.5), 0, 0, np.sqrt(0.5)], atol=1e-9)
    parallel = ok("align", input="ux,uy,uz,vx,vy,vz\n1,0,0,0,1,0\n2,0,0,0,2,0\n")
    assert "do not fix the rotation" in parallel.stderr


def test_random_in_every_representation_and_format():
    for to in ("quat", "matrix", "euler", "rotvec", "axis-angle"):
        assert len(ok("random", "-n", "4", "--seed", "2", "--to", to).stdout.splitlines()) == 4
    import json
    assert len(json.loads(ok("random", "-n", "3", "--format", "json").stdout)) == 3
    assert process("random", "-n", "0").stdout == b""


@given(st.integers(0, 10_000), st.integers(1, 4))
def test_align_with_one_direction_is_the_smallest_turn_as_scipy_gives(seed, copies):
    # One pair (or several along one direction) leaves a turn about it free: scipy returns the smallest.
    rng = np.random.default_rng(seed)
    u, v = rng.normal(size=3), rng.normal(size=3)
    scales = rng.uniform(0.5, 2, size=(copies, 1))
    q, rmsd, unique = qc.align(u * scales, v * scales)
    assert not unique
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ref, _ = Rotation.align_vectors(v[None], u[None])
    assert qc.distance(q, ref.as_quat(scalar_first=True)) < 1e-9
    smallest = np.degrees(np.arccos(np.clip(u @ v / np.linalg.norm(u) / np.linalg.norm(v), -1, 1)))
    assert abs(qc.angle(q) - smallest) < 1e-9


def test_align_with_opposite_vectors_is_half_a_turn():
    q, _, unique = qc.align([[1.0, 2, 3]], [[-2.0, -4, -6]])
    assert not unique and abs(qc.angle(q) - 180) < 1e-12
    np.testing.assert_allclose(qc.rotate_points(q, [1.0, 2, 3]), [-1, -2, -3], atol=1e-12)


def test_match_time_with_no_partner_is_an_error_naming_both_spans_and_time_offset_moves_the_rows(tmp_path):
    # SPEC §12: no pair at all (ns against s, a clock offset) is exit 1 with both files' time ranges.
    truth = tmp_path / "truth.csv"
    truth.write_text("t,qw,qx,qy,qz\n1000,1,0,0,0\n2000,0,0,0,1\n")
    rows = "t,qw,qx,qy,qz\n1,1,0,0,0\n1001,0,0,0,1\n"
    none = run("distance", "--against", str(truth), "--match-time", "0.1", input="t,qw,qx,qy,qz\n1,1,0,0,0\n2,1,0,0,0\n")
    assert none.exit_code == 1 and "[1, 2] s (read in s)" in none.stderr and "[1000, 2000] s" in none.stderr
    moved = ok("distance", "--against", str(truth), "--match-time", "0.1", "--time-offset", "999", input=rows).stdout
    np.testing.assert_allclose(numbers(moved.split("\n", 1)[1]), [[1, 0], [1001, 0]], atol=1e-9)  # 1001 + 999 s: row 3 of truth
    assert run("distance", "--against", str(truth), "--time-offset", "1", input=rows).exit_code == 2
