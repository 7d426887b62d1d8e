"""Writing a stream's output a chunk at a time, as bytes, in any format
(SPEC §5): rows of the stateless formats render anywhere (in a worker) and
concatenate; JSON and terminal tables keep what they need between chunks."""

from __future__ import annotations

import os
import sys
from dataclasses import replace

import numpy as np

from .decimal import SWAP, as_read
from .lines import BYTES_WRITTEN
from .numbers import format_lines
from .table import Block, block_precision, delimited_lines, json_objects, quote, slot_lines
from .terminal import PANEL_ROWS, AlignedColumns, first_rows, panel_sections


#: Formats whose rows render without knowing the rows around them, so that
#: chunks can be rendered anywhere (in a worker process) and concatenated.
STATELESS_FORMATS = ("csv", "tsv", "plain", "jsonl")


_DELIMITERS = {"csv": ",", "tsv": "\t", "plain": " "}


def render_rows(blocks: list[Block], fmt: str, precision: int | None, delimiter: str | None = None) -> bytes:
    """Rows of a stateless format as bytes (``delimiter`` overrides the format's)."""
    if not blocks or not len(blocks[0]):
        return b""
    if fmt == "jsonl":
        return ("\n".join(json_objects(blocks, precision)) + "\n").encode("utf-8", BYTES_WRITTEN)
    delimiter = delimiter or _DELIMITERS[fmt]
    if all(b.kind not in ("text", "trailer") for b in blocks):
        groups = [(b.values.shape[1], block_precision(b, precision)) for b in blocks]
        return format_lines(np.hstack([b.values for b in blocks]), precision, delimiter, groups=groups)
    fast = slot_lines(blocks, precision, delimiter)
    if fast is not None:
        return fast
    return ("\n".join(delimited_lines(blocks, precision, delimiter)) + "\n").encode("utf-8", BYTES_WRITTEN)


