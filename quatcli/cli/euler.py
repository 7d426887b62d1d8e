from dataclasses import replace

import click
import numpy as np

from ..core.euler import SEQUENCES
from ..io.gimbal import euler_with_notes, input_gimbal_notes
from ..io.literal import parse_rotation
from ..io.table import Block
from .options import ROTATION, QuatcliCommand, inverse_option, shared_options, stream_options, to_option
from ..engine.keyframe_columns import Unwrapper
from ..engine.plan import build_plan, reading
from ..engine.trajectories import refuse_trajectory_format
from ..engine.runtime import Reporter, argument_label, emit, wants_stream


@click.command(cls=QuatcliCommand, short_help="Euler angles of rotations, with gimbal-lock warnings.", epilog="""\b
Examples:
  quatcli euler q:0.5,0.5,0.5,0.5
  quatcli euler e:XYZ:10,20,30 --seq ZYX        # sequence to sequence
  quatcli euler aa:0,1,0,89.5 --gimbal-tol 1    # warns: near gimbal lock
  quatcli euler e:ZYX:30,20,10 --all-seqs
  quatcli euler --unwrap < examples/camera.csv > angles.csv
""")
@click.argument("rotations", nargs=-1, type=ROTATION)
@click.option("--all-seqs", is_flag=True, help="List the angles in all 24 conventions.")
@click.option("--gimbal-tol", type=click.FloatRange(min=0), default=1.0, show_default=True,
              help="Warn when the middle angle is within this many degrees of gimbal lock.")
@click.option("--unwrap", is_flag=True, help="On a stream, keep each angle continuous across ±180° from row to row.")
@to_option("euler")
@inverse_option
@stream_options
@shared_options
def euler(rotations, all_seqs, gimbal_tol, unwrap, targets, inverse, stream, settings):
    """Euler angles of any ROTATIONS, in --seq (default ZYX: yaw, pitch, roll).

    Ranges: first and third angle in (−180°, 180°]; middle in [−90°, 90°]
    (Tait–Bryan) or [0°, 180°] (proper Euler). Near gimbal lock (middle
    ±90°, or 0°/180° for proper Euler) a warning names the middle angle; at
    exact lock the third angle is set to 0. With no ROTATION (or -), rows
    are read from stdin and warnings name their lines. A pose's position
    passes (inverted with the rotation by --inverse).

    Order of operations (SPEC §16): read → --inverse → axes in → out →
    --scale → --to (--explain prints the steps).
    """
    writes_euler = "euler" in targets
    if writes_euler or not targets:
        refuse_trajectory_format(settings, "euler", "Euler angles (convert --to quat --format … writes the poses)")
    reporter = Reporter(settings)
    conv = settings.conv = replace(settings.conv, gimbal_tol=gimbal_tol)
    plan = build_plan(conv, targets, inverse=inverse)
    read_in = reading(conv)
    if wants_stream(rotations, stream):
        from ..engine.rotation_rows import GroupPlans, group_blocks  # only streams pay for the reader
        from ..engine.streaming import output_columns, quats_of, run_rows, translation_of, wanted_translation

        if all_seqs:
            raise click.UsageError("--all-seqs takes rotation arguments, not a stream")
        period = 360.0 if conv.degrees else 2 * np.pi
        # One state for each group of --group all (its plan, its unwrapping), as convert keeps.
        plans = GroupPlans(plan)
        unwrappers: dict[int, Unwrapper] = {}

        def step(layout, values):
            blocks, warnings = [], []
            for k, group in enumerate([layout, *layout.subs]):
                q, notes = quats_of(group, values, read_in)
                q, translation = plans(k)(q, translation_of(group, values, read_in))
                if writes_euler and group.kind == "euler" and group.seq != conv.seq:
                    rotation = values[:, group.rotation_at:group.rotation_at + group.rotation_width]
                    notes += input_gimbal_notes(rotation, group.seq, conv)
                out, more = group_blocks(group, k, q, translation, targets, conv)
                for block in out:
                    if unwrap and block.kind == "euler":
                        block.values = unwrappers.setdefault(k, Unwrapper(period))(block.values)
                blocks += out
                warnings += notes + more
            return blocks, warnings

        stream.wants_translation = wanted_translation(targets, conv, moves_poses=plan.moves_poses)
        stream.plan = plan
        run_rows(settings, reporter, stream, role="rotation",
                 names_for=lambda layout: output_columns(layout, targets, conv), step=step,
                 stateless=not unwrap and plan.stateless)
        return
    if not rotations:
        raise click.UsageError("give ROTATIONS as arguments, or pipe rows into stdin")
    from ..engine.arguments import read_argument_poses, write_results

    q, t, _, posed = read_argument_poses(rotations, settings, reporter)
    q, t = plan(q, t if posed else None)  # a pose's position passes (SPEC §16)
    if writes_euler or all_seqs:
        for i, text in enumerate(rotations):
            lit = parse_rotation(text)
            seq = lit.seq or conv.input_seq
            # In the output's own sequence the result's warning says the same.
            if (lit.kind or settings.source_kind) == "euler" and (all_seqs or seq != conv.seq):
                for note in input_gimbal_notes(np.array([lit.numbers]), seq, conv):
                    reporter.note(argument_label(i, text), note)
    if not all_seqs:
        write_results(q, t, targets, settings, reporter)
        return
    results = {}
    for seq in SEQUENCES:
        results[seq], notes = euler_with_notes(q, conv, seq)
        for note in notes:
            reporter.note(argument_label(note.row), note)
    rows = [[seq] for _ in range(len(q)) for seq in SEQUENCES]
    stacked = np.array([results[seq][i] for i in range(len(q)) for seq in SEQUENCES])
    unit = "" if conv.degrees else "[rad]"
    blocks = [Block("text", ["seq"], rows), Block("angles", [f"angle{k}{unit}" for k in (1, 2, 3)], stacked)]
    if len(q) > 1:  # which input each row belongs to
        numbers = np.repeat(np.arange(1.0, len(q) + 1), len(SEQUENCES))[:, None]
        blocks.insert(0, Block("input", ["input"], numbers))
    emit(blocks, settings, label=lambda row: argument_label(row // len(SEQUENCES)))
