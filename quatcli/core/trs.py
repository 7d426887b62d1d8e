"""Affine 4×4s of translation, rotation and per-axis scale, M = T·R·S (the
form glTF nodes and game engines keep): decomposed exactly where the 3×3
block's columns are orthogonal (R·diag(s), no shear)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from .matrix import ORTHONORMAL_TOLERANCE, quat_from_matrix
from .quaternion import FloatArray, InvalidRotationError

#: A column norm this close to 1 is 1: what rounding leaves of an unscaled
#: rotation's columns (2 ulps), so a plain pose reads back with sx = sy = sz = 1.
_UNIT_ULPS = 4.5e-16


def trs_from_matrix(M: ArrayLike, *, tol: float = ORTHONORMAL_TOLERANCE) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Translations (N, 3), unit quaternions (N, 4, w, x, y, z) and scales
    (N, 3) of 4×4 or 3×4 matrices (N, 3|4, 4), rows first, with
    M[:3, :3] = R·diag(sx, sy, sz). A mirror (det < 0) is put in sx < 0.
    InvalidRotationError (a ValueError), naming every bad matrix by its
    index, for a non-finite number, a zero scale or a block whose columns
    are not orthogonal (a shear: no T·R·S has it). The last row of a 4×4
    is not looked at (the caller checks it is 0,0,0,1).

    >>> t, q, s = trs_from_matrix([[[0, -2, 0, 1], [3, 0, 0, 2], [0, 0, 4, 3], [0, 0, 0, 1]]])
    >>> t.tolist(), np.round(q, 12).tolist(), s.tolist()
    ([[1.0, 2.0, 3.0]], [[0.707106781187, 0.0, 0.0, 0.707106781187]], [[3.0, 2.0, 4.0]])
    """
    M = np.asarray(M, dtype=np.float64)
    if M.ndim != 3 or M.shape[1:] not in ((4, 4), (3, 4)):
        raise ValueError(f"Expected matrices of shape (N, 4, 4) or (N, 3, 4), got {M.shape}")
    finite = np.isfinite(M[:, :3]).all(axis=(1, 2))
    A = np.where(finite[:, None, None], M[:, :3, :3], np.eye(3))
    s = np.linalg.norm(A, axis=1)
    s = np.where(np.abs(s - 1) <= _UNIT_ULPS, 1.0, s)
    zero = np.any(s == 0, axis=1)
    s = np.where(zero[:, None], 1.0, s)
    s = np.where((np.linalg.det(A) < 0)[:, None] & (np.arange(3) == 0), -s, s)
    R = A / s[:, None, :]
    shear = np.abs(np.einsum("nji,njk->nik", R, R) - np.eye(3)).max(axis=(1, 2))
    bad = ~finite | zero | ~(shear <= tol)
    if bad.any():
        norms = np.linalg.norm(A, axis=1)

        def reason(i: int) -> str:
            if not finite[i]:
                return "a pose matrix must be finite, found NaN or infinity"
            if zero[i]:
                return f"a zero scale (column norms {_listed(norms[i])}) has no rotation"
            return (f"its 3×3 block's columns are not orthogonal (off by {shear[i]:.3g}): a shear, which no "
                    "translation·rotation·scale has")

        raise InvalidRotationError.where(bad, reason)
    return M[:, :3, 3].copy(), quat_from_matrix(R, check=False), s


def _listed(v: FloatArray) -> str:
    return ", ".join(f"{x:g}" for x in v)
