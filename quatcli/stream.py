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

from .euler import SEQUENCES
from .kinds import Conventions, count
from .quaternion import FloatArray

#: Rows parsed and converted together: big enough that numpy's per-call cost
#: vanishes, small enough that memory stays flat (a few MB).
CHUNK_ROWS = 65536

_QUAT_NAMES = (("qw", "qx", "qy", "qz"), ("w", "x", "y", "z"), ("q_w", "q_x", "q_y", "q_z"))
_NAMES = {
    "matrix": tuple(f"r{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3)),
    "axis-angle": ("ax", "ay", "az", "angle"),
    "rotvec": ("rx", "ry", "rz"),
}
_EULER_NAME = re.compile(r"^([XYZxyz])([123])$")
_TIME_NAMES = ("time", "t")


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
    ``passthrough`` the others, written back unchanged in their places."""

    delimiter: str | None  # None: runs of whitespace
    n_fields: int
    header: list[str] | None
    kind: str | None  # the rotation's kind; None for points
    seq: str | None
    value_columns: list[int]
    has_time: bool = False
    passthrough: list[int] = field(default_factory=list)

    @property
    def insert_at(self) -> int:
        """Where the output's own columns go among the passthrough ones."""
        first = min(self.value_columns[1:] if self.has_time else self.value_columns, default=0)
        return sum(1 for c in self.passthrough if c < first)


def detect_delimiter(line: str) -> str | None:
    if "," in line:
        return ","
    if "\t" in line:
        return "\t"
    return None


def split(line: str, delimiter: str | None) -> list[str]:
    if delimiter is None:
        return line.split()
    return [f.strip() for f in line.split(delimiter)]


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def is_header(fields: list[str]) -> bool:
    """A first line with any non-numeric field is a header."""
    return any(not _is_number(f) for f in fields)


def _find(names: list[str], wanted: tuple[str, ...], *, case: bool = False) -> list[int] | None:
    index = {(n if case else n.lower()): i for i, n in enumerate(names)}
    if all(w in index for w in wanted):
        return [index[w] for w in wanted]
    return None


def _find_euler(names: list[str]) -> tuple[list[int], str] | None:
    by_position: dict[int, tuple[int, str]] = {}
    for i, name in enumerate(names):
        m = _EULER_NAME.match(name)
        if m:
            by_position.setdefault(int(m.group(2)), (i, m.group(1)))
    if len(by_position) == 3:
        cols, letters = zip(*(by_position[p] for p in (1, 2, 3)))
        seq = "".join(letters)
        if seq in SEQUENCES:
            return list(cols), seq
    lower = [n.lower() for n in names]
    if all(n in lower for n in ("yaw", "pitch", "roll")):
        return [lower.index("yaw"), lower.index("pitch"), lower.index("roll")], "ZYX"
    return None


def _rotation_from_header(names: list[str], kind: str | None, conv: Conventions) -> tuple[str, list[int], str | None] | None:
    """The first rotation the header names (quat, matrix, axis-angle,
    rotvec, Euler), or the one of ``kind`` when --from says which."""
    for candidate in ("quat", "matrix", "axis-angle", "rotvec", "euler"):
        if kind not in (None, candidate):
            continue
        if candidate == "quat":
            for names4 in _QUAT_NAMES:
                cols = _find(names, names4)
                if cols:
                    # Reading follows the output's order switch, so hand the
                    # columns over in the order --scalar-last expects.
                    return "quat", cols[1:] + cols[:1] if conv.scalar_last else cols, None
        elif candidate == "euler":
            found = _find_euler(names)
            if found:
                return "euler", found[0], found[1]
        else:
            cols = _find(names, _NAMES[candidate])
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
    if source_kind:
        return source_kind
    if n == 4:
        return "quat"
    if n in (9, 16):
        return "matrix"
    if n == 3:
        raise StreamError("rows of 3 numbers could be Euler angles or rotation vectors: "
                          "say which with --from euler or --from rotvec", usage=True)
    raise StreamError(f"cannot tell the rotation in rows of {n} fields: expected 4 (quat) or 9 (matrix), "
                      "or name its columns with --columns and its kind with --from")


def _resolve_columns(spec: str, header: list[str] | None, n_fields: int) -> list[int]:
    cols = []
    for item in (s.strip() for s in spec.split(",") if s.strip()):
        if item.isdigit():
            i = int(item) - 1
            if not 0 <= i < n_fields:
                raise StreamError(f"--columns: column {item} does not exist, the rows have {n_fields}", usage=True)
        elif header and item in header:
            i = header.index(item)
        else:
            raise StreamError(f"--columns: no column named {item!r}" +
                              (f" (the header has {', '.join(header)})" if header else " (the input has no header)"),
                              usage=True)
        cols.append(i)
    return cols


def make_layout(
    first: list[str],
    header: list[str] | None,
    delimiter: str | None,
    *,
    role: str,
    conv: Conventions,
    source_kind: str | None,
    columns: str | None,
) -> Layout:
    """Decide the columns from the header (or the first data row) and the
    flags. ``role`` is ``"rotation"``, ``"keyframes"`` (a time, then a
    rotation) or ``"points"`` (x, y, z)."""
    n = len(header) if header else len(first)
    time_col: list[int] = []
    if role == "keyframes":
        found = _find(header, ("time",)) or _find(header, ("t",)) if header else None
        time_col = found or [0]
    if columns:
        picked = _resolve_columns(columns, header, n)
        if role == "points":
            if len(picked) != 3:
                raise StreamError(f"--columns: points need 3 columns x,y,z, given {len(picked)}", usage=True)
            kind, seq = None, None
        else:
            kind = _kind_by_count(len(picked), source_kind)
            seq = conv.input_seq if kind == "euler" else None
            if len(picked) not in count(kind):
                raise StreamError(f"--columns: {kind} needs {' or '.join(map(str, count(kind)))} columns, "
                                  f"given {len(picked)}", usage=True)
    elif role == "points":
        found = _find(header, ("x", "y", "z")) if header else None
        if found is None and n != 3:
            raise StreamError(f"cannot tell the point in rows of {n} fields: expected x,y,z columns "
                              "(a header naming x, y, z, or --columns)")
        picked, kind, seq = found or [0, 1, 2], None, None
    else:
        named = _rotation_from_header(header, source_kind, conv) if header else None
        if named:
            kind, picked, seq = named
            if kind == "euler" and conv.in_seq:
                seq = conv.in_seq
        else:
            rest = [i for i in range(n) if i not in time_col]
            kind = _kind_by_count(len(rest), source_kind)
            if len(rest) not in count(kind):
                raise StreamError(f"{kind} needs {' or '.join(map(str, count(kind)))} numbers a row, "
                                  f"the rows have {len(rest)} (name the columns with --columns)")
            picked, seq = rest, (conv.input_seq if kind == "euler" else None)
    value_columns = time_col + picked
    # Other representations of the same rotation (quatcli's own --to all
    # output read back) would repeat stale column names: they are dropped.
    dropped = set(_all_rotation_columns(header, conv)) if header and role == "rotation" else set()
    passthrough = [] if role == "keyframes" else [i for i in range(n) if i not in value_columns and i not in dropped]
    return Layout(delimiter, n, header, kind, seq, value_columns, bool(time_col), passthrough)


@dataclass
class Chunk:
    """Parsed data rows: ``lines`` their 1-based line numbers; ``values``
    (n, len(value_columns)) floats (NaN where ``errors`` has the row);
    ``text`` the passthrough fields per row, when there are any."""

    lines: np.ndarray
    values: FloatArray
    errors: dict[int, str]
    text: list[list[str]] | None


def parse_rows(rows: list[str], lines: list[int], layout: Layout) -> Chunk:
    """Split and parse data lines. A row with the wrong number of fields or
    a non-number where a number belongs gets an error naming what was
    expected and what was found; the others are parsed exactly (float)."""
    n = len(rows)
    k = len(layout.value_columns)
    values = np.full((n, k), np.nan)
    errors: dict[int, str] = {}
    fast = not layout.passthrough and layout.delimiter == "," and layout.value_columns == list(range(layout.n_fields))
    if fast and n:
        # One C-level parse of the whole chunk; any surprise (a wrong count,
        # a stray word) falls back to the row-by-row path that names it.
        if all(r.count(",") == k - 1 for r in rows):
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                try:
                    flat = np.fromstring(",".join(rows), sep=",")
                except ValueError:  # numpy ≥ 2.x raises where it used to warn
                    flat = np.empty(0)
            if flat.size == n * k:
                return Chunk(np.array(lines), flat.reshape(n, k), errors, None)
    text: list[list[str]] | None = [] if layout.passthrough else None
    for r, row in enumerate(rows):
        fields = split(row, layout.delimiter)
        if len(fields) != layout.n_fields:
            errors[r] = f"expected {layout.n_fields} fields, found {len(fields)} ({_excerpt(row)!r})"
            if text is not None:
                text.append([""] * len(layout.passthrough))
            continue
        try:
            values[r] = [float(fields[c]) for c in layout.value_columns]
        except ValueError:
            bad = next(fields[c] for c in layout.value_columns if not _is_number(fields[c]))
            errors[r] = f"expected a number, found {_excerpt(bad)!r} ({_excerpt(row)!r})"
        if text is not None:
            text.append([fields[c] for c in layout.passthrough])
    return Chunk(np.array(lines), values, errors, text)


def _excerpt(text: str, limit: int = 60) -> str:
    return text if len(text) <= limit else text[:limit] + "…"


class RowReader:
    """Reads a binary stream: skips comments and blank lines, finds the
    header, and yields the data rows in chunks with their line numbers.

    CRLF endings and a UTF-8 byte-order mark are accepted; bytes that are not
    UTF-8 are replaced, so they reach the row checks (and their errors)
    instead of stopping the stream. ``line_buffered`` reads and yields one
    line at a time, for live pipes; otherwise the stream is read in blocks.
    """

    BLOCK_BYTES = 1 << 22

    def __init__(self, stream, *, chunk_rows: int = CHUNK_ROWS, line_buffered: bool = False):
        self.stream = stream
        self.chunk_rows = 1 if line_buffered else chunk_rows
        self.line_buffered = line_buffered
        self.header: list[str] | None = None
        self.delimiter: str | None = None
        self._lines = self._numbered_lines()
        self._first: tuple[int, str] | None = None

    def _raw_blocks(self) -> Iterator[list[str]]:
        """Lists of complete lines, without their endings."""
        if self.line_buffered:
            while True:
                raw = self.stream.readline()
                if not raw:
                    return
                yield [raw.decode("utf-8", errors="replace").rstrip("\r\n")]
        tail = b""
        while True:
            block = self.stream.read(self.BLOCK_BYTES)
            if not block:
                break
            block = tail + block
            cut = block.rfind(b"\n") + 1
            block, tail = block[:cut], block[cut:]
            if block:
                text = block.decode("utf-8", errors="replace")
                if "\r" in text:
                    text = text.replace("\r\n", "\n")
                yield text.split("\n")[:-1]
        if tail:
            yield [tail.decode("utf-8", errors="replace").rstrip("\r")]

    def _numbered_lines(self) -> Iterator[list[tuple[int, str]]]:
        """Blocks of (line number, data or header line), comments and blanks dropped."""
        number = 0
        first = True
        for lines in self._raw_blocks():
            if first and lines:
                lines[0] = lines[0].lstrip("\ufeff")
                first = False
            kept = [(number + i, line) for i, line in enumerate(lines, start=1)
                    if line and line[0] != "#" and line.strip() and not line.lstrip().startswith("#")]
            number += len(lines)
            if kept:
                yield kept

    def start(self) -> list[str] | None:
        """Read up to the first data row; return its fields (None if there is none)."""
        for block in self._lines:
            for i, (number, line) in enumerate(block):
                fields = split(line, detect_delimiter(line))
                if self.header is None and is_header(fields):
                    self.header, self.delimiter = fields, detect_delimiter(line)
                    continue
                if self.header is None:
                    self.delimiter = detect_delimiter(line)
                self._first_block = block[i:]
                return split(line, self.delimiter)
        return None

    def chunks(self) -> Iterator[tuple[list[int], list[str]]]:
        pending: list[tuple[int, str]] = getattr(self, "_first_block", [])
        blocks = self._lines
        while True:
            while len(pending) < self.chunk_rows:
                try:
                    pending.extend(next(blocks))
                except StopIteration:
                    blocks = None
                    break
            if pending:
                batch, pending = pending[: self.chunk_rows], pending[self.chunk_rows:]
                yield [n for n, _ in batch], [line for _, line in batch]
            if blocks is None and not pending:
                return
