"""What a line of text is to the row reader (SPEC §4): data or not, its
delimiter, its fields (quoted or not), and whether the first line is a
header."""

from __future__ import annotations

import codecs
import re
from collections.abc import Sequence

from ..core import names as _names
from .literal import to_number


#: How bytes become text and back again. Bytes that are not UTF-8 (a Latin-1
#: ``caf\xe9`` in a passed-through column) become lone surrogates when read and
#: the same bytes when written (SPEC §14: never U+FFFD); JSON writes them as
#: ``\udce9`` escapes, which Python's json reads back to the same bytes.
BYTES_KEPT = "surrogateescape"

#: How output text becomes bytes: as :data:`BYTES_KEPT`, and a lone surrogate
#: that no byte was read as (a JSON ``"\ud800"`` escape) as the three bytes
#: UTF-8 would give it (WTF-8), never an encoding error. JSON output escapes
#: it instead, so a JSON document in is the same document out.
BYTES_WRITTEN = "quatcli.written"


def _written(exc: UnicodeError):
    if not isinstance(exc, UnicodeEncodeError):
        raise exc
    text = exc.object[exc.start:exc.end]
    out = bytearray()
    for ch in text:
        code = ord(ch)
        if 0xDC80 <= code <= 0xDCFF:
            out.append(code - 0xDC00)  # a byte read through surrogateescape
        elif 0xD800 <= code <= 0xDFFF:
            out += ch.encode("utf-8", "surrogatepass")
        else:
            raise exc
    return bytes(out), exc.end


codecs.register_error(BYTES_WRITTEN, _written)


class StreamError(ValueError):
    """A problem with the stream as a whole (no row to blame): bad usage of
    --columns, a header that names no rotation, and so on. ``usage`` marks
    the ones that are the command line's fault (exit 2)."""

    def __init__(self, message: str, *, usage: bool = False):
        super().__init__(message)
        self.usage = usage


def is_data_line(line: str) -> bool:
    """A line that holds a row: neither blank nor a ``#`` comment (SPEC §4)."""
    stripped = line.lstrip()
    return bool(stripped) and not stripped.startswith("#")


def detect_delimiter(line: str) -> str | None:
    if '"' in line:
        line = re.sub(r'"[^"]*"', "", line)  # a comma inside quotes delimits nothing
    check_line_ends(line)
    if "," in line:
        return ","
    if "\t" in line:
        return "\t"
    return None


def check_line_ends(line: str, where: str = "the first line") -> None:
    """A carriage return inside the first line (outside quotes): the file's
    lines end in CR alone (classic Mac OS, some exporters), which reads as
    one long line. Said so, not as a row of a strange width."""
    inner = line.rstrip("\r")
    if "\r" in inner:
        k = inner.count("\r")
        raise StreamError(f"{where} holds {k} carriage return{'s' if k != 1 else ''} (CR) and no line feed after "
                          f"{'them' if k != 1 else 'it'}: {LONE_CR}")


#: What lone-CR line ends are, and the command that converts them.
LONE_CR = "lines that end in CR alone are not read; convert them first (tr '\\r' '\\n' < FILE)"


def split(line: str, delimiter: str | None, *, strip: bool = True) -> list[str]:
    """The fields of a line. Fields in double quotes (RFC 4180, as
    spreadsheets export) may hold the delimiter, and "" is a quote.
    ``strip=False`` keeps white space at a field's edges (a passed-through
    field is written as it was read, SPEC §5); only the spaces before a
    quoted field's opening quote are skipped then, as spreadsheets read it."""
    if '"' in line and not strip and delimiter is not None:
        return quoted_split(line, delimiter)
    if '"' in line:
        import csv  # only quoted lines need it

        try:
            row = next(csv.reader([line], delimiter=delimiter or " ", skipinitialspace=True), [])
            return [_edge(f, strip) for f in row if delimiter is not None or f != ""]
        except csv.Error:  # a stray CR or the like: split plainly; the row checks then name it
            pass
    if delimiter is None:
        return line.split()
    fields = line.split(delimiter)
    return [f.strip() for f in fields] if strip else fields


def _edge(field: str, strip: bool) -> str:
    return field.strip() if strip else field


class UnclosedQuote(list):
    """The fields of a line whose double quotes do not close where a field
    ends (``"open,1,0,0,0``, ``"a"b``): the row's error, not its fields."""


_FIELD_PATTERNS: dict[str, re.Pattern] = {}


