"""quatcli distance: the angle between rotations, row by row or against a
reference file, paired by time and over intervals as evo pairs them."""

from contextlib import closing
from dataclasses import replace

import click
import numpy as np

from ..core.pairs import turn_between
from ..core.quaternion import unit_distance
from ..io.table import Block
from ..io.writer import STATELESS_FORMATS
from ..engine.keyframe_columns import parse_duration
from ..core.pose_errors import POSITIONAL, RELATIONS
from ..engine.trajectories import refuse_trajectory_format
from ..engine.association import key_column, world_to_camera
from ..engine.evaluation import Pairing, Reading, Reference, evaluate, report_unmatched
from ..engine.paired_rows import collector, relative_blocks
from .options import (ROTATION, KindList, QuatcliCommand, against_reading_options, match_key_option, reference_options,
                      shared_options, stream_options)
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
  # evo_ape … -r trans_part -as (a monocular run aligned by Sim(3); without -q the fit is noted on stderr):
  quatcli distance --against examples/survey.tum --match-time 10ms --pose-relation trans,angle --align --correct-scale --summary -q < examples/mono.tum
""")
@click.argument("rotations", nargs=-1, type=ROTATION)
@reference_options("Rows: each against the same row of FILE (its ground truth), FILE read by its own header.",
                   "With --match-time: the rows' time column.")
@match_key_option
@against_reading_options
@click.option("--time-offset", metavar="S",
              help="With --match-time: seconds added to the rows' times before they are matched (evo's --t_offset), "
                   "exactly as written.")
@click.option("--pose-relation", "relations", metavar="R,…", default="angle", show_default=True,
              help="What is measured, comma-separated, a column each (evo's --pose_relation): angle (angle_deg), "
                   "trans (trans_part: ‖t(A⁻¹B)‖), full (‖A⁻¹B − I‖), rot (rot_part: ‖R(A⁻¹B) − I‖), point "
                   "(point_distance). All but angle and rot need positions.")
@click.option("--align", is_flag=True, help="Move the rows' poses onto FILE's first by the SE(3) that best fits their "
                                            "positions (Umeyama, evo's -a); printed on stderr.")
@click.option("--correct-scale", is_flag=True,
              help="With --align: Sim(3), the scale too (evo's -as); alone: the scale only (evo's -s).")
@click.option("--align-origin", is_flag=True, help="Move the rows so their first pose is FILE's first (evo's "
                                                   "--align_origin).")
@click.option("--n-to-align", type=click.IntRange(min=1), metavar="N",
              help="Estimate the alignment from the first N pairs only (evo's --n_to_align).")
@click.option("--delta", metavar="N",
              help="The relative error instead (evo_rpe --delta N): each relation of E = (A_i⁻¹·A_j)⁻¹·(B_i⁻¹·B_j) "
                   "over pairs N rows apart: (0,N), (N,2N), …; or N metres along the path with --delta-unit m.")
@click.option("--delta-unit", type=click.Choice(["f", "m"]), default="f", show_default=True,
              help="--delta in frames, or metres along the path (the rows' own, or FILE's with "
                   "--pairs-from-reference), as evo's --delta_unit.")
@click.option("--pairs-from-reference", is_flag=True,
              help="With --delta-unit m: the pairs from FILE's path (evo's --pairs_from_reference).")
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
def distance(rotations, against, match_time, match_key, against_columns, against_from, against_in_format, time_offset,
             relations, align, correct_scale, align_origin, n_to_align, delta, delta_unit, pairs_from_reference,
             delta_time, all_pairs, summary, targets, stream, settings):
    """The angle between rotations, in degrees (--radians).

    distance A B: the angle of the rotation taking A to B. distance REF with
    rows: each row against REF. --against FILE: row k against row k of FILE,
    or with --match-time TOL paired by time as evo_ape pairs them: each row
    of the file with fewer rows with the nearest in time of the other, if
    within TOL (rows with no partner are reported and counted), on exact
    stamps (the later row at a tie). --delta N: the relative error of
    evo_rpe. --to adds the relative rotation.

    On rows with positions, --pose-relation trans,full,rot,point measures
    evo's other relations (a column each), and --align, --correct-scale,
    --align-origin move the rows onto FILE first as evo_ape's -a, -as, -s
    and --align_origin do (the alignment is printed on stderr).
    """
    refuse_trajectory_format(settings, "distance", "measures (an angle, evo's relations)")
    reporter = Reporter(settings)
    targets = tuple(targets or ())
    pairing = pose_pairing(match_time, time_offset, relations, align, correct_scale, align_origin, n_to_align, delta,
                           delta_unit, pairs_from_reference, delta_time, all_pairs)
    if match_key is not None:
        if match_time is not None:
            raise click.UsageError("--match-key and --match-time pair rows two ways: give one")
        pairing = replace(pairing, key=match_key)
    reading = Reading(against_columns, against_from, against_in_format)
    if against is None:
        given = [name for name, value in (("--match-time", match_time), ("--match-key", match_key), ("--delta", delta),
                                          ("--delta-time", delta_time), ("--against-columns", against_columns),
                                          ("--against-from", against_from),
                                          ("--against-in-format", against_in_format))
                 if value is not None]
        given += [name for name, value in (("--align", align), ("--correct-scale", correct_scale),
                                           ("--align-origin", align_origin), ("--n-to-align", n_to_align))
                  if value]
        if given:
            raise click.UsageError(f"{given[0]} is about rows against --against FILE's: give --against")
    if pairing.offset and match_time is None:
        raise click.UsageError("--time-offset moves the rows' times for --match-time: give --match-time")
    for option, text in (("--match-time", match_time), ("--delta-time", delta_time)):
        if text is not None:  # checked before any file is read
            parse_duration(text, "s", option, zero=option == "--match-time")
    if delta is not None and delta_time is not None:
        raise click.UsageError("give --delta N (rows) or --delta-time T (time), not both")
    if all_pairs and delta is None and delta_time is None:
        raise click.UsageError("--all-pairs chooses the pairs of --delta or --delta-time: give one")
    literals = [r for r in rotations if r != "-"]
    if pairing.relations != ("angle",) and against is None:
        raise click.UsageError("--pose-relation measures rows against --against FILE's poses: give --against")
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
        if (stream.group or "").lower() == "all":  # pairing and alignment follow one trajectory
            raise click.UsageError("--group all measures each group against REF or FILE's same row; --match-time, "
                                   "--match-key, --delta, --align and --pose-relation take one: give --group NAME")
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

    from ..engine.streaming import group_name

    conv = settings.conv
    ref = Reference(against, settings, reporter, timed=False, time_column=None, reading=reading) if against else None
    own = [_angle_name(settings), *representation_names(targets, conv)]
    all_angles, all_lines, columns = [], [], [own[0]]

    def step(layout, values):
        # --group all: each group against the same REF (or FILE's row), its own columns
        # under its prefix where its rotation stood (SPEC §11).
        blocks, notes = [], []
        for k, group in enumerate([layout, *layout.subs]):
            q, more = quats_of(group, values, conv)
            base = np.broadcast_to(reference, q.shape) if ref is None else values[:, -4:]
            rel, most = representation_blocks(turn_between(base, q), targets, conv)
            for block in (part := [Block("angle", [own[0]], _angles(base, q, settings)[:, None]), *rel]):
                block.group, block.anchor = group_name(group) if layout.subs else "", group.default_anchor if k else None
            blocks += part
            notes += more + most
        return blocks, notes

    def names_for(layout):
        groups = [layout, *layout.subs]
        columns[:] = [f"{g.prefix}{own[0]}{g.suffix}" for g in groups] if layout.subs else [own[0]]
        return [(g.default_anchor if k else None, [f"{g.prefix}{n}{g.suffix}" for n in own] if layout.subs else own)
                for k, g in enumerate(groups)]

    # Row k against row k of FILE, bad rows included: the pairing is by position.
    pair = ref.take if ref is not None else None

    accounting = None
    with closing(open_sources(settings, reporter, stream, "rotation", names_for,
                              writes_rows=not summary)) as sources:
        for reader, layout, writer, accounting in sources:
            names_for(layout)
            render = None if summary or pair is None or writer.fmt not in STATELESS_FORMATS else writer.render
            for result in evaluated(reader, layout, accounting, step, settings, attach=pair, render=render):
                if summary:
                    if result.rows:
                        all_angles.append(np.column_stack([b.values[:, 0] for b in result.blocks
                                                           if b.kind == "angle"]))
                        all_lines.append(result.lines)
                elif result.rendered is not None:
                    writer.write_rendered(result.rendered)
                elif result.rows:
                    writer.write(result.blocks)
                accounting.report_bad(result)
    if ref is not None:
        extra = ref.left_over()
        if extra:
            raise DataError(f"--against {ref.path} has {extra:,} more row{'s' if extra != 1 else ''} than the input")
    if summary:
        angles = np.concatenate(all_angles) if all_angles else np.zeros((0, len(columns)))
        lines = np.concatenate(all_lines) if all_lines else np.zeros(0, dtype=np.int64)
        emit(_summary_blocks(angles, lines, settings, columns, "column"), replace(settings, header=True))
    if accounting is not None:
        accounting.finish()


def pose_pairing(match_time, time_offset, relations, align, correct_scale, align_origin, n_to_align, delta,
                 delta_unit, pairs_from_reference, delta_time, all_pairs) -> Pairing:
    """The options of pairing and measuring, checked as usage."""
    from decimal import Decimal, InvalidOperation

    names = tuple(r.strip().lower() for r in relations.split(","))
    unknown = [r for r in names if r not in RELATIONS]
    if unknown or len(set(names)) != len(names):
        raise click.BadParameter(f"expected relations among {', '.join(RELATIONS)}, each once, comma-separated, "
                                 f"found {relations!r}", param_hint="--pose-relation")
    if align and align_origin:
        raise click.UsageError("--align and --align-origin move the rows two ways: give one (as evo)")
    if n_to_align is not None and not (align or correct_scale):
        raise click.UsageError("--n-to-align N chooses the pairs --align or --correct-scale fits: give one")
    offset = 0.0
    if time_offset is not None:
        try:
            offset = float(Decimal(time_offset))
        except InvalidOperation:
            raise click.BadParameter(f"expected seconds, found {time_offset!r}", param_hint="--time-offset") from None
    frames = metres = None
    if delta is not None:
        try:
            value = float(delta)
        except ValueError:
            value = float("nan")
        if delta_unit == "f" and not (value >= 1 and value.is_integer()):
            raise click.BadParameter(f"expected a whole number of frames from 1, found {delta!r}",
                                     param_hint="--delta")
        if delta_unit == "m" and not (value > 0 and np.isfinite(value)):
            raise click.BadParameter(f"expected metres above 0, found {delta!r}", param_hint="--delta")
        frames, metres = (int(value), None) if delta_unit == "f" else (None, value)
    elif delta_unit != "f" or pairs_from_reference:
        raise click.UsageError("--delta-unit and --pairs-from-reference choose the pairs of --delta N: give it")
    return Pairing(match_time, offset, frames, delta_time, all_pairs, names, metres, pairs_from_reference, align,
                   correct_scale, align_origin, n_to_align, time_offset)


def _names(settings, relations) -> list[str]:
    """The error columns: one a relation, the angle with its unit."""
    return [_angle_name(settings) if r == "angle" else r for r in relations]


def _evaluate_rows(settings, reporter, stream, targets, summary, against, pairing: Pairing, reading: Reading) -> None:
    """Rows read whole, then paired with FILE's as evo pairs them (by time,
    or by position), aligned if asked, and measured: each relation of each
    pair, or with a delta of each interval. Each written row is the input
    row of the pair (the row ending the interval, with a delta), its
    columns passed through."""
    from ..io.schema import TIME_UNITS
    from ..engine.streaming import evaluated, open_sources, quats_of, translation_anchor, translation_of

    conv = settings.conv
    stream.extra_time = pairing.timed
    stream.wants_translation = pairing.positions
    needs = "--align" if pairing.aligned else "--delta-unit m" if pairing.metres else "--pose-relation " + \
        ",".join(r for r in pairing.relations if r in POSITIONAL)
    ref = Reference(against, settings, reporter, timed=pairing.timed, time_column=stream.time_column, reading=reading,
                    positions=needs if pairing.positions else False, key=pairing.key)
    columns = _names(settings, pairing.relations)
    own = [*columns, *representation_names(targets, conv)]
    time_name: list[str] = []
    key_name: list[str] = []
    facing: list[bool] = []  # the rows' poses are world-to-camera (COLMAP)

    def step(layout, values):
        q, notes = quats_of(layout, values, conv)
        if pairing.timed:
            seconds = values[:, layout.rotation_width] * TIME_UNITS[layout.time_unit]
        else:
            seconds = np.zeros(len(q))
        # The errors' place, and the rotation, time and position the pairing needs (not written).
        anchor = min(layout.rotation_columns) if pairing.positions and layout.translation_names else None
        blocks = [Block("errors", columns, np.zeros((len(q), len(columns))), anchor=anchor), Block("pair-quat", [], q),
                  Block("pair-time", [], seconds[:, None])]
        if pairing.positions:
            blocks.append(Block("pair-position", [], translation_of(layout, values, conv)))
            if layout.translation_names:  # named positions read, not passed through: written back in their place
                blocks.append(Block("translation", layout.translation_names, values[:, layout.translation_at],
                                    anchor=translation_anchor(layout)))
        return blocks, notes

    def names_for(layout):
        if pairing.positions and layout.translation_names:
            return [(translation_anchor(layout), layout.translation_names), (min(layout.rotation_columns), own)]
        return own

    kept, failed, accounting, unit = collector(pairing, summary), None, None, None
    with closing(open_sources(settings, reporter, stream, "rotation", names_for,
                              writes_rows=not summary)) as sources:
        writer = None
        for reader, layout, writer, accounting in sources:
            unit = unit or layout.time_unit  # the unit --match-time's bare number is in: the first file's
            if pairing.positions and layout.translation_at is None:
                raise DataError(f"the rows carry no position (a TUM, EuRoC or KITTI row, tx,ty,tz columns), which "
                                f"{needs} needs")
            names = layout.header or [f"column{c + 1}" for c in range(layout.n_fields)]
            if pairing.timed:  # the time's text, kept for exact stamps (SPEC §16)
                time_name[:] = [names[layout.value_columns[-1]]]
            if pairing.key is not None:
                key_name[:] = [names[key_column(pairing.key, layout)]]
            facing[:] = [world_to_camera(reader, layout)]
            # Parsed in a helper process (the step keeps no state) while FILE is parsed in another.
            for result in evaluated(reader, layout, accounting, step, settings, helper=True):
                kept.add(result, unit, time_name, key_name)
                if result.bad and accounting.on_error == "fail":
                    failed = result  # pair and write the good rows before it, then stop
                    break
                accounting.report_bad(result)
            if failed is not None:
                break
        if accounting is None:
            return
        rows = kept.rows(unit or "s", time_name, key_name)
        rows.world_to_camera = bool(facing and facing[0])
        if pairing.positions and (rows.world_to_camera or ref.world_to_camera):
            reporter.notice("world-to-camera poses (COLMAP) are compared as cameras: centres C = −Rᵀt")
        found = evaluate(rows, ref, pairing, relative=bool(targets), paired=kept.paired(rows, ref, pairing))
        report_unmatched(found, rows, ref, pairing, reporter, accounting.where)
        if found.alignment is not None:
            reporter.notice(alignment_text(found.alignment, found.aligned_on, pairing))
        errors = np.column_stack([_in_unit(found.errors[r], r, settings) for r in pairing.relations]) \
            if len(found.rows) else np.zeros((0, len(columns)))
        if summary:
            emit(_summary_blocks(errors, rows.lines[found.rows], settings, columns), replace(settings, header=True))
        elif rows.blocks:
            kept.write(writer, rows, found, errors, relative_blocks(found, targets, conv, rows, reporter, accounting))
    if failed is not None:
        accounting.report_bad(failed)
    accounting.finish()


def _in_unit(values: np.ndarray, relation: str, settings) -> np.ndarray:
    return np.rad2deg(values) if relation == "angle" and settings.conv.degrees else values


def alignment_text(found, pairs_used: int, pairing: Pairing) -> str:
    """The alignment found, as evo prints it: the scale, the rotation (a
    quaternion w, x, y, z) and the translation."""
    kind = ("Sim(3) Umeyama" if pairing.correct_scale else "SE(3) Umeyama") if pairing.align else \
        "scale" + (" and origin" if pairing.align_origin else "") if pairing.correct_scale else "origin"
    q, t = found.rotation, found.translation
    return (f"alignment ({kind}, from {pairs_used:,} pair{'s' if pairs_used != 1 else ''}): s {found.scale!r}, "
            f"q (w,x,y,z) {', '.join(repr(float(v)) for v in q)}, t {', '.join(repr(float(v)) for v in t)}")


def _summary_blocks(errors: np.ndarray, lines: np.ndarray, settings, columns: list[str] | None = None,
                    label: str = "relation") -> list[Block]:
    """n, mean, rms, median, p95, min, max and std of the errors (std as
    evo's: the population's), and the line of the max: one row, or with
    several relations one row a relation, ``relation`` first."""
    columns = columns or [_angle_name(settings)]
    errors = errors.reshape(len(errors), len(columns))
    several = len(columns) > 1
    unit = "" if settings.conv.degrees or several or columns[0] != "angle[rad]" else "[rad]"
    names = ["n", *(f"{n}{unit}" for n in SUMMARY[1:-1])]
    if len(errors) == 0:  # no rows: no figures, and no NaN written
        text = [[name, "0"] + [""] * (len(names) - 1) + [""] for name in columns] if several else \
            [["0"] + [""] * (len(names) - 1) + [""]]
        return [Block("text", ([label] if several else []) + [*names, "max_line"], text)]
    worst = np.argmax(errors, axis=0)
    values = np.column_stack([np.full(errors.shape[1], float(len(errors))), np.mean(errors, axis=0),
                              np.sqrt(np.mean(errors ** 2, axis=0)), np.median(errors, axis=0),
                              np.percentile(errors, 95, axis=0), np.min(errors, axis=0),
                              errors[worst, np.arange(errors.shape[1])], np.std(errors, axis=0)])
    blocks = [Block("summary", names, values), Block("text", ["max_line"], [[str(int(lines[w]))] for w in worst])]
    return [Block("text", [label], [[c] for c in columns]), *blocks] if several else blocks
