"""What scipy's ``Rotation`` has that quatcli lacked (issue 21, SPEC §13):
modified Rodrigues parameters, Davenport angles, rotation groups and
``reduce``, ``align`` with a sensitivity matrix or an infinite weight, and
the spline's angular acceleration. scipy is the oracle, on random and
adversarial rotations (near 0°, near 180°, gimbal lock, degenerate vector
sets); where scipy's own rule differs on purpose, the test says why."""

import warnings

import numpy as np
import pytest
from scipy.spatial.transform import Rotation, RotationSpline

import quatcli
from quatcli import (Keyframes, align, davenport_from_quat, mrp_from_quat, quat_from_davenport, quat_from_mrp,
                     reduce, rotation_group)
from tests.rotations import adversarial_quats, assert_same_rotation, random_quats

def angle_gap(a, b):
    """a − b in degrees, wrapped into [−180, 180): 180° and −180° are one angle."""
    return (np.asarray(a) - np.asarray(b) + 180.0) % 360.0 - 180.0


QUATS = np.concatenate((random_quats(500, seed=21), adversarial_quats()))


def scipy_of(q: np.ndarray) -> Rotation:
    return Rotation.from_quat(q, scalar_first=True)


# --- modified Rodrigues parameters ------------------------------------------

def test_mrp_from_quat_is_scipys_as_mrp():
    ours, theirs = mrp_from_quat(QUATS), scipy_of(QUATS).as_mrp()
    # At exactly 180° (w = 0) scipy keeps the sign it was given; quatcli writes the
    # canonical quaternion's axis (first non-zero of x, y, z positive), as for rotvec.
    half_turn = np.isclose(np.abs(QUATS[:, 0]), 0.0, atol=0.0)
    np.testing.assert_allclose(ours[~half_turn], theirs[~half_turn], atol=1e-15)
    np.testing.assert_allclose(np.abs(ours[half_turn]), np.abs(theirs[half_turn]), atol=1e-15)
    assert np.all(np.linalg.norm(ours, axis=1) <= 1 + 1e-15)  # never past 180°


def test_quat_from_mrp_is_scipys_from_mrp_for_any_length():
    rng = np.random.default_rng(5)
    p = np.concatenate((rng.normal(size=(300, 3)) * 3, [[0, 0, 0], [1, 0, 0], [0, 0, -1], [1e-9, 0, 0],
                                                        [1e8, 0, 0], [1, 2, 2]]))
    assert_same_rotation(quat_from_mrp(p), Rotation.from_mrp(p).as_quat(scalar_first=True), atol=1e-14)


def test_mrp_published_values_and_round_trip():
    # scipy's test_from_generic_mrp: (1, 2, 2) is x,y,z,w (0.2, 0.4, 0.4, −0.8).
    assert_same_rotation(quat_from_mrp([1, 2, 2]), [-0.8, 0.2, 0.4, 0.4])
    # tan(θ/4): a quarter turn about z is tan(22.5°) along z.
    np.testing.assert_allclose(mrp_from_quat(quatcli.quat_from_axis_angle([0, 0, 1], 90)),
                               [0, 0, np.tan(np.pi / 8)], atol=1e-16)
    assert_same_rotation(quat_from_mrp(mrp_from_quat(QUATS)), QUATS, atol=1e-14)
    # 270° about x is −90°: MRPs come out at most 180° (scipy's test_past_180_degree_rotation).
    np.testing.assert_allclose(mrp_from_quat(quatcli.quat_from_axis_angle([1, 0, 0], 270)),
                               [-np.tan(np.pi / 8), 0, 0], atol=1e-16)


@pytest.mark.parametrize("bad", [[np.nan, 0, 0], [np.inf, 0, 0], [1e200, 1e200, 0]])
def test_mrp_that_are_not_finite_raise(bad):
    with pytest.raises(quatcli.InvalidRotationError, match="finite"):
        quat_from_mrp(bad)
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 3\)"):
        quat_from_mrp([1, 2])


# --- Davenport angles ---------------------------------------------------------

