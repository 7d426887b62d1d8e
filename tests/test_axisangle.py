import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import quatcli as qc
from tests.rotations import AXES, adversarial_quats, assert_same_rotation, random_quats, unit_quats


def test_quarter_turn_about_z_maps_x_to_y():
    q = qc.quat_from_axis_angle([0, 0, 1], 90)
    np.testing.assert_allclose(qc.rotate_points(q, [1, 0, 0]), [0, 1, 0], atol=1e-15)


def test_degrees_are_exact_at_right_angles():
    # cos 90° is 0 exactly, so a half turn has w = 0 and a unique canonical sign.
    q = qc.quat_from_axis_angle(AXES[:3], [180.0, 180.0, 180.0])
    np.testing.assert_array_equal(q[:, 0], 0.0)
    np.testing.assert_array_equal(qc.quat_from_axis_angle([0, 0, 1], -180, canonical=False), [0, 0, 0, -1])
    np.testing.assert_array_equal(qc.quat_from_axis_angle([0, 0, 1], -180), [0, 0, 0, 1])
    np.testing.assert_array_equal(qc.quat_from_axis_angle([1, 0, 0], 540, canonical=False), [0, -1, 0, 0])
    np.testing.assert_array_equal(qc.quat_from_axis_angle([1, 0, 0], 540), [0, 1, 0, 0])


def test_axis_need_not_be_unit():
    assert_same_rotation(qc.quat_from_axis_angle([0, 0, 7], 30), qc.quat_from_axis_angle([0, 0, 1], 30), atol=0)


def test_zero_axis():
    np.testing.assert_array_equal(qc.quat_from_axis_angle([0, 0, 0], 0), [1, 0, 0, 0])
    with pytest.raises(qc.InvalidRotationError, match="axis must be non-zero"):
        qc.quat_from_axis_angle([[0, 0, 1], [0, 0, 0]], [10, 10])


def test_non_finite_rejected():
    with pytest.raises(qc.InvalidRotationError, match="NaN or infinity"):
        qc.quat_from_axis_angle([0, 0, 1], np.inf)
    with pytest.raises(qc.InvalidRotationError, match="NaN or infinity"):
        qc.quat_from_rotvec([0, np.nan, 1])


@given(unit_quats())
def test_axis_angle_round_trip(q):
    axis, angle = qc.axis_angle_from_quat(q)
    assert 0 <= angle <= 180
    np.testing.assert_allclose(np.linalg.norm(axis), 1.0, rtol=1e-15)
    assert_same_rotation(qc.quat_from_axis_angle(axis, angle), q, atol=2e-15)


@given(unit_quats(), st.booleans())
def test_rotvec_round_trip(q, degrees):
    r = qc.rotvec_from_quat(q, degrees=degrees)
    assert_same_rotation(qc.quat_from_rotvec(r, degrees=degrees), q, atol=2e-15)


def test_rotvec_matches_scipy():
    q = np.concatenate((random_quats(2000, seed=11), adversarial_quats()))
    expected = Rotation.from_quat(q, scalar_first=True).as_rotvec(degrees=True)
    np.testing.assert_allclose(qc.rotvec_from_quat(q), expected, atol=1e-12)
    assert_same_rotation(qc.quat_from_rotvec(expected), q, atol=2e-15)


def test_tiny_angles_keep_relative_precision():
    # 1e-9 rad about x: no 0/0, and the vector part is exact to the last digit.
    q = qc.quat_from_rotvec([1e-9, 0, 0], degrees=False)
    assert q[1] == pytest.approx(0.5e-9, rel=1e-15)
    np.testing.assert_allclose(qc.rotvec_from_quat(q, degrees=False), [1e-9, 0, 0], rtol=1e-15)
    axis, angle = qc.axis_angle_from_quat(q, degrees=False)
    assert angle == pytest.approx(1e-9, rel=1e-15)
    np.testing.assert_allclose(axis, [1, 0, 0])


def test_identity_axis_angle_and_rotvec():
    axis, angle = qc.axis_angle_from_quat([1.0, 0, 0, 0])
    assert axis.tolist() == [1, 0, 0] and angle == 0
    np.testing.assert_array_equal(qc.rotvec_from_quat([1.0, 0, 0, 0]), [0, 0, 0])
    np.testing.assert_array_equal(qc.quat_from_rotvec([0.0, 0, 0]), [1, 0, 0, 0])


def test_radians_switch():
    assert_same_rotation(qc.quat_from_axis_angle([0, 1, 0], np.pi / 3, degrees=False),
                         qc.quat_from_axis_angle([0, 1, 0], 60), atol=1e-16)
