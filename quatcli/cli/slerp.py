import sys

import click
import numpy as np

from ..core.interpolate import Grid, ambiguous, nlerp as nlerp_core, opposite, slerp as slerp_core
from ..core.keyframes import METHODS, Keyframes
from ..io.kinds import Note
from ..io.literal import LiteralError, parse_numbers
from ..core.quaternion import InvalidRotationError
from ..io.table import Block
from .options import ROTATION, QuatcliCommand, continuous_option, shared_options, stream_options, to_option
from .runtime import (DataError, Hemisphere, Reporter, emit_rotations, read_rotations, representation_blocks,
                      representation_names, wants_stream)

#: The most samples computed and written at once: the grid streams in
#: blocks this size, so memory is flat however many samples lie between keys.
SAMPLE_BLOCK = 16384

#: Grids of at least this many blocks are computed and rendered by worker
#: processes (rendering text is most of the cost), written in order.
PARALLEL_FROM = 4


def write_in_order(tasks, work, workers: int, writer, reporter: Reporter) -> None:
    """``work(task)`` → (rendered bytes, [(where, note)]) for each task, on
    forked workers, written and reported in task order: the output is what
    one process would write."""
    from contextlib import closing

    from .parallel import in_order

    writer.out.flush()
    sys.stderr.flush()
    with closing(in_order(tasks, work, workers)) as results:
        for rendered, notes in results:
            for where, note in notes:
                reporter.note(where, note)
            writer.write_rendered(rendered)


@click.command(cls=QuatcliCommand, epilog="""\b
Examples:
  quatcli slerp identity aa:0,0,1,90 --t 0.5
  quatcli slerp identity aa:0,0,1,90 --steps 5 --to euler
  quatcli slerp q:1,0,0,0 aa:0,0,1,270 --steps 3 --long
  quatcli slerp --fps 60 < keys.csv
  quatcli slerp --at 0.5,1.25 --at 2 --extrapolate hold < keys.csv
  quatcli slerp --fps 30 --method spline --rates body < camera.csv
""")
@click.argument("start", required=False, type=ROTATION, metavar="[START|FILE]")
@click.argument("end", required=False, type=ROTATION)
@click.option("--t", "ts", type=float, multiple=True, help="Fraction of the way from START (0) to END (1); repeatable.")
@click.option("--steps", type=click.IntRange(min=1), help="N evenly spaced samples, both ends included.")
@click.option("--long", "long_path", is_flag=True, help="Keep the given signs instead of the shortest path (slerp).")
@click.option("--method", type=click.Choice(METHODS), default="slerp", show_default=True,
              help="slerp: constant speed on each segment; nlerp: normalised blend, fast, not constant speed; "
                   "squad: Shoemake's quadrangle, smooth rate (C1); spline: continuous rate and acceleration (C2), "
                   "as scipy's RotationSpline. Numeric columns follow: linear, linear, cubic Hermite, "
                   "natural cubic spline.")
@click.option("--at", "at_times", metavar="T,T,…", multiple=True,
              help="Keyframes on stdin: sample at these times (repeatable; the lists add up).")
@click.option("--step", "time_step", type=click.FloatRange(min=0, min_open=True),
              help="Keyframes on stdin: sample every DT from the first key time.")
@click.option("--fps", type=click.FloatRange(min=0, min_open=True), help="Keyframes on stdin: sample F times a second.")
@click.option("--extrapolate", type=click.Choice(("error", "hold")), default="error", show_default=True,
              help="Query times outside the keyframes: an error, or hold the first and last keyframe.")
@click.option("--rates", type=click.Choice(("body", "world")),
              help="Keyframes: add the angular velocity wx,wy,wz (degrees per time unit, radians with --radians) "
                   "in the rotating (body, what a gyroscope measures) or the fixed (world) axes.")
@click.option("--start", "grid_start", type=float, metavar="T",
              help="With --step/--fps: the grid's first time [default: the first key's].")
@click.option("--end", "grid_end", type=float, metavar="T",
              help="With --step/--fps: the grid's last time, if it falls on the grid [default: the last key's].")
