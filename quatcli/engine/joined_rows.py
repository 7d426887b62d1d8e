"""Rows of several chunks held as one: their blocks joined one after
another, and rows taken from them in any order (a row may come twice), for
the commands that read rows whole before pairing them."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..io.rows import TextSlots
from ..io.table import Block


def joined_text(parts: list) -> object:
    """One text block of several chunks, one after another: as bytes
    (TextSlots) when any part is, the others turned to bytes too (a
    first chunk read row by row beside fast-path ones), never split into a
    Python string a cell."""
    if not any(isinstance(p, TextSlots) for p in parts):
        return [row for p in parts for row in p]
    return TextSlots.joined([p if isinstance(p, TextSlots) else _slots(p) for p in parts])


def _slots(rows: list[list[str]]) -> TextSlots:
    width = len(rows[0]) if rows else 0
    columns = []
    for j in range(width):
        cells = np.array([r[j].encode("utf-8", "surrogateescape") for r in rows], dtype=bytes)
        columns.append(cells.view(np.uint8).reshape(len(rows), cells.dtype.itemsize))
    return TextSlots(columns)


def row_keys(blocks: list[Block], name: str) -> np.ndarray:
    """The key column ``name`` (as the header writes it) of joined blocks, as bytes."""
    from .association import keys_of

    block = next(b for b in blocks if b.kind == "text" and name in b.names)
    j = block.names.index(name)
    if isinstance(block.values, TextSlots):
        return keys_of(block.values.columns[j])
    return keys_of([row[j:j + 1] for row in block.values])


def joined(results) -> list[Block]:
    """The blocks of several chunks' results, one after another."""
    parts = [r.blocks for r in results if r.rows]
    out = []
    for column in zip(*parts):
        values = [b.values for b in column]
        if all(isinstance(v, np.ndarray) for v in values):
            joined_values = np.concatenate(values)
        else:
            joined_values = joined_text(values)
        out.append(replace(column[0], values=joined_values))
    return out


def taken(blocks: list[Block], rows: np.ndarray) -> list[Block]:
    """Rows of joined blocks, in the order given (a row may come twice)."""
    def pick(values):
        if isinstance(values, np.ndarray):
            return values[rows]
        if isinstance(values, TextSlots):
            return values.take(rows)
        return [values[i] for i in rows]
    return [replace(b, values=pick(b.values)) for b in blocks]
