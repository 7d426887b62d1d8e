"""How a stream's rows are laid out: which columns the command reads (the
rotation, a time, a point, a translation, a keyframe's other numbers) and
which pass through, decided once from the header or the first row and the
flags."""

from __future__ import annotations

from dataclasses import dataclass, field

from ..core import names as _names
from .columns import (all_rotation_columns, as_named, header_unit, kind_by_count, named_columns, resolve_columns,
                      rotation_from_header, find_time_column)
from .kinds import Conventions, count
from .lines import StreamError, is_number



@dataclass
class Layout:
    """Where things are in each row. ``value_columns`` are the numeric
    columns the command reads, in the order it wants them (time first for
    keyframes, then the rotation's components, or the point's x, y, z);
    ``passthrough`` the others, written back unchanged in their places.
    ``degrees`` is the unit the header names for the angle columns (None:
    the command line's)."""

    delimiter: str | None  # None: runs of whitespace
    n_fields: int
    header: list[str] | None
    kind: str | None  # the rotation's kind; None for points
    seq: str | None
    value_columns: list[int]
    has_time: bool = False
    passthrough: list[int] = field(default_factory=list)
    degrees: bool | None = None
    #: Said once when the stream starts (how ambiguous names were read).
    warnings: list[str] = field(default_factory=list)
    #: How many values after the time are the rotation's; where in the
    #: values a translation tx, ty, tz is (a pose row, or named columns).
    rotation_width: int = 0
    translation_at: list[int] | None = None
    #: The translation's own column names when they are not tx, ty, tz (a
    #: position x, y, z read to be re-expressed in other axes).
    translation_names: list[str] | None = None
    #: Columns the output's own replace, when not all value columns (rotate
    #: per row reads a rotation it passes through, and writes the point).
    written: list[int] | None = None
    #: A last passthrough column written on its own line after its row
    #: (COLMAP's POINTS2D line), not beside it.
    trailer: bool = False
    #: Keyframes' other numeric columns, read as the last values (interpolated).
    extras: list[int] = field(default_factory=list)
    #: Euler columns found by their names (Z1, Y2, X3; yaw, pitch, roll) are
    #: picked in the sequence's own order: a preset's written order (Unity's
    #: x, y, z) no longer applies to them.
    in_sequence_order: bool = False

    @property
    def insert_at(self) -> int:
        """Where the output's own columns go among the passthrough ones."""
        own = self.written if self.written is not None else (
            self.value_columns[1:] if self.has_time else self.value_columns)
        first = min(own, default=0)
        return sum(1 for c in self.passthrough if c < first)

    def column_name(self, index: int) -> str:
        """How a message names a column: its header name, or its position."""
        return f"column {self.header[index]!r}" if self.header else f"column {index + 1}"

    @property
    def time_name(self) -> str:
        return self.column_name(self.value_columns[0]) if self.has_time else ""


def make_layout(*args, wants_translation: bool | str = False, extra: str | None = None, trailer: str | None = None,
                **kwargs) -> Layout:
    """Decide the columns from the header (or the first data row) and the
    flags; see :func:`_make_layout`. Names that tie are bad usage. Role
    ``"posed-points"``: rows that carry a rotation and a point x, y, z (the
    point's values first, then the rotation's; only the point is written,
    the rotation passes through). ``extra``: one more value read last,
    ``"time"`` (the rows' time, which still passes through) or a column
    (a name or 1-based index: a weight, consumed). ``trailer``: the name of
    a reader's last column that goes on its own line (COLMAP's POINTS2D)."""
    if kwargs.get("role") == "posed-points":
        return _posed_points(*args, **kwargs)
    try:
        layout = _make_layout(*args, **kwargs)
    except _names.AmbiguousColumns as exc:
        raise StreamError(str(exc), usage=True) from None
    header = layout.header
    if trailer and header and header[-1] == trailer and layout.passthrough[-1:] == [layout.n_fields - 1]:
        layout.trailer = True
    first_rotation = 1 if layout.has_time else 0
    layout.rotation_width = len(layout.value_columns) - first_rotation - len(layout.extras)
    if layout.kind == "pose":
        layout.translation_at = [first_rotation + i for i in (3, 7, 11)]
    elif wants_translation and header and layout.kind is not None:
        found = _names.find(header, ("tx", "ty", "tz"), "translation")
        if not found and wants_translation == "positions":
            # Axes change: a position x, y, z beside the rotation turns with them
            # too, under its own names (a camera path's x,y,z, position.x…).
            found = _names.find(header, _names.POINT_NAMES, "position")
            if found:
                layout.translation_names = [header[c] for c in found]
        if found and not set(found) & set(layout.value_columns):
            layout.translation_at = list(range(len(layout.value_columns), len(layout.value_columns) + 3))
            layout.value_columns = layout.value_columns + found
            layout.passthrough = [c for c in layout.passthrough if c not in found]
        else:
            layout.translation_names = None
    if header and layout.kind == "quat" and _names.quat_columns(header, with_spelling=True)[1] == "mavlink":
        if set(layout.value_columns) >= set(_names.quat_columns(header)):
            layout.warnings.append(
                "read the columns " + ", ".join(header[c] for c in _names.quat_columns(header)) +
                " as MAVLink's q1…q4 = w, x, y, z; for x, y, z, w data, name the columns by position "
                "(--columns) with --scalar-last")
    if extra is not None:
        _read_extra(layout, extra, kwargs.get("time_column"))
    return layout


