import click

from ..core import measures, poses
from ..core.quaternion import multiply
from .options import ROTATION, QuatcliCommand, continuous_option, shared_options, stream_options, to_option
from ..engine.runtime import Hemisphere, Reporter, emit_rotations, read_poses, read_rotations, wants_stream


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
              help="On stdin rows: applied before each row (row·B); a 4×4 m: of 16 numbers is a pose [R|t].")
@click.option("--after", "after_text", metavar="ROT", type=ROTATION,
              help="On stdin rows: applied after each row (A·row); a 4×4 m: of 16 numbers is a pose [R|t].")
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
    """
    reporter = Reporter(settings)
    hemisphere = Hemisphere() if continuous else None
    wrappers = [t for t in (before_text, after_text) if t is not None]
    fixed = read_poses(wrappers, settings, reporter) if wrappers else None
    before = (fixed[0][0], fixed[1][0]) if before_text is not None else None
    after = (fixed[0][-1], fixed[1][-1]) if after_text is not None else None

    def wrap(q, translation=None):
        # A·P·B with poses: a row's position moves with it (SPEC §11); rows of
        # rotations alone take the rotations of A and B.
        if translation is None:
            if before is not None:
                q = multiply(q, before[0], canonical=False)
            if after is not None:
                q = multiply(after[0], q, canonical=False)
            return q, None
        if before is not None:
            q, translation = poses.compose_poses(q, translation, *before, canonical=False)
        if after is not None:
            q, translation = poses.compose_poses(*after, q, translation, canonical=False)
        return q, translation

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
        run_rotation_rows(settings, reporter, stream, targets, hemisphere,
                          Series(body, delta) if series else wrap, stateless=not series, moves_poses=True)
        return
    if cumulative or delta:
        raise click.UsageError("--cumulative and --delta compose rows of a stream; with ROTATIONS as arguments, "
                               "compose A B C gives the composition")
    if not rotations:
        raise click.UsageError("give ROTATIONS as arguments, or pipe rows into stdin with --before/--after")
    if wrappers:
        raise click.UsageError("--before and --after compose each row of a stream on stdin; with ROTATIONS as "
                               "arguments, list them in order instead: compose B A")
    q = read_rotations(rotations, settings, reporter)
    result = q[:1]
    for nxt in q[1:]:
        # multiply renormalises: a long chain does not drift off unit length.
        result = multiply(result, nxt, canonical=False) if body else multiply(nxt, result, canonical=False)
    emit_rotations(result, targets, settings, reporter, hemisphere=hemisphere)


class Series:
    """--cumulative and --delta over a stream read in chunks: the row (or
    running product) before each chunk is carried to the next. Rows skipped
    as bad are not part of the series."""

    def __init__(self, body: bool, delta: bool):
        self.body, self.delta = body, delta
        self.previous = None

    def __call__(self, q, translation=None):
        if translation is not None:
            return self._poses(q, translation)
        if self.delta:
            out = measures.delta(q, body=self.body, previous=self.previous, canonical=False)
            carry = q[-1] if len(q) else self.previous
        else:
            out = measures.cumulative(q, body=self.body, previous=self.previous, canonical=False)
            carry = out[-1] if len(out) else self.previous
        self.previous = carry
        return out, translation

    def _poses(self, q, translation):
        """Rows with a position: the series of poses (P_{k−1}⁻¹·P_k with
        --body, evo's relative pose), positions moving with the rotations."""
        if self.delta:
            out = poses.delta_poses(q, translation, body=self.body, previous=self.previous, canonical=False)
            carry = (q[-1], translation[-1]) if len(q) else self.previous
        else:
            out = poses.cumulative_poses(q, translation, body=self.body, previous=self.previous, canonical=False)
            carry = (out[0][-1], out[1][-1]) if len(q) else self.previous
        self.previous = carry
        return out
