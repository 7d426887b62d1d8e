"""slerp's teaching methods and --explain in a run (SPEC §19): the keys of a
segment in, the samples and the column each method adds out (``defect``
for matrix, ``norm`` for lerp), and one line a segment saying what slerp
computed there."""

from __future__ import annotations

import sys
from dataclasses import replace

import click
import numpy as np

from ..core.euler import euler_from_quat
from ..core.interpolate import ambiguous, opposite
from ..core.quaternion import to_scalar_last
from ..core.teaching import (LECTURE_LERP_DOT, TEACHING_METHODS, euler_lerp, matrix_blend, raw_lerp, segments,
                             slerp_segment)
from ..io import kinds
from ..io.kinds import Note
from ..io.table import Block

#: The column each teaching method adds after the rotation.
EXTRA_NAMES = {"matrix": ["defect"], "lerp": ["norm"], "euler": []}


def check_teaching(method: str, targets, rates, groups: int = 0) -> None:
    """Bad usage of a teaching method: lerp's blend is no rotation (only
    --to quat writes it as it is); none has rates; one rotation group."""
    if method not in TEACHING_METHODS:
        return
    if method == "lerp" and tuple(targets) != ("quat",):
        raise click.UsageError("--method lerp writes the raw blend, which is not a rotation: only --to quat "
                               "writes it (its norm beside it)")
    if rates:
        raise click.UsageError(f"--rates is the angular velocity of slerp, squad or spline; --method {method} is "
                               "shown for its path only")
    if groups:
        raise click.UsageError(f"--method {method} interpolates one rotation group: pick it with --group NAME")


def written_angles(values: np.ndarray | None, seq: str | None, conv) -> np.ndarray | None:
    """Keys written as Euler angles in the output's sequence, in sequence
    order and radians: --method euler uses them as written (None: derive)."""
    if values is None or seq != conv.seq:
        return None
    reading = conv.inp
    perm = reading.written_perm(seq)
    angles = np.asarray(values, dtype=np.float64)
    angles = angles[:, np.argsort(perm)] if perm else angles
    return np.radians(angles) if reading.degrees else angles


def between(method: str, q1, q2, t, conv, a1=None, a2=None) -> tuple[np.ndarray, np.ndarray | None]:
    """A teaching method's samples between keys q1, q2 (N, 4) at fractions t
    (N,): rotations (lerp: the raw blend), and the added column (N, 1) or
    None. a1, a2: the keys' Euler angles as written (radians), if any."""
    if method == "euler":
        if a1 is None:
            a1 = euler_from_quat(q1, seq=conv.seq, degrees=False)
            a2 = euler_from_quat(q2, seq=conv.seq, degrees=False)
        return euler_lerp(a1, a2, t, seq=conv.seq), None
    if method == "matrix":
        q, defect = matrix_blend(q1, q2, t)
        return q, defect[:, None]
    blend, norm = raw_lerp(q1, q2, t)
    return blend, norm[:, None]


def blocks_of(method: str, q, extra, targets, conv, hemisphere=None):
    """Output blocks of a teaching method's samples, and their warnings."""
    from .runtime import representation_blocks

    if method == "lerp":  # written as blended: no sign made canonical, no normalising
        own = [Block("quat", kinds.columns("quat", conv), to_scalar_last(q) if conv.scalar_last else q + 0.0)]
        notes = []
    else:
        own, notes = representation_blocks(q, targets, conv, hemisphere)
    if extra is not None:
        own.append(Block(EXTRA_NAMES[method][0], EXTRA_NAMES[method], extra))
    return own, notes


class TeachingPath:
    """Keys (K ≥ 1) interpolated by a teaching method, with numeric columns
    linear: the interface of :class:`~quatcli.engine.resample.Path`."""

    def __init__(self, method: str, t, q, values, conv, written=None):
        self.method, self.t, self.q, self.values, self.conv = method, t, q, values, conv
        self.angles = written if written is not None else (
            euler_from_quat(q, seq=conv.seq, degrees=False) if method == "euler" else None)
        self.extra = None

    def sample(self, times):
        times = np.asarray(times, dtype=np.float64)
        if len(self.t) == 1:
            i, tau = np.zeros(len(times), dtype=int), np.zeros(len(times))
            j = i
        else:
            i, tau = segments(self.t, times)
            j = i + 1
        a1 = a2 = None
        if self.angles is not None:
            a1, a2 = self.angles[i], self.angles[j]
        q, self.extra = between(self.method, self.q[i], self.q[j], tau, self.conv, a1, a2)
        v = self.values
        numbers = (1.0 - tau[:, None]) * v[i] + tau[:, None] * v[j] if v.shape[1] else v[i]
        return q, numbers, []


def explain_segments(q: np.ndarray, labels, conv, *, shortest: bool = True) -> None:
    """slerp --explain: one line a segment on stderr (SPEC §19)."""
    if len(q) < 2:
        return
    s = slerp_segment(q[:-1], q[1:], shortest=shortest)
    unit = "°" if conv.degrees else " rad"
    to_unit = np.degrees if conv.degrees else (lambda x: x)
    for k, where in enumerate(labels):
        dot, psi, sin_psi = float(s["dot"][k]), float(to_unit(s["psi"][k])), float(s["sin_psi"][k])
        flip = "q2 flipped to −q2 (the shorter way)" if s["flipped"][k] else "q2 kept as given"
        if sin_psi == 0:
            small = ("ψ = 0: the sin-ratio weights are 0/0 (lecture code falls back to the linear 1−t, t); "
                     "quatcli's q1·(q1⁻¹q2)ᵗ needs no division by sin ψ")
        else:
            w = float(s["w1"][k])
            small = (f"sin ψ = {sin_psi:.6g}: quatcli's q1·(q1⁻¹q2)ᵗ needs no division by sin ψ; at t = ½ the "
                     f"sin-ratio weights {w:.6g}, {w:.6g} beside the linear 0.5, 0.5")
            if abs(float(s["used_dot"][k])) > LECTURE_LERP_DOT:
                small += f" (|dot| > {LECTURE_LERP_DOT}: where lecture code blends linearly instead)"
        click.echo(f"quatcli: explain: {where}: dot q1·q2 = {dot:.6g}; {flip}; ψ = {psi:.6g}{unit} "
                   f"(a turn of {2 * psi:.6g}{unit}); {small}", file=sys.stderr)


def keys_reading(layout, conv):
    """The conventions the keys' own columns were read in: a header's unit
    wins, and named columns come in the sequence's order (as quats_of reads them)."""
    reading = conv.inp
    if layout.degrees is not None:
        reading = replace(reading, degrees=layout.degrees)
    if layout.in_sequence_order and reading.angle_order:
        reading = replace(reading, angle_order=None)
    return reading


def warn_pairs(reporter, q: np.ndarray, lines: np.ndarray, long_path: bool, prefix: str = "") -> None:
    """Neighbouring keyframes whose path is not unique: 180° apart on the
    shortest path, or q and −q exactly on the long one."""
    flagged = opposite(q[:-1], q[1:]) if long_path else ambiguous(q[:-1], q[1:])
    for i in np.flatnonzero(flagged):
        if long_path:
            message = ("keyframes are q and −q, the same rotation: the long path is a full turn about no "
                       "particular axis, took one about the first key's own x axis")
            topic = "keyframe pairs were q and −q"
        else:
            message = "keyframes 180° apart: no unique shortest path, took the one their signs give"
            topic = "keyframe pairs were 180° apart"
        reporter.note(f"{prefix}lines {lines[i]}–{lines[i + 1]}", Note(int(i), message, topic))
