"""What every command shares at run time: exit statuses, data errors,
warnings, reading rotation arguments, and writing results."""

from __future__ import annotations

import os
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from enum import IntEnum

import click
import numpy as np

from ..io import kinds
from ..io.gimbal import euler_with_notes
from ..io import arguments
from ..io.arguments import argument_label
from ..io.literal import KINDS, LiteralError, UnknownKindError, parse_numbers, parse_rotation
from ..core.quaternion import FloatArray, InvalidRotationError, angle, continuous, to_scalar_last, unit_inverse
from ..io.table import Block, write


class ExitStatus(IntEnum):
    OK = 0
    BAD_DATA = 1
    BAD_USAGE = 2
    INTERRUPTED = 130


class DataError(click.ClickException):
    """Bad data (exit 1), shown as ``quatcli: error: …``."""

    exit_code = ExitStatus.BAD_DATA

    def show(self, file=None) -> None:
        click.echo(f"quatcli: error: {self.message}", file=file or sys.stderr)


@dataclass
class Settings:
    """The shared switches of one invocation (SPEC §1, §3, §5, §6)."""

    conv: kinds.Conventions
    source_kind: str | None
    fmt: str | None
    precision: int | None
    header: bool
    quiet: bool
    strict: bool

    @property
    def output_format(self) -> str:
        return self.fmt or ("table" if sys.stdout.isatty() else "csv")


#: Set by the entry point when stdin was closed (``<&-``): reading rows from it is an error.
STDIN_CLOSED = False


@dataclass
class StreamOptions:
    """The switches of SPEC §4 for rows read from stdin."""

    columns: str | None = None
    on_error: str = "fail"
    line_buffered: bool = False
    no_header: bool = False
    time_column: str | None = None
    delimiter: str | None = None
    #: Files to read rows from, in turn; None: stdin.
    sources: list[str] | None = None
    #: Read tx, ty, tz columns as the rows' translation (for --to pose).
    wants_translation: bool = False
    #: Also read the rows' time (as the last value; the column still passes through).
    extra_time: bool = False
    #: Also read this column (a name or 1-based index) as the last value (mean --weights).
    extra_column: str | None = None
    #: The rotation group to act on (a label, or "all"); the time column's unit.
    group: str | None = None
    time_unit: str | None = None
    #: State each column's role on stderr and stop (SPEC §11).
    explain: bool = False
    #: --in-format: read the rows as this format, whatever their header.
    in_format: str | None = None
    #: --decimal: the rows' decimal mark, "." or "," (io.decimal).
    decimal: str = "."
    #: What the command writes (a TUM file in is a TUM file out for quaternions).
    targets: tuple[str, ...] = ()
    #: The order of operations applied to each row (engine.plan.Plan), shown by --explain.
    plan: object | None = None
    #: --position-columns: the headerless rows' position x, y, z (names or 1-based indices).
    position_columns: str | None = None
    #: --records KEY: a JSON document's list of records.
    records: str | None = None
    #: --where COLUMN=VALUE conditions (engine.where.Condition), all of which a kept row meets.
    where: tuple = ()
    #: Called with (reader, layout) as each source opens, before any name is chosen: a command
    #: that writes what the input is made of decides it there (a JSON matrix stays one).
    on_open: object | None = None


def wants_stream(args: Sequence[str], options: StreamOptions | None = None, *,
                 literal=parse_rotation, what: str = "a rotation") -> bool:
    """Whether the command reads rows: ``-``, no argument while stdin is not
    a terminal, or arguments that all name files (SPEC §2), which are then
    put in ``options.sources``. An argument that is neither ``what``
    (parsed by ``literal``) nor a file is an error saying so; files and
    literals together are bad usage."""
    if list(args) == ["-"]:
        return True
    if not args:
        return not sys.stdin.isatty()
    files = []
    for i, text in enumerate(args):
        try:
            literal(text)
            is_literal = True
        except LiteralError:
            is_literal = False
        # Any file that is not a directory: a FIFO (``<(…)``), /dev/stdin
        # behind a pipe, /dev/null are read as --against and --at-file read them.
        is_file = not is_literal and os.path.exists(text) and not os.path.isdir(text)
        if not is_literal and not is_file and "-" != text:
            if os.path.isdir(text):
                raise DataError(f"{argument_label(i, text)}: {text!r} is a directory, not {what} or a file of rows")
            try:
                literal(text)
            except UnknownKindError as exc:
                raise click.UsageError(f"{argument_label(i, text)}: {exc}") from None
            except LiteralError as exc:
                raise DataError(f"{argument_label(i, text)}: {text.strip()!r} is neither {what} ({exc}) "
                                "nor a file") from None
        files.append(is_file)
    if any(files) and not all(files):
        raise click.UsageError("files of rows and rotation literals cannot be mixed: give either the files "
                               f"({', '.join(a for a, f in zip(args, files) if f)}) or the literals")
    if all(files):
        if options is None:
            raise click.UsageError("this argument takes no file")
        options.sources = list(args)
        return True
    return False


