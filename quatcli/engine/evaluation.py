"""distance --against FILE: the reference read by its own header, and the
evaluation a SLAM user runs with evo (SPEC §12): rows paired by time as
``evo_ape`` pairs them, and the relative error between poses N frames (or
T seconds) apart as ``evo_rpe`` measures it."""

from __future__ import annotations

from contextlib import closing
from dataclasses import dataclass, replace

import numpy as np

from ..core import pairs
from ..core.alignment import DegenerateAlignment, Similarity, origin_alignment, umeyama
from ..core.poses import inverse_pose
from ..core.pose_errors import POSITIONAL, absolute_errors, path_pairs, relative_errors
from ..core.quaternion import FloatArray
from ..io.kinds import Note
from ..io.rows import TextSlots
from ..io.schema import TIME_UNITS
from ..io.table import Block
from ..io.ticks import Decimals, joined_decimals
from .joined_rows import joined_text
from .association import associate_exact, driven_pairs, duration_seconds, key_pairs, stamps_of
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
    #: The error's relations (SPEC §16), in the order written.
    relations: tuple[str, ...] = ("angle",)
    #: --delta N --delta-unit m: metres along the path, not frames.
    metres: float | None = None
    pairs_from_reference: bool = False
    #: --align (SE(3) Umeyama), --correct-scale (Sim(3); alone: the scale
    #: only), --align-origin, --n-to-align: the estimate moved onto FILE.
    align: bool = False
    correct_scale: bool = False
    align_origin: bool = False
    n_to_align: int | None = None
    #: --time-offset as written, added exactly.
    offset_text: str | None = None
    #: --match-key NAME: rows paired with FILE's of the same text in NAME (SPEC §17).
    key: str | None = None
    #: By time with the stream driving (align): each row its nearest FILE row,
    #: not evo's rule of the shorter file (distance).
    driven: bool = False

    @property
    def timed(self) -> bool:
        return self.tolerance is not None or self.interval is not None

    @property
    def relative(self) -> bool:
        return self.frames is not None or self.interval is not None or self.metres is not None

    @property
    def aligned(self) -> bool:
        return self.align or self.correct_scale or self.align_origin

    @property
    def positions(self) -> bool:
        """Whether the rows' and FILE's positions are read."""
        return bool(POSITIONAL & set(self.relations)) or self.aligned or self.metres is not None

    @property
    def whole(self) -> bool:
        """Whether the rows must be read whole before any is paired."""
        return self.tolerance is not None or self.relative or self.relations != ("angle",) or self.aligned \
            or self.key is not None

    @property
    def rows_drive(self) -> bool:
        """Whether every pair is a row's (FILE's rows may go unpaired, or twice)."""
        return self.key is not None or self.driven


