"""Two streams' rows paired by time on exact integers (SPEC §12, §16):
each side's stamps read from their digits (:mod:`quatcli.io.ticks`) in the
finest unit either is written in, the tolerance and the offset in that
unit too, then paired by :func:`quatcli.core.pairs.associate` (evo's rule:
the file with fewer rows is paired, each with the nearest row; the later
at an exact tie). No float of seconds since 1970 decides a pair."""

from __future__ import annotations

import math
import re
from decimal import ROUND_FLOOR, Decimal, InvalidOperation

from dataclasses import dataclass

import click
import numpy as np

from ..core import pairs
from ..core.quaternion import FloatArray
from ..io.schema import TIME_UNITS
from ..io.ticks import Decimals, common_ticks, decimal_exponent, decimals_of

_DURATION = re.compile(r"^\s*([0-9.eE+-]+)\s*(s|ms|us|µs|μs|ns)?\s*$")


def duration_seconds(text: str, unit: str, option: str = "--match-time") -> Decimal:
    """A time given on the command line as an exact decimal of seconds: a
    bare number in ``unit``, or with its own suffix (``10ms``)."""
    m = _DURATION.match(text)
    try:
        value = Decimal(m.group(1)) if m else None
    except InvalidOperation:
        value = None
    if value is None or not value.is_finite() or value < 0:
        raise click.BadParameter(f"expected a time from 0, optionally with a unit (20ms, 0.5s), found {text!r}",
                                 param_hint=option)
    given = {"µs": "us", "μs": "us"}.get(m.group(2), m.group(2)) or unit
    return value.scaleb(round(math.log10(TIME_UNITS[given])))


def stamps_of(cells, unit: str, seconds: np.ndarray) -> Decimals:
    """A time column's text as exact decimals (``seconds``, its floats,
    stand in for a cell that is no plain decimal)."""
    return decimals_of(cells, unit, fallback=seconds / TIME_UNITS[unit])