@click.option("--time-column", metavar="NAME|INDEX",
              help="Keyframes on stdin: the time column [default: t, time, timestamp, stamp or %time, "
                   "else the first column not used by the rotation].")
@to_option("quat")
@continuous_option
@stream_options
@shared_options
def slerp(start, end, ts, steps, long_path, method, at_times, time_step, fps, extrapolate, rates, grid_start, grid_end,
          targets, continuous, stream, settings):
    """Spherical linear interpolation from START to END, or through keyframes on stdin.

    Constant angular speed along the shortest path (at most 180°) unless
    --long. Output starts with a t column. On stdin or in a FILE, rows are
    keyframes with a time column, resampled with --at, --step or --fps;
    output is time, the rotation, then the keyframes' other columns (numbers
    interpolated, text held from the latest key). --method squad or spline
    give a smooth path through the keys (C1, C2) and --rates its angular
    velocity. Two rotations 180° apart have no unique shortest path: a
    warning says so.
    """
    reporter = Reporter(settings)
    hemisphere = Hemisphere() if continuous else None
    if long_path and method != "slerp":
        raise click.UsageError(f"--long keeps the signs for slerp; --method {method} always takes the shortest path")
    sampling = [name for name, given in (("--at", at_times), ("--step", time_step), ("--fps", fps))
                if given not in (None, ())]
    if start is None or start == "-" or (end is None and wants_stream([start], stream)):
        if len(sampling) != 1:
            raise click.UsageError("keyframes on stdin are sampled by exactly one of --at T,T,…, --step DT or "
                                   "--fps F" + (f": given {' and '.join(sampling)}" if sampling else ""))
        bounds = [name for name, given in (("--start", grid_start), ("--end", grid_end)) if given is not None]
        if bounds and at_times:
            raise click.UsageError(f"{' and '.join(bounds)} bound the --step/--fps grid; --at names its own times")
        if any(not np.isfinite(v) for v in (grid_start, grid_end) if v is not None):
            raise click.UsageError("--start and --end take finite times")
        if grid_start is not None and grid_end is not None and grid_end < grid_start:
            raise click.UsageError(f"--end {grid_end:g} is before --start {grid_start:g}")
        resample_stream(settings, reporter, stream, targets, hemisphere, long_path=long_path,
                        at_text=at_times, step=time_step, fps=fps, extrapolate=extrapolate,
                        bounds=(grid_start, grid_end), rates=rates, method=method)
        return
    if rates:
        raise click.UsageError("--rates gives the angular velocity through keyframes on stdin or in a FILE")
    if sampling:
        raise click.UsageError(f"{' and '.join(sampling)} {'sample' if len(sampling) > 1 else 'samples'} keyframes "
                               "on stdin; between START and END rotations, give fractions with --t T or --steps N")
    if end is None:
        raise click.UsageError("slerp needs START and END rotations, or keyframes on stdin")
    if bool(ts) == bool(steps):
        raise click.UsageError("give the fractions with --t T (repeatable) or --steps N, one of the two")
    t = np.array(ts, dtype=np.float64) if ts else np.linspace(0.0, 1.0, steps) if steps > 1 else np.zeros(1)
    if not np.isfinite(t).all():
        raise click.BadParameter(f"expected finite fractions, found {', '.join(map(str, ts))}", param_hint="--t")
    q = read_rotations([start, end], settings, reporter)
    if long_path and opposite(q[0], q[1]):
        reporter.warn("the two rotations are q and −q, the same rotation: the long path is a full turn about no "
                      "particular axis, took one about the start's own x axis")
    elif not long_path and ambiguous(q[0], q[1]):
        reporter.warn("the two rotations are 180° apart: no unique shortest path, took the one their signs give")
    # Between two rotations squad and spline have no neighbours to bend
    # towards: both are slerp (SPEC §8).
    if method == "nlerp":
        out = nlerp_core(q[0], q[1], t, canonical=False)
    else:
        out = slerp_core(q[0], q[1], t, shortest=not long_path, canonical=False)
    emit_rotations(out, targets, settings, reporter, leading=[Block("t", ["t"], t[:, None])], hemisphere=hemisphere,
                   label=lambda row: f"t = {time_text(t[row])}")


