import numpy as np
import pytest
from hypothesis import given
from scipy.spatial.transform import Rotation

import quatcli as qc
from tests.rotations import adversarial_quats, assert_same_rotation, random_quats, unit_quats


def lecture_matrix(q):
    """The textbook formula for a unit quaternion's matrix, written out in full."""
    w, x, y, z = q
    return np.array([
        [w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), w * w - x * x + y * y - z * z, 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), w * w - x * x - y * y + z * z],
    ])


def test_matches_lecture_formula():
    for q in random_quats(50, seed=7):
        np.testing.assert_allclose(qc.matrix_from_quat(q), lecture_matrix(q), atol=1e-15)


def test_quarter_turn_about_z():
    s = np.sqrt(0.5)
    np.testing.assert_allclose(qc.matrix_from_quat([s, 0, 0, s]), [[0, -1, 0], [1, 0, 0], [0, 0, 1]], atol=1e-15)


@pytest.mark.parametrize("axis", range(3))
def test_half_turns_exact(axis):
    R = -np.eye(3)
    R[axis, axis] = 1.0
    q = qc.quat_from_matrix(R)
    expected = np.zeros(4)
    expected[axis + 1] = 1.0
    np.testing.assert_array_equal(np.abs(q), expected)


def test_half_turn_about_diagonal():
    n = np.array([1.0, 1.0, 0.0]) / np.sqrt(2)
    R = 2 * np.outer(n, n) - np.eye(3)  # 180° about n
    assert_same_rotation(qc.quat_from_matrix(R), [0, *n], atol=1e-15)


def test_orthonormal_with_unit_det():
    R = qc.matrix_from_quat(np.concatenate((random_quats(1000), adversarial_quats())))
    np.testing.assert_allclose(R @ np.swapaxes(R, 1, 2), np.broadcast_to(np.eye(3), R.shape), atol=2e-15)
    np.testing.assert_allclose(np.linalg.det(R), 1.0, atol=2e-15)


@given(unit_quats())
def test_round_trip(q):
    assert_same_rotation(qc.quat_from_matrix(qc.matrix_from_quat(q)), q, atol=2e-15)


def test_matches_scipy():
    q = np.concatenate((random_quats(2000, seed=8), adversarial_quats()))
    R = Rotation.from_quat(q, scalar_first=True).as_matrix()
    np.testing.assert_allclose(qc.matrix_from_quat(q), R, atol=1e-15)
    assert_same_rotation(qc.quat_from_matrix(R), Rotation.from_matrix(R).as_quat(scalar_first=True), atol=2e-15)


def test_reflection_rejected_with_det():
    with pytest.raises(qc.InvalidRotationError, match=r"det = -1 \(a reflection\)"):
        qc.quat_from_matrix(np.diag([1.0, 1.0, -1.0]))


def test_non_orthogonal_rejected_with_figure():
    R = np.eye(3)
    R[0, 1] = 0.01
    # RRᵀ − I has 1e-4 on the diagonal and 0.01 twice off it.
    expected = np.sqrt(1e-8 + 2 * 1e-4)
    with pytest.raises(qc.InvalidRotationError, match=r"found 0\.0141"):
        qc.quat_from_matrix(np.stack([np.eye(3), R]))
    err, det = qc.matrix_defects(R)
    assert err == pytest.approx(expected, rel=1e-12)
    assert det == pytest.approx(1.0)


def test_singular_and_non_finite_rejected():
    with pytest.raises(qc.InvalidRotationError) as info:
        qc.check_matrix(np.stack([np.zeros((3, 3)), np.full((3, 3), np.nan), np.eye(3)]))
    assert info.value.rows.tolist() == [0, 1]
    assert "NaN or infinity" in info.value.reasons[1]


def test_nearest_rotation_repairs_drift():
    q = random_quats(100, seed=9)
    R = qc.matrix_from_quat(q) + 1e-4 * np.random.default_rng(10).normal(size=(100, 3, 3))
    fixed = qc.nearest_rotation(R)
    qc.check_matrix(fixed, tol=1e-13)
    assert_same_rotation(qc.quat_from_matrix(fixed), q, atol=1e-3)


@pytest.mark.parametrize("matrix, reason", [
    (np.diag([1.0, 1.0, -1.0]), "reflection"),
    (np.zeros((3, 3)), "singular"),
    (np.arange(1.0, 10.0).reshape(3, 3), "singular"),       # rank 2
    (np.outer([1.0, 2, 3], [1.0, 0, 1]), "singular"),      # rank 1
    (np.array([[1.0, 2, 3], [4, 5, 6], [7, 8, 10]]), "reflection"),  # det = -3
    (np.full((3, 3), np.nan), "finite"),
])
def test_nearest_rotation_refuses_what_is_no_rotation(matrix, reason):
    # A repair of drift, not a way to turn anything into a rotation (SPEC §6).
    with pytest.raises(qc.InvalidRotationError, match=reason):
        qc.nearest_rotation(np.stack([qc.matrix_from_quat([1.0, 0, 0, 0]), matrix]))


def test_split_homogeneous():
    M = np.eye(4)
    M[:3, :3] = qc.matrix_from_quat([0.5, 0.5, 0.5, 0.5])
    M[:3, 3] = [1, 2, 3]
    R, t, ok = qc.core.matrix.split_homogeneous(M)
    np.testing.assert_array_equal(t, [1, 2, 3])
    assert ok
    M[3, 0] = 0.1
    assert not qc.core.matrix.split_homogeneous(M)[2]
