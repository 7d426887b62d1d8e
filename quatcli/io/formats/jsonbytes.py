"""JSON lines read straight from their bytes (SPEC §4): when every line of a
block is the block's first line with other numbers and other plain strings
in its value places (the same keys in the same order, the same white space),
the values are found by the first line's fixed text and the numbers parsed
by :mod:`quatcli.io.floats`, with no ``json.loads`` and no Python object per
line; passed-through strings stay bytes (:class:`~quatcli.io.rows.TextSlots`).

A line is taken only when this is sure to give what the row-by-row path
(:mod:`.jsonrows`) gives: each value place holds a JSON number (its grammar
checked here: no ``+1``, ``01``, ``.5``, ``NaN``) or a string of printable
ASCII without escapes (nor a space or ``#`` at its edges, which the CSV round
trip of that path would change), and every other byte is the first line's.
Anything else in a block (a blank or comment line, another key order, other
white space, an escape, a bool or null, non-ASCII text, a number of more
than 19 digits or past a double's normal range, ``-0`` passed through) sends
the whole block the decoding path of :mod:`.jsonfast`.
"""

from __future__ import annotations

import re

import numpy as np
from numpy.typing import NDArray

from ..rows import Chunk, TextSlots

#: A string (a key when a colon follows) or a number, in a line of valid JSON.
_TOKEN = re.compile(rb'"[^"\\]*"([ \t\r\n]*:)?|-?[0-9][0-9.eE+-]*')
#: Number places longer than this are left to the decoding path (floats reads up to 24 digits).
_LONGEST = 40


class ByteTemplate:
    """One line's fixed text: ``constants`` (k + 1 byte strings) around k
    value places, ``strings[j]`` whether place j holds a string (its bytes
    between the quotes) or a number; ``places[c]`` the place of the c-th
    flattened name."""

    def __init__(self, constants: list[bytes], strings: list[bool], places: list[int]):
        self.constants, self.strings, self.places = constants, strings, places

    @classmethod
    def of(cls, line: bytes, layout) -> ByteTemplate | None:
        """The template of ``line``, valid JSON whose object has
        ``layout`` (a :class:`.jsonfast.JsonLayout`), or None (an escape)."""
        if b"\\" in line:
            return None
        constants, strings, at = [], [], 0
        for m in _TOKEN.finditer(line):
            if m.group(1) is not None:
                continue  # a key: fixed text
            string = m.group(0)[:1] == b'"'
            constants.append(line[at:m.start() + string])
            strings.append(string)
            at = m.end() - string
        constants.append(line[at:])
        if len(strings) != layout.n_leaves or [strings[p] for p in layout.places] != [
                kind == frozenset((str,)) for kind in layout.kinds]:
            return None
        return cls(constants, strings, list(layout.places))

    def places_in(self, blob: bytes, n: int) -> tuple[np.ndarray, np.ndarray, NDArray[np.uint8]] | None:
        """(starts, ends) of every value place, (n, k) each, and the bytes,
        when each of the blob's n lines (joined by ``\\n``, no last one) is
        this template with valid values in its places; else None."""
        if b"\\" in blob:
            return None  # an escape: a string's bytes are not its text, and a quote may not end it
        k = len(self.strings)
        longest = max(len(c) for c in self.constants)
        codes = np.frombuffer(blob + b"\n" + bytes(longest + 16), dtype=np.uint8)
        size = len(blob) + 1
        ends_of_lines = np.flatnonzero(codes[:size] == 10)
        if len(ends_of_lines) != n:
            return None
        pos = np.empty(n, dtype=np.int64)
        pos[0], pos[1:] = 0, ends_of_lines[:-1] + 1
        words = np.ndarray((len(codes) - 7,), dtype="<u8", buffer=codes, strides=(1,))
        stops: dict[int, np.ndarray] = {}
        starts, ends = np.empty((k, n), dtype=np.int64), np.empty((k, n), dtype=np.int64)
        for j, constant in enumerate(self.constants):
            if not _fixed_text_at(words, pos, constant):
                return None
            pos = pos + len(constant)
            if j == k:
                break
            # A string ends at the next quote (there is no escape), a number where the next fixed text starts.
            stop = 34 if self.strings[j] else self.constants[j + 1][0]
            if stop not in stops:
                stops[stop] = np.append(np.flatnonzero(codes[:size] == stop), size)
            found = stops[stop]
            starts[j], ends[j] = pos, found[np.searchsorted(found, pos)]
            pos = ends[j]
        if not np.array_equal(pos, ends_of_lines):
            return None
        if not self._plain_strings(codes[:size - 1], starts, ends, n):
            return None
        return starts.T, ends.T, codes

    def _plain_strings(self, codes: NDArray[np.uint8], starts, ends, n: int) -> bool:
        """Whether the string places hold printable ASCII only, no space or
        ``#`` first and no space last: every byte outside it is in the
        fixed text (checked) or a number (checked later), so a count says it."""
        odd = lambda text: np.count_nonzero((text < 32) | (text > 126))  # noqa: E731
        fixed = sum(odd(np.frombuffer(c, dtype=np.uint8)) for c in self.constants)
        if odd(codes) != n * fixed + n - 1:  # the n - 1 line breaks
            return False
        for j in np.flatnonzero(self.strings):
            s, e = starts[j], ends[j]
            filled = e > s
            first, last = codes[np.minimum(s, len(codes) - 1)], codes[np.maximum(e - 1, 0)]
            if np.any(filled & ((first == 32) | (first == 35) | (last == 32))):
                return False
        return True


