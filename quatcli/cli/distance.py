"""quatcli distance: the angle between rotations, row by row or against a
reference file, paired by time and over intervals as evo pairs them."""

from contextlib import closing
from dataclasses import replace

import click
import numpy as np

from ..core.pairs import turn_between
from ..core.quaternion import unit_distance
from ..io.literal import INPUT_KINDS
from ..io.rows import CHUNK_ROWS
from ..io.table import Block
from ..engine.keyframe_columns import parse_duration
from ..engine.evaluation import Pairing, Reading, Reference, Rows, evaluate, joined, report_unmatched, taken
from .options import IN_FORMATS, ROTATION, KindList, QuatcliCommand, reference_options, shared_options, stream_options
from ..engine.runtime import (DataError, Reporter, StreamOptions, emit, read_rotations, representation_blocks,
                      representation_names, wants_stream)

#: evo's statistics, with the line of the largest (SPEC §12).
SUMMARY = ["n", "mean", "rms", "median", "p95", "min", "max", "std", "max_line"]


@click.command(cls=QuatcliCommand, short_help="The angle between rotations, or a trajectory's error.", epilog="""\b
Examples:
  quatcli distance aa:0,0,1,90 e:ZYX:80,0,0
  quatcli distance identity < examples/keyframes.csv
  quatcli distance --against examples/truth.csv --summary < examples/estimate.csv
  # evo_ape … -r angle_deg and evo_rpe … --delta 1, on a headerless TUM estimate:
  quatcli distance --against examples/truth.tum --match-time 10ms --summary --in-format tum < examples/estimate.tum
  quatcli distance --against examples/truth.tum --match-time 10ms --delta 1 --summary --in-format tum < examples/estimate.tum
""")
@click.argument("rotations", nargs=-1, type=ROTATION)
@reference_options("Rows: each against the same row of FILE (its ground truth), FILE read by its own header.",
                   "With --match-time: the rows' time column.")
@click.option("--against-columns", metavar="A,B,…", help="Which columns of FILE hold its rotation (as --columns).")
@click.option("--against-from", type=click.Choice(INPUT_KINDS, case_sensitive=False),
              help="Kind of FILE's bare numbers (as --from).")
@click.option("--against-in-format", type=click.Choice(IN_FORMATS),
              help="Read FILE as this format whatever its header (as --in-format).")
@click.option("--time-offset", type=float, default=0.0, metavar="S",
              help="With --match-time: seconds added to the rows' times before they are matched (evo's --t_offset).")
@click.option("--delta", type=click.IntRange(min=1), metavar="N",
              help="The relative error instead (evo_rpe --delta N --delta_unit f): the angle of "
                   "(A_i⁻¹·A_j)⁻¹·(B_i⁻¹·B_j) over pairs N rows apart: (0,N), (N,2N), …")
@click.option("--delta-time", metavar="T",
              help="As --delta, over pairs T apart in time (seconds, or 20ms): j is the first row at or after "
                   "t_i + T of the reference's times.")
@click.option("--all-pairs", is_flag=True, help="With --delta/--delta-time: a pair from every row (evo's --all_pairs).")
@click.option("--summary", is_flag=True,
              help="One row instead: n, mean, rms, median, p95, min, max, std (as evo's), max_line.")
@click.option("--to", "targets", type=KindList(), default=None,
              help="Also write the relative rotation (B·A⁻¹; with --delta evo's error (A_i⁻¹A_j)⁻¹(B_i⁻¹B_j)) "
                   "in these representations.")