class Reference:
    """--against FILE's rotations (and times, in seconds, when ``timed``),
    in file order: taken row by row as the input streams, or read whole. A
    bad row in FILE is an error: the reference must be sound."""

    def __init__(self, path: str, settings, reporter, *, timed: bool, time_column: str | None,
                 reading: Reading = Reading(), positions: bool | str = False, key: str | None = None):
        from .streaming import evaluated, open_sources, quats_of, translation_of

        # FILE is read by its own header: stdin's --from and --in-seq do not reach it (SPEC §12).
        settings = replace(settings, source_kind=reading.source_kind, conv=replace(settings.conv, in_seq=None))
        options = StreamOptions(columns=reading.columns, on_error="fail", extra_time=timed, time_column=time_column,
                                sources=[path], in_format=reading.in_format, wants_translation=positions)
        self.path = path
        self.unit = "s"
        self.has_positions = bool(positions)
        self.needs = positions if isinstance(positions, str) else "the pose relation"
        #: FILE's positions (with ``positions``) and its stamps as written (``timed``).
        self.positions: FloatArray | None = None
        self.stamps: Decimals | None = None
        #: --match-key: FILE's keys (bytes); its poses world-to-camera (COLMAP).
        self.key = key
        self.keys: np.ndarray | None = None
        self.world_to_camera = False

        def step(layout, values):
            q, notes = quats_of(layout, values, settings.conv)
            if timed:
                seconds = values[:, -1:] * TIME_UNITS[layout.time_unit]
            else:
                seconds = np.zeros((len(q), 1))
            blocks = [Block("quat", [], q), Block("time", [], seconds)]
            if positions:
                blocks.append(Block("position", [], translation_of(layout, values, settings.conv)))
            return blocks, notes

        self._timed = timed or key is not None  # a text column kept: the time's, or the key's
        self._sources = closing(open_sources(settings, reporter, options, "rotation", lambda _: [], writes_rows=False))
        self._iter = self._read(evaluated, step, settings)
        self._buffer = (np.zeros(0, dtype=np.int64), np.zeros((0, 4)))
        self._whole: tuple[np.ndarray, FloatArray, FloatArray] | None = None
        if timed or key is not None:
            self.whole()

    def _read(self, evaluated, step, settings):
        with self._sources as sources:
            for reader, layout, _, accounting in sources:
                self.unit = layout.time_unit
                if self.has_positions and layout.translation_at is None:
                    raise DataError(f"--against {self.path}: its rows carry no position (a TUM, EuRoC or KITTI row, "
                                    f"tx,ty,tz columns), which {self.needs} needs")
                # Only FILE's rotations, positions and times are used: its other columns are not
                # even cut out, but for the time's text (exact stamps, SPEC §16).
                from .association import world_to_camera
                from .where import find_column

                self.world_to_camera = world_to_camera(reader, layout)
                kept = [layout.value_columns[-1]] if self._timed else []
                if self.key is not None:
                    try:
                        kept = [find_column(self.key, layout.header, layout.n_fields)]
                    except ValueError as exc:
                        raise DataError(f"--against {self.path}: {str(exc).replace('--where: ', '')} "
                                        "(--match-key)") from None
                layout = replace(layout, passthrough=kept, trailer=False, exact=[], where=None)
                for result in evaluated(reader, layout, accounting, step, settings, on_error="fail", helper=True):
                    if result.bad:
                        line, message = result.bad[0]
                        raise DataError(f"{self.path}: line {line}: {message} (--against needs every row sound)")
                    if result.rows:
                        by_kind = {b.kind: b.values for b in result.blocks}
                        yield (result.lines, by_kind["quat"], by_kind["time"][:, 0], by_kind.get("position"),
                               by_kind.get("text"))

    def whole(self) -> tuple[np.ndarray, FloatArray, FloatArray]:
        """(lines, quaternions, seconds) of every row, in file order. The
        stamps' text is read into exact decimals a chunk at a time and let
        go: FILE's text is never held whole."""
        if self._whole is None:
            parts: list[list] = [[], [], [], []]  # lines, q, seconds, positions: a list each, joined one by one
            texts = []
            for lines, q, seconds, positions, text in self._iter:
                for kept, values in zip(parts, (lines, q, seconds, positions)):
                    kept.append(values)
                if self.key is not None:
                    texts.append(text)
                elif self._timed:
                    texts.append(stamps_of(text, self.unit, seconds))
            empty = (np.zeros(0, dtype=np.int64), np.zeros((0, 4)), np.zeros(0), np.zeros((0, 3)))
            whole = []
            for k in range(3 + self.has_positions):
                whole.append(np.concatenate(parts[k]) if parts[k] else empty[k])
                parts[k].clear()  # each kind's chunks let go once joined: one more copy at a time, not four
            self._whole = (whole[0], whole[1], whole[2])
            if self.has_positions:
                self.positions = whole[3]
            if self.key is not None:
                from .association import keys_of

                cells = joined_text(texts)
                self.keys = keys_of(cells.columns[0] if isinstance(cells, TextSlots) else cells)
            elif self._timed:
                self.stamps = joined_decimals(texts) if texts else stamps_of([], self.unit, np.zeros(0))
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
            part = part[:2] if part is not None else None
            if part is None:
                raise DataError(f"--against {self.path} has fewer rows than the input: its last row is line "
                                f"{int(lines[-1]) if len(lines) else 0}, the input has more")
            lines, q = np.concatenate((lines, part[0])), np.concatenate((q, part[1]))
        self._buffer = (lines[n:], q[n:])
        return q[:n]

    def let_go_poses(self) -> None:
        """FILE's rotations and positions dropped once the pairs' are taken
        (its lines and times stay, for what is said of unpaired rows)."""
        lines, _, seconds = self.whole()
        self._whole, self.positions = (lines, np.zeros((0, 4)), seconds), None

    def left_over(self) -> int:
        return len(self._buffer[1]) + sum(len(p[1]) for p in self._iter)


