"""Options shared by the commands, defined once and stacked as decorators."""

from __future__ import annotations

import functools
import re

import click
from click.shell_completion import CompletionItem

from dataclasses import dataclass

from ..core.euler import SEQUENCES
from ..core.frames import PRESET_NAMES, Axes, FrameChange, pair_axes, preset
from ..io.kinds import Conventions
from ..io.literal import ALIASES, INPUT_KINDS, KINDS, PREFIXES
from ..io.table import FORMATS
from ..engine.runtime import Settings, StreamOptions
from .labels import label_values

#: What --in-format (and distance's --against-in-format) can name: the readers of io.reader.
IN_FORMATS = ("tum", "kitti", "euroc", "colmap", "colmap-bin", "json", "gltf", "urdf", "tf2_echo", "motive", "csv")

# Plain click reads "-0.5,0.5,0.5,0.5" as an unknown option -0; a leading
# space makes it a positional argument, and every number parser here
# ignores surrounding whitespace.
_NEGATIVE_NUMBER = re.compile(r"^-(\d|\.\d|inf|nan)", re.IGNORECASE)


#: The shared options by the heading help lists them under, after the
#: command's own (SPEC §14): what a command does comes first, how rows are
#: read and written after it.
HELP_SECTIONS = {
    "Reading rows": ("columns", "position_columns", "where", "no_header", "delimiter", "decimal", "on_error", "line_buffered", "group",
                     "time_unit", "explain", "records", "in_format"),
    "Conventions": ("source_kind", "seq", "in_seq", "scalar_last", "radians", "passive", "wrap", "scale",
                    "convention", "in_convention", "out_convention", "in_axes", "out_axes", "no_canonical",
                    "orthonormalize"),
    "Output": ("fmt", "precision", "header", "quiet", "strict", "norm_tol"),
}
_SECTION_OF = {name: title for title, names in HELP_SECTIONS.items() for name in names}


class QuatcliCommand(click.Command):
    def parse_args(self, ctx: click.Context, args: list[str]) -> list[str]:
        rest = super().parse_args(ctx, [" " + a if _NEGATIVE_NUMBER.match(a) else a for a in args])
        label_values(self.get_params(ctx), ctx.params, RotationText)
        return rest

    def format_options(self, ctx: click.Context, formatter: click.HelpFormatter) -> None:
        sections: dict[str, list[tuple[str, str]]] = {"Options": [], **{title: [] for title in HELP_SECTIONS}}
        for param in self.get_params(ctx):
            record = None if isinstance(param, click.Argument) else param.get_help_record(ctx)
            if record is not None:  # arguments are the usage line's and the text's to explain
                sections[_SECTION_OF.get(param.name, "Options")].append(record)
        for title, records in sections.items():
            if records:
                with formatter.section(title):
                    formatter.write_dl(records)


class RotationText(click.ParamType):
    """A rotation argument (``KIND:NUMBERS``, numbers, ``identity``, ``-``,
    or a file of rows) as text: parsed later, all together. Completion
    offers the kinds, the sequences after ``e:``, and files when no kind
    fits what is typed."""

    name = "ROTATION"

    def convert(self, value, param, ctx):
        return value

    def shell_complete(self, ctx, param, incomplete):
        head, colon, rest = incomplete.partition(":")
        if colon and head.lower() in ("e", "euler") and ":" not in rest:
            return [CompletionItem(f"{head}:{seq}:") for seq in SEQUENCES if seq.startswith(rest)]
        if colon:
            return []
        names = list(PREFIXES)
        kinds = [CompletionItem(n) for n in names if n.startswith(incomplete.lower())]
        # An argument may also be a file of rows: when no kind fits, the shell completes paths.
        return kinds or [CompletionItem(incomplete, type="file")]


ROTATION = RotationText()



class KindList(click.ParamType):
    """``--to``: comma-separated kinds or aliases, or ``all``."""

    name = "KIND[,KIND…]"

    def convert(self, value, param, ctx):
        if isinstance(value, tuple):
            return value
        names = [v.strip().lower() for v in str(value).split(",") if v.strip()]
        if names == ["all"]:
            return KINDS
        out = []
        for name in names:
            kind = ALIASES.get(name, name)
            if kind == "scale" and ctx is not None and ctx.info_name == "convert":
                out.append(kind)  # --to pose,scale: a matrix's per-axis scale beside its pose (convert only)
                continue
            if kind not in KINDS and kind != "pose":
                self.fail(f"{name!r} is not a kind: expected all, or a list of {', '.join(KINDS)}, pose "
                          f"(aliases {', '.join(ALIASES)})", param, ctx)
            out.append(kind)
        if not out:
            self.fail("expected at least one kind", param, ctx)
        return tuple(out)

    def shell_complete(self, ctx, param, incomplete):
        head, _, last = incomplete.rpartition(",")
        prefix = head + "," if head else ""
        given = {ALIASES.get(k.strip().lower(), k.strip().lower()) for k in head.split(",")} if head else set()
        # A kind already in the list is not offered again, nor "all" after one.
        offered = [k for k in (*KINDS, "pose") if k not in given] + ([] if head else ["all"])
        return [CompletionItem(prefix + k) for k in offered if k.startswith(last)]