@stream_options
@shared_options
def distance(rotations, against, match_time, against_columns, against_from, against_in_format, time_offset, delta,
             delta_time, all_pairs, summary, targets, stream, settings):
    """The angle between rotations, in degrees (--radians).

    distance A B: the angle of the rotation taking A to B. distance REF with
    rows: each row against REF. --against FILE: row k against row k of FILE,
    or with --match-time TOL paired by time as evo_ape pairs them: each row
    of the file with fewer rows with the nearest in time of the other, if
    within TOL (rows with no partner are reported and counted). --delta N:
    the relative error of evo_rpe. --to adds the relative rotation.
    """
    reporter = Reporter(settings)
    targets = tuple(targets or ())
    pairing = Pairing(match_time, time_offset, delta, delta_time, all_pairs)
    reading = Reading(against_columns, against_from, against_in_format)
    if against is None:
        given = [name for name, value in (("--match-time", match_time), ("--delta", delta),
                                          ("--delta-time", delta_time), ("--against-columns", against_columns),
                                          ("--against-from", against_from),
                                          ("--against-in-format", against_in_format)) if value is not None]
        if given:
            raise click.UsageError(f"{given[0]} is about rows against --against FILE's: give --against")
    if time_offset and match_time is None:
        raise click.UsageError("--time-offset moves the rows' times for --match-time: give --match-time")
    for option, text in (("--match-time", match_time), ("--delta-time", delta_time)):
        if text is not None:  # checked before any file is read
            parse_duration(text, "s", option, zero=option == "--match-time")
    if delta is not None and delta_time is not None:
        raise click.UsageError("give --delta N (rows) or --delta-time T (time), not both")
    if all_pairs and delta is None and delta_time is None:
        raise click.UsageError("--all-pairs chooses the pairs of --delta or --delta-time: give one")
    literals = [r for r in rotations if r != "-"]
    if against is None and len(literals) == 2 and not wants_stream(literals, StreamOptions()):
        q = read_rotations(literals, settings, reporter)
        angles = _angles(q[:1], q[1:], settings)
        blocks = [Block("angle", [_angle_name(settings)], angles[:, None])]
        rel, notes = representation_blocks(turn_between(q[:1], q[1:]), targets, settings.conv)
        for note in notes:
            reporter.note("result", note)
        if summary:
            blocks = _summary_blocks(angles, np.array([1]), settings)
        emit([*blocks, *([] if summary else rel)], settings)
        return
    reference = None
    if against is None:
        if not literals:
            raise click.UsageError("distance needs A B, REF with rows on stdin or in files, or --against FILE")
        reference = read_rotations(literals[:1], settings, reporter)
        rest = literals[1:]
        if rest and not wants_stream(rest, stream):
            raise click.UsageError("after REF, give files of rows (or pipe rows into stdin)")
    elif literals and not wants_stream(literals, stream):
        raise click.UsageError("with --against FILE, the rows come from stdin or files, not rotation arguments")
    if against is not None and pairing.whole:
        _evaluate_rows(settings, reporter, stream, targets, summary, against, pairing, reading)
    else:
        _distance_rows(settings, reporter, stream, targets, summary, reference, against, reading)


def _angle_name(settings) -> str:
    return "angle" if settings.conv.degrees else "angle[rad]"


def _angles(reference: np.ndarray, q: np.ndarray, settings) -> np.ndarray:
    angles = unit_distance(q, reference)
    return np.rad2deg(angles) if settings.conv.degrees else angles


def _distance_rows(settings, reporter, stream, targets, summary, reference, against, reading: Reading) -> None:
    """Rows streamed: each against REF, or against the same row of FILE."""
    from ..engine.streaming import evaluated, open_sources, quats_of

    conv = settings.conv
    ref = Reference(against, settings, reporter, timed=False, time_column=None, reading=reading) if against else None
    own = [_angle_name(settings), *representation_names(targets, conv)]
    all_angles, all_lines = [], []

    def step(layout, values):
        q, notes = quats_of(layout, values, conv)
        base = np.broadcast_to(reference, q.shape) if ref is None else values[:, -4:]
        angles = _angles(base, q, settings)
        rel, more = representation_blocks(turn_between(base, q), targets, conv)
        return [Block("angle", [own[0]], angles[:, None]), *rel], notes + more

    def pair(chunk):
        if ref is not None:
            # Row k against row k of FILE, bad rows included: the pairing is by position.
            chunk.values = np.hstack((chunk.values, ref.take(len(chunk.lines))))

    accounting = None
    with closing(open_sources(settings, reporter, stream, "rotation", lambda layout: own,
                              writes_rows=not summary)) as sources:
        for reader, layout, writer, accounting in sources:
            for result in evaluated(reader, layout, accounting, step, settings, prepare=pair):
                if summary:
                    if result.rows:
                        all_angles.append(next(b for b in result.blocks if b.kind == "angle").values[:, 0])
                        all_lines.append(result.lines)
                elif result.rows:
                    writer.write(result.blocks)
                accounting.report_bad(result)
    if ref is not None:
        extra = ref.left_over()
        if extra:
            raise DataError(f"--against {ref.path} has {extra:,} more row{'s' if extra != 1 else ''} than the input")
    if summary:
        angles = np.concatenate(all_angles) if all_angles else np.zeros(0)
        lines = np.concatenate(all_lines) if all_lines else np.zeros(0, dtype=np.int64)
        emit(_summary_blocks(angles, lines, settings), replace(settings, header=True))
    if accounting is not None:
        accounting.finish()


