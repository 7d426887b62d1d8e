"""Keyframes in, samples out (``slerp`` on rows, SPEC §8 and §11): the
grid streams in flat memory a chunk of keys at a time, and each column of a
keyframe comes out as its role says — the rotation by ``--method``, other
rotation groups the same way, numbers and positions interpolated, angles the
short way round the circle, time copies regenerated, counters and text held.

Time has a unit (s, ms, µs, ns): ``--fps`` is per second, ``--step`` in the
time's unit unless it names one, rates per second. Integer stamps stay
integers, exact: times are kept as offsets from the first key's own stamp,
so a nanosecond stamp never passes through a float whole.
"""

from __future__ import annotations

from contextlib import closing
from dataclasses import replace

import click
import numpy as np

from ..core.interpolate import Grid
from ..core.keyframes import Keyframes
from ..core.teaching import TEACHING_METHODS
from ..core.quaternion import InvalidRotationError
from ..io import kinds
from ..io.kinds import Note
from ..io.table import Block
from .keyframe_columns import (UNIT_NAMES, Clock, Extras, keyframe_parts, on_circle, pose_position,
                               rate_names, sub_conventions, time_text)
from .runtime import DataError, Reporter, representation_blocks
from .samples import at_offset, check_samples, euler_range, in_input_range, parse_at, write_in_order
from .teaching import TeachingPath, blocks_of, explain_segments, keys_reading, warn_pairs, written_angles

#: The most samples computed and written at once: the grid streams in
#: blocks this size, so memory is flat however many samples lie between keys.
SAMPLE_BLOCK = 16384

#: Grids of at least this many blocks are computed and rendered by worker
#: processes (rendering text is most of the cost), written in order.
PARALLEL_FROM = 4


class KeyframeSteps:
    """The row step for keyframes: unit quaternions of the rotation and of
    every other group, and times that must be finite and increase strictly,
    across chunks (``last_time``)."""

    def __init__(self, conv, dedupe: str | None = None):
        from .streaming import quats_of

        self.conv = conv
        #: --dedupe: keep the first or the last of keys that share a time (None: an error).
        self.dedupe = dedupe
        self.dropped = 0
        self.quats_of = quats_of
        self.last_time = -np.inf
        #: Per other group's column: written in [0, 360) rather than (−180, 180],
        #: as the first keys write it (an Euler group's headings, ArduPilot's yaw).
        self.positive: list[np.ndarray] | None = None
        #: The same for the rotation's own Euler columns ([0, 360) keys give [0, 360) samples).
        self.main_positive: np.ndarray | None = None

    def __call__(self, layout, values):
        times = values[:, 0]
        before = np.maximum.accumulate(np.concatenate(([self.last_time], times)))[:-1]
        same = times == before
        bad = ~np.isfinite(times) | (times < before) | (same & (self.dedupe is None))
        if bad.any():
            where = f" ({layout.time_name})"

            def describe(i):
                if not np.isfinite(times[i]):
                    return f"a keyframe time{where} must be finite, found {times[i]}"
                if same[i]:
                    return f"key time{where} {time_text(times[i])} repeats the time of the key before it: --dedupe " \
                           "first|last keeps one of the keys that share a time"
                return f"keyframe times{where} must increase strictly, found {time_text(times[i])} after " \
                       f"{time_text(before[i])}"

            raise InvalidRotationError.where(bad, describe)
        # --dedupe: the later keys of a time left out (first), or the earlier (last; the
        # previous chunk's last key, if this chunk's first shares its time, is the caller's).
        left_out = same if self.dedupe == "first" else np.append(same[1:], False)
        self.dropped += int(left_out.sum())
        q, warnings = self.quats_of(layout, values, self.conv)
        at = layout.rotation_at + layout.rotation_width
        extras = values[:, at:at + len(layout.extras)]
        if self.conv.frame is not None and layout.position is not None:
            # A keyframe's position lives in the world axes: it turns with them (SPEC §9).
            place = [layout.extras.index(c) for c in layout.position if c in layout.extras]
            if len(place) == 3:
                extras = extras.copy()
                extras[:, place] = self.conv.frame.points(extras[:, place])
        blocks = [Block("time", ["time"], times[:, None]), Block("quat", [], q), Block("extras", [], extras)]
        if layout.kind == "euler":  # --method euler takes keys written in --seq as written
            blocks.append(Block("written", [], values[:, layout.rotation_at:layout.rotation_at + 3]))
        if self.main_positive is None and len(values):
            self.main_positive = euler_range(values[:, layout.rotation_at:layout.rotation_at + layout.rotation_width],
                                              layout, self.conv.inp.degrees)
        if self.positive is None and len(values):
            self.positive = [euler_range(values[:, sub.rotation_at:sub.rotation_at + sub.rotation_width], sub,
                                             self.conv.inp.degrees) for sub in layout.subs]
        for k, sub in enumerate(layout.subs):
            q_sub, more = self.quats_of(sub, values, replace(self.conv, reading=sub_conventions(sub, self.conv),
                                                               frame=None))
            blocks.append(Block(f"group{k}", [], q_sub))
            warnings += more
        return (blocks, warnings, left_out) if self.dedupe is not None else (blocks, warnings)


