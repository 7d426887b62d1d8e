"""Rows from a stream (stdin): delimiter and header detection, the mapping of
header names to columns, and chunked parsing that keeps every row's line
number, so that nothing is lost without a message naming its line.

Line numbers are the file's own, 1-based, counting the header, comments
(``#``) and blank lines.
"""

from __future__ import annotations

import re
import warnings
from collections.abc import Iterator
from dataclasses import dataclass, field

import numpy as np

from ..core import names as _names
from ..core.euler import SEQUENCES
from .kinds import Conventions, count, kind_for_count
from .literal import to_number
from numpy.typing import NDArray

from ..core.quaternion import FloatArray

#: A row that starts with this is no row: the rest is the reason, found by
#: the reader strategy that made it (JSON input that is no object).
ROW_ERROR = "\x00"

#: The most rows of a block handed on at once (blocks are about 1 MB, so
#: only very short lines reach it): memory stays flat whatever the input.
CHUNK_ROWS = 65536

_NAMES = {
    "matrix": _names.MATRIX_NAMES,
    "axis-angle": _names.AXIS_ANGLE_NAMES,
    "rotvec": _names.ROTVEC_NAMES,
}
_EULER_NAME = re.compile(r"^([XYZxyz])([123])$")
#: Which columns of each kind hold angles, whose unit a header may name.
_ANGLE_COLUMNS = {"euler": (0, 1, 2), "axis-angle": (3,), "rotvec": (0, 1, 2)}


class StreamError(ValueError):
    """A problem with the stream as a whole (no row to blame): bad usage of
    --columns, a header that names no rotation, and so on. ``usage`` marks
    the ones that are the command line's fault (exit 2)."""

    def __init__(self, message: str, *, usage: bool = False):
        super().__init__(message)
        self.usage = usage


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


def is_data_line(line: str) -> bool:
    """A line that holds a row: neither blank nor a ``#`` comment (SPEC §4)."""
    stripped = line.lstrip()
    return bool(stripped) and not stripped.startswith("#")


def detect_delimiter(line: str) -> str | None:
    if '"' in line:
        line = re.sub(r'"[^"]*"', "", line)  # a comma inside quotes delimits nothing
    if "," in line:
        return ","
    if "\t" in line:
        return "\t"
    return None


def split(line: str, delimiter: str | None) -> list[str]:
    """The fields of a line. Fields in double quotes (RFC 4180, as
    spreadsheets export) may hold the delimiter, and "" is a quote."""
    if '"' in line:
        import csv  # only quoted lines need it

        try:
            row = next(csv.reader([line], delimiter=delimiter or " ", skipinitialspace=True), [])
            return [f.strip() for f in row if delimiter is not None or f != ""]
        except csv.Error:  # a stray CR or the like: split plainly; the row checks then name it
            pass
    if delimiter is None:
        return line.split()
    return [f.strip() for f in line.split(delimiter)]


def split_rows(rows: list[str], delimiter: str | None) -> list[list[str]]:
    """The fields of many lines: one csv reader for a block with quotes in
    it (a reader per line costs five times as much), else plain splits. An
    unclosed quote would let the reader run on into the next line: then
    every line of the block is split on its own, so a row never takes
    another's fields."""
    if delimiter is not None and any('"' in row for row in rows):
        import csv

        reader = csv.reader(rows, delimiter=delimiter, skipinitialspace=True)
        out = []
        try:
            for fields in reader:
                if reader.line_num != len(out) + 1:
                    break
                out.append([f.strip() for f in fields])
            else:
                if len(out) == len(rows):
                    return out
        except csv.Error:
            pass
    return [split(row, delimiter) for row in rows]


def delimiter_option(text: str | None) -> str | None | bool:
    """--delimiter's value: one character, ``tab``/``\\t``, or ``space``
    (runs of white space); False when it is not given."""
    if text is None:
        return False
    named = {"tab": "\t", "\\t": "\t", "space": None, " ": None, "whitespace": None}
    if text.lower() in named:
        return named[text.lower()]
    if len(text) != 1 or text in '"\n\r' or text.isalnum() or text in ".-+":
        raise StreamError(f"--delimiter takes one character (or tab, space), not a quote, digit, letter, "
                          f"point or sign; given {text!r}", usage=True)
    return text


