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
@click.option("--cumulative", is_flag=True,
              help="On rows: the running composition, r_k·…·r_1 (--body: r_1·…·r_k), one row out per row in.")
@click.option("--delta", is_flag=True,
              help="On rows: the rotation from each row to the next, q_k·q_{k−1}⁻¹ (--body: q_{k−1}⁻¹·q_k); "
                   "--cumulative undoes it.")
@to_option("quat")
@continuous_option
@stream_options
@shared_options
def compose(rotations, body, before_text, after_text, cumulative, delta, targets, continuous, stream, settings):
    """Compose ROTATIONS into one.

    compose A B C applies A first, then B, then C, each about the fixed
    (world) axes: the result is C·B·A. With --body each next rotation turns
    about the axes as already rotated: A·B·C. On stdin rows, --before B
    --after A gives A·row·B for each row (B first, then the row, then A: a
    sensor's mounting offset, a change of frame); --cumulative chains the
    rows (gyro increments into an attitude), --delta takes them apart.
    Poses (m: of 12 or 16 numbers, pose:…, rows with positions) compose
    whole: [R|t] products.

    Order of operations (SPEC §16): read → --before/--after, --cumulative/
    --delta (in the input's axes) → axes in → out → --scale → --to.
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

    if wants_stream(rotations, stream):
        from ..engine.streaming import run_rotation_rows  # only streams pay for the reader

        series = [name for name, on in (("--cumulative", cumulative), ("--delta", delta)) if on]
        if len(series) > 1:
            raise click.UsageError("--cumulative and --delta undo each other: give one")
        if series and wrappers:
            raise click.UsageError(f"{series[0]} composes the rows with each other, --before/--after with fixed "
                                   "rotations: run them one after another in a pipe")
        if not wrappers and not series:
            raise click.UsageError("compose on stdin rows needs --before ROT and/or --after ROT, which each row "
                                   "is composed with, or --cumulative or --delta, which compose the rows with each "
                                   "other; to compose rotations, give them as arguments: compose A B C")
        plan = build_plan(settings.conv, targets, before=fixed.get("before"), after=fixed.get("after"), chain=chain)
        run_rotation_rows(settings, reporter, stream, targets, hemisphere, plan)
        return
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
