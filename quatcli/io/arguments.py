"""Rotation and pose arguments as numbers (SPEC §2, §16): each argument's
kind decided (its prefix, else --from, else its count), its count checked,
and all of one kind converted together. Errors name the argument
(``argument 2: …``) and say what was expected and what was found.

A pose is (R, t) with a scale s for a similarity, x ↦ s·R·x + t: an ``m:``
of 12 ([R|t] row-major, what ``--to pose`` and KITTI write) or 16 numbers
(4×4, last row 0,0,0,1), or ``pose:X,Y,Z,…`` (a position, then a quaternion
in the convention's order or Euler angles in its sequence and unit). Pose
matrices are always active, x ↦ R·x + t, as rows of 12 or 16 are read
(``--passive`` is about 3×3 matrices, whose transpose a DCM is). Every other
argument is a rotation, t = 0, s = 1.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..core.euler import SEQUENCES
from ..core.matrix import ORTHONORMAL_TOLERANCE
from ..core.poses import similarity_scale
from ..core.quaternion import FloatArray, InvalidRotationError
from . import kinds
from .literal import POSE, POSE_COUNTS, LiteralError, UnknownKindError, parse_rotation

#: The kind of an ``m:`` of 12 or 16 numbers, [R|t] (kinds' row kind "pose").
POSE_MATRIX = "pose"
#: The kind of ``pose:X,Y,Z,…`` (a position, then a quaternion or Euler angles).
POSE_LITERAL = "pose-literal"
MATRIX_COUNTS = (9, 12, 16)


class ArgumentError(LiteralError):
    """An argument that is no rotation or pose; ``usage`` when the command
    line is at fault (an unknown kind or sequence, 3 ambiguous numbers) rather
    than the numbers (exit 2, not 1)."""

    def __init__(self, message: str, *, usage: bool = False):
        super().__init__(message)
        self.usage = usage


class Labelled(str):
    """A command-line value that knows how messages name it (``argument 2``,
    ``--after``): the command's parser gives each its label, so a list of
    some of a command's values (a point after its rotation, an option's
    rotation read alone) is still named by where the user wrote it."""

    label: str

    def __new__(cls, text: str, label: str) -> "Labelled":
        obj = super().__new__(cls, text)
        obj.label = label
        return obj

    def __reduce__(self):  # pickled for worker processes with its label
        return Labelled, (str(self), self.label)


def argument_label(i: int, text: str | None = None) -> str:
    """How a message names the ``i``-th value of a list (0-based): the label
    the command line gave ``text`` where it has one, else ``argument i+1``."""
    return getattr(text, "label", None) or f"argument {i + 1}"


@dataclass(frozen=True)
class Argument:
    """One argument as read: its kind (after --from and counting), the Euler
    sequence it names (if any), its numbers, and its text for messages."""

    kind: str
    numbers: tuple[float, ...]
    text: str
    seq: str | None = None

    @property
    def has_translation(self) -> bool:
        return self.kind in (POSE_MATRIX, POSE_LITERAL)


@dataclass
class Poses:
    """Arguments converted: unit quaternions (N, 4) scalar first, translations
    (N, 3), scales (N,), and the warnings as (argument index, note) pairs."""

    q: FloatArray
    t: FloatArray
    s: FloatArray
    notes: list[tuple[int, kinds.Note]]


def resolve_kind(numbers: Sequence[float], given: str | None, source_kind: str | None, label: str, text: str) -> str:
    """The kind of a literal: its own prefix, else --from, else by count
    (4 a quaternion, 9 a matrix, 12 or 16 a pose matrix)."""
    kind = given or source_kind or kinds.kind_for_count(len(numbers)) or ("matrix" if len(numbers) == 12 else None)
    if kind is None:
        if len(numbers) == 3:
            raise ArgumentError(
                f"{label}: 3 bare numbers ({text.strip()!r}) could be Euler angles or a rotation vector: "
                "say which with --from euler or --from rotvec, or write e:… or rv:…", usage=True)
        raise ArgumentError(
            f"{label}: expected a rotation (4 numbers for a quaternion, 9 for a matrix, 12 or 16 for a pose "
            f"[R|t], or KIND:NUMBERS), found {len(numbers)} numbers ({text.strip()!r})")
    return kind


def check_count(kind: str, numbers: Sequence[float], label: str, text: str) -> None:
    if kind == POSE:
        if len(numbers) not in POSE_COUNTS:
            raise ArgumentError(f"{label}: pose needs 6 numbers (x,y,z then 3 Euler angles) or 7 (x,y,z then a "
                                f'quaternion), found {len(numbers)} ("{text.strip()}")')
        return
    wanted = MATRIX_COUNTS if kind == "matrix" else kinds.count(kind)
    if len(numbers) not in wanted:
        need = ", ".join(str(n) for n in wanted[:-1]) + " or " + str(wanted[-1]) if len(wanted) > 1 else str(wanted[0])
        raise ArgumentError(f'{label}: {kind} needs {need} numbers, found {len(numbers)} ("{text.strip()}")')


def parse_arguments(texts: Sequence[str], source_kind: str | None) -> list[Argument]:
    """Each argument's kind and numbers, checked; ArgumentError names the first bad one."""
    out = []
    for i, text in enumerate(texts):
        label = argument_label(i, text)
        try:
            lit = parse_rotation(text)
        except UnknownKindError as exc:
            raise ArgumentError(f"{label}: {exc}", usage=True) from None
        except LiteralError as exc:
            raise ArgumentError(f"{label}: {exc}") from None
        kind = resolve_kind(lit.numbers, lit.kind, source_kind, label, text)
        check_count(kind, lit.numbers, label, text)
        if lit.seq is not None and lit.seq not in SEQUENCES:
            raise ArgumentError(f"{label}: unknown Euler sequence {lit.seq!r}: expected one of {' '.join(SEQUENCES)}",
                                usage=True)
        if kind == POSE:
            kind = POSE_LITERAL
        elif kind == "matrix" and len(lit.numbers) in (12, 16):
            kind = POSE_MATRIX
        out.append(Argument(kind, lit.numbers, text, lit.seq))
    return out