def _is_number(text: str) -> bool:
    try:
        to_number(text)
    except ValueError:
        return False
    return True


def is_header(fields: list[str], following: list[str] | None) -> bool:
    """SPEC §4: the first line is a header when it holds a known column
    name, or when a field that is a number in the next data line is not a
    number in it; so a data row is never taken for a header. A line with
    numbers in it is data even when a label in it is a known name (a row
    labelled ``t``); a first line with nothing after it is a header only if
    it holds no number at all."""
    has_number = any(_is_number(f) for f in fields)
    if not has_number and any(_names.is_known(f) for f in fields):
        return True
    if following is None:
        return not has_number
    return len(following) == len(fields) and any(
        _is_number(b) and not _is_number(a) for a, b in zip(fields, following))


def comment_header(comment: str | None, delimiter: str | None, n_fields: int) -> list[str] | None:
    """The names in the last comment line before the data (TUM's ``#
    timestamp tx ty tz qx qy qz qw``, EuRoC's ``#timestamp, p_RS_R_x [m],
    …``), when it names as many columns as the rows have and one is known."""
    if comment is None:
        return None
    names = split(comment.lstrip()[1:], delimiter)
    if len(names) == n_fields and any(_names.is_known(n) for n in names):
        return names
    return None


def _find_euler(names: list[str]) -> tuple[list[int], str] | None:
    by_position: dict[int, tuple[int, str]] = {}
    for i, name in enumerate(names):
        m = _EULER_NAME.match(_names.split_unit(name)[0])
        if m:
            by_position.setdefault(int(m.group(2)), (i, m.group(1)))
    if len(by_position) == 3:
        cols, letters = zip(*(by_position[p] for p in (1, 2, 3)))
        seq = "".join(letters)
        if seq in SEQUENCES:
            return list(cols), seq
    found = _names.find(names, ("yaw", "pitch", "roll"))
    if found:
        return found, "ZYX"
    return None


def _as_named(named: tuple[str, list[int], str | None], conv: Conventions) -> tuple[str, list[int], str | None]:
    """Columns a header names: their kind, indices and Euler sequence, which
    --in-seq overrides."""
    kind, picked, seq = named
    return kind, picked, (conv.in_seq if kind == "euler" and conv.in_seq else seq)


def _rotation_from_header(names: list[str], kind: str | None, conv: Conventions) -> tuple[str, list[int], str | None] | None:
    """The first rotation the header names (quat, matrix, axis-angle,
    rotvec, Euler), or the one of ``kind`` when --from says which."""
    for candidate in ("quat", "matrix", "axis-angle", "rotvec", "euler"):
        if kind not in (None, candidate):
            continue
        if candidate == "quat":
            cols = _names.quat_columns(names)
            if cols:
                # Reading follows the output's order switch, so hand the
                # columns over in the order --scalar-last expects.
                return "quat", cols[1:] + cols[:1] if conv.inp.scalar_last else cols, None
        elif candidate == "euler":
            found = _find_euler(names)
            if found:
                return "euler", found[0], found[1]
        else:
            cols = _names.find(names, _NAMES[candidate])
            if cols:
                return candidate, cols, None
    return None


def _all_rotation_columns(names: list[str], conv: Conventions) -> list[int]:
    found = []
    for kind in ("quat", "matrix", "axis-angle", "rotvec", "euler"):
        named = _rotation_from_header(names, kind, conv)
        if named:
            found += named[1]
    return found


def _kind_by_count(n: int, source_kind: str | None) -> str:
    kind = source_kind or kind_for_count(n, rows=True)
    if kind:
        return kind
    if n == 3:
        raise StreamError("rows of 3 numbers could be Euler angles or rotation vectors: "
                          "say which with --from euler or --from rotvec", usage=True)
    raise StreamError(f"cannot tell the rotation in rows of {n} fields: expected 4 (quat), 9 (matrix) or 12 "
                      "or 16 (a pose), or name its columns with --columns and its kind with --from")


