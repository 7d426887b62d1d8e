"""Spherical linear interpolation of unit quaternions (..., 4), scalar first.

slerp(q1, q2, t) = sin((1−t)ψ)/sin ψ · q1 + sin(tψ)/sin ψ · q2, cos ψ = q1·q2:
the constant-speed path from q1 (t = 0) to q2 (t = 1). By default q2's sign
is flipped when q1·q2 < 0, which takes the shorter way round (at most 180°);
``shortest=False`` keeps the signs as given. Two rotations 180° apart have
two equally short paths: :func:`ambiguous` flags them.
"""

from __future__ import annotations

from functools import partial

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._blocks import blockwise
from .quaternion import FloatArray, as_quat, broadcast_shape, finish
from . import tables

#: Relative rotations within about this many radians of 180° are ambiguous
#: for the shortest path (|q1·q2| below half of it).
AMBIGUOUS_RADIANS = 1e-9


def _times(t: ArrayLike, name: str = "t") -> FloatArray:
    t = np.asarray(t, dtype=np.float64)
    if not np.isfinite(t).all():
        raise ValueError(f"Expected finite {name}, got NaN or infinity")
    return t


@tables.tabular("quat", tables=("q1", "q2"), naming=tables.scalar_last_of)
def slerp(q1: ArrayLike, q2: ArrayLike, t: ArrayLike, *, shortest: bool = True, canonical: bool = True,
          scalar_last: bool = False) -> FloatArray:
    """Interpolate from q1 (t = 0) to q2 (t = 1); q1, q2 (..., 4) and t (...)
    broadcast together. t outside [0, 1] extrapolates along the same great
    circle. Output canonical unless ``canonical=False`` (which keeps the
    path's own signs, continuous in t).

    >>> import numpy as np
    >>> z90 = [np.sqrt(0.5), 0, 0, np.sqrt(0.5)]
    >>> z45 = [np.cos(np.pi / 8), 0, 0, np.sin(np.pi / 8)]
    >>> np.allclose(slerp([1.0, 0, 0, 0], z90, 0.5), z45)
    True
    """
    q1 = as_quat(q1, scalar_last=scalar_last, name="q1")
    q2 = as_quat(q2, scalar_last=scalar_last, name="q2")
    t = _times(t)
    broadcast_shape(q1=(q1.shape, 1), q2=(q2.shape, 1), t=(t.shape, 0))
    return finish(unit_slerp(q1, q2, t, shortest=shortest), canonical=canonical, scalar_last=scalar_last)


def _slerp_kernel(q1: FloatArray, q2: FloatArray, t: FloatArray, out: FloatArray, *, shortest: bool) -> None:
    w1, x1, y1, z1 = q1.T
    w2, x2, y2, z2 = q2.T
    t = t[:, 0]
    # r = q1⁻¹·q2, the relative rotation (q1 unit, so its inverse is its conjugate).
    rw = w1 * w2 + x1 * x2 + y1 * y2 + z1 * z2
    rx = w1 * x2 - x1 * w2 - y1 * z2 + z1 * y2
    ry = w1 * y2 + x1 * z2 - y1 * w2 - z1 * x2
    rz = w1 * z2 - x1 * y2 + y1 * x2 - z1 * w2
    sign = np.where(rw < 0, -1.0, 1.0) if shortest else np.ones_like(rw)
    rw = rw * sign
    vnorm = np.hypot(np.hypot(rx, ry), rz)  # no underflow for |v| of 1e-300 (a long path near a full turn)
    half = np.arctan2(vnorm, rw)
    # r^t = (cos tψ, sin tψ · v/|v|); sin(tψ)/|v| keeps full precision as |v|
    # → 0 (ψ ≈ |v| there). |v| = 0 with w < 0 is q2 = −q1 on the long path:
    # no axis, so the turn is about q1's own x axis.
    no_axis = vnorm == 0
    opposite = no_axis & (rw < 0)
    scale = sign * np.sin(t * half) / np.where(no_axis, 1.0, vnorm)
    pw = np.cos(t * half)
    px = np.where(opposite, np.sin(t * half), scale * rx)
    py = np.where(no_axis, 0.0, scale * ry)
    pz = np.where(no_axis, 0.0, scale * rz)
    # The sign folded into scale above turns r back into q1⁻¹·(±q2); pw needs none.
    out[:, 0] = w1 * pw - x1 * px - y1 * py - z1 * pz
    out[:, 1] = w1 * px + x1 * pw + y1 * pz - z1 * py
    out[:, 2] = w1 * py - x1 * pz + y1 * pw + z1 * px
    out[:, 3] = w1 * pz + x1 * py - y1 * px + z1 * pw
    # At t = 1 the key itself, not q1·r to within an ulp (t = 0 is exact already).
    end = t == 1.0
    if end.any():
        out[end] = q2[end] * sign[end, None]