class Keys:
    """Keyframes as arrays: time offsets (K,), quaternions (K, 4), the other
    numeric columns (K, M), each other group's quaternions, and the text
    columns (K lists), with their lines."""

    def __init__(self, t, q, extra, text, lines, others=(), written=None):
        self.t, self.q, self.extra, self.text, self.lines = t, q, extra, text, lines
        self.others = list(others)
        self.written = written  # Euler keys' angles as written (radians, in --seq), or None

    def __len__(self) -> int:
        return len(self.t)

    @classmethod
    def join(cls, parts: list["Keys"]) -> "Keys":
        return cls(np.concatenate([p.t for p in parts]), np.concatenate([p.q for p in parts]),
                   np.concatenate([p.extra for p in parts]), [r for p in parts for r in p.text],
                   np.concatenate([p.lines for p in parts]),
                   [np.concatenate(g) for g in zip(*(p.others for p in parts))],
                   None if parts[0].written is None else np.concatenate([p.written for p in parts]))

    def _slice(self, s: slice) -> "Keys":
        return Keys(self.t[s], self.q[s], self.extra[s], self.text[s], self.lines[s], [g[s] for g in self.others],
                    None if self.written is None else self.written[s])

    def last(self, n: int = 1) -> "Keys":
        return self._slice(slice(-n, None))

    def first(self) -> "Keys":
        return self._slice(slice(0, 1))

    def path(self, method: str, long_path: bool, reporter: Reporter | None = None, prefix: str = "",
             conv=None) -> "Path":
        """The core interpolants through these keys: rotation, numbers and
        rates, and each other group. squad's corners (SPEC §8 promises C1)
        are reported."""
        if method in TEACHING_METHODS:
            return TeachingPath(method, self.t, self.q, self.extra, conv, self.written)
        main = Keyframes(self.t, self.q, self.extra, method=method, shortest=not long_path)
        if method == "squad" and reporter is not None:
            for i in main.corners():
                reporter.note(f"{prefix}line {self.lines[i]}", Note(
                    int(i), "squad's angular rate jumps at this keyframe: the times around it are too uneven for "
                            "the turns (--method spline stays smooth)", "squad keyframes had a corner"))
        return Path(main, [Keyframes(self.t, g, method=method) for g in self.others])

    def text_at(self, times: np.ndarray) -> list[list[str]]:
        """Text columns from the latest key at or before each time (SPEC §8)."""
        held = np.clip(np.searchsorted(self.t, times, side="right") - 1, 0, len(self.t) - 1)
        return [self.text[j] for j in held] if self.text and self.text[0] else [[] for _ in held]


class Path:
    """The rotation's interpolant and those of the other groups, sampled together."""

    def __init__(self, main: Keyframes, others: list[Keyframes]):
        self.main, self.others = main, others

    def sample(self, times):
        q, numbers = self.main.sample(times)
        return q, numbers, [o.sample(times) for o in self.others]

    def rates(self, times, frame):
        return self.main.rates(times, frame=frame)


