"""quatcli plot: a series against time, or the trajectory's triads, as a
picture (SPEC §15). Rows are read exactly as every command reads them;
matplotlib is the optional extra ``quatcli[plot]``, imported here only."""

from __future__ import annotations

import os

import click
import numpy as np

from ..core.quaternion import FloatArray, angle, unit_distance
from ..core.series import MinMaxBins, segment_rates
from ..io import kinds
from ..io.schema import TIME_UNITS
from ..io.table import Block
from .options import ROTATION, QuatcliCommand, reference_options, shared_options, stream_options
from ..engine.runtime import DataError, Hemisphere, Reporter, wants_stream

SERIES = ("euler", "quat", "rotvec", "rates", "angle")
SUFFIXES = (".png", ".svg", ".pdf")
#: Triads drawn when --every does not say: about this many along the path.
TRIADS = 40


@click.command(cls=QuatcliCommand, short_help="Draw rows as a picture: PNG, SVG or PDF.", epilog="""\b
Examples:
  quatcli plot -o angles.png < examples/keyframes.csv
  quatcli plot --to rates -o gyro.svg examples/camera_path.csv
  quatcli plot --against examples/truth.csv -o error.png < examples/estimate.csv
  quatcli plot --triads -o path.png < examples/camera_path.csv
""")
@click.argument("rows", nargs=-1, type=ROTATION, metavar="[FILE…]")
@click.option("-o", "--output", required=True, type=click.Path(dir_okay=False),
              help="The picture to write: .png, .svg or .pdf.")
@click.option("--to", "series", type=click.Choice(SERIES), default="euler", show_default=True,
              help="What to draw against time: Euler angles (unwrapped), quaternion components (sign-continuous), "
                   "rotation vectors, angular rates between rows, or each row's rotation angle.")
@reference_options("Draw the error angle of each row against FILE's (row by row, or by --match-time).",
                   "The rows' time column [default: the one the header names].")
@click.option("--triads", is_flag=True, help="Draw the trajectory in 3D with each pose's axes (red x, green y, blue z).")
@click.option("--every", type=click.IntRange(min=1), metavar="N",
              help=f"With --triads: a triad every N rows [default: about {TRIADS} along the path].")
@click.option("--width", type=click.IntRange(min=200, max=20000), default=1200, show_default=True,
              help="The picture's width in pixels; longer series are reduced to each pixel column's min and max.")
@click.option("--title", help="The picture's title [default: the input's name].")
@click.option("--show", is_flag=True, help="Also open a window, where a display exists.")
@stream_options
@shared_options(writes_rotations=False)
def plot(rows, output, series, against, match_time, triads, every, width, title, show, stream, settings):
    """Draw rows as a picture: a series against time (or row number), or
    with --triads the trajectory in 3D.

    Rows come from stdin or FILEs and are read as every command reads them
    (formats, roles, units, conventions). Euler angles are unwrapped, in the
    unit in force; rates are per second (per row without a time). A series
    longer than the picture is wide is reduced to each pixel column's
    minimum and maximum, so a million rows draw in seconds and flat memory.
    """
    suffix = os.path.splitext(output)[1].lower()
    if suffix not in SUFFIXES:
        raise click.BadParameter(f"expected a .png, .svg or .pdf file, got {output!r}", param_hint="--output")
    if match_time is not None and against is None:
        raise click.UsageError("--match-time pairs rows with --against FILE's by time: give --against")
    if triads and against is not None:
        raise click.UsageError("--triads draws the trajectory; --against the error angle: give one")
    if not wants_stream(rows, stream):
        raise click.UsageError("plot draws rows: give FILEs of rows, or pipe rows into stdin")
    figure_module = _matplotlib(show)
    reporter = Reporter(settings)
    stream.extra_column = "time?"
    stream.wants_translation = triads
    name = title or (", ".join(os.path.basename(p) for p in stream.sources) if stream.sources else "stdin")
    if triads:
        drawn = _triad_figure(figure_module, settings, reporter, stream, every, width, name)
    else:
        drawn = _series_figure(figure_module, settings, reporter, stream, series, against, match_time, width, name)
    save(drawn, output)
    if show:
        import matplotlib.pyplot as plt

        plt.show()


