"""The compiled byte path (``pip install 'quatcli[fast]'``): pyarrow's CSV
reader parses a block of rows about four times as fast as
:mod:`quatcli.io.fastparse`'s numpy path (benchmarks/floor.py), with floats
correctly rounded, as ``float()`` gives them.

It takes only the blocks on which its reading cannot differ from the
numpy path's, and hands every other block back (None) to that path, which
reads it, or sends it on row by row, exactly as without the extra. A block
goes back when it holds a double quote, a ``#`` (a comment line, or a label
the row rules must see), NUL, a CR that does not end a line, a byte-order
mark, a line that is not exactly the layout's fields, a value that is not a
finite number, or a passed-through field with white space at its edges
(SPEC §5: passed-through text is written as read; the row path keeps it).
White-space-separated rows (TUM, KITTI) are its when every gap is one
space, where splitting at a space is splitting at white space (any other
gap makes an empty field, which sends the block back).

The choice (:func:`wanted`): ``QUATCLI_READER=numpy`` never uses it,
``QUATCLI_READER=arrow`` uses it on every block (the tests' switch), and by
default (``auto``) a process uses it from the fourth big block it parses
(1 MiB reads: a long stream) on, when pyarrow is installed. pyarrow is
imported only then (0.13 s, 24 MiB), so neither a one-liner nor a file of
a few MiB (1e4 keyframes) starts any slower or grows any bigger.
"""

from __future__ import annotations

import io
import os

import numpy as np

from ..core.quaternion import FloatArray
from .layout import Layout
from . import floats
from .lines import StreamError
from .memory import release_freed_memory
from .rows import TextSlots

#: A block this big is a long stream's (the reader reads 1 MiB at a time):
#: worth pyarrow's import (0.13 s, 26 MiB) by default.
BIG_BLOCK = 1 << 19

#: From the how-many-th big block a process reads on: a stream of a few MiB
#: (1e4 keyframes) is not worth the import, a long one repays it.
BIG_BLOCKS_FIRST = 4

_state: dict[str, object] = {"big": 0}
#: The bytes a passed-through field may not start or end with on this path.
_BLANK = np.zeros(256, dtype=bool)
_BLANK[[32, 9, 13]] = True


def choice() -> str:
    """QUATCLI_READER, checked: ``numpy``, ``arrow`` or ``auto`` (unset).
    A StreamError (bad usage) for any other value, or for ``arrow``
    without pyarrow; the stream's opening asks, so either is said at once."""
    value = os.environ.get("QUATCLI_READER", "auto").strip().lower() or "auto"
    if value not in ("numpy", "arrow", "auto"):
        raise StreamError(f"QUATCLI_READER takes numpy, arrow or auto; found {value!r}", usage=True)
    if value == "arrow" and _load() is None:
        raise StreamError("QUATCLI_READER=arrow needs pyarrow: pip install 'quatcli[fast]'", usage=True)
    return value


def _load():
    if "csv" not in _state:
        # The system allocator: mimalloc's arenas would add 6 MiB to the peak for nothing a block needs.
        os.environ.setdefault("ARROW_DEFAULT_MEMORY_POOL", "system")
        release_freed_memory()  # the numpy path's kept temporaries: not beside pyarrow's in the peak
        try:
            import pyarrow
            import pyarrow.csv
        except ImportError:
            _state["csv"] = None
        else:
            _state["csv"], _state["pa"] = pyarrow.csv, pyarrow
    return _state["csv"]


def wanted(size: int) -> bool:
    """Whether a block of ``size`` bytes is read by pyarrow, per
    :func:`choice` and whether pyarrow is installed."""
    value = choice()
    if value == "numpy":
        return False
    if value == "auto":
        _state["big"] += size >= BIG_BLOCK
        if _state["big"] < BIG_BLOCKS_FIRST:
            return False
    return _load() is not None


def _plain(blob: bytes) -> bool:
    """Whether the block holds nothing pyarrow reads otherwise than the numpy path."""
    if b'"' in blob or b"#" in blob or b"\x00" in blob or blob.startswith(b"\xef\xbb\xbf"):
        return False
    return b"\r" not in blob or blob.count(b"\r") == blob.count(b"\r\n")


