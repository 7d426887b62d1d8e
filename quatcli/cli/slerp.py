import click
import numpy as np

from ..interpolate import ambiguous, grid, resample, slerp as slerp_core
from ..literal import LiteralError, parse_numbers
from ..quaternion import InvalidRotationError
from ..table import Block
from .options import QuatcliCommand, continuous_option, shared_options, stream_options, to_option
from .runtime import (DataError, Hemisphere, Reporter, emit_rotations, read_rotations, representation_blocks,
                      representation_names)


@click.command(cls=QuatcliCommand, epilog="""\b
Examples:
  quatcli slerp identity aa:0,0,1,90 --t 0.5
  quatcli slerp identity aa:0,0,1,90 --steps 5 --to euler
  quatcli slerp q:1,0,0,0 aa:0,0,1,270 --steps 3 --long
  quatcli slerp --fps 60 < keys.csv
  quatcli slerp --at 0.5,1.25 --extrapolate hold < keys.csv
""")
@click.argument("start", required=False)
@click.argument("end", required=False)
@click.option("--t", "ts", type=float, multiple=True, help="Fraction of the way from START (0) to END (1); repeatable.")
@click.option("--steps", type=click.IntRange(min=1), help="N evenly spaced samples, both ends included.")
@click.option("--long", "long_path", is_flag=True, help="Keep the given signs instead of the shortest path.")
@click.option("--at", "at_times", metavar="T,T,…", help="Keyframes on stdin: sample at these times.")
@click.option("--step", "time_step", type=click.FloatRange(min=0, min_open=True),
              help="Keyframes on stdin: sample every DT from the first key time.")
@click.option("--fps", type=click.FloatRange(min=0, min_open=True), help="Keyframes on stdin: sample F times a second.")
@click.option("--extrapolate", type=click.Choice(("error", "hold")), default="error", show_default=True,
              help="Query times outside the keyframes: an error, or hold the first and last keyframe.")
@to_option("quat")
@continuous_option
@stream_options
@shared_options
def slerp(start, end, ts, steps, long_path, at_times, time_step, fps, extrapolate, targets, continuous, stream,
          settings):
    """Spherical linear interpolation from START to END, or through keyframes on stdin.

    Constant angular speed along the shortest path (at most 180°) unless
    --long. Output starts with a t column. On stdin, rows are keyframes with
    a time column (header t or time, or the first column) and are resampled
    with --at, --step or --fps; output is time, then the rotation. Two
    rotations 180° apart have no unique shortest path: a warning says so.
    """
    reporter = Reporter(settings)
    hemisphere = Hemisphere() if continuous else None
    if start is None or start == "-":
        sampling = [o for o in (at_times, time_step, fps) if o is not None]
        if len(sampling) != 1:
            raise click.UsageError("keyframes on stdin need one of --at T,T,…, --step DT or --fps F")
        resample_stream(settings, reporter, stream, targets, hemisphere, long_path=long_path, at_text=at_times,
                        step=time_step or (1.0 / fps if fps else None), extrapolate=extrapolate)
        return
    if end is None:
        raise click.UsageError("slerp needs START and END rotations, or keyframes on stdin")
    if bool(ts) == bool(steps):
        raise click.UsageError("give the fractions with --t T (repeatable) or --steps N, one of the two")
    t = np.array(ts, dtype=np.float64) if ts else np.linspace(0.0, 1.0, steps) if steps > 1 else np.zeros(1)
    if not np.isfinite(t).all():
        raise click.BadParameter(f"expected finite fractions, found {', '.join(map(str, ts))}", param_hint="--t")
    q = read_rotations([start, end], settings, reporter)
    if not long_path and ambiguous(q[0], q[1]):
        reporter.warn("the two rotations are 180° apart: no unique shortest path, took the one their signs give")
    out = slerp_core(q[0], q[1], t, shortest=not long_path, canonical=False)
    emit_rotations(out, targets, settings, reporter, leading=[Block("t", ["t"], t[:, None])], hemisphere=hemisphere,
                   label=lambda row: f"t = {t[row]:g}")


