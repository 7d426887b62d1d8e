"""The one row reader: a binary stream in, blocks of rows out, with the
header and delimiter found once. Other formats (COLMAP, JSON) are
strategies it looks up in :mod:`quatcli.io.formats`."""

from __future__ import annotations

import re
from collections.abc import Iterator

import numpy as np

from ..core import names as _names
from . import formats
from .formats.colmap_bin import refuse_binary
from .lines import (BYTES_KEPT, StreamError, check_line_ends, comment_header, detect_delimiter, is_header, is_number,
                    split)
from .memory import keep_freed_memory
from .rows import CHUNK_ROWS, Peeked, RawRows, first_row
from .trajectory import READ_AS


def open_reader(stream, *, line_buffered: bool = False, no_header: bool = False,
                delimiter: str | None | bool = False, scalar_last: bool = False, in_format: str | None = None,
                records: str | None = None):
    """The reader strategy for a binary stream: ``in_format``'s when given
    (--in-format), else the registered format whose signature its first
    bytes show (COLMAP images.bin by its first image, images.txt by its comment header, JSON by a first
    ``[`` or ``{``, Motive by its metadata line), else delimited rows.
    ``records`` (--records KEY) names a JSON document's list of records."""
    head = stream.readline() if line_buffered else stream.read(4096)
    while head.strip() == b"" and head:
        more = stream.readline() if line_buffered else stream.read(4096)
        if not more:
            break
        head += more
    peeked = Peeked(stream, head)
    if in_format in ("tum", "kitti", "euroc"):
        # TUM by position whatever its header; KITTI rows of 12 numbers; EuRoC by its own header, else its names.
        # TUM and KITTI are white-space separated unless --delimiter says otherwise.
        return RowReader(peeked, line_buffered=line_buffered,
                         delimiter=None if in_format != "euroc" and delimiter is False else delimiter,
                         no_header=no_header or in_format in ("tum", "kitti"), names=READ_AS.get(in_format),
                         names_win=in_format == "tum", fields=FIXED_FIELDS.get(in_format))
    fmt = formats.by_name(in_format) if in_format not in (None, "csv") else \
        None if in_format == "csv" else formats.detect(head)
    binary = formats.by_name("colmap-bin")
    if fmt is not None and fmt.name == "colmap" and binary.detects(head):
        fmt = binary  # --in-format colmap on images.bin: COLMAP's binary model
    if fmt is not binary and not (fmt is not None and fmt.binary):
        refuse_binary(head)
    if fmt is not None and fmt.rewrite is not None:
        peeked = fmt.rewrite(peeked)  # a header of several lines made one, then rows as usual
    elif fmt is not None:
        return fmt.open(peeked, line_buffered=line_buffered, scalar_last=scalar_last, records=records)
    return RowReader(peeked, line_buffered=line_buffered, no_header=no_header, delimiter=delimiter)


#: The rows of --in-format tum and kitti: (name, fields, what they are).
FIXED_FIELDS = {"tum": ("tum", 8, "timestamp tx ty tz qx qy qz qw"),
                "kitti": ("kitti", 12, "the 3×4 pose [R|t] row-major: r11 r12 r13 tx r21 r22 r23 ty r31 r32 r33 tz")}