def _fixed_text_at(words: np.ndarray, pos: np.ndarray, constant: bytes) -> bool:
    """Whether ``constant`` stands at every position, eight bytes a compare."""
    padded = constant + bytes(-len(constant) % 8)
    for w in range(0, len(padded), 8):
        chunk = padded[w:w + 8]
        used = min(8, len(constant) - w)
        mask = np.uint64((1 << (8 * used)) - 1)
        if not np.all((words[pos + w] & mask) == np.frombuffer(chunk, dtype="<u8")[0]):
            return False
    return True


def json_numbers(cells: NDArray[np.uint8]) -> tuple[bool, NDArray[np.bool_]]:
    """Whether every cell (an (m, W) slot array, each cell's bytes first,
    padded with 0) is a JSON number as RFC 8259 spells it
    (``-?(0|[1-9][0-9]*)(.[0-9]+)?([eE][-+]?[0-9]+)?``), and which of them
    have a point or an exponent (Python's json reads those as floats).
    Worked on with the cells as columns (W, m): a reduction over a cell's
    few bytes is then one pass over long rows, not m short ones."""
    m, width = cells.shape
    if m == 0:
        return True, np.zeros(0, dtype=bool)
    if width > 250:
        return False, np.zeros(m, dtype=bool)
    arr = np.zeros((width + 3, m), dtype=np.uint8)
    arr[:width] = cells.T
    filled = arr != 0
    length = np.count_nonzero(filled, axis=0)
    if length.min() < 1 or not np.array_equal(filled[:width], np.arange(width)[:, None] < length):
        return False, np.zeros(m, dtype=bool)  # empty, or a NUL inside a cell
    digit = (arr - np.uint8(48)) < 10
    minus, plus, dot = arr == 45, arr == 43, arr == 46
    exp = (arr | np.uint8(0x20)) == 101
    if not np.all(digit | minus | plus | dot | exp | ~filled):
        return False, np.zeros(m, dtype=bool)
    rows = np.arange(m)
    at = np.arange(width + 3, dtype=np.uint8)[:, None]
    n_dot, n_exp = np.count_nonzero(dot, axis=0), np.count_nonzero(exp, axis=0)
    dot_at, exp_at = (dot * at).max(axis=0).astype(np.int64), (exp * at).max(axis=0).astype(np.int64)
    has_dot, has_exp = n_dot == 1, n_exp == 1
    lead = minus[0].astype(np.int64)  # where the whole part starts
    exp_sign = has_exp & (minus[exp_at + 1, rows] | plus[exp_at + 1, rows])
    ok = (n_dot <= 1) & (n_exp <= 1) & digit[lead, rows] & digit[length - 1, rows]
    ok &= ~((arr[lead, rows] == 48) & digit[lead + 1, rows])  # no leading zero
    ok &= ~has_dot | (digit[dot_at + 1, rows] & (~has_exp | (dot_at < exp_at)))
    ok &= ~has_exp | digit[np.maximum(exp_at - 1, 0), rows]
    ok &= np.count_nonzero(minus | plus, axis=0) == lead + exp_sign  # signs first and after e only
    ok &= ~plus[0]
    return bool(ok.all()), has_dot | has_exp


