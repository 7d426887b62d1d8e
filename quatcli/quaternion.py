"""The hub: unit quaternions as float arrays of shape (..., 4).

Conventions, shared by every function in quatcli:

* Hamilton algebra, i² = j² = k² = ijk = −1.
* Scalar first, ``(w, x, y, z)``; :func:`to_scalar_last` and
  :func:`from_scalar_last` reorder for ROS, scipy, Unity and Eigen's coeffs.
* A unit quaternion q = (cos θ/2, sin θ/2 · â) is the *active* rotation by θ
  about â (right-handed): it maps a point p to q p q⁻¹.
* ``multiply(q2, q1)`` is "first q1, then q2", matching matrices: R2 @ R1.
* q and −q are the same rotation; :func:`canonical` picks w ≥ 0.

Every function is vectorised over the leading axes and broadcasts like numpy.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]

#: How far a quaternion's norm may be from 1 before normalising it deserves a warning.
UNIT_TOLERANCE = 1e-6


class InvalidRotationError(ValueError):
    """Some rows of an input are not rotations.

    ``rows`` holds the indices (along the leading axis) of every bad row and
    ``reasons`` one message per bad row, saying what was expected and what was
    found, so that a caller can keep the good rows and report the bad ones.
    """

    def __init__(self, rows: Sequence[int] | NDArray[np.intp], reasons: Sequence[str]):
        self.rows = np.asarray(rows, dtype=np.intp).reshape(-1)
        self.reasons = list(reasons)
        first = f"row {self.rows[0]}: {self.reasons[0]}" if self.rows.size else "invalid rotation"
        more = f" (and {len(self.reasons) - 1} more bad rows)" if len(self.reasons) > 1 else ""
        super().__init__(first + more)

    @classmethod
    def where(cls, bad: NDArray[np.bool_], describe) -> InvalidRotationError:
        """Build the error for the rows flagged in the 1-D mask ``bad``;
        ``describe(i)`` gives the reason for row ``i``."""
        rows = np.flatnonzero(bad)
        return cls(rows, [describe(int(i)) for i in rows])


def _as_float(q: ArrayLike, width: int, name: str) -> FloatArray:
    arr = np.asarray(q, dtype=np.float64)
    if arr.ndim == 0 or arr.shape[-1] != width:
        raise ValueError(f"Expected {name} with shape (..., {width}), got {arr.shape}")
    return arr


def unit_and_norm(a: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Unit vectors and Euclidean norms over the last axis of finite arrays,
    without the overflow (1e308) or underflow (1e-160, subnormals) of summing
    squares: each row is divided by its largest component first. Zero rows
    give a zero vector and norm 0."""
    scale = np.max(np.abs(a), axis=-1, keepdims=True)
    scaled = a / np.where(scale > 0, scale, 1.0)
    length = np.sqrt(np.sum(scaled * scaled, axis=-1, keepdims=True))
    unit = scaled / np.where(length > 0, length, 1.0)
    return unit, (scale * length)[..., 0]


def identity(n: int | None = None) -> FloatArray:
    """The identity rotation, shape (4,) or (n, 4).

    >>> identity(2).tolist()
    [[1.0, 0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0]]
    """
    if n is None:
        return np.array([1.0, 0.0, 0.0, 0.0])
    out = np.zeros((n, 4))
    out[:, 0] = 1.0
    return out


def multiply(p: ArrayLike, q: ArrayLike) -> FloatArray:
    """Hamilton product p·q: the rotation "first q, then p".

    >>> import numpy as np
    >>> z90 = np.array([np.sqrt(0.5), 0, 0, np.sqrt(0.5)])
    >>> np.allclose(multiply(z90, z90), [0, 0, 0, 1])   # 90° + 90° about z = 180°
    True
    """
    p = _as_float(p, 4, "quaternion")
    q = _as_float(q, 4, "quaternion")
    pw, px, py, pz = np.moveaxis(p, -1, 0)
    qw, qx, qy, qz = np.moveaxis(q, -1, 0)
    return np.stack(
        (
            pw * qw - px * qx - py * qy - pz * qz,
            pw * qx + px * qw + py * qz - pz * qy,
            pw * qy - px * qz + py * qw + pz * qx,
            pw * qz + px * qy - py * qx + pz * qw,
        ),
        axis=-1,
    )