def resample_stream(settings, reporter, stream, targets, hemisphere, *, long_path, at_text, step, fps, extrapolate,
                    bounds=(None, None), rates=None, method="slerp", at_file=None, dedupe=None, own_form=False):
    """Keyframes in, samples out, a chunk of keyframes at a time. --step and
    --fps stream in flat memory, however many samples fall between two keys;
    --at keeps the keyframes, which it may need all of."""
    from .streaming import open_sources
    from .trajectories import check_trajectory_targets

    if settings.fmt == "kitti":
        raise click.UsageError("--format kitti writes [R|t] rows without time: resample first, then "
                               "quatcli convert --format kitti")
    check_trajectory_targets(settings, targets)
    targets = list(targets)  # no --to (own_form): a JSON matrix is sampled as one, chosen as the source opens
    if own_form and not rates and method not in TEACHING_METHODS:
        from .output import keep_stored_form

        keep_stored_form(settings, stream, targets)
    stream.targets = tuple(targets)
    conv = settings.conv
    at = parse_at(at_text) if at_text else None

    accounting = None
    explaining, stream.explain = stream.explain, False  # --explain: the columns, then each segment, and the samples
    with closing(open_sources(settings, reporter, stream, "keyframes",
                              lambda layout: keyframe_parts(layout, targets, conv, rates, method))) as sources:
        for reader, layout, writer, accounting in sources:
            if explaining:
                from .explain import explain

                explain(layout, accounting.prefix)
            accounting.explaining = explaining
            _resample_source(reader, layout, writer, accounting, settings, reporter, targets, hemisphere,
                             long_path=long_path, at=at, step=step, fps=fps, extrapolate=extrapolate, bounds=bounds,
                             rates=rates, method=method, at_file=at_file, dedupe=dedupe)
    if accounting is not None:
        accounting.finish()


