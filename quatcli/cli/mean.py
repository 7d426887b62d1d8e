from dataclasses import dataclass, replace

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
        groups = _read_rows(settings, reporter, stream, weights is not None)
        if stream.explain:  # the roles said, no row read: nothing to average
            return
        settings.header = settings.header or not stream.no_header  # rows in: the summary row is named
    else:
        if weights:
            raise click.UsageError("--weights names a column of rows; ROTATIONS given as arguments weigh the same")
        if not rotations:
            raise click.UsageError("give ROTATIONS as arguments, or pipe rows into stdin")
        acc, spool = MeanSum(), Spool(4)
        q = read_rotations(rotations, settings, reporter)
        acc.add(q)
        spool.write(q)
        groups = [_Group("", acc, spool, None)]
    if not groups or groups[0].acc.count == 0:
        raise DataError("no rotations to average: the input has no data rows")
    summaries = [_summary(group, settings) for group in groups]
    if len(groups) == 1:
        centre, leading, stats = summaries[0]
        emit_rotations(centre[None], targets, settings, reporter, leading=leading, trailing=[stats],
                       label=lambda row: "the mean")
        return
    # --group all: each group's mean, position and figures under its own prefix (a.qw, …, a.n, b.qw, …).
    from ..engine.runtime import emit, representation_blocks

    blocks = []
    for group, (centre, leading, stats) in zip(groups, summaries):
        own, notes = representation_blocks(centre[None], targets, settings.conv)
        for note in notes:
            reporter.note(f"the mean of {group.name or 'the first group'}", note)
        # A position keeps the names it was read under, which carry the prefix already (b_tx).
        blocks += [*leading, *(replace(b, names=[f"{group.prefix}{n}{group.suffix}" for n in b.names])
                               for b in [*own, stats])]
    emit(blocks, settings, lambda row: "the mean")


@dataclass
class _Group:
    """One rotation group's running sums (its prefix and suffix name its columns)."""

    name: str
    acc: MeanSum
    spool: Spool
    position: "_PositionSum | None"
    prefix: str = ""
    suffix: str = ""


def _summary(group: _Group, settings):
    """(mean rotation (4,), leading position blocks, the stats block) of a group."""
    try:
        centre = group.acc.mean()
    except ValueError as exc:
        raise DataError(str(exc).replace("Expected", "expected")) from None
    squares, largest = 0.0, 0.0
    for block in group.spool.read():  # a block at a time: memory stays flat
        angles = unit_distance(block, centre)
        angles = np.rad2deg(angles) if settings.conv.degrees else angles
        squares += float(np.sum(angles * angles))
        largest = max(largest, float(np.max(angles, initial=0.0)))
    unit = "" if settings.conv.degrees else "[rad]"
    count = group.acc.count
    stats = Block("stats", ["n", f"rms{unit}", f"max{unit}"], np.array([[count, np.sqrt(squares / count), largest]]))
    position = group.position
    leading = [] if position is None or position.weight == 0 else [
        Block("translation", position.names, position.mean()[None])]
    return centre, leading, stats


class _PositionSum:
    """Σ wᵢ tᵢ and Σ wᵢ over chunks: the weighted mean position."""

    def __init__(self, names: list[str]):
        self.names, self.total, self.weight = names, np.zeros(3), 0.0

    def add(self, t: np.ndarray, w: np.ndarray | None) -> None:
        self.total += np.sum(t, axis=0) if w is None else w @ t
        self.weight += len(t) if w is None else float(np.sum(w))

    def mean(self) -> np.ndarray:
        return self.total / self.weight


def _read_rows(settings, reporter, stream, weighted: bool) -> list[_Group]:
    """Every group's sums (one group unless --group all), read in one pass."""
    from ..engine.streaming import group_name, quats_of, rows_of, translation_of
    from ..io.kinds import TRANSLATION_NAMES

    groups: list[_Group] = []
    widths: list[int] = []  # each group's columns in the step's block: q (4), w?, t (3)?

    def step(layout, values):
        members = [layout, *layout.subs]
        w = None
        if weighted:
            w = values[:, -1]
            bad = ~np.isfinite(w) | (w < 0)
            if bad.any():
                raise InvalidRotationError.where(bad, lambda i: f"a weight must be finite and not negative, "
                                                                f"found {w[i]!r}")
        parts, notes = [], []
        for k, group in enumerate(members):
            q, more = quats_of(group, values, settings.conv)
            notes += more
            t = translation_of(group, values, settings.conv)
            if len(groups) < len(members):
                position = _PositionSum(group.translation_names or list(TRANSLATION_NAMES)) if t is not None else None
                multi = len(members) > 1
                groups.append(_Group(group_name(group), MeanSum(), Spool(4), position,
                                     group.prefix if multi else "", group.suffix if multi else ""))
                widths.append(4 + int(weighted) + (3 if t is not None else 0))
            if groups[k].position is not None and t is None:
                raise InvalidRotationError.where(np.ones(len(q), dtype=bool), lambda i: "a row without a position "
                                                 "after rows with one: the mean position needs each row's")
            parts += [q] + ([w[:, None]] if weighted else []) + ([t] if groups[k].position is not None else [])
        return [Block("quat", [], np.column_stack(parts))], notes

    for values in rows_of(settings, reporter, stream, "rotation", step, "quat"):
        at = 0
        for group, width in zip(groups, widths):
            own = values[:, at:at + width]
            at += width
            w = own[:, 4] if weighted else None
            group.acc.add(own[:, :4], w)
            group.spool.write(own[:, :4])
            if group.position is not None:
                group.position.add(own[:, -3:], w)
    return groups
