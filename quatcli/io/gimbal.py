"""Euler angles with the gimbal-lock warnings writing them deserves (SPEC
§3, §19): near lock a warning names the middle angle, and the combination of
the first and third angles that survives, derived for the sequence and the
lock at hand (:func:`quatcli.core.euler.lock_combination`)."""

from __future__ import annotations

import numpy as np

from ..core.euler import euler_from_quat, gimbal_margin, is_proper, lock_combination, lock_sign
from ..core.quaternion import FloatArray
from .kinds import Conventions, in_written_order
from .notes import Warnings, topic_notes


def euler_with_notes(q: FloatArray, conv: Conventions, seq: str | None = None) -> tuple[FloatArray, Warnings]:
    """Euler angles of unit quaternions in ``seq`` (default the output's),
    and the gimbal-lock warnings that writing them deserves."""
    seq = seq or conv.seq
    angles, degenerate = euler_from_quat(q, seq=seq, degrees=conv.degrees, return_degenerate=True)
    return in_written_order(angles, seq, conv), gimbal_notes(angles, seq, conv, degenerate)


def input_gimbal_notes(values: FloatArray, seq: str, conv: Conventions) -> Warnings:
    """Gimbal-lock warnings about Euler angles as they were read: in the
    input's unit, and in sequence order whatever order they were written in."""
    reading = conv.inp
    perm = reading.written_perm(seq)
    angles = np.asarray(values, dtype=np.float64)
    return gimbal_notes(angles[:, np.argsort(perm)] if perm else angles, seq, reading, what="input ")


def gimbal_notes(angles: FloatArray, seq: str, conv: Conventions, degenerate=None, what: str = "") -> Warnings:
    """A warning for each row of Euler angles (N, 3) within ``conv.gimbal_tol``
    degrees of gimbal lock, or where the decomposition was degenerate, in
    the angles' own unit."""
    tol = conv.gimbal_tol if conv.degrees else np.radians(conv.gimbal_tol)
    margin = gimbal_margin(angles, seq=seq, degrees=conv.degrees)
    near = margin <= tol
    if degenerate is not None:
        near |= degenerate
    unit = "°" if conv.degrees else " rad"
    if conv.degrees:
        lock = "0° or 180°" if is_proper(seq) else "±90°"
    else:
        lock = "0 or π" if is_proper(seq) else "±π/2"
    rows = np.flatnonzero(near)
    # Only the rows near lock need their lock's sign: a whole chunk's took a
    # tenth of a stream's compute.
    signs = np.zeros(len(angles), dtype=np.int64)
    signs[rows] = lock_sign(seq, angles[rows, 1], degrees=conv.degrees)

    def shown(i: int) -> str:
        return f"middle angle {seq[1]}2 = {float(angles[i, 1]):.6g}{unit}"

    def message(i: int) -> str:
        survivor = lock_combination(seq, int(signs[i]))
        at = _lock_name(seq, float(angles[i, 1]), conv.degrees)
        text = (f"{what}near gimbal lock ({seq}): {shown(i)}, "
                f"{float(margin[i]):.3g}{unit} from {lock}; the first and third angles are nearly one axis")
        if degenerate is not None and degenerate[i]:
            return text + f"; at lock ({at}) only {survivor} is defined, so the third angle is set to 0"
        return text + f"; at {at} only {survivor} would be defined"

    # A few rows in words, the rest of the chunk one aggregate: a stream through
    # the lock costs a note a chunk, not a Python string a row.
    return topic_notes(rows, -margin[rows], message, f"rows were {what}near gimbal lock ({seq})", shown,
                       f"{what}near gimbal lock ({seq})", each=True)


def _lock_name(seq: str, middle: float, degrees: bool) -> str:
    """The lock nearest a middle angle, as a teacher writes it (+90°, −π/2, 180°)."""
    quarter = np.radians(middle) / (np.pi / 2) if degrees else middle / (np.pi / 2)
    step = 2 * round(quarter / 2) if is_proper(seq) else 2 * round((quarter - 1) / 2) + 1
    step = (step + 1) % 4 - 1  # a quarter-turn count in [−1, 2]
    if degrees:
        return {-1: "−90°", 0: "0°", 1: "+90°", 2: "180°"}[step]
    return {-1: "−π/2", 0: "0", 1: "+π/2", 2: "π"}[step]
