"""The core of evo's pose metrics (SPEC §16): each relation's error against
plain 4×4 algebra, and Umeyama's similarity against Horn's closed-form
quaternion solution (an independent method with the same optimum), evo's
own ``umeyama_alignment`` where evo is installed, and inputs chosen to
break it."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from quatcli.core.alignment import DegenerateAlignment, origin_alignment, umeyama
from quatcli.core.pose_errors import absolute_errors, path_pairs, relative_errors


def poses(n, seed):
    rng = np.random.default_rng(seed)
    r = Rotation.random(n, random_state=seed)
    t = rng.normal(size=(n, 3)) * 3
    return r, t


def matrices(r, t):
    m = np.tile(np.eye(4), (len(t), 1, 1))
    m[:, :3, :3] = r.as_matrix()
    m[:, :3, 3] = t
    return m


def wxyz(r):
    return r.as_quat(scalar_first=True)


RELATIONS = ("angle", "trans", "full", "rot", "point")


def test_absolute_errors_are_the_norms_of_b_inverse_a():
    ra, ta = poses(50, 1)
    rb, tb = poses(50, 2)
    A, B = matrices(ra, ta), matrices(rb, tb)
    E = np.linalg.inv(B) @ A  # evo's ape_base(est, ref)
    got = absolute_errors(wxyz(ra), ta, wxyz(rb), tb, RELATIONS)
    np.testing.assert_allclose(got["angle"], Rotation.from_matrix(E[:, :3, :3]).magnitude(), atol=1e-12)
    np.testing.assert_allclose(got["trans"], np.linalg.norm(tb - ta, axis=1), atol=1e-12)
    np.testing.assert_allclose(got["full"], np.linalg.norm(E - np.eye(4), axis=(1, 2)), atol=1e-12)
    np.testing.assert_allclose(got["rot"], np.linalg.norm(E[:, :3, :3] - np.eye(3), axis=(1, 2)), atol=1e-12)
    np.testing.assert_allclose(got["point"], got["trans"])


@pytest.mark.parametrize("delta", [1, 3])
def test_relative_errors_are_the_norms_of_the_motions_error(delta):
    ra, ta = poses(40, 3)
    rb, tb = poses(40, 4)
    A, B = matrices(ra, ta), matrices(rb, tb)
    i = np.arange(0, 40 - delta)
    j = i + delta
    Q = np.linalg.inv(A[i]) @ A[j]
    P = np.linalg.inv(B[i]) @ B[j]
    E = np.linalg.inv(Q) @ P  # evo's rpe_base
    got = relative_errors(wxyz(ra), ta, wxyz(rb), tb, i, j, RELATIONS, block=7)  # blocks of 7 pairs
    np.testing.assert_allclose(got["angle"], Rotation.from_matrix(E[:, :3, :3]).magnitude(), atol=1e-12)
    np.testing.assert_allclose(got["trans"], np.linalg.norm(E[:, :3, 3], axis=1), atol=1e-12)
    np.testing.assert_allclose(got["full"], np.linalg.norm(E - np.eye(4), axis=(1, 2)), atol=1e-12)
    np.testing.assert_allclose(got["rot"], np.linalg.norm(E[:, :3, :3] - np.eye(3), axis=(1, 2)), atol=1e-12)
    moved = np.abs(np.linalg.norm(ta[j] - ta[i], axis=1) - np.linalg.norm(tb[j] - tb[i], axis=1))
    np.testing.assert_allclose(got["point"], moved, atol=1e-12)


def test_path_pairs_are_evos_filter_pairs_by_path():
    rng = np.random.default_rng(5)
    p = np.cumsum(rng.uniform(0, 0.1, size=(300, 3)), axis=0)

    def evo_consecutive(positions, delta):  # evo 1.38 filter_pairs_by_path, all_pairs=False
        ids, path = [0], 0.0
        for k in range(1, len(positions)):
            path += float(np.linalg.norm(positions[k] - positions[k - 1]))
            if path >= delta:
                ids.append(k)
                path = 0.0
        return list(zip(ids, ids[1:]))

    def evo_all(positions, delta, tol):
        d = np.concatenate(([0], np.cumsum(np.linalg.norm(positions[:-1] - positions[1:], axis=1))))
        out = []
        for k in range(d.size - 1):
            here = d[k + 1:] - d[k]
            c = int(np.argmin(np.abs(here - delta)))
            if np.abs(here[c] - delta) <= tol:
                out.append((k, c + k + 1))
        return out

    for delta in (0.3, 1.0, 2.5):
        i, j = path_pairs(p, delta)
        assert list(zip(i.tolist(), j.tolist())) == evo_consecutive(p, delta)
        i, j = path_pairs(p, delta, all_pairs=True, tolerance=0.1 * delta)
        assert list(zip(i.tolist(), j.tolist())) == evo_all(p, delta, 0.1 * delta)


# --- Umeyama ------------------------------------------------------------------------------------------

def horn(source, target, with_scale):
    """Horn 1987's closed form: the rotation is the eigenvector of the
    largest eigenvalue of a symmetric 4×4 built from the cross-covariance;
    then the least-squares scale and translation for that rotation."""
    mx, my = source.mean(axis=0), target.mean(axis=0)
    x, y = source - mx, target - my
    S = x.T @ y  # S[a, b] = Σ x_a y_b
    (sxx, sxy, sxz), (syx, syy, syz), (szx, szy, szz) = S
    N = np.array([[sxx + syy + szz, syz - szy, szx - sxz, sxy - syx],
                  [syz - szy, sxx - syy - szz, sxy + syx, szx + sxz],
                  [szx - sxz, sxy + syx, -sxx + syy - szz, syz + szy],
                  [sxy - syx, szx + sxz, syz + szy, -sxx - syy + szz]])
    q = np.linalg.eigh(N)[1][:, -1]
    R = Rotation.from_quat(q, scalar_first=True).as_matrix()
    s = np.sum(y * (x @ R.T)) / np.sum(x * x) if with_scale else 1.0
    return s, R, my - s * R @ mx


def same_similarity(found, s, R, t, tol=1e-9):
    assert found.scale == pytest.approx(s, rel=tol)
    np.testing.assert_allclose(found.matrix, R, atol=tol)
    np.testing.assert_allclose(found.translation, t, atol=tol * max(1.0, np.abs(t).max()))


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(3, 60), st.booleans(), st.sampled_from([0.0, 0.01, 1.0]))
def test_umeyama_is_horns_optimum_on_random_points(seed, n, with_scale, noise):
    rng = np.random.default_rng(seed)
    x = rng.normal(size=(n, 3)) * rng.uniform(0.1, 100)
    R = Rotation.random(random_state=seed).as_matrix()
    y = rng.uniform(0.2, 5) * x @ R.T + rng.normal(size=3) * 50 + rng.normal(size=x.shape) * noise
    found = umeyama(x, y, with_scale=with_scale)
    same_similarity(found, *horn(x, y, with_scale), tol=1e-7)


@pytest.mark.parametrize("with_scale", [False, True])
def test_umeyama_recovers_a_similarity_exactly_even_far_from_the_origin(with_scale):
    rng = np.random.default_rng(11)
    x = rng.normal(size=(200, 3)) + [4e6, -2e6, 3e5]  # UTM-sized coordinates
    R = Rotation.from_euler("ZYX", [100, -30, 170], degrees=True).as_matrix()
    s = 7.29979 if with_scale else 1.0
    t = np.array([1e5, 2.5, -300.0])
    found = umeyama(x, s * x @ R.T + t, with_scale=with_scale)
    same_similarity(found, s, R, t, tol=1e-8)


def test_a_mirror_image_fits_with_a_proper_rotation():
    # y is x reflected: the best orthogonal map is the reflection; Umeyama's S undoes it (det R = +1).
    rng = np.random.default_rng(2)
    x = rng.normal(size=(30, 3)) * [5, 2, 1]
    y = x * [1, 1, -1]
    found = umeyama(x, y)
    assert np.linalg.det(found.matrix) == pytest.approx(1.0)
    s, R, t = horn(x, y, False)
    same_similarity(found, s, R, t, tol=1e-9)


def test_coplanar_points_fix_the_rotation():
    rng = np.random.default_rng(3)
    x = np.column_stack((rng.normal(size=(20, 2)), np.zeros(20)))
    R = Rotation.from_rotvec([0.3, -1.0, 2.0]).as_matrix()
    found = umeyama(x, 2 * x @ R.T + 1, with_scale=True)
    same_similarity(found, 2.0, R, np.ones(3), tol=1e-9)


@pytest.mark.parametrize("points", [
    np.outer(np.arange(10.0), [1.0, 2.0, 3.0]) + 5,    # all on one line: a turn about it is free
    np.ones((10, 3)),                                  # all equal
    np.array([[0.0, 0, 0], [1, 1, 1]]),                # two points
    np.zeros((0, 3)),                                  # none
])
def test_points_that_do_not_fix_a_rotation_are_an_error(points):
    with pytest.raises(DegenerateAlignment, match="do not fix a rotation|no pairs"):
        umeyama(points, points * 2 + 1, with_scale=True)


def test_umeyama_is_evos_where_evo_is_installed():
    pytest.importorskip("evo")
    from evo.core.geometry import umeyama_alignment

    for seed in range(20):
        rng = np.random.default_rng(seed)
        x = rng.normal(size=(50, 3))
        y = rng.uniform(0.5, 2) * x @ Rotation.random(random_state=seed).as_matrix().T + rng.normal(size=3) \
            + rng.normal(size=x.shape) * 0.1
        for with_scale in (False, True):
            r, t, c = umeyama_alignment(x.T, y.T, with_scale)
            same_similarity(umeyama(x, y, with_scale=with_scale), c, r, t, tol=1e-10)


def test_origin_alignment_puts_the_first_pose_on_the_first():
    ra, ta = poses(5, 6)
    rb, tb = poses(5, 7)
    found = origin_alignment(wxyz(rb)[0], tb[0], wxyz(ra)[0], ta[0])
    q, t = found.apply(wxyz(rb), tb)
    np.testing.assert_allclose(matrices(Rotation.from_quat(q, scalar_first=True), t)[0], matrices(ra, ta)[0],
                               atol=1e-12)
    # The others keep their pose relative to the first.
    T = matrices(ra, ta)[0] @ np.linalg.inv(matrices(rb, tb)[0])
    np.testing.assert_allclose(matrices(Rotation.from_quat(q, scalar_first=True), t), T @ matrices(rb, tb),
                               atol=1e-12)
