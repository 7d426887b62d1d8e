import click

from ..core import poses
from .options import ROTATION, QuatcliCommand, continuous_option, shared_options, stream_options, to_option
from ..engine.runtime import Hemisphere, Reporter, wants_stream


@click.command(cls=QuatcliCommand, short_help="Compose rotations into one: A B C is C·B·A.", epilog="""\b
Examples:
  quatcli compose aa:0,0,1,90 aa:1,0,0,90          # z first, then world x
  quatcli compose aa:0,0,1,90 aa:1,0,0,90 --body   # z first, then body x
  quatcli compose e:ZYX:30,0,0 e:ZYX:0,10,0 --to euler
  quatcli compose --before aa:0,0,1,90 --after aa:1,0,0,180 < examples/camera_path.csv
  quatcli compose --cumulative < examples/gyro_increments.csv > attitude.csv
  quatcli compose --delta --body < examples/keyframes.csv
""")
@click.argument("rotations", nargs=-1, type=ROTATION)
@click.option("--body", is_flag=True, help="Each next rotation is about the moving (body) axes: A·B·C.")
@click.option("--before", "before_text", metavar="ROT", type=ROTATION,
              help="On stdin rows: applied before each row (row·B), in the input's axes; a pose (m: of 12 or 16 "
                   "numbers, pose:…) moves the rows' positions too.")
@click.option("--after", "after_text", metavar="ROT", type=ROTATION,
              help="On stdin rows: applied after each row (A·row), in the input's axes; a pose or a similarity "
                   "(a 4×4 whose 3×3 is s·R: positions become s·R·t + t_A).")
@click.option("--before-file", metavar="FILE", type=click.Path(exists=True, dir_okay=False),
              help="On stdin rows: each row composed with its own pose of FILE, row·B_FILE (inside --before: "
                   "row·B_FILE·B), the row's partner found by --match.")
@click.option("--after-file", metavar="FILE", type=click.Path(exists=True, dir_okay=False),
              help="On stdin rows: A_FILE·row, each row with its own pose of FILE (inside --after: A·A_FILE·row); "
                   "map→odom by time on odom→base_link rows gives map→base_link.")
@click.option("--match", "match_how", type=click.Choice(("row",)),
              help="With --*-file: row k with FILE's row k [default when the rows and FILE do not both have a time].")
@click.option("--match-time", metavar="TOL",
              help="With --*-file: each row with FILE's row nearest in time (exact stamps, the later at a tie), "
                   "within TOL (in the rows' time unit, or with a unit: 10ms).")
@click.option("--interpolate", is_flag=True,
              help="With --*-file: FILE slerped (positions linearly) at each row's time, as tf2's lookupTransform.")
@click.option("--extrapolate", type=click.Choice(("error", "hold")), default="error", show_default=True,
              help="With --interpolate: a row's time outside FILE's span is an error, or takes FILE's end pose.")
@click.option("--match-key", metavar="NAME",
              help="With --*-file: each row with FILE's row of the same text in column NAME (COLMAP's NAME).")
@click.option("--cumulative", is_flag=True,
              help="On rows: the running composition, r_k·…·r_1 (--body: r_1·…·r_k), one row out per row in.")
@click.option("--delta", is_flag=True,
              help="On rows: the rotation from each row to the next, q_k·q_{k−1}⁻¹ (--body: q_{k−1}⁻¹·q_k); "
                   "--cumulative undoes it.")
