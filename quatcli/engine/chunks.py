"""What becomes of a chunk of rows, decided without any I/O (so a worker
process can decide it): which rows a command's step wrote, which it warned
about, which were bad, and the passed-through columns put back in place."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..core.quaternion import InvalidRotationError
from ..io import kinds
from ..io.layout import Layout
from ..io.notes import before, one_by_one
from ..io.rows import Chunk, TextSlots
from ..io.table import Block
from .runtime import check_finite


def text_blocks(layout: Layout, chunk_text: list[list[str]] | None, rows: np.ndarray, out: list[Block]) -> list[Block]:
    """The output blocks with the passthrough columns in their places, and
    each of the command's blocks at its ``anchor`` (SPEC §11: nothing moves)."""
    if not layout.passthrough or chunk_text is None:
        # Nothing passes through, but the own blocks still stand at their anchors:
        # a pose's tx,ty,tz after its rotation stay after it, as the header says.
        return [out[i] for what, i, _ in layout.arrange([b.anchor for b in out]) if what == "own"]
    names = [layout.header[c] if layout.header else f"column{c + 1}" for c in layout.passthrough]
    if isinstance(chunk_text, TextSlots):  # the fast path's bytes: cut, never split into strings
        # Every row kept, in order (the common case): the slots as they are, not a copy of each column.
        every = len(rows) == len(chunk_text) and (len(rows) == 0 or (rows[0] == 0 and rows[-1] == len(rows) - 1))
        picked = chunk_text if every else chunk_text.take(rows)

        def cut(a, b):
            return picked.select(a, b)
    else:
        picked = [chunk_text[i] for i in rows]

        def cut(a, b):
            return [r[a:b] for r in picked]
    blocks = [out[i] if what == "own" else Block("text", names[i:j], cut(i, j))
              for what, i, j in layout.arrange([b.anchor for b in out])]
    if layout.trailer:  # on its own line after the row (COLMAP's POINTS2D)
        blocks.append(Block("trailer", names[-1:], [r[-1:] for r in picked]))
    if layout.exact:  # keyframes' integer stamps, exact (the command writes its own times)
        blocks.append(Block("exact", names[-len(layout.exact):], cut(len(names) - len(layout.exact), len(names))))
    return blocks


@dataclass
class ChunkResult:
    """What became of a chunk's rows: the blocks to write (in row order),
    warnings as (line, note) and bad rows as (line, message), in line order."""

    blocks: list[Block]
    rows: int
    warnings: list[tuple[int, kinds.Note]]
    bad: list[tuple[int, str]]
    lines: np.ndarray  # of the rows in ``blocks``
    #: The rows as a worker rendered them (then ``blocks`` is empty), to be written as they are.
    rendered: bytes | None = None


def non_finite_inputs(layout: Layout, values: np.ndarray, ok: np.ndarray) -> list[tuple[int, str]]:
    """(row, reason) for the good rows with NaN or inf in a value column
    that is not a rotation's nor a keyframe time (whose readers say so in
    their own words): a position, a keyframe's extra number. Said as what
    it is, before any result is computed, so that no NaN in passes for an
    overflow out (SPEC §6)."""
    if not values.size:
        return []
    own = set()
    for group in [layout, *layout.subs]:
        own.update(range(group.rotation_at, group.rotation_at + group.rotation_width))
    if layout.has_time:
        own.add(0)
    others = [i for i in range(values.shape[1]) if i not in own]
    if not others:
        return []
    found = ~np.isfinite(values[:, others]) & ok[:, None]
    positions = {i for group in [layout, *layout.subs] for i in (group.translation_at or ())}
    out = []
    for row in np.flatnonzero(found.any(axis=1)).tolist():
        i = others[int(np.argmax(found[row]))]
        what = "a position" if i in positions else "a number"
        out.append((row, f"{what} must be finite, found {float(values[row, i])!r} in "
                         f"{layout.column_name(layout.value_columns[i])}"))
    return out


def evaluate_chunk(chunk: Chunk, layout: Layout, step, *, strict: bool, on_error: str) -> ChunkResult:
    """Run ``step`` on the good rows of a chunk and decide, without any I/O,
    what is written, warned and reported. Pure, so a worker process can do it."""
    n = len(chunk.lines)
    bad = dict(chunk.errors)
    ok = np.ones(n, dtype=bool)
    ok[list(bad)] = False
    for row, reason in non_finite_inputs(layout, chunk.values, ok):
        bad[row] = reason
        ok[row] = False
    while True:
        good = np.flatnonzero(ok)
        try:
            processed = step(layout, chunk.values[good]) if len(good) else ([], [])
            blocks, warnings = processed[0], processed[1]
            # A step may leave rows out that it reported itself (distance
            # --match-time: no partner in time); they are counted, not written.
            left_out = processed[2] if len(processed) > 2 else None
            if left_out is not None and left_out.any():
                blocks = [replace(b, values=b.values[~left_out]) for b in blocks]
            check_finite(blocks)
            break
        except InvalidRotationError as exc:  # names every bad row: retry without them
            for row, reason in zip(exc.rows, exc.reasons):
                bad[int(good[row])] = reason
            ok[good[exc.rows]] = False
    warned: dict[int, list[kinds.Note]] = {}
    if left_out is not None and left_out.any():
        warnings = one_by_one(warnings)  # rows are renumbered: an aggregate's rows one by one
        kept = ~left_out
        for note in warnings:
            if left_out[note.row]:
                if strict:
                    bad.setdefault(int(good[note.row]), note.message + " (--strict makes warnings errors)")
                else:
                    warned.setdefault(int(good[note.row]), []).append(note)
        index = np.cumsum(kept) - 1
        warnings = [n._replace(row=int(index[n.row])) for n in warnings if kept[n.row]]
        good = good[kept]
    keep = np.ones(len(good), dtype=bool)
    # Without --strict the bad rows are known here: under --on-error fail an
    # aggregate stands only for its rows before the first of them.
    limit = min(bad) if bad and on_error == "fail" and not strict else None
    for note in sorted(warnings, key=lambda n: n.row):
        if limit is not None and note.each is not None and note.rows:
            note = before(note, lambda r: good[r] < limit)
            if note is None:
                continue
        if strict:
            for row in (note.row,) + (note.rows or ()):  # an aggregate fails every row it stands for
                message = note.each(row).message if note.each is not None else note.message
                bad.setdefault(int(good[row]), message + " (--strict makes warnings errors)")
                keep[row] = False
        else:  # an aggregate's own words per row are not needed past here (nor picklable)
            warned.setdefault(int(good[note.row]), []).append(note._replace(each=None) if note.each else note)
    # Everything up to the first bad row is written before that row is
    # reported, so a failure loses nothing good.
    first_bad = min(bad) if bad else None
    if on_error == "fail" and first_bad is not None:
        keep &= good < first_bad
    notes = [(int(chunk.lines[i]), m) for i in sorted(warned) if first_bad is None or on_error != "fail"
             or i < first_bad for m in warned[i]]
    if not keep.all():
        blocks = [replace(b, values=b.values[keep] if b.kind != "text" else [v for v, k in zip(b.values, keep) if k])
                  for b in blocks]
    out = text_blocks(layout, chunk.text, good[keep], blocks) if keep.any() else []
    return ChunkResult(out, int(keep.sum()), notes, [(int(chunk.lines[i]), bad[i]) for i in sorted(bad)],
                       chunk.lines[good[keep]])