class Precision(click.ParamType):
    name = "N|exact"

    def convert(self, value, param, ctx):
        if value is None or isinstance(value, int):
            return value
        if str(value).strip().lower() == "exact":
            return "exact"
        try:
            n = int(value)
        except ValueError:
            self.fail(f"expected a number of decimals or 'exact', found {value!r}", param, ctx)
        if not 0 <= n <= 17:
            self.fail(f"expected 0 to 17 decimals, found {n}", param, ctx)
        return n

    def shell_complete(self, ctx, param, incomplete):
        return [CompletionItem("exact")] if "exact".startswith(incomplete) else []


SEQ_CHOICE = click.Choice(SEQUENCES, case_sensitive=True)
PRESET_CHOICE = click.Choice(PRESET_NAMES, case_sensitive=False)


class AxesType(click.ParamType):
    """Axes letters (FLU) or WORLD/BODY (RFU/FLU), checked and upper-cased."""

    name = "AXES"

    def convert(self, value, param, ctx):
        if isinstance(value, Axes):
            return value
        try:
            return Axes.parse(value)
        except ValueError as exc:
            self.fail(str(exc).replace("Expected", "expected"), param, ctx)

    def shell_complete(self, ctx, param, incomplete):
        common = ("FLU", "RUF", "FRD", "RDF", "FRU", "LUF", "LBU", "RFU/FLU", "FRD/FRD", "NED", "ENU", "NWU",
                  "NED/FRD", "ENU/FLU")
        return [CompletionItem(a) for a in common if a.startswith(incomplete.upper())]


AXES = AxesType()


@dataclass(frozen=True)
class Flags:
    """The convention switches as given on the command line (None: not given)."""

    seq: str | None = None
    in_seq: str | None = None
    scalar_last: bool | None = None
    degrees: bool | None = None
    passive: bool | None = None
    #: --wrap: "360" (every Euler angle in [0, 360°)), "180", or None (the preset's).
    wrap: str | None = None
    #: --scale: positions multiplied once more on output.
    scale: float = 1.0


def build_conventions(flags: Flags, in_name: str | None, out_name: str | None, in_axes: Axes | None,
                      out_axes: Axes | None, *, input_preset_only: bool = False, **common) -> Conventions:
    """The Conventions of one invocation: each side from its preset (SPEC §9),
    flags given beside it winning, quatcli's defaults where neither says.
    With --in-convention (``input_preset_only``), the plain flags set the
    output only: the input is what its preset says, changed only by --in-seq. Rotations are
    re-expressed when both sides have axes (a bridge's for a pair that has
    one) and they differ; when only one side has axes, a note says so."""

    def side(name: str | None, seq_flag: str | None, given: Flags) -> dict:
        p = preset(name) if name else None
        pick = lambda flag, own, default: flag if flag is not None else (own if own is not None else default)  # noqa: E731
        own_seq = p.euler if p else None
        return dict(
            seq=seq_flag or own_seq or "ZYX",
            # A written angle order belongs to the preset's own sequence.
            angle_order=p.angle_order if p and not seq_flag and own_seq else None,
            scalar_last=pick(given.scalar_last, p.scalar_last if p else None, False),
            degrees=pick(given.degrees, p.degrees if p else None, True),
            passive=pick(given.passive, p.passive if p else None, False),
            wrap={"360": "xyz", "180": ""}.get(given.wrap, p.wrap if p else ""),
            unit_given=given.degrees is not None,
            # SPEC §18: a preset's sequence (or --seq beside it) holds for columns named by letter.
            preset=p.name if p else None, seq_said=bool(p and (seq_flag or own_seq)),
        )

    out = side(out_name, flags.seq, flags)
    if input_preset_only:  # the input side is its preset's; only --in-… flags change it
        inp = side(in_name, flags.in_seq, Flags())
    else:
        inp = side(in_name, flags.in_seq or flags.seq, flags)
    bridged_source, bridged_target = pair_axes(in_name, out_name)
    source, target = in_axes or bridged_source, out_axes or bridged_target
    # Lengths between the presets' units (Unreal's cm), then --scale: positions only.
    scale = (preset(in_name).length if in_name else 1.0) / (preset(out_name).length if out_name else 1.0) * flags.scale
    frame = None
    if source is not None and target is not None and (source != target or scale != 1.0):
        try:
            frame = FrameChange(source, target, scale=scale)
        except ValueError as exc:
            raise click.UsageError(str(exc)) from None
    elif scale != 1.0:
        frame = FrameChange("FLU", "FLU", scale=scale)  # no axes to change: the lengths alone
    note = None
    if (source is None) != (target is None):
        has, lacks, flag = ("input", "output", "--out-axes") if source is not None else ("output", "input", "--in-axes")
        named, other = (in_name, out_name) if source is not None else (out_name, in_name)
        note = (f"the {has} has axes ({source or target}{f', {named}' if named else ''}) but the {lacks} names none "
                f"({other or 'quatcli'}): nothing is re-expressed; give the {lacks}'s axes with {flag} to "
                "re-express them")
    reading = Conventions(**inp, **common) if inp != out else None
    return Conventions(**out, **common, in_seq=flags.in_seq, reading=reading, frame=frame, axes_note=note)


