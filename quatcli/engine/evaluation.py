"""distance --against FILE: the reference read by its own header, and the
evaluation a SLAM user runs with evo (SPEC §12): rows paired by time as
``evo_ape`` pairs them, and the relative error between poses N frames (or
T seconds) apart as ``evo_rpe`` measures it."""

from __future__ import annotations

from contextlib import closing
from dataclasses import dataclass, replace

import numpy as np

from ..core import pairs
from ..core.quaternion import FloatArray, unit_distance
from ..io.kinds import Note
from ..io.rows import TextSlots
from ..io.schema import TIME_UNITS
from ..io.table import Block
from .keyframe_columns import parse_duration, time_text
from .runtime import DataError, StreamOptions



@dataclass(frozen=True)
class Reading:
    """How --against FILE is read: its own options (--against-columns,
    --against-from, --against-in-format), never stdin's."""

    columns: str | None = None
    source_kind: str | None = None
    in_format: str | None = None


@dataclass(frozen=True)
class Pairing:
    """How rows are paired with FILE's: by time (``tolerance`` text as
    given, in the rows' unit or with a suffix; ``offset`` seconds added to
    the rows' times), and the relative error's interval (``frames`` or
    ``interval`` text, in seconds unless suffixed)."""

    tolerance: str | None = None
    offset: float = 0.0
    frames: int | None = None
    interval: str | None = None
    all_pairs: bool = False

    @property
    def timed(self) -> bool:
        return self.tolerance is not None or self.interval is not None

    @property
    def whole(self) -> bool:
        """Whether the rows must be read whole before any is paired."""
        return self.tolerance is not None or self.frames is not None or self.interval is not None


class Reference:
    """--against FILE's rotations (and times, in seconds, when ``timed``),
    in file order: taken row by row as the input streams, or read whole. A
    bad row in FILE is an error: the reference must be sound."""

    def __init__(self, path: str, settings, reporter, *, timed: bool, time_column: str | None,
                 reading: Reading = Reading()):
        from .streaming import evaluated, open_sources, quats_of

        # FILE is read by its own header: stdin's --from and --in-seq do not reach it (SPEC §12).
        settings = replace(settings, source_kind=reading.source_kind, conv=replace(settings.conv, in_seq=None))
        options = StreamOptions(columns=reading.columns, on_error="fail", extra_time=timed, time_column=time_column,
                                sources=[path], in_format=reading.in_format)
        self.path = path
        self.unit = "s"

        def step(layout, values):
            q, notes = quats_of(layout, values, settings.conv)
            if timed:
                seconds = values[:, -1:] * TIME_UNITS[layout.time_unit]
            else:
                seconds = np.zeros((len(q), 1))
            return [Block("quat", [], q), Block("time", [], seconds)], notes

        self._sources = closing(open_sources(settings, reporter, options, "rotation", lambda _: [], writes_rows=False))
        self._iter = self._read(evaluated, step, settings)
        self._buffer = (np.zeros(0, dtype=np.int64), np.zeros((0, 4)))
        self._whole: tuple[np.ndarray, FloatArray, FloatArray] | None = None
        if timed:
            self.whole()

    def _read(self, evaluated, step, settings):
        with self._sources as sources:
            for reader, layout, _, accounting in sources:
                self.unit = layout.time_unit
                # Only FILE's rotations and times are used: its other columns are not even cut out.
                layout = replace(layout, passthrough=[], trailer=False, exact=[])
                for result in evaluated(reader, layout, accounting, step, settings, on_error="fail", helper=True):
                    if result.bad:
                        line, message = result.bad[0]
                        raise DataError(f"{self.path}: line {line}: {message} (--against needs every row sound)")
                    if result.rows:
                        by_kind = {b.kind: b.values for b in result.blocks}
                        yield result.lines, by_kind["quat"], by_kind["time"][:, 0]

    def whole(self) -> tuple[np.ndarray, FloatArray, FloatArray]:
        """(lines, quaternions, seconds) of every row, in file order."""
        if self._whole is None:
            parts = list(self._iter)
            self._whole = (np.concatenate([p[0] for p in parts]) if parts else np.zeros(0, dtype=np.int64),
                           np.concatenate([p[1] for p in parts]) if parts else np.zeros((0, 4)),
                           np.concatenate([p[2] for p in parts]) if parts else np.zeros(0))
        return self._whole

    @property
    def q(self) -> FloatArray:
        return self.whole()[1]

    @property
    def times(self) -> FloatArray:
        return self.whole()[2]

    def take(self, n: int) -> FloatArray:
        """The next ``n`` rotations of FILE (row by row); fewer rows is an error."""
        lines, q = self._buffer
        while len(q) < n:
            part = next(self._iter, None)
            if part is None:
                raise DataError(f"--against {self.path} has fewer rows than the input: its last row is line "
                                f"{int(lines[-1]) if len(lines) else 0}, the input has more")
            lines, q = np.concatenate((lines, part[0])), np.concatenate((q, part[1]))
        self._buffer = (lines[n:], q[n:])
        return q[:n]

    def left_over(self) -> int:
        return len(self._buffer[1]) + sum(len(p[1]) for p in self._iter)

    def nearest(self, seconds: FloatArray, tolerance: float) -> tuple[np.ndarray, np.ndarray]:
        """(index of the row of FILE nearest in time, whether within
        ``tolerance`` seconds) for each time in seconds."""
        index, gap = pairs.nearest_in_time(self.times, seconds)
        return index, gap <= tolerance


def tolerance_seconds(pairing: Pairing, unit: str) -> float:
    """--match-time in seconds: a bare number is in the rows' time unit."""
    return parse_duration(pairing.tolerance, unit, "--match-time", zero=True) * TIME_UNITS[unit]