def _read_extra(layout: Layout, extra: str, time_column: str | None) -> None:
    """One more value column after the rotation's (see :func:`make_layout`)."""
    if extra == "time":
        column = find_time_column(layout.header, layout.n_fields, layout.value_columns, time_column)
    else:
        column = resolve_columns(extra, layout.header, layout.n_fields, "--weights")[0]
    if column in layout.value_columns:
        raise StreamError(f"column {column + 1} is the rotation's, not a time or a weight", usage=True)
    layout.written = list(layout.value_columns)
    layout.value_columns = layout.value_columns + [column]
    if extra != "time":  # a time still passes through in its place; a weight is consumed
        layout.passthrough = [c for c in layout.passthrough if c != column]


VECTOR_NAMES = ("ux", "uy", "uz", "vx", "vy", "vz")


def _vectors(first, header, delimiter, n, columns) -> Layout:
    """Rows of two vectors u, v (``ux…vz``, or six numbers) and an optional
    ``weight``: the value columns are u, v, then the weight if any."""
    if columns:
        picked = resolve_columns(columns, header, n)
        if len(picked) not in (6, 7):
            raise StreamError(f"--columns: align needs 6 columns ux,uy,uz,vx,vy,vz (and a weight), "
                              f"given {len(picked)}", usage=True)
    else:
        found = _names.find(header, VECTOR_NAMES, "vector pair") if header else None
        weight = _names.find(header, ("weight",), "weight") if header else None
        if found:
            picked = found + (weight or [])
        elif n in (6, 7):
            picked = list(range(n))
        else:
            raise StreamError(f"cannot tell the vectors in rows of {n} fields: expected ux,uy,uz,vx,vy,vz columns "
                              "(and an optional weight), or rows of 6 numbers (7 with a weight)")
    passthrough = [i for i in range(n) if i not in picked]
    return Layout(delimiter, n, header, None, None, picked, passthrough=passthrough, rotation_width=6)


def _posed_points(first, header, delimiter, **kwargs) -> Layout:
    kwargs["role"] = "rotation"
    rotation = make_layout(first, header, delimiter, **kwargs)
    found = _names.groups(header, _names.POINT_NAMES) if header else {}
    rotation_columns = set(rotation.value_columns)
    points = [cols for cols in found.values() if not rotation_columns & set(cols)]
    if len(points) != 1:
        raise StreamError("rows for rotate without a rotation argument need a header naming the rotation and "
                          "one point x, y, z beside it" + (f" (found {len(points)} x,y,z groups)" if points else ""))
    point = points[0]
    n = len(header)
    return Layout(delimiter, n, header, rotation.kind, rotation.seq, point + rotation.value_columns,
                  passthrough=[i for i in range(n) if i not in point], degrees=rotation.degrees,
                  warnings=rotation.warnings, rotation_width=len(rotation.value_columns), written=point,
                  in_sequence_order=rotation.in_sequence_order)