def _matplotlib(show: bool):
    """matplotlib's Figure class, with a non-interactive backend unless --show."""
    try:
        import matplotlib
    except ImportError:
        raise DataError("quatcli plot draws with matplotlib, which is not installed: pip install 'quatcli[plot]'") \
            from None
    if not show:
        matplotlib.use("Agg")
    matplotlib.rcParams["svg.fonttype"] = "none"  # labels stay text in an SVG: searchable, and small
    if show:
        import matplotlib.pyplot as plt

        return plt.figure
    from matplotlib.figure import Figure

    return Figure


def save(figure, path: str) -> None:
    """Write the picture (the one place a test can take the figure from)."""
    figure.savefig(path)


class Rows:
    """The rows of every source, a block at a time, spooled: x (seconds
    from the first row's time, or the row's number), the rotation, and the
    position where asked."""

    def __init__(self, settings, reporter, stream):
        from ..io.spool import Spool
        from ..engine.streaming import quats_of, rows_of, translation_of

        self.timed: bool | None = None
        self.time_unit = "s"
        width = 4 + 1 + (3 if stream.wants_translation else 0)
        self.spool = Spool(width)
        self.count, self.x0 = 0, None
        self.x_range = (np.inf, -np.inf)  # of the x written, for the pixel columns' bins

        def step(layout, values):
            q, notes = quats_of(layout, values, settings.conv)
            if self.timed is None:
                self.timed = layout.written is not None
                self.time_unit = layout.time_unit if self.timed else "s"
                if stream.wants_translation and layout.translation_at is None:
                    raise click.UsageError("--triads draws each pose at its position: the rows name none "
                                           "(tx,ty,tz, x,y,z, a pose row)")
            t = values[:, -1] if self.timed else np.full(len(q), np.nan)
            cols = [q, t[:, None]]
            if stream.wants_translation:
                cols.append(translation_of(layout, values, settings.conv))
            return [Block("rows", [], np.hstack(cols))], notes

        for block in rows_of(settings, reporter, stream, "rotation", step, "rows"):
            block = block.copy()
            if self.timed:
                if self.x0 is None:
                    self.x0 = float(block[0, 4])
                block[:, 4] = (block[:, 4] - self.x0) * TIME_UNITS[self.time_unit]
            else:
                block[:, 4] = np.arange(self.count, self.count + len(block)) + 1.0
            x = block[:, 4]
            self.count += len(block)
            self.x_range = (min(self.x_range[0], float(x.min())), max(self.x_range[1], float(x.max())))
            self.spool.write(block)
        if not self.count:
            raise DataError("no rows to plot")

    def blocks(self):
        return self.spool.read()

    @property
    def x_label(self) -> str:
        return "time [s]" if self.timed else "row"


def _series_figure(Figure, settings, reporter, stream, series, against, match_time, width, name):
    conv = settings.conv
    rows = Rows(settings, reporter, stream)
    if series == "rates" and not rows.timed:
        raise click.UsageError("--to rates needs the rows' time (a time column, or --time-column)")
    values = _series_values(rows, series, conv, against, match_time, stream.time_column, settings, reporter)
    unit = "deg" if conv.degrees else "rad"
    if against is not None:
        names, y_label = ["error"], f"error angle [{unit}]"
    else:
        names, y_label = {
            "euler": (kinds.columns("euler", conv), f"Euler angle [{unit}] ({conv.seq}, unwrapped)"),
            "quat": (kinds.columns("quat", conv), "quaternion component"),
            "rotvec": (kinds.columns("rotvec", conv), f"rotation vector [{unit}]"),
            "rates": (["wx", "wy", "wz"], f"body angular rate [{unit}/s]"),
            "angle": (["angle"], f"rotation angle [{unit}]"),
        }[series]
    x, y = reduced(values, rows, width)
    figure = Figure(figsize=(width / 100, 4.8), dpi=100)
    ax = figure.add_subplot()
    for j, label in enumerate(names):
        ax.plot(x, y[:, j], label=label, linewidth=0.9)
    ax.set_xlabel(rows.x_label)
    ax.set_ylabel(y_label)
    ax.set_title(name)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best")
    figure.tight_layout()
    return figure


