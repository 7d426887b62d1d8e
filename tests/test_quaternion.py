import numpy as np
import pytest
from hypothesis import given

import quatcli as qc
from quatcli.core.quaternion import hamilton
from tests.rotations import adversarial_quats, assert_same_rotation, random_quats, unit_quats

S = np.sqrt(0.5)
# 90° about x, y, z and where each sends the other basis vectors (right-handed, active).
QUARTER_TURNS = [
    ([S, S, 0, 0], [1, 0, 0], [0, 0, 1], [0, -1, 0]),  # about x: y→z, z→−y
    ([S, 0, S, 0], [0, 0, -1], [0, 1, 0], [1, 0, 0]),  # about y: z→x, x→−z
    ([S, 0, 0, S], [0, 1, 0], [-1, 0, 0], [0, 0, 1]),  # about z: x→y, y→−x
]


@pytest.mark.parametrize("q, ex, ey, ez", QUARTER_TURNS)
def test_quarter_turns_map_basis_vectors(q, ex, ey, ez):
    out = qc.rotate_points(q, np.eye(3))
    np.testing.assert_allclose(out, [ex, ey, ez], atol=1e-15)


def test_half_turns_about_each_axis():
    for axis in range(3):
        q = np.zeros(4)
        q[axis + 1] = 1.0
        expected = -np.ones(3)
        expected[axis] = 1.0
        np.testing.assert_allclose(qc.rotate_points(q, np.ones(3)), expected, atol=1e-15)


def test_multiply_is_first_right_then_left():
    # First 90° about z (x→y), then 90° about x (y→z): x ends at z.
    z90, x90 = np.array(QUARTER_TURNS[2][0]), np.array(QUARTER_TURNS[0][0])
    np.testing.assert_allclose(qc.rotate_points(qc.multiply(x90, z90), [1, 0, 0]), [0, 0, 1], atol=1e-15)


def test_hamilton_units():
    i, j, k = np.eye(4)[1], np.eye(4)[2], np.eye(4)[3]
    minus_one = [-1.0, 0, 0, 0]
    for unit in (i, j, k):
        np.testing.assert_array_equal(qc.multiply(unit, unit, canonical=False), minus_one)
        np.testing.assert_array_equal(qc.multiply(unit, unit), [1.0, 0, 0, 0])  # −1 and 1: one rotation
    np.testing.assert_array_equal(qc.multiply(qc.multiply(i, j), k, canonical=False), minus_one)
    np.testing.assert_array_equal(qc.multiply(i, j), k)


def test_product_matches_matrix_product():
    p, q = random_quats(500, seed=1), random_quats(500, seed=2)
    np.testing.assert_allclose(
        qc.matrix_from_quat(qc.multiply(p, q)), qc.matrix_from_quat(p) @ qc.matrix_from_quat(q), atol=1e-14
    )


@given(unit_quats())
def test_inverse_undoes(q):
    np.testing.assert_allclose(qc.multiply(q, qc.inverse(q)), [1, 0, 0, 0], atol=1e-15)
    np.testing.assert_allclose(qc.multiply(qc.conjugate(q), q), [1, 0, 0, 0], atol=1e-15)


def test_inverse_of_non_unit():
    q = np.array([1.0, 2.0, 3.0, 4.0])
    np.testing.assert_allclose(qc.multiply(qc.inverse(q), q), [1, 0, 0, 0], atol=1e-15)


@given(unit_quats())
def test_rotation_preserves_length_and_matches_matrix(q):
    p = np.array([[0.3, -2.0, 5.0], [1.0, 0, 0]])
    out = qc.rotate_points(q, p)
    np.testing.assert_allclose(np.linalg.norm(out, axis=1), np.linalg.norm(p, axis=1), rtol=1e-14)
    np.testing.assert_allclose(out, p @ qc.matrix_from_quat(q).T, atol=1e-14)


def test_rotation_matches_sandwich_product():
    q, p = random_quats(100, seed=3), np.random.default_rng(4).normal(size=(100, 3))
    pure = np.concatenate((np.zeros((100, 1)), p), axis=1)
    # The algebra itself, unnormalised: a point is no rotation.
    sandwich = hamilton(hamilton(q, pure), q * [1, -1, -1, -1])
    np.testing.assert_allclose(qc.rotate_points(q, p), sandwich[:, 1:], atol=1e-14)


