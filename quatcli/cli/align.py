import click
import numpy as np

from ..core.measures import AlignSum
from ..core.quaternion import InvalidRotationError
from ..io.kinds import TRANSLATION_NAMES
from ..io.table import Block
from .options import (QuatcliCommand, against_reading_options, match_key_option, reference_options, shared_options,
                      stream_options, to_option)
from ..engine.runtime import DataError, Reporter, emit_rotations, wants_stream
from ..io.spool import Spool


@click.command(cls=QuatcliCommand, short_help="The rotation that best turns vectors u into v.", epilog="""\b
Examples:
  quatcli align < examples/pairs.csv                 # columns ux,uy,uz,vx,vy,vz
  quatcli align --to euler --columns 1,2,3,4,5,6 < examples/pairs.csv
  # evo_traj --align --correct_scale: the similarity, or the trajectory moved by it
  quatcli align --against examples/survey.tum --match-time 10ms --correct-scale < examples/mono.tum
  quatcli align --against examples/survey.tum --match-time 10ms --correct-scale --apply < examples/mono.tum
""")
@click.argument("files", nargs=-1)
@reference_options("Rows of poses instead: the similarity that lays their positions onto FILE's (Umeyama), rows "
                   "paired by row, or each row with FILE's nearest in time (--match-time) or of its key (--match-key).",
                   "With --match-time: the rows' time column.")
@match_key_option
@against_reading_options
@click.option("--time-offset", metavar="S", help="With --match-time: seconds added to the rows' times first.")
@click.option("--correct-scale", is_flag=True, help="With --against: a similarity (Sim(3), with s), not SE(3).")
@click.option("--apply", is_flag=True, help="With --against: write the rows moved by it instead: (R_a·R, s·R_a·t + "
                                            "t_a), evo_traj --align --save_as_tum.")
@to_option("quat")
@stream_options(holds="the vectors ux,uy,uz,vx,vy,vz (and a weight)")
@shared_options(writes_rotations=True)
def align(files, against, match_time, match_key, against_columns, against_from, against_in_format, time_offset,
          correct_scale, apply, targets, stream, settings):
    """The rotation R that best turns vectors u into v: the one minimising
    Σ w‖v − R·u‖² over rows ux,uy,uz,vx,vy,vz (optional weight), as scipy's
    Rotation.align_vectors(v, u) gives it (Kabsch/Wahba).

    Writes the rotation, then n and the rmsd √(Σ w‖v − R·u‖² / Σ w). A
    warning says when the vectors do not fix the rotation (all parallel).

    --against FILE: rows are poses, and the answer the similarity x ↦
    s·R·x + t minimising Σ‖p_FILE − (s·R·p + t)‖² over paired positions
    (Umeyama 1991, as evo's --align; s = 1 without --correct-scale): one
    row s (with --correct-scale), R, tx,ty,tz, n and the rmsd; with --apply
    the rows moved by it.
    """
    from ..engine.streaming import rows_of

    reporter = Reporter(settings)
    if (stream.group or "").lower() == "all":  # one fit of one trajectory
        raise click.UsageError("align fits one set of rows: --group all names every group; give --group NAME")
    if against is not None:
        _against(files, against, match_time, against_columns, against_from, against_in_format, time_offset,
                 correct_scale, apply, targets, stream, settings, reporter, match_key)
        return
    given = [name for name, value in (("--match-time", match_time), ("--match-key", match_key), ("--correct-scale", correct_scale),
                                      ("--apply", apply), ("--time-offset", time_offset),
                                      ("--against-columns", against_columns)) if value]
    if given:
        raise click.UsageError(f"{given[0]} is about rows of poses against --against FILE: give --against")
    if files and not wants_stream(files, stream, what="a file of rows"):
        raise click.UsageError("align reads rows of vector pairs from stdin or files")
    if not files and not wants_stream(files, stream):
        raise click.UsageError("pipe rows of ux,uy,uz,vx,vy,vz into stdin, or name files of them")
    acc, spool = AlignSum(), Spool(7)

    def step(layout, values):
        if not np.isfinite(values).all(axis=1).all():
            bad = ~np.isfinite(values).all(axis=1)
            raise InvalidRotationError.where(bad, lambda i: "vectors must be finite, found NaN or infinity")
        w = values[:, 6] if values.shape[1] > 6 else np.ones(len(values))
        if (w < 0).any():
            raise InvalidRotationError.where(w < 0, lambda i: f"a weight must not be negative, found {w[i]!r}")
        return [Block("pairs", [], np.column_stack((values[:, :6], w)))], []

    for pairs in rows_of(settings, reporter, stream, "vectors", step, "pairs"):
        acc.add(pairs[:, :3], pairs[:, 3:6], pairs[:, 6])
        spool.write(pairs)
    try:
        q, unique = acc.solve()
    except ValueError:
        raise DataError("no vector pairs with a positive weight to align") from None
    if not unique:
        reporter.warn("the vectors do not fix the rotation (they are all parallel, or too few): this is one of "
                      "many that fit equally well")
    total = sum(float(np.sum(b[:, 6] * np.sum((b[:, 3:6] - _turn(q, b[:, :3])) ** 2, axis=1))) for b in spool.read())
    rmsd = np.sqrt(total / acc.weight)
    stats = Block("stats", ["n", "rmsd"], np.array([[acc.count, rmsd]]))
    settings.header = settings.header or not stream.no_header
    emit_rotations(q[None], targets, settings, reporter, trailing=[stats], label=lambda row: "the alignment")


def _against(files, against, match_time, against_columns, against_from, against_in_format, time_offset,
             correct_scale, apply, targets, stream, settings, reporter, match_key=None) -> None:
    from decimal import Decimal, InvalidOperation

    from ..engine.evaluation import Pairing, Reading
    from ..engine.keyframe_columns import parse_duration
    from ..engine.pose_alignment import align_against

    if files and not wants_stream(files, stream, what="a file of rows"):
        raise click.UsageError("align --against reads the rows of poses from stdin or files")
    if match_time is not None:
        parse_duration(match_time, "s", "--match-time", zero=True)
    offset = 0.0
    if time_offset is not None:
        if match_time is None:
            raise click.UsageError("--time-offset moves the rows' times for --match-time: give --match-time")
        try:
            offset = float(Decimal(time_offset))
        except InvalidOperation:
            raise click.BadParameter(f"expected seconds, found {time_offset!r}", param_hint="--time-offset") from None
    if match_key is not None and match_time is not None:
        raise click.UsageError("--match-key and --match-time pair rows two ways: give one")
    # The stream drives (SPEC §17): each row with FILE's nearest in time, or FILE's row of its key.
    pairing = Pairing(match_time, offset, correct_scale=correct_scale, offset_text=time_offset, key=match_key,
                      driven=True)
    found = align_against(settings, reporter, stream, targets, against, pairing,
                          Reading(against_columns, against_from, against_in_format), apply=apply)
    if found is None:
        return
    similarity, n, rmsd = found
    leading = [Block("s", ["s"], np.array([[similarity.scale]]))] if correct_scale else []
    trailing = [Block("translation", list(TRANSLATION_NAMES), similarity.translation[None]),
                Block("stats", ["n", "rmsd"], np.array([[n, rmsd]]))]
    settings.header = settings.header or not stream.no_header
    emit_rotations(similarity.rotation[None], targets, settings, reporter, leading=leading, trailing=trailing,
                   label=lambda row: "the alignment")


def _turn(q, u):
    from ..core.matrix import rotate_points

    return rotate_points(q, u)

