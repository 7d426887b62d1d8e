"""JSON lines out in the input's shape (SPEC §18) a chunk at a time without
a Python object per row: every row of a stream nests its names the same way
(:func:`.jsonshape.nest` looks at names, never at values), so the first
row's text with a slot for each value is every row's. The numbers are
spelled into byte slots (:func:`quatcli.io.numbers.spelled_slots`), the
text columns encoded a column at a time, and the rows put together as one
byte array, as :func:`quatcli.io.table.slot_lines` does for CSV.

The bytes are those of :class:`.jsonshape.ShapeWriter` writing each row's
object; a chunk whose cells this path cannot vouch for returns None and is
written row by row.
"""

from __future__ import annotations

import re
from json.encoder import encode_basestring_ascii

import numpy as np

from ..numbers import number_slots, spelled_slots
from ..table import block_precision, json_value

#: False: every row through its object (the tests' reference).
FAST = True

_MARK = re.compile("\x00([0-9]+)\x00")
#: A column of cells, each a JSON number as JSON writes it (json_value keeps these as they are).
_NUMBERS = re.compile(r"(?:-?(?:0|[1-9][0-9]*)(?:\.[0-9]+)?(?:[eE][-+]?[0-9]+)?\n)*")


def marks(n: int) -> list[str]:
    """Stand-ins for ``n`` values, whose places in a row's text are the slots."""
    return [f"\x00{i}\x00" for i in range(n)]


class LineTemplate:
    """One row's JSON text (``text``, made of :func:`marks`) as constant
    bytes around a slot per name, in
    the order the slots come (``order``), or ``usable`` False when some
    name's value is not in the text exactly once."""

    def __init__(self, text: str, names: list[str]):
        parts = _MARK.split(text)
        self.order = [int(i) for i in parts[1::2]]
        self.constants = [np.frombuffer(p.encode("ascii", "backslashreplace"), dtype=np.uint8) for p in parts[0::2]]
        self.usable = sorted(self.order) == list(range(len(names))) and text.isascii() and "\x00" not in \
            "".join(parts[0::2])
        self.names = names

    def render(self, blocks, precision: int | None, strings: set[str]) -> bytes | None:
        """The rows of ``blocks`` as JSON lines, or None."""
        if not self.usable or not FAST:
            return None
        n = len(blocks[0])
        cells: list[np.ndarray] = []
        for block in blocks:
            if block.kind in ("text", "trailer"):
                slots = getattr(block.values, "columns", None)  # the byte path's TextSlots
                for j, name in enumerate(block.names):
                    string = block.kind == "trailer" or name in strings
                    spliced = _slot_literals(slots[j], string) if slots is not None else None
                    if spliced is not None:
                        cells.append(spliced)
                        continue
                    column = [row[j] for row in block.values]
                    cells.append(_packed(list(map(encode_basestring_ascii, column)) if string else _values(column)))
            elif len(block.names):
                if not isinstance(block.values, np.ndarray) or block.values.shape[1:] != (len(block.names),):
                    return None
                width = block.values.shape[1]
                decimals = block_precision(block, precision)
                # The decimals path spells finite numbers only, each a JSON number; anything
                # else (repr, exponent forms) is checked.
                slots = number_slots(block.values, decimals)
                if slots is None:
                    slots = spelled_slots(block.values, decimals)
                    if not _all_numbers(slots):
                        return None
                slots = slots.reshape(n, width, -1)
                cells += [slots[:, j, :] for j in range(width)]
        if len(cells) != len(self.names):
            return None
        parts = []
        for k, constant in enumerate(self.constants):
            parts.append(np.broadcast_to(constant, (n, len(constant))))
            if k < len(self.order):
                parts.append(cells[self.order[k]])
        parts.append(np.full((n, 1), ord("\n"), dtype=np.uint8))
        flat = np.concatenate(parts, axis=1).reshape(-1)
        return flat[flat != 0].tobytes()


def _slot_literals(slots: np.ndarray, string: bool) -> np.ndarray | None:
    """A passed-through column's byte slots as JSON literals, as
    encode_basestring_ascii (a string) or json_value (a number) spells each
    cell, without a Python string per cell: a string of printable ASCII with
    no quote or backslash in quotes, a JSON number as it is; None for any
    other column (it goes cell by cell)."""
    if not string:
        from .jsonbytes import json_numbers

        return slots if json_numbers(slots)[0] else None
    if np.any(((slots < 32) & (slots != 0)) | (slots > 126) | (slots == 34) | (slots == 92)):
        return None  # TextSlots hold no NUL (it pads them)
    # Slots pad with 0, which the rendering drops: the closing quote may stand last.
    out = np.zeros((len(slots), slots.shape[1] + 2), dtype=np.uint8)
    out[:, 0] = out[:, -1] = ord('"')
    out[:, 1:-1] = slots
    return out


def _values(column: list[str]) -> list[str]:
    """json_value of each passed-through text: numbers that are JSON
    numbers already (a whole column at once), else cell by cell."""
    if _NUMBERS.fullmatch("\n".join(column) + "\n"):
        return column
    return list(map(json_value, column))


def _packed(literals: list[str]) -> np.ndarray:
    """JSON literals (ASCII: strings escaped, numbers) as (n, W) byte slots."""
    return np.array(literals, dtype="S").view(np.uint8).reshape(len(literals), -1)


def _all_numbers(slots: np.ndarray) -> bool:
    """Whether every slot spells a JSON number, as json_value keeps it. The
    formatter writes digits, a sign, a point and an exponent only, a digit
    or a sign first and a digit last (never ``nan``, ``inf`` nor ``.5``):
    that is checked on the bytes, vectorised."""
    if not slots.size:
        return True
    allowed = np.zeros(256, dtype=bool)
    allowed[list(b"0123456789-+.e")] = allowed[0] = True
    spelled = slots != 0  # a slot's bytes, with gaps of 0 between its parts
    if not allowed[slots].all() or not spelled.any(axis=1).all():
        return False
    rows = np.arange(len(slots))
    first = slots[rows, np.argmax(spelled, axis=1)]
    last = slots[rows, slots.shape[1] - 1 - np.argmax(spelled[:, ::-1], axis=1)]
    return bool(np.isin(first, list(b"-0123456789")).all() and ((last >= 48) & (last <= 57)).all())
