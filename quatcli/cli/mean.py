import click
import numpy as np

from ..core.measures import MeanSum
from ..core.quaternion import InvalidRotationError, unit_distance
from ..io.table import Block
from .options import ROTATION, QuatcliCommand, shared_options, stream_options, to_option
from ..engine.runtime import DataError, Reporter, emit_rotations, read_rotations, wants_stream
from ..io.spool import Spool


@click.command(cls=QuatcliCommand, short_help="The mean rotation of rotations or rows.", epilog="""\b
Examples:
  quatcli mean q:1,0,0,0 aa:0,0,1,20 aa:0,0,1,40
  quatcli mean < examples/estimate.csv
  quatcli mean --weights quality --to euler < examples/samples.csv
""")
@click.argument("rotations", nargs=-1, type=ROTATION)
@click.option("--weights", metavar="COLUMN", help="Weigh each row by this column (a name or 1-based index).")
@to_option("quat")
@stream_options
@shared_options
def mean(rotations, weights, targets, stream, settings):
    """The mean rotation of ROTATIONS or of rows: the one minimising the
    summed squared chordal distance (scipy's Rotation.mean).

    Writes the rotation, then n, and the RMS and the largest angle from the
    rows to it (degrees, or radians with --radians). Rows that carry a
    position (tx,ty,tz, a TUM, EuRoC or KITTI row) give their (weighted)
    mean position too, before the rotation, as a pose row is written.
    """
    reporter = Reporter(settings)
    if wants_stream(rotations, stream):
        stream.extra_column = weights
        stream.wants_translation = True
        acc, spool, position = _read_rows(settings, reporter, stream, weights is not None)
        settings.header = settings.header or not stream.no_header  # rows in: the summary row is named
    else:
        if weights:
            raise click.UsageError("--weights names a column of rows; ROTATIONS given as arguments weigh the same")
        if not rotations:
            raise click.UsageError("give ROTATIONS as arguments, or pipe rows into stdin")
        acc, spool, position = MeanSum(), Spool(4), None
        q = read_rotations(rotations, settings, reporter)
        acc.add(q)
        spool.write(q)
    if acc.count == 0:
        raise DataError("no rotations to average: the input has no data rows")
    try:
        centre = acc.mean()
    except ValueError as exc:
        raise DataError(str(exc).replace("Expected", "expected")) from None
    squares, largest = 0.0, 0.0
    for block in spool.read():  # a block at a time: memory stays flat
        angles = unit_distance(block, centre)
        angles = np.rad2deg(angles) if settings.conv.degrees else angles
        squares += float(np.sum(angles * angles))
        largest = max(largest, float(np.max(angles, initial=0.0)))
    unit = "" if settings.conv.degrees else "[rad]"
    stats = Block("stats", ["n", f"rms{unit}", f"max{unit}"],
                  np.array([[acc.count, np.sqrt(squares / acc.count), largest]]))
    leading = [] if position is None else [Block("translation", position.names, position.mean()[None])]
    emit_rotations(centre[None], targets, settings, reporter, leading=leading, trailing=[stats],
                   label=lambda row: "the mean")


class _PositionSum:
    """Σ wᵢ tᵢ and Σ wᵢ over chunks: the weighted mean position."""

    def __init__(self, names: list[str]):
        self.names, self.total, self.weight = names, np.zeros(3), 0.0

    def add(self, t: np.ndarray, w: np.ndarray | None) -> None:
        self.total += np.sum(t, axis=0) if w is None else w @ t
        self.weight += len(t) if w is None else float(np.sum(w))

    def mean(self) -> np.ndarray:
        return self.total / self.weight


def _read_rows(settings, reporter, stream, weighted: bool):
    from ..engine.streaming import quats_of, rows_of, translation_of
    from ..io.kinds import TRANSLATION_NAMES

    acc, spool = MeanSum(), Spool(4)
    found: list[_PositionSum] = []
    positioned: list[bool] = []

    def step(layout, values):
        q, notes = quats_of(layout, values, settings.conv)
        parts = [q]
        if weighted:
            w = values[:, -1]
            bad = ~np.isfinite(w) | (w < 0)
            if bad.any():
                raise InvalidRotationError.where(bad, lambda i: f"a weight must be finite and not negative, "
                                                                f"found {w[i]!r}")
            parts.append(w[:, None])
        t = translation_of(layout, values, settings.conv)
        if not found:
            found.append(_PositionSum(layout.translation_names or list(TRANSLATION_NAMES)))
            positioned.append(t is not None)
        if positioned[0]:
            if t is None:
                raise InvalidRotationError.where(np.ones(len(q), dtype=bool), lambda i: "a row without a position "
                                                 "after rows with one: the mean position needs each row's")
            parts.append(t)
        return [Block("quat", [], np.column_stack(parts))], notes

    for values in rows_of(settings, reporter, stream, "rotation", step, "quat"):
        w = values[:, 4] if weighted else None
        acc.add(values[:, :4], w)
        spool.write(values[:, :4])
        if positioned[0]:
            found[0].add(values[:, -3:], w)
    return acc, spool, found[0] if found and positioned[0] and found[0].weight > 0 else None
