"""What ``ros2 run tf2_ros tf2_echo`` (and ROS 1's ``tf_echo``) prints, read
as one pose a transform (SPEC §18, issue 30 item 6): its ``- Matrix:``
block is four lines of four numbers that are no quaternions.

Each transform is printed as ``At time T`` (when known), ``- Translation:
[x, y, z]``, ``- Rotation: in Quaternion (xyzw) [x, y, z, w]``, then RPY
and, in ROS 2, the 4×4 matrix. Lines keep their numbers: the quaternion's
line becomes the row ``T,x,y,z,qx,qy,qz,qw`` (ROS's x, y, z, w named so),
the first translation line the header (a comment, the row's names) and
every other line a comment, so a live ``tf2_echo | quatcli --line-buffered``
reads one transform as it is printed.
"""

from __future__ import annotations

import re
from collections.abc import Iterator

from ..lines import BYTES_KEPT
from . import Format, register

_TIME = re.compile(r"^\s*At time\s+(\S+)")
_TRANSLATION = re.compile(r"^\s*-?\s*Translation:\s*\[([^\]]*)\]")
_QUATERNION = re.compile(r"^\s*-\s*Rotation:\s*in Quaternion(?:\s*\(xyzw\))?\s*\[([^\]]*)\]")
NAMES = ("tx", "ty", "tz", "qx", "qy", "qz", "qw")


def looks_like_tf_echo(head: bytes) -> bool:
    """Whether the first bytes hold a tf_echo transform, or (a live pipe's
    first line) start as tf2_echo's log line or its ``At time``."""
    text = head.decode("utf-8", BYTES_KEPT)
    first = text.lstrip().split("\n", 1)[0]
    if "[tf2_echo]" in first or _TIME.match(first):
        return True
    return any(_TRANSLATION.match(line) for line in text.splitlines()) and \
        any(_QUATERNION.match(line) for line in text.splitlines())


class TfEchoRows:
    """The printout as delimited rows, a line for a line (read, readline)."""

    def __init__(self, stream):
        self.stream = stream
        self.buffer = b""
        self.lines = self._lines()
        self.time: str | None = None
        self.translation: list[str] | None = None
        self.header_done = False
        self.timed = False

    def _raw(self) -> Iterator[bytes]:
        while True:
            line = self.stream.readline()
            if not line:
                return
            yield line

    def _lines(self) -> Iterator[bytes]:
        for raw in self._raw():
            line = raw.decode("utf-8", BYTES_KEPT).rstrip("\r\n")
            yield (self._line(line) + "\n").encode("utf-8", BYTES_KEPT)

    def _line(self, line: str) -> str:
        if m := _TIME.match(line):
            self.time = m.group(1)
            self.timed = self.timed or not self.header_done
            return "# " + line.strip()
        if m := _TRANSLATION.match(line):
            self.translation = [v.strip() for v in m.group(1).split(",")]
            if not self.header_done:
                self.header_done = True
                return "# " + ",".join((("time",) if self.timed else ()) + NAMES)
            return "# " + line.strip()
        if (m := _QUATERNION.match(line)) and self.translation is not None:
            fields = self.translation + [v.strip() for v in m.group(1).split(",")]
            self.translation = None
            return ",".join(([self.time or ""] if self.timed else []) + fields)
        return "# " + line.strip() if line.strip() else ""

    def readline(self) -> bytes:
        if self.buffer:
            cut = self.buffer.find(b"\n") + 1 or len(self.buffer)
            out, self.buffer = self.buffer[:cut], self.buffer[cut:]
            return out
        return next(self.lines, b"")

    def read(self, n: int = -1) -> bytes:
        while n is None or n < 0 or len(self.buffer) < n:
            line = next(self.lines, None)
            if line is None:
                break
            self.buffer += line
        if n is None or n < 0:
            out, self.buffer = self.buffer, b""
        else:
            out, self.buffer = self.buffer[:n], self.buffer[n:]
        return out


register(Format("tf2_echo", looks_like_tf_echo, rewrite=TfEchoRows))