def convert_arguments(args: Sequence[Argument], conv: kinds.Conventions, *, similarity: bool = False) -> Poses:
    """The arguments as poses, in the output axes of ``conv`` (its frame; none:
    as read). Those of one kind go through the core's vectorised path
    together. A pose matrix whose 3×3 block is s·R keeps its s with
    ``similarity``; else it is an error naming s, unless ``conv.orthonormalize``
    (then its rotation is taken, with a warning)."""
    n = len(args)
    q, t, s = np.empty((n, 4)), np.zeros((n, 3)), np.ones(n)
    notes: list[tuple[int, kinds.Note]] = []
    groups: dict[tuple[str, str | None, int], list[int]] = {}
    for i, arg in enumerate(args):
        groups.setdefault((arg.kind, arg.seq, len(arg.numbers)), []).append(i)
    for (kind, seq, width), members in groups.items():
        values = np.array([args[i].numbers for i in members], dtype=np.float64).reshape(len(members), width)
        try:
            if kind == POSE_MATRIX:
                rq, rt, rs, warnings = _pose_matrices(values, conv, similarity)
            elif kind == POSE_LITERAL:
                rt = values[:, :3]
                _finite(rt, "a position")
                rotation = "quat" if width == 7 else "euler"
                rq, warnings = kinds.to_quat(rotation, values[:, 3:], conv, rows=False)
                rs = np.ones(len(members))
            else:
                rq, warnings = kinds.to_quat(kind, values, conv, seq=seq, rows=False)
                rt, rs = np.zeros((len(members), 3)), np.ones(len(members))
        except InvalidRotationError as exc:
            i = members[exc.rows[0]]
            raise ArgumentError(f"{argument_label(i, args[i].text)}: {exc.reasons[0]}") from None
        q[members], t[members], s[members] = rq, rt, rs
        notes += [(members[note.row], note) for note in warnings]
    if any(arg.has_translation for arg in args):
        t = kinds.reframe_points(t, conv)
    return Poses(q, t, s, sorted(notes, key=lambda pair: pair[0]))


