
import os

import click
import numpy as np

from ..core.interpolate import ambiguous, nlerp as nlerp_core, opposite, slerp as slerp_core
from ..core.keyframes import METHODS
from ..core.teaching import TEACHING_METHODS
from ..io.table import Block
from .options import (ROTATION, QuatcliCommand, continuous_option, shared_options, stream_options, targets_given,
                      to_option)
from ..engine.keyframe_columns import time_text
from ..engine.resample import resample_stream
from ..engine.runtime import Hemisphere, Reporter, emit, emit_rotations, read_rotations, wants_stream
from ..engine import teaching


@click.command(cls=QuatcliCommand, short_help="Interpolate between two rotations, or resample keyframes.", epilog="""\b
Examples:
  quatcli slerp identity aa:0,0,1,90 --t 0.5
  quatcli slerp identity aa:0,0,1,90 --steps 5 --to euler
  quatcli slerp q:1,0,0,0 aa:0,0,1,270 --steps 3 --long
  quatcli slerp --fps 60 < examples/keyframes.csv
  quatcli slerp --at 0.5,1.25 --at 2 --extrapolate hold < examples/keyframes.csv
  quatcli slerp --at-file examples/camera_stamps.txt --dedupe last < examples/keyframes.csv
  quatcli slerp --fps 30 --method spline --rates body < examples/camera.csv
  quatcli slerp --in-format gltf examples/arm.gltf --fps 4 --animation Wave --to euler
""")
@click.argument("start", required=False, type=ROTATION, metavar="[START|FILE]")
@click.argument("end", required=False, type=ROTATION)
@click.option("--t", "ts", type=float, multiple=True, help="Fraction of the way from START (0) to END (1); repeatable.")
@click.option("--steps", type=click.IntRange(min=1), help="N evenly spaced samples, both ends included.")
@click.option("--long", "long_path", is_flag=True, help="Keep the given signs instead of the shortest path (slerp).")
@click.option("--method", type=click.Choice(METHODS + TEACHING_METHODS), default="slerp", show_default=True,
              help="slerp: constant speed on each segment; nlerp: normalised blend, fast, not constant speed; "
                   "squad: Shoemake's quadrangle, smooth rate (C1); spline: continuous rate and acceleration (C2), "
                   "as scipy's RotationSpline. Numeric columns follow: linear, linear, cubic Hermite, "
                   "natural cubic spline. For teaching: euler (each Euler angle linear, the shorter way "
                   "round), matrix (entries blended, then the nearest rotation; its defect ‖MᵀM − I‖_F "
                   "written), lerp (the raw blend, no flip, not normalised; its norm written; --to quat).")
@click.option("--at", "at_times", metavar="T,T,…", multiple=True,
              help="Keyframes on stdin: sample at these times (repeatable; the lists add up).")
@click.option("--at-file", type=click.Path(exists=True, dir_okay=False), metavar="FILE",
              help="Keyframes on stdin: sample at the times of FILE's time column (another sensor's stamps), in "
                   "FILE's unit (a file of bare times is read as it is).")
@click.option("--dedupe", type=click.Choice(("first", "last")),
              help="Keep the first or the last of keys that share a time [default: an error naming the lines].")
@click.option("--step", "time_step", metavar="DT",
              help="Keyframes on stdin: sample every DT from the first key time, in the time column's unit or "
                   "with one (20ms, 0.5s, 100us).")
@click.option("--fps", type=click.FloatRange(min=0, min_open=True),
              help="Keyframes on stdin: sample F times a second, whatever the time column's unit.")
@click.option("--extrapolate", type=click.Choice(("error", "hold")), default="error", show_default=True,
              help="Query times outside the keyframes: an error, or hold the first and last keyframe.")
@click.option("--rates", type=click.Choice(("body", "world")),
              help="Keyframes: add the angular velocity wx,wy,wz (degrees a second, radians with --radians) "
                   "in the rotating (body, what a gyroscope measures) or the fixed (world) axes.")
@click.option("--start", "grid_start", type=float, metavar="T",
              help="With --step/--fps: the grid's first time [default: the first key's].")
@click.option("--end", "grid_end", type=float, metavar="T",
              help="With --step/--fps: the grid's last time, if it falls on the grid [default: the last key's].")
@click.option("--time-column", metavar="NAME|INDEX",
              help="Keyframes on stdin: the time column [default: t, time, timestamp, stamp or %time, "
                   "else the first column not used by the rotation].")
