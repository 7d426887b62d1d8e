"""Blocks of rows as reader strategies hand them on, and the row-by-row
parse that names every bad row: the accounting of SPEC §4 is written once,
here, whatever format the rows came in."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from ..core.quaternion import FloatArray
from .lines import BYTES_KEPT, LONE_CR, UnclosedQuote, is_data_line, is_number, sheet_hint, split_rows
from .literal import to_number

#: A row that starts with this is no row: the rest is the reason, found by
#: the reader strategy that made it (JSON input that is no object).
ROW_ERROR = "\x00"

if TYPE_CHECKING:
    from .layout import Layout


#: The most rows of a block handed on at once (blocks are about 1 MB, so
#: only very short lines reach it): memory stays flat whatever the input.
CHUNK_ROWS = 65536


@dataclass
class Chunk:
    """Parsed data rows: ``lines`` their 1-based line numbers; ``values``
    (n, len(value_columns)) floats (NaN where ``errors`` has the row);
    ``text`` the passthrough fields per row, when there are any."""

    lines: np.ndarray
    values: FloatArray
    errors: dict[int, str]
    text: list[list[str]] | None


@dataclass
class RawRows:
    """A block of input lines as the reader found them: ``blob`` (complete
    lines, the first numbered ``start``), split into data ``rows`` and their
    line numbers only when the fast path cannot take the block whole."""

    start: int
    blob: bytes | None = None
    rows: list[str] | None = None
    lines: np.ndarray | None = None
    count: int = 0  # lines in the blob
    #: Rows a reader strategy handed on (JSON, COLMAP), which may carry its
    #: own finding as ROW_ERROR + message. A text file's rows never do: a
    #: line of data that starts with NUL is data.
    markers: bool = False

    def split(self) -> RawRows:
        """Decode and split the blob, dropping comments and blank lines."""
        if self.rows is None:
            text = self.blob.decode("utf-8", BYTES_KEPT).split("\n")[:-1]
            kept = [(self.start + i, line.rstrip("\r")) for i, line in enumerate(text)
                    if is_data_line(line)]
            self.lines = np.array([n for n, _ in kept], dtype=np.int64)
            self.rows = [line for _, line in kept]
        return self


class TextSlots:
    """Passed-through columns of a block read on the fast path, as bytes:
    one (n, W) uint8 array a column, each cell's bytes left-aligned and
    padded with 0 (a byte no text line holds), never split into Python
    strings unless asked: ``rows[i]`` gives row i's fields as text."""

    def __init__(self, columns: list[NDArray[np.uint8]]):
        self.columns = columns

    def __len__(self) -> int:
        return len(self.columns[0]) if self.columns else 0

    def __getitem__(self, i: int) -> list[str]:
        return [bytes(col[i][col[i] != 0]).decode("utf-8", BYTES_KEPT) for col in self.columns]

    def __iter__(self):
        return (self[i] for i in range(len(self)))

    @staticmethod
    def cells(codes: NDArray[np.uint8], starts: np.ndarray, ends: np.ndarray) -> NDArray[np.uint8]:
        """One column's slots: the bytes codes[starts[i]:ends[i]] of each
        cell, left-aligned in a row as wide as the widest, padded with 0.
        Each row is one strided copy of the bytes (a window of the widest
        cell's width at the cell's start), then cut to the cell's length."""
        lengths = ends - starts
        width = int(np.max(lengths, initial=0))
        if width == 0:
            return np.zeros((len(starts), 0), dtype=np.uint8)
        if (lengths == width).all() and (starts[1:] == ends[:-1]).all():
            # Cells of one width back to back (a column of stamps, as pyarrow
            # hands it): the bytes are the slots already, forty times faster.
            return codes[starts[0]:ends[-1]].reshape(len(starts), width).copy()
        if len(codes) < int(np.max(starts, initial=0)) + width:
            codes = np.concatenate((codes, np.zeros(width, dtype=np.uint8)))
        windows = np.lib.stride_tricks.sliding_window_view(codes, width)[starts]  # a copy: ours to change
        windows *= np.arange(width) < (ends - starts)[:, None]  # in place: no second (n, width) array
        return windows

    def take(self, rows) -> TextSlots:
        return TextSlots([col[rows] for col in self.columns])

    def select(self, start: int, stop: int) -> TextSlots:
        return TextSlots(self.columns[start:stop])

    @staticmethod
    def joined(parts: list[TextSlots]) -> TextSlots:
        """The rows of several, one after another (each column as wide as
        its widest cell)."""
        columns = []
        for cells in zip(*(p.columns for p in parts)):
            width = max(c.shape[1] for c in cells)
            columns.append(np.concatenate([np.pad(c, ((0, 0), (0, width - c.shape[1]))) for c in cells]))
        return TextSlots(columns)


