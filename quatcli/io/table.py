"""Output: number formatting and the plain-text formats (csv, tsv, plain,
json, jsonl). Tables on a terminal are in :mod:`quatcli.io.terminal` and :mod:`quatcli.io.render`.

A result is a list of :class:`Block` s side by side, one per representation
(or time, or points, or passed-through input columns), all with the same
number of rows.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..core.quaternion import FloatArray
from .numbers import ZERO, delimited_cells, format_lines, format_numbers, time_decimals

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
    #: The input column this block stands in place of (None: where the
    #: command's columns go); see :meth:`quatcli.io.layout.Layout.arrange`.
    anchor: int | None = None
    #: The rotation group it belongs to (``Chest``): JSON nests its keys
    #: under that name, so two groups' ``quat`` never share a key.
    group: str = ""

    def __len__(self) -> int:
        return len(self.values)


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
    separators = [sep] + ([ord("\t")] if delimiter == " " else [])
    parts = []
    for b in blocks:
        if b.kind == "text":
            columns = getattr(b.values, "columns", None)
            if columns is None:
                return None  # text as strings
            for col in columns:
                raw = col.tobytes()  # once: each search of it is a byte scan, each copy a pass
                if b'"' in raw or b"\n" in raw:
                    return None  # a quote or line break to escape
                parts += [_quoted_where_needed(col, separators, raw), np.full((n, 1), sep)]
        elif b.kind == "trailer":
            return None
        else:
            # Turned back (views): the one copy is the concatenation's.
            parts += [cells.T for cells in delimited_cells(b.values, block_precision(b, precision), sep)]
    rows = np.concatenate(parts, axis=1)
    rows[:, -1] = ord("\n")
    flat = rows.reshape(-1)
    return flat[flat != ZERO].tobytes()


def _quoted_where_needed(cells: np.ndarray, separators: list[int], raw: bytes) -> np.ndarray:
    """Byte slots (n, W) with each cell that holds a separator put in
    double quotes, as :func:`quote` writes it (the cells hold no quote: a
    field read from inside quotes); the slots as they are when none does.
    ``raw`` is the slots' bytes."""
    if not any(bytes([s]) in raw for s in separators):
        return cells  # a byte search, not a comparison per byte
    needs = np.isin(cells, separators).any(axis=1)
    out = np.zeros((len(cells), cells.shape[1] + 2), dtype=np.uint8)
    out[:, 1:-1] = cells
    rows = np.flatnonzero(needs)
    out[rows, 0] = ord('"')
    out[rows, np.count_nonzero(cells[rows], axis=1) + 1] = ord('"')
    return out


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
        parts: list[str] = []
        nested: dict[str, list[str]] = {}
        for block, texts in zip(blocks, rendered):
            members = _json_members(block, texts[i])
            if not block.group:
                parts.extend(members)
                continue
            if block.group not in nested:  # one object a group, where its first block stands
                nested[block.group] = []
                parts.append(block.group)
            nested[block.group].extend(members)
        if nested:
            import json

            parts = [f"{json.dumps(p)}: {{{', '.join(nested[p])}}}" if p in nested else p for p in parts]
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
_DECIMAL = re.compile(r"[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?")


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
    # Only a plain ASCII decimal is a number: Python's float() also takes
    # "1_000", "١٢" and " 1 ", which are text as written (SPEC §5).
    if _ZERO_PADDED.match(text) or not _DECIMAL.fullmatch(text):
        return json.dumps(text)
    value = float(text)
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
