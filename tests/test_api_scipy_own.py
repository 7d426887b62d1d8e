"""Issue 33 item 9: the Python API against scipy's own rotation tests
(scipy/spatial/transform/tests/test_rotation.py: test_align_vectors_near_inf,
test_align_vectors_antiparallel) and scipy's behaviour for broadcasting,
zero vectors, named columns and query shapes."""

from __future__ import annotations

import numpy as np
import pytest

import quatcli

transform = pytest.importorskip("scipy.spatial.transform")
Rotation = transform.Rotation


def matrix(q):
    return Rotation.from_quat(np.roll(q, -1)).as_matrix()


def align_as_scipy(a, b, weights):
    """scipy's align_vectors(a, b) finds R with a ≈ R·b: quatcli.align(u=b, v=a)."""
    return quatcli.align(np.asarray(b, float), np.asarray(a, float), weights)[0]


def test_align_vectors_near_inf():
    n = 100
    mats = [Rotation.random(n, random_state=10 + i).as_matrix() for i in range(6)]
    for i in range(n):
        a = np.array([1 * mats[0][i][0], 2 * mats[1][i][0]])
        b = np.array([3 * mats[2][i][0], 4 * mats[3][i][0]])
        near, inf = align_as_scipy(a, b, [1e10, 1]), align_as_scipy(a, b, [np.inf, 1])
        np.testing.assert_allclose(matrix(near), matrix(inf), atol=1e-4)
        scipy_near = Rotation.align_vectors(a, b, weights=[1e10, 1])[0].as_matrix()
        np.testing.assert_allclose(matrix(near), scipy_near, atol=1e-6)
    for i in range(n):
        a = np.array([1 * mats[0][i][0], 2 * mats[1][i][0], 3 * mats[2][i][0]])
        b = np.array([4 * mats[3][i][0], 5 * mats[4][i][0], 6 * mats[5][i][0]])
        near, inf = align_as_scipy(a, b, [1e10, 2, 1]), align_as_scipy(a, b, [np.inf, 2, 1])
        np.testing.assert_allclose(matrix(near), matrix(inf), atol=1e-4)


def test_align_vectors_antiparallel():
    for a in np.array([[[1.0, 0, 0], [0, 1, 0]], [[0, 1, 0], [1, 0, 0]], [[0, 0, 1], [0, 1, 0]]]):
        b = np.array([-a[0], a[1]])
        r = Rotation.from_quat(np.roll(align_as_scipy(a, b, [np.inf, 1]), -1))
        assert abs(r.magnitude() - np.pi) < 1e-12
        np.testing.assert_allclose(r.apply(b[0]), a[0], atol=1e-12)
    turns = Rotation.from_rotvec(Rotation.random(100, random_state=0).as_rotvec() * 1e-4)
    b = np.array([[-1.0, 0, 0], [0, 1, 0]])
    for turn in turns:
        a = np.array([turn.apply([1.0, 0, 0]), [0, 1, 0]])
        np.testing.assert_allclose(matrix(align_as_scipy(a, b, [np.inf, 1])),
                                   matrix(align_as_scipy(a, b, [1e10, 1])), atol=1e-12)


@pytest.mark.parametrize("ratio", [1e6, 1e10, 1e12])
def test_very_unequal_weights_are_two_directions_not_one(ratio):
    rng = np.random.default_rng(4)
    for _ in range(50):
        u = rng.normal(size=(2, 3))
        v = Rotation.random(random_state=int(rng.integers(1 << 30))).apply(u)
        q = quatcli.align(u, v, [ratio, 1])[0]
        # the light pair is known to ratio·ε of the heavy one (as in scipy): it still fixes the turn
        turned = Rotation.from_quat(np.roll(q, -1)).apply(u)
        np.testing.assert_allclose(turned, v, atol=ratio * 1e-14 * np.abs(v).max())


@pytest.mark.parametrize("u, v, weights", [
    ([[0, 0, 0]], [[1, 0, 0]], None),
    ([[1, 0, 0]], [[0, 0, 0]], None),
    ([[0, 0, 0], [0, 1, 0]], [[1, 0, 0], [0, 1, 0]], [np.inf, 1]),
])
def test_a_zero_primary_vector_raises_as_scipy_does(u, v, weights):
    with pytest.raises(ValueError, match="zero length primary"):
        Rotation.align_vectors(v, u, weights=weights)
    with pytest.raises(ValueError, match="zero length primary"):
        quatcli.align(u, v, weights)


@pytest.mark.parametrize("axes_shape, angles_shape", [((2, 3, 3), (3,)), ((3, 3), (2, 3)), ((2, 3, 3), (2, 3)),
                                                      ((4, 1, 3, 3), (2, 3))])
def test_davenport_axes_and_angles_broadcast(axes_shape, angles_shape):
    rng = np.random.default_rng(5)
    sets = np.eye(3)[[[2, 0, 2], [0, 1, 2], [2, 1, 0], [1, 0, 1]]]  # four axis sets, consecutive axes orthogonal
    axes = sets[:int(np.prod(axes_shape[:-2], dtype=int))].reshape(axes_shape)
    angles = rng.uniform(-170, 170, angles_shape)
    got = quatcli.quat_from_davenport(axes, "extrinsic", angles)
    shape = np.broadcast_shapes(axes_shape[:-2], angles_shape[:-1])
    assert got.shape == shape + (4,)
    a, t = np.broadcast_to(axes, shape + (3, 3)), np.broadcast_to(angles, shape + (3,))
    for index in np.ndindex(shape):
        want = np.roll(Rotation.from_davenport(a[index], "extrinsic", t[index], degrees=True).as_quat(), 1)
        assert abs(abs(got[index] @ want) - 1) < 1e-12


@pytest.mark.parametrize("names, seq", [("x1,y2,z3", "xyz"), ("Z1,Y2,X3", "ZYX"), ("Z1,X2,Z3", "ZXZ"),
                                        ("z3,x1,y2", "xyz")])
def test_a_table_names_its_euler_sequence(names, seq):
    pd = pytest.importorskip("pandas")
    rng = np.random.default_rng(6)
    angles = rng.uniform(-80, 80, (5, 3))
    cols = names.split(",")
    order = [int(c[1]) - 1 for c in cols]
    frame = pd.DataFrame(angles[:, order], columns=cols)
    got = np.asarray(quatcli.quat_from_euler(frame))
    want = np.roll(Rotation.from_euler(seq, angles, degrees=True).as_quat(), 1, axis=-1)
    assert np.all(np.abs(np.sum(got * want, axis=1)) > 1 - 1e-12)


@pytest.mark.parametrize("shape", [(), (3,), (2, 2), (2, 1, 3)])
def test_resample_keeps_the_query_shape(shape):
    keys = Rotation.random(4, random_state=9)
    times = [0.0, 1.0, 2.5, 4.0]
    query = np.random.default_rng(2).uniform(0, 4, shape)
    got = quatcli.resample(times, np.roll(keys.as_quat(), 1, axis=-1), query)
    assert got.shape == shape + (4,)
    want = np.roll(transform.Slerp(times, keys)(query.reshape(-1)).as_quat(), 1, axis=-1).reshape(shape + (4,))
    assert np.all(np.abs(np.sum(got * want, axis=-1)) > 1 - 1e-12)
