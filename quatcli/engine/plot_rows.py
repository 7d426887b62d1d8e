"""What ``plot`` draws, without matplotlib (SPEC §15, §19): the rows of one
input read as every command reads them, spooled (x, then each rotation
group's quaternion, then the position), and the series asked for, a
block at a time, reduced to each pixel column's minimum and maximum when
longer than the picture is wide."""

from __future__ import annotations

from dataclasses import replace

import click
import numpy as np

from ..core.quaternion import FloatArray, angle, unit_distance
from ..core.series import MinMaxBins, segment_rates
from ..io import kinds
from ..io.gimbal import euler_with_notes
from ..io.schema import TIME_UNITS
from ..io.table import Block
from .runtime import DataError, Hemisphere

#: Series drawn against time (or row number); ``path`` is drawn on the sphere.
SERIES = ("euler", "quat", "rotvec", "rates", "speed", "angle", "path")
#: Series that hold over a segment between rows (a slerp's rate): drawn as steps.
PIECEWISE_CONSTANT = ("rates", "speed")


class Rows:
    """The rows of one input (stdin, or one file), spooled: x (seconds from
    the first row's time, or the row's number from 1), each rotation
    group's quaternion (the acted-on group first; every group with
    ``--group all``), and the position where asked. Reading them reports
    what the commands report, Euler angles near gimbal lock included when
    they are drawn."""

    def __init__(self, settings, reporter, stream, *, euler_notes: bool = False):
        from ..io.spool import Spool
        from .streaming import quats_of, rows_of, translation_of

        self.timed: bool | None = None
        self.time_unit = "s"
        self.groups: list[tuple[str, str]] = []  # (prefix, suffix) of each group, in the spool's order
        self.spool: Spool | None = None
        self.count, self.x0 = 0, None
        self.x_range = (np.inf, -np.inf)  # of the x written, for the pixel columns' bins
        self.positioned = stream.wants_translation

        def step(layout, values):
            groups = [layout, *layout.subs]
            if self.timed is None:
                self.timed = layout.written is not None
                self.time_unit = layout.time_unit if self.timed else "s"
                self.groups = [(g.prefix, g.suffix) for g in groups]
                if stream.wants_translation and layout.translation_at is None:
                    raise click.UsageError("--triads draws each pose at its position: the rows name none "
                                           "(tx,ty,tz, x,y,z, a pose row)")
            # Without a time, x is the row's number, set below: 0 here keeps the rows finite.
            cols, notes = [values[:, -1:] if self.timed else np.zeros((len(values), 1))], []
            for group in groups:
                q, more = quats_of(group, values, settings.conv)
                cols.append(q)
                notes += more
                if euler_notes:
                    notes += euler_with_notes(q, settings.conv)[1]
            if stream.wants_translation:
                cols.append(translation_of(layout, values, settings.conv))
            return [Block("rows", [], np.hstack(cols))], notes

        for block in rows_of(settings, reporter, stream, "rotation", step, "rows"):
            block = block.copy()
            if self.timed:
                if self.x0 is None:
                    self.x0 = float(block[0, 0])
                block[:, 0] = (block[:, 0] - self.x0) * TIME_UNITS[self.time_unit]
            else:
                block[:, 0] = np.arange(self.count, self.count + len(block)) + 1.0
            if self.spool is None:
                self.spool = Spool(block.shape[1])
            x = block[:, 0]
            self.count += len(block)
            self.x_range = (min(self.x_range[0], float(x.min())), max(self.x_range[1], float(x.max())))
            self.spool.write(block)
        if not self.count:
            raise DataError("no rows to plot")

    @property
    def origin_seconds(self) -> float:
        """The first row's time in seconds (0 without a time): several
        inputs are drawn on one clock."""
        return (self.x0 or 0.0) * TIME_UNITS[self.time_unit] if self.timed else 0.0

    def blocks(self):
        """(x, [q of each group], position or None) a spooled block at a time."""
        n = len(self.groups)
        for block in self.spool.read():
            qs = [block[:, 1 + 4 * k:5 + 4 * k] for k in range(n)]
            yield block[:, 0], qs, (block[:, 1 + 4 * n:4 + 4 * n] if self.positioned else None)

    @property
    def x_label(self) -> str:
        return "time [s]" if self.timed else "row"


