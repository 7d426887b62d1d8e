"""Rows on a terminal (SPEC §5, §14): right-aligned columns that fit the
terminal's width, or one record per row where they would not; and, for
``--to all``, a panel per row for the first rows.

Everything here renders bytes without a Python call per number, so a
stream on a terminal costs about what it costs piped.
"""

from __future__ import annotations

import shutil
import sys
from collections.abc import Sequence
from dataclasses import replace

import numpy as np
from numpy.typing import NDArray

from .lines import BYTES_WRITTEN
from .numbers import format_numbers, number_slots, right_justified
from .table import Block, block_precision

#: ``--to all`` on rows shows this many rows as panels, then a table (SPEC §14).
PANEL_ROWS = 20

#: A table waits for this many rows before it fixes its layout (unless each
#: line must show as it comes): the reader hands on the first row or two on
#: their own, too few to tell whether the columns will fit the terminal.
HOLD_ROWS = 64

BOLD, PLAIN = b"\x1b[1m", b"\x1b[0m"


def terminal_width() -> int | None:
    """The terminal's columns (``COLUMNS`` wins, as for every tool), or
    None: a table asked for into a pipe has no width to fit."""
    if not sys.stdout.isatty():
        return None
    return shutil.get_terminal_size((80, 24)).columns


def column_slots(block: Block, j: int, precision: int | None) -> NDArray[np.uint8]:
    """Column ``j`` of ``block`` as right-justified byte cells, (n, width)."""
    columns = getattr(block.values, "columns", None)
    if columns is not None:  # text already as byte slots
        return right_justified(columns[j].copy())
    if block.kind in ("text", "trailer"):
        texts = [row[j].encode("utf-8", BYTES_WRITTEN) for row in block.values]
    else:
        decimals = block_precision(block, precision)
        slots = number_slots(block.values[:, j], decimals)
        if slots is not None:
            return right_justified(slots)
        texts = [row[0].encode("utf-8", BYTES_WRITTEN) for row in format_numbers(block.values[:, j:j + 1], decimals)]
    width = max((len(t) for t in texts), default=0)
    return np.frombuffer(b"".join(t.rjust(width) for t in texts), dtype=np.uint8).reshape(len(texts), width)


def _spaces(n: int, width: int) -> NDArray[np.uint8]:
    return np.full((n, width), ord(" "), dtype=np.uint8)