@dataclass
class Rows:
    """The input read whole: its result blocks joined (every column, the
    passed-through ones too), and each row's rotation, time in seconds and
    line."""

    blocks: list[Block]
    q: FloatArray
    seconds: FloatArray
    lines: np.ndarray
    unit: str


def joined(results) -> list[Block]:
    """The blocks of several chunks' results, one after another."""
    parts = [r.blocks for r in results if r.rows]
    out = []
    for column in zip(*parts):
        values = [b.values for b in column]
        if all(isinstance(v, np.ndarray) for v in values):
            joined_values = np.concatenate(values)
        elif all(isinstance(v, TextSlots) for v in values):
            joined_values = TextSlots.joined(values)
        else:
            joined_values = [row for v in values for row in v]
        out.append(replace(column[0], values=joined_values))
    return out


def taken(blocks: list[Block], rows: np.ndarray) -> list[Block]:
    """Rows of joined blocks, in the order given (a row may come twice)."""
    def pick(values):
        if isinstance(values, np.ndarray):
            return values[rows]
        if isinstance(values, TextSlots):
            return values.take(rows)
        return [values[i] for i in rows]
    return [replace(b, values=pick(b.values)) for b in blocks]


@dataclass
class Evaluation:
    """What the pairing found: the angles (radians), the input rows they
    are written with, the relative rotations, and what had no partner."""

    angles: FloatArray
    rows: np.ndarray
    relative: FloatArray | None  # None when not asked for
    unmatched_rows: np.ndarray       # input rows with no partner (input the shorter)
    unmatched_reference: np.ndarray  # reference rows with no partner (FILE the shorter)


def evaluate(rows: Rows, reference: Reference, pairing: Pairing, *, relative: bool = True) -> Evaluation:
    """Pair the rows with FILE's, as evo does, and measure: the angle
    between paired rotations (APE), or with a delta between the motions of
    pairs of poses (RPE)."""
    _, ref_q, ref_seconds = reference.whole()
    n_rows, n_ref = len(rows.q), len(ref_q)
    if pairing.tolerance is not None:
        tolerance = tolerance_seconds(pairing, rows.unit)
        ref_index, row_index = pairs.associate(ref_seconds, rows.seconds, tolerance, pairing.offset)
        if len(ref_index) == 0 and n_rows:
            raise DataError(no_pair_message(rows, reference, pairing, tolerance))
    else:
        if n_rows != n_ref:
            raise DataError(f"--against {reference.path} has {n_ref:,} rows and the input {n_rows:,}: rows are "
                            "paired by position without --match-time TOL")
        ref_index = row_index = np.arange(n_rows)
    # Paired by position, the rotations are used as they are: no copy of either file's.
    a, b = (ref_q, rows.q) if pairing.tolerance is None else (ref_q[ref_index], rows.q[row_index])
    if pairing.frames is None and pairing.interval is None:
        angles = unit_distance(b, a)
        turn = pairs.turn_between(a, b) if relative else None
        written = row_index
    else:
        if pairing.frames is not None:
            starts, ends = pairs.frame_pairs(len(a), pairing.frames, all_pairs=pairing.all_pairs)
        else:
            interval = parse_duration(pairing.interval, "s", "--delta-time")
            starts, ends = pairs.time_pairs(ref_seconds[ref_index], interval, all_pairs=pairing.all_pairs)
        if relative:
            angles, motion_a, motion_b = pairs.relative_errors(a, b, starts, ends)
            turn = pairs.error_rotation(motion_a, motion_b)
        else:
            angles, turn = pairs.relative_angles(a, b, starts, ends), None
        written = row_index[ends]
    none = np.zeros(0, dtype=np.int64)
    return Evaluation(angles, written, turn, _left(n_rows, row_index) if n_rows <= n_ref else none,
                      _left(n_ref, ref_index) if n_rows > n_ref else none)


def _left(n: int, paired: np.ndarray) -> np.ndarray:
    """The indices below ``n`` not in ``paired`` (a mask, not a sort)."""
    alone = np.ones(n, dtype=bool)
    alone[paired] = False
    return np.flatnonzero(alone)


def no_pair_message(rows: Rows, reference: Reference, pairing: Pairing, tolerance: float) -> str:
    shifted = rows.seconds + pairing.offset
    ref_seconds = reference.times
    span = f"[{time_text(ref_seconds.min())}, {time_text(ref_seconds.max())}] s" if len(ref_seconds) else "(no rows)"
    return (f"no row has a partner in {reference.path} within {pairing.tolerance} ({time_text(tolerance)} s) in "
            f"time: the rows' times span [{time_text(shifted.min())}, {time_text(shifted.max())}] s (read in "
            f"{rows.unit}{', moved by --time-offset' if pairing.offset else ''}), {reference.path}'s {span} (read "
            f"in {reference.unit}); are they in the same clock? (--time-unit, --time-offset)")


def report_unmatched(evaluation: Evaluation, rows: Rows, reference: Reference, pairing: Pairing,
                     reporter, where) -> None:
    """Each row left without a partner, under one topic after the first few."""
    for i in evaluation.unmatched_rows:
        reporter.note(where(int(rows.lines[i])),
                      Note(0, f"no row of {reference.path} within {pairing.tolerance} of time "
                              f"{time_text(rows.seconds[i])} s (row left out)",
                           "rows had no partner in time, left out"))
    ref_lines = reference.whole()[0]
    for i in evaluation.unmatched_reference:
        reporter.note(f"{reference.path}: line {int(ref_lines[i])}",
                      Note(0, f"no row of the input within {pairing.tolerance} of time "
                              f"{time_text(reference.times[i])} s (FILE has the fewer rows: each of its rows is "
                              "paired, as evo pairs them)", f"rows of {reference.path} had no partner in time"))
