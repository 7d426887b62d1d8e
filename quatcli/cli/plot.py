"""quatcli plot: a series against time, or the trajectory's triads, as a
picture (SPEC §15). Rows are read exactly as every command reads them;
matplotlib is the optional extra ``quatcli[plot]``, imported here only."""

from __future__ import annotations

import os

import click
import numpy as np

from .options import ROTATION, QuatcliCommand, reference_options, shared_options, stream_options
from ..engine.plot_rows import (PIECEWISE_CONSTANT, SERIES, Rows, names_and_label, reduced, series_values, single,
                                tip_path)
from ..engine.runtime import DataError, Reporter, wants_stream

SUFFIXES = (".png", ".svg", ".pdf")
#: Triads drawn when --every does not say: about this many along the path.
TRIADS = 40


@click.command(cls=QuatcliCommand, short_help="Draw rows as a picture: PNG, SVG or PDF.", epilog="""\b
Examples:
  quatcli plot -o angles.png < examples/keyframes.csv
  quatcli plot --to rates -o gyro.svg examples/camera_path.csv
  quatcli plot --against examples/truth.csv -o error.png < examples/estimate.csv
  quatcli plot --triads -o path.png < examples/camera_path.csv
  quatcli plot --label keys,camera -o two.png examples/keyframes.csv examples/camera_path.csv
""")
@click.argument("rows", nargs=-1, type=ROTATION, metavar="[FILE…]")
@click.option("-o", "--output", required=True, type=click.Path(dir_okay=False),
              help="The picture to write: .png, .svg or .pdf.")
@click.option("--to", "series", type=click.Choice(SERIES), default="euler", show_default=True,
              help="What to draw against time: Euler angles (unwrapped), quaternion components (sign-continuous), "
                   "rotation vectors, angular rates between rows (steps: each holds over its segment), the "
                   "angular speed |ω| (steps), each row's rotation angle; or path: the tip of --vector turned "
                   "by each row, on the unit sphere, in 3D.")
@click.option("--label", "labels", metavar="A,B,…",
              help="Each input's name in the legend, comma-separated [default: the file names].")