def _make_layout(
    first: list[str],
    header: list[str] | None,
    delimiter: str | None,
    *,
    role: str,
    conv: Conventions,
    source_kind: str | None,
    columns: str | None,
    time_column: str | None = None,
) -> Layout:
    """Decide the columns from the header (or the first data row) and the
    flags. ``role`` is ``"rotation"``, ``"keyframes"`` (a time, then a
    rotation) or ``"points"`` (x, y, z)."""
    n = len(header) if header else len(first)
    time_col: list[int] = []
    degrees = None
    by_names = False
    if role == "vectors":
        return _vectors(first, header, delimiter, n, columns)
    if columns:
        picked = resolve_columns(columns, header, n)
        if role == "points":
            if len(picked) != 3:
                raise StreamError(f"--columns: points need 3 columns x,y,z, given {len(picked)}", usage=True)
            kind, seq = None, None
        else:
            named = named_columns(columns, picked, header, source_kind, conv)
            by_names = bool(named)
            if named:
                kind, picked, seq = as_named(named, conv)
            else:
                kind = kind_by_count(len(picked), source_kind)
                seq = conv.input_seq if kind == "euler" else None
            if len(picked) not in count(kind):
                raise StreamError(f"--columns: {kind} needs {' or '.join(map(str, count(kind)))} columns, "
                                  f"given {len(picked)}", usage=True)
    elif role == "points":
        found = _names.find(header, _names.POINT_NAMES) if header else None
        if found is None and n != 3:
            raise StreamError(f"cannot tell the point in rows of {n} fields: expected x,y,z columns "
                              "(a header naming x, y, z, or --columns)")
        picked, kind, seq = found or [0, 1, 2], None, None
    else:
        named = rotation_from_header(header, source_kind, conv) if header else None
        by_names = bool(named)
        if named:
            kind, picked, seq = as_named(named, conv)
        else:
            if header and _names.groups(header, _names.POINT_NAMES):
                raise StreamError(f"no rotation columns in the header ({', '.join(header)}): x,y,z are a "
                                  "point's (to turn points, use quatcli rotate ROT), or name the rotation's "
                                  "columns with --columns")
            # Without a header, text in the first row (a label, an ISO time)
            # is passed through and the rotation read from the numbers.
            candidates = list(range(n)) if header else [i for i, f in enumerate(first) if is_number(f)]
            if role == "keyframes":
                time_col = [find_time_column(header, n, [], time_column, candidates)]
            rest = [i for i in candidates if i not in time_col]
            if not rest:
                raise StreamError(f"the first row holds no numbers ({', '.join(first)}): expected a rotation "
                                  "(a header line with known names is read as one; --no-header says there is none)")
            kind = kind_by_count(len(rest), source_kind)
            if len(rest) not in count(kind):
                raise StreamError(f"{kind} needs {' or '.join(map(str, count(kind)))} numbers a row, "
                                  f"the rows have {len(rest)} (name the columns with --columns)")
            picked, seq = rest, (conv.input_seq if kind == "euler" else None)
    if role == "keyframes" and not time_col:
        time_col = [find_time_column(header, n, picked, time_column)]
        if time_col[0] in picked:
            raise StreamError(f"--time-column: column {time_col[0] + 1} is one of the rotation's", usage=True)
    if role != "points":
        degrees = header_unit(header, kind, picked, conv)
    value_columns = time_col + picked
    # Other representations of the same rotation (quatcli's own --to all
    # output read back) would repeat stale column names: they are dropped.
    dropped = set(all_rotation_columns(header, conv)) if header and role == "rotation" else set()
    passthrough = [i for i in range(n) if i not in value_columns and i not in dropped]
    extras: list[int] = []
    if role == "keyframes":
        # SPEC §8: every other column of a keyframe comes out at each sample;
        # one whose first value is a number is interpolated, the others held.
        extras = [i for i in passthrough if i < len(first) and is_number(first[i])]
        passthrough = [i for i in passthrough if i not in extras]
    layout = Layout(delimiter, n, header, kind, seq, value_columns + extras, bool(time_col), passthrough, degrees)
    layout.extras = extras
    layout.in_sequence_order = kind == "euler" and by_names
    return layout
