"""COLMAP ``images.txt`` (SPEC §4), recognised by its comment header
``IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME``.

After the comments, lines come in pairs: an image line (a world-to-camera
rotation and translation, space-separated), then its POINTS2D line, which
may be empty (an image with no points). Each pair is one row whose last
field, the POINTS2D line, is a *trailer*: written back unchanged on its own
line after the converted image line, so the output is still a COLMAP file.
"""

from __future__ import annotations

import re
from collections.abc import Iterator


from ..lines import BYTES_KEPT, is_data_line
from ..rows import RawRows, row_blocks
from . import Format, register

HEADER = ["IMAGE_ID", "QW", "QX", "QY", "QZ", "TX", "TY", "TZ", "CAMERA_ID", "NAME"]
TRAILER = "POINTS2D[]"
_SIGNATURE = re.compile(rb"^\s*#.*IMAGE_ID,\s*QW,\s*QX,\s*QY,\s*QZ", re.IGNORECASE | re.MULTILINE)
#: The names line of any images.txt-shaped file, quatcli's own ``--to matrix|pose|euler`` output
#: included (``IMAGE_ID, r11, …, tz, CAMERA_ID, NAME``), beside the POINTS2D line that says so.
_NAMES = re.compile(r"^\s*#\s*(IMAGE_ID,.*,\s*CAMERA_ID,\s*NAME)\s*$", re.IGNORECASE)
_OWN = re.compile(rb"^\s*#\s*IMAGE_ID,.*CAMERA_ID,\s*NAME\s*$\s*^\s*#\s*POINTS2D\[\]", re.IGNORECASE | re.MULTILINE)


def looks_like_colmap(head: bytes) -> bool:
    """Whether the first bytes hold COLMAP's images.txt comment header (or
    quatcli's images.txt-shaped output's: other names, the same two lines)."""
    return bool(_SIGNATURE.search(head) or _OWN.search(head))


class ColmapRowReader:
    """The :class:`~quatcli.io.reader.RowReader` interface over images.txt:
    rows are the image lines' fields joined by tabs, then the POINTS2D
    line; the output keeps COLMAP's spaces (``output_delimiter``)."""

    BLOCK_PAIRS = 4096

    def __init__(self, stream, *, line_buffered: bool = False):
        self.stream = stream
        self.line_buffered = line_buffered
        self.header = HEADER + [TRAILER]
        self.header_prefix = "# "
        self.delimiter = "\t"
        self.output_delimiter = " "
        self.trailer = TRAILER
        self.first_line = 0
        #: The comment lines before the first image, written back in their places (SPEC §18).
        self.comments: list[str] = []
        self._pairs = self._read()
        self._pending: list[tuple[int, str]] = []

    def _lines(self) -> Iterator[tuple[int, str]]:
        number = 0
        tail = b""
        while True:
            block = self.stream.readline() if self.line_buffered else self.stream.read(1 << 20)
            if not block:
                break
            *complete, tail = (tail + block).split(b"\n")
            for raw in complete:
                number += 1
                yield number, raw.decode("utf-8", BYTES_KEPT).rstrip("\r")
        if tail:
            yield number + 1, tail.decode("utf-8", BYTES_KEPT).rstrip("\r")

    def _read(self) -> Iterator[tuple[int, str]]:
        lines = self._lines()
        for number, line in lines:
            if not is_data_line(line):
                names = _NAMES.match(line)
                if names:  # the file's own names: COLMAP's, or quatcli's matrix, pose or euler columns
                    self.header = [n.strip() for n in names.group(1).split(",")] + [TRAILER]
                if line.strip():
                    self.comments.append(line)
                continue  # the comments (and any blank line) before the first image
            image = (number, line)
            break
        else:
            return
        while image is not None:
            number, line = image
            points = next(lines, None)
            yield number, "\t".join(line.lstrip("\ufeff").split()) + "\t" + ("" if points is None else points[1])
            image = None
            for later in lines:
                if later[1].strip():
                    image = later
                    break

    def header_lines(self, names: list[str], delimiter: str) -> str:
        """The output's header as COLMAP writes it, so the output is read as
        COLMAP again (by quatcli too): the input's comment lines in their
        order, its names line with the output's names."""
        # A quaternion written back is COLMAP's own QW, QX, QY, QZ (as read), not quatcli's names.
        own = f"#   {', '.join(n.upper() if n in ('qw', 'qx', 'qy', 'qz') else n for n in names)}"
        if not any(_NAMES.match(c) for c in self.comments):
            return (f"# Image list with two lines of data per image:\n{own}\n"
                    f"#   POINTS2D[] as (X, Y, POINT3D_ID)\n")
        return "".join((own if _NAMES.match(c) else c) + "\n" for c in self.comments)

    def start(self) -> list[str] | None:
        for number, row in self._pairs:
            self._pending.append((number, row))
            self.first_line = number
            return row.split("\t")
        return None

    def chunks(self) -> Iterator[RawRows]:
        pending, self._pending = self._pending, []
        yield from row_blocks(pending, self._pairs, 1 if self.line_buffered else self.BLOCK_PAIRS)


register(Format("colmap", looks_like_colmap,
                lambda stream, *, line_buffered=False, **_: ColmapRowReader(stream, line_buffered=line_buffered)))