class Reporter:
    """The one way to warn: ``quatcli: warning: …`` on stderr,
    silenced by --quiet, turned into an error (exit 1) by --strict.

    A warning that repeats row after row (a :class:`~quatcli.io.kinds.Note`
    with a topic) is written for its first :attr:`SHOWN` rows; the rest are
    counted, and one line at the end says how many more there were and the
    worst of them (SPEC §6)."""

    SHOWN = 5

    def __init__(self, settings: Settings):
        self.quiet = settings.quiet
        self.strict = settings.strict
        self._topics: dict[str, list] = {}  # topic: [count, worst figure, shown, where]
        self._once: set[str] = set()  # ONCE topics already warned
        ctx = click.get_current_context(silent=True)
        if ctx is not None:
            ctx.call_on_close(self.summarise)
        if settings.conv.axes_note:
            self.warn(settings.conv.axes_note)

    def notice(self, message: str) -> None:
        """What quatcli decided where the input left it open (the time
        column's unit): ``quatcli: note: …``, silenced by --quiet, never an
        error under --strict, since nothing is wrong."""
        if not self.quiet:
            click.echo(f"quatcli: note: {message}", file=sys.stderr)

    def warn(self, message: str, *, strict_applies: bool = True, always: bool = False) -> None:
        """``strict_applies=False`` for the reports of --on-error skip, which
        are the asked-for handling, not a doubt; ``always`` for the count of
        skipped rows, which --quiet must not hide."""
        if self.strict and strict_applies:
            raise DataError(f"{message} (--strict makes warnings errors)")
        if always or not self.quiet:
            click.echo(f"quatcli: warning: {message}", file=sys.stderr)

    def note(self, where: str, note: kinds.Note) -> None:
        """A row's warning, ``where`` naming the row (``line 12``)."""
        if note.topic is None:
            self.warn(f"{where}: {note.message}")
            return
        if note.topic.startswith(kinds.ONCE):  # one warning a run, the first row it is about
            if note.topic not in self._once:
                self._once.add(note.topic)
                self.warn(f"{where}: {note.message}")
            return
        seen = self._topics.setdefault(note.topic, [0, -np.inf, "", ""])
        seen[0] += note.count
        if note.count == 1 and seen[0] <= self.SHOWN:
            self.warn(f"{where}: {note.message}")
        elif note.figure > seen[1]:
            seen[1:] = [note.figure, note.shown, where]

    def summarise(self) -> None:
        for topic, (n, _, shown, where) in self._topics.items():
            more = n - self.SHOWN
            if more > 0 and not self.quiet:
                worst = f", worst {shown} at {where}" if shown else f", the first at {where}" if where else ""
                click.echo(f"quatcli: warning: {more:,} more {topic}{worst}", file=sys.stderr)
        self._topics.clear()


def _read_arguments(texts: Sequence[str], settings: Settings, conv: kinds.Conventions | None,
                    similarity: bool) -> tuple[list[arguments.Argument], arguments.Poses]:
    """Rotation or pose arguments parsed and converted, or the first bad one
    named: bad usage (exit 2) for an unknown kind or sequence, bad data (1)
    for numbers that are no rotation."""
    if "-" in texts and len(texts) > 1:
        raise click.UsageError("'-' reads the rotations from stdin, so it must be the only rotation argument "
                               f"(given with {len(texts) - 1} other{'s' if len(texts) > 2 else ''})")
    try:
        parsed = arguments.parse_arguments(texts, settings.source_kind)
        return parsed, arguments.convert_arguments(parsed, conv or settings.conv, similarity=similarity)
    except arguments.ArgumentError as exc:
        if exc.usage:
            raise click.UsageError(str(exc)) from None
        raise DataError(str(exc)) from None


