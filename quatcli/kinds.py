"""Every representation as the CLI and CSV see it: how many numbers, what
columns are called, and how to go to and from the quaternion hub.

Values are 2-D float arrays, one rotation a row, in the column order of
:func:`columns`; errors are :class:`~quatcli.quaternion.InvalidRotationError`
naming the rows, warnings are returned as ``(row, message)`` pairs for the
caller to report.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .axisangle import axis_angle_from_quat, quat_from_axis_angle, quat_from_rotvec, rotvec_from_quat
from .euler import check_seq, euler_from_quat, quat_from_euler
from .matrix import check_matrix, matrix_from_quat, nearest_rotation, quat_from_matrix, split_homogeneous
from .quaternion import (
    UNIT_TOLERANCE,
    FloatArray,
    InvalidRotationError,
    canonical,
    check_quat,
    from_scalar_last,
    identity,
    to_scalar_last,
)

Warnings = list[tuple[int, str]]


@dataclass(frozen=True)
class Conventions:
    """The switches of SPEC §1 that decide how numbers are read and written."""

    seq: str = "ZYX"
    in_seq: str | None = None
    degrees: bool = True
    scalar_last: bool = False
    canonical: bool = True
    orthonormalize: bool = False

    @property
    def input_seq(self) -> str:
        return self.in_seq or self.seq


def count(kind: str) -> tuple[int, ...]:
    """The numbers a kind takes; matrix accepts 9 or a 4×4 homogeneous 16."""
    return {"quat": (4,), "matrix": (9, 16), "axis-angle": (4,), "rotvec": (3,), "euler": (3,), "identity": (0,)}[kind]


def kind_for_count(n: int) -> str | None:
    """The kind bare numbers are without --from: 4 a quaternion, 9 or 16 a
    matrix; None otherwise (3 could be Euler angles or a rotation vector).

    >>> kind_for_count(4), kind_for_count(16), kind_for_count(3)
    ('quat', 'matrix', None)
    """
    return {4: "quat", 9: "matrix", 16: "matrix"}.get(n)


def columns(kind: str, conv: Conventions, seq: str | None = None) -> list[str]:
    """Column names of a representation, as written in headers and read back.

    >>> columns("euler", Conventions(seq="ZYX"))
    ['Z1', 'Y2', 'X3']
    >>> columns("quat", Conventions(scalar_last=True))
    ['qx', 'qy', 'qz', 'qw']
    """
    if kind == "quat":
        return ["qx", "qy", "qz", "qw"] if conv.scalar_last else ["qw", "qx", "qy", "qz"]
    if kind == "matrix":
        return [f"r{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3)]
    if kind == "axis-angle":
        return ["ax", "ay", "az", "angle"]
    if kind == "rotvec":
        return ["rx", "ry", "rz"]
    if kind == "euler":
        s = seq or conv.seq
        return [f"{letter}{n}" for n, letter in enumerate(s, start=1)]
    raise ValueError(f"unknown kind {kind!r}")


def to_quat(kind: str, values: FloatArray, conv: Conventions, *, seq: str | None = None) -> tuple[FloatArray, Warnings]:
    """Unit quaternions (N, 4), scalar first, of N rows of ``kind`` numbers."""
    values = np.asarray(values, dtype=np.float64)
    warnings: Warnings = []
    if kind == "identity":
        return identity(len(values)), warnings
    if kind == "quat":
        q = from_scalar_last(values) if conv.scalar_last else values
        norms = check_quat(q)
        off = np.flatnonzero(np.abs(norms - 1.0) > UNIT_TOLERANCE)
        warnings += [(int(i), f"quaternion norm is {norms[i]:.9g}, not 1: normalised") for i in off]
        return q / norms[:, None], warnings
    if kind == "matrix":
        if values.shape[1] == 16:
            R, translation, ok = split_homogeneous(values.reshape(-1, 4, 4))
            if not ok.all():
                raise InvalidRotationError.where(
                    ~ok, lambda i: f"a 4×4 matrix needs the last row 0,0,0,1, found {_numbers(values[i, 12:])}"
                )
            moved = np.flatnonzero(np.any(translation != 0, axis=-1))
            warnings += [(int(i), f"4×4 matrix: translation {_numbers(translation[i])} ignored") for i in moved]
        else:
            R = values.reshape(-1, 3, 3)
        if conv.orthonormalize:
            finite = np.isfinite(R).all(axis=(-2, -1))
            if not finite.all():
                raise InvalidRotationError.where(~finite, lambda i: "a matrix must be finite, found NaN or infinity")
            R = nearest_rotation(R)
        check_matrix(R)
        return quat_from_matrix(R, check=False), warnings
    if kind == "axis-angle":
        return quat_from_axis_angle(values[:, :3], values[:, 3], degrees=conv.degrees), warnings
    if kind == "rotvec":
        return quat_from_rotvec(values, degrees=conv.degrees), warnings
    if kind == "euler":
        return quat_from_euler(values, seq=check_seq(seq or conv.input_seq), degrees=conv.degrees), warnings
    raise ValueError(f"unknown kind {kind!r}")


def from_quat(kind: str, q: FloatArray, conv: Conventions, *, seq: str | None = None) -> FloatArray:
    """N rows of ``kind`` numbers, in :func:`columns` order, of unit quaternions (N, 4)."""
    if kind == "quat":
        out = canonical(q) if conv.canonical else q
        return to_scalar_last(out) if conv.scalar_last else out
    if kind == "matrix":
        return matrix_from_quat(q).reshape(-1, 9)
    if kind == "axis-angle":
        axis, angle = axis_angle_from_quat(q, degrees=conv.degrees)
        return np.concatenate((axis, angle[:, None]), axis=1)
    if kind == "rotvec":
        return rotvec_from_quat(q, degrees=conv.degrees)
    if kind == "euler":
        return euler_from_quat(q, seq=seq or conv.seq, degrees=conv.degrees)
    raise ValueError(f"unknown kind {kind!r}")


def _numbers(values: FloatArray) -> str:
    return ",".join(f"{v:g}" for v in values)
