"""Every representation as the CLI and CSV see it: how many numbers, what
columns are called, and how to go to and from the quaternion hub.

Values are 2-D float arrays, one rotation a row, in the column order of
:func:`columns`; errors are :class:`~quatcli.core.quaternion.InvalidRotationError`
naming the rows, warnings are returned as :class:`Note` s for the caller to
report.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..core.axisangle import axis_angle_from_quat, quat_from_axis_angle, quat_from_rotvec, rotvec_from_quat
from ..core.euler import check_seq, euler_from_quat, quat_from_euler
from ..core.matrix import (
    REPAIR_WARNING,
    check_matrix,
    nearest_rotation,
    polar_rotation,
    quat_from_matrix,
    split_homogeneous,
    unit_matrix,
)
from ..core import names as _names
from ..core.frames import written_order
from ..core.presets import Preset, preset
from ..core.quaternion import (
    UNIT_ULPS,
    FloatArray,
    InvalidRotationError,
    canonical_sign,
    check_quat,
    from_scalar_last,
    identity,
    to_scalar_last,
    unit_and_norm,
)
from .notes import ONE_BY_ONE, Note, Warnings, topic_notes  # noqa: F401  (kinds.Note and friends, as before)


@dataclass(frozen=True)
class Conventions:
    """The switches of SPEC §1 that decide how numbers are read and written,
    and the tolerances of the warnings about them (``gimbal_tol`` in
    degrees, whatever the unit of the angles)."""

    seq: str = "ZYX"
    in_seq: str | None = None
    degrees: bool = True
    scalar_last: bool = False
    canonical: bool = True
    orthonormalize: bool = False
    norm_tol: float = 1e-6
    gimbal_tol: float = 1.0
    #: Matrices are passive (transform coordinates: the aerospace DCM, Rᵀ).
    passive: bool = False
    #: The order in which Euler angles of ``seq`` are written, when it is not
    #: the sequence's own: Unity writes x,y,z of its z-x-y sequence.
    angle_order: str | None = None
    #: Input-side conventions where they differ (``--in-convention``).
    reading: "Conventions | None" = None
    #: Re-expresses input rotations in the output axes (a frames.FrameChange).
    frame: object | None = None
    #: Why nothing is re-expressed although one side has axes (warned once, SPEC §9).
    axes_note: str | None = None
    #: Axis letters whose Euler angles are written in [0, 360°) (``--wrap 360``; ArduPilot's yaw).
    wrap: str = ""
    #: The angle unit was given by --radians/--degrees, not a preset or the default: a
    #: header's unit that contradicts it is an error; otherwise the header wins.
    unit_given: bool = False
    #: The preset these conventions come from (None: flags and defaults only).
    preset: str | None = None
    #: The sequence is said (by a preset or beside one): it holds for Euler columns
    #: named by axis letter, whose order in the file then says nothing (SPEC §18).
    seq_said: bool = False
    #: How 9 or 16 matrix numbers are laid out, "row" or "column" (--matrix-order); None: the preset's.
    matrix_order: str | None = None

    @property
    def input_seq(self) -> str:
        return self.in_seq or (self.reading.seq if self.reading is not None else self.seq)

    @property
    def inp(self) -> "Conventions":
        """The conventions rotations are read in."""
        return self.reading if self.reading is not None else self

    def written_perm(self, seq: str) -> list[int] | None:
        """Where each written column's angle comes in ``seq`` when these
        conventions write its angles in another order (:func:`written_order`);
        only their own sequence has one."""
        return written_order(seq, self.angle_order) if seq == self.seq else None

    def own_preset(self) -> Preset | None:
        return preset(self.preset) if self.preset else None

    @property
    def column_major(self) -> bool:
        """Matrices' numbers go down the columns (glTF's node.matrix, three.js's
        elements, WebXR's matrix): --matrix-order, else the preset's."""
        p = self.own_preset()
        return (self.matrix_order or (p.matrix_order if p is not None else "row")) == "column"

    def angle_signs(self, seq: str) -> FloatArray | None:
        """Each angle's sign in ``seq``'s order where the preset turns some
        the other way (FRotator's pitch and roll), or None."""
        p = self.own_preset()
        if p is None or not p.angle_signs or seq != p.euler:
            return None
        return np.array([-1.0 if c == "-" else 1.0 for c in p.angle_signs])

    def angle_columns(self, seq: str) -> tuple[str, str, str] | None:
        """The names the preset gives its angles, in written order, when
        ``--to euler`` names its columns so (Unreal's pitch, yaw, roll)."""
        p = self.own_preset()
        return p.angle_names if p is not None and p.names_columns and seq == p.euler else None


def vectors_left_alone(header: list[str] | None, passthrough: list[int], conv: Conventions) -> str | None:
    """The warning for columns that name a vector (body rates, a velocity)
    and pass through unchanged (SPEC §4) while the axes change: only
    rotations and positions are re-expressed, so such a vector stays in the
    input's axes beside rotations in the output's. None when no axes change."""
    frame = conv.frame
    if header is None or frame is None or frame.identity:
        return None
    names = [header[i] for i in passthrough if i < len(header)]
    groups = _names.vector_groups(names)
    if not groups:
        return None
    listed = "; ".join(", ".join(names[i] for i in group) for group in groups)
    return (f"{listed} pass through unchanged, still in the input's axes ({frame.source}): only rotations "
            f"and pose positions are re-expressed in {frame.target}")


def reframe_points(p: FloatArray | None, conv: Conventions) -> FloatArray | None:
    """Points or translations (N, 3) read in the input's axes, in the
    output's (SPEC §9: C_w·p); as they are when no axes change."""
    if p is None or conv.frame is None:
        return p
    return conv.frame.points(p)


#: Where R and t sit in a pose row: 3×4 [R|t] row-major (KITTI), or the
#: first 12 of a 4×4 homogeneous matrix.
POSE_ROTATION = (0, 1, 2, 4, 5, 6, 8, 9, 10)
POSE_TRANSLATION = (3, 7, 11)
POSE_NAMES = ["r11", "r12", "r13", "tx", "r21", "r22", "r23", "ty", "r31", "r32", "r33", "tz"]
TRANSLATION_NAMES = ["tx", "ty", "tz"]


def count(kind: str) -> tuple[int, ...]:
    """The numbers a kind takes; matrix accepts 9 or a 4×4 homogeneous 16,
    a pose 12 ([R|t]) or 16."""
    return {"quat": (4,), "matrix": (9, 16), "axis-angle": (4,), "rotvec": (3,), "euler": (3,), "identity": (0,),
            "pose": (12, 16)}[kind]


def kind_for_count(n: int, *, rows: bool = False) -> str | None:
    """The kind bare numbers are without --from: 4 a quaternion, 9 a
    matrix, 16 a 4×4 matrix (a pose in rows, whose translation goes out);
    in rows also 12, a 3×4 [R|t] pose (KITTI); None otherwise (3 could be
    Euler angles or a rotation vector).

    >>> kind_for_count(4), kind_for_count(16), kind_for_count(3), kind_for_count(12, rows=True)
    ('quat', 'matrix', None, 'pose')
    """
    if rows and n in (12, 16):
        return "pose"
    return {4: "quat", 9: "matrix", 16: "matrix"}.get(n)


#: A 4×4's element names in column-major order (glTF, three.js, WebXR store them so).
POSE_COLUMN_NAMES = [f"m{i}{j}" for j in (1, 2, 3, 4) for i in (1, 2, 3, 4)]
#: Where each of n×n numbers written column-major sits when written row-major.
_TRANSPOSED = {9: np.arange(9).reshape(3, 3).T.reshape(-1), 16: np.arange(16).reshape(4, 4).T.reshape(-1)}


def pose_names(conv: Conventions | None = None) -> list[str]:
    """``--to pose``'s columns: [R|t] row-major, or the whole 4×4 column-major."""
    return POSE_COLUMN_NAMES if conv is not None and conv.column_major else POSE_NAMES


def pose_values(q: FloatArray, translation: FloatArray, conv: Conventions | None = None) -> FloatArray:
    """Rows of 12 numbers, 3×4 [R|t] row-major, of rotations and translations;
    16, the 4×4 column-major, where ``conv`` says so (SPEC §18)."""
    out = np.empty((len(q), 12))
    out[:, list(POSE_ROTATION)] = unit_matrix(q).reshape(-1, 9) + 0.0
    out[:, list(POSE_TRANSLATION)] = translation
    if conv is not None and conv.column_major:
        whole = np.concatenate([out, np.broadcast_to([0.0, 0.0, 0.0, 1.0], (len(q), 4))], axis=1)
        return whole[:, _TRANSPOSED[16]]
    return out


def row_major(values: FloatArray) -> FloatArray:
    """Rows of 9 or 16 numbers written column-major, as row-major ones."""
    return values[:, _TRANSPOSED[values.shape[1]]]


def transposed_hint(values: FloatArray, i: int, conv: Conventions) -> str:
    """What to say of a 4×4 (its numbers as written) whose last row is not
    0,0,0,1 but would be in the other layout: it looks transposed, and
    --matrix-order says how it is."""
    other = values[i] if conv.column_major else values[i, _TRANSPOSED[16]]
    if not np.array_equal(other[12:], [0.0, 0.0, 0.0, 1.0]):
        return ""
    if conv.column_major:
        return "; read column-major it looks transposed: --matrix-order row reads it by rows"
    return ("; its last column is 0,0,0,1, so it looks transposed (column-major, as glTF, three.js and WebXR "
            "store matrices): --matrix-order column reads it so")


def columns(kind: str, conv: Conventions, seq: str | None = None) -> list[str]:
    """Column names of a representation, as written in headers and read back.
    With radians, angle columns carry their unit (SPEC §5), so that the
    next quatcli in a pipe reads them as radians.

    >>> columns("euler", Conventions(seq="ZYX"))
    ['Z1', 'Y2', 'X3']
    >>> columns("quat", Conventions(scalar_last=True))
    ['qx', 'qy', 'qz', 'qw']
    >>> columns("axis-angle", Conventions(degrees=False))
    ['ax', 'ay', 'az', 'angle[rad]']
    """
    unit = "" if conv.degrees else "[rad]"
    if kind == "quat":
        return ["qx", "qy", "qz", "qw"] if conv.scalar_last else ["qw", "qx", "qy", "qz"]
    if kind == "matrix":  # column-major: each element still named by its row and column
        return [f"r{i}{j}" for j in (1, 2, 3) for i in (1, 2, 3)] if conv.column_major else \
            [f"r{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3)]
    if kind == "axis-angle":
        return ["ax", "ay", "az", f"angle{unit}"]
    if kind == "rotvec":
        return [f"rx{unit}", f"ry{unit}", f"rz{unit}"]
    if kind == "euler":
        s = seq or conv.seq
        names = [f"{letter}{n}{unit}" for n, letter in enumerate(s, start=1)]
        if (named := conv.angle_columns(s)) is not None:
            return [f"{name}{unit}" for name in named]
        perm = conv.written_perm(s)
        return [names[i] for i in perm] if perm else names
    raise ValueError(f"unknown kind {kind!r}")


def to_quat(kind: str, values: FloatArray, conv: Conventions, *, seq: str | None = None,
            rows: bool = True) -> tuple[FloatArray, Warnings]:
    """Unit quaternions (N, 4), scalar first, of N rows of ``kind`` numbers
    read in ``conv.inp``'s conventions and re-expressed in the output axes
    (``conv.frame``), with the signs the numbers give (``--long`` slerps by
    them); output decides canonical signs. ``rows``: the numbers are a
    stream's fields (errors then say how to name other columns)."""
    q, warnings = _to_quat(kind, np.asarray(values, dtype=np.float64), conv.inp, seq=seq, rows=rows)
    if conv.frame is not None:
        q = conv.frame.unit_rotations(q)
    return q, warnings


def _to_quat(kind: str, values: FloatArray, conv: Conventions, *, seq: str | None = None,
             rows: bool = True) -> tuple[FloatArray, Warnings]:
    values = np.asarray(values, dtype=np.float64)
    warnings: Warnings = []
    if kind == "identity":
        return identity(len(values)), warnings
    if kind in ("pose", "matrix") and values.shape[1] in (9, 16) and conv.column_major:
        written, values = values, row_major(values)
    else:
        written = values
    if kind == "pose":  # the rotation of [R|t] (the stream carries t itself)
        if values.shape[1] == 16:
            ok = np.all(values[:, 12:] == np.array([0.0, 0.0, 0.0, 1.0]), axis=1)
            if not ok.all():
                raise InvalidRotationError.where(
                    ~ok, lambda i: f"a 4×4 pose needs the last row 0,0,0,1, found {_numbers(values[i, 12:])}"
                                   f"{transposed_hint(written, i, conv)}")
        return _to_quat("matrix", values[:, list(POSE_ROTATION)], replace(conv, passive=False, matrix_order="row"),
                        rows=False)
    if kind == "quat":
        q = from_scalar_last(values) if conv.scalar_last else values
        norms = check_quat(q)
        off = np.abs(norms - 1.0)
        rows = np.flatnonzero(off > conv.norm_tol)
        def shown(i: int) -> str:
            return f"{norms[i]:.9g}" if np.isfinite(norms[i]) else "beyond float64 (over 1.8e+308)"

        warnings += topic_notes(rows, off[rows], lambda i: f"quaternion norm is {shown(i)}, not 1: normalised",
                                "rows had a non-unit norm", shown,
                                "quaternion norm is not 1: normalised", each=True)
        # Unit to the last ulps: kept as written, so exact output reads back identical;
        # a norm past float64 (finite components) is scaled before it is divided by.
        unit = q / np.where(np.isfinite(norms), norms, 1.0)[:, None]
        huge = ~np.isfinite(norms)
        if huge.any():
            unit[huge] = unit_and_norm(q[huge])[0]
        return np.where((off > UNIT_ULPS)[:, None], unit, q), warnings
    if kind == "matrix":
        if values.shape[1] == 16:
            R, translation, ok = split_homogeneous(values.reshape(-1, 4, 4))
            if not ok.all():
                raise InvalidRotationError.where(
                    ~ok, lambda i: f"a 4×4 matrix needs the last row 0,0,0,1, found {_numbers(values[i, 12:])}"
                                   f"{transposed_hint(written, i, conv)}")
            moved = np.flatnonzero(np.any(translation != 0, axis=-1))
            warnings += [Note(int(i), f"4×4 matrix: translation {_numbers(translation[i])} ignored",
                              "4×4 rows had their translation ignored") for i in moved]
        else:
            R = values.reshape(-1, 3, 3)
        if conv.passive:  # the DCM transforms coordinates: the rotation is its transpose
            R = np.swapaxes(R, -1, -2)
        if conv.orthonormalize:
            repaired = nearest_rotation(R)
            moved_by = np.sqrt(np.sum((repaired - R) ** 2, axis=(-2, -1)))
            warnings += [Note(int(i), f"--orthonormalize moved the matrix by {moved_by[i]:.3g} (Frobenius norm), "
                                      f"more than {REPAIR_WARNING:g}: more than rounding drift",
                              "matrices moved by more than 1e-3 in the repair", float(moved_by[i]),
                              f"{moved_by[i]:.3g}")
                         for i in np.flatnonzero(moved_by > REPAIR_WARNING)]
            R = repaired
        try:
            defect = check_matrix(R)
        except InvalidRotationError as exc:
            exc.reasons = [r + " (--orthonormalize projects it to the nearest rotation)" if "RᵀR" in r else r
                           for r in exc.reasons]
            if rows and values.shape[1] == 9:  # nine fields need not be a matrix (a ROS message's fields by position)
                exc.reasons = [r + "; if these 9 numbers are no matrix, name the rotation's columns with --columns "
                                   "(and its kind with --from)" for r in exc.reasons]
            raise
        # A matrix that passes is read as its nearest rotation (SPEC §12: as evo
        # and scipy read KITTI's float32 rows); exact ones are left as they are.
        off = np.flatnonzero(defect > 4e-16)
        if len(off):
            R = R.copy()
            R[off] = polar_rotation(R[off])
        return quat_from_matrix(R, check=False, canonical=False), warnings
    if kind in ("euler", "axis-angle") and conv.degrees:
        warnings += _radians_read_as_degrees(values[:, 3:] if kind == "axis-angle" else values, kind)
    if kind == "axis-angle":
        return quat_from_axis_angle(values[:, :3], values[:, 3], degrees=conv.degrees, canonical=False), warnings
    if kind in ("rotvec", "euler") and not conv.degrees:
        warnings += _degrees_read_as_radians(values, kind)
    if kind == "rotvec":
        return quat_from_rotvec(values, degrees=conv.degrees, canonical=False), warnings
    if kind == "euler":
        seq = check_seq(seq or conv.input_seq)
        perm = conv.written_perm(seq)  # conv is the reading side here
        if perm:
            values = values[:, np.argsort(perm)]
        if (signs := conv.angle_signs(seq)) is not None:
            values = values * signs
        return quat_from_euler(values, seq=seq, degrees=conv.degrees, canonical=False), warnings
    raise ValueError(f"unknown kind {kind!r}")


#: A topic whose warning is written once a run, whatever the rows (the reporter's rule).
ONCE = "once: "


def _degrees_read_as_radians(values: FloatArray, kind: str) -> Warnings:
    """SPEC §9's plausibility check: angles read as radians that reach past
    2π (a yaw column reaching 359) are almost surely degrees."""
    big = np.abs(values) > 2 * np.pi
    if not big.any():
        return []
    column = int(np.argmax(np.abs(values).max(axis=0)))
    row = int(np.flatnonzero(big[:, column])[0])
    largest = values[np.argmax(np.abs(values[:, column])), column]
    what = "Euler angle" if kind == "euler" else "rotation-vector component"
    return [Note(row, f"{what} {column + 1} reaches {largest:g}, read as radians: past 2π it looks like degrees "
                      "(radians come from --radians or a preset's unit; drop it, or give --degrees beside "
                      "--convention)", topic=ONCE + "degrees read as radians")]


#: π/2, π and 2π as people write them, to the 4 digits SPEC §19 takes as a sign.
_RADIAN_LANDMARKS = {1.5708: "π/2", 3.1416: "π", 6.2832: "2π"}


def _radians_read_as_degrees(values: FloatArray, kind: str) -> Warnings:
    """SPEC §19's mirror of the check above: angles read as degrees that all
    stay within ±2π, one of them π/2, π or 2π to 4 digits, are almost surely
    radians (1.5708 read as 1.57°)."""
    magnitude = np.abs(values)
    if not len(values) or not (magnitude <= 2 * np.pi + 5e-5).all():  # 6.2832 is 2π to 4 digits
        return []
    landmark = np.isin(np.round(magnitude, 4), list(_RADIAN_LANDMARKS))
    if not landmark.any():
        return []
    row, column = (int(k[0]) for k in np.nonzero(landmark))
    value = float(values[row, column])
    what = "the rotation angle" if kind == "axis-angle" else f"Euler angle {column + 1}"
    return [Note(row, f"{what} is {value:g}, read as degrees, and every angle is within ±2π: "
                      f"{_RADIAN_LANDMARKS[round(abs(value), 4)]} in radians? (give --radians)",
                 topic=ONCE + "radians read as degrees")]


def from_quat(kind: str, q: FloatArray, conv: Conventions, *, seq: str | None = None) -> FloatArray:
    """N rows of ``kind`` numbers, in :func:`columns` order, of unit quaternions (N, 4)."""
    if kind == "quat":
        out = canonical_sign(q) if conv.canonical else q
        out = out + 0.0
        return to_scalar_last(out) if conv.scalar_last else out
    if kind == "matrix":
        m = unit_matrix(q)
        out = (np.swapaxes(m, -1, -2) if conv.passive else m).reshape(-1, 9) + 0.0
        return row_major(out) if conv.column_major else out
    if kind == "axis-angle":
        axis, angle = axis_angle_from_quat(q, degrees=conv.degrees)
        return np.concatenate((axis, angle[:, None]), axis=1)
    if kind == "rotvec":
        return rotvec_from_quat(q, degrees=conv.degrees)
    if kind == "euler":
        return in_written_order(euler_from_quat(q, seq=seq or conv.seq, degrees=conv.degrees), seq or conv.seq, conv)
    raise ValueError(f"unknown kind {kind!r}")


def in_written_order(angles: FloatArray, seq: str, conv: Conventions) -> FloatArray:
    if (signs := conv.angle_signs(seq)) is not None:
        angles = angles * signs + 0.0
    if conv.wrap:
        full = 360.0 if conv.degrees else 2.0 * np.pi
        angles = angles.copy()
        for i, letter in enumerate(seq.lower()):
            if letter in conv.wrap:
                # (−180°, 0) moves up a turn; 0 stays 0 (never −0.0), 180° stays 180°.
                angles[:, i] = below_full(np.where(angles[:, i] < 0, angles[:, i] + full, angles[:, i]), full)
    perm = conv.written_perm(seq)
    return angles[:, perm] if perm else angles


def below_full(angles: FloatArray, full: float) -> FloatArray:
    """Angles in [0, full): one a hair below 0 (−1e-14°) moved up a turn is
    full itself in float64, or prints as it: that is 0 (``--wrap 360`` never
    writes 360; the hair is below the 9 decimals written)."""
    return np.where(full - angles < 5e-10, 0.0, angles) + 0.0


def _numbers(values: FloatArray) -> str:
    return ",".join(f"{v:g}" for v in values)
