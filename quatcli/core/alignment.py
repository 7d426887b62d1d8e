"""The similarity that best lays one set of points onto another: Umeyama's
least-squares (s, R, t) minimising Σ‖yᵢ − (s·R·xᵢ + t)‖² (S. Umeyama,
"Least-squares estimation of transformation parameters between two point
patterns", IEEE PAMI 13(4), 1991), as evo computes it for ``evo_ape -a/-as``
(``evo.core.geometry.umeyama_alignment``, evo 1.38) and applies it to a
trajectory (``PosePath3D.align``, ``align_origin``).

Points are (N, 3) arrays in one frame; rotations unit quaternions (w, x,
y, z), active; a similarity maps a pose (R, t) to (R_a·R, s·R_a·t + t_a).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .matrix import quat_from_matrix, rotate_points, unit_matrix
from .quaternion import FloatArray, hamilton, unit_and_norm, unit_inverse


class DegenerateAlignment(ValueError):
    """The points do not fix a rotation: fewer than three that are not on one line."""


@dataclass(frozen=True)
class Similarity:
    """x ↦ s·R·x + t: ``scale`` s > 0, ``rotation`` R as a unit quaternion
    (w, x, y, z), ``translation`` t (3,)."""

    scale: float
    rotation: FloatArray
    translation: FloatArray

    @property
    def matrix(self) -> FloatArray:
        """The 3×3 rotation matrix R."""
        return unit_matrix(self.rotation)

    def apply(self, q: FloatArray, t: FloatArray, *, rotations: bool = True) -> tuple[FloatArray, FloatArray]:
        """Poses (N, 4), (N, 3) moved by it: (R_a·R, s·R_a·t + t_a), the
        4×4 [s·R_a | t_a] times [R | t] with the scale kept off the rotation
        (evo's ``scale(s)`` then ``transform``). ``rotations=False``: the
        positions alone are moved, ``q`` is returned as it is."""
        if not rotations:
            return q, self.scale * rotate_points(self.rotation, t) + self.translation
        turned = unit_and_norm(hamilton(np.broadcast_to(self.rotation, q.shape), q))[0]
        return turned, self.scale * rotate_points(self.rotation, t) + self.translation


def umeyama(source: FloatArray, target: FloatArray, *, with_scale: bool = False) -> Similarity:
    """The similarity (s, R, t) minimising Σ‖targetᵢ − (s·R·sourceᵢ + t)‖²
    over paired points (N, 3): Umeyama's eqs. 34–43, as evo's
    ``geometry.umeyama_alignment(source.T, target.T, with_scale)``; s = 1
    unless ``with_scale``. R is a proper rotation (a reflection that would
    fit better is undone, the Kabsch sign).

    Points that do not fix the rotation (fewer than 3, all on one line,
    all equal) raise :class:`DegenerateAlignment`. evo tests the second
    singular value of the covariance against machine epsilon absolutely
    and so may go on with a rotation about the line that the noise picked;
    here it is tested relative to the largest (below 1e-12 of it), so
    collinear points are an error at any scale.

    >>> x = np.array([[0., 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
    >>> y = 2 * x @ np.array([[0., -1, 0], [1, 0, 0], [0, 0, 1]]).T + [1, 2, 3]
    >>> found = umeyama(x, y, with_scale=True)
    >>> bool(np.isclose(found.scale, 2.0)) and np.allclose(found.translation, [1, 2, 3])
    True
    """
    x = np.asarray(source, dtype=np.float64).reshape(-1, 3)
    y = np.asarray(target, dtype=np.float64).reshape(-1, 3)
    if x.shape != y.shape:
        raise ValueError(f"Expected as many target points as source points, got {len(y)} and {len(x)}")
    n = len(x)
    if n == 0:
        raise DegenerateAlignment("no pairs of positions to align")
    mean_x, mean_y = x.mean(axis=0), y.mean(axis=0)
    dx, dy = x - mean_x, y - mean_y
    variance = float(np.einsum("ij,ij->", dx, dx)) / n                         # eq. 36
    covariance = dy.T @ dx / n                                                 # eq. 38
    u, d, vt = np.linalg.svd(covariance)
    if n < 3 or not d[0] > 0 or d[1] <= 1e-12 * d[0]:
        raise DegenerateAlignment(f"the {n:,} positions do not fix a rotation: they are fewer than 3, all equal or "
                                  "all on one line (singular values of their covariance "
                                  f"{', '.join(f'{v:.3g}' for v in d)})")
    sign = np.ones(3)
    if np.linalg.det(u) * np.linalg.det(vt) < 0:                               # eq. 43
        sign[2] = -1.0
    rotation = (u * sign) @ vt                                                 # eq. 40
    scale = float(np.sum(d * sign)) / variance if with_scale else 1.0          # eq. 42
    translation = mean_y - scale * rotation @ mean_x                           # eq. 41
    return Similarity(scale, quat_from_matrix(rotation), translation)


def origin_alignment(source_q: FloatArray, source_t: FloatArray, target_q: FloatArray,
                     target_t: FloatArray) -> Similarity:
    """The rigid motion taking the first source pose onto the first target
    pose, T = A₀·B₀⁻¹ (evo's ``align_origin``)."""
    rotation = unit_and_norm(hamilton(target_q, unit_inverse(source_q)))[0]
    return Similarity(1.0, rotation, target_t - rotate_points(rotation, source_t))