def to_option(default: str):
    return click.option(
        "--to", "targets", type=KindList(), default=default, show_default=True,
        help="Output representation(s), comma-separated, or all: quat, matrix, axis-angle, rotvec, euler; "
             "pose (3×4 [R|t], 12 numbers) for rows that carry a translation.",
    )


def targets_given() -> bool:
    """Whether the running command's --to was given, not its default: with
    none, a command may write what the input itself is (a JSON matrix, a
    nerf pose)."""
    return click.get_current_context().get_parameter_source("targets") != click.core.ParameterSource.DEFAULT


def shared_options(func=None, *, writes_rotations: bool = True):
    """The switches of SPEC §1, §5 and §6, gathered into one ``settings``
    argument so that each command's signature stays about its own job.
    ``writes_rotations=False`` leaves out what only rotation output means
    (--no-canonical), for rotate, which writes points."""
    if func is None:
        return functools.partial(shared_options, writes_rotations=writes_rotations)

    canonical_option = (click.option("--no-canonical", is_flag=True,
                                     help="Keep each quaternion's sign (default: w ≥ 0).")
                        if writes_rotations else (lambda f: f))

    @click.option("--from", "source_kind", type=click.Choice(INPUT_KINDS, case_sensitive=False), metavar="KIND",
                  help="Kind of bare numbers: quat, matrix, axis-angle, rotvec, euler (q, m, aa, rv, e), identity "
                       "[default: 4 are a quat, 9 a matrix, 12 or 16 a pose matrix [R|t]].")
    @click.option("--seq", type=SEQ_CHOICE, metavar="SEQ",
                  help="Euler sequence of output, and of input that names none: XYZ … ZYZ (12), "
                       "UPPER = intrinsic (rotating axes), lower = extrinsic (fixed axes) [default: ZYX, "
                       "or the convention's].")
    @click.option("--in-seq", type=SEQ_CHOICE, metavar="SEQ", help="Euler sequence of the input only.")
    @click.option("--scalar-last/--scalar-first", default=None,
                  help="Quaternions are x,y,z,w (ROS, scipy, Unity, Eigen) or w,x,y,z, in and out "
                       "[default: w,x,y,z, or the convention's].")
    @click.option("--radians/--degrees", default=None,
                  help="Angles in radians or degrees, in and out [default: degrees, or the convention's].")
    @click.option("--wrap", type=click.Choice(("180", "360")),
                  help="Write Euler angles in (−180, 180] or in [0, 360) (a heading) [default: 180, or the "
                       "convention's: ardupilot's yaw in [0, 360)].")
    @click.option("--scale", type=float, default=1.0, metavar="K",
                  help="Multiply positions (tx,ty,tz, points) by K on output, after every other step and the "
                       "presets' length units (unreal's centimetres against metres).")
    @click.option("--passive/--active", default=None,
                  help="Matrices transform coordinates (passive, the aerospace DCM: Rᵀ) or rotate points "
                       "(active), in and out [default: active, or the convention's].")
    @click.option("--matrix-order", type=click.Choice(("row", "column")),
                  help="9 or 16 matrix numbers go along the rows (r11, r12, …) or down the columns (glTF node.matrix, "
                       "three.js elements, WebXR), in and out [default: row, or the convention's: column under gltf, "
                       "threejs, webxr].")
    @click.option("--convention", type=PRESET_CHOICE, metavar="NAME",
                  help="Read and write as an ecosystem does: " + ", ".join(PRESET_NAMES) +
                       " (quatcli conventions NAME shows one). Flags beside it win.")
    @click.option("--in-convention", type=PRESET_CHOICE, metavar="NAME", help="The convention of the input only.")
    @click.option("--out-convention", type=PRESET_CHOICE, metavar="NAME", help="The convention of the output only.")
    @click.option("--in-axes", type=AXES, metavar="AXES",
                  help="The input's axes, three of F/B L/R U/D (FLU, RUF, FRD), or WORLD/BODY (RFU/FLU).")
    @click.option("--out-axes", type=AXES, metavar="AXES",
                  help="The output's axes: rotations, points and tx,ty,tz are re-expressed in them when the input "
                       "has axes too.")
    @canonical_option
    @click.option("--orthonormalize", is_flag=True, help="Project input matrices to the nearest rotation (SVD).")
    @click.option("--format", "fmt", type=click.Choice(FORMATS + ("tum", "kitti", "euroc", "nerf")), metavar="FORMAT",
                  help=f"Output format: {', '.join(FORMATS)}, or tum, kitti, euroc (a trajectory by position, as "
                       "evo reads it), nerf (a transforms.json of camera-to-world poses; COLMAP's are inverted and re-expressed "
                       "as nerfstudio's colmap_to_json does) [default: table on a terminal, csv otherwise, TUM for "
                       "TUM in].")
    @click.option("--precision", type=Precision(), default=9, show_default=True,
                  help="Decimals (trailing zeros stripped), or exact for the shortest round-trip form.")
    @click.option("--header", is_flag=True, help="Write a header line for csv/tsv output.")
    @click.option("--quiet", "-q", is_flag=True, help="Silence warnings.")
    @click.option("--strict", is_flag=True, help="Turn every warning into an error (exit 1).")
    @click.option("--norm-tol", type=click.FloatRange(min=0), default=1e-6, show_default=True,
                  help="Warn when a quaternion's norm is off 1 by more than this (it is normalised either way).")
    @functools.wraps(func)
    def wrapper(*args, source_kind, seq, in_seq, scalar_last, radians, passive, wrap, scale, convention,
                in_convention,
                out_convention, in_axes, out_axes, orthonormalize, fmt, precision, header, quiet, strict, norm_tol,
                no_canonical=False, **kwargs):
        flags = Flags(seq=seq, in_seq=in_seq, scalar_last=scalar_last, degrees=None if radians is None else not radians,
                      passive=passive, wrap=wrap, scale=scale)
        settings = Settings(
            conv=build_conventions(flags, in_convention or convention, out_convention or convention, in_axes,
                                   out_axes, input_preset_only=in_convention is not None,
                                   canonical=not no_canonical, orthonormalize=orthonormalize, norm_tol=norm_tol,
                                   matrix_order=kwargs.pop("matrix_order", None)),
            source_kind=source_kind.lower() if source_kind else None,
            fmt=fmt,
            precision=None if precision == "exact" else precision,
            header=header,
            quiet=quiet,
            strict=strict,
        )
        settings.source_kind = ALIASES.get(settings.source_kind, settings.source_kind)
        return func(*args, settings=settings, **kwargs)

    return wrapper


