import click
import numpy as np

from ..literal import LiteralError, parse_numbers
from ..matrix import rotate_points
from ..quaternion import InvalidRotationError, conjugate
from ..table import Block
from .options import ROTATION, QuatcliCommand, shared_options, stream_options
from .runtime import DataError, Reporter, emit, read_points, read_rotations, wants_stream


@click.command(cls=QuatcliCommand, epilog="""\b
Examples:
  quatcli rotate aa:0,0,1,90 1,0,0            # x ↦ y
  quatcli rotate aa:0,0,1,90 1,0,0 0,1,0 --inverse
  quatcli rotate aa:0,0,1,180 2,0,0 --about 1,0,0
  quatcli rotate e:ZYX:30,0,0 < points.csv
""")
@click.argument("rotation", type=ROTATION)
@click.argument("points", nargs=-1)
@click.option("--inverse", is_flag=True, help="Apply the inverse rotation, Rᵀ.")
@click.option("--about", metavar="X,Y,Z", help="Rotate about this pivot point instead of the origin.")
@stream_options(holds="the point x,y,z")
@shared_options(writes_rotations=False)
def rotate(rotation, points, inverse, about, stream, settings):
    """Apply ROTATION to POINTS x,y,z: p ↦ R·p (active, right-handed).

    With no POINTS (or -), points are rows on stdin (columns x,y,z, or the
    only three); other columns are passed through.
    """
    reporter = Reporter(settings)
    q = read_rotations([rotation], settings, reporter)[0]
    if inverse:
        q = conjugate(q)
    pivot = np.zeros(3)
    if about is not None:
        try:
            pivot = np.array(parse_numbers(about), dtype=np.float64)
        except LiteralError as exc:
            raise DataError(f"--about: {exc}") from None
        if pivot.shape != (3,) or not np.isfinite(pivot).all():
            raise DataError(f'--about needs a point of 3 finite numbers x,y,z, found "{about.strip()}"')

    def moved(p):
        return [Block("points", ["x", "y", "z"], rotate_points(q, p - pivot) + pivot)]

    if wants_stream(points, stream, literal=parse_numbers, what="a point x,y,z"):

        from .streaming import run_rows  # only streams pay for the reader

        def step(layout, values):
            bad = ~np.isfinite(values).all(axis=1)
            if bad.any():
                raise InvalidRotationError.where(bad, lambda i: "a point must be finite, found NaN or infinity")
            return moved(values), []

        run_rows(settings, reporter, stream, role="points", names_for=lambda layout: ["x", "y", "z"], step=step,
                 stateless=True)
        return
    if not points:
        raise click.UsageError("give POINTS as arguments, or pipe rows of x,y,z into stdin")
    emit(moved(read_points(points, first_label=1)), settings)
