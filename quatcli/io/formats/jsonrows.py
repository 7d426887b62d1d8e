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
import re
from collections.abc import Iterator


from ..lines import BYTES_KEPT, is_data_line
from ..rows import ROW_ERROR, RawRows, row_blocks
from . import Format, register
from ..table import quote
from .jsonshape import RECORD_KEYS, Shape, ShapeWriter, matrix_fields, matrix_shape


#: A blank line or a comment (bytes.strip's white space, then nothing or ``#``): one search a block.
_NOT_DATA = re.compile(rb"(?m)^[ \t\r\x0b\x0c]*(?:#|$)")


class JsonRowError(ValueError):
    """Input that starts like JSON but is not an array or lines of objects."""


def _flatten(obj, prefix: str, out: dict[str, str], scalar_last: bool, shape: Shape | None = None) -> None:
    if isinstance(obj, dict) and shape is not None and sorted(obj) == ["w", "x", "y", "z"]:
        shape.quat_keys[prefix] = list(obj)
    if isinstance(obj, dict):
        for k, v in obj.items():
            _flatten_key(str(k), v, prefix, out, scalar_last, shape)
    elif (form := matrix_shape(obj, prefix.rsplit(".", 1)[-1])) is not None and prefix:
        # A nested array of numbers is a matrix by its shape, never rows of quaternions (SPEC §18).
        names, values = matrix_fields(obj, form)
        out.update({f"{prefix}.{n}": _text(v) for n, v in zip(names, values)})
        if shape is not None:
            shape.packed[prefix] = form
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            _flatten(v, f"{prefix}[{i}]", out, scalar_last, shape)
    else:
        out[prefix] = _text(obj)
        if shape is not None and isinstance(obj, str):
            shape.strings.add(prefix)


def _flatten_key(k: str, v, prefix: str, out: dict[str, str], scalar_last: bool, shape: Shape | None) -> None:
    name = f"{prefix}.{k}" if prefix else k
    own = _own_key(k, v, scalar_last)
    if own is not None:  # quatcli's own keys, under a group's name too ({"Chest": {"quat": …}})
        out.update({f"{prefix}.{n}" if prefix else n: text for n, text in own.items()})
        if shape is not None:
            shape.own.setdefault(prefix, []).append(k)
        return
    if isinstance(v, (dict, list)):
        _flatten(v, name, out, scalar_last, shape)
    else:
        out[name] = _text(v)
        if shape is not None and isinstance(v, str):
            shape.strings.add(name)


def _own_key(k: str, v, scalar_last: bool) -> dict[str, str] | None:
    """quatcli's own JSON keys as its column names, or None."""
    def numbers(x, n):
        return isinstance(x, list) and len(x) == n and all(isinstance(a, (int, float)) for a in x)

    if k == "quat" and numbers(v, 4):
        names = ("qx", "qy", "qz", "qw") if scalar_last else ("qw", "qx", "qy", "qz")
        return dict(zip(names, map(_text, v)))
    if k == "matrix" and isinstance(v, list) and len(v) == 3 and all(numbers(r, 3) for r in v):
        return {f"r{i + 1}{j + 1}": _text(v[i][j]) for i in range(3) for j in range(3)}
    if k == "axis_angle" and isinstance(v, dict) and numbers(v.get("axis"), 3) and "angle" in v:
        return {**dict(zip(("ax", "ay", "az"), map(_text, v["axis"]))), "angle": _text(v["angle"])}
    if k == "rotvec" and numbers(v, 3):
        return dict(zip(("rx", "ry", "rz"), map(_text, v)))
    if k == "euler" and isinstance(v, dict) and isinstance(v.get("seq"), str) and numbers(v.get("angles"), 3):
        seq = v["seq"]
        if len(seq) == 3:
            return {f"{letter}{n}": _text(a) for n, (letter, a) in enumerate(zip(seq, v["angles"]), start=1)}
    if k == "point" and numbers(v, 3):
        return dict(zip(("x", "y", "z"), map(_text, v)))
    return None


