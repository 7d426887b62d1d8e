import click
import numpy as np

from ..io.kinds import reframe_points
from ..io.literal import LiteralError, parse_numbers
from ..core.matrix import rotate_points
from ..core.quaternion import InvalidRotationError, conjugate, unit_inverse
from ..io.table import Block
from .options import ROTATION, QuatcliCommand, shared_options, stream_options
from ..engine.runtime import DataError, Reporter, emit, read_points, read_rotations, wants_stream


@click.command(cls=QuatcliCommand, short_help="Apply a rotation to points.", epilog="""\b
Examples:
  quatcli rotate aa:0,0,1,90 1,0,0            # x ↦ y
  quatcli rotate aa:0,0,1,90 1,0,0 0,1,0 --inverse
  quatcli rotate aa:0,0,1,180 2,0,0 --about 1,0,0
  quatcli rotate e:ZYX:30,0,0 < examples/points.csv
  quatcli rotate < examples/camera_path.csv   # each row's x,y,z by its own qw,qx,qy,qz
""")
@click.argument("rotation", type=ROTATION, required=False, metavar="[ROTATION|FILE]")
@click.argument("points", nargs=-1)
@click.option("--inverse", is_flag=True, help="Apply the inverse rotation, Rᵀ.")
@click.option("--about", metavar="X,Y,Z", help="Rotate about this pivot point instead of the origin.")
@stream_options(holds="the point x,y,z")
@shared_options(writes_rotations=False)
def rotate(rotation, points, inverse, about, stream, settings):
    """Apply ROTATION to POINTS x,y,z: p ↦ R·p (active, right-handed).

    With no POINTS (or -), points are rows on stdin or in files (columns
    x,y,z, or the only three); other columns are passed through. With no
    ROTATION either, each row carries its own rotation (named columns,
    passed through) and a point x,y,z, which is turned by it.
    """
    reporter = Reporter(settings)
    pivot = reframe_points(_pivot(about)[None], settings.conv)[0]
    if rotation is None or rotation == "-" or (not points and wants_stream([rotation], stream)):
        if points:
            raise click.UsageError("rows that carry their own rotation take no POINTS arguments")
        _rotate_each_row(settings, reporter, stream, inverse, pivot)
        return
    q = read_rotations([rotation], settings, reporter)[0]
    if inverse:
        q = conjugate(q)

    def moved(p):
        p = reframe_points(p, settings.conv)
        return [Block("points", ["x", "y", "z"], rotate_points(q, p - pivot) + pivot)]

    if wants_stream(points, stream, literal=parse_numbers, what="a point x,y,z"):

        from ..engine.streaming import run_rows  # only streams pay for the reader

        def step(layout, values):
            return moved(finite_points(values)), []

        run_rows(settings, reporter, stream, role="points", names_for=lambda layout: ["x", "y", "z"], step=step,
                 stateless=True)
        return
    if not points:
        raise click.UsageError("give POINTS as arguments, or pipe rows of x,y,z into stdin")
    emit(moved(read_points(points, first_label=1)), settings)


def _pivot(about: str | None) -> np.ndarray:
    if about is None:
        return np.zeros(3)
    try:
        pivot = np.array(parse_numbers(about), dtype=np.float64)
    except LiteralError as exc:
        raise DataError(f"--about: {exc}") from None
    if pivot.shape != (3,) or not np.isfinite(pivot).all():
        raise DataError(f'--about needs a point of 3 finite numbers x,y,z, found "{about.strip()}"')
    return pivot


def finite_points(values: np.ndarray) -> np.ndarray:
    bad = ~np.isfinite(values).all(axis=1)
    if bad.any():
        raise InvalidRotationError.where(bad, lambda i: "a point must be finite, found NaN or infinity")
    return values


def _rotate_each_row(settings, reporter, stream, inverse: bool, pivot: np.ndarray) -> None:
    """Rows that carry a rotation and a point: each point turned by its own
    rotation (the rotation columns pass through unchanged)."""
    from ..engine.streaming import quats_of, run_rows

    def step(layout, values):
        p = reframe_points(finite_points(values[:, :3]), settings.conv)
        q, warnings = quats_of(layout, values[:, 3:], settings.conv)
        if inverse:
            q = unit_inverse(q)
        return [Block("points", ["x", "y", "z"], rotate_points(q, p - pivot) + pivot)], warnings

    run_rows(settings, reporter, stream, role="posed-points", names_for=lambda layout: ["x", "y", "z"], step=step,
             stateless=True)