def parse_rows(rows: list[str], lines: list[int], layout: Layout, *, markers: bool = False) -> Chunk:
    """Split and parse data lines. A row with the wrong number of fields or
    a non-number where a number belongs gets an error naming what was
    expected and what was found; the others are parsed exactly (float).
    Passed-through fields are kept as they were written, white space and
    NUL included (SPEC §5); ``markers``: rows may be a reader's ROW_ERROR."""
    n = len(rows)
    k = len(layout.value_columns)
    values = np.full((n, k), np.nan)
    errors: dict[int, str] = {}
    text: list[list[str]] | None = [] if layout.passthrough else None
    for r, (row, fields) in enumerate(zip(rows, split_rows(rows, layout.delimiter, strip=False))):
        if markers and row.startswith(ROW_ERROR):  # a reader strategy's own finding (JSON that is no object)
            errors[r] = row[1:]
            if text is not None:
                text.append([""] * len(layout.passthrough))
            continue
        if isinstance(fields, UnclosedQuote):
            errors[r] = ("a double quote opens a field and does not close where the field ends: a quoted field "
                         f"must close on its own line, before the next delimiter ({_excerpt(row)!r})")
            if text is not None:
                text.append([""] * len(layout.passthrough))
            continue
        if len(fields) != layout.n_fields:
            errors[r] = f"expected {layout.n_fields} fields, found {len(fields)} ({_excerpt(row)!r}){_cr_hint(row)}"
            if text is not None:
                text.append([""] * len(layout.passthrough))
            continue
        try:
            values[r] = [to_number(fields[c].strip()) for c in layout.value_columns]
        except ValueError:
            bad = next(fields[c].strip() for c in layout.value_columns if not is_number(fields[c].strip()))
            errors[r] = f"expected a number, found {_excerpt(bad)!r} ({_excerpt(row)!r}){sheet_hint([bad], None)}" \
                        f"{_cr_hint(row)}"
        if text is not None:
            text.append([fields[c] for c in layout.passthrough])
    return Chunk(np.array(lines), values, errors, text)


def _excerpt(text: str, limit: int = 60) -> str:
    return text if len(text) <= limit else text[:limit] + "…"


def _cr_hint(row: str) -> str:
    """Said of a row with a carriage return inside: its lines end in CR alone."""
    return f": the line holds a carriage return (CR) with no line feed; {LONE_CR}" if "\r" in row.rstrip("\r") else ""


def first_row(raw: RawRows) -> tuple[int, str] | None:
    """The line number and text of a block's first data row, if any,
    without splitting a blob into strings."""
    if raw.rows is not None:
        return (int(raw.lines[0]), raw.rows[0]) if raw.rows else None
    pos = 0
    for offset in range(raw.count):
        end = raw.blob.find(b"\n", pos)
        line = raw.blob[pos:end].decode("utf-8", BYTES_KEPT).rstrip("\r")
        pos = end + 1
        if is_data_line(line):
            return raw.start + offset, line
    return None


def row_blocks(pending: list[tuple[int, str]], rows: Iterator[tuple[int, str]], size: int) -> Iterator[RawRows]:
    """(line number, text) rows, the ``pending`` ones first, in blocks of
    ``size``: how reader strategies (JSON, COLMAP) hand rows on."""
    block = list(pending)
    for row in rows:
        block.append(row)
        if len(block) >= size:
            yield _raw_rows(block)
            block = []
    if block:
        yield _raw_rows(block)


def _raw_rows(block: list[tuple[int, str]]) -> RawRows:
    """Rows on consecutive lines, none of them empty, a comment, a reader's
    error or holding a line break (a JSON string's, in quotes), go on as one
    blob, so the block parser can take them (JSON lines); others as the
    list of rows they are."""
    lines = np.array([n for n, _ in block], dtype=np.int64)
    rows = [r for _, r in block]
    if lines[-1] - lines[0] == len(rows) - 1 and all(
            is_data_line(r) and not r.startswith(ROW_ERROR) and "\n" not in r and "\r" not in r for r in rows):
        try:
            blob = "".join(r + "\n" for r in rows).encode("utf-8", BYTES_KEPT)
            return RawRows(int(lines[0]), blob=blob, count=len(rows))
        except UnicodeEncodeError:  # a JSON "\ud800": no byte stands for it; the rows go on as text
            pass
    return RawRows(int(lines[0]), rows=rows, lines=lines, markers=True)


class Prompt:
    """A binary stream whose ``read(n)`` returns once it holds whole lines
    (or ``n`` bytes, or the end), not when ``n`` bytes have come: a live
    pipe's head is enough for what needs only the head (--explain)."""

    def __init__(self, stream):
        self.stream = stream
        self._read1 = getattr(stream, "read1", stream.read)

    def read(self, n: int = -1) -> bytes:
        if n is None or n < 0:
            return self.stream.read()
        data = b""
        while len(data) < n:
            more = self._read1(n - len(data))
            data += more
            if not more or data.endswith(b"\n"):
                break
        return data

    def readline(self) -> bytes:
        return self.stream.readline()


class Peeked:
    """A binary stream whose first bytes were read to choose a reader:
    they are handed out again first."""

    def __init__(self, stream, head: bytes):
        self.stream, self.head = stream, head

    def read(self, n: int = -1) -> bytes:
        if self.head:
            if n is None or n < 0:
                data, self.head = self.head + self.stream.read(), b""
                return data
            data, self.head = self.head[:n], self.head[n:]
            return data
        return self.stream.read(n)

    def readinto(self, buffer) -> int:
        """As :meth:`read` of ``len(buffer)`` bytes, into ``buffer``: the
        reader's one reused block, filled by the stream itself once the
        head is handed out."""
        if self.head or not hasattr(self.stream, "readinto"):
            data = self.read(len(buffer))
            buffer[:len(data)] = data
            return len(data)
        return self.stream.readinto(buffer)

    def readline(self) -> bytes:
        if self.head:
            cut = self.head.find(b"\n") + 1
            if cut:
                data, self.head = self.head[:cut], self.head[cut:]
                return data
            data, self.head = self.head + self.stream.readline(), b""
            return data
        return self.stream.readline()