def _parse_at(at_text) -> np.ndarray:
    try:
        return np.array([v for text in at_text for v in parse_numbers(text)], dtype=np.float64)
    except LiteralError as exc:
        raise click.UsageError(f"--at: {exc}") from None


def resample_stream(settings, reporter, stream, targets, hemisphere, *, long_path, at_text, step, fps, extrapolate,
                    bounds=(None, None), rates=None, method="slerp"):
    """Keyframes in, samples out, a chunk of keyframes at a time. --step and
    --fps stream in flat memory, however many samples fall between two keys;
    --at keeps the keyframes, which it may need all of."""
    from contextlib import closing

    from .streaming import open_sources

    conv = settings.conv
    at = _parse_at(at_text) if at_text else None
    if at is not None and not np.isfinite(at).all():
        raise click.UsageError("--at: expected finite times")
    def names_for(layout):
        return ["time", *representation_names(targets, conv), *rate_names(rates, conv),
                *(layout.header[c] if layout.header else f"column{c + 1}" for c in layout.extras)]

    accounting = None
    with closing(open_sources(settings, reporter, stream, "keyframes", names_for)) as sources:
        for reader, layout, writer, accounting in sources:
            _resample_source(reader, layout, writer, accounting, settings, reporter, targets, hemisphere,
                             long_path=long_path, at=at, step=step, fps=fps, extrapolate=extrapolate, bounds=bounds,
                             rates=rates, method=method)
    if accounting is not None:
        accounting.finish()


def rate_names(rates: str | None, conv) -> list[str]:
    if not rates:
        return []
    return ["wx", "wy", "wz"] if conv.degrees else ["wx[rad]", "wy[rad]", "wz[rad]"]


class Keys:
    """Keyframes as arrays: times (K,), quaternions (K, 4), the other numeric
    columns (K, M) and the text columns (K lists), with their lines."""

    def __init__(self, t, q, extra, text, lines):
        self.t, self.q, self.extra, self.text, self.lines = t, q, extra, text, lines

    def __len__(self) -> int:
        return len(self.t)

    @classmethod
    def join(cls, parts: list["Keys"]) -> "Keys":
        return cls(np.concatenate([p.t for p in parts]), np.concatenate([p.q for p in parts]),
                   np.concatenate([p.extra for p in parts]), [r for p in parts for r in p.text],
                   np.concatenate([p.lines for p in parts]))

    def last(self, n: int = 1) -> "Keys":
        return Keys(self.t[-n:], self.q[-n:], self.extra[-n:], self.text[-n:], self.lines[-n:])

    def first(self) -> "Keys":
        return Keys(self.t[:1], self.q[:1], self.extra[:1], self.text[:1], self.lines[:1])

    def path(self, method: str, long_path: bool, reporter: Reporter | None = None, prefix: str = "") -> Keyframes:
        """The core interpolant through these keys: rotation, numbers and
        rates. squad's corners (SPEC §8 promises C1) are reported."""
        path = Keyframes(self.t, self.q, self.extra, method=method, shortest=not long_path)
        if method == "squad" and reporter is not None:
            for i in path.corners():
                reporter.note(f"{prefix}line {self.lines[i]}", Note(
                    int(i), "squad's angular rate jumps at this keyframe: the times around it are too uneven for "
                            "the turns (--method spline stays smooth)", "squad keyframes had a corner"))
        return path

    def text_at(self, times: np.ndarray) -> list[list[str]]:
        """Text columns from the latest key at or before each time (SPEC §8)."""
        held = np.clip(np.searchsorted(self.t, times, side="right") - 1, 0, len(self.t) - 1)
        return [self.text[j] for j in held] if self.text and self.text[0] else [[] for _ in held]