def block_chunk(template: ByteTemplate, blob: bytes, n: int, first_line: int, layout) -> Chunk | None:
    """The chunk of ``layout``'s columns from the blob's n lines, or None
    unless each line is sure to read as its text on the row-by-row path."""
    from ..floats import parse_fields

    if layout.n_fields != len(template.places) or layout.trailer or layout.delimiter != ",":
        return None
    wanted = [template.places[c] for c in layout.value_columns]
    if any(template.strings[j] for j in wanted):
        return None  # a string read as a number: the row path's parse decides
    found = template.places_in(blob, n)
    if found is None:
        return None
    starts, ends, codes = found
    numbers = [j for j, s in enumerate(template.strings) if not s]
    column_of = {j: i for i, j in enumerate(numbers)}
    s, e = starts[:, numbers], ends[:, numbers]
    if s.size and (e - s).max() > _LONGEST:
        return None
    if not _json_form(codes, s.ravel(), e.ravel()):
        return None
    # Parsed: the numbers read, and the floats passed through (written as Python's repr of them).
    read = np.zeros(s.shape, dtype=bool)
    read[:, [column_of[j] for j in wanted]] = True
    passed = {}
    for c in layout.passthrough:
        j = template.places[c]
        if not template.strings[j] and j not in passed:
            cells = TextSlots.cells(codes, starts[:, j], ends[:, j])
            floats = ((cells == 46) | ((cells | np.uint8(0x20)) == 101)).any(axis=1)
            if not _integers(cells[~floats]):
                return None
            read[:, column_of[j]] |= floats
            passed[j] = cells, floats
    every = bool(read.all())  # the usual case: no passed-through integers, no masks
    parsed = parse_fields(codes, *((s.ravel(), e.ravel()) if every else (s[read], e[read])))
    if parsed is None or not np.isfinite(parsed).all():
        return None  # in text order, as floats wants them; it checks their form
    if every:
        values = parsed.reshape(s.shape)
    else:
        values = np.zeros(s.shape)
        values[read] = parsed
    # "-0" is the integer 0 to Python's json: +0.0, and "0" when passed through.
    minus_zero = ((e - s) == 2) & (codes[s] == 45) & (codes[s + 1] == 48)
    values[minus_zero] = 0.0
    text = None
    if layout.passthrough:
        columns = []
        for c in layout.passthrough:
            j = template.places[c]
            if template.strings[j]:
                columns.append(TextSlots.cells(codes, starts[:, j], ends[:, j]))
                continue
            i = column_of[j]
            if minus_zero[:, i].any():
                return None
            cells, floats = passed[j]
            columns.append(_as_json_reads(cells, ends[:, j] - starts[:, j], floats, values[:, i]))
        text = TextSlots(columns)
    return Chunk(np.arange(first_line, first_line + n), values[:, [column_of[j] for j in wanted]], {}, text)


def _integers(cells: NDArray[np.uint8]) -> bool:
    """Whether every cell is digits, a ``-`` first allowed."""
    digits = ((cells - np.uint8(48)) < 10) | (cells == 0)
    return bool(digits[:, 1:].all() and (digits[:, 0] | (cells[:, 0] == 45)).all()) if cells.size else True