@to_option("quat")
@continuous_option
@stream_options
@shared_options
def compose(rotations, body, before_text, after_text, before_file, after_file, match_how, match_time, interpolate,
            extrapolate, match_key, cumulative, delta, targets, continuous, stream, settings):
    """Compose ROTATIONS into one.

    compose A B C applies A first, then B, then C, each about the fixed
    (world) axes: the result is C·B·A. With --body each next rotation turns
    about the axes as already rotated: A·B·C. On stdin rows, --before B
    --after A gives A·row·B for each row (B first, then the row, then A: a
    sensor's mounting offset, a change of frame); --cumulative chains the
    rows (gyro increments into an attitude), --delta takes them apart.
    Poses (m: of 12 or 16 numbers, pose:…, rows with positions) compose
    whole: [R|t] products.

    With --before-file/--after-file each row takes its own pose of FILE
    (SPEC §17): T = A·A_FILE·row·B_FILE·B, the stream driving: by row, by
    the nearest time (--match-time), FILE interpolated at the row's time
    (--interpolate) or by a key column (--match-key). A row without a
    partner is left out, with one warning giving the count (--strict: an
    error).

    Order of operations (SPEC §16): read → --before-file/--after-file →
    --before/--after, --cumulative/--delta (in the input's axes) → axes in →
    out → --scale → --to.
    """
    from ..engine.arguments import read_argument_poses, write_results
    from ..engine.plan import Chain, Compose, build_plan

    reporter = Reporter(settings)
    hemisphere = Hemisphere() if continuous else None
    wrappers = [(side, text) for side, text in (("before", before_text), ("after", after_text)) if text is not None]
    fixed = {}
    if wrappers:
        q, t, s, _ = read_argument_poses([text for _, text in wrappers], settings, reporter, similarity=True)
        for k, (side, text) in enumerate(wrappers):
            if side == "before" and s[k] != 1.0:
                raise click.UsageError(f"--before {text}: a similarity (scale {s[k]:g}) scales positions, which "
                                       "only --after may do (the row's pose P becomes s·A·P); give it to --after")
            fixed[side] = Compose(side, q[k], t[k], text.strip(), float(s[k]))
    chain = Chain(delta, body) if cumulative or delta else None
    files = [(side, path) for side, path in (("before", before_file), ("after", after_file)) if path is not None]
    match = file_match(files, match_how, match_time, interpolate, extrapolate, match_key)

    if wants_stream(rotations, stream):
        from ..engine.rotation_rows import run_rotation_rows  # only streams pay for the reader

        series = [name for name, on in (("--cumulative", cumulative), ("--delta", delta)) if on]
        if len(series) > 1:
            raise click.UsageError("--cumulative and --delta undo each other: give one")
        if series and (wrappers or files):
            raise click.UsageError(f"{series[0]} composes the rows with each other, --before/--after with fixed "
                                   "rotations: run them one after another in a pipe")
        if not wrappers and not series and not files:
            raise click.UsageError("compose on stdin rows needs --before ROT and/or --after ROT, which each row "
                                   "is composed with, or --cumulative or --delta, which compose the rows with each "
                                   "other; to compose rotations, give them as arguments: compose A B C")
        steps = file_steps(files, match, stream, settings, reporter)
        plan = build_plan(settings.conv, targets, before=fixed.get("before"), after=fixed.get("after"), chain=chain,
                          files=steps)
        run_rotation_rows(settings, reporter, stream, targets, hemisphere, plan)
        return
    if files:
        raise click.UsageError("--before-file and --after-file compose each row of a stream on stdin with a pose "
                               "of FILE: pipe the rows in")
    if cumulative or delta:
        raise click.UsageError("--cumulative and --delta compose rows of a stream; with ROTATIONS as arguments, "
                               "compose A B C gives the composition")
    if not rotations:
        raise click.UsageError("give ROTATIONS as arguments, or pipe rows into stdin with --before/--after")
    if wrappers:
        raise click.UsageError("--before and --after compose each row of a stream on stdin; with ROTATIONS as "
                               "arguments, list them in order instead: compose B A")
    plan = build_plan(settings.conv, targets)
    if stream.explain:
        from ..engine.arguments import explain_arguments

        explain_arguments(plan)
        return
    q, t, _, posed = read_argument_poses(rotations, settings, reporter)
    # One pose each: the chain of poses (SPEC §16), rotations alone when none has a translation.
    q, t = poses.cumulative_poses(q, t, body=body, canonical=False)
    q, t = plan(q[-1:], t[-1:] if posed else None)
    write_results(q, t, targets, settings, reporter, hemisphere)


def file_match(files, how, tolerance, interpolate, extrapolate, key):
    """The association --*-file uses (SPEC §17); one at most, and none
    without a FILE."""
    from ..engine.association import Match

    named = [name for name, on in (("--match row", how), ("--match-time", tolerance),
                                   ("--interpolate", interpolate), ("--match-key", key)) if on]
    if not files:
        if named:
            raise click.UsageError(f"{named[0]} says how rows meet a FILE's: give --before-file or --after-file")
        return None
    if len(named) > 1:
        raise click.UsageError(f"{' and '.join(named)} pair rows two ways: give one")
    if extrapolate != "error" and not interpolate:
        raise click.UsageError("--extrapolate hold is --interpolate's: give it")
    if tolerance is not None:
        return Match("time", tolerance=tolerance)
    if interpolate:
        return Match("interpolate", extrapolate=extrapolate)
    if key is not None:
        return Match("key", key=key)
    return Match("row") if how else None


def file_steps(files, match, stream, settings, reporter):
    """The plan's FILE steps, each FILE read whole into poses (and the stamps
    or keys its match needs): with no match named, by row, unless both the
    rows and FILE have a time, which is bad usage that lists the choices
    (said when the rows' header is read)."""
    from ..engine.association import FileJoin, Match
    from ..engine.plan import ComposeFile
    from ..engine.pose_file import read_table

    steps = []
    for side, path in files:
        option = f"--{side}-file"
        chosen = match or Match("row", named=False)  # FileJoin.bind refuses it when both have a time
        table = read_table(path, settings, reporter, chosen, option)
        steps.append(ComposeFile(side, path, FileJoin(table, chosen, option, settings.strict)))
    return tuple(steps)