def associate_exact(reference: Decimals, rows: Decimals, tolerance: Decimal,
                    offset: str | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(reference indices, row indices) paired by time: ``tolerance`` exact
    seconds, ``offset`` (decimal text of seconds) added to the rows' times."""
    moved = offset is not None and Decimal(offset) != 0
    (ref_ticks, row_ticks), k = common_ticks(reference, rows, also=decimal_exponent(offset) if moved else None)
    shift = int(Decimal(offset).scaleb(-k).to_integral_value()) if moved else 0
    within = int(tolerance.scaleb(-k).to_integral_value(ROUND_FLOOR))  # |Δ| ≤ TOL on integers: floor of TOL
    return pairs.associate(ref_ticks, row_ticks, within, shift)


# --- One stream driving, FILE looked up (SPEC §17) -------------------------
#
# Each row of the stream finds its partner in FILE: by position, by the
# nearest stamp, by FILE interpolated at the row's stamp (tf2's
# lookupTransform), or by a key column's exact text. FILE's poses, stamps
# and keys are held (N × a few numbers); the stream's are seen a chunk at
# a time and let go.

#: Stamps are compared in nanoseconds: exact integers, 1970 to 2262 in an int64.
TICK = -9


@dataclass(frozen=True)
class Match:
    """How a stream row finds its partner in FILE: ``how`` is ``row``,
    ``time`` (nearest within ``tolerance``, text as given), ``interpolate``
    (``extrapolate`` ``error`` or ``hold`` outside FILE's span) or ``key``
    (the column named ``key``, exact text)."""

    how: str = "row"
    tolerance: str | None = None
    key: str | None = None
    extrapolate: str = "error"
    #: False: by row because no association was named (refused when both sides have a time).
    named: bool = True

    def explain(self) -> str:
        return {"row": "row by row", "time": f"nearest in time within {self.tolerance}",
                "interpolate": "interpolated at each row's time" + (" (held outside its span)"
                                                                   if self.extrapolate == "hold" else ""),
                "key": f"by {self.key}"}[self.how]


@dataclass
class PoseTable:
    """FILE's poses in file order (sorted by time for ``interpolate``): unit
    quaternions (N, 4) w first, positions (N, 3) (zeros when FILE has none:
    ``has_positions``), their lines, and the stamps in ns (``ticks``) or
    the keys (bytes, with ``key_order`` sorting them) its match uses."""

    path: str
    q: FloatArray
    t: FloatArray
    lines: np.ndarray
    has_positions: bool = True
    ticks: np.ndarray | None = None
    keys: np.ndarray | None = None
    key_order: np.ndarray | None = None
    #: Whether FILE has a time column (by row then needs --match row said).
    timed: bool = False

    def __len__(self) -> int:
        return len(self.q)


def keys_of(cells) -> np.ndarray:
    """A text column's cells as a numpy bytes array (trailing zero bytes are
    padding to numpy, as to :class:`~quatcli.io.rows.TextSlots`)."""
    if isinstance(cells, np.ndarray) and cells.dtype == np.uint8:
        cells = np.ascontiguousarray(cells if cells.shape[1] else np.zeros((len(cells), 1), np.uint8))
        return cells.view(f"S{cells.shape[1]}").ravel()
    return np.array([(row[0] if isinstance(row, (list, tuple)) else row).encode("utf-8", "surrogateescape")
                     for row in cells], dtype="S") if len(cells) else np.zeros(0, dtype="S1")


def ticks_of(cells, unit: str) -> np.ndarray:
    """A time column's cells as int64 ns, exact from their digits."""
    return decimals_of(cells, unit).ticks(TICK)


def sort_by_time(table: PoseTable) -> PoseTable:
    """FILE ordered by its stamps (stably), for interpolation."""
    if len(table.ticks) and np.any(table.ticks[1:] < table.ticks[:-1]):
        order = np.argsort(table.ticks, kind="stable")
        table.q, table.t, table.lines, table.ticks = table.q[order], table.t[order], table.lines[order], table.ticks[order]
    return table


def index_keys(table: PoseTable) -> PoseTable:
    """FILE's keys sorted for look-up; a key FILE holds twice is an error."""
    order = np.argsort(table.keys, kind="stable")
    ordered = table.keys[order]
    twice = np.flatnonzero(ordered[1:] == ordered[:-1])
    if len(twice):
        a, b = order[twice[0]], order[twice[0] + 1]
        name = ordered[twice[0]].decode("utf-8", "surrogateescape")
        from .runtime import DataError

        raise DataError(f"{table.path}: lines {int(table.lines[a])} and {int(table.lines[b])} both have the key "
                        f"{name!r}: a key names one row")
    table.key_order = order
    return table


def tolerance_ticks(text: str, unit: str) -> int:
    """--match-time TOL in ns, floored (|Δ| ≤ TOL on integers)."""
    return int(duration_seconds(text, unit).scaleb(-TICK).to_integral_value(ROUND_FLOOR))


def nearest(table: PoseTable, ticks: np.ndarray, within: int) -> tuple[np.ndarray, np.ndarray]:
    """(FILE index, found) for each stream stamp: the nearest FILE stamp,
    the later at an exact tie, kept if at most ``within`` ns away."""
    index = np.zeros(len(ticks), dtype=np.int64)
    found = np.zeros(len(ticks), dtype=bool)
    rows, partners = pairs.nearest_ticks(np.asarray(ticks, dtype=np.int64), table.ticks, within)
    index[rows], found[rows] = partners, True
    return index, found


def by_key(table: PoseTable, keys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(FILE index, found) for each stream key: the FILE row of that exact text."""
    ordered = table.keys[table.key_order]
    at = np.minimum(np.searchsorted(ordered, keys), max(len(ordered) - 1, 0))
    found = (ordered[at] == keys) if len(ordered) else np.zeros(len(keys), dtype=bool)
    return table.key_order[at] if len(ordered) else np.zeros(len(keys), dtype=np.int64), found


def interpolated(table: PoseTable, ticks: np.ndarray, hold: bool) -> tuple[FloatArray, FloatArray, np.ndarray]:
    """FILE's pose at each stream stamp, as tf2's lookupTransform gives it:
    slerp between the FILE stamps around it, positions linearly; outside
    FILE's span held at its end with ``hold``, else not found."""
    from ..core.interpolate import unit_slerp

    n, ticks = len(table.ticks), np.asarray(ticks, dtype=np.int64)
    inside = (ticks >= table.ticks[0]) & (ticks <= table.ticks[-1]) if n else np.zeros(len(ticks), dtype=bool)
    upper = np.clip(np.searchsorted(table.ticks, ticks, side="right"), 1, max(n - 1, 1))
    lower = upper - 1
    if n < 2:
        upper = lower = np.zeros(len(ticks), dtype=np.int64)
    span = (table.ticks[upper] - table.ticks[lower]).astype(np.float64)
    # Differences of int64 ns are exact; only their ratio is a float.
    u = np.where(span > 0, (ticks - table.ticks[lower]).astype(np.float64) / np.where(span > 0, span, 1.0), 0.0)
    u = np.clip(u, 0.0, 1.0)  # held at the ends outside the span
    q = unit_slerp(table.q[lower], table.q[upper], u)
    t = table.t[lower] + u[:, None] * (table.t[upper] - table.t[lower])
    return q, t, inside | hold


def _seconds(ns) -> str:
    """Integer ns as exact seconds text, trailing zeros dropped."""
    ns = int(ns)
    whole, part = divmod(abs(ns), 10 ** 9)
    return f"{'-' if ns < 0 else ''}{whole}" + (f".{part:09d}".rstrip("0") if part else "")


class FileJoin:
    """FILE joined to the stream's rows as they come, the stream driving:
    :meth:`partners` gives each row of a chunk its FILE pose, and whether
    it has one. Rows without are counted (:attr:`missing`), or with
    ``strict`` an error at the first."""

    def __init__(self, table: PoseTable, match: Match, option: str, strict: bool = False):
        self.table, self.match, self.option, self.strict = table, match, option, strict
        self.seen = 0  # the stream's rows so far (by row: the next FILE row)
        self.missing = 0
        self.slot: int | None = None
        self.unit = "s"
        self.within = 0

    def bind(self, layout) -> None:
        """Where the stream's time or key is among its passed-through text."""
        from .runtime import DataError
        from .where import find_column

        self.unit = layout.time_unit
        if self.match.how == "row":
            if not self.match.named and self.table.timed and layout.schema is not None \
                    and layout.schema.time is not None:
                raise click.UsageError(
                    f"{self.option} {self.table.path}: the rows and FILE both have a time; say how a row finds "
                    "its pose of FILE: --match-time TOL (the nearest), --interpolate (FILE slerped at the row's "
                    "time), --match-key NAME (a column's text), or --match row (row k with row k)")
            return
        if self.match.how == "key":
            try:
                column = find_column(self.match.key, layout.header, layout.n_fields)
            except ValueError as exc:
                raise click.UsageError(str(exc).replace("--where", f"--match-key (the rows)")) from None
        else:
            column = layout.schema.time if layout.schema is not None else None
            if column is None:
                raise click.UsageError(f"{self.option} by time: the rows have no time column (--time-column NAME)")
            self.within = tolerance_ticks(self.match.tolerance, self.unit) if self.match.how == "time" else 0
        if column not in layout.passthrough:
            raise DataError(f"{self.option}: the rows' {layout.column_name(column)} is read as a number, "
                            "not matched as written")
        self.slot = layout.passthrough.index(column)

    def _cells(self, chunk):
        from ..io.rows import TextSlots

        if isinstance(chunk.text, TextSlots):
            return chunk.text.columns[self.slot]
        return [[row[self.slot]] for row in chunk.text]

    def partners(self, chunk) -> tuple[FloatArray, FloatArray, np.ndarray]:
        """(q (n, 4), t (n, 3), found (n,)) for a chunk's rows; a row without
        a partner gets the identity."""
        from .runtime import DataError

        n, table, how = len(chunk.lines), self.table, self.match.how
        if how == "row":
            if self.seen + n > len(table):
                raise DataError(f"{self.option} {table.path} has {len(table):,} rows and the input more (from "
                                f"line {int(chunk.lines[len(table) - self.seen])}): rows are paired by position "
                                "(--match-time, --interpolate or --match-key pair them otherwise)")
            index, found = np.arange(self.seen, self.seen + n), np.ones(n, dtype=bool)
        elif how == "key":
            index, found = by_key(table, keys_of(self._cells(chunk)))
        else:
            try:
                ticks = ticks_of(self._cells(chunk), self.unit)
            except ValueError as exc:
                raise DataError(f"{self.option}: the rows' time: {exc}") from None
            if how == "time":
                index, found = nearest(table, ticks, self.within)
            else:
                q, t, found = interpolated(table, ticks, self.match.extrapolate == "hold")
                self._check(chunk, found, "outside")
                self.seen += n
                return q, t, found
        self.seen += n
        self._check(chunk, found, "none")
        q, t = table.q[index], table.t[index]
        if not found.all():
            q, t = q.copy(), t.copy()
            q[~found], t[~found] = (1.0, 0.0, 0.0, 0.0), 0.0
        return q, t, found

    def _check(self, chunk, found: np.ndarray, why: str) -> None:
        from .runtime import DataError

        alone = np.flatnonzero(~found)
        if not len(alone):
            return
        good = [i for i in alone.tolist() if i not in chunk.errors]
        if not good:
            return
        line = int(chunk.lines[good[0]])
        if why == "outside":
            span = f"[{_seconds(self.table.ticks[0])}, {_seconds(self.table.ticks[-1])}] s" if len(self.table) else "none"
            raise DataError(f"line {line}: its time is outside {self.table.path}'s span {span}: "
                            f"{self.option} --interpolate does not extrapolate (--extrapolate hold holds FILE's "
                            "first and last poses)")
        if self.strict:
            raise DataError(f"line {line}: no partner in {self.table.path} ({self.match.explain()}) "
                            "(--strict makes a row without one an error)")
        self.missing += len(good)

    def finish(self, reporter) -> None:
        """The rows left without a partner, said once; by row, FILE's rows
        left over are an error (the counts differ)."""
        from .runtime import DataError

        if self.match.how == "row" and self.seen != len(self.table):
            raise DataError(f"{self.option} {self.table.path} has {len(self.table):,} rows and the input "
                            f"{self.seen:,}: rows are paired by position (--match-time, --interpolate or "
                            "--match-key pair them otherwise)")
        if self.missing:
            reporter.warn(f"{self.missing:,} row{'s' if self.missing != 1 else ''} had no partner in "
                          f"{self.table.path} ({self.match.explain()}): left out", strict_applies=False)


def file_partners(files):
    """For a plan's FILE steps (SPEC §17): ``prepare``, which appends each
    chunk's partner poses to its values (q, t and a found flag, 8 numbers a
    FILE), and the step's half, which takes them off again as the
    partners by side, and the rows without one (left out, not written)."""
    if not files:
        return None, lambda values: (None, None)

    def prepare(chunk, layout):
        if chunk is None:
            for f in files:
                f.join.bind(layout)
            return
        extra = []
        for f in files:
            q, t, found = f.join.partners(chunk)
            extra += [q, t, found[:, None].astype(np.float64)]
        chunk.values = np.hstack([chunk.values, *extra])

    def partners_of(values):
        width = 8 * len(files)
        own = values[:, values.shape[1] - width:]
        partners, found = {}, np.ones(len(values), dtype=bool)
        for k, f in enumerate(files):
            block = own[:, 8 * k:8 * k + 8]
            partners[f.side] = (block[:, :4], block[:, 4:7])
            found &= block[:, 7] == 1.0
        return partners, ~found

    return prepare, partners_of


def key_pairs(file_keys: np.ndarray, row_keys: np.ndarray, file_lines: np.ndarray,
              path: str) -> tuple[np.ndarray, np.ndarray]:
    """(FILE indices, row indices) of the rows whose key FILE holds, in
    the rows' order: the stream drives (distance, align --match-key)."""
    table = index_keys(PoseTable(path, np.zeros((len(file_keys), 4)), np.zeros((len(file_keys), 3)), file_lines,
                                 keys=file_keys))
    index, found = by_key(table, row_keys)
    return index[found], np.flatnonzero(found)


def driven_pairs(reference: Decimals, rows: Decimals, tolerance: Decimal,
                 offset: str | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(FILE indices, row indices) by time with the stream driving: each row
    with FILE's nearest stamp within ``tolerance`` (exact seconds), the
    later at a tie, whichever file is the longer (align --against; distance
    keeps evo's rule, :func:`associate_exact`)."""
    moved = offset is not None and Decimal(offset) != 0
    (ref_ticks, row_ticks), k = common_ticks(reference, rows, also=decimal_exponent(offset) if moved else None)
    shift = int(Decimal(offset).scaleb(-k).to_integral_value()) if moved else 0
    within = int(tolerance.scaleb(-k).to_integral_value(ROUND_FLOOR))
    rows_found, partners = pairs.nearest_ticks(row_ticks + np.int64(shift), ref_ticks, within)
    return partners, rows_found


def world_to_camera(reader, layout) -> bool:
    """Whether a source's poses are world-to-camera (COLMAP's images.txt):
    the format says so, or its header is COLMAP's."""
    said = getattr(reader, "world_to_camera", None)
    if said is not None:
        return bool(said)
    from ..io.formats.colmap import HEADER

    return bool(layout.header) and list(layout.header[:len(HEADER)]) == HEADER


def key_column(name: str, layout) -> int:
    """The rows' --match-key column, as --columns names it; one read as
    numbers, or none, is bad usage."""
    from .where import find_column

    try:
        column = find_column(name, layout.header, layout.n_fields)
    except ValueError as exc:
        raise click.UsageError(str(exc).replace("--where", "--match-key")) from None
    if column not in layout.passthrough:
        raise click.UsageError(f"--match-key: the rows' {layout.column_name(column)} is read as a number, "
                               "not matched as written")
    return column