def _resample_source(reader, layout, writer, accounting, settings, reporter, targets, hemisphere, *, long_path, at,
                     step, fps, extrapolate, bounds=(None, None), rates=None, method="slerp", at_file=None,
                     dedupe=None):
    from ..io.writer import STATELESS_FORMATS
    from .parallel import workers_wanted
    from .frame_columns import check_one_frame, frame_slots
    from .streaming import evaluated

    conv = settings.conv
    clock = Clock(layout, step_text=step, fps=None if step is not None else fps)
    if clock.unit != "s" and layout.schema is not None and layout.schema.time_unit_from not in (None, "--time-unit"):
        reporter.notice(f"{accounting.prefix}the time column {' + '.join(map(repr, clock.names))} is in {UNIT_NAMES[clock.unit]} "
                        f"(from {layout.schema.time_unit_from}); --fps is per second, --step in "
                        f"{UNIT_NAMES[clock.unit]} (or with a unit: 20ms); --time-unit says otherwise")
    extras = Extras(layout, conv, clock)
    steps = KeyframeSteps(conv, dedupe)
    if at_file is not None:  # another file's stamps (io.stamps.Stamps), in the keys' unit
        at = at_file.texts_in(clock.unit)
    # slerp and nlerp need only the segment's two keys: the grid streams
    # through a chunk of keys at a time. squad's tangents and the spline's
    # solve need the neighbours (all of them, for the spline): those keep
    # the keys, as --at does, and stream only the samples.
    keeps_keys = at is not None or method in ("squad", "spline")
    kept: list[Keys] = []
    last: Keys | None = None  # the newest good keyframe
    recent: Keys | None = None
    grid = None
    next_sample = 0  # index on the grid of the next sample to write
    names = layout.header or [f"column{c + 1}" for c in range(layout.n_fields)]
    text_names = [names[c] for c in layout.shown]
    frames = frame_slots(text_names)  # keys of two frames are two transforms, never blended (SPEC §17)
    sub_conv = [sub_conventions(sub, conv) for sub in layout.subs]
    rate_scale = clock.per_second * (180 / np.pi if conv.degrees else 1.0)
    pose_columns = pose_position(layout, targets)  # --to pose: tx, ty, tz go into [R|t]
    pose_places = [layout.extras.index(c) for c in pose_columns]

    def sample_blocks(times, path: Path, keys: Keys):
        """The output blocks of samples at ``times`` (offsets), and their
        warnings: pure, so a worker process can make them."""
        q, numbers, others = path.sample(times)
        translation = numbers[:, pose_places] if pose_places else None
        own, notes = blocks_of(method, q, path.extra, targets, conv, hemisphere) if method in TEACHING_METHODS \
            else representation_blocks(q, targets, conv, hemisphere, translation)
        own = in_input_range(own, layout, conv, steps.main_positive)
        out = [clock.block(times, layout.value_columns[0]), *own]
        if rates:
            out.append(Block("rates", rate_names(rates, conv), path.rates(times, rates) * rate_scale))
        out += [b for b in extras.blocks(numbers, times, names) if b.anchor not in pose_columns]
        for sub, own_conv, positive, (q_sub, _) in zip(layout.subs, sub_conv, steps.positive or [], others):
            values = kinds.from_quat(sub.kind, q_sub, own_conv, seq=sub.seq)
            if positive is not None and positive.any():
                values = on_circle(values, 360.0 if own_conv.degrees else 2 * np.pi, positive)
            # Each column in its own place, under its own name (SPEC §11).
            out += [Block("group", [names[c]], values[:, j:j + 1], anchor=c) for j, c in enumerate(sub.rotation_columns)]
        if text_names:
            text = keys.text_at(times)
            out = [out[i] if what == "own" else Block("text", text_names[i:j], [r[i:j] for r in text])
                   for what, i, j in layout.arrange([b.anchor for b in out])]
        else:
            out = [out[i] for what, i, _ in layout.arrange([b.anchor for b in out]) if what == "own"]
        check_samples(out, times, clock.text)
        return out, [(f"time {clock.text(times[n.row])}", n) for n in notes]

    def emit(times, path: Path, keys: Keys):
        if not len(times):
            return
        out, notes = sample_blocks(times, path, keys)
        for where, note in notes:
            reporter.note(where, note)
        writer.write(out)

    grid_start, grid_end = bounds
    end_count = None  # the grid's size when --end bounds it

    def emit_grid(seg: Keys, stop, path: Path | None = None):
        nonlocal next_sample
        if end_count is not None:
            stop = min(stop, end_count)
        if next_sample >= stop:
            return
        path = path or seg.path(method, long_path, conv=conv)

        def grid_times(first, last):
            times = grid.times(first, last)
            if clock.integer:
                times = np.round(times)
            # A sample within rounding of the key is the key, at the key's own time
            # (samples further past it are --extrapolate hold's, and keep theirs).
            # Grid times lie in the segment up to rounding (the last key's own
            # sample may sit an ulp before it): the path holds, never refuses, those.
            return np.where(np.abs(times - seg.t[-1]) <= grid.slack(seg.t[-1]), seg.t[-1], times)

        # Lazily: a grid may hold a trillion samples, and stream until the pipe closes.
        ranges = ((first, min(first + SAMPLE_BLOCK, stop)) for first in range(next_sample, stop, SAMPLE_BLOCK))
        if stop - next_sample >= PARALLEL_FROM * SAMPLE_BLOCK and hemisphere is None \
                and writer.fmt in STATELESS_FORMATS and workers_wanted() > 1:
            def work(span):
                times = grid_times(*span)
                out, notes = sample_blocks(times, path, seg)
                return writer.render(out), notes

            write_in_order(ranges, work, workers_wanted(), writer, reporter)
        else:
            for first, last in ranges:
                emit(grid_times(first, last), path, seg)
        next_sample = max(next_sample, stop)

    for result in evaluated(reader, layout, accounting, steps, settings, prepare=clock.prepare(layout)):
        if result.rows:
            by_kind = {b.kind: b.values for b in result.blocks}
            text = [sum(r, []) for r in zip(*(b.values for b in result.blocks if b.kind == "text"))] \
                if layout.shown else [[] for _ in range(result.rows)]
            exact = by_kind.get("exact")
            stamps = clock.stamps(exact)
            offsets = clock.offsets(by_kind["time"][:, 0], stamps)
            if extras.copies and extras.copy_first is None and exact is not None:
                extras.exact_first({c: v for c, v in zip(layout.exact, exact[0])})
            keys = Keys(offsets, by_kind["quat"], extras.read(by_kind["extras"], offsets), text, result.lines,
                        [by_kind[f"group{k}"] for k in range(len(layout.subs))],
                        written_angles(by_kind.get("written"), layout.seq, replace(conv, reading=keys_reading(layout, conv))))
            check_one_frame((last.text if last is not None else []) + text,
                            keys.lines if last is None else np.concatenate([last.lines, keys.lines]),
                            text_names, frames, accounting.prefix)
            if grid is None and at is None:
                origin = keys.t[0] if grid_start is None else clock.offset(grid_start)
                if origin < keys.t[0] and extrapolate != "hold":
                    raise DataError(f"--start {time_text(grid_start)} is before the first keyframe's time "
                                    f"{clock.text(keys.t[0])} (--extrapolate hold holds it)")
                grid = Grid(origin, step=clock.step) if step is not None or fps is None else \
                    Grid(origin, fps=fps, per=clock.per_second)
                if grid_end is not None:
                    end_count = grid.count_until(clock.offset(grid_end))
                # Samples before the first key hold it (--extrapolate hold).
                emit_grid(keys.first(), grid.count_until(keys.t[0], inclusive=False))
            if dedupe == "last" and last is not None and keys.t[0] == last.t[-1]:
                # This chunk's first key shares the time of the last one before: it wins.
                steps.dropped += 1
                last = last._slice(slice(0, -1)) if len(last) > 1 else None
                if kept:
                    kept[-1] = kept[-1]._slice(slice(0, -1))
            seg = keys if last is None else Keys.join([last, keys])
            new_pairs = len(last) - 1 if last is not None else 0  # --dedupe last's second held key: warned already
            warn_pairs(reporter, seg.q[new_pairs:], seg.lines[new_pairs:], long_path, accounting.prefix)
            if getattr(accounting, "explaining", False):
                lines = seg.lines[new_pairs:]
                explain_segments(seg.q[new_pairs:], [f"{accounting.prefix}lines {a}–{b}" for a, b in
                                                      zip(lines[:-1], lines[1:])], conv, shortest=not long_path)
            if keeps_keys:
                kept.append(keys)
            else:
                # A sample at the newest key belongs to the next chunk's
                # segment, unless the stream stops at a bad row here: then
                # every sample up to the last good key goes out first.
                final = bool(result.bad) and accounting.on_error == "fail"
                # With --dedupe last the newest key may yet give way to the next chunk's first:
                # the samples after the key before it wait for the next segment.
                upto = seg.t[-2] if dedupe == "last" and not final and len(seg) > 1 else seg.t[-1]
                if len(seg) > 1 or final:
                    emit_grid(seg, grid.count_until(upto, inclusive=final))
            last = seg.last(2) if dedupe == "last" else keys.last()
            recent = seg.last(2)  # the final segment, for the samples at and past the last key
            steps.last_time = by_kind["time"][-1, 0]
        if result.bad and keeps_keys and at is None and accounting.on_error == "fail" and kept:
            # The stream stops here: the samples up to the last good key go out first.
            every = Keys.join(kept)
            emit_grid(every, grid.count_until(every.t[-1]), every.path(method, long_path, reporter, accounting.prefix, conv))
            kept = []
        accounting.report_bad(result)  # after the good samples before them are out
    if steps.dropped:
        reporter.notice(f"{accounting.prefix}{steps.dropped:,} key{'s' if steps.dropped != 1 else ''} shared a time "
                        f"with another: kept the {dedupe} of each time (--dedupe {dedupe})")
    if last is None:
        return
    if at is not None:
        every = Keys.join(kept)
        path = every.path(method, long_path, reporter, accounting.prefix, conv)
        query = np.array([at_offset(token, clock) for token in at], dtype=np.float64)
        outside = (query < every.t[0]) | (query > every.t[-1])
        if extrapolate == "error" and outside.any():
            first = at[int(np.flatnonzero(outside)[0])]
            raise DataError(f"{'--at-file' if at_file is not None else '--at'}: query time {first} is outside the keyframes' "
                            f"[{clock.text(every.t[0])}, {clock.text(every.t[-1])}]")
        emit(query, path, every)
        return
    if keeps_keys:
        if not kept:
            return
        recent = Keys.join(kept)
    path = recent.path(method, long_path, reporter if keeps_keys else None, accounting.prefix, conv)
    emit_grid(recent, grid.count_until(last.t[-1]), path)
    if grid_end is not None and grid.count_until(clock.offset(grid_end)) > grid.count_until(last.t[-1]):
        if extrapolate != "hold":
            raise DataError(f"--end {time_text(grid_end)} is after the last keyframe's time "
                            f"{clock.text(last.t[-1])} (--extrapolate hold holds it)")
        emit_grid(recent, grid.count_until(clock.offset(grid_end)), path)  # beyond the last key: held