def random_axes(rng) -> np.ndarray:
    """Three unit axes, each consecutive pair orthogonal, the angle between n1 and n3 anything."""
    n1 = rng.normal(size=3)
    n2 = np.cross(n1, rng.normal(size=3))
    n3 = np.cross(n2, rng.normal(size=3))
    return np.array([v / np.linalg.norm(v) for v in (n1, n2, n3)])


@pytest.mark.parametrize("order", ["intrinsic", "extrinsic", "i", "e"])
@pytest.mark.parametrize("seed", range(6))
def test_davenport_both_ways_are_scipys(order, seed):
    rng = np.random.default_rng(seed)
    axes = random_axes(rng)
    angles = rng.uniform(-180, 180, size=(50, 3))
    assert_same_rotation(quat_from_davenport(axes, order, angles),
                         Rotation.from_davenport(axes, order, angles, degrees=True).as_quat(scalar_first=True))
    q = random_quats(200, seed=seed)
    ours = davenport_from_quat(q, axes, order)
    theirs = scipy_of(q).as_davenport(axes, order, degrees=True)
    np.testing.assert_allclose(ours, theirs, atol=1e-9)
    assert_same_rotation(quat_from_davenport(axes, order, ours), q, atol=1e-13)


@pytest.mark.parametrize("seq", quatcli.SEQUENCES)
def test_davenport_about_coordinate_axes_is_euler(seq):
    axes = np.eye(3)[["xyz".index(c) for c in seq.lower()]]
    order = "intrinsic" if seq.isupper() else "extrinsic"
    q = QUATS
    ours, degenerate = davenport_from_quat(q, axes, order, return_degenerate=True)
    euler = quatcli.euler_from_quat(q, seq=seq)
    fine = ~degenerate & (quatcli.gimbal_margin(euler, seq=seq) > 1e-6)
    # An angle of exactly ±180° may come out as either end (the adversarial half turns).
    np.testing.assert_allclose(euler[fine] + angle_gap(ours[fine], euler[fine]), euler[fine], atol=1e-9)
    assert_same_rotation(quat_from_davenport(axes, order, ours), q, atol=2e-9)  # at lock too


def test_davenport_at_lock_zeroes_the_third_angle_only_where_float64_cannot_tell():
    axes = np.array([[0, 0, 1.0], [0, 1, 0], [1, 0, 0]])  # ZYX: lock at a middle angle of ±90°
    at_lock = quatcli.quat_from_euler([[30, 90, 20], [30, 90 - 1e-6, 20]])
    angles, degenerate = davenport_from_quat(at_lock, axes, "intrinsic", return_degenerate=True)
    assert degenerate.tolist() == [True, False]
    np.testing.assert_allclose(angles[0], [10, 90, 0], atol=1e-9)
    np.testing.assert_allclose(angles[1], [30, 90 - 1e-6, 20], atol=1e-6)  # scipy zeroes it (within 1e-7 rad)


def test_davenport_with_one_or_two_axes_and_broadcasting():
    # scipy's test_from_davenport_one_or_two_axes: any 1 or 2 axes compose as turns.
    assert_same_rotation(quat_from_davenport([0, 0, 1], "e", 90), quatcli.quat_from_axis_angle([0, 0, 1], 90))
    two = quat_from_davenport([[1, 0, 0], [0, 1, 0]], "intrinsic", [[30, 40], [0, 90]])
    assert_same_rotation(two, quatcli.quat_from_euler([[30, 40, 0], [0, 90, 0]], seq="XYZ"))
    axes = np.stack([np.eye(3)[[2, 1, 0]], np.eye(3)[[0, 1, 2]]])  # (2, 3, 3): one set of axes a row
    assert quat_from_davenport(axes, "e", [[10, 20, 30], [10, 20, 30]]).shape == (2, 4)