def read_rotations(texts: Sequence[str], settings: Settings, reporter: Reporter) -> FloatArray:
    """Unit quaternions (N, 4) of rotation arguments, in order. Arguments of
    the same kind are converted together, through the core's vectorised path.
    A pose (an ``m:`` of 12 or 16 numbers, ``pose:…``) gives its rotation, with
    a warning that its translation is ignored."""
    parsed, poses = _read_arguments(texts, settings, None, False)
    notes = list(poses.notes)
    for i, arg in enumerate(parsed):
        moved = poses.t[i]
        if arg.has_translation and np.any(moved != 0):
            shown = ",".join(f"{v:g}" for v in moved)
            what = (f"pose: position {shown}" if arg.kind == arguments.POSE_LITERAL else
                    f"{'4×4' if len(arg.numbers) == 16 else '3×4 [R|t]'} matrix: translation {shown}")
            notes.append((i, kinds.Note(i, f"{what} ignored", "poses had their translation ignored")))
    for i, note in sorted(notes, key=lambda pair: pair[0]):
        reporter.note(argument_label(i, texts[i]), note)
    return poses.q


def read_poses(texts: Sequence[str], settings: Settings, reporter: Reporter, *,
               conv: kinds.Conventions | None = None,
               similarity: bool = False) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Every argument as a pose (SPEC §16): unit quaternions (N, 4) scalar
    first, translations (N, 3) and scales (N,), x ↦ s·R·x + t. An ``m:`` of
    12 ([R|t]) or 16 numbers (4×4) and ``pose:X,Y,Z,…`` carry a translation;
    any other rotation is a pose that moves nothing (t = 0, s = 1). ``conv``
    reads in other conventions than ``settings.conv`` (the input's axes:
    one with no frame). A 3×3 block s·R (s > 0, uniform) keeps its s with
    ``similarity``, and is an error naming s otherwise (``--orthonormalize``
    takes its rotation, t kept); uneven scales and reflections are errors."""
    _, poses = _read_arguments(texts, settings, conv, similarity)
    for i, note in poses.notes:
        reporter.note(argument_label(i, texts[i]), note)
    return poses.q, poses.t, poses.s


def read_points(texts: Sequence[str], *, first_label: int) -> FloatArray:
    points = []
    for i, text in enumerate(texts):
        label = argument_label(first_label + i, text)
        try:
            numbers = parse_numbers(text)
        except LiteralError as exc:
            raise DataError(f"{label}: {exc}") from None
        if len(numbers) != 3:
            raise DataError(f'{label}: a point needs 3 numbers x,y,z, found {len(numbers)} ("{text.strip()}")')
        if not np.isfinite(numbers).all():
            raise DataError(f'{label}: a point must be finite, found "{text.strip()}"')
        points.append(numbers)
    return np.array(points, dtype=np.float64).reshape(-1, 3)


def inverted(q: FloatArray, translation: FloatArray | None = None) -> tuple[FloatArray, FloatArray | None]:
    """--inverse: each rotation inverted, and with a translation the inverse
    pose [Rᵀ | −Rᵀ·t] (camera-to-world into world-to-camera, and back)."""
    if translation is None:
        return unit_inverse(q), None
    from ..core.poses import inverse_pose

    return inverse_pose(q, translation, canonical=False)


class Hemisphere:
    """--continuous: each output quaternion in the hemisphere of the one
    before it, across arguments and across the chunks of a stream."""

    def __init__(self) -> None:
        self.last: FloatArray | None = None

    def __call__(self, q: FloatArray) -> FloatArray:
        out = continuous(q, previous=self.last)
        if len(out):
            self.last = out[-1]
        return out


def representation_names(targets: Sequence[str], conv: kinds.Conventions) -> list[str]:
    return [name for kind in targets for name in (kinds.pose_names(conv) if kind == "pose" else kinds.columns(kind, conv))]


def check_pose_target(targets: Sequence[str], has_translation: bool) -> None:
    """--to pose writes [R|t]: bad usage where the rows carry no translation."""
    if "pose" in targets and not has_translation:
        raise click.UsageError("--to pose needs a translation: rows of a pose (12 or 16 numbers, [R|t]) or "
                               "tx,ty,tz columns beside the rotation")


def representation_blocks(q: FloatArray, targets: Sequence[str], conv: kinds.Conventions,
                          hemisphere: Hemisphere | None = None, translation: FloatArray | None = None, *,
                          translation_names: list[str] | None = None,
                          translation_anchor: int | None = None) -> tuple[list[Block], kinds.Warnings]:
    """The output blocks of unit quaternions in the asked representations,
    and the warnings writing them deserves (Euler angles near gimbal lock).
    A ``translation`` goes out as tx, ty, tz before the rotation, or inside
    the pose for ``pose``."""
    blocks, notes = [], []
    if translation is not None and "pose" not in targets:
        blocks.append(Block("translation", translation_names or kinds.TRANSLATION_NAMES, translation,
                            anchor=translation_anchor))
    for kind in targets:
        if kind == "pose":
            check_pose_target(targets, translation is not None)
            blocks.append(Block("pose", kinds.pose_names(conv), kinds.pose_values(q, translation, conv)))
            continue
        if kind == "quat" and hemisphere is not None:
            values = hemisphere(q)
            values = to_scalar_last(values) if conv.scalar_last else values
        elif kind == "euler":
            values, notes = euler_with_notes(q, conv)
        else:
            values = kinds.from_quat(kind, q, conv)
        order = conv.written_perm(conv.seq) if kind == "euler" else None
        blocks.append(Block(kind, kinds.columns(kind, conv), values, seq=conv.seq, order=order))
    return blocks, notes


def check_finite(blocks: Sequence[Block]) -> None:
    """No NaN or inf is ever written (SPEC §6): InvalidRotationError names
    the rows whose results overflowed."""
    numeric = [b.values for b in blocks if b.kind != "text" and len(b)]
    if not numeric:
        return
    bad = ~np.isfinite(np.hstack(numeric)).all(axis=1)
    if bad.any():
        raise InvalidRotationError.where(bad, lambda i: "the result overflows float64 (it would be written as inf "
                                                         "or NaN): the input's magnitude is too large")


def emit(blocks: Sequence[Block], settings: Settings, label=argument_label) -> None:
    """Write a result of arguments; a row whose result overflowed is an
    error naming it, ``label(row)``."""
    if settings.fmt in ("tum", "kitti", "euroc", "nerf"):
        what = "document of camera poses" if settings.fmt == "nerf" else "trajectory"
        raise click.UsageError(f"--format {settings.fmt} writes a {what}: rows with their times and positions, "
                               "on stdin or in files")
    try:
        check_finite(blocks)
    except InvalidRotationError as exc:
        raise DataError(f"{label(int(exc.rows[0]))}: {exc.reasons[0]}") from None
    fmt = settings.output_format
    if fmt == "table":
        from ..io.render import print_table

        print_table(blocks, settings.precision, no_color=_no_color())
    else:
        write(sys.stdout, blocks, fmt, settings.precision, with_header=settings.header)


def emit_rotations(q: FloatArray, targets: Sequence[str], settings: Settings, reporter: Reporter,
                   leading: Sequence[Block] = (), hemisphere: Hemisphere | None = None, label=argument_label,
                   trailing: Sequence[Block] = ()) -> None:
    """Write rotations in the asked representations, warning as writing them
    deserves (``label(row)`` names a row); ``--to all`` on a terminal shows
    one panel per rotation instead."""
    as_panels = tuple(targets) == KINDS and settings.fmt in (None, "table") and sys.stdout.isatty()
    blocks, notes = representation_blocks(q, targets, settings.conv, None if as_panels else hemisphere)
    for note in notes:
        reporter.note(label(note.row), note)
    if as_panels:
        panels(q, blocks, settings)
        return
    emit([*leading, *blocks, *trailing], settings, label)


def panels(q: FloatArray, blocks: Sequence[Block], settings: Settings) -> None:
    """One panel per rotation: its angle, then each representation block
    as :func:`quatcli.io.terminal.panel_sections` lays out rows' panels."""
    from ..io.numbers import format_numbers
    from ..io.render import print_panels
    from ..io.terminal import panel_sections

    unit = "°" if settings.conv.degrees else " rad"
    angles = format_numbers(angle(q, degrees=settings.conv.degrees)[:, None], settings.precision)
    bodies = [[("angle", angles[i][0] + unit), *lines] for i, lines in enumerate(panel_sections(blocks,
                                                                                               settings.precision))]
    print_panels([f"rotation {i + 1}" for i in range(len(q))], bodies, no_color=_no_color())


def _no_color() -> bool:
    return "NO_COLOR" in os.environ