@click.option("--animation", metavar="NAME|INDEX",
              help="--in-format gltf: the animation to sample [default: the file's only one].")
@to_option("quat")
@continuous_option
@stream_options
@shared_options
def slerp(start, end, ts, steps, long_path, method, at_times, at_file, dedupe, time_step, fps, extrapolate, rates, grid_start, grid_end,
          animation, targets, continuous, stream, settings):
    """Spherical linear interpolation from START to END, or through keyframes on stdin.

    Constant angular speed along the shortest path (at most 180°) unless
    --long. Output starts with a t column. On stdin or in a FILE, rows are
    keyframes with a time column, resampled with --at, --step or --fps;
    output is time, the rotation, then the keyframes' other columns (numbers
    interpolated, text held from the latest key). --method squad or spline
    give a smooth path through the keys (C1, C2) and --rates its angular
    velocity. Two rotations 180° apart have no unique shortest path: a
    warning says so. For teaching, --method euler, matrix and lerp show the
    paths slerp avoids, and --explain prints each segment's dot, flip and ψ.
    """
    reporter = Reporter(settings)
    hemisphere = Hemisphere() if continuous else None
    teaching.check_teaching(method, targets, rates)
    if long_path and method != "slerp":
        raise click.UsageError(f"--long keeps the signs for slerp; --method {method} always takes the shortest path")
    sampling = [name for name, given in (("--at", at_times), ("--at-file", at_file), ("--step", time_step),
                                         ("--fps", fps)) if given not in (None, ())]
    if stream.in_format is None and end is None and (start in (None, "-") or os.path.isfile(start)):
        from .input_format import source_format

        if source_format(stream, [start]) == "gltf":  # a glTF file's rows are its animation's samples
            stream.in_format = "gltf"
    if animation is not None and stream.in_format != "gltf":
        raise click.UsageError("--animation names a glTF file's animation: give --in-format gltf")
    if stream.in_format == "gltf":
        _gltf(start, end, sampling, fps, method, rates, animation, targets, hemisphere, stream, settings, reporter)
        return
    if start is None or start == "-" or (end is None and wants_stream([start], stream)):
        from .input_format import source_format

        if source_format(stream, [start]) in ("colmap", "colmap-bin"):
            _colmap(start, sampling, at_times, time_step, method, rates, long_path, extrapolate, (grid_start, grid_end),
                    stream, settings)
            return
        if len(sampling) != 1:
            raise click.UsageError("keyframes on stdin are sampled by exactly one of --at T,T,…, --at-file FILE, "
                                   "--step DT or "
                                   "--fps F" + (f": given {' and '.join(sampling)}" if sampling else ""))
        bounds = [name for name, given in (("--start", grid_start), ("--end", grid_end)) if given is not None]
        if bounds and (at_times or at_file):
            raise click.UsageError(f"{' and '.join(bounds)} bound the --step/--fps grid; --at names its own times")
        if any(not np.isfinite(v) for v in (grid_start, grid_end) if v is not None):
            raise click.UsageError("--start and --end take finite times")
        if grid_start is not None and grid_end is not None and grid_end < grid_start:
            raise click.UsageError(f"--end {grid_end:g} is before --start {grid_start:g}")
        resample_stream(settings, reporter, stream, targets, hemisphere, long_path=long_path,
                        at_text=at_times, step=time_step, fps=fps, extrapolate=extrapolate,
                        bounds=(grid_start, grid_end), rates=rates, method=method,
                        at_file=_stamps(at_file) if at_file else None, dedupe=dedupe,
                        own_form=not targets_given())
        return
    if dedupe:
        raise click.UsageError("--dedupe keeps one of the keyframes on stdin or in a FILE that share a time")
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
    if stream.explain:
        teaching.explain_segments(q, ["START → END"], settings.conv, shortest=not long_path)
    if method in TEACHING_METHODS:
        _teaching_pair(method, start, end, q, t, targets, settings, reporter, hemisphere)
        return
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