class Writer:
    """Writes stream output in the chosen format, a chunk at a time, as bytes."""

    def __init__(self, fmt: str, precision: int | None, names: list[str], *, with_header: bool, flush_each: bool,
                 delimiter: str | None = None, header_prefix: str = "", header_lines=None, select=None,
                 decimal: str = ".", panels: bool = False):
        #: Picks the blocks written from a row's (a trajectory format's columns), or None: all.
        self.select = select
        self.fmt = fmt
        self.precision = precision
        self.out = sys.stdout.buffer
        self.flush_each = flush_each
        self.first_json = True
        self.delimiter = delimiter or _DELIMITERS.get(self.fmt)
        self.names = names
        #: --decimal ,: rows were read through io.decimal's swap. Delimited rows
        #: are swapped back whole (numbers get their commas, text its own
        #: characters); JSON and tables keep points and get the text back.
        #: A comma delimiter (--format csv) writes standard CSV, with points.
        self.swap_rows = decimal == "," and self.delimiter not in (None, ",") and self.fmt in ("csv", "tsv", "plain")
        self.text_as_read = decimal == "," and not self.swap_rows
        # Escapes only for a terminal, and not under NO_COLOR (SPEC §5).
        bold = "NO_COLOR" not in os.environ and sys.stdout.isatty()
        self.aligned = AlignedColumns(names, bold=bold) if self.fmt == "table" else None
        #: --to all on a terminal: this many first rows as panels, then the table (SPEC §14).
        self.panels_left = PANEL_ROWS if panels and self.fmt == "table" and sys.stdout.isatty() else 0
        self.no_color = not bold
        self.panels_shown = 0
        #: The header, written with the first rows or at a clean close: never
        #: before an error that stops the run before any row (SPEC §19).
        self.pending = b""
        if self.delimiter and with_header and self.fmt != "plain":
            if header_lines is not None:  # the input format's own header form (COLMAP)
                self.pending = header_lines(names, self.delimiter).encode("utf-8", BYTES_WRITTEN)
            else:
                line = self.delimiter.join(quote(n, self.delimiter) for n in names)
                self.pending = (header_prefix + line + "\n").encode("utf-8", BYTES_WRITTEN)
        #: JSON in the input's shape (SPEC §18): the input format's writer, found
        #: beside its header form (a bound method of the JSON reader).
        owner = getattr(header_lines, "__self__", None)
        # Only in the input's own form: --format jsonl on a JSON array asks for lines.
        self.shaped = owner.json_writer(names, self.out, precision) \
            if hasattr(owner, "json_writer") and self.fmt in (owner.output_format, "nerf") else None
        if self.fmt == "nerf" and self.shaped is None:  # rows in, a transforms.json out (io.formats.nerf)
            from .formats.nerf import nerf_writer

            self.shaped = nerf_writer(names, self.out, precision)
        if self.fmt == "json" and self.shaped is None:
            self.out.write(b"[")
        self._flush()

    def _flush(self) -> None:
        if self.flush_each:
            self.out.flush()

    def write(self, blocks: list[Block]) -> None:
        n = len(blocks[0]) if blocks else 0
        if n == 0:
            return
        if self.shaped is not None:
            self.shaped.write(self.select(blocks) if self.select else blocks)
            self._flush()
            return
        if self.fmt in STATELESS_FORMATS:
            self.write_rendered(self.render(blocks))
            return
        if self.text_as_read:
            blocks = _text_as_read(blocks)
        self._header()
        if self.fmt == "json":
            objects = json_objects(blocks, self.precision)
            self.out.write((("\n  " if self.first_json else ",\n  ") + ",\n  ".join(objects)).encode("utf-8", BYTES_WRITTEN))
            self.first_json = False
        else:  # a table on a terminal: each block as it comes, in aligned columns
            sys.stderr.flush()
            if self.panels_left:
                blocks = self._panels(blocks, n)
            if blocks and len(blocks[0]):
                self.out.write(self.aligned.render(blocks, self.precision, hold=not self.flush_each))
            self.out.flush()
        self._flush()

    def _panels(self, blocks: list[Block], n: int) -> list[Block]:
        """Shows the first rows as panels; returns the rest for the table."""
        from .render import print_panels

        shown = min(n, self.panels_left)
        start = self.aligned.rows_written + self.panels_shown
        self.out.flush()
        sections = panel_sections([first_rows(b, 0, shown) for b in blocks], self.precision)
        print_panels([f"row {start + i + 1}" for i in range(shown)], sections, no_color=self.no_color)
        sys.stdout.flush()
        self.panels_left -= shown
        self.panels_shown += shown
        return [first_rows(b, shown, n) for b in blocks]

    def render(self, blocks: list[Block]) -> bytes:
        """A chunk's rows as this writer writes them, without writing them
        (a worker process renders, the parent writes in order)."""
        if not blocks or not len(blocks[0]):
            return b""  # a chunk whose rows were all bad: nothing for a picker to find
        blocks = self.select(blocks) if self.select else blocks
        if self.shaped is not None and self.shaped.shape.kind == "lines":
            return self.shaped.render(blocks)  # JSON lines in the input's shape, as write writes them
        if self.text_as_read:
            blocks = _text_as_read(blocks)
        return render_rows(blocks, self.fmt, self.precision, self.delimiter)

    def _header(self) -> None:
        if self.pending:
            self.out.write(self.pending)
            self.pending = b""

    def write_rendered(self, data: bytes) -> None:
        """Rows already rendered by :func:`render_rows` (perhaps in a worker)."""
        if data:
            self._header()
        self.out.write(data.translate(SWAP) if self.swap_rows else data)
        self._flush()

    def close(self) -> None:
        """Ends the output; a header with no rows yet is written only if no
        error is on its way (close runs in the ``finally`` of the sources)."""
        if sys.exc_info()[0] is None:
            self._header()
        if self.aligned is not None:
            self.out.write(self.aligned.flush())
        if self.shaped is not None:
            self.shaped.close()
        elif self.fmt == "json":
            self.out.write(b"]\n" if self.first_json else b"\n]\n")
        self.out.flush()


def _text_as_read(blocks: list[Block]) -> list[Block]:
    return [replace(b, values=[[as_read(v) for v in row] for row in b.values])
            if b.kind in ("text", "trailer") else b for b in blocks]