def _resolve_columns(spec: str, header: list[str] | None, n_fields: int, option: str = "--columns") -> list[int]:
    cols = []
    keys = [_names.key(h) for h in header] if header else []
    for item in (s.strip() for s in spec.split(",") if s.strip()):
        if item.isdigit():
            i = int(item) - 1
            if not 0 <= i < n_fields:
                raise StreamError(f"{option}: column {item} does not exist, the rows have {n_fields}", usage=True)
        elif header and item in header:
            i = header.index(item)
        elif header and _names.key(item) in keys:
            i = keys.index(_names.key(item))
        else:
            raise StreamError(f"{option}: no column named {item!r}" +
                              (f" (the header has {', '.join(header)})" if header else " (the input has no header)"),
                              usage=True)
        cols.append(i)
    return cols


def _named_columns(spec: str, picked: list[int], header: list[str] | None, source_kind: str | None,
                   conv: Conventions) -> tuple[str, list[int], str | None] | None:
    """--columns given by names that name a rotation keep their meaning:
    ``--columns qx,qy,qz,qw`` is x, y, z, w whatever the flags' order."""
    items = [s.strip() for s in spec.split(",") if s.strip()]
    if not header or any(i.isdigit() for i in items):
        return None
    named = _rotation_from_header([header[c] for c in picked], source_kind, conv)
    if named is None or len(named[1]) != len(picked):
        return None
    kind, local, seq = named
    return kind, [picked[i] for i in local], seq


def _header_unit(header: list[str] | None, kind: str | None, columns: list[int], conv: Conventions) -> bool | None:
    """The angle unit the header's suffixes name (``Z1[rad]``), True for
    degrees, or None when they name none; a unit that contradicts
    --radians, or two units in one rotation, is bad usage."""
    if not header or kind not in _ANGLE_COLUMNS:
        return None
    units = {_names.split_unit(header[columns[i]])[1] for i in _ANGLE_COLUMNS[kind]} - {None}
    units = {"deg" if u in ("deg", "degree", "degrees", "°") else "rad" if u in ("rad", "radian", "radians") else u
             for u in units}
    units &= {"deg", "rad"}
    if not units:
        return None
    if len(units) > 1:
        raise StreamError("the header names both degrees and radians for one rotation's angles", usage=True)
    degrees = units == {"deg"}
    if not conv.inp.degrees and degrees:
        raise StreamError("the header says the angles are in degrees ([deg]) but --radians says radians: "
                          "drop --radians, or fix the header", usage=True)
    return degrees


