"""JSON in (SPEC §4): a JSON array, or JSON lines, of objects, read as rows.

Each object is flattened into named fields and handed to the same row
pipeline as CSV, so the naming rule, the accounting and every command work
unchanged. quatcli's own keys (SPEC §5) are spelled as its column names:
``quat`` [4] → qw, qx, qy, qz (qx…qw with --scalar-last), ``matrix`` [[3]×3]
→ r11…r33, ``axis_angle`` {axis, angle} → ax, ay, az, angle, ``rotvec`` →
rx, ry, rz, ``euler`` {seq, angles} → Z1, Y2, X3 for ZYX, ``point`` → x, y, z.
Any other nested object is flattened with dots (``orientation.x``: a ROS
message as JSON), a list as ``key[0]``… Line numbers are where each object
starts.
"""

from __future__ import annotations

import itertools
import json
from collections.abc import Iterator


from ..lines import BYTES_KEPT
from ..rows import ROW_ERROR, RawRows, row_blocks
from . import Format, register
from ..table import quote
from .jsonflat import JsonRowError, _Decoded, block_lines, decoded_lines, flatten, one_line, row_text  # noqa: F401
from .jsonshape import RECORD_KEYS, Shape, ShapeWriter


def starts_like_json(head: bytes) -> bool:
    """Input whose first non-blank character is ``[`` or ``{``."""
    text = head.lstrip(b"\xef\xbb\xbf").lstrip()
    return text[:1] in (b"[", b"{")


class JsonRowReader:
    """The :class:`~quatcli.io.reader.RowReader` interface over JSON input:
    ``start`` returns the first row's fields and sets ``header`` to the
    first object's names; ``chunks`` yields rows as comma-delimited text
    (quoted where needed) with their line numbers. JSON lines stream a block
    at a time; an array is read whole (it is one JSON value)."""

    BLOCK_OBJECTS = 4096

    def __init__(self, stream, *, scalar_last: bool = False, line_buffered: bool = False,
                 records: str | None = None):
        self.stream = stream
        self.scalar_last = scalar_last
        self.line_buffered = line_buffered
        #: --records KEY: the document's list of records (else the format's: nerf's ``frames``).
        self.records = records
        self.header: list[str] | None = None
        self.header_prefix = ""
        self.delimiter = ","
        self.first_line = 0
        #: How the input was laid out, for JSON out in the same shape (SPEC §18).
        self.shape = Shape("lines", scalar_last=scalar_last)
        self._objects = self._read()
        self._pending: list[tuple[int, str]] = []
        self._held: list = []  # the first block's objects after the first
        self._first_value = None

    def header_lines(self, names: list[str], delimiter: str) -> str:
        """A delimited output's header, as for any rows."""
        return delimiter.join(quote(n, delimiter) for n in names) + "\n"

    @property
    def output_format(self) -> str:
        """The format the input's own shape is written in (SPEC §18): JSON
        lines for lines, JSON for a document, an array or one object."""
        return "jsonl" if self.shape.kind == "lines" else "json"

    def json_writer(self, names: list[str], out, precision: int | None) -> ShapeWriter:
        """The writer of JSON in this input's shape (the writer finds it on
        :meth:`header_lines`, the input format's own output forms)."""
        return ShapeWriter(self.shape, names, out, precision)


    def _read(self) -> Iterator:
        """(line, decoded value) of each object, in order; JSON lines a
        block of lines at a time (:class:`_Undecoded`)."""
        decoder = json.JSONDecoder()
        first = self.stream.readline() if self.line_buffered else self.stream.read(1 << 20)
        if not self.line_buffered and 0 < len(first) < 1 << 20:  # the bytes peeked at first, then a whole block
            first += self.stream.read((1 << 20) - len(first))
        text_start = first.lstrip(b"\xef\xbb\xbf")
        if text_start.lstrip()[:1] == b"[" or self._document(text_start, decoder):
            text = (text_start + self.stream.read()).decode("utf-8", BYTES_KEPT)
            yield from self._whole(text, decoder)
            return
        line_no = 1
        buf = text_start
        while True:
            *complete, buf = buf.split(b"\n")
            if self.line_buffered:
                yield from block_lines(complete, line_no, decoder)
            elif complete:  # decoded where it is parsed (a worker, for a long stream)
                yield _Undecoded(line_no, complete)
            line_no += len(complete)
            more = self.stream.readline() if self.line_buffered else self.stream.read(1 << 20)
            if not more:
                break
            buf += more
        if buf:
            yield from one_line(buf, line_no, decoder)

    def _document(self, head: bytes, decoder) -> bool:
        """Whether the input is one JSON document rather than JSON lines: its
        first line is no whole JSON value (a pretty-printed object), or it
        is one object holding a list of records (--records, nerf's frames)."""
        first, _, rest = head.partition(b"\n")
        line = first.decode("utf-8", BYTES_KEPT).strip()
        if not line.startswith("{"):
            return False
        try:
            value, end = decoder.raw_decode(line)
        except json.JSONDecodeError:
            return True
        # One line holding a list of records, with nothing after it (JSON lines that each
        # hold such a list are still lines).
        return line[end:].strip() == "" and not rest.strip() and isinstance(value, dict) and \
            (self.records is not None or _records_key(value, None) is not None)

    def _whole(self, text: str, decoder) -> Iterator[tuple[int, object]]:
        try:
            value = decoder.decode(text)
        except json.JSONDecodeError as exc:
            raise JsonRowError(f"line {exc.lineno}: not JSON: {exc.msg} at column {exc.colno}") from None
        self.shape.indent = _indent(text)
        if isinstance(value, list):
            self.shape.kind = "array"
            yield from self._array(text, decoder, value, text.index("["))
            return
        if not isinstance(value, dict):
            raise JsonRowError(f"expected a JSON array or object, found {type(value).__name__}")
        key = _records_key(value, self.records)
        if key is None and self.records is not None:
            raise JsonRowError(f"--records {self.records}: the document has no list of objects under that key "
                               f"(its keys: {', '.join(map(str, value)) or 'none'})")
        if key is None:  # one object: one row
            self.shape.kind = "object"
            yield text.count("\n", 0, text.index("{")) + 1, value
            return
        self.shape.kind, self.shape.records = "document", key
        self.shape.skeleton = {k: v for k, v in value.items()}
        at = _list_start(text, key)
        yield from self._array(text, decoder, value[key], at)

    @staticmethod
    def _array(text: str, decoder, values: list, at: int) -> Iterator[tuple[int, object]]:
        """The elements of the list whose ``[`` is at ``at``, each with the
        line it starts on (the text walked once with raw_decode)."""
        pos = at + 1
        line = text.count("\n", 0, pos) + 1
        for value in values:
            while text[pos] in " \t\r\n,":
                if text[pos] == "\n":
                    line += 1
                pos += 1
            _, end = decoder.raw_decode(text, pos)
            yield line, value
            line += text.count("\n", pos, end)
            pos = end

    def _row(self, line: int, value) -> tuple[int, str]:
        if self.header is not None or isinstance(value, JsonRowError):
            return line, row_text(value, self.header, self.scalar_last)
        try:
            fields = flatten(value, scalar_last=self.scalar_last, shape=self.shape)
        except JsonRowError as exc:
            return line, f"{ROW_ERROR}{exc}"
        self.header = list(fields)
        self.shape.names = set(fields)
        return line, ",".join(quote(fields[k], ",") for k in self.header)

    def _expand(self, item) -> list[tuple[int, object]]:
        """(line, value) of an item of :meth:`_read`."""
        if isinstance(item, _Undecoded):
            return decoded_lines(item.raws, item.first_line)
        if isinstance(item, _Decoded):
            return list(enumerate(item.values, start=item.first_line))
        return [item]

    def start(self) -> list[str] | None:
        from ..lines import split

        for item in self._objects:
            for line, value in self._expand(item)[:1]:
                row = self._row(line, value)
                if row[1].startswith(ROW_ERROR):
                    raise JsonRowError(f"line {line}: {row[1][1:]}")
                if isinstance(item, _Undecoded):  # its block goes on whole, the first row in it
                    self._held = [item]
                else:
                    self._pending.append(row)
                self.first_line = line
                self._first_value = value
                return split(row[1], ",")
        return None

    def chunks(self) -> Iterator[RawRows]:
        """Blocks of rows. JSON lines go on a block of lines at a time,
        undecoded (:class:`.jsonfast.JsonLines`, decoded and flattened where
        they are parsed); other rows as text, flattened here."""
        from .jsonfast import JsonLayout, JsonLines

        size = 1 if self.line_buffered else self.BLOCK_OBJECTS
        layout = JsonLayout.of(self._first_value, self.header, self.scalar_last) if FAST and \
            isinstance(self._first_value, dict) else None
        rows, self._pending = self._pending, []
        held, self._held = self._held, []
        for item in itertools.chain(held, self._objects):
            if isinstance(item, _Undecoded) and FAST:
                if rows:  # the rows before it first, in order
                    yield from row_blocks(rows, iter(()), size)
                    rows = []
                for at in range(0, len(item.raws), JsonLines.MOST):
                    raws = item.raws[at:at + JsonLines.MOST]
                    yield JsonLines(item.first_line + at, raws, self.header, self.scalar_last, layout)
                continue
            rows += [self._row(line, value) for line, value in self._expand(item)]
            if len(rows) >= size:
                cut = len(rows) - len(rows) % size
                yield from row_blocks(rows[:cut], iter(()), size)
                rows = rows[cut:]
        if rows:
            yield from row_blocks(rows, iter(()), size)