@pytest.mark.parametrize("axes, order, angles, match", [
    ([[1, 0, 0], [1, 1, 0], [0, 0, 1]], "e", [1, 2, 3], "orthogonal"),
    ([[1, 0, 0], [0, 1, 0], [0, 0, 1]], "x", [1, 2, 3], "order"),
    ([[1, 0, 0], [0, 1, 0], [0, 0, 1]], "e", [1, 2], "3 angles"),
    ([[0, 0, 0], [0, 1, 0], [0, 0, 1]], "e", [1, 2, 3], "non-zero"),
])
def test_davenport_bad_input_says_what_was_expected(axes, order, angles, match):
    with pytest.raises(ValueError, match=match):
        quat_from_davenport(axes, order, angles)


# --- groups and reduce ---------------------------------------------------------

GROUPS = ["I", "O", "T", "C1", "C2", "C5", "D1", "D2", "D6"]


@pytest.mark.parametrize("name", GROUPS)
@pytest.mark.parametrize("axis", ["X", "y", "Z"])
def test_groups_are_scipys_element_for_element(name, axis):
    ours = rotation_group(name, axis)
    theirs = Rotation.create_group(name, axis).as_quat(scalar_first=True)
    assert ours.shape == theirs.shape
    assert_same_rotation(ours, theirs, atol=1e-15)
    # A group: every product of two elements is an element.
    products = quatcli.multiply(ours[:, None, :], ours[None, :, :]).reshape(-1, 4)
    nearest = np.max(np.abs(products @ ours.T), axis=1)
    np.testing.assert_allclose(nearest, 1.0, atol=1e-14)


def test_reduce_chooses_scipys_pair_and_rotation():
    rng = np.random.default_rng(146972845698875399755764481408308808739)  # scipy's test_reduction_scalar_calculation
    left, right, p = (Rotation.random(n, rng=rng) for n in (5, 10, 7))
    reduced, li, ri = p.reduce(left, right, return_indices=True)
    ours, ol, orr = reduce(p.as_quat(scalar_first=True), left.as_quat(scalar_first=True),
                           right.as_quat(scalar_first=True), return_indices=True)
    assert ol.tolist() == li.tolist() and orr.tolist() == ri.tolist()
    assert_same_rotation(ours, reduced.as_quat(scalar_first=True), atol=1e-14)


@pytest.mark.parametrize("name", GROUPS)
def test_a_group_reduces_its_own_elements_to_the_identity(name):
    g = rotation_group(name)
    np.testing.assert_allclose(quatcli.angle(reduce(g, g)), 0.0, atol=1e-6)
    np.testing.assert_allclose(quatcli.angle(reduce(g[-1], right=g)), 0.0, atol=1e-6)


def test_reduce_gives_the_smallest_turn_up_to_a_symmetry():
    # A cube turned 100° about z is 10° away from its start, up to its octahedral symmetry.
    cube = rotation_group("O")
    p = quatcli.quat_from_axis_angle([0, 0, 1], 100)
    assert quatcli.angle(reduce(p, cube)) == pytest.approx(10.0, abs=1e-12)
    assert reduce(p, return_indices=True)[1:] == (None, None)
    assert_same_rotation(reduce(p), p)


# --- align ---------------------------------------------------------------------

def noisy_pairs(seed: int, n: int, noise: float):
    """n vectors u, their turned and noisy images v, and positive weights."""
    rng = np.random.default_rng(seed)
    u = rng.normal(size=(n, 3))
    v = Rotation.random(random_state=seed).apply(u) + rng.normal(scale=noise, size=(n, 3))
    return u, v, rng.uniform(0.1, 3, size=n)


@pytest.mark.parametrize("seed", range(8))
def test_align_sensitivity_is_scipys(seed):
    u, v, w = noisy_pairs(seed, 6, 0.05)
    q, rmsd, unique, sensitivity = align(u, v, w, return_sensitivity=True)
    r, rssd, expected = Rotation.align_vectors(v, u, w, return_sensitivity=True)
    assert_same_rotation(q, r.as_quat(scalar_first=True), atol=1e-14)
    np.testing.assert_allclose(sensitivity, expected, rtol=1e-12, atol=1e-14)
    assert rmsd == pytest.approx(rssd / np.sqrt(w.sum()), rel=1e-9) and unique