def _time_column(header: list[str] | None, n: int, rotation: list[int], time_column: str | None,
                 candidates: list[int] | None = None) -> int:
    """The keyframes' time: --time-column, else a column named as a time,
    else the first (numeric) column not used by the rotation."""
    if time_column is not None:
        picked = _resolve_columns(time_column, header, n, "--time-column")
        if len(picked) != 1:
            raise StreamError(f"--time-column takes one column, given {time_column!r}", usage=True)
        return picked[0]
    if header:
        for name in _names.TIME_NAMES:
            found = _names.find(header, (name,)) or _names.find(header, (f"field.header.{name}",))
            if found:
                return found[0]
    rest = [i for i in (range(n) if candidates is None else candidates) if i not in rotation]
    if not rest:
        raise StreamError("keyframes need a time column besides the rotation: none is left "
                          "(name it with --time-column)", usage=True)
    return rest[0]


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
        column = _time_column(layout.header, layout.n_fields, layout.value_columns, time_column)
    else:
        column = _resolve_columns(extra, layout.header, layout.n_fields, "--weights")[0]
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
        picked = _resolve_columns(columns, header, n)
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
        picked = _resolve_columns(columns, header, n)
        if role == "points":
            if len(picked) != 3:
                raise StreamError(f"--columns: points need 3 columns x,y,z, given {len(picked)}", usage=True)
            kind, seq = None, None
        else:
            named = _named_columns(columns, picked, header, source_kind, conv)
            by_names = bool(named)
            if named:
                kind, picked, seq = _as_named(named, conv)
            else:
                kind = _kind_by_count(len(picked), source_kind)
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
        named = _rotation_from_header(header, source_kind, conv) if header else None
        by_names = bool(named)
        if named:
            kind, picked, seq = _as_named(named, conv)
        else:
            if header and _names.groups(header, _names.POINT_NAMES):
                raise StreamError(f"no rotation columns in the header ({', '.join(header)}): x,y,z are a "
                                  "point's (to turn points, use quatcli rotate ROT), or name the rotation's "
                                  "columns with --columns")
            # Without a header, text in the first row (a label, an ISO time)
            # is passed through and the rotation read from the numbers.
            candidates = list(range(n)) if header else [i for i, f in enumerate(first) if _is_number(f)]
            if role == "keyframes":
                time_col = [_time_column(header, n, [], time_column, candidates)]
            rest = [i for i in candidates if i not in time_col]
            if not rest:
                raise StreamError(f"the first row holds no numbers ({', '.join(first)}): expected a rotation "
                                  "(a header line with known names is read as one; --no-header says there is none)")
            kind = _kind_by_count(len(rest), source_kind)
            if len(rest) not in count(kind):
                raise StreamError(f"{kind} needs {' or '.join(map(str, count(kind)))} numbers a row, "
                                  f"the rows have {len(rest)} (name the columns with --columns)")
            picked, seq = rest, (conv.input_seq if kind == "euler" else None)
    if role == "keyframes" and not time_col:
        time_col = [_time_column(header, n, picked, time_column)]
        if time_col[0] in picked:
            raise StreamError(f"--time-column: column {time_col[0] + 1} is one of the rotation's", usage=True)
    if role != "points":
        degrees = _header_unit(header, kind, picked, conv)
    value_columns = time_col + picked
    # Other representations of the same rotation (quatcli's own --to all
    # output read back) would repeat stale column names: they are dropped.
    dropped = set(_all_rotation_columns(header, conv)) if header and role == "rotation" else set()
    passthrough = [i for i in range(n) if i not in value_columns and i not in dropped]
    extras: list[int] = []
    if role == "keyframes":
        # SPEC §8: every other column of a keyframe comes out at each sample;
        # one whose first value is a number is interpolated, the others held.
        extras = [i for i in passthrough if i < len(first) and _is_number(first[i])]
        passthrough = [i for i in passthrough if i not in extras]
    layout = Layout(delimiter, n, header, kind, seq, value_columns + extras, bool(time_col), passthrough, degrees)
    layout.extras = extras
    layout.in_sequence_order = kind == "euler" and by_names
    return layout


@dataclass
class Chunk:
    """Parsed data rows: ``lines`` their 1-based line numbers; ``values``
    (n, len(value_columns)) floats (NaN where ``errors`` has the row);
    ``text`` the passthrough fields per row, when there are any."""

    lines: np.ndarray
    values: FloatArray
    errors: dict[int, str]
    text: list[list[str]] | None


@dataclass
class RawRows:
    """A block of input lines as the reader found them: ``blob`` (complete
    lines, the first numbered ``start``), split into data ``rows`` and their
    line numbers only when the fast path cannot take the block whole."""

    start: int
    blob: bytes | None = None
    rows: list[str] | None = None
    lines: np.ndarray | None = None
    count: int = 0  # lines in the blob

    def split(self) -> RawRows:
        """Decode and split the blob, dropping comments and blank lines."""
        if self.rows is None:
            text = self.blob.decode("utf-8", errors="replace").split("\n")[:-1]
            kept = [(self.start + i, line.rstrip("\r")) for i, line in enumerate(text)
                    if is_data_line(line)]
            self.lines = np.array([n for n, _ in kept], dtype=np.int64)
            self.rows = [line for _, line in kept]
        return self


