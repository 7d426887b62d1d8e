"""Davenport angles ⇄ unit quaternions (..., 4), scalar first: turns about
any three axes n1, n2, n3 (each consecutive pair orthogonal), which Euler
angles are the special case of (n_i the coordinate axes).

As scipy's ``from_davenport``/``as_davenport``: ``order`` "intrinsic" (or
"i") turns about the axes as already rotated, "extrinsic" ("e") about the
fixed world axes; angles are listed in the order of the axes. The angle
between n1 and n3, λ, sets the middle angle's range: [−λ, π − λ].

Conversion back is the direct method of Bernardes & Viollet (2022) for
general axes, as scipy implements it: rotate by λ about n2 so the axes
become those of a proper Euler sequence, then read the half sum and half
difference of the outer angles from atan2. As :mod:`quatcli.core.euler`
does, the third angle is set to 0 only where the middle angle is within
:data:`~quatcli.core.euler.DEGENERATE_RADIANS` of lock (scipy: 1e-7), so
the angles stay exact up to it.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._angles import sin_cos, wrap_pi
from .euler import DEGENERATE_RADIANS
from .quaternion import FloatArray, InvalidRotationError, as_quat, broadcast_shape, finish, hamilton, unit_and_norm
from . import tables

#: Consecutive axes must be orthogonal to this (|n_i · n_{i+1}|, unit axes), as scipy.
ORTHOGONAL_TOL = 1e-7


def _extrinsic(order: str) -> bool:
    if order in ("e", "extrinsic"):
        return True
    if order in ("i", "intrinsic"):
        return False
    raise ValueError(f"Expected order 'intrinsic' ('i') or 'extrinsic' ('e'), got {order!r}")


def _axes(axes: ArrayLike, counts: tuple[int, ...]) -> FloatArray:
    """Unit axes (..., k, 3), each consecutive pair orthogonal."""
    a = np.asarray(axes, dtype=np.float64)
    if a.ndim == 1:
        a = a[None, :]
    if a.ndim < 2 or a.shape[-1] != 3 or a.shape[-2] not in counts:
        raise ValueError(f"Expected {' or '.join(map(str, counts))} axes with shape (..., k, 3), got {a.shape}")
    if not np.isfinite(a).all():
        raise ValueError("Expected finite axes, found NaN or infinity")
    unit, length = unit_and_norm(a)
    if np.any(length == 0):
        raise ValueError("Expected non-zero axes, found (0, 0, 0)")
    dots = np.abs(np.sum(unit[..., :-1, :] * unit[..., 1:, :], axis=-1))
    if np.any(dots > ORTHOGONAL_TOL):
        raise ValueError(f"Expected consecutive axes orthogonal, found |n_i · n_i+1| = {dots.max():.3g} "
                         f"(more than {ORTHOGONAL_TOL:g})")
    return unit


def quat_from_davenport(axes: ArrayLike, order: str, angles: ArrayLike, *, degrees: bool = True,
                        canonical: bool = True, scalar_last: bool = False) -> FloatArray:
    """Unit quaternions of turns by ``angles`` (..., k) about ``axes``
    (k, 3) or (..., k, 3), k = 1, 2 or 3, in ``order`` (see the module).

    >>> import numpy as np
    >>> from quatcli.core.euler import quat_from_euler
    >>> np.allclose(quat_from_davenport(np.eye(3)[[2, 1, 0]], "intrinsic", [10, 20, 30]),
    ...             quat_from_euler([10, 20, 30], seq="ZYX"))
    True
    """
    extrinsic = _extrinsic(order)
    n = _axes(axes, (1, 2, 3))
    theta = np.asarray(angles, dtype=np.float64)
    if theta.ndim == 0:
        theta = theta[None]
    if theta.shape[-1] != n.shape[-2]:
        raise ValueError(f"Expected {n.shape[-2]} angles a rotation for {n.shape[-2]} axes, "
                         f"got angles with shape {theta.shape}")
    shape = broadcast_shape(axes=(n.shape, 2), angles=(theta.shape, 1))
    flat = theta.reshape(-1, theta.shape[-1])
    bad = ~np.isfinite(flat).all(axis=-1)
    if bad.any():
        raise InvalidRotationError.where(bad, lambda i: "Davenport angles must be finite, found NaN or infinity")
    # Each axis set with its angles, leading axes broadcast: axes (2, 3, 3)
    # with angles (3,) are two rotations, as scipy's from_davenport gives.
    theta = np.broadcast_to(theta, shape + theta.shape[-1:])
    n = np.broadcast_to(n, shape + n.shape[-2:])
    s, c = sin_cos(theta / 2.0, degrees=degrees)
    q = np.zeros(shape + (4,))
    q[..., 0] = 1.0
    for i in range(n.shape[-2]):
        turn = np.concatenate((c[..., i, None], s[..., i, None] * n[..., i, :]), axis=-1)
        q = hamilton(turn, q) if extrinsic else hamilton(q, turn)
    return finish(q, canonical=canonical, scalar_last=scalar_last)


@tables.tabular("davenport", "degenerate", tables=("q",))
def davenport_from_quat(q: ArrayLike, axes: ArrayLike, order: str, *, degrees: bool = True,
                        return_degenerate: bool = False, scalar_last: bool = False,
                        ) -> FloatArray | tuple[FloatArray, NDArray[np.bool_]]:
    """Davenport angles (..., 3) about three ``axes`` (3, 3) or (..., 3, 3)
    of unit quaternions (..., 4): the first and third in (−180°, 180°], the
    middle in [−λ, 180° − λ] (λ the angle from n1 to n3 about n2's side).
    ``return_degenerate`` also returns where the third angle was set to 0.

    >>> import numpy as np
    >>> q = quat_from_davenport([[0, 0, 1], [0, 1, 0], [1, 0, 0]], "intrinsic", [10, 20, 30])
    >>> np.allclose(davenport_from_quat(q, [[0, 0, 1], [0, 1, 0], [1, 0, 0]], "intrinsic"), [10, 20, 30])
    True
    """
    extrinsic = _extrinsic(order)
    n = _axes(axes, (3,))
    q = as_quat(q, scalar_last=scalar_last)
    shape = broadcast_shape(q=(q.shape, 1), axes=(n.shape, 2))
    q = np.broadcast_to(q, shape + (4,))
    n = np.broadcast_to(n, shape + (3, 3))
    # The method is stated for extrinsic turns; intrinsic is the reversed axes.
    n1, n2, n3 = (n[..., 0, :], n[..., 1, :], n[..., 2, :]) if extrinsic else (n[..., 2, :], n[..., 1, :], n[..., 0, :])
    cross = np.cross(n1, n2)
    lam = np.arctan2(np.sum(n3 * cross, axis=-1), np.sum(n3 * n1, axis=-1))
    flipped = lam < 0  # the other of the two angle sets, as scipy's (and as_euler's) range
    n2 = np.where(flipped[..., None], -n2, n2)
    cross = np.where(flipped[..., None], -cross, cross)
    lam = np.abs(lam)
    turned = hamilton(np.concatenate((np.cos(lam / 2)[..., None], np.sin(lam / 2)[..., None] * n2), axis=-1), q)
    v = turned[..., 1:]
    a, b = turned[..., 0], np.sum(v * n1, axis=-1)
    c, d = np.sum(v * n2, axis=-1), np.sum(v * cross, axis=-1)
    half_sum, half_diff = np.arctan2(b, a), np.arctan2(d, c)
    middle = 2.0 * np.arctan2(np.hypot(c, d), np.hypot(a, b))
    at_zero = middle <= DEGENERATE_RADIANS
    degenerate = at_zero | (np.abs(middle - np.pi) <= DEGENERATE_RADIANS)
    first, third = (0, 2) if extrinsic else (2, 0)
    out = np.empty(shape + (3,))
    out[..., first] = half_sum - half_diff
    out[..., third] = half_sum + half_diff
    locked = np.where(at_zero, 2.0 * half_sum, 2.0 * half_diff * (-1.0 if extrinsic else 1.0))
    out[..., 0] = np.where(degenerate, locked, out[..., 0])
    out[..., 2] = np.where(degenerate, 0.0, out[..., 2])
    out[..., 0], out[..., 2] = wrap_pi(out[..., 0]), wrap_pi(out[..., 2])
    out[..., 1] = np.where(flipped, lam - middle, middle - lam)
    if degrees:
        out = np.rad2deg(out)
    out = out + 0.0
    return (out, degenerate) if return_degenerate else out