class _Undecoded:
    """A block of JSON lines as read, the first on ``first_line``."""

    __slots__ = ("first_line", "raws")

    def __init__(self, first_line: int, raws: list[bytes]):
        self.first_line, self.raws = first_line, raws


#: Blocks of JSON lines decoded and flattened where they are parsed, as columns where they can
#: be (:mod:`.jsonfast`); False: every row flattened as it is read (the tests' reference).
FAST = True


def _records_key(value: dict, given: str | None) -> str | None:
    """The key of a document's list of records: --records KEY's, else the
    first the formats name (nerf's ``frames``, nerfstudio's ``camera_path``)."""
    for key in (given,) if given is not None else RECORD_KEYS:
        found = value.get(key)
        if isinstance(found, list) and all(isinstance(v, dict) for v in found):
            return key
    return None


def _list_start(text: str, key: str) -> int:
    """Where the top-level key's list starts in the document's text."""
    at = text.find(json.dumps(key))
    return text.index("[", at + len(json.dumps(key)))


def _indent(text: str) -> int | None:
    """The document's indentation (spaces on its second line), or None: one line."""
    lines = text.strip().split("\n", 2)
    if len(lines) < 2:
        return None
    width = len(lines[1]) - len(lines[1].lstrip(" "))
    return width or None


register(Format("json", starts_like_json,
                lambda stream, *, line_buffered=False, scalar_last=False, records=None, **_:
                JsonRowReader(stream, scalar_last=scalar_last, line_buffered=line_buffered, records=records)))
