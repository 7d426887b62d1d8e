import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation, Slerp

import quatcli as qc
from tests.rotations import assert_same_rotation, random_quats, unit_quats

Z90 = qc.quat_from_axis_angle([0, 0, 1], 90)


def test_midpoint_is_half_angle():
    assert_same_rotation(qc.slerp([1.0, 0, 0, 0], Z90, 0.5), qc.quat_from_axis_angle([0, 0, 1], 45), atol=5e-16)


def test_endpoints():
    p, q = random_quats(100, seed=16), random_quats(100, seed=17)
    assert_same_rotation(qc.slerp(p, q, 0.0), p, atol=1e-15)
    assert_same_rotation(qc.slerp(p, q, 1.0), q, atol=2e-15)


@given(unit_quats(), unit_quats(), st.floats(0, 1))
def test_constant_speed_along_the_geodesic(p, q, t):
    total = qc.distance(p, q, degrees=False)
    mid = qc.slerp(p, q, t)
    np.testing.assert_allclose(np.linalg.norm(mid), 1.0, rtol=1e-14)
    np.testing.assert_allclose(qc.distance(p, mid, degrees=False), t * total, atol=1e-12)
    np.testing.assert_allclose(qc.distance(mid, q, degrees=False), (1 - t) * total, atol=1e-12)


def test_shortest_path_flips_sign():
    far = qc.quat_from_axis_angle([0, 0, 1], 270, canonical=False)  # same as −90°: shortest goes the other way
    assert_same_rotation(qc.slerp([1.0, 0, 0, 0], far, 0.5), qc.quat_from_axis_angle([0, 0, 1], -45), atol=1e-15)
    # --long keeps the given signs: halfway along 270° is 135°.
    assert_same_rotation(qc.slerp([1.0, 0, 0, 0], far, 0.5, shortest=False),
                         qc.quat_from_axis_angle([0, 0, 1], 135), atol=1e-15)


def test_nearly_equal_inputs_do_not_divide_by_zero():
    p = np.array([1.0, 0, 0, 0])
    for eps in (0.0, 1e-300, 1e-12, 1e-9):
        q = qc.quat_from_axis_angle([0, 0, 1], eps, degrees=False)
        out = qc.slerp(p, q, np.linspace(0, 1, 5))
        assert np.isfinite(out).all()
        np.testing.assert_allclose(qc.angle(out, degrees=False), eps * np.linspace(0, 1, 5) if eps > 1e-200 else 0, atol=1e-17)


def test_opposite_signs_with_long_path_is_finite():
    p = np.array([1.0, 0, 0, 0])
    out = qc.slerp(p, -p, np.linspace(0, 1, 5), shortest=False)
    assert np.isfinite(out).all()
    np.testing.assert_allclose(np.linalg.norm(out, axis=-1), 1.0)


def test_ambiguous_when_180_apart():
    assert qc.ambiguous([1.0, 0, 0, 0], qc.quat_from_axis_angle([1, 1, 0], 180))
    assert not qc.ambiguous([1.0, 0, 0, 0], qc.quat_from_axis_angle([1, 1, 0], 179.9))


def test_resample_matches_scipy():
    keys = random_quats(20, seed=18)
    times = np.cumsum(np.random.default_rng(19).uniform(0.1, 1.0, size=20))
    query = np.random.default_rng(20).uniform(times[0], times[-1], size=1000)
    expected = Slerp(times, Rotation.from_quat(keys, scalar_first=True))(query).as_quat(scalar_first=True)
    assert_same_rotation(qc.resample(times, keys, query), expected, atol=1e-12)
    assert_same_rotation(qc.resample(times, keys, times), keys, atol=2e-15)


def test_resample_outside_keys():
    keys = random_quats(3, seed=21)
    with pytest.raises(ValueError, match=r"query time 5 is outside the keyframes' \[0, 2\]"):
        qc.resample([0, 1, 2], keys, [1.0, 5.0])
    held = qc.resample([0, 1, 2], keys, [-1.0, 9.0], extrapolate="hold")
    assert_same_rotation(held, keys[[0, 2]], atol=0)


@pytest.mark.parametrize("times, found", [([0, 1, 1], "found 1 after 1 at index 2"), ([0, 2, 1], "found 1 after 2")])
def test_times_must_increase(times, found):
    with pytest.raises(ValueError, match=found):
        qc.resample(times, random_quats(3), [0.5])


def test_grid_includes_last_when_on_grid():
    np.testing.assert_allclose(qc.core.interpolate.grid(0.0, 1.0, 0.1), np.linspace(0, 1, 11))
    np.testing.assert_allclose(qc.core.interpolate.grid(0.0, 1.05, 0.5), [0, 0.5, 1.0])
    assert qc.core.interpolate.grid(0.0, 1.0, 0.1)[-1] <= 1.0
