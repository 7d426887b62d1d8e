"""Input formats other than plain delimited rows, as strategies the row
reader looks up by name or by their first bytes: each yields the same blocks
of (line number, text) rows as :class:`~quatcli.io.reader.RowReader`, and
none imports the reader back (the arrows point down only)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass


@dataclass(frozen=True)
class Format:
    """A reader strategy: ``detects(head)`` says from the stream's first
    bytes whether the stream is in this format, ``open(stream, **options)``
    returns its reader (``line_buffered``, ``scalar_last``, ... as keywords;
    each takes the ones it needs), or ``rewrite(stream)`` returns the stream
    as delimited rows with a one-line header, for the row reader to read
    (a header spread over several lines, as OptiTrack Motive writes it)."""

    name: str
    detects: Callable[[bytes], bool]
    open: Callable | None = None
    rewrite: Callable | None = None
    #: Its files may be binary (a .glb): the reader's refusal of binary input does not apply.
    binary: bool = False


#: The formats, in the order they are tried on a stream's first bytes.
REGISTRY: list[Format] = []


def register(fmt: Format) -> Format:
    REGISTRY.append(fmt)
    return fmt


def by_name(name: str) -> Format:
    return next(f for f in REGISTRY if f.name == name)


def detect(head: bytes) -> Format | None:
    """The first registered format whose signature the head shows."""
    return next((f for f in REGISTRY if f.detects(head)), None)


# images.bin first: its image count's first byte may be a "[" or "{"; tf2_echo before JSON: its log lines start with "[".
from . import colmap_bin, tfecho, colmap, gltf, jsonrows, motive, urdf  # noqa: E402,F401  each registers itself