def test_canonical_sign():
    q = np.concatenate((random_quats(200), -random_quats(200), adversarial_quats()))
    c = qc.canonical(q)
    assert (c[:, 0] >= 0).all()
    assert_same_rotation(c, q, atol=0)
    # w = 0 exactly: the first non-zero of x, y, z is made positive, as scipy does.
    np.testing.assert_array_equal(qc.canonical([[0, 0, -1, 0], [0, 0, 0, -1], [0, -0.6, 0.8, 0]]),
                                  [[0, 0, 1, 0], [0, 0, 0, 1], [0, 0.6, -0.8, 0]])


def test_check_quat_rejects_zero_and_non_finite_naming_rows():
    with pytest.raises(qc.InvalidRotationError) as info:
        qc.check_quat([[1, 0, 0, 0], [0, 0, 0, 0], [np.nan, 0, 0, 1], [1, np.inf, 0, 0]])
    assert info.value.rows.tolist() == [1, 2, 3]
    assert "non-zero" in info.value.reasons[0] and "NaN or infinity" in info.value.reasons[1]


def test_normalize_extreme_magnitudes():
    for scale in (1e308, 1e-310, 5e-324):
        np.testing.assert_allclose(qc.normalize([scale, scale, 0, 0]), [S, S, 0, 0], rtol=1e-15)
    np.testing.assert_allclose(qc.check_quat([[3.0, 0, 4.0, 0]]), [5.0])


def test_continuous_keeps_hemisphere_and_rotation():
    q = random_quats(1000, seed=5)
    # A smooth path with random sign flips on every row.
    path = qc.slerp(q[0], q[1], np.linspace(0, 1, 200))
    signs = np.random.default_rng(6).choice([-1.0, 1.0], size=(200, 1))
    fixed = qc.continuous(path * signs)
    assert (np.sum(fixed[1:] * fixed[:-1], axis=1) >= 0).all()
    assert_same_rotation(fixed, path, atol=0)
    # Chunked: the row before a chunk decides its first sign.
    second = qc.continuous(path[100:] * signs[100:], previous=fixed[99])
    np.testing.assert_array_equal(second, fixed[100:])


def test_distance_and_angle():
    z90 = QUARTER_TURNS[2][0]
    assert qc.distance([1, 0, 0, 0], z90, degrees=False) == pytest.approx(np.pi / 2, rel=1e-15)
    assert qc.angle(z90, degrees=False) == pytest.approx(np.pi / 2, rel=1e-15)
    assert qc.distance(z90, -np.array(z90)) == 0.0
    assert qc.angle([0, 0, 0, 1.0], degrees=False) == pytest.approx(np.pi)
    # Degrees by default, as every angle in the API (SPEC §7).
    assert qc.distance([1, 0, 0, 0], z90) == pytest.approx(90.0, rel=1e-15)
    assert qc.angle([0, 0, 0, 1.0]) == pytest.approx(180.0)


def test_scalar_order_round_trip():
    q = random_quats(10)
    np.testing.assert_array_equal(qc.from_scalar_last(qc.to_scalar_last(q)), q)
    np.testing.assert_array_equal(qc.to_scalar_last(q)[:, 3], q[:, 0])


def test_shape_errors_say_what_was_expected():
    with pytest.raises(ValueError, match=r"Expected p with shape \(\.\.\., 4\), got \(3,\)"):
        qc.multiply([1, 0, 0], [1, 0, 0, 0])


def test_a_rotation_times_its_inverse_is_exactly_the_identity():
    # The product's terms are grouped as scipy groups them (w·v′ + w′·v + v×v′), so each pair cancels
    # exactly: scipy's own test wants q⁻¹·q == identity, and a spline through equal keys a rate of 0.
    import quatcli

    q = quatcli.random(20_000, seed=5)
    for product in (quatcli.multiply(quatcli.inverse(q), q), quatcli.multiply(q, quatcli.inverse(q))):
        np.testing.assert_array_equal(product, np.tile([1.0, 0, 0, 0], (len(q), 1)))
    still = quatcli.Keyframes(np.arange(10.0), np.repeat(q[:1], 10, axis=0), method="spline")
    np.testing.assert_array_equal(still.rates(np.linspace(0, 9, 41), frame="body"), 0)
