"""Spherical linear interpolation of unit quaternions (..., 4), scalar first.

slerp(q1, q2, t) = sin((1−t)ψ)/sin ψ · q1 + sin(tψ)/sin ψ · q2, cos ψ = q1·q2:
the constant-speed path from q1 (t = 0) to q2 (t = 1). By default q2's sign
is flipped when q1·q2 < 0, which takes the shorter way round (at most 180°);
``shortest=False`` keeps the signs as given. Two rotations 180° apart have
two equally short paths: :func:`ambiguous` flags them.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .quaternion import FloatArray

#: Below this ψ (radians, half the relative rotation angle), sin(tψ)/sin ψ
#: equals t to float64 precision, so the linear blend is used instead.
LINEAR_BELOW = 1e-8

#: Relative rotations within about this many radians of 180° are ambiguous
#: for the shortest path (|q1·q2| below half of it).
AMBIGUOUS_RADIANS = 1e-9


def _quats(q: ArrayLike) -> FloatArray:
    arr = np.asarray(q, dtype=np.float64)
    if arr.ndim == 0 or arr.shape[-1] != 4:
        raise ValueError(f"Expected quaternion with shape (..., 4), got {arr.shape}")
    return arr


def slerp(q1: ArrayLike, q2: ArrayLike, t: ArrayLike, *, shortest: bool = True) -> FloatArray:
    """Interpolate from unit q1 (t = 0) to unit q2 (t = 1); q1, q2 (..., 4)
    and t (...) broadcast together. t outside [0, 1] extrapolates along the
    same great circle.

    >>> import numpy as np
    >>> z90 = [np.sqrt(0.5), 0, 0, np.sqrt(0.5)]
    >>> z45 = [np.cos(np.pi / 8), 0, 0, np.sin(np.pi / 8)]
    >>> np.allclose(slerp([1.0, 0, 0, 0], z90, 0.5), z45)
    True
    """
    q1 = _quats(q1)
    q2 = _quats(q2)
    t = np.asarray(t, dtype=np.float64)[..., None]
    dot = np.sum(q1 * q2, axis=-1, keepdims=True)
    if shortest:
        q2 = np.where(dot < 0, -q2, q2)
    # ψ from the chord lengths is accurate near 0 and near π, unlike acos(dot).
    chord_minus = np.sqrt(np.sum((q1 - q2) ** 2, axis=-1, keepdims=True))
    chord_plus = np.sqrt(np.sum((q1 + q2) ** 2, axis=-1, keepdims=True))
    psi = 2.0 * np.arctan2(chord_minus, chord_plus)
    sin_psi = np.sin(psi)
    linear = psi < LINEAR_BELOW
    # q2 = −q1 with shortest=False: every great circle is a 360° path; take
    # the one through q1·i, a unit quaternion perpendicular to q1.
    opposite = (np.pi - psi) < LINEAR_BELOW
    safe = np.where(linear | opposite, 1.0, sin_psi)
    c1 = np.where(linear, 1.0 - t, np.sin((1.0 - t) * psi) / safe)
    c2 = np.where(linear, t, np.sin(t * psi) / safe)
    out = c1 * q1 + c2 * q2
    if opposite.any():
        perpendicular = np.stack((-q1[..., 1], q1[..., 0], -q1[..., 3], q1[..., 2]), axis=-1)
        around = np.cos(np.pi * t) * q1 + np.sin(np.pi * t) * perpendicular
        out = np.where(opposite, around, out)
    if linear.any():
        out = out / np.sqrt(np.sum(out * out, axis=-1, keepdims=True))
    return out


def ambiguous(q1: ArrayLike, q2: ArrayLike) -> NDArray[np.bool_]:
    """Where the rotations q1 and q2 (..., 4) are 180° apart, so that the
    shortest slerp between them has no unique path.

    >>> bool(ambiguous([1.0, 0, 0, 0], [0.0, 0, 0, 1]))   # 180° about z
    True
    """
    dot = np.sum(_quats(q1) * _quats(q2), axis=-1)
    return np.abs(dot) <= AMBIGUOUS_RADIANS / 2.0


def check_times(times: ArrayLike) -> FloatArray:
    """Return keyframe times (K,) as floats, or raise ValueError naming the
    first index where they are not finite and strictly increasing."""
    t = np.asarray(times, dtype=np.float64).reshape(-1)
    bad = np.flatnonzero(~np.isfinite(t))
    if bad.size:
        raise ValueError(f"keyframe times must be finite, found {t[bad[0]]} at index {bad[0]}")
    steps = np.flatnonzero(np.diff(t) <= 0)
    if steps.size:
        i = steps[0] + 1
        raise ValueError(
            f"keyframe times must increase strictly, found {t[i]:g} after {t[i - 1]:g} at index {i}"
        )
    return t


def resample(
    times: ArrayLike, keys: ArrayLike, query: ArrayLike, *, extrapolate: str = "error", shortest: bool = True
) -> FloatArray:
    """Piecewise slerp through keyframes: ``keys`` (K, 4) at strictly
    increasing ``times`` (K,), sampled at ``query`` (M,), on each segment the
    shortest path (or, ``shortest=False``, the one the keys' signs give).
    Outside [times[0], times[-1]] ``extrapolate="error"`` raises ValueError
    and ``"hold"`` holds the first or last key.

    >>> import numpy as np
    >>> keys = [[1.0, 0, 0, 0], [np.sqrt(0.5), 0, 0, np.sqrt(0.5)]]
    >>> np.allclose(resample([0, 2], keys, [1.0]), [[np.cos(np.pi / 8), 0, 0, np.sin(np.pi / 8)]])
    True
    """
    t = check_times(times)
    k = _quats(keys)
    if k.shape != (len(t), 4):
        raise ValueError(f"Expected keys with shape ({len(t)}, 4), got {k.shape}")
    if len(t) == 0:
        raise ValueError("Expected at least one keyframe, got none")
    s = np.asarray(query, dtype=np.float64).reshape(-1)
    if extrapolate not in ("error", "hold"):
        raise ValueError(f"Expected extrapolate 'error' or 'hold', got {extrapolate!r}")
    outside = (s < t[0]) | (s > t[-1]) | ~np.isfinite(s)
    if extrapolate == "error" and outside.any():
        first = s[np.flatnonzero(outside)[0]]
        raise ValueError(f"query time {first:g} is outside the keyframes' [{t[0]:g}, {t[-1]:g}]")
    s = np.clip(s, t[0], t[-1])
    if len(t) == 1:
        return np.repeat(k, len(s), axis=0)
    segment = np.clip(np.searchsorted(t, s, side="right") - 1, 0, len(t) - 2)
    local = (s - t[segment]) / (t[segment + 1] - t[segment])
    return slerp(k[segment], k[segment + 1], local, shortest=shortest)


def grid(start: float, stop: float, step: float) -> FloatArray:
    """start, start + step, … up to and including ``stop`` where it falls on
    the grid (within a millionth of a step, so 0.1-second steps reach 1.0).

    >>> grid(0.0, 1.0, 0.25).tolist()
    [0.0, 0.25, 0.5, 0.75, 1.0]
    """
    if not step > 0:
        raise ValueError(f"Expected a positive step, got {step}")
    count = int(np.floor((stop - start) / step + 1e-6)) + 1
    # The last sample may round past stop; it stands for stop itself.
    return np.minimum(start + step * np.arange(max(count, 0)), stop)
