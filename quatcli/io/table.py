"""Output: number formatting and the plain-text formats (csv, tsv, plain,
json, jsonl). Tables on a terminal are in :mod:`quatcli.render`.

A result is a list of :class:`Block` s side by side, one per representation
(or time, or points, or passed-through input columns), all with the same
number of rows.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..core.quaternion import FloatArray

FORMATS = ("table", "csv", "tsv", "json", "jsonl", "plain")


@dataclass
class Block:
    """Columns of one kind: ``kind`` is a representation, ``"time"``, ``"t"``,
    ``"points"``, ``"seq"``, ``"text"`` (passed-through input, kept as
    strings) or ``"trailer"`` (text written on its own line after its row);
    ``names`` its column names; ``values`` an (N, k) float array, or for
    text an (N, k) list of strings."""

    kind: str
    names: list[str]
    values: FloatArray | list[list[str]]
    seq: str | None = None
    #: Euler angles written in another order than the sequence's (Unity's
    #: x, y, z of z-x-y): where each column's angle comes in the sequence.
    order: list[int] | None = None

    def __len__(self) -> int:
        return len(self.values)


_ZERO = np.uint8(0)  # a byte no output contains: marks the slots a number leaves empty


# "00", "01", …, "99" as one uint16 each: numbers are spelled two digits per
# division, and np.take on a flat table is far faster than 2-D fancy indexing.
_PAIRS = np.array([[48 + i // 10, 48 + i % 10] for i in range(100)], dtype=np.uint8).view(np.uint16).reshape(-1)
_ZERO_DIGIT = np.uint8(ord("0"))


def number_bytes(values: FloatArray, precision: int, *, spare: int = 0) -> NDArray[np.uint8] | None:
    """Numbers (m,) as fixed-width ASCII slots, vectorised: an (m, W + spare)
    uint8 array whose non-zero bytes, in order, spell each number (the
    ``spare`` columns at the end are left 0 for the caller). ``None`` when
    some value is too large for the integer path (|x|·10^precision ≥ 2^53)
    or not finite; callers then format the values one by one.

    Rounds half to even at the last decimal, strips trailing zeros and the
    point, and never writes ``-0``. Work is column by column over 1-D
    arrays: numpy's reductions along a short axis are ten times slower.
    """
    v = np.asarray(values, dtype=np.float64).reshape(-1)
    with np.errstate(over="ignore", invalid="ignore"):  # too large: the check below sends it elsewhere
        product = v * 10.0**precision
    scaled = np.round(product)
    if not np.all(np.abs(scaled) < 2.0**53):
        return None
    # The product is off by up to half an ulp, which can move a value across
    # a rounding tie: those few cells are rounded exactly, as format() does.
    near_tie = np.flatnonzero(np.abs(np.abs(product - scaled) - 0.5) <= np.abs(product) * 2.0**-52)
    if near_tie.size:
        from fractions import Fraction  # rarely needed: kept off start-up

        for i in near_tie:
            scaled[i] = round(Fraction(float(v[i])) * 10**precision)
    magnitude = np.abs(scaled).astype(np.int64)
    whole = magnitude // 10**precision
    width = max(1, len(str(int(whole.max(initial=0)))))
    total = width + precision
    pairs = (total + 1) // 2
    spelled = np.empty((len(v), pairs), dtype=np.uint16)
    rest = magnitude
    for k in range(pairs - 1, -1, -1):
        rest, pair = np.divmod(rest, 100)
        spelled[:, k] = np.take(_PAIRS, pair)
    digits = spelled.view(np.uint8)[:, 2 * pairs - total:]

    out = np.zeros((len(v), total + 2 + spare), dtype=np.uint8)
    out[:, 0] = (scaled < 0) * np.uint8(ord("-"))  # rounding first: −4e-10 gives 0, not −0
    # The whole part from its first significant digit (a lone 0 stays).
    for j in range(width):
        shown = whole >= 10 ** (width - 1 - j) if j < width - 1 else True
        out[:, 1 + j] = digits[:, j] * shown
    # The fraction up to its last non-zero digit, and the point only before one.
    later_nonzero = np.zeros(len(v), dtype=bool)
    for j in range(total - 1, width - 1, -1):
        later_nonzero |= digits[:, j] != _ZERO_DIGIT
        out[:, 2 + j] = digits[:, j] * later_nonzero
    if precision:
        out[:, 1 + width] = later_nonzero * np.uint8(ord("."))
    return out


#: From this magnitude on, numbers are written in exponent form
#: (``6.378137e+21``): their decimals are all zeros, their digits noise.
EXPONENT_FROM = 1e16


def _one_number(v: float, precision: int | None) -> str:
    if precision is None or abs(v) >= EXPONENT_FROM:
        # repr is the shortest round-trip form (exponent form from 1e16);
        # + 0.0 turns −0.0 into 0.0.
        return _strip_point_zero(repr(v + 0.0))
    return _strip(format(v, f".{precision}f"))


def format_numbers(values: FloatArray, precision: int | None) -> list[list[str]]:
    """Numbers as text: ``precision`` decimals with trailing zeros stripped
    (``None`` means the shortest string that round-trips the float64), never
    ``-0``, never ``1e-17`` noise, never hundreds of digits: magnitudes from
    :data:`EXPONENT_FROM` on are written in exponent form.

    >>> format_numbers(np.array([[0.70710678118654757, -1e-17, 90.0, 1.5e-12, -2.5]]), 9)
    [['0.707106781', '0', '90', '0', '-2.5']]
    >>> format_numbers(np.array([[0.1, -0.0, 90.0, 6.378137e21]]), None)
    [['0.1', '0', '90', '6.378137e+21']]
    >>> format_numbers(np.array([[1e300, -1.5e16, 9999999.5]]), 9)
    [['1e+300', '-1.5e+16', '9999999.5']]
    """
    values = np.asarray(values, dtype=np.float64).reshape(len(values), -1)
    slots = _slots(values, precision)
    if slots is None:
        if precision is not None and np.ndim(precision):
            precision = None  # per-value decimals that do not fit: shortest form, which they were
        return [[_one_number(v, precision) for v in row] for row in values.tolist()]
    n, k = values.shape
    texts = [bytes(cell[cell != _ZERO]).decode("ascii") for cell in slots]
    return [texts[i * k:(i + 1) * k] for i in range(n)]


def _spelled_slots(values: FloatArray, precision, *, spare: int = 0) -> NDArray[np.uint8]:
    """Byte slots like :func:`_slots`, always: the vectorised spelling where
    it can, else each number spelled by Python (shortest round-trip times,
    exponent-form magnitudes) and packed into slots, so that one such
    column costs a call per number of its own and not of the whole row."""
    slots = _slots(values, precision, spare=spare)
    if slots is not None:
        return slots
    if precision is not None and np.ndim(precision):
        precision = None  # as in format_numbers: the shortest form
    flat = np.asarray(values, dtype=np.float64).reshape(-1)
    if precision is None and len(flat):
        # repr is the shortest round-trip form, in exponent form from 1e16 as
        # _one_number writes it; numpy packs the strings into NUL-padded slots.
        packed = np.array(list(map(repr, (flat + 0.0).tolist())), dtype="S")
        slots = packed.view(np.uint8).reshape(len(flat), -1)
        length = np.count_nonzero(slots, axis=1)
        rows = np.arange(len(flat))
        point_zero = (length >= 2) & (slots[rows, length - 1] == ord("0")) & (slots[rows, length - 2] == ord("."))
        slots = slots.copy()
        slots[point_zero, length[point_zero] - 1] = 0
        slots[point_zero, length[point_zero] - 2] = 0
        return np.concatenate((slots, np.zeros((len(flat), spare), dtype=np.uint8)), axis=1) if spare else slots
    texts = [_one_number(x, precision).encode("ascii") for x in flat.tolist()]
    width = max((len(t) for t in texts), default=1) + spare
    packed = b"".join(t.ljust(width, b"\0") for t in texts)
    return np.frombuffer(packed, dtype=np.uint8).reshape(-1, width).copy()


def time_decimals(values: FloatArray) -> NDArray[np.int64] | None:
    """For each value, the fewest decimals (at most 9) with which it is
    written in its shortest round-trip form, or None when some value needs
    more (then :func:`format_numbers` with precision None writes them all).
    Times that quatcli generates are written this way, whatever --precision
    says (SPEC §5): ``1700000000.05``, never ``1700000000.049999952``.

    >>> time_decimals(np.array([0.0, 0.25, 1700000000.05])).tolist(), time_decimals(np.array([0.1 + 0.2]))
    ([0, 2, 2], None)
    """
    v = np.asarray(values, dtype=np.float64).reshape(-1)
    if not np.isfinite(v).all():
        return None
    decimals = np.full(len(v), -1, dtype=np.int64)
    for d in range(10):
        scale = 10.0**d
        whole = np.round(v * scale)
        if not np.all(np.abs(whole) < 2.0**53):
            return None
        # k / 10^d (correctly rounded, as a parser reads "k·10⁻ᵈ") is v:
        # the d-decimal text is a round trip.
        decimals[(decimals < 0) & (whole / scale == v)] = d
        if np.all(decimals >= 0):
            return decimals
    return None


def _slots(values: FloatArray, precision, *, spare: int = 0) -> NDArray[np.uint8] | None:
    """:func:`number_bytes` with one precision, or with one per value (an
    array): each group of equal precision is spelled on its own, and the
    narrower slots are padded with the empty byte, which output drops."""
    if precision is None:
        return None
    if np.ndim(precision) == 0:
        return number_bytes(values, int(precision), spare=spare)
    v = np.asarray(values, dtype=np.float64).reshape(-1)
    groups = {int(d): np.flatnonzero(precision == d) for d in np.unique(precision)}
    spelled = {d: number_bytes(v[rows], d, spare=spare) for d, rows in groups.items()}
    if any(slots is None for slots in spelled.values()):
        return None
    out = np.zeros((len(v), max(slots.shape[1] for slots in spelled.values())), dtype=np.uint8)
    for d, rows in groups.items():
        width = spelled[d].shape[1]
        out[rows, :width - spare] = spelled[d][:, :width - spare]
    return out


def block_precision(block: Block, precision: int | None) -> int | None:
    """The decimals a numeric block is written with: ``precision``, except
    for generated times (kinds ``time`` and ``t``), which are written in
    their shortest round-trip form."""
    if block.kind in ("time", "t"):
        return time_decimals(block.values)
    return precision


def block_texts(block: Block, precision: int | None) -> list[list[str]]:
    if block.kind in ("text", "trailer"):
        return block.values
    return format_numbers(block.values, block_precision(block, precision))


def format_lines(values: FloatArray, precision: int | None, delimiter: str,
                 groups: Sequence[tuple[int, int | None]] | None = None) -> bytes:
    """Rows of numbers (N, k) as delimited text lines, without one Python
    call per number when the precision is a number of decimals: this is the
    path a million-row stream takes. ``groups`` gives (columns, precision)
    for consecutive column groups that differ in precision.

    >>> format_lines(np.array([[1.0, -0.5], [0.25, 1e-12]]), 9, ",")
    b'1,-0.5\\n0.25,0\\n'
    >>> format_lines(np.array([[0.5, 1 / 3]]), 3, ",", groups=[(1, None), (1, 3)])
    b'0.5,0.333\\n'
    """
    values = np.asarray(values, dtype=np.float64)
    n, k = values.shape
    if n == 0:
        return b""
    groups = list(groups or [(k, precision)])
    parts, start = [], 0
    for width, decimals in groups:
        slots = _spelled_slots(values[:, start:start + width], decimals, spare=1)
        cells = slots.reshape(n, width, -1)
        cells[:, :, -1] = ord(delimiter)
        parts.append(slots.reshape(n, -1))
        start += width
    rows = np.concatenate(parts, axis=1) if len(parts) > 1 else parts[0]
    rows[:, -1] = ord("\n")  # the last delimiter of each row ends it
    flat = rows.reshape(-1)
    return flat[flat != _ZERO].tobytes()


def _strip_point_zero(text: str) -> str:
    return text[:-2] if text.endswith(".0") else text


def _strip(text: str) -> str:
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    return "0" if text == "-0" else text


def _right_justified(slots: NDArray[np.uint8]) -> NDArray[np.uint8]:
    """Byte slots (n, W) whose non-empty bytes spell one cell each, moved to
    the right end of their slot in order, blanks in front; columns blank in
    every row are dropped."""
    order = np.argsort(slots != _ZERO, axis=1, kind="stable")
    packed = np.take_along_axis(slots, order, axis=1)
    used = np.flatnonzero((packed != _ZERO).any(axis=0))
    packed = packed[:, used[0]:] if used.size else packed[:, :0]
    return np.where(packed == _ZERO, np.uint8(ord(" ")), packed)


def _column_slots(block: Block, j: int, precision: int | None) -> NDArray[np.uint8]:
    columns = getattr(block.values, "columns", None)
    if columns is not None:  # text already as byte slots
        return _right_justified(columns[j].copy())
    if block.kind in ("text", "trailer"):
        texts = [row[j].encode("utf-8") for row in block.values]
    else:
        decimals = block_precision(block, precision)
        slots = _slots(block.values[:, j], decimals)
        if slots is not None:
            return _right_justified(slots)
        texts = [row[0].encode() for row in format_numbers(block.values[:, j:j + 1], decimals)]
    width = max((len(t) for t in texts), default=0)
    return np.frombuffer(b"".join(t.rjust(width) for t in texts), dtype=np.uint8).reshape(len(texts), width)


class AlignedColumns:
    """Rows as right-aligned columns for a terminal, rendered without a
    Python call per number: a stream shows each block as it comes, in
    columns whose widths the first block sets and later blocks only widen.
    No number is ever cut; a line wider than the terminal wraps."""

    GAP = b"  "

    def __init__(self, names: Sequence[str], *, bold: bool):
        self.names = list(names)
        self.bold = bold
        self.widths = [len(n) for n in self.names]
        self.header_written = False

    def render(self, blocks: Sequence[Block], precision: int | None) -> bytes:
        trailer = blocks[-1] if blocks and blocks[-1].kind == "trailer" else None
        if trailer is not None:  # its own line under each row (COLMAP's POINTS2D), as in the file
            with_header = not self.header_written
            body = self.render(blocks[:-1], precision)
            head, rows = body.split(b"\n", 1) if with_header else (None, body)
            joined = b"".join(line + b"\n" + extra[0].encode("utf-8") + b"\n"
                              for line, extra in zip(rows.split(b"\n")[:-1], trailer.values))
            return (head + b"\n" if head is not None else b"") + joined
        columns = [_column_slots(b, j, precision) for b in blocks for j in range(len(b.names))]
        if columns:
            self.widths = [max(w, c.shape[1]) for w, c in zip(self.widths, columns)]
        n = len(columns[0]) if columns else 0
        head = b""
        if not self.header_written:
            self.header_written = True
            line = self.GAP.join(name.encode().rjust(w) for name, w in zip(self.names, self.widths))
            head = (b"\x1b[1m" + line + b"\x1b[0m" if self.bold else line) + b"\n"
        if n == 0:
            return head
        parts = []
        for i, (c, w) in enumerate(zip(columns, self.widths)):
            if i:
                parts.append(np.full((n, len(self.GAP)), ord(" "), dtype=np.uint8))
            if c.shape[1] < w:
                parts.append(np.full((n, w - c.shape[1]), ord(" "), dtype=np.uint8))
            parts.append(c)
        parts.append(np.full((n, 1), ord("\n"), dtype=np.uint8))
        return head + np.concatenate(parts, axis=1).tobytes()


def quote(field: str, delimiter: str) -> str:
    """A text field as RFC 4180 writes it: in double quotes when it holds
    the delimiter, a quote or a line break.

    >>> quote("Shot 1, take 2", ","), quote("tip", ",")
    ('"Shot 1, take 2"', 'tip')
    """
    if delimiter in field or '"' in field or "\n" in field or (delimiter == " " and "\t" in field):
        return '"' + field.replace('"', '""') + '"'
    return field


def slot_lines(blocks: Sequence[Block], precision: int | None, delimiter: str) -> bytes | None:
    """Rows whose text columns are byte slots (the fast path's
    :class:`~quatcli.io.rows.TextSlots`) and whose other columns are
    numbers, rendered without a Python call per row: every cell a
    zero-padded slot, a delimiter slot after each, the empty bytes dropped.
    None when some block cannot go this way (text as strings, huge values)."""
    n = len(blocks[0]) if blocks else 0
    sep = np.uint8(ord(delimiter))
    parts = []
    for b in blocks:
        if b.kind == "text":
            columns = getattr(b.values, "columns", None)
            if columns is None:
                return None
            for col in columns:
                parts += [col, np.full((n, 1), sep)]
        elif b.kind == "trailer":
            return None
        else:
            width = b.values.shape[1]
            slots = _spelled_slots(b.values, block_precision(b, precision), spare=1)
            cells = slots.reshape(n, width, -1)
            cells[:, :, -1] = sep
            parts.append(cells.reshape(n, -1))
    rows = np.concatenate(parts, axis=1)
    rows[:, -1] = ord("\n")
    flat = rows.reshape(-1)
    return flat[flat != _ZERO].tobytes()


def delimited_lines(blocks: Sequence[Block], precision: int | None, delimiter: str) -> list[str]:
    """Rows as delimited text, text fields quoted where they need it; a
    trailer block's text goes on its own line after its row, as it came.
    Numeric blocks are spelled a block at a time (:func:`format_lines`),
    so a row costs one join, not a Python call per number."""
    trailer = bool(blocks) and blocks[-1].kind == "trailer"
    body = blocks[:-1] if trailer else blocks
    segments = []
    for b in body:
        if b.kind == "text":
            segments.append([delimiter.join(quote(c, delimiter) for c in row) for row in b.values])
        elif len(b):
            groups = [(b.values.shape[1], block_precision(b, precision))]
            spelled = format_lines(b.values, precision, delimiter, groups=groups)
            segments.append(spelled.decode("ascii").split("\n")[:-1])
    lines = [delimiter.join(parts) for parts in zip(*segments)] if segments else []
    if trailer:
        lines = [f"{line}\n{extra[0]}" for line, extra in zip(lines, blocks[-1].values)]
    return lines


def cells(blocks: Sequence[Block], precision: int | None) -> list[list[str]]:
    """Every row of the result as strings, blocks side by side."""
    parts = [block_texts(b, precision) for b in blocks]
    n = len(blocks[0]) if blocks else 0
    return [sum((p[i] for p in parts), []) for i in range(n)]


def header(blocks: Sequence[Block]) -> list[str]:
    return [name for b in blocks for name in b.names]


def write_delimited(out, blocks: Sequence[Block], precision: int | None, *, delimiter: str, with_header: bool) -> None:
    if with_header:
        out.write(delimiter.join(quote(n, delimiter) for n in header(blocks)) + "\n")
    for line in delimited_lines(blocks, precision, delimiter):
        out.write(line + "\n")


def json_objects(blocks: Sequence[Block], precision: int | None) -> list[str]:
    """One JSON object per row (as text, numbers formatted like the CSV's)."""
    rendered = [block_texts(b, precision) for b in blocks]
    objects = []
    for i in range(len(blocks[0]) if blocks else 0):
        parts = []
        for block, texts in zip(blocks, rendered):
            row = texts[i]
            parts.extend(_json_members(block, row))
        objects.append("{" + ", ".join(parts) + "}")
    return objects


def _json_members(block: Block, row: list[str]) -> list[str]:
    import json  # only JSON output needs it: kept off the start-up path
    numbers = "[" + ", ".join(row) + "]"
    if block.kind == "quat":
        return [f'"quat": {numbers}']
    if block.kind == "matrix":
        return ['"matrix": [' + ", ".join("[" + ", ".join(row[r * 3:r * 3 + 3]) + "]" for r in range(3)) + "]"]
    if block.kind == "axis-angle":
        return [f'"axis_angle": {{"axis": [{", ".join(row[:3])}], "angle": {row[3]}}}']
    if block.kind == "rotvec":
        return [f'"rotvec": {numbers}']
    if block.kind == "euler":
        # JSON names the sequence beside the angles: they go in its order.
        angles = "[" + ", ".join(row[i] for i in np.argsort(block.order)) + "]" if block.order else numbers
        return [f'"euler": {{"seq": {json.dumps(block.seq)}, "angles": {angles}}}']
    if block.kind == "points":
        return [f'"point": {numbers}']
    if block.kind == "text":
        return [f"{json.dumps(name)}: {json_value(value)}" for name, value in zip(block.names, row)]
    if block.kind == "trailer":
        return [f"{json.dumps(name)}: {json.dumps(value)}" for name, value in zip(block.names, row)]
    if block.kind == "seq":
        return [f'"seq": {json.dumps(row[0])}']
    # time, t and any other plain numeric columns: one number under each name
    return [f"{json.dumps(name)}: {value}" for name, value in zip(block.names, row)]


_JSON_NUMBER = re.compile(r"-?(0|[1-9]\d*)(\.\d+)?([eE][-+]?\d+)?")
_ZERO_PADDED = re.compile(r"[-+]?0\d")


def json_value(text: str) -> str:
    """A passed-through field in JSON (SPEC §5): a number as a JSON number,
    as written when it is one already ("0.5", "1e-3"), else through float
    ("+.5" → 0.5, "1." → 1.0); anything else, and zero-padded codes such as
    "007" (an id, not the number 7), as a string.

    >>> json_value("1.5"), json_value("+.5"), json_value("007"), json_value("tip"), json_value("nan")
    ('1.5', '0.5', '"007"', '"tip"', '"nan"')
    """
    import json

    if _JSON_NUMBER.fullmatch(text):
        return text
    if _ZERO_PADDED.match(text):
        return json.dumps(text)
    try:
        value = float(text)
    except ValueError:
        return json.dumps(text)
    return repr(value) if np.isfinite(value) else json.dumps(text)


def write(out, blocks: Sequence[Block], fmt: str, precision: int | None, *, with_header: bool) -> None:
    """Write a result in one of the non-table formats."""
    if fmt == "csv":
        write_delimited(out, blocks, precision, delimiter=",", with_header=with_header)
    elif fmt == "tsv":
        write_delimited(out, blocks, precision, delimiter="\t", with_header=with_header)
    elif fmt == "plain":
        write_delimited(out, blocks, precision, delimiter=" ", with_header=False)
    elif fmt == "json":
        objects = json_objects(blocks, precision)
        out.write("[\n" + ",\n".join("  " + o for o in objects) + "\n]\n" if objects else "[]\n")
    elif fmt == "jsonl":
        for o in json_objects(blocks, precision):
            out.write(o + "\n")
    else:
        raise ValueError(f"unknown format {fmt!r}")