def _finite(values: FloatArray, what: str) -> None:
    bad = ~np.isfinite(values).all(axis=1)
    if bad.any():
        raise InvalidRotationError.where(bad, lambda i: f"{what} must be finite, found NaN or infinity")


def _pose_matrices(values: FloatArray, conv: kinds.Conventions, similarity: bool):
    """Rows of 12 ([R|t]) or 16 (4×4) numbers: the rotation, translation and
    scale of each, x ↦ s·R·x + t; the 3×3 block must be s·R with s > 0."""
    if values.shape[1] == 16:
        written = values
        if conv.inp.column_major:  # glTF's node.matrix, three.js's elements, WebXR's (SPEC §18)
            values = kinds.row_major(values)
        last = values[:, 12:]
        ok = np.all(last == (0.0, 0.0, 0.0, 1.0), axis=1)
        if not ok.all():
            raise InvalidRotationError.where(~ok, lambda i: "a 4×4 pose needs the last row 0,0,0,1, found "
                                             + ",".join(f"{v:g}" for v in last[i])
                                             + kinds.transposed_hint(written, i, conv.inp))
        values = values[:, :12]
    _finite(values, "a pose matrix")
    blocks = values[:, list(kinds.POSE_ROTATION)].reshape(-1, 3, 3)
    translation = values[:, list(kinds.POSE_TRANSLATION)]
    scale, defect, det = similarity_scale(blocks)
    uneven = defect > ORTHONORMAL_TOLERANCE
    bad = (det <= 0) | (uneven & ~conv.orthonormalize) | ((scale != 1) & ~uneven & ~similarity
                                                         & ~conv.orthonormalize)
    if bad.any():
        raise InvalidRotationError.where(bad, lambda i: _scale_problem(blocks[i], scale[i], det[i], uneven[i]))
    warnings: kinds.Warnings = []
    taken = ~uneven & (scale != 1)  # s·R: the rotation read from R = block / s
    if taken.any():
        blocks = np.where(taken[:, None, None], blocks / scale[:, None, None], blocks)
        if not similarity:
            warnings += [kinds.Note(int(i), f"pose matrix: scale {scale[i]:.6g} dropped (its 3×3 block is "
                                            f"{scale[i]:.6g}·R): --orthonormalize took the rotation R")
                         for i in np.flatnonzero(taken)]
            scale = np.ones_like(scale)
    rows = values.copy()
    rows[:, list(kinds.POSE_ROTATION)] = blocks.reshape(-1, 9)
    # Uneven blocks reach here only under --orthonormalize, whose repair warns as for any matrix.
    q, more = kinds.to_quat(POSE_MATRIX, rows, conv, rows=False)
    return q, translation, np.where(uneven, 1.0, scale), warnings + more


def _scale_problem(block: FloatArray, scale: float, det: float, uneven: bool) -> str:
    if det < 0:
        return (f"the 3×3 block of a pose needs det > 0, found det = {det:.6g}: a reflection (a mirror image), "
                "not a rotation")
    if det == 0 or not uneven:
        if det == 0:
            return "the 3×3 block of a pose is singular (det = 0): it flattens space, no rotation does"
        return (f"the 3×3 block is {scale:.6g}·R, a rotation times a scale {scale:.6g} (a similarity), where a "
                "rotation was expected: --orthonormalize takes its rotation")
    sv = np.linalg.svd(block, compute_uv=False)
    return (f"the 3×3 block scales unevenly (singular values {sv[0]:.6g}, {sv[1]:.6g}, {sv[2]:.6g}): it is "
            "neither a rotation nor a rotation times one scale (--orthonormalize projects it to the nearest "
            "rotation)")