@pytest.mark.parametrize("seed", range(8))
def test_align_with_an_infinite_weight_is_scipys_and_aligns_that_pair_exactly(seed):
    u, v, w = noisy_pairs(seed, 5, 0.2)
    k = seed % 5
    w[k] = np.inf
    q, rmsd, unique = align(u, v, w)
    r, _ = Rotation.align_vectors(v, u, w)
    assert_same_rotation(q, r.as_quat(scalar_first=True), atol=1e-13)
    turned = quatcli.rotate_points(q, u[k])
    np.testing.assert_allclose(turned / np.linalg.norm(turned), v[k] / np.linalg.norm(v[k]), atol=1e-15)
    assert unique and rmsd > 0


@pytest.mark.parametrize("v", [[-1, 1e-9, 0], [-1, 0, 0], [1, 1e-9, 0], [0, 1, 0], [-1, -1e-12, 1e-12]])
def test_align_one_pair_is_the_smallest_turn_even_near_a_half_turn(v):
    u = np.array([1.0, 0, 0])
    q, rmsd, unique = align([u], [v])
    np.testing.assert_allclose(quatcli.rotate_points(q, u), np.array(v) / np.linalg.norm(v), atol=5e-16)
    true_angle = np.degrees(np.arctan2(np.linalg.norm(np.cross(u, v)), np.dot(u, v)))
    assert quatcli.angle(q) == pytest.approx(true_angle, abs=1e-12) and not unique


@pytest.mark.parametrize("weights, sensitivity, match", [
    ([np.inf, np.inf, 1], False, "at most one infinite"),
    ([np.inf, 1, 1], True, "sensitivity"),
    ([np.nan, 1, 1], False, "non-negative"),
    ([-1, 1, 1], False, "non-negative"),
])
def test_align_bad_weights_raise(weights, sensitivity, match):
    u = np.eye(3)
    with pytest.raises(ValueError, match=match):
        align(u, u, weights, return_sensitivity=sensitivity)


# --- the spline's angular acceleration -----------------------------------------

@pytest.mark.parametrize("seed", range(10))
def test_spline_acceleration_is_rotation_splines_order_2(seed):
    rng = np.random.default_rng(seed)
    k = int(rng.integers(3, 12))
    t = np.cumsum(rng.uniform(0.05, 2, size=k))
    keys = Rotation.random(k, random_state=seed)
    if seed % 3 == 0:  # neighbours 1e-9 rad apart, as test_keyframe_methods' adversarial sets
        keys = Rotation.concatenate([keys[:2], keys[1] * Rotation.from_rotvec([1e-9, 0, 0]), keys[3:]])
    path = Keyframes(t, keys.as_quat(scalar_first=True), method="spline")
    times = np.concatenate((np.linspace(t[0], t[-1], 73), t))
    expected = RotationSpline(t, keys)(times, 2)
    np.testing.assert_allclose(path.accelerations(times), expected, atol=1e-9 * (1 + np.abs(expected).max()))


def test_world_acceleration_is_the_derivative_of_the_world_rate():
    t = np.array([0.0, 0.7, 1.5, 3.0, 3.2])
    path = Keyframes(t, random_quats(5, seed=8), method="spline")
    mid = np.array([0.3, 1.1, 2.2, 3.1])
    h = 1e-6
    slope = (path.rates(mid + h, frame="world") - path.rates(mid - h, frame="world")) / (2 * h)
    np.testing.assert_allclose(path.accelerations(mid, frame="world"), slope, atol=1e-6)


def test_slerp_acceleration_is_zero_and_others_say_they_have_none():
    path = Keyframes([0, 1, 2], random_quats(3, seed=2))
    np.testing.assert_array_equal(path.accelerations([0.5, 1.5]), 0.0)
    with pytest.raises(ValueError, match="spline and slerp"):
        Keyframes([0, 1, 2], random_quats(3, seed=2), method="squad").accelerations([0.5])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert Keyframes([0, 1, 2], random_quats(3), method="spline").accelerations([5.0]).tolist() == [[0, 0, 0]]