def _resample_source(reader, layout, writer, accounting, settings, reporter, targets, hemisphere, *, long_path, at,
                     step, fps, extrapolate, bounds=(None, None), rates=None, method="slerp"):
    from .parallel import workers_wanted
    from ..io.writer import STATELESS_FORMATS, render_rows
    from .streaming import evaluated

    conv = settings.conv
    steps = KeyframeSteps(conv)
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
    extra_names = [layout.header[c] if layout.header else f"column{c + 1}" for c in layout.extras]
    text_names = [layout.header[c] if layout.header else f"column{c + 1}" for c in layout.passthrough]
    at_text = layout.insert_at

    def sample_blocks(times, path: Keyframes, keys: Keys):
        """The output blocks of samples at ``times``, and their warnings: pure,
        so a worker process can make them."""
        q, numbers = path.sample(times)
        blocks, notes = representation_blocks(q, targets, conv, hemisphere)
        out = [Block("time", ["time"], times[:, None]), *blocks]
        if rates:
            omega = path.rates(times, frame=rates)
            out.append(Block("rates", rate_names(rates, conv), np.rad2deg(omega) if conv.degrees else omega))
        if extra_names:
            out.append(Block("extras", extra_names, numbers))
        if text_names:
            text = keys.text_at(times)
            before = Block("text", text_names[:at_text], [r[:at_text] for r in text])
            after = Block("text", text_names[at_text:], [r[at_text:] for r in text])
            out = [b for b in (before,) if b.names] + out + [b for b in (after,) if b.names]
        return out, [(f"time {time_text(times[n.row])}", n) for n in notes]

    def emit(times, path: Keyframes, keys: Keys):
        if not len(times):
            return
        out, notes = sample_blocks(times, path, keys)
        for where, note in notes:
            reporter.note(where, note)
        writer.write(out)

    grid_start, grid_end = bounds
    end_count = None  # the grid's size when --end bounds it

    def emit_grid(seg: Keys, stop, path: Keyframes | None = None):
        nonlocal next_sample
        if end_count is not None:
            stop = min(stop, end_count)
        if next_sample >= stop:
            return
        path = path or seg.path(method, long_path)

        def grid_times(first, last):
            times = grid.times(first, last)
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
                return render_rows(out, writer.fmt, writer.precision, writer.delimiter), notes

            write_in_order(ranges, work, workers_wanted(), writer, reporter)
        else:
            for first, last in ranges:
                emit(grid_times(first, last), path, seg)
        next_sample = max(next_sample, stop)

    for result in evaluated(reader, layout, accounting, steps, settings):
        if result.rows:
            by_kind = {b.kind: b.values for b in result.blocks}
            text = [sum(r, []) for r in zip(*(b.values for b in result.blocks if b.kind == "text"))] \
                if text_names else [[] for _ in range(result.rows)]
            keys = Keys(by_kind["time"][:, 0], by_kind["quat"], by_kind["extras"], text, result.lines)
            if grid is None and at is None:
                origin = keys.t[0] if grid_start is None else grid_start
                if origin < keys.t[0] and extrapolate != "hold":
                    raise DataError(f"--start {time_text(origin)} is before the first keyframe's time "
                                    f"{time_text(keys.t[0])} (--extrapolate hold holds it)")
                grid = Grid(origin, step=step, fps=fps)
                if grid_end is not None:
                    end_count = grid.count_until(grid_end)
                # Samples before the first key hold it (--extrapolate hold).
                emit_grid(keys.first(), grid.count_until(keys.t[0], inclusive=False))
            seg = keys if last is None else Keys.join([last, keys])
            warn_pairs(reporter, seg.q, seg.lines, long_path, accounting.prefix)
            if keeps_keys:
                kept.append(keys)
            else:
                # A sample at the newest key belongs to the next chunk's
                # segment, unless the stream stops at a bad row here: then
                # every sample up to the last good key goes out first.
                final = bool(result.bad) and accounting.on_error == "fail"
                if len(seg) > 1 or final:
                    emit_grid(seg, grid.count_until(seg.t[-1], inclusive=final))
            last = keys.last()
            recent = seg.last(2)  # the final segment, for the samples at and past the last key
            steps.last_time = last.t[0]
        if result.bad and keeps_keys and at is None and accounting.on_error == "fail" and kept:
            # The stream stops here: the samples up to the last good key go out first.
            every = Keys.join(kept)
            emit_grid(every, grid.count_until(every.t[-1]), every.path(method, long_path, reporter, accounting.prefix))
            kept = []
        accounting.report_bad(result)  # after the good samples before them are out
    if last is None:
        return
    if at is not None:
        every = Keys.join(kept)
        path = every.path(method, long_path, reporter, accounting.prefix)
        outside = (at < every.t[0]) | (at > every.t[-1])
        if extrapolate == "error" and outside.any():
            first = at[np.flatnonzero(outside)[0]]
            raise DataError(f"--at: query time {first:g} is outside the keyframes' "
                            f"[{every.t[0]:g}, {every.t[-1]:g}]")
        emit(at, path, every)
        return
    if keeps_keys:
        if not kept:
            return
        recent = Keys.join(kept)
    path = recent.path(method, long_path, reporter if keeps_keys else None, accounting.prefix)
    emit_grid(recent, grid.count_until(last.t[0]), path)
    if grid_end is not None and grid.count_until(grid_end) > grid.count_until(last.t[0]):
        if extrapolate != "hold":
            raise DataError(f"--end {time_text(grid_end)} is after the last keyframe's time "
                            f"{time_text(last.t[0])} (--extrapolate hold holds it)")
        emit_grid(recent, grid.count_until(grid_end), path)  # beyond the last key: held


