import click
import numpy as np

from ..core.measures import AlignSum
from ..core.quaternion import InvalidRotationError
from ..io.table import Block
from .options import QuatcliCommand, shared_options, stream_options, to_option
from ..engine.runtime import DataError, Reporter, emit_rotations, wants_stream
from ..io.spool import Spool


@click.command(cls=QuatcliCommand, short_help="The rotation that best turns vectors u into v.", epilog="""\b
Examples:
  quatcli align < examples/pairs.csv                 # columns ux,uy,uz,vx,vy,vz
  quatcli align --to euler --columns 1,2,3,4,5,6 < examples/pairs.csv
""")
@click.argument("files", nargs=-1)
@to_option("quat")
@stream_options(holds="the vectors ux,uy,uz,vx,vy,vz (and a weight)")
@shared_options(writes_rotations=True)
def align(files, targets, stream, settings):
    """The rotation R that best turns vectors u into v: the one minimising
    Σ w‖v − R·u‖² over rows ux,uy,uz,vx,vy,vz (optional weight), as scipy's
    Rotation.align_vectors(v, u) gives it (Kabsch/Wahba).

    Writes the rotation, then n and the rmsd √(Σ w‖v − R·u‖² / Σ w). A
    warning says when the vectors do not fix the rotation (all parallel).
    """
    from ..engine.streaming import rows_of

    reporter = Reporter(settings)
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


def _turn(q, u):
    from ..core.matrix import rotate_points

    return rotate_points(q, u)