class AlignedColumns:
    """Rows as right-aligned columns for a terminal: a stream shows each
    block as it comes, in columns whose widths the first block sets and
    later blocks only widen. No number is ever cut: where the columns are
    wider than the terminal (``width``), each row is shown as a record of
    name and value lines instead, from then on."""

    GAP = b"  "

    def __init__(self, names: Sequence[str], *, bold: bool, width: int | None = None):
        self.names = list(names)
        self.bold = bold
        self.width = width if width is not None else terminal_width()
        self.widths = [len(n) for n in self.names]
        self.header_written = False
        self.records = False
        self.rows_written = 0
        #: Blocks rendered to cells but not yet shown: (columns, rows, trailer lines).
        self.pending: list[tuple[list[NDArray[np.uint8]], int, list[bytes] | None]] = []

    def render(self, blocks: Sequence[Block], precision: int | None, *, hold: bool = False) -> bytes:
        """The text of ``blocks``, with any held before them; with ``hold``,
        nothing until :data:`HOLD_ROWS` rows have come (see :meth:`flush`)."""
        trailer = blocks[-1] if blocks and blocks[-1].kind == "trailer" else None
        body = blocks[:-1] if trailer is not None else blocks
        columns = [column_slots(b, j, precision) for b in body for j in range(len(b.names))]
        if columns:
            extra = None if trailer is None else [row[0].encode("utf-8", BYTES_WRITTEN) for row in trailer.values]
            self.pending.append((columns, len(columns[0]), extra))
        if hold and not self.header_written and not self.records \
                and sum(n for _, n, _ in self.pending) < HOLD_ROWS:
            return b""
        return self.flush()

    def flush(self) -> bytes:
        """Everything held, in columns as wide as all of it needs, or as
        records where those would not fit the terminal (and from then on);
        the header at least, once."""
        for columns, _, _ in self.pending:
            self.widths = [max(w, c.shape[1]) for w, c in zip(self.widths, columns)]
        if self.width is not None and len(self.names) > 1 \
                and sum(self.widths) + len(self.GAP) * (len(self.widths) - 1) > self.width:
            self.records = True
        text = b"" if self.records else self._header()
        for columns, n, extra in self.pending:
            text += self._records(columns, n, extra) if self.records else self._lines(columns, n, extra)
            self.rows_written += n
        self.pending = []
        return text

    def _header(self) -> bytes:
        if self.header_written:
            return b""
        self.header_written = True
        line = self.GAP.join(name.encode("utf-8", BYTES_WRITTEN).rjust(w) for name, w in zip(self.names, self.widths))
        return (BOLD + line + PLAIN if self.bold else line) + b"\n"

    def _lines(self, columns: list[NDArray[np.uint8]], n: int, extra: list[bytes] | None) -> bytes:
        if n == 0:
            return b""
        parts = []
        for i, (c, w) in enumerate(zip(columns, self.widths)):
            if i:
                parts.append(_spaces(n, len(self.GAP)))
            if c.shape[1] < w:
                parts.append(_spaces(n, w - c.shape[1]))
            parts.append(c)
        parts.append(np.full((n, 1), ord("\n"), dtype=np.uint8))
        rows = np.concatenate(parts, axis=1)
        if extra is None:
            return rows.tobytes()
        # A trailer (COLMAP's POINTS2D) goes on its own line under its row, as in the file.
        return b"".join(line.tobytes() + text + b"\n" for line, text in zip(rows, extra))

    def _records(self, columns: list[NDArray[np.uint8]], n: int, extra: list[bytes] | None) -> bytes:
        """Each row as ``-[ row N ]-`` and one ``name  value`` line per column
        (as psql's expanded display), numbered across the whole stream."""
        if n == 0:
            return b""
        label = max(len(name) for name in self.names)
        value = max(c.shape[1] for c in columns)
        lines = []
        for name, c in zip(self.names, columns):
            tag = name.encode("utf-8", BYTES_WRITTEN).ljust(label) + self.GAP
            tag = BOLD + tag + PLAIN if self.bold else tag
            tags = np.frombuffer(tag, dtype=np.uint8)[None, :].repeat(n, axis=0)
            lines += [tags, _spaces(n, value - c.shape[1]), c, np.full((n, 1), ord("\n"), dtype=np.uint8)]
        bodies = np.concatenate(lines, axis=1)
        rule = label + len(self.GAP) + value
        titles = [f"-[ row {self.rows_written + i + 1} ]".ljust(rule, "-").encode() + b"\n" for i in range(n)]
        tails = extra if extra is not None else [b""] * n
        return b"".join(t + body.tobytes() + (e + b"\n" if e else b"") for t, body, e in zip(titles, bodies, tails))


def first_rows(block: Block, start: int, stop: int) -> Block:
    """Rows start:stop of a block, whatever holds its values."""
    values = block.values
    part = values.take(np.arange(start, min(stop, len(values)))) if hasattr(values, "take") and \
        not isinstance(values, np.ndarray) else values[start:stop]
    return replace(block, values=part)


def panel_sections(blocks: Sequence[Block], precision: int | None) -> list[list[tuple[str, str]]]:
    """Each row's (label, text) lines for a panel: a representation on one
    line of name=value pairs, as ``--to all`` shows arguments; every other
    column on a line of its own."""
    from .table import block_texts

    n = len(blocks[0]) if blocks else 0
    rows: list[list[tuple[str, str]]] = [[] for _ in range(n)]
    for b in blocks:
        texts = block_texts(b, precision)
        if b.kind in ("quat", "matrix", "axis-angle", "rotvec", "euler", "pose"):
            label = (b.group + " " if b.group else "") + (f"euler {b.seq}" if b.kind == "euler" else b.kind)
            for i in range(n):
                rows[i].append((label, "  ".join(f"{name}={v}" for name, v in zip(b.names, texts[i]))))
        else:
            for i in range(n):
                rows[i] += list(zip(b.names, texts[i]))
    return rows
