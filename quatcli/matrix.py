"""Rotation matrices (..., 3, 3) ⇄ unit quaternions (..., 4), scalar first.

A matrix R is the active rotation p ↦ R·p (column vectors, right-handed), so
``matrix_from_quat(q) @ p == rotate_points(q, p)``. On the command line and in
CSV a matrix is 9 numbers in row-major order r11, r12, r13, r21, …, r33.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._blocks import blockwise
from .quaternion import FloatArray, InvalidRotationError

#: A matrix is a rotation when ‖RᵀR − I‖_F and |det R − 1| are within this.
ORTHONORMAL_TOLERANCE = 1e-6


def _as_matrix(R: ArrayLike, size: int = 3) -> FloatArray:
    arr = np.asarray(R, dtype=np.float64)
    if arr.ndim < 2 or arr.shape[-2:] != (size, size):
        raise ValueError(f"Expected matrix with shape (..., {size}, {size}), got {arr.shape}")
    return arr


def _matrix_kernel(q: FloatArray, out: FloatArray) -> None:
    w, x, y, z = q.T
    xx, yy, zz = x * x, y * y, z * z
    # Dividing by |q|² makes the matrix that of q/|q|: a float64 "unit"
    # quaternion is off by an ulp, and this halves the error against mpmath
    # (benchmarks/accuracy.py) for five more operations.
    s = 2.0 / ((w * w + xx) + (yy + zz))
    xy, xz, yz = x * y, x * z, y * z
    wx, wy, wz = w * x, w * y, w * z
    out[:, 0] = 1.0 - s * (yy + zz)
    out[:, 1] = s * (xy - wz)
    out[:, 2] = s * (xz + wy)
    out[:, 3] = s * (xy + wz)
    out[:, 4] = 1.0 - s * (xx + zz)
    out[:, 5] = s * (yz - wx)
    out[:, 6] = s * (xz - wy)
    out[:, 7] = s * (yz + wx)
    out[:, 8] = 1.0 - s * (xx + yy)


def matrix_from_quat(q: ArrayLike) -> FloatArray:
    """Rotation matrices (..., 3, 3) of quaternions (..., 4), read as q/|q|.

    >>> import numpy as np
    >>> z90 = [np.sqrt(0.5), 0, 0, np.sqrt(0.5)]
    >>> np.allclose(matrix_from_quat(z90), [[0, -1, 0], [1, 0, 0], [0, 0, 1]])
    True
    """
    q = np.asarray(q, dtype=np.float64)
    if q.ndim == 0 or q.shape[-1] != 4:
        raise ValueError(f"Expected quaternion with shape (..., 4), got {q.shape}")
    out = blockwise(_matrix_kernel, (q.reshape(-1, 4),), 9)
    return out.reshape(q.shape[:-1] + (3, 3))


def _defects_kernel(r: FloatArray, out: FloatArray) -> None:
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = r.T
    # ‖RᵀR − I‖_F = ‖RRᵀ − I‖_F (the same singular values), and RRᵀ is
    # dot products of rows: six of them, instead of a batched matmul.
    g00 = r00 * r00 + r01 * r01 + r02 * r02 - 1.0
    g11 = r10 * r10 + r11 * r11 + r12 * r12 - 1.0
    g22 = r20 * r20 + r21 * r21 + r22 * r22 - 1.0
    g01 = r00 * r10 + r01 * r11 + r02 * r12
    g02 = r00 * r20 + r01 * r21 + r02 * r22
    g12 = r10 * r20 + r11 * r21 + r12 * r22
    out[:, 0] = np.sqrt(g00 * g00 + g11 * g11 + g22 * g22 + 2.0 * (g01 * g01 + g02 * g02 + g12 * g12))
    out[:, 1] = r00 * (r11 * r22 - r12 * r21) - r01 * (r10 * r22 - r12 * r20) + r02 * (r10 * r21 - r11 * r20)


def matrix_defects(R: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """The figures that say whether matrices are rotations:
    ``(‖RᵀR − I‖_F, det R)``, each of shape (...). Non-finite entries give NaN.

    >>> err, det = matrix_defects(np.diag([1.0, 1.0, -1.0]))
    >>> float(err), float(det)
    (0.0, -1.0)
    """
    R = _as_matrix(R)
    out = blockwise(_defects_kernel, (R.reshape(-1, 9),), 2)
    return out[:, 0].reshape(R.shape[:-2]), out[:, 1].reshape(R.shape[:-2])


def check_matrix(R: ArrayLike, *, tol: float = ORTHONORMAL_TOLERANCE) -> None:
    """Raise :class:`InvalidRotationError` naming every matrix that is not a
    rotation: NaN or infinity, ‖RᵀR − I‖_F > ``tol``, or det < 0 (a
    reflection), with the measured figure.

    >>> check_matrix(np.diag([1.0, 1.0, -1.0]))
    Traceback (most recent call last):
    ...
    quatcli.quaternion.InvalidRotationError: row 0: a rotation matrix needs det = +1, found det = -1 (a reflection)
    """
    R = _as_matrix(R)
    err, det = matrix_defects(R.reshape(-1, 3, 3))
    finite = np.isfinite(err) & np.isfinite(det)
    bad = ~finite | (err > tol) | (det < 0)
    if bad.any():

        def describe(i: int) -> str:
            if not finite[i]:
                return "a matrix must be finite, found NaN or infinity"
            if det[i] < 0:
                return f"a rotation matrix needs det = +1, found det = {det[i]:.6g} (a reflection)"
            return (
                f"a rotation matrix needs ‖RᵀR − I‖ ≤ {tol:g}, found {err[i]:.3g}"
                " (--orthonormalize projects it to the nearest rotation)"
            )

        raise InvalidRotationError.where(bad, describe)


def _shepperd_kernel(r: FloatArray, out: FloatArray) -> None:
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = r.T
    trace = r00 + r11 + r22
    # Each candidate is 4·(its largest component)·q: the columns of the
    # symmetric 4×4 matrix of Bar-Itzhack. Reading q through the largest
    # diagonal entry never divides by a small number.
    s21, s02, s10 = r21 - r12, r02 - r20, r10 - r01
    a01, a02, a12 = r01 + r10, r02 + r20, r12 + r21
    candidates = (
        (1.0 + trace, s21, s02, s10),
        (s21, 1.0 + r00 - r11 - r22, a01, a02),
        (s02, a01, 1.0 - r00 + r11 - r22, a12),
        (s10, a02, a12, 1.0 - r00 - r11 + r22),
    )
    choice = np.argmax(np.stack((trace, r00, r11, r22)), axis=0)
    for axis in range(4):
        np.choose(choice, [c[axis] for c in candidates], out=out[:, axis])
    out /= np.sqrt(np.sum(out * out, axis=-1, keepdims=True))


def quat_from_matrix(R: ArrayLike, *, check: bool = True) -> FloatArray:
    """Unit quaternions (..., 4), w ≥ 0 not guaranteed, of rotation matrices (..., 3, 3).

    Shepperd's method: each matrix is read through the largest of w², x², y²,
    z² (taken from the trace and the diagonal), so no division by a small
    number happens and 180° turns come out exact. ``check`` validates first
    (see :func:`check_matrix`).

    >>> import numpy as np
    >>> np.allclose(quat_from_matrix(np.diag([1.0, -1.0, -1.0])), [0, 1, 0, 0])   # 180° about x
    True
    """
    R = _as_matrix(R)
    if check:
        check_matrix(R)
    out = blockwise(_shepperd_kernel, (R.reshape(-1, 9),), 4)
    return out.reshape(R.shape[:-2] + (4,))


def nearest_rotation(R: ArrayLike) -> FloatArray:
    """The rotation matrix closest to each R in the Frobenius norm (via SVD:
    U·diag(1, 1, det UVᵀ)·Vᵀ), for repairing matrices that drifted.

    >>> import numpy as np
    >>> fixed = nearest_rotation([[1.0, 0.01, 0], [0, 1, 0], [0, 0, 1]])
    >>> np.allclose(fixed @ fixed.T, np.eye(3)) and bool(np.isclose(np.linalg.det(fixed), 1))
    True
    """
    R = _as_matrix(R)
    u, _, vt = np.linalg.svd(R)
    d = np.sign(np.linalg.det(u @ vt))
    d = np.where(d == 0, 1.0, d)
    u = u.copy()
    u[..., :, 2] *= d[..., None]
    return u @ vt


def split_homogeneous(M: ArrayLike) -> tuple[FloatArray, FloatArray, NDArray[np.bool_]]:
    """Split 4×4 homogeneous transforms (..., 4, 4) into their rotation block
    (..., 3, 3) and translation (..., 3).

    Returns ``(R, t, last_row_ok)``: ``last_row_ok`` is False where the last
    row is not exactly 0, 0, 0, 1, which callers reject.

    >>> R, t, ok = split_homogeneous(np.eye(4))
    >>> R.shape, t.tolist(), bool(ok)
    ((3, 3), [0.0, 0.0, 0.0], True)
    """
    M = _as_matrix(M, 4)
    ok = np.all(M[..., 3, :] == np.array([0.0, 0.0, 0.0, 1.0]), axis=-1)
    return M[..., :3, :3], M[..., :3, 3], ok