@click.option("--vector", default="1,0,0", show_default=True, metavar="X,Y,Z",
              help="With --to path: the vector whose tip is drawn (normalised).")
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
def plot(rows, output, series, labels, vector, against, match_time, triads, every, width, title, show, stream,
         settings):
    """Draw rows as a picture: a series against time (or row number), or
    with --triads the trajectory in 3D.

    Rows come from stdin or FILEs and are read as every command reads them
    (formats, roles, units, conventions), with the same warnings (gimbal
    lock; --strict makes them errors). Several FILEs are several series,
    labelled by file name or --label; --group all draws every rotation
    group. Euler angles are unwrapped, in the unit in force; rates and
    speed are per second (per row without a time), drawn as steps: each
    holds over its segment. --to path draws the tip of --vector turned by
    each row on the unit sphere, in 3D. A series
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
    if triads and series == "path":
        raise click.UsageError("--triads draws the trajectory's poses; --to path the tip of a vector: give one")
    folder = os.path.dirname(output)
    if folder and not os.path.isdir(folder):
        raise DataError(f"cannot write {output}: the folder {folder!r} does not exist")
    sources = stream.sources or ["stdin"]
    names = [os.path.basename(p) for p in sources]
    if labels is not None:
        names = [n.strip() for n in labels.split(",")]
        if len(names) != len(sources):
            raise click.BadParameter(f"expected one label for each of the {len(sources)} input"
                                     f"{'s' if len(sources) != 1 else ''}, got {len(names)}: {labels!r}",
                                     param_hint="--label")
    tip = _unit_vector(vector)
    figure_module = _matplotlib(show)
    reporter = Reporter(settings)
    stream.extra_column = "time?"
    stream.wants_translation = triads
    name = title or ", ".join(names)
    if triads:
        drawn = _triad_figure(figure_module, settings, reporter, stream, every, width, name)
    elif series == "path":
        drawn = _path_figure(figure_module, settings, reporter, stream, tip, width, name, names)
    else:
        drawn = _series_figure(figure_module, settings, reporter, stream, series, against, match_time, width, name,
                               names)
    try:
        save(drawn, output)
    except OSError as exc:
        raise DataError(f"cannot write {output}: {exc.strerror or exc}") from None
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


def _unit_vector(text: str) -> np.ndarray:
    try:
        v = np.array([float(c) for c in text.split(",")], dtype=np.float64)
    except ValueError:
        v = np.zeros(0)
    if v.shape != (3,) or not np.isfinite(v).all() or not np.linalg.norm(v):
        raise click.BadParameter(f"expected three numbers X,Y,Z, not all 0, got {text!r}", param_hint="--vector")
    return v / np.linalg.norm(v)


def save(figure, path: str) -> None:
    """Write the picture (the one place a test can take the figure from)."""
    figure.savefig(path)


def _series_figure(Figure, settings, reporter, stream, series, against, match_time, width, name, labels):
    conv = settings.conv
    inputs = [Rows(settings, reporter, single(stream, path), euler_notes=series == "euler" and against is None)
              for path in (stream.sources or [None])]
    names, y_label = names_and_label(series, conv, against, all(r.timed for r in inputs))
    start = min(r.origin_seconds for r in inputs)
    figure = Figure(figsize=(width / 100, 4.8), dpi=100)
    ax = figure.add_subplot()
    several = len(inputs) > 1
    styles = ("-", "--", ":", "-.")
    drawn = 0
    for rows, label in zip(inputs, labels):
        x, y = reduced(series_values(rows, series, conv, against, match_time, stream.time_column, settings,
                                     reporter), rows, width)
        x = x + (rows.origin_seconds - start)
        for k, (prefix, suffix) in enumerate(rows.groups):
            for j, column in enumerate(names):
                legend = f"{prefix}{column}{suffix}" if k or prefix or suffix else column
                ax.plot(x, y[:, k * len(names) + j], label=f"{label}: {legend}" if several else legend,
                        linewidth=0.9, color=(f"C{j}" if len(names) > 1 else f"C{drawn}") if several or len(rows.groups) > 1 else None,
                        linestyle=styles[drawn % len(styles)],
                        drawstyle="steps-pre" if series in PIECEWISE_CONSTANT else "default")
            drawn += 1
    ax.set_xlabel(inputs[0].x_label if len({r.x_label for r in inputs}) == 1 else "time [s] or row")
    ax.set_ylabel(y_label)
    ax.set_title(name)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best")
    figure.tight_layout()
    return figure


def _path_figure(Figure, settings, reporter, stream, vector, width, name, labels):
    """The tip of a unit vector turned by each row's rotation, on the unit sphere, in 3D."""
    inputs = [Rows(settings, reporter, single(stream, path)) for path in (stream.sources or [None])]
    figure = Figure(figsize=(width / 100, width / 100 * 0.75), dpi=100)
    ax = figure.add_subplot(projection="3d")
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 37), np.linspace(0, np.pi, 19))
    ax.plot_wireframe(np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v), color="0.85", linewidth=0.4)
    several = len(inputs) > 1
    for rows, label in zip(inputs, labels):
        for (prefix, suffix), tips in zip(rows.groups, tip_path(rows, vector, 4 * width)):
            group = f"{prefix}{suffix}".strip(" ._")
            text = ": ".join(t for t in (label if several else "", group) if t) or "path"
            ax.plot(tips[:, 0], tips[:, 1], tips[:, 2], linewidth=1.4, label=text)
            ax.scatter(tips[:1, 0], tips[:1, 1], tips[:1, 2], s=18)  # where it starts
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    ax.set_xlim(-1, 1), ax.set_ylim(-1, 1), ax.set_zlim(-1, 1)
    ax.set_box_aspect((1, 1, 1))
    ax.set_title(f"{name}: the tip of ({_numbers(vector)}) on the unit sphere")
    ax.legend(loc="upper left")
    return figure


def _numbers(v) -> str:
    return ", ".join(f"{float(c):.4g}" for c in v)


def _triad_figure(Figure, settings, reporter, stream, every, width, name):
    from mpl_toolkits.mplot3d.art3d import Line3DCollection

    from ..core.matrix import unit_matrix

    rows = Rows(settings, reporter, stream)
    step = every or max(1, -(-rows.count // TRIADS))
    path_step = max(1, rows.count // (4 * width))
    path, poses, index = [], [], 0
    for x, qs, position in rows.blocks():
        at = np.arange(index, index + len(x))
        path.append(position[at % path_step == 0])
        poses.append(np.hstack((qs[0], position))[at % step == 0])
        index += len(x)
    path, poses = np.concatenate(path), np.concatenate(poses)
    extent = float(np.ptp(path, axis=0).max()) or 1.0
    length = 0.08 * extent
    figure = Figure(figsize=(width / 100, width / 100 * 0.75), dpi=100)
    ax = figure.add_subplot(projection="3d")
    ax.plot(path[:, 0], path[:, 1], path[:, 2], color="0.4", linewidth=0.8, label="path")
    R = unit_matrix(poses[:, :4])
    origins = poses[:, 4:7]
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