def stream_options(func=None, *, holds: str = "the rotation"):
    """The switches of SPEC §4 for rows read from stdin; ``holds`` says
    what --columns picks (the rotation, or rotate's points)."""
    if func is None:
        return functools.partial(stream_options, holds=holds)

    @click.option("--columns", metavar="A,B,…",
                  help=f"Which input columns hold {holds} (names or 1-based indices; names keep their meaning).")
    @click.option("--position-columns", metavar="X,Y,Z",
                  help="Which input columns hold a pose's position (names or 1-based indices), for rows whose "
                       "header does not say (ros2 topic echo --csv).")
    @click.option("--where", "where", metavar="COLUMN=VALUE", multiple=True,
                  help="Keep only the rows whose text in COLUMN is VALUE, as written (COLUMN!=VALUE: is not); "
                       "repeatable, all must hold. COLUMN as --columns names it, or a unique ending: "
                       "child_frame_id. Filters the stream, not FILE; rows left out are not skipped rows.")
    @click.option("--no-header", is_flag=True, help="The first line is data, not a header.")
    @click.option("--delimiter", metavar="CHAR",
                  help="The input's field delimiter, e.g. ';' (tab, space) [default: comma, tab or spaces, "
                       "detected]; output keeps it unless --format says otherwise.")
    @click.option("--decimal", type=click.Choice((".", ",")), default=".", show_default=True,
                  help="The rows' decimal mark: ',' reads 0,7071 from a sheet (';'-delimited unless --delimiter "
                       "says) and writes the numbers back so.")
    @click.option("--on-error", type=click.Choice(("fail", "skip")), default="fail", show_default=True,
                  help="A bad row stops the stream (exit 1, after the good rows before it), or is reported and skipped.")
    @click.option("--line-buffered", is_flag=True, help="Process and flush each line as it arrives (live pipes).")
    @click.option("--group", metavar="NAME|all",
                  help="The rotation group to act on, by its prefix (a, Hips, RB1), or all of them, each under its "
                       "own prefix [default: the one named orientation, rotation, quat or q, else the first].")
    @click.option("--time-unit", type=click.Choice(("s", "ms", "us", "ns")),
                  help="The time column's unit [default: from its name (TimeUS, t_ns, time [ms]) or its values "
                       "(integers above 1e17 are ns, 1e14 µs, 1e11 ms), else s].")
    @click.option("--explain", is_flag=True,
                  help="Say on stderr how each column is read (role, group, unit) and the steps applied to each "
                       "row, in order, then stop.")
    @click.option("--records", metavar="KEY",
                  help="A JSON document's list of records, by its key [default: the format's own, nerf's frames; "
                       "else the document is one row].")
    @click.option("--in-format", type=click.Choice(IN_FORMATS), metavar="FORMAT",
                  help=f"Read the rows as {', '.join(IN_FORMATS)} whatever their header says (tum: timestamp tx ty "
                       "tz qx qy qz qw by position) [default: found from the first bytes and the header].")
    @functools.wraps(func)
    def wrapper(*args, columns, position_columns, where, no_header, delimiter, decimal, on_error, line_buffered, group,
                time_unit, explain, records, in_format, **kwargs):
        options = StreamOptions(columns, on_error, line_buffered, no_header, kwargs.pop("time_column", None),
                                delimiter, group=group, time_unit=time_unit, explain=explain, in_format=in_format,
                                decimal=decimal, position_columns=position_columns, where=where_conditions(where),
                                records=records)
        return func(*args, stream=options, **kwargs)

    return wrapper