def warn_pairs(reporter: Reporter, q: np.ndarray, lines: np.ndarray, long_path: bool, prefix: str = "") -> None:
    """Neighbouring keyframes whose path is not unique: 180° apart on the
    shortest path, or q and −q exactly on the long one."""
    flagged = opposite(q[:-1], q[1:]) if long_path else ambiguous(q[:-1], q[1:])
    for i in np.flatnonzero(flagged):
        if long_path:
            message = ("keyframes are q and −q, the same rotation: the long path is a full turn about no "
                       "particular axis, took one about the first key's own x axis")
            topic = "keyframe pairs were q and −q"
        else:
            message = "keyframes 180° apart: no unique shortest path, took the one their signs give"
            topic = "keyframe pairs were 180° apart"
        reporter.note(f"{prefix}lines {lines[i]}–{lines[i + 1]}", Note(int(i), message, topic))


def time_text(t: float) -> str:
    """A time in a message, in its shortest round-trip form."""
    return repr(float(t) + 0.0).removesuffix(".0")


class KeyframeSteps:
    """The row step for keyframes: unit quaternions, and times that must be
    finite and increase strictly, across chunks (``last_time``)."""

    def __init__(self, conv):
        from .streaming import quats_of

        self.conv = conv
        self.quats_of = quats_of
        self.last_time = -np.inf

    def __call__(self, layout, values):
        times = values[:, 0]
        before = np.maximum.accumulate(np.concatenate(([self.last_time], times)))[:-1]
        bad = ~np.isfinite(times) | (times <= before)
        if bad.any():
            where = f" ({layout.time_name})"

            def describe(i):
                if not np.isfinite(times[i]):
                    return f"a keyframe time{where} must be finite, found {times[i]}"
                return f"keyframe times{where} must increase strictly, found {time_text(times[i])} after " \
                       f"{time_text(before[i])}"

            raise InvalidRotationError.where(bad, describe)
        q, warnings = self.quats_of(layout, values, self.conv)
        extras = values[:, 1 + layout.rotation_width:]
        if self.conv.frame is not None and layout.header:
            # A keyframe's position (tx,ty,tz, or x,y,z) lives in the world
            # axes: it turns with them (SPEC §9).
            from ..core import names as _names

            extra_names = [layout.header[c] for c in layout.extras]
            try:
                at = _names.find(extra_names, ("tx", "ty", "tz"), "translation") or \
                    _names.find(extra_names, _names.POINT_NAMES, "position")
            except _names.AmbiguousColumns as exc:
                raise click.UsageError(f"{exc}: only one position turns with the axes") from None
            if at:
                extras = extras.copy()
                extras[:, at] = self.conv.frame.points(extras[:, at])
        return [Block("time", ["time"], times[:, None]), Block("quat", [], q), Block("extras", [], extras)], warnings