def _text(value) -> str:
    if value is None:
        return ""
    if value is True or value is False:
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def flatten(obj, *, scalar_last: bool = False, shape: Shape | None = None) -> dict[str, str]:
    """One JSON object as named text fields.

    >>> flatten({"t": 0.5, "quat": [1, 0, 0, 0], "orientation": {"x": 0, "w": 1}, "tag": "a,b"})
    {'t': '0.5', 'qw': '1', 'qx': '0', 'qy': '0', 'qz': '0', 'orientation.x': '0', 'orientation.w': '1', 'tag': 'a,b'}
    """
    if not isinstance(obj, dict):
        raise JsonRowError(f"expected a JSON object, found {type(obj).__name__} {json.dumps(obj)[:40]}")
    out: dict[str, str] = {}
    try:
        _flatten(obj, "", out, scalar_last, shape)
    except ValueError as exc:  # a 4×4 that is no pose
        raise JsonRowError(str(exc)) from None
    return out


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
                yield from self._lines(complete, line_no, decoder)
            elif complete:  # decoded where it is parsed (a worker, for a long stream)
                yield _Undecoded(line_no, complete)
            line_no += len(complete)
            more = self.stream.readline() if self.line_buffered else self.stream.read(1 << 20)
            if not more:
                break
            buf += more
        if buf:
            yield from self._line(buf, line_no, decoder)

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

    @classmethod
    def _lines(cls, raws: list[bytes], first_line: int, decoder) -> Iterator:
        """(line, value) of each line of a block, or the whole block as one
        :class:`_Decoded` when every line is one JSON value (JSON lines, the
        common case: decoded as one array, no Python call per line), else
        line by line, each bad line named."""
        # A blank or comment line (is_data_line's rule, on bytes) is skipped line by line.
        if len(raws) > 1 and not _NOT_DATA.search(b"\n".join(raws)):
            try:
                values = json.loads(b"[" + b",".join(raws) + b"]")
            except (json.JSONDecodeError, UnicodeDecodeError):
                values = None
            if values is not None and len(values) == len(raws):
                yield _Decoded(first_line, values)
                return
        for i, raw in enumerate(raws):
            yield from cls._line(raw, first_line + i, decoder)

    @staticmethod
    def _line(raw: bytes, line_no: int, decoder) -> Iterator[tuple[int, object]]:
        text = raw.decode("utf-8", BYTES_KEPT).strip()
        if not is_data_line(text):  # blank and comment lines, as in every stream
            return
        try:
            value, end = decoder.raw_decode(text)
        except json.JSONDecodeError as exc:
            yield line_no, JsonRowError(f"not JSON: {exc.msg} at column {exc.colno} ({text[:40]!r})")
            return
        if text[end:].strip():
            yield line_no, JsonRowError(f"expected one JSON object a line, found more after column {end}")
            return
        yield line_no, value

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


class _Decoded:
    """A block of JSON lines decoded whole: its objects, the first on ``first_line``."""

    __slots__ = ("first_line", "values")

    def __init__(self, first_line: int, values: list):
        self.first_line, self.values = first_line, values


def decoded_lines(raws: list[bytes], first_line: int) -> list[tuple[int, object]]:
    """(line, value or JsonRowError) of each data line of a block."""
    out = []
    for item in JsonRowReader._lines(raws, first_line, json.JSONDecoder()):
        if isinstance(item, _Decoded):
            out += enumerate(item.values, start=item.first_line)
        else:
            out.append(item)
    return out


def row_text(value, header: list[str], scalar_last: bool) -> str:
    """One object's row as delimited text in the first object's names
    (``header``), or ROW_ERROR and why it is no row."""
    if isinstance(value, JsonRowError):
        return f"{ROW_ERROR}{value}"
    try:
        fields = flatten(value, scalar_last=scalar_last)
    except JsonRowError as exc:
        return f"{ROW_ERROR}{exc}"
    if list(fields) != header:
        missing = [k for k in header if k not in fields]
        extra = [k for k in fields if k not in header]
        if missing or extra:
            what = (f"missing {', '.join(missing)}" if missing else "") + \
                   ("; " if missing and extra else "") + (f"extra {', '.join(extra)}" if extra else "")
            return f"{ROW_ERROR}expected the keys of the first object, {what}"
    return ",".join(quote(fields[k], ",") for k in header)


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
