"""The console script's first step, before numpy, click or any command loads.

Loading takes most of a one-liner's 0.1 s; a Ctrl-C in it would otherwise
print a traceback from deep inside numpy's import. Nothing is imported here
beyond the standard library until the handler is in place (SPEC §14: Ctrl-C
at any moment exits 130 with no traceback).
"""

from __future__ import annotations

import sys

#: SPEC §6's status for an interrupted run; quatcli.engine.runtime.ExitStatus.INTERRUPTED
#: once the command line has loaded.
INTERRUPTED = 130


def main() -> None:
    try:
        from .cli import main as run

        run()
    except KeyboardInterrupt:
        try:
            sys.stderr.write("\n")
            sys.stderr.flush()
        except (OSError, ValueError, AttributeError):
            pass  # stderr closed or gone: the status still says it
        sys.exit(INTERRUPTED)
