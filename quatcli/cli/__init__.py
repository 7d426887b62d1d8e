"""The command line: a thin layer that parses, calls the core, and formats."""

from __future__ import annotations

import codecs
import errno
import importlib
import os
import signal
import sys

import click

from .. import __version__
from ..core.quaternion import InvalidRotationError
from ..engine import runtime
from ..engine.runtime import DataError, ExitStatus

#: Each command lives in its own module, imported only when it runs (or when
#: help and completion list them): a one-liner pays for one command's imports.
COMMANDS = {name: f"quatcli.cli.{name}" for name in
            ("convert", "compose", "slerp", "rotate", "euler", "distance", "mean", "align", "random", "conventions",
              "identify", "plot", "completion")}


class QuatcliGroup(click.Group):
    def list_commands(self, ctx: click.Context) -> list[str]:
        return list(COMMANDS)

    def get_command(self, ctx: click.Context, name: str) -> click.Command | None:
        if name not in COMMANDS:
            return None
        return getattr(importlib.import_module(COMMANDS[name]), name)

    def _main_shell_completion(self, ctx_args, prog_name, complete_var=None):
        if complete_var is None and os.environ.get("_QUATCLI_COMPLETE"):
            from . import completion  # noqa: F401  registers quatcli's bash completion class
        return super()._main_shell_completion(ctx_args, prog_name, complete_var)

    def invoke(self, ctx: click.Context):
        import numpy as np

        try:
            # Bad values are checked and reported by name; numpy's own
            # RuntimeWarnings about them would only be noise on stderr.
            with np.errstate(all="ignore"):
                return super().invoke(ctx)
        except InvalidRotationError as exc:  # a core check that no command caught
            raise DataError(str(exc)) from None


@click.group(cls=QuatcliGroup, context_settings={"help_option_names": ["-h", "--help"]}, epilog="""\b
Examples:
  quatcli convert aa:0,0,1,90 --to quat
  quatcli compose aa:0,0,1,90 aa:1,0,0,90 --to aa
  quatcli slerp identity aa:0,0,1,90 --steps 5
  quatcli rotate aa:0,0,1,90 1,0,0
  quatcli euler q:0.5,0.5,0.5,0.5 --seq xyz
  quatcli convert --in-convention unity --out-convention ros < examples/unity_log.csv
  quatcli identify "0 0 0.7071068 0.7071068" "0,0,90"
""")
@click.version_option(__version__, prog_name="quatcli")
def cli():
    """Convert, compose, interpolate and apply 3D rotations.

    Conventions: Hamilton quaternions w,x,y,z (--scalar-last for x,y,z,w),
    active right-handed rotations, degrees (--radians), Euler ZYX intrinsic
    (--seq), compose A B C = C·B·A (A first, about world axes).
    """


#: ASCII for the characters quatcli's help and messages use, for terminals
#: whose encoding lacks them (SPEC §6: never fail for want of a character).
ASCII_FALLBACK = {
    "…": "...", "°": " deg", "·": "*", "−": "-", "–": "-", "—": "-", "↦": "->", "±": "+/-", "ᵀ": "^T",
    "‖": "||", "≤": "<=", "≥": ">=", "×": "x", "θ": "theta", "ψ": "psi", "π": "pi", "â": "a", "²": "^2",
    "⁻": "^-", "¹": "1", "√": "sqrt", "∘": "o", "⇄": "<->", "→": "->", "←": "<-",
}


def _ascii_fallback(error: UnicodeError):
    if not isinstance(error, UnicodeEncodeError):
        raise error
    text = error.object[error.start:error.end]
    return "".join(ASCII_FALLBACK.get(c, "?") for c in text), error.end


#: What a full disk or a failing device says (> /dev/full): the output's failure, not quatcli's.
_WRITE_ERRNOS = {errno.ENOSPC, errno.EIO, errno.EFBIG, getattr(errno, "EDQUOT", errno.ENOSPC)}