def _series_values(rows: Rows, series, conv, against, match_time, time_column, settings, reporter):
    """Each spooled block's (x, y), y the series asked for."""
    reference = None
    if against is not None:
        from ..engine.evaluation import Pairing, Reference, tolerance_seconds

        reference = Reference(against, settings, reporter, timed=match_time is not None, time_column=time_column)
        tolerance = tolerance_seconds(Pairing(match_time), rows.time_unit) if match_time is not None else None
    hemisphere = Hemisphere()
    unwrap = None
    if series == "euler":
        from .euler import Unwrapper

        unwrap = Unwrapper(360.0 if conv.degrees else 2 * np.pi)
    previous = None
    unmatched = 0
    for block in rows.blocks():
        q, x = block[:, :4], block[:, 4]
        if reference is not None:
            if match_time is None:
                ref = reference.take(len(q))
                y = unit_distance(ref, q)[:, None]
            else:
                seconds = x + (rows.x0 or 0) * TIME_UNITS[rows.time_unit]
                pick, ok = reference.nearest(seconds, tolerance)
                y = np.where(ok, unit_distance(reference.q[pick], q), np.nan)[:, None]
                unmatched += int((~ok).sum())
            y = np.rad2deg(y) if conv.degrees else y
        elif series == "euler":
            y = unwrap(kinds.from_quat("euler", q, conv))
        elif series == "quat":
            y = hemisphere(q)
            y = y[:, [1, 2, 3, 0]] if conv.scalar_last else y
        elif series == "rotvec":
            y = kinds.from_quat("rotvec", q, conv)
        elif series == "rates":
            y = segment_rates(q, x, previous=previous, degrees=conv.degrees)
            previous = (q[-1], float(x[-1]))
        else:
            y = angle(q, degrees=conv.degrees)[:, None]
        yield x, y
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


def _triad_figure(Figure, settings, reporter, stream, every, width, name):
    from mpl_toolkits.mplot3d.art3d import Line3DCollection

    from ..core.matrix import unit_matrix

    rows = Rows(settings, reporter, stream)
    step = every or max(1, -(-rows.count // TRIADS))
    path_step = max(1, rows.count // (4 * width))
    path, poses, index = [], [], 0
    for block in rows.blocks():
        at = np.arange(index, index + len(block))
        path.append(block[at % path_step == 0, 5:8])
        poses.append(block[at % step == 0])
        index += len(block)
    path, poses = np.concatenate(path), np.concatenate(poses)
    extent = float(np.ptp(path, axis=0).max()) or 1.0
    length = 0.08 * extent
    figure = Figure(figsize=(width / 100, width / 100 * 0.75), dpi=100)
    ax = figure.add_subplot(projection="3d")
    ax.plot(path[:, 0], path[:, 1], path[:, 2], color="0.4", linewidth=0.8, label="path")
    R = unit_matrix(poses[:, :4])
    origins = poses[:, 5:8]
    for k, colour in enumerate(("red", "green", "blue")):
        tips = origins + length * R[:, :, k]
        ax.add_collection3d(Line3DCollection(np.stack((origins, tips), axis=1), colors=colour, linewidths=1.2,
                                             label="xyz"[k]))
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    ax.set_title(f"{name}: a triad every {step} row{'s' if step != 1 else ''}")
    centre, half = (path.max(axis=0) + path.min(axis=0)) / 2, extent / 2 + length
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.legend(loc="upper left")
    return figure