def parse(raw: RawRows, layout: Layout) -> Chunk:
    """Parse a block of rows: at C speed when every line is a row of numbers
    in place, row by row (skipping comments, naming each bad row) otherwise."""
    if raw.rows is None and _fast_layout(layout):
        n = raw.count
        parsed = _parse_blob(raw.blob, layout, n)
        if parsed is not None:
            return Chunk(np.arange(raw.start, raw.start + n), parsed[0], {}, parsed[1])
    raw.split()
    return parse_rows(raw.rows, raw.lines, layout)


def _fast_layout(layout: Layout) -> bool:
    return layout.delimiter != " " and not layout.trailer


class TextSlots:
    """Passed-through columns of a block read on the fast path, as bytes:
    one (n, W) uint8 array a column, each cell's bytes left-aligned and
    padded with 0 (a byte no text line holds), never split into Python
    strings unless asked: ``rows[i]`` gives row i's fields as text."""

    def __init__(self, columns: list[NDArray[np.uint8]]):
        self.columns = columns

    def __len__(self) -> int:
        return len(self.columns[0]) if self.columns else 0

    def __getitem__(self, i: int) -> list[str]:
        return [bytes(col[i][col[i] != 0]).decode("utf-8", errors="replace") for col in self.columns]

    def __iter__(self):
        return (self[i] for i in range(len(self)))

    def take(self, rows) -> TextSlots:
        return TextSlots([col[rows] for col in self.columns])

    def select(self, start: int, stop: int) -> TextSlots:
        return TextSlots(self.columns[start:stop])


def _trim(codes: NDArray[np.uint8], starts: np.ndarray, ends: np.ndarray) -> None:
    """Move field bounds past spaces and CRs at their edges, in place."""
    while True:
        inside = starts < ends
        front = inside & np.isin(codes[np.minimum(starts, len(codes) - 1)], (32, 9, 13))
        if not front.any():
            break
        starts[front] += 1
    while True:
        inside = starts < ends
        back = inside & np.isin(codes[np.maximum(ends - 1, 0)], (32, 9, 13))
        if not back.any():
            break
        ends[back] -= 1


def _field_bounds(codes: NDArray[np.uint8], delimiter: str | None, n: int, k: int, *, bounds: bool = True):
    """(starts, ends) of every field of a blob of n lines, n·k each, or None
    unless every line holds exactly k fields. ``bounds=False`` only checks
    (True when every line is right): the common case, with no passthrough."""
    newline = codes == 10
    if delimiter is None:
        space = newline | (codes == 32) | (codes == 9) | (codes == 13)
        starts = np.flatnonzero(~space & np.concatenate(([True], space[:-1])))
        ends = np.flatnonzero(~space & np.concatenate((space[1:], [True]))) + 1
        if len(starts) != n * k:
            return None
        row = np.searchsorted(np.flatnonzero(newline), starts)
        if not np.array_equal(row, np.repeat(np.arange(n), k)):
            return None
        return starts, ends
    separators = np.flatnonzero((codes == ord(delimiter)) | newline)
    # Well-formed rows put a newline at every k-th separator, and only there.
    if len(separators) != n * k or not np.all(codes[separators[k - 1::k]] == 10):
        return None
    if not bounds:
        return True
    starts = np.concatenate(([0], separators[:-1] + 1))
    ends = separators.copy()
    _trim(codes, starts, ends)
    return starts, ends


def _slots(codes: NDArray[np.uint8], starts: np.ndarray, ends: np.ndarray) -> NDArray[np.uint8]:
    width = int(np.max(ends - starts, initial=0))
    index = starts[:, None] + np.arange(width)
    cells = codes[np.minimum(index, len(codes) - 1)]
    return np.where(index < ends[:, None], cells, 0).astype(np.uint8)