def conjugate(q: ArrayLike) -> FloatArray:
    """(w, −x, −y, −z): the inverse of a *unit* quaternion.

    >>> conjugate([1.0, 2.0, 3.0, 4.0]).tolist()
    [1.0, -2.0, -3.0, -4.0]
    """
    out = np.array(_as_float(q, 4, "quaternion"), copy=True)
    out[..., 1:] *= -1.0
    return out


def inverse(q: ArrayLike) -> FloatArray:
    """q⁻¹ = q* / |q|², for quaternions of any non-zero norm.

    >>> import numpy as np
    >>> q = np.array([1.0, 2.0, 3.0, 4.0])
    >>> np.allclose(multiply(q, inverse(q)), [1, 0, 0, 0])
    True
    """
    q = _as_float(q, 4, "quaternion")
    return conjugate(q) / np.sum(q * q, axis=-1, keepdims=True)


def norm(q: ArrayLike) -> FloatArray:
    """Euclidean norm over the last axis, shape (...)."""
    q = _as_float(q, 4, "quaternion")
    return np.sqrt(np.sum(q * q, axis=-1))


def check_quat(q: ArrayLike) -> FloatArray:
    """Validate quaternions and return their norms, shape (...).

    Raises :class:`InvalidRotationError` (a ``ValueError``) naming every row
    that is zero or holds NaN or infinity: none of those is a rotation.
    Callers decide what a norm far from 1 deserves (quatcli warns when it is
    off by more than :data:`UNIT_TOLERANCE`).

    >>> check_quat([[0.0, 0.0, 0.0, 2.0]]).tolist()
    [2.0]
    >>> check_quat([[0.0, 0.0, 0.0, 0.0]])
    Traceback (most recent call last):
    ...
    quatcli.quaternion.InvalidRotationError: row 0: a quaternion must be non-zero, found norm 0
    """
    q = _as_float(q, 4, "quaternion")
    flat = q.reshape(-1, 4)
    with np.errstate(over="ignore", invalid="ignore"):
        squares = np.sum(flat * flat, axis=-1)
    # Summing squares is exact enough unless it overflowed, underflowed or met
    # NaN: only those rows take the scaled (slower) path.
    plain = (squares > 1e-290) & (squares < 1e290)
    norms = np.sqrt(squares)
    if not plain.all():
        odd = ~plain
        finite = np.isfinite(flat[odd]).all(axis=-1)
        _, norms[odd] = unit_and_norm(np.where(finite[:, None], flat[odd], 0.0))
        norms[np.flatnonzero(odd)[~finite]] = np.nan
    finite = np.isfinite(norms)
    bad = ~finite | (norms == 0)
    if bad.any():
        raise InvalidRotationError.where(
            bad,
            lambda i: "a quaternion must be finite, found NaN or infinity"
            if not finite[i]
            else "a quaternion must be non-zero, found norm 0",
        )
    return norms.reshape(q.shape[:-1])


def normalize(q: ArrayLike) -> FloatArray:
    """Scale quaternions to unit norm, after :func:`check_quat`.

    >>> normalize([0.0, 0.0, 0.0, 2.0]).tolist()
    [0.0, 0.0, 0.0, 1.0]
    """
    q = _as_float(q, 4, "quaternion")
    check_quat(q)
    return unit_and_norm(q)[0]


def canonical(q: ArrayLike) -> FloatArray:
    """The sign of each quaternion that makes w ≥ 0.

    When w is exactly 0 (a 180° turn) the first non-zero of x, y, z is made
    positive, as scipy does, so every rotation has exactly one canonical form.

    >>> canonical([-0.5, 0.5, -0.5, 0.5]).tolist()
    [0.5, -0.5, 0.5, -0.5]
    >>> canonical([0.0, 0.0, -1.0, 0.0]).tolist()[2]
    1.0
    """
    q = _as_float(q, 4, "quaternion")
    w, x, y, z = np.moveaxis(q, -1, 0)
    flip = (w < 0) | (
        (w == 0) & ((x < 0) | ((x == 0) & ((y < 0) | ((y == 0) & (z < 0)))))
    )
    return np.where(flip[..., None], -q, q)