def tolerance_seconds(pairing: Pairing, unit: str) -> float:
    """--match-time in seconds: a bare number is in the rows' time unit."""
    return parse_duration(pairing.tolerance, unit, "--match-time", zero=True) * TIME_UNITS[unit]


@dataclass
class Rows:
    """The input read whole: its result blocks joined (every column, the
    passed-through ones too), and each row's rotation, time in seconds and
    line; its positions and its stamps as written, when asked for."""

    blocks: list[Block]
    q: FloatArray
    seconds: FloatArray
    lines: np.ndarray
    unit: str
    positions: FloatArray | None = None
    stamps: Decimals | None = None
    #: --match-key: each row's key (bytes); the poses world-to-camera (COLMAP).
    keys: np.ndarray | None = None
    world_to_camera: bool = False


@dataclass
class Evaluation:
    """What the pairing found: each relation's errors (angles in radians),
    the input rows they are written with, the relative rotations, what had
    no partner, and the alignment applied to the rows (None: none)."""

    errors: dict[str, FloatArray]
    rows: np.ndarray
    relative: FloatArray | None  # None when not asked for
    unmatched_rows: np.ndarray       # input rows with no partner (input the shorter)
    unmatched_reference: np.ndarray  # reference rows with no partner (FILE the shorter)
    alignment: Similarity | None = None
    aligned_on: int = 0  # how many pairs the alignment was estimated from

    @property
    def angles(self) -> FloatArray:
        return self.errors["angle"]


def paired_indices(rows: Rows, reference: Reference, pairing: Pairing) -> tuple[np.ndarray, np.ndarray]:
    """(FILE's, the rows') indices of the pairs: by time as evo pairs them,
    on exact stamps, or row k with row k."""
    ref_lines, ref_q, _ = reference.whole()
    n_rows, n_ref = len(rows.lines), len(ref_q)
    if pairing.key is not None:
        ref_index, row_index = key_pairs(reference.keys, rows.keys, ref_lines, reference.path)
        if len(ref_index) == 0 and n_rows:
            raise DataError(f"no row has a partner in {reference.path} by {pairing.key}: no key of the rows is "
                            f"one of FILE's (the rows' first is {rows.keys[0].decode('utf-8', 'replace')!r})")
        return ref_index, row_index
    if pairing.tolerance is not None:
        tolerance = duration_seconds(pairing.tolerance, rows.unit)
        associate = driven_pairs if pairing.driven else associate_exact
        ref_index, row_index = associate(reference.stamps, rows.stamps, tolerance, pairing.offset_text)
        if len(ref_index) == 0 and n_rows:
            raise DataError(no_pair_message(rows, reference, pairing, float(tolerance)))
        return ref_index, row_index
    if n_rows != n_ref:
        raise DataError(f"--against {reference.path} has {n_ref:,} rows and the input {n_rows:,}: rows are "
                        "paired by position without --match-time TOL")
    return np.arange(n_ref), np.arange(n_rows)


def aligned(pairing: Pairing, a_q, a_t, b_q, b_t) -> tuple[Similarity | None, int]:
    """The similarity that moves the estimate (b) onto FILE (a), as evo_ape
    finds it: Umeyama on the first --n-to-align pairs' positions (SE(3), or
    Sim(3) with --correct-scale; the scale alone without --align), or the
    first pose onto the first with --align-origin."""
    if not pairing.aligned:
        return None, 0
    if pairing.align_origin and not pairing.correct_scale:
        return origin_alignment(b_q[0], b_t[0], a_q[0], a_t[0]), 1
    n = len(a_t) if pairing.n_to_align is None else min(pairing.n_to_align, len(a_t))
    try:
        found = umeyama(b_t[:n], a_t[:n], with_scale=pairing.correct_scale)
    except DegenerateAlignment as exc:
        raise DataError(f"cannot align: {exc}") from None
    if pairing.correct_scale and not pairing.align:  # evo's -s: the scale, not the pose
        found = Similarity(found.scale, np.array([1.0, 0.0, 0.0, 0.0]), np.zeros(3))
        if pairing.align_origin:  # evo: the scale first, then the first pose onto FILE's first
            origin = origin_alignment(b_q[0], found.scale * b_t[0], a_q[0], a_t[0])
            found = Similarity(found.scale, origin.rotation, origin.translation)
    return found, n