def unit_slerp(q1: FloatArray, q2: FloatArray, t: FloatArray, *, shortest: bool = True) -> FloatArray:
    """:func:`slerp` of unit quaternions and finite t, unchecked, signs kept.

    Computed as q1·r^t with r = q1⁻¹·q2 the relative rotation: r's own axis
    and half-angle atan2(|v|, w) stay accurate at 0 and however close r is to
    a full turn (``shortest=False``), where sin((1−t)ψ)/sin ψ divides by
    nearly 0. Only r = −1 exactly (q2 = −q1) has no axis: the path then
    turns about q1's own x axis (see :func:`opposite`).
    """
    q1, q2, t = np.broadcast_arrays(q1, q2, np.asarray(t, dtype=np.float64)[..., None])
    shape = q1.shape
    flat = [a.reshape(-1, a.shape[-1]) for a in (q1, q2, t[..., :1])]
    return blockwise(partial(_slerp_kernel, shortest=shortest), tuple(flat), 4).reshape(shape)


def nlerp(q1: ArrayLike, q2: ArrayLike, t: ArrayLike, *, canonical: bool = True,
          scalar_last: bool = False) -> FloatArray:
    """The normalised linear blend ((1−t)·q1 + t·q2)/|…| on the shortest path
    (q2 flipped when q1·q2 < 0): the same ends and path as :func:`slerp`,
    cheaper, but not constant speed (fastest at the middle).

    >>> import numpy as np
    >>> z90 = [np.sqrt(0.5), 0, 0, np.sqrt(0.5)]
    >>> np.allclose(nlerp([1.0, 0, 0, 0], z90, 0.5), [np.cos(np.pi / 8), 0, 0, np.sin(np.pi / 8)])
    True
    """
    q1 = as_quat(q1, scalar_last=scalar_last, name="q1")
    q2 = as_quat(q2, scalar_last=scalar_last, name="q2")
    t = _times(t)
    broadcast_shape(q1=(q1.shape, 1), q2=(q2.shape, 1), t=(t.shape, 0))
    return finish(unit_nlerp(q1, q2, t), canonical=canonical, scalar_last=scalar_last)


def unit_nlerp(q1: FloatArray, q2: FloatArray, t: FloatArray) -> FloatArray:
    """:func:`nlerp` of unit quaternions and finite t, unchecked, signs kept
    (q1's hemisphere). The blend is 0 only for q2 = −q1 at t = ½ after the
    flip, which cannot happen: the flip makes q1·q2 ≥ 0."""
    t = np.asarray(t, dtype=np.float64)[..., None]
    q2 = np.where(np.sum(q1 * q2, axis=-1, keepdims=True) < 0, -q2, q2)
    mix = (1.0 - t) * q1 + t * q2
    return mix / np.sqrt(np.sum(mix * mix, axis=-1, keepdims=True))


def ambiguous(q1: ArrayLike, q2: ArrayLike) -> NDArray[np.bool_]:
    """Where the rotations q1 and q2 (..., 4) are 180° apart, so that the
    shortest slerp between them has no unique path.

    >>> bool(ambiguous([1.0, 0, 0, 0], [0.0, 0, 0, 1]))   # 180° about z
    True
    """
    dot = np.sum(as_quat(q1, name="q1") * as_quat(q2, name="q2"), axis=-1)
    return np.abs(dot) <= AMBIGUOUS_RADIANS / 2.0


def opposite(q1: ArrayLike, q2: ArrayLike) -> NDArray[np.bool_]:
    """Where q2 = −q1 exactly: the same rotation, whose long path (a full
    turn, ``shortest=False``) has no axis to follow.

    >>> bool(opposite([1.0, 0, 0, 0], [-1.0, 0, 0, 0])), bool(opposite([1.0, 0, 0, 0], [-1.0, 0, 0, 1e-8]))
    (True, False)
    """
    q1, q2 = as_quat(q1, name="q1"), as_quat(q2, name="q2")
    return np.all(q1 == -q2, axis=-1)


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


