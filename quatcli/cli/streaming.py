"""Commands over stdin rows: one driver reads chunks, converts the good rows
through the same core calls the argument path uses, and writes them; bad
rows are errors (``--on-error fail``: stop after the good rows before it)
or warnings (``skip``), always with their line numbers."""

from __future__ import annotations

import os
import sys
from collections.abc import Callable, Sequence

import click
import numpy as np

from .. import kinds
from ..quaternion import FloatArray, InvalidRotationError
from ..stream import Chunk, Layout, RowReader, StreamError, make_layout, parse_rows
from ..table import Block, format_lines, json_objects
from .runtime import DataError, Reporter, Settings, StreamOptions

#: What a row-wise step returns for the n good rows it was given: the output
#: blocks, and warnings as (row index, message).
Processed = tuple[list[Block], list[tuple[int, str]]]


def open_stream(settings: Settings, options: StreamOptions, role: str) -> tuple[RowReader, Layout] | tuple[RowReader, None]:
    reader = RowReader(sys.stdin.buffer, line_buffered=options.line_buffered)
    first = reader.start()
    if first is None:
        return reader, None
    try:
        layout = make_layout(first, reader.header, reader.delimiter, role=role, conv=settings.conv,
                             source_kind=settings.source_kind, columns=options.columns)
    except StreamError as exc:
        if exc.usage:
            raise click.UsageError(str(exc)) from None
        raise DataError(f"line {reader_first_line(reader)}: {exc}") from None
    return reader, layout


def write_header_only(reader: RowReader, settings: Settings, options: StreamOptions, role: str,
                      names_for: Callable[[Layout], list[str]]) -> None:
    """A header and no rows: the header the output would have had."""
    try:
        layout = make_layout(reader.header, reader.header, reader.delimiter, role=role, conv=settings.conv,
                             source_kind=settings.source_kind, columns=options.columns)
        names = output_names(layout, names_for(layout))
    except StreamError:
        names = reader.header
    Writer(settings, names, with_header=True, flush_each=False).close()


def reader_first_line(reader: RowReader) -> int:
    block = getattr(reader, "_first_block", None)
    return block[0][0] if block else 0


class Writer:
    """Writes stream output in the chosen format, a chunk at a time, as bytes."""

    def __init__(self, settings: Settings, names: list[str], *, with_header: bool, flush_each: bool):
        self.fmt = settings.output_format
        self.precision = settings.precision
        self.out = sys.stdout.buffer
        self.flush_each = flush_each
        self.first_json = True
        self.rows_written = 0
        delimiter = {"csv": ",", "tsv": "\t", "plain": " "}.get(self.fmt)
        self.delimiter = delimiter
        self.names = names
        self.table_header = True
        if delimiter and with_header and self.fmt != "plain":
            self.out.write((delimiter.join(names) + "\n").encode())
        if self.fmt == "json":
            self.out.write(b"[")
        self._flush()

    def _flush(self) -> None:
        if self.flush_each:
            self.out.flush()

    def write(self, blocks: list[Block]) -> None:
        n = len(blocks[0]) if blocks else 0
        if n == 0:
            return
        if self.delimiter:
            if all(b.kind != "text" for b in blocks):
                self.out.write(format_lines(np.hstack([b.values for b in blocks]), self.precision, self.delimiter))
            else:
                from ..table import cells

                self.out.write(("\n".join(self.delimiter.join(r) for r in cells(blocks, self.precision)) + "\n").encode())
        elif self.fmt in ("json", "jsonl"):
            objects = json_objects(blocks, self.precision)
            if self.fmt == "jsonl":
                self.out.write(("\n".join(objects) + "\n").encode())
            else:
                self.out.write((("\n  " if self.first_json else ",\n  ") + ",\n  ".join(objects)).encode())
                self.first_json = False
        else:  # table on a terminal
            from ..render import print_table

            self.out.flush()
            print_table(blocks, self.precision, no_color="NO_COLOR" in os.environ,
                        show_header=self.table_header)
            self.table_header = False
        self.rows_written += n
        self._flush()

    def close(self) -> None:
        if self.fmt == "json":
            self.out.write(b"]\n" if self.first_json else b"\n]\n")
        self.out.flush()


def text_blocks(layout: Layout, chunk_text: list[list[str]] | None, rows: np.ndarray, out: list[Block]) -> list[Block]:
    """The output blocks with the passthrough columns in their places."""
    if not layout.passthrough or chunk_text is None:
        return out
    names = [layout.header[c] if layout.header else f"column{c + 1}" for c in layout.passthrough]
    at = layout.insert_at
    picked = [chunk_text[i] for i in rows]
    before = Block("text", names[:at], [r[:at] for r in picked])
    after = Block("text", names[at:], [r[at:] for r in picked])
    return [b for b in (before,) if b.names] + out + [b for b in (after,) if b.names]