def quoted_split(line: str, delimiter: str) -> list[str]:
    """RFC 4180 fields of one line, each as written: a quoted field is what
    its quotes hold ("" a quote; spaces outside the quotes are not the
    field's), any other field is its text between delimiters, white space
    and all. An :class:`UnclosedQuote` when a quote opens a field and does
    not close it there: quatcli reads no line break inside quotes."""
    pattern = _FIELD_PATTERNS.get(delimiter)
    if pattern is None:
        d = re.escape(delimiter)
        pattern = _FIELD_PATTERNS[delimiter] = re.compile(
            rf'(?: *"(?P<q>(?:[^"]|"")*)" *|(?P<p>[^{d}]*))(?P<sep>{d}|$)')
    fields, pos = [], 0
    while True:
        m = pattern.match(line, pos)
        quoted, plain = m.group("q"), m.group("p")
        if quoted is None and plain.lstrip(" ").startswith('"'):
            return UnclosedQuote(fields)
        fields.append(quoted.replace('""', '"') if quoted is not None else plain)
        if not m.group("sep"):
            return fields
        pos = m.end()


def split_rows(rows: list[str], delimiter: str | None, *, strip: bool = True) -> list[list[str]]:
    """The fields of many lines: one csv reader for a block with quotes in
    it (a reader per line costs five times as much), else plain splits. An
    unclosed quote would let the reader run on into the next line: then
    every line of the block is split on its own, so a row never takes
    another's fields. ``strip`` as for :func:`split`."""
    if strip and delimiter is not None and any('"' in row for row in rows):
        import csv

        reader = csv.reader(rows, delimiter=delimiter, skipinitialspace=True)
        out = []
        try:
            for fields in reader:
                if reader.line_num != len(out) + 1:
                    break
                out.append([_edge(f, strip) for f in fields])
            else:
                if len(out) == len(rows):
                    return out
        except csv.Error:
            pass
    return [split(row, delimiter, strip=strip) for row in rows]


def delimiter_option(text: str | None) -> str | None | bool:
    """--delimiter's value: one character, ``tab``/``\\t``, or ``space``
    (runs of white space); False when it is not given."""
    if text is None:
        return False
    named = {"tab": "\t", "\\t": "\t", "space": None, " ": None, "whitespace": None}
    if text.lower() in named:
        return named[text.lower()]
    if len(text) != 1 or text in '"\n\r' or text.isalnum() or text in ".-+":
        raise StreamError(f"--delimiter takes one character (or tab, space), not a quote, digit, letter, "
                          f"point or sign; given {text!r}", usage=True)
    return text


def is_number(text: str) -> bool:
    try:
        to_number(text)
    except ValueError:
        return False
    return True


def is_header(fields: list[str], following: list[str] | None) -> bool:
    """SPEC §4: the first line is a header when it holds a known column
    name, or when a field that is a number in the next data line is not a
    number in it; so a data row is never taken for a header. A line with
    numbers in it is data even when a label in it is a known name (a row
    labelled ``t``); a first line with nothing after it is a header only if
    it holds no number at all."""
    has_number = any(is_number(f) for f in fields)
    if not has_number and any(_names.is_known(f) for f in fields):
        return True
    if following is None:
        return not has_number
    # An empty cell is a missing value, not a name: a headerless file whose
    # first row lacks one field is still data.
    return len(following) == len(fields) and any(
        a.strip() and is_number(b) and not is_number(a) for a, b in zip(fields, following))


def comment_header(comment: str | None, delimiter: str | None, n_fields: int) -> list[str] | None:
    """The names in the last comment line before the data (TUM's ``#
    timestamp tx ty tz qx qy qz qw``, EuRoC's ``#timestamp, p_RS_R_x [m],
    …``), when it names as many columns as the rows have and one is known."""
    if comment is None:
        return None
    names = split(comment.lstrip()[1:], delimiter)
    if len(names) == n_fields and any(_names.is_known(n) for n in names):
        return names
    return None


_DECIMAL_COMMA = re.compile(r"[-+]?\d*,\d+(?:[eE][-+]?\d+)?")


def sheet_hint(fields: Sequence[str], delimiter: str | None) -> str:
    """What to add to an error about fields a spreadsheet in a
    decimal-comma locale wrote (``0,7071;0;0;0,7071``), or ""."""
    semicolons = any(";" in f for f in fields)
    commas = delimiter == "," and semicolons or any(_DECIMAL_COMMA.fullmatch(f.strip()) for f in fields)
    if semicolons and commas:
        return " (a sheet with ';' between fields and decimal commas? --decimal , reads it)"
    if semicolons:
        return " (fields separated by ';'? --delimiter ';' reads them)"
    if commas:
        return " (decimal commas? --decimal , reads 0,7071 from a ';'-delimited sheet)"
    return ""
