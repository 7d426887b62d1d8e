"""How far an estimated trajectory is from its reference, pose by pose
(APE) and over intervals (RPE), in each of evo's pose relations (evo 1.38,
``evo.core.metrics``): with A the reference's pose and B the estimate's,

- ``angle``: the angle of the rotation of E (radians), evo's ``angle_rad``;
- ``trans``: ‖t(E)‖, evo's ``trans_part``;
- ``rot``: ‖R(E) − I‖_F = 2√2·|sin(θ/2)|, evo's ``rot_part``;
- ``full``: ‖E − I‖_F = √(rot² + trans²), evo's ``full``;
- ``point``: the difference of the distances moved (RPE), the distance
  between the positions (APE): evo's ``point_distance``;

where E = B⁻¹·A for APE (evo's ``ape_base(est, ref)``) and for RPE
E = (A_i⁻¹·A_j)⁻¹·(B_i⁻¹·B_j) (``rpe_base``). Each norm is taken in closed
form from quaternions (the vector part of a unit quaternion is sin(θ/2)
times the axis), so no 4×4 is formed: ‖R − I‖²_F = 6 − 2·tr R = 8 sin²(θ/2).

Rotations are unit quaternions (N, 4), w first; positions (N, 3) in the
reference's frame and unit (metres for evo's files).
"""

from __future__ import annotations

import numpy as np

from .matrix import rotate_points
from .quaternion import FloatArray, hamilton, unit_distance, unit_inverse

RELATIONS = ("angle", "trans", "full", "rot", "point")
#: Relations that need positions.
POSITIONAL = frozenset({"trans", "full", "point"})
#: evo's names of each, for messages and docs.
EVO_NAMES = {"angle": "angle_deg", "trans": "trans_part", "full": "full", "rot": "rot_part",
             "point": "point_distance"}

_ROOT8 = 2.0 * np.sqrt(2.0)


def _rot_part(e: FloatArray) -> FloatArray:
    """‖R(e) − I‖_F of unit quaternions: 2√2 times the norm of the vector part."""
    return _ROOT8 * np.sqrt(np.sum(e[:, 1:] ** 2, axis=1))


def _errors(e_q: FloatArray | None, angle: FloatArray | None, e_t: FloatArray | None,
            point: FloatArray | None, relations) -> dict[str, FloatArray]:
    out: dict[str, FloatArray] = {}
    trans = np.sqrt(np.sum(e_t ** 2, axis=1)) if e_t is not None else None
    for name in relations:
        if name == "angle":
            out[name] = angle
        elif name == "trans":
            out[name] = trans
        elif name == "rot":
            out[name] = _rot_part(e_q)
        elif name == "full":
            out[name] = np.sqrt(_rot_part(e_q) ** 2 + trans ** 2)
        elif name == "point":
            out[name] = point
        else:
            raise ValueError(f"Expected a pose relation among {', '.join(RELATIONS)}, got {name!r}")
    return out


def absolute_errors(ref_q: FloatArray, ref_t: FloatArray | None, est_q: FloatArray, est_t: FloatArray | None,
                    relations=("angle",)) -> dict[str, FloatArray]:
    """Each relation's error (N,) between paired poses: E = B⁻¹·A, A the
    reference's. ``trans`` and ``point`` are both ‖t_B − t_A‖ (evo's APE
    takes them from the positions alone), ``full`` √(rot² + ‖t_B − t_A‖²)
    (B⁻¹ turns the difference, which keeps its length)."""
    rotational = {"rot", "full"} & set(relations)
    e_q = hamilton(unit_inverse(est_q), ref_q) if rotational else None
    angle = unit_distance(est_q, ref_q) if "angle" in relations else None
    e_t = est_t - ref_t if POSITIONAL & set(relations) else None
    point = np.sqrt(np.sum(e_t ** 2, axis=1)) if "point" in relations else None
    return _errors(e_q, angle, e_t, point, relations)


def relative_errors(ref_q: FloatArray, ref_t: FloatArray | None, est_q: FloatArray, est_t: FloatArray | None,
                    starts, ends, relations=("angle",), *, block: int = 65536) -> dict[str, FloatArray]:
    """Each relation's error (M,) over the pairs (i, j) of poses: E =
    (A_i⁻¹·A_j)⁻¹·(B_i⁻¹·B_j); ``point`` is |‖t_A,j − t_A,i‖ − ‖t_B,j −
    t_B,i‖|. A block of pairs at a time, so the motions held are a block's."""
    out = {name: np.empty(len(starts)) for name in relations}
    positional = bool(POSITIONAL & set(relations))
    for first in range(0, len(starts), block):
        i, j = starts[first:first + block], ends[first:first + block]
        inv_a, inv_b = unit_inverse(ref_q[i]), unit_inverse(est_q[i])
        motion_a, motion_b = hamilton(inv_a, ref_q[j]), hamilton(inv_b, est_q[j])
        e_q = hamilton(unit_inverse(motion_a), motion_b)
        e_t = point = None
        if positional:
            step_a, step_b = ref_t[j] - ref_t[i], est_t[j] - est_t[i]
            # t(E) = R(Q_rel)ᵀ·(t(P_rel) − t(Q_rel)): its length is that of the difference.
            e_t = rotate_points(inv_b, step_b) - rotate_points(inv_a, step_a)
            point = np.abs(np.sqrt(np.sum(step_a ** 2, axis=1)) - np.sqrt(np.sum(step_b ** 2, axis=1)))
        angle = unit_distance(motion_a, motion_b) if "angle" in relations else None
        for name, values in _errors(e_q, angle, e_t, point, relations).items():
            out[name][first:first + block] = values
    return out


def path_pairs(positions: FloatArray, delta: float, *, all_pairs: bool = False,
               tolerance: float = 0.0) -> tuple[FloatArray, FloatArray]:
    """(i, j) of poses ``delta`` apart along the path (metres travelled, the
    sum of the steps between positions (N, 3)), as evo's
    ``filter_pairs_by_path``: consecutive pairs, each ending at the first
    pose at least ``delta`` along from its start, the next starting there;
    or with ``all_pairs`` for every i the j > i whose distance along is
    nearest ``delta`` (the first at a tie), kept if within ``tolerance``
    (evo: 0.1·delta)."""
    from .pairs import _orbit

    n = len(positions)
    along = np.concatenate(([0.0], np.cumsum(np.sqrt(np.sum(np.diff(positions, axis=0) ** 2, axis=1)))))
    if n < 2:
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
    if all_pairs:
        i = np.arange(n - 1)
        k = np.searchsorted(along, along[i] + delta, side="left")
        lo, hi = np.maximum(k - 1, i + 1), np.clip(k, i + 1, n - 1)
        gap_lo, gap_hi = np.abs(along[lo] - along[i] - delta), np.abs(along[hi] - along[i] - delta)
        j = np.where(gap_hi < gap_lo, hi, lo)  # argmin's pick: the first at a tie
        keep = np.minimum(gap_lo, gap_hi) <= tolerance
        return i[keep], j[keep]
    # The running sum of the steps since the last start reaches delta at the
    # first j with along[j] − along[start] ≥ delta (evo adds the steps up anew
    # from each start; the two sums differ in the last bits only).
    ends = np.searchsorted(along, along + delta, side="left")
    ends = np.maximum(ends, np.arange(n) + 1)
    starts = _orbit(ends, 0)
    return starts[:-1], starts[1:]
