"""JSON lines a block at a time (SPEC §4, §18). A block whose lines all
share its first line's fixed text is read from its bytes (:mod:`.jsonbytes`);
else, when every object of a block has the first object's layout (the same
keys in the same order, the same list lengths, numbers where it has numbers
and plain strings where it has strings), its fields are taken column by
column from the decoded objects and handed on as numbers, never spelled as
CSV text and parsed again.

What the rows would have been on the row-by-row path (:mod:`.jsonrows`
flattening each object into delimited text) decides everything: a block
this path is not sure to give exactly that for (other keys, a bool or null,
a string with a quote, a control character, a lone surrogate or white space
at its edges, NaN, a number past float64, Euler angles or a 4×4 whose
names or checks depend on their values) takes the row-by-row path whole.
"""

from __future__ import annotations

import re
from operator import itemgetter

import numpy as np

from ..rows import Chunk, RawRows

#: Strings the CSV round trip of the row-by-row path keeps exactly as they
#: are: no quote, control character, line separator or lone surrogate, no
#: white space or ``#`` at an edge. Two regex searches a column: its cells
#: joined, and joined by line breaks (which no safe cell holds).
_UNSAFE = re.compile("[\x00-\x1f\x7f-\x9f\"\u2028\u2029\ud800-\udfff]")
_EDGES = re.compile("(?:^|\n)[ #]|(?: )(?:\n|$)")


def _safe(texts: list[str]) -> bool:
    return not _UNSAFE.search("".join(texts)) and not _EDGES.search("\n".join(texts))

#: Python types of a leaf the layout allows, by the first object's leaf.
_NUMBER, _STRING = frozenset((int, float)), frozenset((str,))


#: False: blocks are decoded by json first (the byte path's own reference in tests).
BYTES = True


class JsonLayout:
    """The first object's layout: its containers (dict keys, list lengths)
    by path, and for each flattened name the path of the leaf it comes from
    and whether that leaf is a number or a string."""

    def __init__(self, dicts, lists, names, leaves, kinds, places=(), n_leaves=0):
        self.dicts, self.lists = dicts, lists
        self.names, self.leaves, self.kinds = names, leaves, kinds
        #: Each name's leaf by its place in the object's text (document order), of ``n_leaves``.
        self.places, self.n_leaves = tuple(places), n_leaves

    @classmethod
    def of(cls, first: dict, header: list[str], scalar_last: bool) -> JsonLayout | None:
        """The layout of the first object, whose flattened names are
        ``header``; None when some name does not come from one leaf alone."""
        from .jsonflat import JsonRowError, flatten
        from .jsonshape import Shape

        dicts, lists, leaves = [], [], []

        def probe(value, path):
            if isinstance(value, dict):
                if "euler" in value:  # its names come from its sequence's letters
                    raise _NotFast
                dicts.append((path, tuple(value)))
                return {k: probe(v, path + (k,)) for k, v in value.items()}
            if isinstance(value, list):
                lists.append((path, len(value)))
                return [probe(v, path + (i,)) for i, v in enumerate(value)]
            kind = _NUMBER if type(value) in (int, float) else _STRING if type(value) is str else None
            if kind is None:  # a bool or null: its text does not tell its leaf
                raise _NotFast
            leaves.append((path, kind))
            # A stand-in of the same type whose text names the leaf.
            return 1_000_000 + len(leaves) if kind is _NUMBER else f"\x01{len(leaves)}\x01"

        shape = Shape("lines", scalar_last=scalar_last)
        try:
            fields = flatten(probe(first, ()), scalar_last=scalar_last, shape=shape)
        except (_NotFast, JsonRowError, ValueError):
            return None
        if list(fields) != header or set(shape.packed.values()) & {"4x4", "flat4x4"}:
            return None  # a 4×4's last row is checked by value
        paths, kinds, places = [], [], []
        for name in header:
            text = fields[name].strip("\x01")
            if not text.isdigit():
                return None
            k = int(text) - (1_000_001 if fields[name][0] != "\x01" else 1)
            if not 0 <= k < len(leaves):
                return None
            paths.append(leaves[k][0])
            kinds.append(leaves[k][1])
            places.append(k)
        if len(set(paths)) != len(paths):
            return None
        return cls(dicts, lists, header, paths, kinds, places, len(leaves))

    def same(self, other: JsonLayout) -> bool:
        """Whether two objects have one layout (their leaves' kinds too)."""
        return (self.dicts, self.lists, self.leaves, self.kinds, self.places) == \
            (other.dicts, other.lists, other.leaves, other.kinds, other.places)

    def block(self, first_line: int, values: list) -> JsonBlock | None:
        """The block's fields column by column, or None unless every object
        has this layout."""
        nodes: dict[tuple, list] = {(): values}

        def column(path: tuple) -> list:
            found = nodes.get(path)
            if found is None:
                found = nodes[path] = list(map(itemgetter(path[-1]), column(path[:-1])))
            return found

        try:
            containers = sorted([(p, dict, keys) for p, keys in self.dicts] + [(p, list, n) for p, n in self.lists],
                                key=lambda c: len(c[0]))
            for path, kind, expected in containers:  # parents before their children
                cells = column(path)
                if set(map(type, cells)) != {kind}:
                    return None
                if set(map(tuple, cells) if kind is dict else map(len, cells)) != {expected}:
                    return None
            columns = []
            for path, kind in zip(self.leaves, self.kinds):
                cells = column(path)
                types = set(map(type, cells))
                if not types <= kind:
                    return None
                columns.append((types, cells))
        except (KeyError, IndexError, TypeError):
            return None
        return JsonBlock(first_line, len(values), columns)