def parse_blob(blob: bytes, layout: Layout, n: int) -> tuple[FloatArray, TextSlots | None] | None:
    """As :func:`quatcli.io.fastparse._parse_blob`: the value columns of a
    block of ``n`` lines as floats, the passed-through ones as
    :class:`TextSlots`; None when the block must go the numpy path."""
    if not _plain(blob):
        return None
    delimiter = layout.delimiter
    spaced = delimiter is None
    if spaced:
        # White space (TUM, KITTI), split at single spaces: any other gap (two
        # spaces, one at a line's edge) makes an empty field, which is no
        # number and no passed-through cell here, or a line of too many
        # fields; either sends the block back. A tab is looked for at once.
        if b"\t" in blob:
            return None
        delimiter = " "
    csv, pa = _state["csv"], _state["pa"]
    k = layout.n_fields
    names = [f"c{i}" for i in range(k)]
    values_in = sorted(set(layout.value_columns))
    texts = set(layout.passthrough)
    kept = values_in + [c for c in layout.passthrough if c not in values_in]
    # A column both read and passed through (a time whose text is kept) comes as bytes,
    # and its numbers are read from them by the numpy path's own parser.
    types = {names[c]: pa.binary() if c in texts else pa.float64() for c in kept}
    try:
        table = csv.read_csv(
            io.BytesIO(blob),
            read_options=csv.ReadOptions(column_names=names, use_threads=False, block_size=len(blob) + 1),
            parse_options=csv.ParseOptions(delimiter=delimiter, quote_char=False, double_quote=False,
                                           escape_char=False, newlines_in_values=False, ignore_empty_lines=False),
            convert_options=csv.ConvertOptions(column_types=types, include_columns=[names[c] for c in kept],
                                               null_values=[], true_values=[], false_values=[],
                                               strings_can_be_null=False, quoted_strings_can_be_null=False))
    except (pa.ArrowInvalid, pa.ArrowTypeError):
        return None  # a line of other width, a value that is no number: the numpy path names it
    if table.num_rows != n:
        return None
    cells = {c: _bounds(table.column(names[c]), n, empty=not spaced) for c in texts}
    if any(b is None for b in cells.values()):
        return None
    values = np.empty((n, len(values_in)), dtype=np.float64)
    for j, c in enumerate(values_in):
        if c in texts:
            parsed = floats.parse_fields(*cells[c])
            if parsed is None:
                return None
            values[:, j] = parsed
            continue
        column = _whole(table.column(names[c]))
        if column is None or column.null_count:
            return None  # an empty value (ignore_empty_lines=False gives a blank line one)
        values[:, j] = np.frombuffer(column.buffers()[1], dtype=np.float64)[column.offset:column.offset + n]
    if not np.isfinite(values).all():
        return None  # nan and inf are spelled as the numpy path reads them (a sign, a case)
    columns = np.asarray(layout.value_columns)
    if not np.array_equal(columns, values_in):
        values = values[:, np.searchsorted(values_in, columns)]
    if not layout.passthrough:
        return values, None
    return values, TextSlots([TextSlots.cells(*cells[c]) for c in layout.passthrough])


def _whole(column):
    """A column's one array: the block is read as one (block_size), and
    joining pieces would import pyarrow.compute and pandas (0.3 s)."""
    return column.chunk(0) if column.num_chunks == 1 else None


def _bounds(column, n: int, *, empty: bool = True) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """A binary column's bytes and each cell's (start, end) in them, or
    None when a cell has white space at an edge, is empty where ``empty``
    is False (white-space-separated rows have no empty field), or the
    column came in pieces pyarrow's block size should have kept whole."""
    column = _whole(column)
    if column is None:
        return None
    _, offsets, data = column.buffers()
    offsets = np.frombuffer(offsets, dtype=np.int32)[column.offset:column.offset + n + 1].astype(np.int64)
    data = np.frombuffer(data, dtype=np.uint8) if data is not None and data.size else np.zeros(1, dtype=np.uint8)
    starts, ends = offsets[:-1], offsets[1:]
    full = starts < ends
    if not empty and not full.all():
        return None
    if full.any() and (_BLANK[data[starts[full]]].any() or _BLANK[data[ends[full] - 1]].any()):
        return None
    return data, starts, ends