def evaluate(rows: Rows, reference: Reference, pairing: Pairing, *, relative: bool = True,
             paired: tuple | None = None) -> Evaluation:
    """Pair the rows with FILE's, as evo does, align them if asked, and
    measure each relation: between paired poses (APE), or with a delta
    between the motions of pairs of poses (RPE). ``paired``: (FILE's
    indices, the rows' indices, the rows' rotations and positions of each
    pair), found already without the rows held (``rows.q`` unused)."""
    _, ref_q, ref_seconds = reference.whole()
    n_rows, n_ref = len(rows.lines), len(ref_q)
    ref_index, row_index = paired_indices(rows, reference, pairing) if paired is None else paired[:2]
    # Paired by position, the rotations are used as they are: no copy of either file's.
    by_row = pairing.tolerance is None and pairing.key is None
    a = ref_q if by_row else ref_q[ref_index]
    b = paired[2] if paired is not None else rows.q if by_row else rows.q[row_index]
    a_t = b_t = None
    if pairing.positions:
        a_t = reference.positions if by_row else reference.positions[ref_index]
        b_t = paired[3] if paired is not None else rows.positions if by_row else rows.positions[row_index]
        # World-to-camera poses (COLMAP) are compared as cameras: centres C = −Rᵀt (SPEC §17).
        if reference.world_to_camera:
            a, a_t = inverse_pose(a, a_t, canonical=False)
        if rows.world_to_camera:
            b, b_t = inverse_pose(b, b_t, canonical=False)
    if paired is not None and not by_row:
        del ref_q
        reference.let_go_poses()  # each pair's are taken: FILE's own are not held beside them
    alignment, aligned_on = aligned(pairing, a, a_t, b, b_t)
    if alignment is not None:
        # APE of positions alone (trans, point) never looks at the rotations: they are not turned.
        turned = relative or pairing.relative or bool({"angle", "rot", "full"} & set(pairing.relations))
        b, b_t = alignment.apply(b, b_t, rotations=turned)
    if not pairing.relative:
        errors = absolute_errors(a, a_t, b, b_t, pairing.relations)
        turn = pairs.turn_between(a, b) if relative else None
        written = row_index
    else:
        if pairing.frames is not None:
            starts, ends = pairs.frame_pairs(len(a), pairing.frames, all_pairs=pairing.all_pairs)
        elif pairing.metres is not None:
            along = a_t if pairing.pairs_from_reference else b_t
            starts, ends = path_pairs(along, pairing.metres, all_pairs=pairing.all_pairs,
                                      tolerance=0.1 * pairing.metres)
        else:
            interval = parse_duration(pairing.interval, "s", "--delta-time")
            starts, ends = pairs.time_pairs(ref_seconds[ref_index], interval, all_pairs=pairing.all_pairs)
        errors = relative_errors(a, a_t, b, b_t, starts, ends, pairing.relations)
        turn = None
        if relative:
            turn = pairs.error_rotation(pairs.relative_motion(a, starts, ends), pairs.relative_motion(b, starts, ends))
        written = row_index[ends]
    none = np.zeros(0, dtype=np.int64)
    rows_left = n_rows <= n_ref or pairing.rows_drive
    return Evaluation(errors, written, turn, _left(n_rows, row_index) if rows_left else none,
                      _left(n_ref, ref_index) if not rows_left else none, alignment, aligned_on)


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
    if pairing.key is not None:
        if len(evaluation.unmatched_rows):
            count = len(evaluation.unmatched_rows)
            reporter.warn(f"{count:,} row{'s' if count != 1 else ''} had no partner in {reference.path} by "
                          f"{pairing.key} (the first: line {int(rows.lines[evaluation.unmatched_rows[0]])}): left out")
        return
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
