"""Rows paired by position with another source's (``distance --against
FILE``, row k with FILE's row k): each chunk of the stream is sent to a
worker with FILE's partners for its rows, so that the stream's parse, the
measure and FILE's own parse (a helper process) run side by side instead
of the stream being read here, one block after another."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator

import numpy as np

from ..io.rows import RawRows
from .chunks import ChunkResult
from .where import parse_kept


def in_workers(chunks: Iterator, reader, layout, accounting, step, settings, on_error: str,
               attach: Callable[[int], np.ndarray], render: Callable | None = None) -> tuple[Iterator | None, Iterator]:
    """(results, chunks): the results of :func:`~.streaming.evaluated` with
    ``attach``, from worker processes, where ``render`` (a writer's) renders
    each chunk's rows (``rendered``); None when the stream is not theirs
    (short, filtered by --where, line by line), and the chunks, none lost."""
    from .parallel import evaluated_in_workers, long_stream, workers_wanted

    if layout.where is not None or getattr(reader, "line_buffered", False) or workers_wanted() < 2:
        return None, chunks
    long, chunks = long_stream(chunks)
    if not long:
        return None, chunks

    def results() -> Iterator[ChunkResult]:
        failed: list[Exception] = []
        tasks = _until_failure(_with_partners(chunks, layout, attach), failed)
        for seen, result in evaluated_in_workers(tasks, workers_wanted(), layout, step, settings.strict, on_error,
                                                 render, attached=True):
            accounting.seen += seen
            accounting.say_notes(result)
            yield result
        if failed:
            raise failed[0]

    return results(), chunks


def partners_appended(attach: Callable[[int], np.ndarray]) -> Callable:
    """A ``prepare`` that appends FILE's partners to a parsed chunk's values
    (in this process, as a worker does to the chunks it is sent)."""
    def prepare(chunk) -> None:
        chunk.values = np.hstack((chunk.values, attach(len(chunk.lines))))
    return prepare


def _until_failure(tasks: Iterator, failed: list[Exception]) -> Iterator:
    """The tasks up to the first that cannot be made (FILE has no more rows,
    a block that cannot be parsed), that error kept in ``failed``: the
    chunks already sent are written before it is raised, as one process
    writes every chunk before the one that fails."""
    try:
        yield from tasks
    except Exception as exc:  # raised again by the caller, in its place in the stream
        failed.append(exc)


#: A line's first byte that may make it no data row (blank, a comment) or
#: one whose fate the row parse decides: such a block is parsed here first.
_NOT_PLAIN_START = np.zeros(256, dtype=bool)
_NOT_PLAIN_START[[10, 13, 32, 9, ord("#"), 0xEF]] = True


def _with_partners(chunks: Iterable, layout, attach: Callable[[int], np.ndarray]) -> Iterator[tuple]:
    """(chunk, partners) tasks: a block whose every line is a data row (no
    blank or comment line, no leading white space) goes raw, its line count
    its row count; any other is parsed here, so that the rows it holds are
    known before FILE's partners are taken for them."""
    for raw in chunks:
        if isinstance(raw, RawRows) and raw.blob is not None and raw.rows is None and raw.count:
            codes = np.frombuffer(raw.blob, dtype=np.uint8)
            starts = np.concatenate(([0], np.flatnonzero(codes[:-1] == 10) + 1))
            if len(starts) == raw.count and not _NOT_PLAIN_START[codes[starts]].any():
                yield raw, attach(raw.count)
                continue
        chunk = parse_kept(raw, layout)
        yield chunk, attach(len(chunk.lines))