def names_and_label(series: str, conv, against, timed: bool) -> tuple[list[str], str]:
    """The legend's names of one group's series, and the y axis label."""
    unit = "deg" if conv.degrees else "rad"
    per = "s" if timed else "row"
    if against is not None:
        return ["error"], f"error angle [{unit}]"
    return {
        "euler": (kinds.columns("euler", conv), f"Euler angle [{unit}] ({conv.seq}, unwrapped)"),
        "quat": (kinds.columns("quat", conv), "quaternion component"),
        "rotvec": (kinds.columns("rotvec", conv), f"rotation vector [{unit}]"),
        "rates": (["wx", "wy", "wz"], f"body angular rate [{unit}/{per}]"),
        "speed": (["|ω|"], f"angular speed [{unit}/{per}]"),
        "angle": (["angle"], f"rotation angle [{unit}]"),
    }[series]


def series_values(rows: Rows, series: str, conv, against=None, match_time=None, time_column=None, settings=None,
                  reporter=None):
    """Each spooled block's (x, y), y (n, groups × columns): the series asked
    for, group after group."""
    from .keyframe_columns import Unwrapper

    reference = None
    if against is not None:
        from .evaluation import Pairing, Reference, tolerance_seconds

        reference = Reference(against, settings, reporter, timed=match_time is not None, time_column=time_column)
        tolerance = tolerance_seconds(Pairing(match_time), rows.time_unit) if match_time is not None else None
    n = len(rows.groups)
    hemispheres = [Hemisphere() for _ in range(n)]
    unwraps = [Unwrapper(360.0 if conv.degrees else 2 * np.pi) for _ in range(n)] if series == "euler" else []
    previous: list[tuple | None] = [None] * n
    unmatched = 0
    for x, qs, _ in rows.blocks():
        ys = []
        for k, q in enumerate(qs):
            if reference is not None:
                if match_time is None:
                    y = unit_distance(reference.take(len(q)), q)[:, None]
                else:
                    seconds = x + (rows.x0 or 0) * TIME_UNITS[rows.time_unit]
                    pick, ok = reference.nearest(seconds, tolerance)
                    y = np.where(ok, unit_distance(reference.q[pick], q), np.nan)[:, None]
                    unmatched += int((~ok).sum())
                y = np.rad2deg(y) if conv.degrees else y
            elif series == "euler":
                y = unwraps[k](kinds.from_quat("euler", q, conv))
            elif series == "quat":
                y = hemispheres[k](q)
                y = y[:, [1, 2, 3, 0]] if conv.scalar_last else y
            elif series == "rotvec":
                y = kinds.from_quat("rotvec", q, conv)
            elif series in PIECEWISE_CONSTANT:
                y = segment_rates(q, x, previous=previous[k], degrees=conv.degrees)
                previous[k] = (q[-1], float(x[-1]))
                if series == "speed":
                    y = np.linalg.norm(y, axis=1)[:, None]
            else:
                y = angle(q, degrees=conv.degrees)[:, None]
            ys.append(y)
        yield x, np.hstack(ys)
    if unmatched:
        reporter.warn(f"{unmatched:,} row{'s' if unmatched != 1 else ''} had no row of {against} within "
                      f"{match_time} in time: not drawn")


def reduced(values, rows: Rows, width: int) -> tuple[FloatArray, FloatArray]:
    """The points drawn: every point of a series no longer than twice the
    width, else each pixel column's minimum and maximum (SPEC §15)."""
    if rows.count <= 2 * width:
        parts = list(values)
        return np.concatenate([p[0] for p in parts]), np.concatenate([p[1] for p in parts])
    x0, x1 = rows.x_range
    bins = None
    for x, y in values:
        if bins is None:
            bins = MinMaxBins(x0, x1, width=width, series=y.shape[1])
        bins.add(x, y)
    return bins.polyline()


def tip_path(rows: Rows, vector: FloatArray, points: int) -> list[FloatArray]:
    """Per group, the tip of the unit ``vector`` turned by each row's
    rotation (about ``points`` of them, every k-th row and the last)."""
    from ..core.matrix import unit_matrix

    step = max(1, -(-rows.count // points))
    out: list[list[FloatArray]] = [[] for _ in rows.groups]
    index, last = 0, None
    for x, qs, _ in rows.blocks():
        at = np.arange(index, index + len(x)) % step == 0
        for k, q in enumerate(qs):
            out[k].append(unit_matrix(q[at]) @ vector)
        last = [q[-1:] for q in qs]
        index += len(x)
    if (rows.count - 1) % step:
        for k, q in enumerate(last):
            out[k].append(unit_matrix(q) @ vector)
    return [np.concatenate(parts) for parts in out]


def single(stream, path):
    """The stream options for one of several inputs."""
    return replace(stream, sources=None if path in (None, "-") else [path])
