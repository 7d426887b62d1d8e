import warnings

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import quatcli as qc
from tests.rotations import adversarial_quats, assert_same_rotation, random_quats, unit_quats


def scipy_quat(seq, angles):
    return Rotation.from_euler(seq, angles, degrees=True).as_quat(scalar_first=True)


def test_yaw_pitch_roll_closed_form():
    # ZYX intrinsic (yaw, pitch, roll) is Rz(yaw)·Ry(pitch)·Rx(roll).
    yaw, pitch, roll = 30.0, 20.0, 10.0
    rz = qc.quat_from_axis_angle([0, 0, 1], yaw)
    ry = qc.quat_from_axis_angle([0, 1, 0], pitch)
    rx = qc.quat_from_axis_angle([1, 0, 0], roll)
    expected = qc.multiply(rz, qc.multiply(ry, rx))
    assert_same_rotation(qc.quat_from_euler([yaw, pitch, roll]), expected, atol=1e-15)


def test_intrinsic_is_reversed_extrinsic():
    a = np.random.default_rng(12).uniform(-180, 180, size=(100, 3))
    for seq in qc.SEQUENCES[:12]:
        assert_same_rotation(qc.quat_from_euler(a, seq=seq), qc.quat_from_euler(a[:, ::-1], seq=seq[::-1].lower()),
                             atol=2e-15)


@pytest.mark.parametrize("seq", qc.SEQUENCES)
def test_all_24_conventions_match_scipy(seq):
    q = np.concatenate((random_quats(3000, seed=13), adversarial_quats()))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # scipy warns about its own gimbal-lock cases
        expected = Rotation.from_quat(q, scalar_first=True).as_euler(seq, degrees=True)
    angles = qc.euler_from_quat(q, seq=seq)
    # Same rotation back, through scipy: independent of our own quat_from_euler.
    assert_same_rotation(scipy_quat(seq, angles), q, atol=4e-15)
    # Away from lock the angles themselves agree (modulo the ±180° end).
    free = qc.gimbal_margin(expected, seq=seq) > 1e-3
    diff = np.abs((angles - expected + 180) % 360 - 180)
    assert diff[free].max() < 1e-9
    a = np.random.default_rng(14).uniform(-180, 180, size=(500, 3))
    assert_same_rotation(qc.quat_from_euler(a, seq=seq), scipy_quat(seq, a), atol=2e-15)


@pytest.mark.parametrize("seq", qc.SEQUENCES)
def test_ranges(seq):
    angles = qc.euler_from_quat(np.concatenate((random_quats(5000, seed=15), adversarial_quats())), seq=seq)
    assert ((angles[:, [0, 2]] > -180) & (angles[:, [0, 2]] <= 180)).all()
    if seq[0] == seq[2]:
        assert ((angles[:, 1] >= 0) & (angles[:, 1] <= 180)).all()
    else:
        assert ((angles[:, 1] >= -90) & (angles[:, 1] <= 90)).all()


@given(unit_quats(), st.sampled_from(qc.SEQUENCES), st.booleans())
def test_round_trip(q, seq, degrees):
    angles = qc.euler_from_quat(q, seq=seq, degrees=degrees)
    assert_same_rotation(qc.quat_from_euler(angles, seq=seq, degrees=degrees), q, atol=4e-15)


@pytest.mark.parametrize("seq", ["ZYX", "xyz", "ZXZ", "yzy"])
@pytest.mark.parametrize("offset", [0.0, 1e-7, -1e-7])
def test_near_gimbal_lock_stays_exact(seq, offset):
    # Approach each lock from inside the middle angle's range.
    if seq[0] == seq[2]:
        middles = (abs(offset), np.pi - abs(offset))
    else:
        middles = (np.pi / 2 - abs(offset), -np.pi / 2 + abs(offset))
    for middle in middles:
        q = qc.quat_from_euler([0.7, middle, -0.4], seq=seq, degrees=False)
        angles, degenerate = qc.euler_from_quat(q, seq=seq, degrees=False, return_degenerate=True)
        # At lock compare rotations, not angles: only the rotation is defined.
        assert_same_rotation(qc.quat_from_euler(angles, seq=seq, degrees=False), q, atol=2e-15)
        assert bool(degenerate) == (offset == 0.0)
        if offset == 0.0:
            assert angles[2] == 0.0  # the documented rule: the third angle is set to 0
        else:
            np.testing.assert_allclose(angles, [0.7, middle, -0.4], atol=1e-8)


def test_exact_lock_matches_scipy_rule():
    q = qc.quat_from_euler([10, 90, 20])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        expected = Rotation.from_quat(q, scalar_first=True).as_euler("ZYX", degrees=True)
    np.testing.assert_allclose(qc.euler_from_quat(q), expected, atol=1e-12)
    np.testing.assert_allclose(qc.euler_from_quat(q), [-10, 90, 0], atol=1e-12)


def test_gimbal_margin():
    m = qc.gimbal_margin([[0, 89.5, 0], [0, -90.25, 0], [0, 0, 0]], seq="ZYX")
    np.testing.assert_allclose(m, [0.5, 0.25, 90])
    np.testing.assert_allclose(qc.gimbal_margin([[0, 0.5, 0], [0, 179, 0], [0, 90, 0]], seq="zxz"), [0.5, 1, 90])
    assert qc.gimbal_margin([0, np.pi / 2, 0], seq="ZYX", degrees=False) == 0.0


def test_bad_sequence_names_the_choices():
    with pytest.raises(ValueError, match=r"got 'ZZX'"):
        qc.quat_from_euler([0, 0, 0], seq="ZZX")
    with pytest.raises(ValueError, match="XYZ"):
        qc.euler_from_quat([1, 0, 0, 0], seq="Zyx")


def test_non_finite_angles_rejected():
    with pytest.raises(qc.InvalidRotationError, match="NaN or infinity"):
        qc.quat_from_euler([[0, 0, 0], [0, np.nan, 0]])