class _NotFast(Exception):
    pass


class JsonLines(RawRows):
    """A block of JSON lines as read, decoded and flattened where it is
    parsed (in a worker, for a long stream): as columns when its objects
    have the first one's layout (``layout``), else row by row as
    :func:`.jsonflat.row_text` spells them, the first object's names
    (``header``) deciding what a row is."""

    #: The most lines of a block: a worker holds its objects decoded (about 4 MB).
    MOST = 4096

    def __init__(self, start: int, raws: list[bytes], header: list[str], scalar_last: bool,
                 layout: JsonLayout | None):
        super().__init__(start, count=len(raws))
        self.text, self.header, self.scalar_last, self.layout = b"\n".join(raws), header, scalar_last, layout

    def _objects(self) -> list[tuple[int, object]]:
        from .jsonflat import decoded_lines

        return decoded_lines(self.text.split(b"\n"), self.start)

    def _text_rows(self, objects) -> RawRows:
        from ..rows import _raw_rows
        from .jsonflat import row_text

        rows = [(line, row_text(value, self.header, self.scalar_last)) for line, value in objects]
        if not rows:  # blank and comment lines only
            return RawRows(self.start, rows=[], lines=np.zeros(0, dtype=np.int64), markers=True)
        return _raw_rows(rows)

    def parse(self, layout) -> Chunk:
        """The chunk of ``layout``'s columns, exactly as the rows' text parses."""
        from ..fastparse import parse

        chunk = self._from_bytes(layout)
        if chunk is not None:
            return chunk
        objects = self._objects()
        if self.layout is not None and len(objects) == self.count and objects and \
                objects[-1][0] - objects[0][0] == self.count - 1:
            block = self.layout.block(self.start, [value for _, value in objects])
            chunk = block.chunk(layout) if block is not None else None
            if chunk is not None:
                return chunk
        return parse(self._text_rows(objects), layout)

    def _from_bytes(self, layout) -> Chunk | None:
        """The chunk read from the bytes by the first line's fixed text
        (:mod:`.jsonbytes`) when that line's object has the stream's first
        object's layout, or None."""
        if self.layout is None or not BYTES:
            return None
        import json

        from .jsonbytes import ByteTemplate, block_chunk

        line = self.text[:self.text.find(b"\n")] if self.count > 1 else self.text
        try:
            value = json.loads(line)
        except (ValueError, UnicodeDecodeError):
            return None
        own = JsonLayout.of(value, self.header, self.scalar_last) if isinstance(value, dict) else None
        if own is None or not own.same(self.layout):
            return None
        template = ByteTemplate.of(line, own)
        return block_chunk(template, self.text, self.count, self.start, layout) if template is not None else None

    def split(self) -> RawRows:
        if self.rows is None:
            rows = self._text_rows(self._objects()).split()
            self.rows, self.lines, self.markers = rows.rows, rows.lines, rows.markers
        return self


class JsonBlock:
    """Decoded objects of one layout as columns: (the cells' Python types,
    the cells) a flattened name, the first on line ``start``."""

    def __init__(self, start: int, count: int, columns: list[tuple[set, list]]):
        self.start, self.count, self.columns = start, count, columns

    def _texts(self, c: int) -> list[str]:
        types, cells = self.columns[c]
        if types <= _STRING:
            return cells
        if types == {float}:
            return list(map(float.__repr__, cells))
        if types == {int}:
            return list(map(int.__str__, cells))
        from .jsonflat import _text

        return list(map(_text, cells))

    def chunk(self, layout) -> Chunk | None:
        """The chunk of ``layout``'s columns, or None where a column is not
        sure to read as its text would."""
        if layout.n_fields != len(self.columns) or layout.trailer or layout.delimiter != ",":
            return None
        n = self.count
        values = np.empty((n, len(layout.value_columns)))
        for j, c in enumerate(layout.value_columns):
            types, cells = self.columns[c]
            if not types <= _NUMBER:
                return None
            try:
                values[:, j] = np.array(cells, dtype=np.float64)
            except (OverflowError, ValueError, TypeError):  # an integer past float64
                return None
        if not np.isfinite(values).all():
            return None
        text = None
        if layout.passthrough:
            columns = []
            for c in layout.passthrough:
                texts = self._texts(c)
                if self.columns[c][0] <= _STRING and not _safe(texts):
                    return None
                columns.append(texts)
            text = list(map(list, zip(*columns)))
        return Chunk(np.arange(self.start, self.start + n), values, {}, text)