def _evaluate_rows(settings, reporter, stream, targets, summary, against, pairing: Pairing, reading: Reading) -> None:
    """Rows read whole, then paired with FILE's as evo pairs them (by time,
    or by position), and measured: the angle of each pair, or with a delta
    the relative error. Each written row is the input row of the pair (the
    row ending the interval, with a delta), its columns passed through."""
    from ..io.schema import TIME_UNITS
    from ..engine.streaming import evaluated, open_sources, quats_of

    conv = settings.conv
    stream.extra_time = pairing.timed
    ref = Reference(against, settings, reporter, timed=pairing.timed, time_column=stream.time_column, reading=reading)
    own = [_angle_name(settings), *representation_names(targets, conv)]

    def step(layout, values):
        q, notes = quats_of(layout, values, conv)
        if pairing.timed:
            seconds = values[:, layout.rotation_width] * TIME_UNITS[layout.time_unit]
        else:
            seconds = np.zeros(len(q))
        # The angle's place, and the rotation and time the pairing needs (not written).
        return [Block("angle", [own[0]], np.zeros((len(q), 1))), Block("pair-quat", [], q),
                Block("pair-time", [], seconds[:, None])], notes

    results, failed, accounting, unit = [], None, None, None
    with closing(open_sources(settings, reporter, stream, "rotation", lambda layout: own,
                              writes_rows=not summary)) as sources:
        writer = None
        for reader, layout, writer, accounting in sources:
            unit = unit or layout.time_unit  # the unit --match-time's bare number is in: the first file's
            for result in evaluated(reader, layout, accounting, step, settings):
                results.append(result)
                if result.bad and accounting.on_error == "fail":
                    failed = result  # pair and write the good rows before it, then stop
                    break
                accounting.report_bad(result)
            if failed is not None:
                break
        if accounting is None:
            return
        blocks = joined(results)
        kinds_at = {b.kind: i for i, b in enumerate(blocks)}
        rows = Rows(blocks, blocks[kinds_at["pair-quat"]].values if blocks else np.zeros((0, 4)),
                    blocks[kinds_at["pair-time"]].values[:, 0] if blocks else np.zeros(0),
                    np.concatenate([r.lines for r in results if r.rows]) if blocks else np.zeros(0, dtype=np.int64),
                    unit or "s")
        found = evaluate(rows, ref, pairing, relative=bool(targets))
        report_unmatched(found, rows, ref, pairing, reporter, accounting.where)
        angles = np.rad2deg(found.angles) if conv.degrees else found.angles
        if summary:
            emit(_summary_blocks(angles, rows.lines[found.rows], settings), replace(settings, header=True))
        elif blocks:
            rel, notes = representation_blocks(found.relative, targets, conv) if targets else ([], [])
            for note in notes:
                reporter.note(accounting.where(int(rows.lines[found.rows[note.row]])), note)
            # Written a block of rows at a time: formatting a million rows at once
            # held several times their text in memory.
            for start in range(0, len(found.rows), CHUNK_ROWS):
                part = slice(start, start + CHUNK_ROWS)
                out = []
                for block in taken(blocks, found.rows[part]):
                    if block.kind == "angle":
                        out += [replace(block, values=angles[part, None]),
                                *(replace(r, values=r.values[part]) for r in rel)]
                    elif not block.kind.startswith("pair-"):
                        out.append(block)
                writer.write(out)
    if failed is not None:
        accounting.report_bad(failed)
    accounting.finish()


def _summary_blocks(angles: np.ndarray, lines: np.ndarray, settings) -> list[Block]:
    """n, mean, rms, median, p95, min, max and std of the angles (std as
    evo's: the population's), and the line of the max."""
    unit = "" if settings.conv.degrees else "[rad]"
    names = ["n", *(f"{n}{unit}" for n in SUMMARY[1:-1])]
    if len(angles) == 0:  # no rows: no figures, and no NaN written
        return [Block("text", [*names, "max_line"], [["0"] + [""] * (len(names) - 1) + [""]])]
    worst = int(np.argmax(angles))
    values = [float(len(angles)), float(np.mean(angles)), float(np.sqrt(np.mean(angles ** 2))),
              float(np.median(angles)), float(np.percentile(angles, 95)), float(np.min(angles)), float(angles[worst]),
              float(np.std(angles))]
    return [Block("summary", names, np.array([values])), Block("text", ["max_line"], [[str(int(lines[worst]))]])]