def where_conditions(items: tuple[str, ...]) -> tuple:
    """--where's conditions; a malformed one is bad usage."""
    from ..engine.where import parse_conditions
    from ..io.lines import StreamError

    try:
        return tuple(parse_conditions(items))
    except StreamError as exc:
        raise click.UsageError(str(exc)) from None


continuous_option = click.option(
    "--continuous", is_flag=True,
    help="Keep each output quaternion in the hemisphere of the one before it (no sign jumps along a series).",
)

inverse_option = click.option(
    "--inverse", is_flag=True,
    help="Invert each rotation first, before any axes change (a pose [R|t] becomes [Rᵀ|−Rᵀt]): camera-to-world "
         "into world-to-camera. --explain prints the order of the steps.")


match_key_option = click.option(
    "--match-key", metavar="NAME",
    help="With --against: rows paired with FILE's by the exact text of column NAME in both (COLMAP's NAME: images "
         "by file name, in any order); a row whose key FILE lacks is left out, counted once.")


def against_reading_options(func):
    """How FILE of --against is read, as the rows' own switches read them:
    --against-columns, --against-from, --against-in-format (distance, align)."""
    for option in reversed((
            click.option("--against-columns", metavar="A,B,…",
                         help="Which columns of FILE hold its rotation (as --columns)."),
            click.option("--against-from", type=click.Choice(INPUT_KINDS, case_sensitive=False),
                         help="Kind of FILE's bare numbers (as --from)."),
            click.option("--against-in-format", type=click.Choice(IN_FORMATS),
                         help="Read FILE as this format whatever its header (as --in-format)."))):
        func = option(func)
    return func


def reference_options(against_help: str, time_help: str):
    """--against FILE, --match-time TOL and --time-column: rows against a
    reference file's, row by row or nearest in time (distance, plot)."""
    def stack(func):
        for option in reversed((
                click.option("--against", metavar="FILE", type=click.Path(exists=True, dir_okay=False),
                             help=against_help),
                click.option("--match-time", metavar="TOL",
                             help="With --against: rows paired with FILE's by time, within TOL (in the rows' time "
                                  "unit, or with a unit: 10ms); times in different units are matched in seconds."),
                click.option("--time-column", metavar="NAME|INDEX", help=time_help))):
            func = option(func)
        return func
    return stack