def _parse_blob(blob: bytes, layout: Layout, n: int) -> tuple[FloatArray, TextSlots | None] | None:
    """All rows of a blob at once: the value columns as floats, and the
    passthrough columns as :class:`TextSlots` (when every field is a
    number); None when any line is not exactly n_fields numbers - a
    comment, a blank line, a bad row, a quote or a text field - and the
    row-by-row path then reads, skips or names it. A CR before the newline
    is whitespace to the parser, so CRLF files stay on this path."""
    k = layout.n_fields
    if b'"' in blob:
        return None
    codes = np.frombuffer(blob, dtype=np.uint8)
    bounds = _field_bounds(codes, layout.delimiter, n, k, bounds=bool(layout.passthrough))
    if bounds is None:
        return None
    if layout.delimiter is None or layout.delimiter == "\t":
        text, sep = blob, " "
    else:
        text = blob.replace(layout.delimiter.encode(), b",") if layout.delimiter != "," else blob
        text, sep = text.replace(b"\n", b","), ","
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            flat = np.fromstring(text, sep=sep)
        except ValueError:  # numpy ≥ 2.x raises where it used to warn
            return None
    if flat.size != n * k:
        return None
    table = flat.reshape(n, k)
    values = table if layout.value_columns == list(range(k)) else table[:, layout.value_columns]
    if not layout.passthrough:
        return values, None
    starts, ends = (b.reshape(n, k) for b in bounds)
    return values, TextSlots([_slots(codes, starts[:, c], ends[:, c]) for c in layout.passthrough])


def parse_rows(rows: list[str], lines: list[int], layout: Layout) -> Chunk:
    """Split and parse data lines. A row with the wrong number of fields or
    a non-number where a number belongs gets an error naming what was
    expected and what was found; the others are parsed exactly (float)."""
    n = len(rows)
    k = len(layout.value_columns)
    values = np.full((n, k), np.nan)
    errors: dict[int, str] = {}
    text: list[list[str]] | None = [] if layout.passthrough else None
    for r, (row, fields) in enumerate(zip(rows, split_rows(rows, layout.delimiter))):
        if row.startswith(ROW_ERROR):  # a reader strategy's own finding (JSON that is no object)
            errors[r] = row[1:]
            if text is not None:
                text.append([""] * len(layout.passthrough))
            continue
        if len(fields) != layout.n_fields:
            errors[r] = f"expected {layout.n_fields} fields, found {len(fields)} ({_excerpt(row)!r})"
            if text is not None:
                text.append([""] * len(layout.passthrough))
            continue
        try:
            values[r] = [to_number(fields[c]) for c in layout.value_columns]
        except ValueError:
            bad = next(fields[c] for c in layout.value_columns if not _is_number(fields[c]))
            errors[r] = f"expected a number, found {_excerpt(bad)!r} ({_excerpt(row)!r})"
        if text is not None:
            text.append([fields[c] for c in layout.passthrough])
    return Chunk(np.array(lines), values, errors, text)


def _excerpt(text: str, limit: int = 60) -> str:
    return text if len(text) <= limit else text[:limit] + "…"


def _first_row(raw: RawRows) -> tuple[int, str] | None:
    """The line number and text of a block's first data row, if any,
    without splitting a blob into strings."""
    if raw.rows is not None:
        return (int(raw.lines[0]), raw.rows[0]) if raw.rows else None
    pos = 0
    for offset in range(raw.count):
        end = raw.blob.find(b"\n", pos)
        line = raw.blob[pos:end].decode("utf-8", errors="replace").rstrip("\r")
        pos = end + 1
        if is_data_line(line):
            return raw.start + offset, line
    return None


def row_blocks(pending: list[tuple[int, str]], rows: Iterator[tuple[int, str]], size: int) -> Iterator[RawRows]:
    """(line number, text) rows, the ``pending`` ones first, in blocks of
    ``size``: how reader strategies (JSON, COLMAP) hand rows on."""
    block = list(pending)
    for row in rows:
        block.append(row)
        if len(block) >= size:
            yield _raw_rows(block)
            block = []
    if block:
        yield _raw_rows(block)


