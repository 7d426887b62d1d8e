"""The rows of ``distance --against`` that are paired before they are
measured (by time as evo pairs them, by a key, or measured with a delta, a
relation or an alignment): how they are kept between reading and writing.

Pairing by time needs every stamp of both sides first: evo pairs the rows
of the file with *fewer* rows (SPEC §12), which stdin tells only at its
end, and the exact stamps are counted in the finest unit either side is
written in. So the rows are read in one pass that keeps, of each row, its
line, its time (a float, for messages) and its stamp as an exact decimal
(16 bytes; with --match-key its key's bytes), and spools the rest of
each chunk to a temporary file; the rows are paired on the stamps
(:func:`~quatcli.engine.evaluation.paired_indices`, today's rule,
unchanged); a second pass over the spool gathers the paired
rows' poses (what the errors, an alignment or a delta are computed from,
in the pairs' order, so that every figure is the one the rows read whole
give, to the bit); a third writes the paired rows a block at a time.
Memory grows by FILE's arrays and the pairs' poses, not by either side's
text. ``QUATCLI_PAIRED=whole`` (private: the differential tests' switch)
holds the rows whole as before."""

from __future__ import annotations

import os
import pickle
import tempfile
from dataclasses import replace

import numpy as np

from ..io.memory import release_freed_memory
from ..io.rows import CHUNK_ROWS, TextSlots
from ..io.ticks import joined_decimals
from .association import stamps_of
from .evaluation import Rows, paired_indices
from .joined_rows import joined, row_keys, taken
from .runtime import DataError, representation_blocks


def collector(pairing, summary: bool):
    """How the rows are kept: spooled (the default), or whole with
    ``QUATCLI_PAIRED=whole``."""
    if os.environ.get("QUATCLI_PAIRED", "").strip().lower() == "whole":
        return WholeRows()
    return SpooledRows(keep_text=not summary)


def _time_cells(blocks, name: str):
    block = next(b for b in blocks if b.kind == "text" and name in b.names)
    j = block.names.index(name)
    return block.values.select(j, j + 1) if isinstance(block.values, TextSlots) else \
        [row[j:j + 1] for row in block.values]


class WholeRows:
    """Every chunk's result held, then joined (the rows read whole)."""

    def __init__(self):
        self.results = []

    def add(self, result, unit: str, time_name: list[str], key_name: list[str]) -> None:
        self.results.append(result)

    def rows(self, unit: str, time_name: list[str], key_name: list[str]) -> Rows:
        """The rows read, joined, with what the pairing needs."""
        results, self.results = self.results, []  # the chunks' blocks, once joined, are let go
        blocks = joined(results)
        by_kind = {b.kind: b.values for b in blocks}
        lines = np.concatenate([r.lines for r in results if r.rows]) if blocks else np.zeros(0, dtype=np.int64)
        q = by_kind.get("pair-quat", np.zeros((0, 4)))
        seconds = by_kind["pair-time"][:, 0] if blocks else np.zeros(0)
        stamps = None
        if time_name:
            stamps = stamps_of(_time_cells(blocks, time_name[0]), unit, seconds)
        elif not blocks:
            stamps = stamps_of([], unit, seconds)
        rows = Rows(blocks, q, seconds, lines, unit, by_kind.get("pair-position", np.zeros((0, 3))), stamps)
        if key_name and blocks:
            rows.keys = row_keys(blocks, key_name[0])
        return rows

    def paired(self, rows: Rows, reference, pairing):
        return None  # evaluate pairs the rows it holds

    def write(self, writer, rows: Rows, found, errors, rel) -> None:
        # Written a block of rows at a time: formatting a million rows at once
        # held several times their text in memory.
        for start in range(0, len(found.rows), CHUNK_ROWS):
            part = slice(start, start + CHUNK_ROWS)
            writer.write(_out(taken(rows.blocks, found.rows[part]), errors[part], rel, part))


def _out(blocks, errors, rel, part) -> list:
    """A block of written rows: the errors (and relative rotations) in the
    errors' place, the pairing's own columns dropped."""
    out = []
    for block in blocks:
        if block.kind == "errors":
            out += [replace(block, values=errors), *(replace(r, values=r.values[part]) for r in rel)]
        elif not block.kind.startswith("pair-"):
            out.append(block)
    return out