def _teaching_pair(method, start, end, q, t, targets, settings, reporter, hemisphere) -> None:
    """A teaching method between two rotation arguments: Euler keys as
    written where they are in --seq."""
    from ..io.literal import parse_rotation

    conv = settings.conv
    written = [parse_rotation(text) for text in (start, end)]
    angles = [teaching.written_angles(np.array([lit.numbers]), lit.seq or conv.input_seq, conv)
              if lit.kind == "euler" or (lit.kind is None and settings.source_kind == "euler" and len(lit.numbers) == 3)
              else None for lit in written]
    a1, a2 = angles if all(a is not None for a in angles) else (None, None)
    n = len(t)
    out, extra = teaching.between(method, np.repeat(q[:1], n, axis=0), np.repeat(q[1:], n, axis=0), t,
                                  conv, None if a1 is None else np.repeat(a1, n, axis=0),
                                  None if a2 is None else np.repeat(a2, n, axis=0))
    blocks, notes = teaching.blocks_of(method, out, extra, targets, conv, hemisphere)

    def label(row):
        return f"t = {time_text(t[row])}"

    for note in notes:
        reporter.note(label(note.row), note)
    emit([Block("t", ["t"], t[:, None]), *blocks], settings, label)


def _gltf(start, end, sampling, fps, method, rates, animation, targets, hemisphere, stream, settings, reporter):
    """A glTF animation sampled by its own samplers' interpolation (SPEC §18)."""
    if sampling != ["--fps"]:
        raise click.UsageError("--in-format gltf samples the animation with --fps F (from 0 to its last key)"
                               + (f", given {' and '.join(sampling)}" if sampling else ""))
    if method != "slerp" or rates:
        raise click.UsageError("--in-format gltf: each channel is sampled by its own sampler's interpolation; "
                               "--method and --rates do not apply")
    if end is not None or not wants_stream([] if start in (None, "-") else [start], stream):
        raise click.UsageError("--in-format gltf reads one glTF or .glb FILE (or stdin)")
    if settings.conv.frame is not None:
        raise click.UsageError("a glTF animation is sampled in glTF's own axes: pipe the samples to quatcli convert "
                               "to change axes or lengths")
    from ..engine.gltf_sampling import sample_animation

    sample_animation(settings, reporter, stream, targets, hemisphere, fps=fps, animation=animation)


def _colmap(start, sampling, at_times, time_step, method, rates, long_path, extrapolate, bounds, stream, settings):
    """COLMAP images through slerp: a valid images.txt out, the camera
    centres interpolated (SPEC §18, engine.colmap_sampling)."""
    import sys

    from ..engine.runtime import DataError
    from ..engine.samples import parse_at

    if not stream.time_column:
        raise click.UsageError("COLMAP images have no time: IMAGE_ID is an index. Name the column to sample by with "
                               "--time-column IMAGE_ID (new images then get IDs after the largest key's)")
    if sampling not in (["--step"], ["--at"]):
        raise click.UsageError("COLMAP images are sampled by --step N or --at T,T,… of the --time-column"
                               + (f", given {' and '.join(sampling)}" if sampling else ""))
    given = [flag for flag, name, bad in (("--rates", "rates", rates), ("--long", "long_path", long_path),
                                          ("--start/--end", "grid_start", any(b is not None for b in bounds)),
                                          ("--to", "targets", targets_given()),
                                          ("--format", "fmt", settings.fmt is not None),
                                          ("an axes change", "frame", settings.conv.frame is not None)) if bad]
    if given or method in TEACHING_METHODS:
        raise click.UsageError(f"slerp on COLMAP images writes images.txt: {' and '.join(given) or '--method ' + method} "
                               "cannot apply")
    from ..engine.colmap_sampling import resample_images
    from ..io.formats.colmap_bin import images_txt, looks_like_images_bin

    path = start if start not in (None, "-") else None
    try:
        if path:
            with open(path, "rb") as f:
                data = f.read()
        else:
            data = sys.stdin.buffer.read()  # through the buffer: the format's peek holds its first bytes
    except OSError as exc:
        raise DataError(f"{path}: {exc.strerror}") from None
    if looks_like_images_bin(data[:4096]):
        try:
            data = images_txt(data)
        except ValueError as exc:
            raise DataError(f"images.bin: {exc}") from None
    try:
        step = float(time_step) if time_step is not None else None
    except ValueError:
        raise click.BadParameter(f"a number of --time-column units expected, found {time_step!r}",
                                 param_hint="--step") from None
    if step is not None and not (np.isfinite(step) and step > 0):
        raise click.BadParameter(f"a positive step expected, found {time_step}", param_hint="--step")
    query = np.array([float(v) for v in parse_at(at_times)]) if at_times else None
    resample_images(data, time_column=stream.time_column, query=query, step=step, method=method,
                    extrapolate=extrapolate, precision=settings.precision)


def _stamps(path: str):
    from ..io.lines import StreamError
    from ..io.stamps import read_stamps
    from ..engine.runtime import DataError

    try:
        return read_stamps(path)
    except StreamError as exc:
        raise DataError(str(exc)) from None
