"""The lecture's interpolations beside slerp (SPEC §19), for showing what
goes wrong with them: each between two keys at fractions t, vectorised.

- :func:`euler_lerp`: each Euler angle linear in t, the shorter way round
  its circle (as animation tools do), then turned into a rotation.
- :func:`matrix_blend`: the entries of the two rotation matrices blended,
  (1−t)·R1 + t·R2, then the nearest rotation (SVD, det +1); the blend's
  ``defect`` ‖MᵀM − I‖_F says how far from a rotation it strayed.
- :func:`raw_lerp`: (1−t)·q1 + t·q2 as given: no flip, not normalised; its
  norm says how far inside the unit sphere the chord goes.
- :func:`slerp_segment`: what slerp computes for a segment, for
  ``slerp --explain``: the dot, the flip, ψ and the sin-ratio weights.

Quaternions (w, x, y, z), Hamilton, active; angles in radians here.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from .euler import quat_from_euler
from .matrix import quat_from_matrix, unit_matrix
from .quaternion import FloatArray

#: The teaching methods, beside core.keyframes.METHODS.
TEACHING_METHODS = ("euler", "matrix", "lerp")

#: Where lecture code typically stops dividing by sin ψ and blends linearly:
#: |q1·q2| above this (ψ below about 1.8°).
LECTURE_LERP_DOT = 0.9995


def euler_lerp(a1: ArrayLike, a2: ArrayLike, t: ArrayLike, *, seq: str) -> FloatArray:
    """Unit quaternions (N, 4) of Euler angles (radians, (N, 3) in ``seq``'s
    order) interpolated one by one: a1 + t·d, d = a2 − a1 wrapped into
    (−π, π], the shorter way round each angle's circle.

    >>> import numpy as np
    >>> q = euler_lerp([[np.radians(170), 0, 0]], [[np.radians(-170), 0, 0]], [0.5], seq="ZYX")
    >>> np.allclose(np.abs(q), [[0, 0, 0, 1]])    # through 180°, not through 0
    True
    """
    a1, a2 = np.asarray(a1, dtype=np.float64), np.asarray(a2, dtype=np.float64)
    t = np.asarray(t, dtype=np.float64)[..., None]
    d = np.remainder(a2 - a1 + np.pi, 2 * np.pi) - np.pi
    d = np.where(d == -np.pi, np.pi, d)
    return quat_from_euler(a1 + t * d, seq=seq, degrees=False, canonical=False)


def matrix_blend(q1: ArrayLike, q2: ArrayLike, t: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """The nearest rotation (N, 4) to M = (1−t)·R1 + t·R2, and M's defect
    ‖MᵀM − I‖_F (N,): 0 only at the keys (or where R1 = R2)."""
    R1, R2 = unit_matrix(np.asarray(q1, dtype=np.float64)), unit_matrix(np.asarray(q2, dtype=np.float64))
    t = np.asarray(t, dtype=np.float64)[..., None, None]
    M = (1.0 - t) * R1 + t * R2
    defect = np.linalg.norm(np.swapaxes(M, -1, -2) @ M - np.eye(3), axis=(-2, -1))
    u, _, vt = np.linalg.svd(M)
    # The nearest proper rotation: U·diag(1, 1, det(U·Vᵀ))·Vᵀ.
    d = np.sign(np.linalg.det(u @ vt))
    u = u * np.concatenate((np.ones(d.shape + (2,)), d[..., None]), axis=-1)[..., None, :]
    return quat_from_matrix(u @ vt, check=False, canonical=False), defect


def raw_lerp(q1: ArrayLike, q2: ArrayLike, t: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """(1−t)·q1 + t·q2 (N, 4) as the keys are given, and its norm (N,).

    >>> import numpy as np
    >>> blend, norm = raw_lerp([[1.0, 0, 0, 0]], [[0.0, 0, 0, 1]], [0.5])
    >>> blend.tolist(), round(float(norm[0]), 6)
    ([[0.5, 0.0, 0.0, 0.5]], 0.707107)
    """
    q1, q2 = np.asarray(q1, dtype=np.float64), np.asarray(q2, dtype=np.float64)
    t = np.asarray(t, dtype=np.float64)[..., None]
    blend = (1.0 - t) * q1 + t * q2
    return blend, np.sqrt(np.sum(blend * blend, axis=-1))


def slerp_segment(q1: ArrayLike, q2: ArrayLike, *, shortest: bool = True) -> dict[str, FloatArray]:
    """What slerp does on segments q1 → q2 (N, 4): ``dot`` q1·q2 as
    computed, ``flipped`` (q2 taken as −q2, the shorter way), ``psi`` the
    angle between the quaternions after the flip (radians; the rotation
    turns through 2ψ), ``sin_psi``, and at t = ½ the lecture's sin-ratio
    weights sin((1−t)ψ)/sin ψ, sin(tψ)/sin ψ (NaN where sin ψ = 0: 0/0).

    >>> import numpy as np
    >>> s = slerp_segment([[1.0, 0, 0, 0]], [[-np.sqrt(0.5), 0, 0, -np.sqrt(0.5)]])
    >>> bool(s["flipped"][0]), round(float(np.degrees(s["psi"][0])), 6), round(float(s["w2"][0]), 6)
    (True, 45.0, 0.541196)
    """
    q1, q2 = np.asarray(q1, dtype=np.float64), np.asarray(q2, dtype=np.float64)
    dot = np.sum(q1 * q2, axis=-1)
    flipped = (dot < 0) & shortest
    used = np.where(flipped, -dot, dot)
    b = np.where(flipped[..., None], -q2, q2)
    # ψ from atan2 of the chord lengths: as exact near 0 as near 90°.
    psi = 2 * np.arctan2(np.linalg.norm(b - q1, axis=-1), np.linalg.norm(b + q1, axis=-1))
    sin_psi = np.sin(psi)
    with np.errstate(invalid="ignore", divide="ignore"):
        w = np.where(sin_psi > 0, np.sin(0.5 * psi) / sin_psi, np.nan)
    return {"dot": dot, "flipped": flipped, "used_dot": used, "psi": psi, "sin_psi": sin_psi, "w1": w, "w2": w}


def segments(times: FloatArray, query: FloatArray) -> tuple[np.ndarray, FloatArray]:
    """For query times within strictly increasing key times (K ≥ 2), the
    segment each falls in and the fraction along it (held at the ends)."""
    s = np.clip(query, times[0], times[-1])
    i = np.clip(np.searchsorted(times, s, side="right") - 1, 0, len(times) - 2)
    return i, (s - times[i]) / (times[i + 1] - times[i])