class RowReader:
    """Reads a binary stream: skips comments and blank lines, finds the
    header, and yields the data rows in blocks with their line numbers.

    CRLF endings and a UTF-8 byte-order mark are accepted; bytes that are not
    UTF-8 are replaced, so they reach the row checks (and their errors)
    instead of stopping the stream. ``line_buffered`` reads and yields one
    line at a time, for live pipes. Otherwise the stream is read in blocks of
    about 1 MB, and a block of only data lines is passed on as bytes, never
    split into Python strings. ``no_header`` says the first line is data.
    """

    BLOCK_BYTES = 1 << 20

    def __init__(self, stream, *, chunk_rows: int = CHUNK_ROWS, line_buffered: bool = False,
                 no_header: bool = False, delimiter: str | None | bool = False, names: list[str] | None = None,
                 names_win: bool = False, fields: tuple[str, int, str] | None = None):
        self.stream = stream
        #: --in-format tum|kitti: (format, the fields a row has, what they are), checked on the first row.
        self.fields = fields
        #: --in-format's names for the columns: used where the file names
        #: none, or (``names_win``, TUM) whatever it names.
        self.names, self.names_win = names, names_win
        self.chunk_rows = 1 if line_buffered else chunk_rows
        self.line_buffered = line_buffered
        self.no_header = no_header
        #: --delimiter (None: white space); False: detect it from the first data line.
        self.given_delimiter = delimiter
        self.header: list[str] | None = None
        #: "# " when the header was the last comment line (TUM, EuRoC): the
        #: output header is then written as a comment too.
        self.header_prefix = ""
        self.delimiter: str | None = None
        self.first_line = 0  # the line number of the first data row
        self._next_line = 1  # the number of the next line to be read
        self._blocks = self._byte_blocks()
        self._carry: list[RawRows] = []

    def _byte_blocks(self) -> Iterator[bytes]:
        """Blocks of complete lines, each ending in a newline."""
        if self.line_buffered:
            while True:
                line = self.stream.readline()
                if not line:
                    return
                yield line if line.endswith(b"\n") else line + b"\n"
        tail, blocks = b"", 0
        for got, buffer in self._reads():
            cut = buffer.rfind(b"\n", 0, got) + 1
            if not cut:
                tail += buffer[:got]
                continue
            # One copy of the block's bytes (its lines after the last block's
            # tail), not three: a 100 MB stream's copies were a third of the
            # parent's own time.
            block = tail + memoryview(buffer)[:cut] if tail else bytes(memoryview(buffer)[:cut])
            tail = bytes(memoryview(buffer)[cut:got])
            blocks += 1
            if blocks == 2:  # a long stream
                keep_freed_memory()
            yield block
        if tail:
            yield tail + b"\n"

    def _reads(self) -> Iterator[tuple[int, bytes | bytearray]]:
        """(bytes read, buffer) for each read of the stream, into one reused
        buffer where the stream reads into one (its bytes valid until the next)."""
        if not hasattr(self.stream, "readinto"):
            while block := self.stream.read(self.BLOCK_BYTES):
                yield len(block), block
            return
        buffer = bytearray(self.BLOCK_BYTES)
        view = memoryview(buffer)
        while got := self.stream.readinto(view):
            yield got, buffer

    def _raw(self, block: bytes) -> RawRows:
        start = self._next_line
        # numpy counts a 1 MB block's lines in a fifth of bytes.count's time.
        count = int(np.count_nonzero(np.frombuffer(block, dtype=np.uint8) == 10))
        self._next_line += count
        return RawRows(start, blob=block, count=count)

    def _prelude(self) -> tuple[str | None, list[tuple[int, str]], bytes]:
        """Lines up to the point where the header is decided: the last
        comment before the data, the first data lines (one, or two when the
        header rule must compare them), and the unread rest of the block."""
        comment: str | None = None
        data: list[tuple[int, str]] = []
        buf, pos, first = b"", 0, True
        for block in self._blocks:
            if first and block.startswith(b"\xef\xbb\xbf"):
                block = block[3:]
            first = False
            buf, pos = buf[pos:] + block, 0
            while True:
                end = buf.find(b"\n", pos)
                if end < 0:
                    break
                line = buf[pos:end].decode("utf-8", BYTES_KEPT).rstrip("\r")
                pos = end + 1
                number = self._next_line
                self._next_line += 1
                if not line.strip():
                    continue
                if line.lstrip().startswith("#"):
                    if not data:
                        comment = line
                    continue
                data.append((number, line))
                if self._decided(data):
                    return comment, data, buf[pos:]
        return comment, data, b""

    def _delimiter_of(self, line: str) -> str | None:
        if self.given_delimiter is False:
            return detect_delimiter(line)  # which says lone-CR line ends, as below
        check_line_ends(re.sub(r'"[^"]*"', "", line))
        return self.given_delimiter

    def _check_fields(self, number: int, line: str, fields: list[str]) -> None:
        """--in-format tum|kitti: the first row has the format's fields, or
        the error says what they are and what the row holds (no advice
        about a header the file does not have)."""
        if self.fields is None or len(fields) == self.fields[1]:
            return
        name, count, what = self.fields
        apart = "separated by spaces or tabs" if self.delimiter is None else f"separated by {self.delimiter!r}"
        hint = ""
        if self.delimiter is None and len(fields) == 1 and ("," in line or ";" in line):
            mark = "," if "," in line else ";"
            hint = f"; its fields are separated by {mark!r}: --delimiter '{mark}' reads them"
        raise StreamError(f"line {number}: --in-format {name} reads rows of {count} fields {apart} ({what}), "
                          f"found {len(fields)} ({line.strip()[:80]!r}){hint}")

    def _decided(self, data: list[tuple[int, str]]) -> bool:
        if self.no_header or len(data) >= 2:
            return True
        fields = split(data[0][1], self._delimiter_of(data[0][1]))
        # A line of numbers is data, and one of text with a known name a
        # header; any other needs the next data line to compare with.
        numbers = [is_number(f) for f in fields]
        return all(numbers) or (not any(numbers) and any(_names.is_known(f) for f in fields))

    def start(self) -> list[str] | None:
        """Read up to the first data row and return its fields (None if
        there is none); a header before it is kept in ``header``."""
        comment, data, rest = self._prelude()
        if not data:
            return None
        self.delimiter = self._delimiter_of(data[0][1])
        for number, line in data[1:]:
            check_line_ends(re.sub(r'"[^"]*"', "", line), f"line {number}")
        fields = split(data[0][1], self.delimiter)
        self._check_fields(data[0][0], data[0][1], fields)
        following = split(data[1][1], self.delimiter) if len(data) > 1 else None
        if not self.no_header and is_header(fields, following):
            self.header = fields
            data = data[1:]
        elif not self.no_header:
            self.header = comment_header(comment, self.delimiter, len(fields))
            if self.header is not None:
                self.header_prefix = "# " if comment.lstrip()[1:2].isspace() else "#"
        if self.names is not None and (self.header is None or self.names_win):
            # --in-format: the format's own names for its columns (TUM's by
            # position whatever the file says), the rest by position.
            self.header = (list(self.names) + [f"column{i + 1}" for i in range(len(self.names), len(fields))]
                           )[:max(len(fields), 1)]
            self.header_prefix = "# " if self.names_win else self.header_prefix or "#"
        start_rest = self._next_line
        self._next_line += rest.count(b"\n")  # the lines of the rest, read later
        if data:
            lines = np.array([n for n, _ in data], dtype=np.int64)
            self._carry.append(RawRows(int(lines[0]), rows=[line for _, line in data], lines=lines))
        if rest:
            self._carry.append(RawRows(start_rest, blob=rest, count=rest.count(b"\n")))
        # The first row: in the lines read, or (after a header) in the rest,
        # which stays bytes for the fast path.
        for raw in self._carry_then_stream():
            found = first_row(raw)
            if found is not None:
                check_line_ends(re.sub(r'"[^"]*"', "", found[1]), f"line {found[0]}")  # after a header that ends in LF
                self._carry.insert(0, raw)
                self.first_line = found[0]
                return split(found[1], self.delimiter)
        return None

    def _carry_then_stream(self) -> Iterator[RawRows]:
        while self._carry:
            yield self._carry.pop(0)
        for block in self._blocks:
            yield self._raw(block)

    def chunks(self) -> Iterator[RawRows]:
        """Blocks of rows; split ones hold at most ``chunk_rows`` rows."""
        for raw in self._carry:
            yield from self._limit(raw)
        self._carry = []
        for block in self._blocks:
            yield from self._limit(self._raw(block))

    def _limit(self, raw: RawRows) -> Iterator[RawRows]:
        if raw.rows is None and raw.count <= self.chunk_rows:
            yield raw
            return
        raw.split()
        for i in range(0, len(raw.rows), self.chunk_rows):
            lines = raw.lines[i:i + self.chunk_rows]
            yield RawRows(int(lines[0]), rows=raw.rows[i:i + self.chunk_rows], lines=lines)
