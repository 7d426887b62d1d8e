import click
import numpy as np

from ..io.kinds import reframe_points
from ..io.literal import LiteralError, parse_numbers, parse_rotation
from ..core.poses import transform_points
from ..core.quaternion import InvalidRotationError
from ..io.table import Block
from .options import ROTATION, QuatcliCommand, shared_options, stream_options
from ..engine.plan import reading
from ..engine.runtime import DataError, Reporter, emit, read_points, read_poses, wants_stream


@click.command(cls=QuatcliCommand, short_help="Apply a rotation or pose to points.", epilog="""\b
Examples:
  quatcli rotate aa:0,0,1,90 1,0,0            # x ↦ y
  quatcli rotate aa:0,0,1,90 1,0,0 0,1,0 --inverse
  quatcli rotate aa:0,0,1,180 2,0,0 --about 1,0,0
  quatcli rotate pose:1,2,3,0,0,0,1 1,0,0 --convention ros   # R·p + t
  quatcli rotate pose:1,2,3,0,0,0,1 0,0,1 --rotation-only   # a direction: R·p
  quatcli rotate e:ZYX:30,0,0 < examples/points.csv
  quatcli rotate < examples/camera_path.csv   # each row's x,y,z by its own qw,qx,qy,qz
""")
@click.argument("rotation", type=ROTATION, required=False, metavar="[ROTATION|POSE|FILE]")
@click.argument("points", nargs=-1)
@click.option("--inverse", is_flag=True, help="Apply the inverse: Rᵀ·(p − t), Rᵀ·p with --rotation-only.")
@click.option("--rotation-only", is_flag=True,
              help="Apply the rotation alone, p ↦ R·p, leaving out a pose's translation: for directions, "
                   "normals, velocities.")
@click.option("--about", metavar="X,Y,Z", help="Rotate about this pivot point instead of the origin.")
@stream_options(holds="the point x,y,z")
@shared_options(writes_rotations=False)
def rotate(rotation, points, inverse, rotation_only, about, stream, settings):
    """Apply ROTATION to POINTS x,y,z: p ↦ R·p (active, right-handed); a
    POSE (m: of 12 or 16 numbers, pose:X,Y,Z,…) moves them too, p ↦ R·p + t,
    as tf2's doTransform takes a camera's point into base_link.

    With no POINTS (or -), points are rows on stdin or in files (columns
    x,y,z, or the only three); other columns are passed through. With no
    ROTATION either, each row carries its own rotation (named columns,
    passed through) and a point x,y,z, which is turned by it; a row with a
    position beside the rotation (tx,ty,tz, or 12 columns [R|t]) is a pose,
    and its point is moved by it as well.

    Order of operations (SPEC §16): read → move (--inverse, --about) in the
    input's axes → axes in → out → --scale.
    """
    reporter = Reporter(settings)
    pivot = _pivot(about)
    if rotation is None or rotation == "-" or (not points and wants_stream([rotation], stream)):
        if points:
            raise click.UsageError("rows that carry their own rotation take no POINTS arguments")
        _rotate_each_row(settings, reporter, stream, inverse, rotation_only, pivot)
        return
    _rotation_first(rotation, points)
    # SPEC §16's order: the pose and the points in the input's axes, the points
    # moved, then re-expressed in the output's axes and scaled, as a plan does.
    q, t, _ = read_poses([rotation], settings, reporter, conv=reading(settings.conv))
    t = t * 0.0 if rotation_only else t

    def moved(p):
        out = transform_points(q, t, p - pivot, inverse=inverse) + pivot
        return [Block("points", ["x", "y", "z"], reframe_points(out, settings.conv))]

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


def finite_points(values: np.ndarray, what: str = "a point") -> np.ndarray:
    bad = ~np.isfinite(values).all(axis=1)
    if bad.any():
        raise InvalidRotationError.where(bad, lambda i: f"{what} must be finite, found NaN or infinity")
    return values


def _rotation_first(rotation: str, points) -> None:
    """``rotate 1,0,0 aa:0,0,1,90``: a point before its rotation is bad usage
    that says the rotation comes first (SPEC §19)."""
    try:
        first = parse_rotation(rotation)
    except LiteralError:
        return
    if first.kind is not None or len(first.numbers) != 3:
        return
    for i, text in enumerate(points):
        try:
            if len(parse_numbers(text)) == 3:
                continue
        except LiteralError:
            pass
        try:
            later = parse_rotation(text)
        except LiteralError:
            continue
        if later.kind is not None or len(later.numbers) in (4, 9, 12, 16):
            raise click.UsageError(f"argument 1 ({rotation.strip()!r}) is a point and argument {i + 2} "
                                   f"({text.strip()!r}) a rotation: the rotation comes first, "
                                   "quatcli rotate ROTATION POINT…")


def _rotate_each_row(settings, reporter, stream, inverse: bool, rotation_only: bool, pivot: np.ndarray) -> None:
    """Rows that carry a rotation and a point: each point turned by its own
    rotation, and moved by its position when the rows carry a pose (the
    rotation and position columns pass through unchanged)."""
    from ..engine.streaming import quats_of, run_rows, translation_of

    if (stream.group or "").lower() == "all":  # one point a row: which group's turn it takes is the user's to say
        raise click.UsageError("rotate turns each row's point x,y,z by one rotation: --group all names every "
                               "group; give --group NAME")
    read_in = reading(settings.conv)

    def step(layout, values):
        p = finite_points(values[:, :3])
        q, warnings = quats_of(layout, values[:, 3:], read_in)
        t = None if rotation_only else translation_of(layout, values, read_in)
        t = np.zeros(3) if t is None else finite_points(t, "a pose's position")
        out = transform_points(q, t, p - pivot, inverse=inverse) + pivot
        return [Block("points", ["x", "y", "z"], reframe_points(out, settings.conv))], warnings

    run_rows(settings, reporter, stream, role="posed-points", names_for=lambda layout: ["x", "y", "z"], step=step,
             stateless=True)