def _decimals(x: float) -> int | None:
    """Decimals of x as written in its shortest form ("0.01" → 2), or None
    when that form has an exponent or more digits than float64 holds."""
    text = repr(float(x))
    if "e" in text or "n" in text:
        return None
    whole, _, fraction = text.partition(".")
    fraction = fraction.rstrip("0")
    # 16 digits: TUM's epoch seconds with microseconds (1305031102.213354).
    return len(fraction) if len(whole.lstrip("-0")) + len(fraction) <= 16 else None


class Grid:
    """Sample times start + k·step (or start + k/fps), k = 0, 1, …, each
    computed from k, never accumulated, so the millionth sample is as exact
    as the first. When start and step are short decimals (0.01, epoch
    seconds with milliseconds) the times are rounded to their decimals:
    ``1700000000 + 5·0.01`` is ``1700000000.05``, the float the user means.

    A time within a few ulp of an end counts as on it, so keys at epoch
    seconds or nanosecond stamps never lose their last sample to rounding
    (issue 14: ``(end − start)·fps`` = 4.99999523 had dropped the last frame).

    >>> g = Grid(1700000000.0, step=0.01)
    >>> g.count_until(1700000000.05), g.times(4, 6).tolist()
    (6, [1700000000.04, 1700000000.05])
    >>> Grid(1305031102.213354, fps=100).times(170, 171).tolist()    # TUM's stamps
    [1305031103.913354]
    """

    def __init__(self, start: float, *, step: float | None = None, fps: float | None = None, per: float = 1.0):
        """``per``: time units a second, with ``fps`` (1e9 for ns stamps):
        sample k is start + k·per/fps, one rounding (k/30 s is k/30 exactly,
        as keys authored at 30 fps are; k·(1/30) is an ulp off at k = 23)."""
        if (step is None) == (fps is None) or not (step or fps) > 0:
            raise ValueError(f"Expected one positive step or fps, got step={step}, fps={fps}")
        self.start = float(start)
        self.step, self.fps, self.per = step, fps, float(per)
        self.spacing = step if step is not None else self.per / fps
        decimals = [_decimals(self.start), _decimals(self.spacing)]
        self.decimals = None if None in decimals else max(decimals)

    def times(self, first: int, stop: int) -> FloatArray:
        """The times of samples first, …, stop − 1."""
        k = np.arange(first, stop, dtype=np.float64)
        t = self.start + (k * self.step if self.step is not None else k * self.per / self.fps)
        if self.decimals is not None and self.decimals:
            # Only where t·10^d is an exact integer in float64, so that the
            # rounding lands on the double nearest the decimal.
            exact = np.abs(t) * 10.0**self.decimals < 2.0**53
            t = np.where(exact, np.round(t, self.decimals), t)
        return t

    def slack(self, end: float) -> float:
        """How close to ``end`` a sample counts as on it: a few ulp of the times."""
        return 8 * float(np.spacing(max(abs(self.start), abs(end), 1.0)))

    def count_until(self, end: float, *, inclusive: bool = True) -> int:
        """How many samples fall at or before ``end`` (within rounding), or
        strictly before it (less than the rounding) with ``inclusive=False``."""
        if not np.isfinite(end) or end < self.start - self.slack(end):
            return 0
        slack = self.slack(end) * (1 if inclusive else -1)
        k = int(np.floor((end - self.start) / self.spacing))
        while self.times(k + 1, k + 2)[0] <= end + slack:
            k += 1
        while k >= 0 and self.times(k, k + 1)[0] > end + slack:
            k -= 1
        return k + 1


def grid(start: float, stop: float, step: float) -> FloatArray:
    """start, start + step, … up to and including ``stop`` where it falls on
    the grid (within rounding, see :class:`Grid`); the last sample is
    ``stop`` itself when it stands for it.

    >>> grid(0.0, 1.0, 0.25).tolist(), grid(0.0, 0.3, 0.1).tolist()
    ([0.0, 0.25, 0.5, 0.75, 1.0], [0.0, 0.1, 0.2, 0.3])
    """
    g = Grid(start, step=step)
    return np.minimum(g.times(0, g.count_until(stop)), stop)
