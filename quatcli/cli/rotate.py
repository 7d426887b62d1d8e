import click
import numpy as np

from ..literal import LiteralError, parse_numbers
from ..quaternion import conjugate, rotate_points
from ..table import Block
from .options import QuatcliCommand, shared_options
from .runtime import DataError, Reporter, emit, read_points, read_rotations


@click.command(cls=QuatcliCommand, epilog="""\b
Examples:
  quatcli rotate aa:0,0,1,90 1,0,0            # x ↦ y
  quatcli rotate aa:0,0,1,90 1,0,0 0,1,0 --inverse
  quatcli rotate aa:0,0,1,180 2,0,0 --about 1,0,0
""")
@click.argument("rotation")
@click.argument("points", nargs=-1, required=True)
@click.option("--inverse", is_flag=True, help="Apply the inverse rotation, Rᵀ.")
@click.option("--about", metavar="X,Y,Z", help="Rotate about this pivot point instead of the origin.")
@shared_options
def rotate(rotation, points, inverse, about, settings):
    """Apply ROTATION to POINTS x,y,z: p ↦ R·p (active, right-handed)."""
    q = read_rotations([rotation], settings, Reporter(settings))[0]
    if inverse:
        q = conjugate(q)
    p = read_points(points, first_label=1)
    pivot = np.zeros(3)
    if about is not None:
        try:
            pivot = np.array(parse_numbers(about), dtype=np.float64)
        except LiteralError as exc:
            raise DataError(f"--about: {exc}") from None
        if pivot.shape != (3,) or not np.isfinite(pivot).all():
            raise DataError(f'--about needs a point of 3 finite numbers x,y,z, found "{about.strip()}"')
    moved = rotate_points(q, p - pivot) + pivot
    emit([Block("points", ["x", "y", "z"], moved)], settings)