def continuous(q: ArrayLike, previous: ArrayLike | None = None) -> FloatArray:
    """Flip signs along a series (N, 4) so each row is in the hemisphere of the
    one before it (q_i · q_{i−1} ≥ 0): no jumps when plotting components.

    ``previous`` is the row that came before the series (for a stream read in
    chunks); the first row keeps its sign when it is not given.

    >>> continuous([[1.0, 0, 0, 0], [-1.0, 0, 0, 0], [1.0, 0, 0, 0]])[:, 0].tolist()
    [1.0, 1.0, 1.0]
    """
    q = _as_float(q, 4, "quaternion")
    if q.ndim != 2:
        raise ValueError(f"Expected a series of quaternions with shape (N, 4), got {q.shape}")
    if len(q) == 0:
        return q.copy()
    before = q[:1] if previous is None else _as_float(previous, 4, "quaternion").reshape(1, 4)
    prev_rows = np.concatenate((before, q[:-1]))
    # The flip of row i is the product of the raw sign changes up to i, since
    # (c_i q_i)·(c_{i−1} q_{i−1}) = c_i c_{i−1} (q_i·q_{i−1}).
    steps = np.where(np.sum(q * prev_rows, axis=-1) < 0, -1.0, 1.0)
    return q * np.cumprod(steps)[:, None]


def rotate_points(q: ArrayLike, points: ArrayLike) -> FloatArray:
    """Apply the active rotation q to points: p ↦ q p q⁻¹ = R·p.

    ``q`` (..., 4) must be unit; ``points`` (..., 3); the two broadcast.

    >>> import numpy as np
    >>> z90 = np.array([np.sqrt(0.5), 0, 0, np.sqrt(0.5)])
    >>> np.allclose(rotate_points(z90, [1.0, 0, 0]), [0, 1, 0])   # x ↦ y
    True
    """
    q = _as_float(q, 4, "quaternion")
    p = _as_float(points, 3, "points")
    w = q[..., :1]
    v = q[..., 1:]
    # Rodrigues in quaternion form: 15 multiplies instead of two full products.
    t = 2.0 * np.cross(v, p)
    return p + w * t + np.cross(v, t)


def angle(q: ArrayLike) -> FloatArray:
    """Rotation angle in radians, in [0, π], of unit quaternions.

    Uses atan2 rather than acos(w), which loses half the digits near 0.

    >>> import numpy as np
    >>> float(np.degrees(angle([np.sqrt(0.5), 0, 0, np.sqrt(0.5)])))
    90.0
    """
    q = _as_float(q, 4, "quaternion")
    vnorm = np.sqrt(np.sum(q[..., 1:] ** 2, axis=-1))
    return 2.0 * np.arctan2(vnorm, np.abs(q[..., 0]))


def distance(p: ArrayLike, q: ArrayLike) -> FloatArray:
    """The angle in radians, in [0, π], of the rotation taking p to q, for unit
    quaternions, whatever their signs.

    >>> import numpy as np
    >>> q = np.array([0.5, 0.5, 0.5, 0.5])
    >>> float(distance(q, -q))
    0.0
    """
    p = _as_float(p, 4, "quaternion")
    q = _as_float(q, 4, "quaternion")
    minus = np.sqrt(np.sum((p - q) ** 2, axis=-1))
    plus = np.sqrt(np.sum((p + q) ** 2, axis=-1))
    # |p ∓ q| = 2 sin(φ/4), 2 cos(φ/4) for the relative angle φ: well
    # conditioned at 0 and at 180°, where 2·acos(|p·q|) is not.
    return 4.0 * np.arctan2(np.minimum(minus, plus), np.maximum(minus, plus))


def to_scalar_last(q: ArrayLike) -> FloatArray:
    """(w, x, y, z) → (x, y, z, w), the order of ROS, scipy, Unity and Eigen's coeffs.

    >>> to_scalar_last([1.0, 2.0, 3.0, 4.0]).tolist()
    [2.0, 3.0, 4.0, 1.0]
    """
    return np.roll(_as_float(q, 4, "quaternion"), -1, axis=-1)


def from_scalar_last(q: ArrayLike) -> FloatArray:
    """(x, y, z, w) → (w, x, y, z).

    >>> from_scalar_last([2.0, 3.0, 4.0, 1.0]).tolist()
    [1.0, 2.0, 3.0, 4.0]
    """
    return np.roll(_as_float(q, 4, "quaternion"), 1, axis=-1)
