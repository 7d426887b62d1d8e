"""Poses: a rotation and a translation together, P = [R | t], acting on a
point as p ↦ R·p + t (SPEC §11). Rotations are unit quaternions (N, 4),
scalar first, Hamilton, active; translations (N, 3) in the same frame as
the points they carry. Composition is the 4×4 product: P₁·P₂ = [R₁R₂ |
R₁t₂ + t₁] (P₂ first, then P₁), and P⁻¹ = [Rᵀ | −Rᵀt].

>>> import numpy as np
>>> z90 = [np.sqrt(0.5), 0, 0, np.sqrt(0.5)]
>>> q, t = inverse_pose(z90, [1.0, 2.0, 3.0])        # undo "turn 90° about z, then move by (1, 2, 3)"
>>> np.allclose(t, [-2.0, 1.0, -3.0])
True
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from .matrix import ORTHONORMAL_TOLERANCE, matrix_defects, rotate_points
from .measures import cumulative, delta
from .quaternion import (
    FloatArray, InvalidRotationError, as_array, as_quat, finish, hamilton, unit_and_norm, unit_inverse,
)


def transform_points(q: ArrayLike, t: ArrayLike, points: ArrayLike, *, inverse: bool = False,
                     scalar_last: bool = False) -> FloatArray:
    """Apply poses [R | t] to points: p ↦ R·p + t (a point in the child
    frame, such as a camera's, into the parent's, as tf2's ``doTransform``),
    or with ``inverse`` p ↦ Rᵀ·(p − t), the parent's point in the child frame.
    ``q`` (..., 4), ``t`` (..., 3) and ``points`` (..., 3) broadcast; one
    pose applied to many points is one matrix product.

    >>> import numpy as np
    >>> z90 = [np.sqrt(0.5), 0, 0, np.sqrt(0.5)]
    >>> transform_points(z90, [1.0, 2.0, 3.0], [[1.0, 0, 0]]).round(12).tolist()
    [[1.0, 3.0, 3.0]]
    >>> transform_points(z90, [1.0, 2.0, 3.0], [[1.0, 3.0, 3.0]], inverse=True).round(12).tolist()
    [[1.0, 0.0, 0.0]]
    """
    q = as_quat(q, scalar_last=scalar_last)
    t = as_array(t, 3, "t")
    p = as_array(points, 3, "points")
    if inverse:
        return rotate_points(unit_inverse(q), p - t)
    return rotate_points(q, p) + t + 0.0


def similarity_scale(blocks: ArrayLike, *, tol: float = ORTHONORMAL_TOLERANCE
                     ) -> tuple[FloatArray, FloatArray, FloatArray]:
    """How far 3×3 blocks (..., 3, 3) are from s·R, a rotation R times a
    uniform scale s > 0 (the block of a similarity x ↦ s·R·x + t).

    Returns ``(s, defect, det)``, each (...): ``s`` is 1 where the block is a
    rotation already (‖MᵀM − I‖_F ≤ ``tol``, as the matrix checks take it),
    else det^(1/3); ``defect`` is ‖(M/s)ᵀ(M/s) − I‖_F, within ``tol`` when
    the scale is uniform; ``det`` < 0 is a reflection, whatever the scale.
    NaN where a block is not finite.

    >>> import numpy as np
    >>> s, defect, det = similarity_scale(2 * np.eye(3))
    >>> float(s), float(defect), float(det)
    (2.0, 0.0, 8.0)
    """
    M = np.asarray(blocks, dtype=np.float64)
    err, det = matrix_defects(M)
    with np.errstate(invalid="ignore", divide="ignore"):
        s = np.where(err <= tol, 1.0, np.cbrt(np.abs(det)))
        scaled = M / np.where(s > 0, s, 1.0)[..., None, None]
    defect, _ = matrix_defects(scaled)
    defect = np.where(err <= tol, err, defect)
    return s, defect, det



def _pose(q: ArrayLike, t: ArrayLike, name: str = "", scalar_last: bool = False) -> tuple[FloatArray, FloatArray]:
    q = as_quat(q, scalar_last=scalar_last, name=f"{name}rotation" if name else "q")
    t = as_array(t, 3, f"{name}translation" if name else "t")
    return q, t


def inverse_pose(q: ArrayLike, t: ArrayLike, *, canonical: bool = True,
                 scalar_last: bool = False) -> tuple[FloatArray, FloatArray]:
    """P⁻¹ = [Rᵀ | −Rᵀ·t] of poses ``q`` (..., 4) and ``t`` (..., 3): a
    camera-to-world pose into world-to-camera, and back."""
    q, t = _pose(q, t, scalar_last=scalar_last)
    inverse = unit_inverse(q)
    return finish(inverse, canonical=canonical, scalar_last=scalar_last), -rotate_points(inverse, t) + 0.0


def compose_poses(q1: ArrayLike, t1: ArrayLike, q2: ArrayLike, t2: ArrayLike, *,
                  canonical: bool = True, scalar_last: bool = False) -> tuple[FloatArray, FloatArray]:
    """P₁·P₂ = [R₁R₂ | R₁t₂ + t₁]: P₂ first, then P₁ (the 4×4 product, as
    ``compose --after P1`` on rows P2). Arrays broadcast."""
    q1, t1 = _pose(q1, t1, "first ", scalar_last)
    q2, t2 = _pose(q2, t2, "second ", scalar_last)
    q = unit_and_norm(hamilton(q1, q2))[0]
    return finish(q, canonical=canonical, scalar_last=scalar_last), rotate_points(q1, t2) + t1


def cumulative_poses(q: ArrayLike, t: ArrayLike, *, body: bool = False,
                     previous: tuple[ArrayLike, ArrayLike] | None = None,
                     canonical: bool = True) -> tuple[FloatArray, FloatArray]:
    """The running composition of a series of poses (N, 4), (N, 3): row k
    is C_k = P_k·C_{k−1} (world: each next pose in the fixed frame), or
    C_{k−1}·P_k with ``body`` (relative poses chained, as odometry is);
    ``previous`` is C_0, the composition before the series (a stream read
    in chunks). The inverse of :func:`delta_poses`.

    Vectorised: with W_k the running rotation, the world translation is
    W_k·(t₀ + Σ_j W_j⁻¹·t_j) and the body one t₀ + Σ_j W_{j−1}·t_j.
    """
    q = as_quat(q).reshape(-1, 4)
    t = as_array(t, 3, "t").reshape(-1, 3)
    pq, pt = (np.array([1.0, 0, 0, 0]), np.zeros(3)) if previous is None else _pose(*previous, "previous ")
    if not len(q):
        return q.copy(), t.copy()
    if body:
        rotations = cumulative(q, body=True, previous=pq, canonical=False)
        before = np.concatenate((pq[None], rotations[:-1]))
        translations = pt + np.cumsum(rotate_points(before, t), axis=0)
    else:
        running = cumulative(q, canonical=False)
        rotations = unit_and_norm(hamilton(running, pq))[0]
        translations = rotate_points(running, pt + np.cumsum(rotate_points(unit_inverse(running), t), axis=0))
    check_series(translations)
    return finish(rotations, canonical=canonical), translations + 0.0


def check_series(values: FloatArray) -> None:
    """A running series is checked where it is computed: the first row
    whose result overflows is named, and only it (every later row carries
    its inf; without it they may be finite). Raised before a stream's
    running state moves on, so that the rows before it are kept and the
    series continues from them when the row is skipped."""
    bad = ~np.isfinite(values).all(axis=-1).reshape(-1)
    if bad.any():
        first = np.zeros_like(bad)
        first[np.argmax(bad)] = True
        raise InvalidRotationError.where(first, lambda i: "the running result overflows float64 at this row (it "
                                                          "would be written as inf or NaN): the input's magnitude "
                                                          "is too large")


def delta_poses(q: ArrayLike, t: ArrayLike, *, body: bool = False,
                previous: tuple[ArrayLike, ArrayLike] | None = None,
                canonical: bool = True) -> tuple[FloatArray, FloatArray]:
    """The pose from each row of a series to the next: D_1 = P_1 (or the
    step from ``previous``), D_k = P_k·P_{k−1}⁻¹ (world), or P_{k−1}⁻¹·P_k
    with ``body``: the relative pose, as evo's RPE takes it. Undone by
    :func:`cumulative_poses`."""
    q = as_quat(q).reshape(-1, 4)
    t = as_array(t, 3, "t").reshape(-1, 3)
    pq, pt = (np.array([1.0, 0, 0, 0]), np.zeros(3)) if previous is None else _pose(*previous, "previous ")
    before_q = np.concatenate((pq[None], q[:-1])) if len(q) else q
    before_t = np.concatenate((pt[None], t[:-1])) if len(t) else t
    rotations = delta(q, body=body, previous=pq, canonical=False)
    if body:
        translations = rotate_points(unit_inverse(before_q), t - before_t)
    else:
        translations = t - rotate_points(rotations, before_t)
    check_series(translations)
    return finish(rotations, canonical=canonical), translations + 0.0