def _json_form(codes: NDArray[np.uint8], starts: np.ndarray, ends: np.ndarray) -> bool:
    """Whether number places that floats read as decimals are spelled as
    JSON spells a number: a digit or ``-`` first, then a digit; no leading
    zero; a digit after the point (the points followed by something else
    are found in the whole block, few, then placed by search)."""
    digit = lambda at: (codes[at] - np.uint8(48)) < 10  # noqa: E731
    if not len(starts):
        return True
    whole = starts + (codes[starts] == 45)
    if not digit(whole).all():
        return False  # "+1", ".5", "-.5", "-"
    if np.any((codes[whole] == 48) & digit(whole + 1) & (whole + 1 < ends)):
        return False  # "01"
    odd_points = np.flatnonzero((codes[:-1] == 46) & ((codes[1:] - np.uint8(48)) >= 10))
    return not (_place_of(odd_points, starts, ends) >= 0).any()  # "1." or "1.e5" (floats reads both)


def _place_of(at: np.ndarray, starts: np.ndarray, ends: np.ndarray) -> np.ndarray:
    """The place (index into starts/ends, increasing and disjoint) holding
    each position, or -1."""
    place = np.searchsorted(starts, at, side="right") - 1
    held = (place >= 0) & (at < ends[np.maximum(place, 0)])
    return np.where(held, place, -1)


def _as_json_reads(cells: NDArray[np.uint8], length: np.ndarray, floats: np.ndarray,
                   values: np.ndarray) -> NDArray[np.uint8]:
    """A passed-through number column's slots as the row path spells them:
    an integer as written, a float (a point or an exponent) as Python's
    repr of its value: the bytes as they are where they are that already
    (:func:`_repr_spelled`), else spelled by repr."""
    if not floats.any():
        return cells
    point = cells == 46
    at = np.where(floats & ~((cells | np.uint8(0x20)) == 101).any(axis=1), np.argmax(point, axis=1), -1)
    last_zero = cells[np.arange(len(cells)), length - 1] == 48
    rows = np.flatnonzero(floats & ~_repr_spelled(length - at - 1, at, last_zero, values))
    if not len(rows):
        return cells
    spelled = np.array(list(map(float.__repr__, values[rows].tolist())), dtype="S")
    spelled = spelled.view(np.uint8).reshape(len(rows), -1)
    out = np.zeros((len(cells), max(cells.shape[1], spelled.shape[1])), dtype=np.uint8)
    out[:, :cells.shape[1]] = cells
    out[rows] = 0
    out[rows, :spelled.shape[1]] = spelled
    return out


def _repr_spelled(decimals, point, last_zero, v) -> NDArray[np.bool_]:
    """Where a float's text is surely Python's repr of its value: a point,
    no exponent, the magnitude where repr writes no exponent (1e-4 to
    1e16), and its decimals the fewest that read back as the value and the
    only such string of that many: ``k.0`` for an integer below 2^53, else
    no string of one decimal fewer reads as the value and neither
    neighbour of the same length does. A double division k / 10^d of exact
    operands is the correctly rounded value of the decimal, as a parser
    reads it. False for anything else (repr then spells it)."""
    a = np.abs(v)
    ok = (point >= 0) & (decimals >= 1) & (decimals <= 22) & ((a == 0) | ((a >= 1e-4) & (a < 1e16)))
    point_zero = ok & (decimals == 1) & last_zero
    ok &= ~last_zero | point_zero
    d = np.where(ok, decimals, 1)
    with np.errstate(over="ignore", invalid="ignore"):
        scale = 10.0 ** d
        k = np.round(v * scale)
        fits = np.abs(k) < 2.0**53 - 2  # k and its neighbours exact
        only = fits & (k / scale == v) & ((k - 1) / scale != v) & ((k + 1) / scale != v)
        fewer = 10.0 ** (d - 1)
        below = np.floor(v * fewer)
        shorter = np.zeros(len(v), dtype=bool)
        for step in (-1.0, 0.0, 1.0, 2.0):
            shorter |= (below + step) / fewer == v
        shorter |= np.abs(below) >= 2.0**53 - 2
    return ok & np.where(point_zero, (a < 2.0**53) & (v == np.round(v)), only & ~shorter)