def _standard_streams() -> bool:
    """Python makes a closed standard descriptor ``None`` (``2>&-``,
    ``>&-``, ``<&-``). Without stderr, warnings go nowhere rather than into
    the data on stdout (click falls back to stdout); without stdin, reading
    it is an error naming why; without stdout nothing can be done (False)."""
    if sys.stderr is None or not _writable(sys.stderr):
        # Closed, or its descriptor taken since by a file Python opened itself at start-up.
        sys.stderr = open(os.devnull, "w")
    if sys.stdin is None:
        sys.stdin = open(os.devnull)
        runtime.STDIN_CLOSED = True
    if sys.stdout is None:
        click.echo("quatcli: error: standard output is closed (>&-): there is nowhere to write the result",
                   file=sys.stderr)
        return False
    return True


def _writable(stream) -> bool:
    try:
        import fcntl

        mode = fcntl.fcntl(stream.fileno(), fcntl.F_GETFL) & os.O_ACCMODE
    except (ImportError, AttributeError):
        return True  # no fcntl (Windows): trust the stream
    except (OSError, ValueError):
        return False
    return mode in (os.O_WRONLY, os.O_RDWR)


def _silence_stdout() -> None:
    """After the output failed, nothing more is flushed into it at exit
    (which would print Python's own 'Exception ignored' lines)."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):
        pass


def _never_fail_for_a_character() -> None:
    codecs.register_error("quatcli-ascii", _ascii_fallback)
    for stream in (sys.stdout, sys.stderr):
        if hasattr(stream, "reconfigure"):
            try:
                stream.reconfigure(errors="quatcli-ascii")
            except (ValueError, OSError):
                pass  # a stream that cannot be reconfigured keeps its own errors
    # click takes an ASCII stream for a misconfigured one and writes its help
    # and usage errors in UTF-8 around it (PYTHONIOENCODING=ascii): where the
    # encoding is ASCII, click writes through the streams above instead.
    import click.utils

    def ascii_stream(stream) -> bool:
        try:
            return codecs.lookup(stream.encoding).name == "ascii"
        except (AttributeError, LookupError, TypeError):
            return False

    if ascii_stream(sys.stdout) and hasattr(click.utils, "_default_text_stdout"):
        click.utils._default_text_stdout = lambda: sys.stdout
    if ascii_stream(sys.stderr) and hasattr(click.utils, "_default_text_stderr"):
        click.utils._default_text_stderr = lambda: sys.stderr
        if hasattr(click.exceptions, "get_text_stderr"):
            click.exceptions.get_text_stderr = lambda: sys.stderr


def main(argv: list[str] | None = None) -> None:
    """Entry point: exit statuses of SPEC §6, no tracebacks."""
    _never_fail_for_a_character()
    # As csvkit does: with SIGPIPE at its default, `quatcli … | head -1` ends
    # quietly the moment head exits, instead of raising BrokenPipeError from
    # whatever write was in flight.
    if hasattr(signal, "SIGPIPE"):
        signal.signal(signal.SIGPIPE, signal.SIG_DFL)
    if not _standard_streams():
        sys.exit(int(ExitStatus.BAD_DATA))
    try:
        cli.main(args=argv, prog_name="quatcli", standalone_mode=False)
        sys.stdout.flush()  # here, not at exit: a full disk is reported like any write
        code = ExitStatus.OK
    except click.exceptions.Exit as exc:
        code = exc.exit_code
    except click.ClickException as exc:
        exc.show()
        code = exc.exit_code
    except (click.exceptions.Abort, KeyboardInterrupt):
        click.echo("", err=True)
        code = ExitStatus.INTERRUPTED
    except Exception as exc:
        if isinstance(exc, OSError) and exc.errno in _WRITE_ERRNOS:
            _silence_stdout()  # the output's own failure (> /dev/full, a disk quota), not quatcli's
            click.echo(f"quatcli: error: cannot write the output: {exc.strerror or exc}", file=sys.stderr)
        else:  # never a traceback: say what broke, as a bug
            click.echo(f"quatcli: error: internal error ({type(exc).__name__}: {exc}); please report it",
                       file=sys.stderr)
        code = ExitStatus.BAD_DATA
    sys.exit(int(code))