class SpooledRows:
    """Each chunk's lines, times and exact stamps held; its blocks (only the
    pairing's poses with ``keep_text`` off: --summary writes no row) in a
    temporary file, read again to gather the pairs' poses and to write."""

    def __init__(self, keep_text: bool):
        self.keep_text = keep_text
        self.file = tempfile.TemporaryFile()
        self.lines: list[np.ndarray] = []
        self.seconds: list[np.ndarray] = []
        self.stamps = []
        self.keys: list[np.ndarray] = []
        self.any = False

    def add(self, result, unit: str, time_name: list[str], key_name: list[str]) -> None:
        if not result.rows:
            return
        self.any = True
        by_kind = {b.kind: b.values for b in result.blocks}
        seconds = by_kind["pair-time"][:, 0]
        self.lines.append(result.lines)
        self.seconds.append(seconds)
        if time_name:
            self.stamps.append(stamps_of(_time_cells(result.blocks, time_name[0]), unit, seconds))
        if key_name:  # --match-key: each row's key as bytes (numpy's widest when joined, as the text joined is)
            self.keys.append(row_keys(result.blocks, key_name[0]))
        blocks = result.blocks if self.keep_text else [b for b in result.blocks if b.kind.startswith("pair-")]
        try:
            pickle.dump((len(result.lines), blocks), self.file, protocol=pickle.HIGHEST_PROTOCOL)
        except OSError as exc:
            raise _no_room(exc) from None

    def _chunks(self):
        """(first row, blocks) of each spooled chunk, in order."""
        self.file.seek(0)
        start = 0
        while True:
            try:
                n, blocks = pickle.load(self.file)
            except EOFError:
                return
            yield start, blocks
            start += n

    def rows(self, unit: str, time_name: list[str], key_name: list[str]) -> Rows:
        try:
            self.file.flush()
        except OSError as exc:
            raise _no_room(exc) from None
        release_freed_memory()  # FILE's and the chunks' temporaries, kept for the next chunk while reading
        lines = np.concatenate(self.lines) if self.lines else np.zeros(0, dtype=np.int64)
        seconds = np.concatenate(self.seconds) if self.seconds else np.zeros(0)
        self.lines = self.seconds = []
        stamps = joined_decimals(self.stamps) if self.stamps else \
            stamps_of([], unit, seconds) if not self.any else None
        self.stamps = []
        # Blocks stand for "some rows were read" (a marker: the rows themselves are spooled).
        rows = Rows([None] if self.any else [], np.zeros((0, 4)), seconds, lines, unit, None, stamps)
        if key_name and self.any:
            rows.keys, self.keys = np.concatenate(self.keys), []
        return rows

    def paired(self, rows: Rows, reference, pairing):
        """(FILE's indices, the rows', and the paired rows' rotations and
        positions), the poses gathered from the spool in the pairs' order."""
        ref_index, row_index = paired_indices(rows, reference, pairing)
        rows.stamps = reference.stamps = None  # paired: the exact stamps are no longer needed
        # The stamps' and the pairing's temporaries handed back, not kept beside the poses gathered next.
        release_freed_memory()
        order, ordered = _sorted(row_index)
        b_q = np.empty((len(row_index), 4))
        b_t = np.empty((len(row_index), 3)) if pairing.positions else None
        for start, blocks in self._chunks():
            by_kind = {b.kind: b.values for b in blocks}
            n = len(by_kind["pair-quat"])
            lo, hi = np.searchsorted(ordered, [start, start + n])
            slots = np.arange(lo, hi) if order is None else order[lo:hi]
            local = ordered[lo:hi] - start
            b_q[slots] = by_kind["pair-quat"][local]
            if b_t is not None:
                b_t[slots] = by_kind["pair-position"][local]
        return ref_index, row_index, b_q, b_t

    def write(self, writer, rows: Rows, found, errors, rel) -> None:
        """The paired rows a block of CHUNK_ROWS pairs at a time, as the rows
        read whole write them. Pairs in the rows' order (FILE the longer, or
        both in time order) are written from a window of spooled chunks;
        otherwise (FILE the shorter and the rows out of time order) the
        spooled rows are read back whole."""
        written = found.rows
        if len(written) and np.any(written[1:] < written[:-1]):
            rows.blocks = joined([_Part(blocks, _length(blocks)) for _, blocks in self._chunks()])
            WholeRows().write(writer, rows, found, errors, rel)
            return
        chunks = self._chunks()
        window: list[tuple[int, list]] = []  # (first row, blocks) of the chunks the next rows are in
        end = 0
        for first in range(0, len(written), CHUNK_ROWS):
            part = slice(first, first + CHUNK_ROWS)
            wanted = written[part]
            while end <= wanted[-1]:
                start, blocks = next(chunks)
                window.append((start, blocks))
                end = start + _length(blocks)
            while window and window[0][0] + _length(window[0][1]) <= wanted[0]:
                window.pop(0)
            base = window[0][0]
            held = joined([_Part(blocks, _length(blocks)) for _, blocks in window])
            writer.write(_out(taken(held, wanted - base), errors[part], rel, part))


def _no_room(exc: OSError) -> DataError:
    """A full disk under the spool, said as what it is, not as an internal error."""
    return DataError(f"the rows are kept in a temporary file in {tempfile.gettempdir()} until they are paired, and "
                     f"writing it failed ({exc.strerror or exc}): set TMPDIR to a folder with room for about the "
                     "input's size")


class _Part:
    """A spooled chunk as :func:`joined` takes a result."""

    def __init__(self, blocks, rows: int):
        self.blocks, self.rows = blocks, rows


def _length(blocks) -> int:
    return len(next(b.values for b in blocks if b.kind == "pair-quat"))


def _sorted(index: np.ndarray):
    """(order, index in ascending order): order None when already ascending."""
    if not len(index) or np.all(index[1:] >= index[:-1]):
        return None, index
    order = np.argsort(index, kind="stable")
    return order, index[order]


def relative_blocks(found, targets, conv, rows: Rows, reporter, accounting) -> list:
    """The relative rotations' blocks (--to), their notes said at the row of
    each pair."""
    rel, notes = representation_blocks(found.relative, targets, conv) if targets else ([], [])
    for note in notes:
        reporter.note(accounting.where(int(rows.lines[found.rows[note.row]])), note)
    return rel
