"""Euler angles ⇄ unit quaternions (..., 4), scalar first, in all 24 conventions.

A sequence is three axis letters with no letter repeated next to itself:
the 6 Tait–Bryan sequences (XYZ XZY YXZ YZX ZXY ZYX, three different axes)
and the 6 proper Euler sequences (XYX XZX YXY YZY ZXZ ZYZ). As in scipy,
UPPER case means intrinsic (each turn about the axes as already rotated) and
lower case extrinsic (each turn about the fixed world axes). Angles are
listed in the order of the letters: intrinsic ``ZYX`` with (yaw, pitch,
roll) is R = Rz(yaw)·Ry(pitch)·Rx(roll), the same rotation as extrinsic
``xyz`` with (roll, pitch, yaw).

Ranges of :func:`euler_from_quat`: the first and third angle in (−180°, 180°];
the middle one in [−90°, 90°] (Tait–Bryan) or [0°, 180°] (proper Euler).

Gimbal lock: when the middle angle is ±90° (Tait–Bryan) or 0°/180° (proper
Euler) the first and third axes coincide and only one combination of the
first and third angles, their sum or their difference, is defined: which one
depends on the sequence and on the lock (:func:`lock_sign` derives it). The decomposition stays exact up to that point; only where the
middle angle is within :data:`DEGENERATE_RADIANS` of lock, so that the split
no longer changes the rotation in float64, is the third angle set to 0 and
the whole turn given to the first (scipy's rule).
"""

from __future__ import annotations

from functools import partial

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._blocks import blockwise
from ._angles import sin_cos, wrap_pi
from .quaternion import FloatArray, InvalidRotationError, as_quat, finish, hamilton
from . import tables

TAIT_BRYAN = ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX")
PROPER = ("XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ")
#: All 24 conventions: the 12 sequences intrinsic (upper case), then extrinsic.
SEQUENCES = TAIT_BRYAN + PROPER + tuple(s.lower() for s in TAIT_BRYAN + PROPER)

#: Middle angles this close to lock (radians) split the remaining turn in a
#: way float64 cannot see: setting the third angle to 0 there moves the
#: rotation by at most about twice this.
DEGENERATE_RADIANS = 5e-16

_AXIS = {"X": 0, "Y": 1, "Z": 2}


def check_seq(seq: str) -> str:
    """Return ``seq`` if it is one of :data:`SEQUENCES`, else raise ValueError."""
    if seq not in SEQUENCES:
        raise ValueError(
            f"Expected an Euler sequence of 3 axes such as ZYX (intrinsic) or xyz "
            f"(extrinsic), one of {' '.join(SEQUENCES)}; got {seq!r}"
        )
    return seq


def is_proper(seq: str) -> bool:
    """True for proper Euler sequences (first and last axis the same)."""
    return check_seq(seq)[0] == seq[2]


def _elementary(axis: int, sin: FloatArray, cos: FloatArray) -> FloatArray:
    q = np.zeros(sin.shape + (4,))
    q[..., 0] = cos
    q[..., axis + 1] = sin
    return q


def _from_euler_kernel(angles: FloatArray, out: FloatArray, *, seq: str, degrees: bool) -> None:
    s, c = sin_cos(angles / 2.0, degrees=degrees)
    first, second, third = (_elementary(_AXIS[letter], s[:, n], c[:, n]) for n, letter in enumerate(seq.upper()))
    if seq.isupper():
        # Intrinsic: each turn is about the already rotated axes, so it acts first.
        out[:] = hamilton(hamilton(first, second), third)
    else:
        out[:] = hamilton(third, hamilton(second, first))