def _raw_rows(block: list[tuple[int, str]]) -> RawRows:
    lines = np.array([n for n, _ in block], dtype=np.int64)
    return RawRows(int(lines[0]), rows=[r for _, r in block], lines=lines)


class Peeked:
    """A binary stream whose first bytes were read to choose a reader:
    they are handed out again first."""

    def __init__(self, stream, head: bytes):
        self.stream, self.head = stream, head

    def read(self, n: int = -1) -> bytes:
        if self.head:
            if n is None or n < 0:
                data, self.head = self.head + self.stream.read(), b""
                return data
            data, self.head = self.head[:n], self.head[n:]
            return data
        return self.stream.read(n)

    def readline(self) -> bytes:
        if self.head:
            cut = self.head.find(b"\n") + 1
            if cut:
                data, self.head = self.head[:cut], self.head[cut:]
                return data
            data, self.head = self.head + self.stream.readline(), b""
            return data
        return self.stream.readline()


def open_reader(stream, *, line_buffered: bool = False, no_header: bool = False,
                delimiter: str | None | bool = False, scalar_last: bool = False):
    """The reader strategy for a binary stream: COLMAP images.txt (by its
    comment header), JSON (first non-blank character ``[`` or ``{``) or
    delimited rows."""
    head = stream.readline() if line_buffered else stream.read(4096)
    while head.strip() == b"" and head:
        more = stream.readline() if line_buffered else stream.read(4096)
        if not more:
            break
        head += more
    peeked = Peeked(stream, head)
    from .formats.colmap import looks_like_colmap
    from .formats.jsonrows import starts_like_json

    if looks_like_colmap(head):
        from .formats.colmap import ColmapRowReader

        return ColmapRowReader(peeked, line_buffered=line_buffered)
    if starts_like_json(head):
        from .formats.jsonrows import JsonRowReader

        return JsonRowReader(peeked, scalar_last=scalar_last, line_buffered=line_buffered)
    return RowReader(peeked, line_buffered=line_buffered, no_header=no_header, delimiter=delimiter)


