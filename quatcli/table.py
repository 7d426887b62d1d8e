"""Output: number formatting and the plain-text formats (csv, tsv, plain,
json, jsonl). Tables on a terminal are in :mod:`quatcli.render`.

A result is a list of :class:`Block` s side by side, one per representation
(or time, or points, or passed-through input columns), all with the same
number of rows.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from .quaternion import FloatArray

FORMATS = ("table", "csv", "tsv", "json", "jsonl", "plain")
DEFAULT_DECIMALS = 9


@dataclass
class Block:
    """Columns of one kind: ``kind`` is a representation, ``"time"``, ``"t"``,
    ``"points"``, ``"seq"`` or ``"text"`` (passed-through input, kept as
    strings); ``names`` its column names; ``values`` an (N, k) float array,
    or for text an (N, k) list of strings."""

    kind: str
    names: list[str]
    values: FloatArray | list[list[str]]
    seq: str | None = None
    json_names: list[str] = field(default_factory=list)

    def __len__(self) -> int:
        return len(self.values)


def format_numbers(values: FloatArray, precision: int | None) -> list[list[str]]:
    """Numbers as text: ``precision`` decimals with trailing zeros stripped
    (``None`` means the shortest string that round-trips the float64), never
    ``-0``, never ``1e-17`` noise.

    >>> format_numbers(np.array([[0.70710678118654757, -1e-17, 90.0, 1.5e-12]]), 9)
    [['0.707106781', '0', '90', '0']]
    >>> format_numbers(np.array([[0.1, -0.0, 90.0]]), None)
    [['0.1', '0', '90']]
    """
    values = np.asarray(values, dtype=np.float64)
    if precision is None:
        # repr is the shortest round-trip form; + 0.0 turns −0.0 into 0.0.
        return [[_strip_point_zero(repr(v + 0.0)) for v in row] for row in values.tolist()]
    rounded = np.round(values, precision) + 0.0  # the + 0.0 drops the sign of −0
    spec = f".{precision}f"
    return [[_strip(format(v, spec)) for v in row] for row in rounded.tolist()]


def _strip_point_zero(text: str) -> str:
    return text[:-2] if text.endswith(".0") else text


def _strip(text: str) -> str:
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    return "0" if text == "-0" else text


def cells(blocks: Sequence[Block], precision: int | None) -> list[list[str]]:
    """Every row of the result as strings, blocks side by side."""
    parts = [b.values if b.kind == "text" else format_numbers(b.values, precision) for b in blocks]
    n = len(blocks[0]) if blocks else 0
    return [sum((p[i] for p in parts), []) for i in range(n)]


def header(blocks: Sequence[Block]) -> list[str]:
    return [name for b in blocks for name in b.names]


def write_delimited(out, blocks: Sequence[Block], precision: int | None, *, delimiter: str, with_header: bool) -> None:
    if with_header:
        out.write(delimiter.join(header(blocks)) + "\n")
    for row in cells(blocks, precision):
        out.write(delimiter.join(row) + "\n")


def json_objects(blocks: Sequence[Block], precision: int | None) -> list[str]:
    """One JSON object per row (as text, numbers formatted like the CSV's)."""
    rendered = [b.values if b.kind == "text" else format_numbers(b.values, precision) for b in blocks]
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
        return [f'"euler": {{"seq": {json.dumps(block.seq)}, "angles": {numbers}}}']
    if block.kind == "points":
        return [f'"point": {numbers}']
    if block.kind == "text":
        return [f"{json.dumps(name)}: {json.dumps(value)}" for name, value in zip(block.names, row)]
    if block.kind == "seq":
        return [f'"seq": {json.dumps(row[0])}']
    # time, t and any other plain numeric columns: one number under each name
    return [f"{json.dumps(name)}: {value}" for name, value in zip(block.names, row)]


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
