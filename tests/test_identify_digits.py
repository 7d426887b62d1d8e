"""identify's digit bounds, float32 logs, normalised pastes and mirror
readings (issue 20 item 6, SPEC §9). The rotations are made with scipy;
the texts are what each logger prints."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from quatcli.cli.identify import printed_digits
from tests.cli_helpers import run


def best(*texts, extra=()):
    result = run("identify", *texts, *extra)
    assert result.exit_code == 0, result.output
    header, first = result.stdout.splitlines()[:2]
    return first, result


@pytest.mark.parametrize("seed", range(6))
def test_float32_quaternions_as_px4_and_phones_log_them_are_identified(seed):
    r = Rotation.random(random_state=seed)
    q = r.as_quat(scalar_first=True).astype(np.float32)
    q = (q * np.float32(1 + 1.2e-7 * (seed % 3 - 1))).astype(np.float32)  # a float32 filter's norm drift
    drift = abs(np.linalg.norm(q.astype(float)) - 1)
    assert 2 * 0.5e-9 * 4 < drift or seed % 3 == 1  # beyond what 9 printed digits alone allow
    logged = " ".join(f"{v:.9g}" for v in q)
    euler = ",".join(f"{v:.4f}" for v in r.as_euler("ZYX", degrees=True))
    first, _ = best(logged, euler)
    assert '"quaternion w,x,y,z"' in first and "euler ZYX (intrinsic), degrees" in first
    residual = float(first.split(",")[1])
    assert residual < 1e-3  # degrees: the Euler text's 4 decimals


def test_digits_are_counted_per_number_and_significant_digits_say_float32():
    decimals, significant = printed_digits("0.7071068, 0, 0, 0.7071068")
    assert decimals == [7, 7, 7, 7] and significant == 7
    assert printed_digits("1.5e-3 2 3")[0] == [4, 4, 4]
    assert printed_digits("90 0 0") == ([6, 6, 6], 2)
    assert printed_digits("0.5 0.25 0.125 0.8")[0] == [1, 2, 3, 1]


def test_a_quaternion_far_from_unit_is_read_normalised_and_says_so():
    unit = Rotation.from_quat([1, 2, 3, 4], scalar_first=True).as_quat(scalar_first=True)
    first, _ = best("1,2,3,4", ",".join(f"{v:.9f}" for v in unit))  # glm's quat(1, 2, 3, 4): w first
    assert "normalised from norm 5.47723" in first and '"quaternion w,x,y,z (normalised' in first


def test_tol_widens_the_norm_gate_too():
    off = "1.001,0,0,0"  # norm 1.001: 3 decimals allow 0.0005
    first, _ = best(off, "0,0,0", extra=["--tol", "0.1"])
    assert "normalised" not in first.split('"')[1]
    plain, _ = best(off, "0,0,0")
    assert "normalised from norm 1.001" in plain


def test_unitys_numbers_against_threejss_are_one_rotation_mirrored():
    r = Rotation.from_euler("xyz", [20, -35, 50], degrees=True)  # a rotation in three.js's right-handed axes
    three = r.as_quat()
    unity = three * [1, -1, -1, 1]  # UnityGLTF: (x, −y, −z, w) between the two handednesses
    first, result = best(" ".join(f"{v:.7f}" for v in three), " ".join(f"{v:.7f}" for v in unity))
    assert "mirrored" in first and "quaternion x,y,z,w" in first
    assert "mirrored" not in first.split('"')[1]  # the first text is read as written
    same, _ = best(" ".join(f"{v:.7f}" for v in three), " ".join(f"{v:.7f}" for v in three))
    assert "mirrored" not in same  # the same numbers: no mirror needed, listed first


def test_scipy_issue_12304s_pair_is_one_rotation():
    """scipy issue 12304: a w,x,y,z quaternion printed with 4 to 8 digits and
    the 9-number matrix the reporter's formula made of it. The matrix is off
    a rotation by 9.3e-7 (the quaternion's norm is 0.99999988), more than its
    own 8 decimals allow: read as the nearest rotation, it agrees with the
    quaternion read w first, 4.7e-6° apart as scipy measures them."""
    q = np.array([0.1729, -0.00259987, 0.984729, 0.0201838])
    m = np.array([[-0.94019718, -0.01209989, 0.34041434], [0.00185922, 0.99917171, 0.04065018],
                  [-0.34062424, 0.03885211, -0.93939593]])
    scipy_angle = np.degrees((Rotation.from_quat(q, scalar_first=True).inv() * Rotation.from_matrix(m)).magnitude())
    first, result = best(",".join(map(str, q)), ",".join(map(str, m.flatten())))
    assert '"quaternion w,x,y,z"' in first and "matrix, active (the nearest rotation: off one by 9.3e-07)" in first
    assert float(first.split(",")[1]) == pytest.approx(scipy_angle, abs=1e-6)
    # Read x,y,z,w (scipy's from_quat default, the issue's mistake) it is no rotation of that matrix.
    assert "quaternion x,y,z,w" not in result.stdout


def test_equal_numbers_from_programs_of_both_hands_are_listed_as_mirror_images():
    """Unity (left-handed) and three.js (right-handed) printing the same
    x,y,z,w: each hand's presets in rows of their own, and a row pairing the
    two marked as mirror images, never one row that mixes them."""
    q = Rotation.from_euler("xyz", [20, -35, 50], degrees=True).as_quat()
    text = " ".join(f"{v:.7f}" for v in q)
    out = run("identify", text, text, "--format", "csv")
    assert out.exit_code == 0
    import csv
    rows = list(csv.DictReader(out.stdout.splitlines()))
    for row in rows:
        one, two = row["presets 1"].split(), row["presets 2"].split()
        mirror = "mirror image" in row["reading 2"]
        assert ("unity" in one) == (("unity" in two) != mirror), row  # one hand a row, or marked mirror images
        assert not ({"unity", "threejs"} <= set(one) or {"unity", "threejs"} <= set(two))
    assert any("mirror image" in row["reading 2"] and "unity" in row["presets 1"] and "threejs" in row["presets 2"]
               for row in rows)
