"""The input's format before the stream is read: what a command that acts
on it (--format nerf from COLMAP, slerp on images.txt) needs to know first."""


def source_format(stream, args) -> str | None:
    """The input's format: --in-format's, else the one its first bytes show
    (the first FILE's, or stdin's, peeked without consuming them)."""
    import os
    import sys

    from ..io import formats

    if stream.in_format:
        return stream.in_format
    try:
        files = [a for a in args if a and a != "-" and os.path.isfile(a)]
        if not files and sys.stdin.isatty():
            return None  # a terminal: nothing to peek at without waiting for the user
        if files:
            with open(files[0], "rb") as f:
                head = f.read(4096)
        elif _regular(sys.stdin):  # a file on stdin, nothing read from it yet: read where it stands, moving nothing
            fd = sys.stdin.fileno()
            head = os.pread(fd, 4096, os.lseek(fd, 0, os.SEEK_CUR))
        elif hasattr(sys.stdin.buffer, "peek"):  # a pipe: what the first read brings, kept in the buffer for the reader
            head = sys.stdin.buffer.peek(4096)[:4096]
        else:
            at = sys.stdin.buffer.tell()
            head = sys.stdin.buffer.read(4096)
            sys.stdin.buffer.seek(at)
    except (OSError, AttributeError, ValueError):
        return None
    found = formats.detect(head)
    return found.name if found else None


def _regular(stream) -> bool:
    import os
    import stat

    try:
        return stat.S_ISREG(os.fstat(stream.fileno()).st_mode)
    except (OSError, AttributeError, ValueError):
        return False