def resample_stream(settings, reporter, stream, targets, hemisphere, *, long_path, at_text, step, extrapolate):
    """Keyframes in, samples out, a chunk of keyframes at a time (flat memory
    with --step/--fps; --at keeps the keyframes, which it may need all of)."""
    from ..stream import parse
    from .streaming import begin_stream, evaluate_chunk

    conv = settings.conv
    own = ["time", *representation_names(targets, conv)]
    started = begin_stream(settings, reporter, stream, "keyframes", lambda _: own)
    if started is None:
        return
    reader, layout, writer, accounting = started
    at = None
    if at_text is not None:
        try:
            at = np.array(parse_numbers(at_text), dtype=np.float64)
        except LiteralError as exc:
            raise click.UsageError(f"--at: {exc}") from None
    keys = KeyframeSteps(conv)
    kept_t, kept_q = [], []
    last = None  # (time, quat, line) of the newest good keyframe
    next_sample = 0  # index of the next grid sample, from the first key time
    first_time = None

    def emit(times, q):
        if len(times):
            blocks, notes = representation_blocks(q, targets, conv, hemisphere)
            for note in notes:
                reporter.note(f"time {times[note.row]!r}", note)
            writer.write([Block("time", ["time"], times[:, None]), *blocks])

    try:
        for raw in reader.chunks():
            chunk = parse(raw, layout)
            accounting.seen += len(chunk.lines)
            result = evaluate_chunk(chunk, layout, keys, strict=settings.strict, on_error=accounting.on_error)
            for line, note in result.warnings:
                reporter.note(f"line {line}", note)
            if result.rows:
                times, q = result.blocks[0].values[:, 0], result.blocks[1].values
                if first_time is None:
                    first_time = times[0]
                seg_t = times if last is None else np.concatenate(([last[0]], times))
                seg_q = q if last is None else np.concatenate((last[1][None], q))
                seg_lines = result.lines if last is None else np.concatenate(([last[2]], result.lines))
                if not long_path:
                    for i in np.flatnonzero(ambiguous(seg_q[:-1], seg_q[1:])):
                        reporter.warn(f"lines {seg_lines[i]}–{seg_lines[i + 1]}: keyframes 180° apart: no unique "
                                      "shortest path, took the one their signs give")
                if at is not None:
                    kept_t.append(times)
                    kept_q.append(q)
                elif len(seg_t) > 1:
                    samples = grid(first_time, seg_t[-1], step)[next_sample:]
                    # Only the last good keyframe may take a sample that rounds
                    # past it; inside the stream, the next chunk will.
                    if not (result.bad and accounting.on_error == "fail"):
                        samples = samples[samples < seg_t[-1]]
                    next_sample += len(samples)
                    emit(samples, resample(seg_t, seg_q, samples, shortest=not long_path, canonical=False))
                last = (times[-1], q[-1], int(result.lines[-1]))
                keys.last_time = last[0]
            for line, message in result.bad:  # after the good samples before them are out
                accounting.bad(line, message)
        if last is None:
            return
        if at is not None:
            try:
                q = resample(np.concatenate(kept_t), np.concatenate(kept_q), at, extrapolate=extrapolate,
                             shortest=not long_path, canonical=False)
            except ValueError as exc:
                raise DataError(f"--at: {exc}") from None
            emit(at, q)
        else:
            tail = grid(first_time, last[0], step)[next_sample:]
            emit(tail, np.repeat(last[1][None], len(tail), axis=0))
    finally:
        writer.close()
    accounting.finish()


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
            def describe(i):
                if not np.isfinite(times[i]):
                    return f"a keyframe time must be finite, found {times[i]}"
                return f"keyframe times must increase strictly, found {times[i]:g} after {before[i]:g}"

            raise InvalidRotationError.where(bad, describe)
        q, warnings = self.quats_of(layout, values, self.conv)
        return [Block("time", ["time"], times[:, None]), Block("quat", [], q)], warnings