@tables.tabular("quat", tables=("angles",), naming=tables.scalar_last_of)
def quat_from_euler(angles: ArrayLike, *, seq: str | None = None, degrees: bool = True, canonical: bool = True,
                    scalar_last: bool = False) -> FloatArray:
    """Unit quaternions (canonical unless ``canonical=False``) of Euler
    angles (..., 3), listed in the order of ``seq``: by default the one a
    table's column names say (``x1,y2,z3`` is extrinsic xyz), else ZYX.

    >>> import numpy as np
    >>> np.allclose(quat_from_euler([90, 0, 0]), [np.sqrt(0.5), 0, 0, np.sqrt(0.5)])  # yaw 90°
    True
    >>> np.allclose(quat_from_euler([10, 20, 30], seq="ZYX"),
    ...             quat_from_euler([30, 20, 10], seq="xyz"))
    True
    """
    if seq is None:
        seq = (tables.euler_seq_of(angles) if tables.is_table(angles) else None) or "ZYX"
    check_seq(seq)
    a = tables.read_euler(angles, seq) if tables.is_table(angles) else np.asarray(angles, dtype=np.float64)
    if a.ndim == 0 or a.shape[-1] != 3:
        raise ValueError(f"Expected Euler angles with shape (..., 3), got {a.shape}")
    flat = a.reshape(-1, 3)
    bad = ~np.isfinite(flat).all(axis=-1)
    if bad.any():
        raise InvalidRotationError.where(bad, lambda i: "Euler angles must be finite, found NaN or infinity")
    out = blockwise(partial(_from_euler_kernel, seq=seq, degrees=degrees), (flat,), 4)
    return finish(out.reshape(a.shape[:-1] + (4,)), canonical=canonical, scalar_last=scalar_last)


def _to_euler_kernel(q: FloatArray, out: FloatArray, *, seq: str, degrees: bool) -> None:
    extrinsic = seq.islower()
    axes = [_AXIS[letter] for letter in seq.upper()]
    # The method is stated for extrinsic sequences; an intrinsic one is the
    # reversed extrinsic sequence with its angles reversed.
    i, j, k = axes if extrinsic else axes[::-1]
    symmetric = i == k
    if symmetric:
        k = 3 - i - j
    sign = (i - j) * (j - k) * (k - i) // 2
    w, qi, qj, qk = q[:, 0], q[:, i + 1], q[:, j + 1], q[:, k + 1] * sign
    if symmetric:
        a, b, c, d = w, qi, qj, qk
    else:
        a, b, c, d = w - qj, qi + qk, qj + w, qk - qi
    half_sum = np.arctan2(b, a)
    half_diff = np.arctan2(d, c)
    norm_cd, norm_ab = np.sqrt(c * c + d * d), np.sqrt(a * a + b * b)
    middle = 2.0 * np.arctan2(norm_cd, norm_ab)
    at_zero = middle <= DEGENERATE_RADIANS
    at_pi = np.abs(middle - np.pi) <= DEGENERATE_RADIANS
    degenerate = at_zero | at_pi

    first, third = (0, 2) if extrinsic else (2, 0)
    out[:, first] = half_sum - half_diff
    out[:, third] = half_sum + half_diff
    if not symmetric:
        out[:, third] *= sign
    if degenerate.any():
        locked = np.where(at_zero, 2.0 * half_sum, 2.0 * half_diff * (-1.0 if extrinsic else 1.0))
        if not symmetric and not extrinsic:
            locked = locked * sign
        out[:, 0] = np.where(degenerate, locked, out[:, 0])
        out[:, 2] = np.where(degenerate, 0.0, out[:, 2])
    out[:, 0] = wrap_pi(out[:, 0])
    out[:, 2] = wrap_pi(out[:, 2])
    # 2·atan2(n_cd − n_ab, n_cd + n_ab) is middle − π/2 without the
    # subtraction, whose rounding gave −89.99999999999999 at exact lock.
    out[:, 1] = middle if symmetric else 2.0 * np.arctan2(norm_cd - norm_ab, norm_cd + norm_ab)
    if degrees:
        out[:, :3] = np.rad2deg(out[:, :3])
    out[:, :3] += 0.0  # no −0.0 (here, while the block is in cache)
    out[:, 3] = degenerate


@tables.tabular("euler", "degenerate", tables=("q",), naming=tables.seq_of)
def euler_from_quat(
    q: ArrayLike, *, seq: str = "ZYX", degrees: bool = True, return_degenerate: bool = False,
    scalar_last: bool = False,
) -> FloatArray | tuple[FloatArray, NDArray[np.bool_]]:
    """Euler angles (..., 3) in the order of ``seq`` of unit quaternions (..., 4).

    The direct method of Bernardes & Viollet (2022), as in scipy: the middle
    angle comes from atan2 of two norms, never from asin or acos, so it stays
    accurate up to gimbal lock. With ``return_degenerate`` also returns the
    mask of rows where the third angle was set to 0 (see the module's notes).

    >>> import numpy as np
    >>> q = quat_from_euler([10, 20, 30], seq="ZYX")
    >>> np.allclose(euler_from_quat(q, seq="ZYX"), [10, 20, 30])
    True
    >>> euler_from_quat(quat_from_euler([10, 90, 20]), return_degenerate=True)[1]
    array(True)
    """
    check_seq(seq)
    q = as_quat(q, scalar_last=scalar_last)
    # Column 3 carries the degenerate flag out of the kernel.
    out = blockwise(partial(_to_euler_kernel, seq=seq, degrees=degrees), (q.reshape(-1, 4),), 4)
    angles = out[:, :3].reshape(q.shape[:-1] + (3,))
    if return_degenerate:
        return angles, out[:, 3].astype(bool).reshape(q.shape[:-1])
    return angles


