"""Options shared by the commands, defined once and stacked as decorators."""

from __future__ import annotations

import functools
import re

import click
from click.shell_completion import CompletionItem

from ..euler import SEQUENCES
from ..kinds import Conventions
from ..literal import ALIASES, INPUT_KINDS, KINDS
from ..table import FORMATS
from .runtime import Settings, StreamOptions

# Plain click reads "-0.5,0.5,0.5,0.5" as an unknown option -0; a leading
# space makes it a positional argument, and every number parser here
# ignores surrounding whitespace.
_NEGATIVE_NUMBER = re.compile(r"^-(\d|\.\d|inf|nan)", re.IGNORECASE)


class QuatcliCommand(click.Command):
    def parse_args(self, ctx: click.Context, args: list[str]) -> list[str]:
        return super().parse_args(ctx, [" " + a if _NEGATIVE_NUMBER.match(a) else a for a in args])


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
        names = [f"{alias}:" for alias in ALIASES] + [f"{kind}:" for kind in KINDS] + ["identity"]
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
        return [CompletionItem(prefix + k) for k in (*KINDS, "pose", "all") if k.startswith(last)]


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


def to_option(default: str):
    return click.option(
        "--to", "targets", type=KindList(), default=default, show_default=True,
        help="Output representation(s), comma-separated, or all: quat, matrix, axis-angle, rotvec, euler; "
             "pose (3×4 [R|t], 12 numbers) for rows that carry a translation.",
    )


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

    @click.option("--from", "source_kind", type=click.Choice(INPUT_KINDS, case_sensitive=False),
                  help="Kind of bare numbers (default: 4 are a quat, 9 or 16 a matrix).")
    @click.option("--seq", default="ZYX", show_default=True, type=SEQ_CHOICE, metavar="SEQ",
                  help="Euler sequence of output, and of input that names none: XYZ … ZYZ (12), "
                       "UPPER = intrinsic (rotating axes), lower = extrinsic (fixed axes).")
    @click.option("--in-seq", type=SEQ_CHOICE, metavar="SEQ", help="Euler sequence of the input only.")
    @click.option("--scalar-last", is_flag=True, help="Quaternions are x,y,z,w (ROS, scipy, Unity, Eigen), in and out.")
    @click.option("--radians", is_flag=True, help="Angles in radians instead of degrees, in and out.")
    @canonical_option
    @click.option("--orthonormalize", is_flag=True, help="Project input matrices to the nearest rotation (SVD).")
    @click.option("--format", "fmt", type=click.Choice(FORMATS),
                  help="Output format [default: table on a terminal, csv otherwise].")
    @click.option("--precision", type=Precision(), default=9, show_default=True,
                  help="Decimals (trailing zeros stripped), or exact for the shortest round-trip form.")
    @click.option("--header", is_flag=True, help="Write a header line for csv/tsv output.")
    @click.option("--quiet", "-q", is_flag=True, help="Silence warnings.")
    @click.option("--strict", is_flag=True, help="Turn every warning into an error (exit 1).")
    @click.option("--norm-tol", type=click.FloatRange(min=0), default=1e-6, show_default=True,
                  help="Warn when a quaternion's norm is off 1 by more than this (it is normalised either way).")
    @functools.wraps(func)
    def wrapper(*args, source_kind, seq, in_seq, scalar_last, radians, orthonormalize, fmt,
                precision, header, quiet, strict, norm_tol, no_canonical=False, **kwargs):
        settings = Settings(
            conv=Conventions(seq=seq, in_seq=in_seq, degrees=not radians, scalar_last=scalar_last,
                             canonical=not no_canonical, orthonormalize=orthonormalize, norm_tol=norm_tol),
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
    @click.option("--no-header", is_flag=True, help="The first line is data, not a header.")
    @click.option("--delimiter", metavar="CHAR",
                  help="The input's field delimiter, e.g. ';' (tab, space) [default: comma, tab or spaces, "
                       "detected]; output keeps it unless --format says otherwise.")
    @click.option("--on-error", type=click.Choice(("fail", "skip")), default="fail", show_default=True,
                  help="A bad row stops the stream (exit 1, after the good rows before it), or is reported and skipped.")
    @click.option("--line-buffered", is_flag=True, help="Process and flush each line as it arrives (live pipes).")
    @functools.wraps(func)
    def wrapper(*args, columns, no_header, delimiter, on_error, line_buffered, **kwargs):
        options = StreamOptions(columns, on_error, line_buffered, no_header, kwargs.pop("time_column", None),
                                delimiter)
        return func(*args, stream=options, **kwargs)

    return wrapper


continuous_option = click.option(
    "--continuous", is_flag=True,
    help="Keep each output quaternion in the hemisphere of the one before it (no sign jumps along a series).",
)

inverse_option = click.option(
    "--inverse", is_flag=True,
    help="Invert each rotation first (a pose [R|t] becomes [Rᵀ|−Rᵀt]): camera-to-world into world-to-camera.")
