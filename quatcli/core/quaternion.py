"""The hub: unit quaternions as float arrays of shape (..., 4).

Conventions, shared by every function in quatcli:

* Hamilton algebra, i² = j² = k² = ijk = −1.
* Scalar first, ``(w, x, y, z)``; ``scalar_last=True`` reads and writes
  ``(x, y, z, w)`` (ROS, scipy, Unity, Eigen's coeffs), and
  :func:`to_scalar_last` and :func:`from_scalar_last` reorder.
* A unit quaternion q = (cos θ/2, sin θ/2 · â) is the *active* rotation by θ
  about â (right-handed): it maps a point p to q p q⁻¹.
* ``multiply(q2, q1)`` is "first q1, then q2", matching matrices: R2 @ R1.
* q and −q are the same rotation; :func:`canonical` picks w ≥ 0.

One rule for every function that takes quaternions: zero, NaN or infinity
raises :class:`InvalidRotationError`; any other norm is normalised (q/|q|);
quaternions that come out are canonical (w ≥ 0) unless ``canonical=False``,
and never hold ``-0.0``. Angles are in degrees unless ``degrees=False``. An
object with named columns (a pandas DataFrame) is read by its names (``w x
y z``, ``qw…``, ``x y z w``), never by position.

Every function is vectorised over the leading axes and broadcasts like numpy.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import tables

FloatArray = NDArray[np.float64]

#: How far a quaternion's norm may be from 1 before normalising it deserves a warning.
UNIT_TOLERANCE = 1e-6

#: Norms this close to 1 are unit to float64 precision (4 ulp of 1).
UNIT_ULPS = 4 * 2.0**-52


class InvalidRotationError(ValueError):
    """Some rows of an input are not rotations.

    ``rows`` holds the indices (along the flattened leading axes) of every
    bad row and ``reasons`` one message per bad row, saying what was
    expected and what was found, so that a caller can keep the good rows and
    report the bad ones.
    """

    # Users meet it as quatcli.InvalidRotationError, wherever the core keeps it.
    __module__ = "quatcli"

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


def as_array(values: ArrayLike, width: int, name: str) -> FloatArray:
    """``values`` as a float array (..., width), or ValueError naming
    ``name`` and the shape found. A table with named columns is read by its
    names (see the module's notes); scalar-first order for quaternions."""
    if tables.is_table(values):
        return tables.read(values, {4: "quat", 3: "points"}[width], name)
    arr = np.asarray(values, dtype=np.float64)
    if arr.ndim == 0 or arr.shape[-1] != width:
        raise ValueError(f"Expected {name} with shape (..., {width}), got {arr.shape}")
    return arr


def broadcast_shape(**arrays: tuple[tuple[int, ...], int]) -> tuple[int, ...]:
    """The common leading shape of named arrays, each given as (shape, number
    of trailing axes that are not broadcast), or ValueError naming them."""
    leading = {name: shape[:len(shape) - tail] for name, (shape, tail) in arrays.items()}
    try:
        return np.broadcast_shapes(*leading.values())
    except ValueError:
        listed = " and ".join(f"{name} {shape}" for name, (shape, _) in arrays.items())
        raise ValueError(f"Expected shapes that broadcast, got {listed}") from None


def as_quat(q: ArrayLike, *, scalar_last: bool = False, name: str = "quaternion") -> FloatArray:
    """Validated unit quaternions (..., 4), scalar first: the input rule of
    every function here (see the module's notes).

    >>> as_quat([0.0, 0.0, 0.0, 2.0]).tolist()
    [0.0, 0.0, 0.0, 1.0]
    >>> as_quat([0.0, 0.0, 2.0, 0.0], scalar_last=True).tolist()
    [0.0, 0.0, 0.0, 1.0]
    """
    named = tables.is_table(q)
    arr = as_array(q, 4, name)
    if scalar_last and not named:  # names say the order themselves
        arr = np.roll(arr, 1, axis=-1)
    squares = squared_norms(arr.reshape(-1, 4))
    # Rows unit to the last few ulp are left as they are: dividing would
    # only move their last bits, and a held keyframe should come out as it
    # went in. (|q|² within 2·UNIT_ULPS of 1 is |q| within UNIT_ULPS.)
    if np.all(np.abs(squares - 1.0) <= 2 * UNIT_ULPS):
        return arr
    norms = check_quat(arr)
    off = np.abs(norms - 1.0) > UNIT_ULPS
    return np.where(off[..., None], unit_and_norm(arr)[0], arr)


def finish(q: FloatArray, *, canonical: bool = True, scalar_last: bool = False) -> FloatArray:
    """The output rule: canonical sign unless ``canonical=False``, no
    ``-0.0``, and scalar last when asked."""
    out = canonical_sign(q) if canonical else q
    out = out + 0.0
    return np.roll(out, -1, axis=-1) if scalar_last else out


def unit_and_norm(a: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Unit vectors and Euclidean norms over the last axis of finite arrays,
    without the overflow (1e308) or underflow (1e-160, subnormals) of summing
    squares: each row is divided by its largest component first. Zero rows
    give a zero vector and norm 0."""
    scale = np.max(np.abs(a), axis=-1, keepdims=True)
    scaled = a / np.where(scale > 0, scale, 1.0)
    length = np.sqrt(np.sum(scaled * scaled, axis=-1, keepdims=True))
    unit = scaled / np.where(length > 0, length, 1.0)
    with np.errstate(over="ignore"):  # a norm past float64 is inf; its unit vector is still exact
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


def hamilton(p: FloatArray, q: FloatArray) -> FloatArray:
    """The raw Hamilton product p·q of float arrays (..., 4), unchecked: the
    kernel behind :func:`multiply`, for callers whose inputs are already unit."""
    pw, px, py, pz = np.moveaxis(p, -1, 0)
    qw, qx, qy, qz = np.moveaxis(q, -1, 0)
    # Grouped as scipy groups them, w·v′ + w′·v + v×v′: for q⁻¹·q each pair
    # cancels exactly, so the product is exactly the identity.
    return np.stack(
        (
            pw * qw - (px * qx + py * qy + pz * qz),
            (pw * qx + qw * px) + (py * qz - pz * qy),
            (pw * qy + qw * py) + (pz * qx - px * qz),
            (pw * qz + qw * pz) + (px * qy - py * qx),
        ),
        axis=-1,
    )


_CONJUGATE = np.array([1.0, -1.0, -1.0, -1.0])


def unit_inverse(q: FloatArray) -> FloatArray:
    """The inverse of unit quaternions (..., 4), unchecked: their conjugate
    (w, −x, −y, −z), as :func:`inverse` gives it without its checks."""
    return q * _CONJUGATE


@tables.tabular("quat", tables=("p", "q"), naming=tables.scalar_last_of)
def multiply(p: ArrayLike, q: ArrayLike, *, canonical: bool = True, scalar_last: bool = False) -> FloatArray:
    """The rotation "first q, then p": the Hamilton product p·q of unit
    quaternions, renormalised.

    >>> import numpy as np
    >>> z90 = np.array([np.sqrt(0.5), 0, 0, np.sqrt(0.5)])
    >>> np.allclose(multiply(z90, z90), [0, 0, 0, 1])   # 90° + 90° about z = 180°
    True
    """
    p = as_quat(p, scalar_last=scalar_last, name="p")
    q = as_quat(q, scalar_last=scalar_last, name="q")
    broadcast_shape(p=(p.shape, 1), q=(q.shape, 1))
    return finish(unit_and_norm(hamilton(p, q))[0], canonical=canonical, scalar_last=scalar_last)


@tables.tabular("quat", tables=("q",), naming=tables.scalar_last_of)
def conjugate(q: ArrayLike, *, canonical: bool = True, scalar_last: bool = False) -> FloatArray:
    """(w, −x, −y, −z) of unit quaternions: the inverse rotation.

    >>> conjugate([1.0, 1.0, 0.0, 0.0]).round(6).tolist()
    [0.707107, -0.707107, 0.0, 0.0]
    """
    out = np.array(as_quat(q, scalar_last=scalar_last), copy=True)
    out[..., 1:] *= -1.0
    return finish(out, canonical=canonical, scalar_last=scalar_last)


@tables.tabular("quat", tables=("q",), naming=tables.scalar_last_of)
def inverse(q: ArrayLike, *, canonical: bool = True, scalar_last: bool = False) -> FloatArray:
    """The inverse rotation q⁻¹ (for unit q, the conjugate).

    >>> import numpy as np
    >>> q = np.array([1.0, 2.0, 3.0, 4.0])
    >>> np.allclose(multiply(q, inverse(q)), [1, 0, 0, 0])
    True
    """
    return conjugate(q, canonical=canonical, scalar_last=scalar_last)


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
    quatcli.InvalidRotationError: row 0: a quaternion must be non-zero, found norm 0
    """
    q = as_array(q, 4, "quaternion")
    flat = q.reshape(-1, 4)
    squares = squared_norms(flat)
    # Summing squares is exact enough unless it overflowed, underflowed or met
    # NaN: only those rows take the scaled (slower) path.
    plain = (squares > 1e-290) & (squares < 1e290)
    norms = np.sqrt(squares)
    if not plain.all():
        odd = ~plain
        finite = np.isfinite(flat[odd]).all(axis=-1)
        _, norms[odd] = unit_and_norm(np.where(finite[:, None], flat[odd], 0.0))
        norms[np.flatnonzero(odd)[~finite]] = np.nan
    # The components decide, not the norm: (1e308, 1e308, 1e308, 1e308) is
    # (0.5, 0.5, 0.5, 0.5), though its norm, 2e308, is no float64 (inf).
    finite = ~np.isnan(norms)
    bad = ~finite | (norms == 0)
    if bad.any():
        raise InvalidRotationError.where(
            bad,
            lambda i: "a quaternion must be finite, found NaN or infinity"
            if not finite[i]
            else "a quaternion must be non-zero, found norm 0",
        )
    return norms.reshape(q.shape[:-1])


def squared_norms(flat: FloatArray) -> FloatArray:
    """w² + x² + y² + z² of rows (N, 4), column by column: a sum along the
    short axis is several times slower in numpy. Overflow gives inf."""
    with np.errstate(over="ignore", invalid="ignore"):
        w, x, y, z = flat.T
        return (w * w + x * x) + (y * y + z * z)


@tables.tabular("quat", tables=("q",), naming=tables.scalar_last_of)
def normalize(q: ArrayLike, *, canonical: bool = True, scalar_last: bool = False) -> FloatArray:
    """Unit quaternions q/|q| (after the checks of :func:`check_quat`).

    >>> normalize([0.0, 0.0, 0.0, -2.0]).tolist()
    [0.0, 0.0, 0.0, 1.0]
    """
    return finish(as_quat(q, scalar_last=scalar_last), canonical=canonical, scalar_last=scalar_last)


def canonical_sign(q: FloatArray) -> FloatArray:
    """:func:`canonical` of arrays already unit, unchecked (may hold -0.0)."""
    w, x, y, z = np.moveaxis(q, -1, 0)
    flip = (w < 0) | (
        (w == 0) & ((x < 0) | ((x == 0) & ((y < 0) | ((y == 0) & (z < 0)))))
    )
    return np.where(flip[..., None], -q, q)


@tables.tabular("quat", tables=("q",), naming=tables.scalar_last_of)
def canonical(q: ArrayLike, *, scalar_last: bool = False) -> FloatArray:
    """The sign of each unit quaternion that makes w ≥ 0.

    When w is exactly 0 (a 180° turn) the first non-zero of x, y, z is made
    positive, as scipy does, so every rotation has exactly one canonical form.

    >>> canonical([-0.5, 0.5, -0.5, 0.5]).tolist()
    [0.5, -0.5, 0.5, -0.5]
    >>> canonical([0.0, 0.0, -1.0, 0.0]).tolist()
    [0.0, 0.0, 1.0, 0.0]
    """
    return finish(as_quat(q, scalar_last=scalar_last), scalar_last=scalar_last)


@tables.tabular("quat", tables=("q",), naming=tables.scalar_last_of)
def continuous(q: ArrayLike, previous: ArrayLike | None = None, *, scalar_last: bool = False) -> FloatArray:
    """Flip signs along a series (N, 4) so each row is in the hemisphere of the
    one before it (q_i · q_{i−1} ≥ 0): no jumps when plotting components.

    ``previous`` is the row that came before the series (for a stream read in
    chunks); the first row keeps its sign when it is not given.

    >>> continuous([[1.0, 0, 0, 0], [-1.0, 0, 0, 0], [1.0, 0, 0, 0]])[:, 0].tolist()
    [1.0, 1.0, 1.0]
    """
    q = as_quat(q, scalar_last=scalar_last)
    if q.ndim != 2:
        raise ValueError(f"Expected a series of quaternions with shape (N, 4), got {q.shape}")
    if len(q) == 0:
        return finish(q, canonical=False, scalar_last=scalar_last)
    before = q[:1] if previous is None else as_quat(previous, scalar_last=scalar_last, name="previous").reshape(1, 4)
    prev_rows = np.concatenate((before, q[:-1]))
    # The flip of row i is the product of the raw sign changes up to i, since
    # (c_i q_i)·(c_{i−1} q_{i−1}) = c_i c_{i−1} (q_i·q_{i−1}).
    steps = np.where(np.sum(q * prev_rows, axis=-1) < 0, -1.0, 1.0)
    return finish(q * np.cumprod(steps)[:, None], canonical=False, scalar_last=scalar_last)


def _to_unit(radians: FloatArray, degrees: bool) -> FloatArray:
    return np.rad2deg(radians) if degrees else radians


@tables.tabular("angle", tables=("q",))
def angle(q: ArrayLike, *, degrees: bool = True, scalar_last: bool = False) -> FloatArray:
    """Rotation angle in [0°, 180°] (radians with ``degrees=False``).

    Uses atan2 rather than acos(w), which loses half the digits near 0.

    >>> import numpy as np
    >>> float(angle([np.sqrt(0.5), 0, 0, np.sqrt(0.5)]))
    90.0
    """
    q = as_quat(q, scalar_last=scalar_last)
    vnorm = np.sqrt(np.sum(q[..., 1:] ** 2, axis=-1))
    return _to_unit(2.0 * np.arctan2(vnorm, np.abs(q[..., 0])), degrees)


@tables.tabular("angle", tables=("p", "q"))
def distance(p: ArrayLike, q: ArrayLike, *, degrees: bool = True, scalar_last: bool = False) -> FloatArray:
    """The angle in [0°, 180°] (radians with ``degrees=False``) of the
    rotation taking p to q, whatever their signs.

    >>> import numpy as np
    >>> q = np.array([0.5, 0.5, 0.5, 0.5])
    >>> float(distance(q, -q)), float(distance([1.0, 0, 0, 0], [0.0, 0, 0, 1]))
    (0.0, 180.0)
    """
    p = as_quat(p, scalar_last=scalar_last, name="p")
    q = as_quat(q, scalar_last=scalar_last, name="q")
    broadcast_shape(p=(p.shape, 1), q=(q.shape, 1))
    return _to_unit(unit_distance(p, q), degrees)


def unit_distance(p: FloatArray, q: FloatArray) -> FloatArray:
    """:func:`distance` in radians of arrays already unit, unchecked."""
    minus = np.sqrt(np.sum((p - q) ** 2, axis=-1))
    plus = np.sqrt(np.sum((p + q) ** 2, axis=-1))
    # |p ∓ q| = 2 sin(φ/4), 2 cos(φ/4) for the relative angle φ: well
    # conditioned at 0 and at 180°, where 2·acos(|p·q|) is not.
    return 4.0 * np.arctan2(np.minimum(minus, plus), np.maximum(minus, plus))


def to_scalar_last(q: ArrayLike) -> FloatArray:
    """(w, x, y, z) → (x, y, z, w), the order of ROS, scipy, Unity and
    Eigen's coeffs: a reordering only, with no checks.

    >>> to_scalar_last([1.0, 2.0, 3.0, 4.0]).tolist()
    [2.0, 3.0, 4.0, 1.0]
    """
    return np.roll(as_array(q, 4, "quaternion"), -1, axis=-1)


def from_scalar_last(q: ArrayLike) -> FloatArray:
    """(x, y, z, w) → (w, x, y, z): a reordering only, with no checks.

    >>> from_scalar_last([2.0, 3.0, 4.0, 1.0]).tolist()
    [1.0, 2.0, 3.0, 4.0]
    """
    return np.roll(as_array(q, 4, "quaternion"), 1, axis=-1)