def gimbal_margin(angles: ArrayLike, *, seq: str = "ZYX", degrees: bool = True) -> FloatArray:
    """How far (in the angles' unit) the middle angle of Euler angles (..., 3)
    is from gimbal lock: from ±90° for Tait–Bryan, from 0° or 180° for proper
    Euler sequences. Works on any angles, not only those in the ranges of
    :func:`euler_from_quat`.

    >>> float(gimbal_margin([0, 89.5, 0], seq="ZYX"))
    0.5
    >>> float(gimbal_margin([0, 179.0, 0], seq="ZXZ"))
    1.0
    """
    middle = np.asarray(angles, dtype=np.float64)[..., 1]
    half_turn = 180.0 if degrees else np.pi
    # Lock is where cos (Tait–Bryan) or sin (proper) of the middle angle is 0:
    # the margin is the distance to the nearest such zero, in the input's own
    # unit so that 89.5° is exactly 0.5° away.
    offset = 0.0 if is_proper(seq) else half_turn / 2.0
    m = np.remainder(middle - offset, half_turn)
    return np.minimum(m, half_turn - m)


def lock_sign(seq: str, middle: ArrayLike, *, degrees: bool = True) -> NDArray[np.int8]:
    """The sign s (+1 or −1) such that, at the gimbal lock nearest each middle
    angle (...), only ``first + s·third`` of the Euler angles is defined.

    Derived, not tabulated: intrinsic ``abc`` is R = Ra(α)·Rb(β)·Rc(γ), and
    at lock Rb(β) turns the third axis c onto ±a, so Rb(β)·Rc(γ) =
    Ra(±γ)·Rb(β) and R = Ra(α ± γ)·Rb(β); s = a·Rb(β)c. Extrinsic ``abc`` is
    R = Rc(γ)·Rb(β)·Ra(α) = Rc(γ ± α)·Rb(β) with s = c·Rb(β)a. For a unit
    axis b ⟂ c, Rb(β)c = cos β·c + sin β·(b × c).

    >>> int(lock_sign("ZYX", 90)), int(lock_sign("ZYX", -90)), int(lock_sign("ZXZ", 0))
    (-1, 1, 1)
    """
    check_seq(seq)
    middle = np.asarray(middle, dtype=np.float64)
    half_turn = 180.0 if degrees else np.pi
    offset = 0.0 if is_proper(seq) else half_turn / 2.0
    lock = np.round((middle - offset) / half_turn) * half_turn + offset
    beta = np.radians(lock) if degrees else lock
    a, b, c = (np.eye(3)[_AXIS[letter]] for letter in seq.upper())
    turned, onto = (c, a) if seq.isupper() else (a, c)
    image = np.cos(beta)[..., None] * turned + np.sin(beta)[..., None] * np.cross(b, turned)
    return np.where(image @ onto >= 0, 1, -1).astype(np.int8)


def lock_combination(seq: str, sign: int) -> str:
    """The defined combination at lock, by the angles' names (``Z1 − X3``);
    with ``yaw − roll`` beside it for the aircraft sequences (ZYX, xyz)."""
    first, third = f"{seq[0]}1", f"{seq[2]}3"
    text = f"{first} {'+' if sign > 0 else '−'} {third}"
    if seq in ("ZYX", "xyz"):
        # ZYX lists (yaw, pitch, roll); extrinsic xyz lists (roll, pitch, yaw).
        named = ("yaw", "roll") if seq == "ZYX" else ("roll", "yaw")
        text += f" ({named[0]} {'+' if sign > 0 else '−'} {named[1]})"
    return text