class RowReader:
    """Reads a binary stream: skips comments and blank lines, finds the
    header, and yields the data rows in blocks with their line numbers.

    CRLF endings and a UTF-8 byte-order mark are accepted; bytes that are not
    UTF-8 are replaced, so they reach the row checks (and their errors)
    instead of stopping the stream. ``line_buffered`` reads and yields one
    line at a time, for live pipes. Otherwise the stream is read in blocks of
    about 1 MB, and a block of only data lines is passed on as bytes, never
    split into Python strings. ``no_header`` says the first line is data.
    """

    BLOCK_BYTES = 1 << 20

    def __init__(self, stream, *, chunk_rows: int = CHUNK_ROWS, line_buffered: bool = False,
                 no_header: bool = False, delimiter: str | None | bool = False):
        self.stream = stream
        self.chunk_rows = 1 if line_buffered else chunk_rows
        self.line_buffered = line_buffered
        self.no_header = no_header
        #: --delimiter (None: white space); False: detect it from the first data line.
        self.given_delimiter = delimiter
        self.header: list[str] | None = None
        #: "# " when the header was the last comment line (TUM, EuRoC): the
        #: output header is then written as a comment too.
        self.header_prefix = ""
        self.delimiter: str | None = None
        self.first_line = 0  # the line number of the first data row
        self._next_line = 1  # the number of the next line to be read
        self._blocks = self._byte_blocks()
        self._carry: list[RawRows] = []

    def _byte_blocks(self) -> Iterator[bytes]:
        """Blocks of complete lines, each ending in a newline."""
        if self.line_buffered:
            while True:
                line = self.stream.readline()
                if not line:
                    return
                yield line if line.endswith(b"\n") else line + b"\n"
        tail = b""
        while True:
            block = self.stream.read(self.BLOCK_BYTES)
            if not block:
                break
            block = tail + block
            cut = block.rfind(b"\n") + 1
            block, tail = block[:cut], block[cut:]
            if block:
                yield block
        if tail:
            yield tail + b"\n"

    def _raw(self, block: bytes) -> RawRows:
        start = self._next_line
        count = block.count(b"\n")
        self._next_line += count
        return RawRows(start, blob=block, count=count)

    def _prelude(self) -> tuple[str | None, list[tuple[int, str]], bytes]:
        """Lines up to the point where the header is decided: the last
        comment before the data, the first data lines (one, or two when the
        header rule must compare them), and the unread rest of the block."""
        comment: str | None = None
        data: list[tuple[int, str]] = []
        buf, pos, first = b"", 0, True
        for block in self._blocks:
            if first and block.startswith(b"\xef\xbb\xbf"):
                block = block[3:]
            first = False
            buf, pos = buf[pos:] + block, 0
            while True:
                end = buf.find(b"\n", pos)
                if end < 0:
                    break
                line = buf[pos:end].decode("utf-8", errors="replace").rstrip("\r")
                pos = end + 1
                number = self._next_line
                self._next_line += 1
                if not line.strip():
                    continue
                if line.lstrip().startswith("#"):
                    if not data:
                        comment = line
                    continue
                data.append((number, line))
                if self._decided(data):
                    return comment, data, buf[pos:]
        return comment, data, b""

    def _delimiter_of(self, line: str) -> str | None:
        return detect_delimiter(line) if self.given_delimiter is False else self.given_delimiter

    def _decided(self, data: list[tuple[int, str]]) -> bool:
        if self.no_header or len(data) >= 2:
            return True
        fields = split(data[0][1], self._delimiter_of(data[0][1]))
        # A line of numbers is data, and one of text with a known name a
        # header; any other needs the next data line to compare with.
        numbers = [_is_number(f) for f in fields]
        return all(numbers) or (not any(numbers) and any(_names.is_known(f) for f in fields))

    def start(self) -> list[str] | None:
        """Read up to the first data row and return its fields (None if
        there is none); a header before it is kept in ``header``."""
        comment, data, rest = self._prelude()
        if not data:
            return None
        self.delimiter = self._delimiter_of(data[0][1])
        fields = split(data[0][1], self.delimiter)
        following = split(data[1][1], self.delimiter) if len(data) > 1 else None
        if not self.no_header and is_header(fields, following):
            self.header = fields
            data = data[1:]
        elif not self.no_header:
            self.header = comment_header(comment, self.delimiter, len(fields))
            if self.header is not None:
                self.header_prefix = "# " if comment.lstrip()[1:2].isspace() else "#"
        start_rest = self._next_line
        self._next_line += rest.count(b"\n")  # the lines of the rest, read later
        if data:
            lines = np.array([n for n, _ in data], dtype=np.int64)
            self._carry.append(RawRows(int(lines[0]), rows=[line for _, line in data], lines=lines))
        if rest:
            self._carry.append(RawRows(start_rest, blob=rest, count=rest.count(b"\n")))
        # The first row: in the lines read, or (after a header) in the rest,
        # which stays bytes for the fast path.
        for raw in self._carry_then_stream():
            found = _first_row(raw)
            if found is not None:
                self._carry.insert(0, raw)
                self.first_line = found[0]
                return split(found[1], self.delimiter)
        return None

    def _carry_then_stream(self) -> Iterator[RawRows]:
        while self._carry:
            yield self._carry.pop(0)
        for block in self._blocks:
            yield self._raw(block)

    def chunks(self) -> Iterator[RawRows]:
        """Blocks of rows; split ones hold at most ``chunk_rows`` rows."""
        for raw in self._carry:
            yield from self._limit(raw)
        self._carry = []
        for block in self._blocks:
            yield from self._limit(self._raw(block))

    def _limit(self, raw: RawRows) -> Iterator[RawRows]:
        if raw.rows is None and raw.count <= self.chunk_rows:
            yield raw
            return
        raw.split()
        for i in range(0, len(raw.rows), self.chunk_rows):
            lines = raw.lines[i:i + self.chunk_rows]
            yield RawRows(int(lines[0]), rows=raw.rows[i:i + self.chunk_rows], lines=lines)
