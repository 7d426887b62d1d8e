"""--where COLUMN=VALUE (SPEC §17): the stream's rows whose text in a
column is (or, with ``!=``, is not) VALUE, as written. It filters the rows
a command reads from its stream, never FILE, and a row left out is neither
bad nor skipped: it is not the command's.

The test runs on a chunk's text as the block parser left it, one (n, W)
byte array a column, so a million rows cost a few array compares, not a
million Python strings."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..core import names as _names
from ..io.lines import BYTES_KEPT, StreamError
from ..io.rows import Chunk, TextSlots

#: What separates a ROS name's parts: ``field.transforms0.child_frame_id``.
_SEPARATORS = "./:"


@dataclass(frozen=True)
class Condition:
    """One ``COLUMN=VALUE`` or ``COLUMN!=VALUE``, as given."""

    column: str
    value: str
    equal: bool

    @property
    def text(self) -> str:
        return f"{self.column}{'=' if self.equal else '!='}{self.value}"


def parse_conditions(items: tuple[str, ...] | list[str]) -> list[Condition]:
    """The --where options as conditions; one with no ``=`` is bad usage."""
    out = []
    for item in items:
        cut = item.find("=")
        if cut <= 0 or (cut == 1 and item[0] == "!"):
            raise StreamError(f"--where: expected COLUMN=VALUE or COLUMN!=VALUE, found {item!r}", usage=True)
        equal = item[cut - 1] != "!"
        column = item[:cut - (0 if equal else 1)].strip()
        out.append(Condition(column, item[cut + 1:], equal))
    return out


def find_column(name: str, header: list[str] | None, n_fields: int) -> int:
    """A column as --columns names it (a name, its normalised key, a
    1-based index), or by a unique suffix after a separator: ``child_frame_id``
    finds ``field.transforms0.child_frame_id``."""
    if name.isdigit():
        i = int(name) - 1
        if not 0 <= i < n_fields:
            raise StreamError(f"--where: column {name} does not exist, the rows have {n_fields}", usage=True)
        return i
    if not header:
        raise StreamError(f"--where: no column named {name!r} (the input has no header; give its 1-based index)",
                          usage=True)
    if name in header:
        return header.index(name)
    keys = [_names.key(h) for h in header]
    if _names.key(name) in keys:
        return keys.index(_names.key(name))
    ends = [i for i, h in enumerate(header)
            if len(h) > len(name) and h.endswith(name) and h[-len(name) - 1] in _SEPARATORS]
    if len(ends) == 1:
        return ends[0]
    if ends:
        raise StreamError(f"--where: {name!r} ends several columns ({', '.join(header[i] for i in ends)}): "
                          "give the whole name", usage=True)
    raise StreamError(f"--where: no column named {name!r} (the header has {', '.join(header)})", usage=True)


@dataclass
class RowFilter:
    """Conditions bound to a layout: each one's place among the rows'
    passed-through text (``slots``), all of which must hold; and the
    (parent, child) frame columns an inverse swaps (``swaps``)."""

    conditions: list[Condition]
    slots: list[int]
    names: list[str]
    swaps: list[tuple[int, int]] = field(default_factory=list)

    def explain(self) -> str:
        return " and ".join(f"{n}{'=' if c.equal else '!='}{c.value}" for c, n in zip(self.conditions, self.names))

    def keep(self, text, n: int) -> np.ndarray:
        """Which of ``n`` rows hold, from their passthrough text (the block
        parser's :class:`TextSlots`, or lists of strings)."""
        keep = np.ones(n, dtype=bool)
        for cond, slot in zip(self.conditions, self.slots):
            if isinstance(text, TextSlots):
                keep &= _equal_bytes(text.columns[slot], cond.value.encode("utf-8", BYTES_KEPT)) == cond.equal
            else:
                keep &= np.fromiter(((row[slot] == cond.value) == cond.equal for row in text), bool, n)
        return keep

    def apply(self, chunk: Chunk) -> Chunk:
        """The chunk's rows that hold, their frames swapped when the plan
        inverts them; bad rows stay (they are reported, whatever their text)."""
        n = len(chunk.lines)
        if not n or chunk.text is None:
            return chunk
        return self._swap(self._filter(chunk, n)) if self.swaps else self._filter(chunk, n)

    def _swap(self, chunk: Chunk) -> Chunk:
        if isinstance(chunk.text, TextSlots):
            columns = list(chunk.text.columns)
            for a, b in self.swaps:
                columns[a], columns[b] = columns[b], columns[a]
            return Chunk(chunk.lines, chunk.values, chunk.errors, TextSlots(columns))
        rows = []
        for row in chunk.text:
            row = list(row)
            for a, b in self.swaps:
                row[a], row[b] = row[b], row[a]
            rows.append(row)
        return Chunk(chunk.lines, chunk.values, chunk.errors, rows)

    def _filter(self, chunk: Chunk, n: int) -> Chunk:
        if not self.conditions:
            return chunk
        keep = self.keep(chunk.text, n)
        if chunk.errors:
            keep[list(chunk.errors)] = True
        if keep.all():
            return chunk
        rows = np.flatnonzero(keep)
        new_index = np.full(n, -1)
        new_index[rows] = np.arange(len(rows))
        text = chunk.text.take(rows) if isinstance(chunk.text, TextSlots) else [chunk.text[i] for i in rows]
        errors = {int(new_index[r]): message for r, message in chunk.errors.items()}
        return Chunk(chunk.lines[rows], chunk.values[rows], errors, text)


def _equal_bytes(cells: np.ndarray, value: bytes) -> np.ndarray:
    """Which cells of an (n, W) zero-padded byte array hold exactly ``value``."""
    width = cells.shape[1]
    if len(value) > width:
        return np.zeros(len(cells), dtype=bool)
    want = np.zeros(width, dtype=np.uint8)
    want[:len(value)] = np.frombuffer(value, dtype=np.uint8)
    return (cells == want).all(axis=1)


def bind(conditions: list[Condition], layout, *, inverts: bool = False) -> RowFilter | None:
    """The conditions placed among ``layout``'s passed-through columns; a
    column the command reads as numbers is bad usage (its text is gone).
    ``inverts``: the rows' poses are inverted, so each transform's
    ``frame_id`` and ``child_frame_id`` swap (SPEC §17)."""
    from .frame_columns import swapped_pairs

    names_of = [layout.header[c] for c in layout.passthrough] if layout.header else []
    swaps = swapped_pairs(names_of) if inverts else []
    if not conditions and not swaps:
        return None
    slots, names = [], []
    for cond in conditions:
        column = find_column(cond.column, layout.header, layout.n_fields)
        if column not in layout.passthrough:
            raise StreamError(f"--where: {layout.column_name(column)} is read as numbers (the rotation, position "
                              "or time); --where compares a text column, as written", usage=True)
        slots.append(layout.passthrough.index(column))
        names.append(layout.header[column] if layout.header else f"column{column + 1}")
    return RowFilter(conditions, slots, names, swaps)


def inverts(plan) -> bool:
    """Whether a plan inverts each row (its frames then swap)."""
    from .plan import Inverse

    return plan is not None and any(isinstance(step, Inverse) for step in plan.steps)


def parse_kept(raw, layout) -> Chunk:
    """A raw block parsed, then the rows --where keeps (all of them without one)."""
    from ..io.fastparse import parse

    # A reader's block that parses itself (JSON lines as columns), else the text's parse.
    chunk = raw.parse(layout) if hasattr(raw, "parse") else parse(raw, layout)
    return chunk if layout.where is None else layout.where.apply(chunk)