def output_names(layout: Layout, own: list[str]) -> list[str]:
    if not layout.passthrough:
        return own
    names = [layout.header[c] if layout.header else f"column{c + 1}" for c in layout.passthrough]
    at = layout.insert_at
    return names[:at] + own + names[at:]


class RowAccounting:
    """Every input data row is written or reported: this counts both."""

    def __init__(self, reporter: Reporter, on_error: str):
        self.reporter = reporter
        self.on_error = on_error
        self.seen = 0
        self.skipped = 0

    def bad(self, line: int, message: str) -> None:
        if self.on_error == "fail":
            raise DataError(f"line {line}: {message}")
        self.skipped += 1
        self.reporter.warn(f"line {line}: {message} (row skipped)", strict_applies=False)

    def finish(self) -> None:
        if self.skipped:
            self.reporter.warn(f"skipped {self.skipped} bad row{'s' if self.skipped != 1 else ''} "
                               f"of {self.seen}", strict_applies=False, always=True)


def run_rows(
    settings: Settings,
    reporter: Reporter,
    options: StreamOptions,
    *,
    role: str,
    names_for: Callable[[Layout], list[str]],
    step: Callable[[Layout, FloatArray], Processed],
) -> None:
    """Read rows, and for each chunk call ``step(layout, values)`` on the good
    rows; write what it returns; account for every row."""
    reader, layout = open_stream(settings, options, role)
    if layout is None:  # empty input, or a header and no rows
        if reader.header is not None:
            write_header_only(reader, settings, options, role, names_for)
        return
    names = output_names(layout, names_for(layout))
    writer = Writer(settings, names, with_header=settings.header or layout.header is not None,
                    flush_each=options.line_buffered)
    accounting = RowAccounting(reporter, options.on_error)
    try:
        for lines, rows in reader.chunks():
            chunk = parse_rows(rows, lines, layout)
            accounting.seen += len(rows)
            _process_chunk(chunk, layout, step, settings, writer, accounting)
    finally:
        writer.close()
    accounting.finish()


def _process_chunk(chunk: Chunk, layout: Layout, step, settings: Settings, writer: Writer,
                   accounting: RowAccounting) -> None:
    bad = dict(chunk.errors)
    while True:
        good = np.array([i for i in range(len(chunk.lines)) if i not in bad], dtype=np.intp)
        try:
            blocks, warnings = step(layout, chunk.values[good]) if len(good) else ([], [])
            break
        except InvalidRotationError as exc:
            for row, reason in zip(exc.rows, exc.reasons):
                bad[int(good[row])] = reason
    # Rows as the input had them: everything up to the first bad row is
    # written before that row is reported, so a failure loses nothing good.
    warned = {}
    for row, message in warnings:
        if settings.strict:
            bad[int(good[row])] = message + " (--strict makes warnings errors)"
        else:
            warned.setdefault(int(good[row]), []).append(message)
    keep = np.array([i not in bad for i in good], dtype=bool)
    first_bad = min(bad) if bad else None
    if accounting.on_error == "fail" and first_bad is not None:
        keep &= good < first_bad
    for i in sorted(warned):
        if first_bad is None or accounting.on_error != "fail" or i < first_bad:
            for message in warned[i]:
                accounting.reporter.warn(f"line {chunk.lines[i]}: {message}")
    if keep.any():
        picked = [Block(b.kind, b.names, b.values[keep] if b.kind != "text" else
                        [v for v, k in zip(b.values, keep) if k], b.seq) for b in blocks]
        writer.write(text_blocks(layout, chunk.text, good[keep], picked))
    for i in sorted(bad):
        accounting.bad(int(chunk.lines[i]), bad[i])


def quats_of(layout: Layout, values: FloatArray, conv: kinds.Conventions) -> tuple[FloatArray, list[tuple[int, str]]]:
    """The rotation columns of good rows as unit quaternions, through the
    same conversion the argument path uses."""
    kind = layout.kind
    n = values.shape[1] - (1 if layout.has_time else 0)
    rotation = values[:, 1:] if layout.has_time else values
    if kind == "matrix" and n not in (9, 16):
        raise ValueError(f"matrix needs 9 or 16 numbers, found {n}")
    return kinds.to_quat(kind, rotation, conv, seq=layout.seq)
