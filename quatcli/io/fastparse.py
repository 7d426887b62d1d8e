"""The byte path: a block of lines that are all rows of numbers is parsed by
numpy at C speed, never split into Python strings; passed-through columns
stay bytes (:class:`~quatcli.io.rows.TextSlots`)."""

from __future__ import annotations

import io
import warnings

import numpy as np
from numpy.typing import NDArray

from ..core.quaternion import FloatArray
from . import floats
from .layout import Layout
from .rows import Chunk, RawRows, TextSlots, parse_rows


def parse(raw: RawRows, layout: Layout) -> Chunk:
    """Parse a block of rows: at C speed when every line is a row of numbers
    in place, row by row (skipping comments, naming each bad row) otherwise."""
    if raw.rows is None and _fast_layout(layout):
        n = raw.count
        parsed = None
        from . import arrowparse  # small, and it imports pyarrow only for a big block

        if arrowparse.wanted(len(raw.blob)):
            parsed = arrowparse.parse_blob(raw.blob, layout, n)
        if parsed is None:
            parsed = _parse_blob(raw.blob, layout, n)
        if parsed is not None:
            return Chunk(np.arange(raw.start, raw.start + n), parsed[0], {}, parsed[1])
    raw.split()
    return parse_rows(raw.rows, raw.lines, layout, markers=raw.markers)


def _fast_layout(layout: Layout) -> bool:
    return layout.delimiter != " " and not layout.trailer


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


def _field_bounds(codes: NDArray[np.uint8], delimiter: str | None, n: int, k: int,
                  quotes: NDArray[np.bool_] | None = None):
    """(starts, ends) of every field of a blob of n lines, n·k each, or None
    unless every line holds exactly k fields. ``quotes``: where the blob's
    double quotes are, when it has any; a delimiter inside them separates
    nothing."""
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
    delimiters = codes == ord(delimiter)
    if quotes is not None:
        # A delimiter between an odd number of quotes is inside a quoted field
        # (a doubled quote "" counts twice); a line must end outside quotes.
        inside = (np.cumsum(quotes, dtype=np.int32) & 1).astype(bool)
        if np.any(inside & newline):
            return None
        delimiters &= ~inside
    separators = np.flatnonzero(delimiters | newline)
    # Well-formed rows put a newline at every k-th separator, and only there.
    if len(separators) != n * k or not np.all(codes[separators[k - 1::k]] == 10):
        return None
    starts = np.concatenate(([0], separators[:-1] + 1))
    ends = separators.copy()
    return starts, ends


def _as_written(codes: NDArray[np.uint8], raw: tuple[np.ndarray, np.ndarray], starts: np.ndarray,
                ends: np.ndarray, columns: list[int]) -> bool:
    """Whether every passed-through field's bounds, trimmed for numbers, are
    its bytes as written: ``raw``'s, between its delimiters (less a line
    end's CR), or inside its quotes. A field with white space at its edges
    goes the row path, which keeps it (SPEC §5: passed-through text is
    never re-spelled)."""
    n = len(starts)
    raw_start, raw_end = (r.reshape(n, -1)[:, columns] for r in raw)
    raw_end = raw_end - ((raw_end > raw_start) & (codes[np.maximum(raw_end - 1, 0)] == 13))
    s, e = starts[:, columns], ends[:, columns]
    plain = (s == raw_start) & (e == raw_end)
    quoted = (s == raw_start + 1) & (e == raw_end - 1) & (codes[raw_start] == 34)
    return bool(np.all(plain | quoted))


def _unquoted(codes: NDArray[np.uint8], quotes: NDArray[np.bool_], starts: np.ndarray, ends: np.ndarray,
              delimiter: str | None) -> bool:
    """Move the bounds of fields in double quotes (a spreadsheet's export:
    ``"Shot 1",0.7071,…``) inside the quotes, in place, to what the row
    path's csv reader reads. False when a quote stands anywhere but at both
    edges of a field (a doubled quote), or the block holds what that reader
    treats apart (a tab, a CR not ending a line, space-delimited fields):
    the row path reads the block then."""
    if delimiter is None or np.any(codes == 9):
        return False
    returns = np.flatnonzero(codes == 13)
    if len(returns) and (returns[-1] + 1 >= len(codes) or not np.all(codes[returns + 1] == 10)):
        return False
    quoted = (ends - starts >= 2) & (codes[starts] == 34) & (codes[ends - 1] == 34)
    if 2 * int(np.count_nonzero(quoted)) != int(np.count_nonzero(quotes)):
        return False
    starts[quoted] += 1
    ends[quoted] -= 1
    _trim(codes, starts, ends)  # the row path strips inside the quotes too
    return True


def _parse_blob(blob: bytes, layout: Layout, n: int) -> tuple[FloatArray, TextSlots | None] | None:
    """All rows of a blob at once: the value columns as floats, and the
    passthrough columns as :class:`TextSlots`, their bytes as they are
    (inside their quotes, when quoted); None when any line is not exactly
    n_fields fields with numbers where the values are - a comment, a blank
    line, a bad row, a quote inside a field - and the row-by-row path then
    reads, skips or names it. A CR before the newline is whitespace to the
    parser, so CRLF files stay on this path."""
    k = layout.n_fields
    if layout.passthrough and b"\x00" in blob:
        return None  # NUL pads a slot: a field that holds one goes the row path, kept whole
    codes = np.frombuffer(blob, dtype=np.uint8)
    quotes = (codes == 34) if b'"' in blob else None
    bounds = _field_bounds(codes, layout.delimiter, n, k, quotes)
    if bounds is None:
        return None
    raw = (bounds[0].copy(), bounds[1].copy())
    _trim(codes, *bounds)
    if quotes is not None and not _unquoted(codes, quotes, *bounds, layout.delimiter):
        return None
    starts, ends = (b.reshape(n, k) for b in bounds)
    if layout.passthrough and layout.delimiter is not None \
            and not _as_written(codes, raw, starts, ends, list(layout.passthrough)):
        return None
    values = _values(blob, codes, starts, ends, layout, quoted=quotes is not None)
    if values is None or values.shape != (n, len(layout.value_columns)):
        return None
    if not layout.passthrough:
        return values, None
    return values, TextSlots([TextSlots.cells(codes, starts[:, c], ends[:, c]) for c in layout.passthrough])


def _values(blob: bytes, codes: NDArray[np.uint8], starts: np.ndarray, ends: np.ndarray,
            layout: Layout, *, quoted: bool) -> FloatArray | None:
    """The value columns of a block of well-formed rows, in their order:
    plain decimals by :mod:`.floats`, anything else (nan, inf, a long
    significand) by numpy's parser; None when a value is no number, or
    when numpy's parser would have to read a block with quotes (it would
    split a quoted field at its delimiters and read the wrong columns)."""
    columns = np.asarray(layout.value_columns, dtype=np.int64)
    in_place = np.unique(columns)
    values = floats.parse_fields(codes, starts[:, in_place].ravel(), ends[:, in_place].ravel())
    if values is not None:
        values = values.reshape(len(starts), len(in_place))
        return values if np.array_equal(in_place, columns) else values[:, np.searchsorted(in_place, columns)]
    if quoted:
        return None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            # loadtxt's C parser reads only the value columns (a time or a
            # position passed through is not parsed at all), in their order.
            return np.loadtxt(io.BytesIO(blob), delimiter=layout.delimiter, usecols=layout.value_columns,
                              comments=None, quotechar=None, ndmin=2, dtype=np.float64)
        except ValueError:
            return None
