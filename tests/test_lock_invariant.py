"""SPEC §19: at gimbal lock the warning names the combination of the first
and third angles that survives, derived for the sequence and the lock at
hand. Checked for all 24 sequences at both locks against scipy: turning the
two angles so that the named combination stays fixed keeps the rotation;
turning them so that the other combination stays fixed does not."""

from __future__ import annotations

import re

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from quatcli.core.euler import SEQUENCES, is_proper, lock_sign
from tests.cli_helpers import numbers, run

CASES = [(seq, lock) for seq in SEQUENCES for lock in ((0.0, 180.0) if is_proper(seq) else (90.0, -90.0))]


def _angle_between(a: Rotation, b: Rotation) -> float:
    return float(np.degrees((a.inv() * b).magnitude()))


def _warning_combination(seq: str, lock: float) -> int:
    """The sign the CLI's warning states for e:SEQ:10,lock,20, read from its text."""
    result = run("euler", f"e:{seq}:10,{lock:g},20", "--seq", seq)
    assert result.exit_code == 0, result.output
    first, third = re.escape(f"{seq[0]}1"), re.escape(f"{seq[2]}3")
    found = re.search(rf"at lock \([^)]*\) only {first} ([+−]) {third}\b[^,]* is defined", result.output)
    assert found, result.output
    return 1 if found.group(1) == "+" else -1


def test_there_are_48_cases():
    assert len(CASES) == 48


@pytest.mark.parametrize("seq, lock", CASES, ids=[f"{s}@{m:g}" for s, m in CASES])
def test_the_named_combination_is_the_one_that_survives(seq, lock):
    sign = _warning_combination(seq, lock)
    assert sign == int(lock_sign(seq, lock))
    base = Rotation.from_euler(seq, [10.0, lock, 20.0], degrees=True)
    # first + s·third kept: (10 + d) + s·(20 − s·d) = 10 + 20s.
    for d in (7.0, -33.0, 120.0):
        kept = Rotation.from_euler(seq, [10.0 + d, lock, 20.0 - sign * d], degrees=True)
        assert _angle_between(base, kept) < 1e-9
        # The other combination kept instead moves the rotation by 2d about the locked axis.
        other = Rotation.from_euler(seq, [10.0 + d, lock, 20.0 + sign * d], degrees=True)
        assert _angle_between(base, other) == pytest.approx(abs(((2 * d + 180) % 360) - 180), abs=1e-9)


@pytest.mark.parametrize("seq, lock", CASES, ids=[f"{s}@{m:g}" for s, m in CASES])
def test_the_first_angle_written_carries_the_combination(seq, lock):
    sign = int(lock_sign(seq, lock))
    out = numbers(run("euler", f"e:{seq}:10,{lock:g},20", "--seq", seq, "--quiet").output)[0]
    assert out[2] == 0
    assert out[0] == pytest.approx(((10 + sign * 20 + 180) % 360) - 180, abs=1e-9)
    got = Rotation.from_euler(seq, out, degrees=True)
    assert _angle_between(got, Rotation.from_euler(seq, [10.0, lock, 20.0], degrees=True)) < 1e-9


@pytest.mark.parametrize("seq, lock", CASES[::5], ids=[f"{s}@{m:g}" for s, m in CASES[::5]])
def test_near_lock_names_the_lock_nearest(seq, lock):
    middle = lock - 0.5 if lock > 0 else lock + 0.5
    result = run("euler", f"e:{seq}:10,{middle:g},20", "--seq", seq)
    sign = "+" if lock_sign(seq, lock) > 0 else "−"
    assert f"only {seq[0]}1 {sign} {seq[2]}3" in result.output and "would be defined" in result.output


def test_the_aircraft_names_are_given_beside_the_columns():
    result = run("euler", "e:ZYX:10,90,20")
    assert "only Z1 − X3 (yaw − roll) is defined" in result.output
    assert numbers(result.output.splitlines()[-1]).tolist() == [[-10, 90, 0]]
    assert "(yaw + roll)" in run("euler", "e:ZYX:10,-90,20").output


def test_radians_name_the_lock_in_radians():
    result = run("euler", "--radians", f"e:ZYX:0.1,{np.pi / 2!r},0.2")
    assert "at lock (+π/2) only Z1 − X3" in result.output
