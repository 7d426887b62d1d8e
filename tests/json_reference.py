"""The JSON paths' reference: the same command run with the fast paths
(jsonrows, jsontemplate) and with them off, row by row, whose output and
errors the fast paths must equal byte for byte."""

from __future__ import annotations

import quatcli.io.formats.jsonrows as jsonrows
import quatcli.io.formats.jsontemplate as jsontemplate
from tests.cli_helpers import run


def both(monkeypatch, args: list[str], data: bytes):
    """(fast, row by row) results of one command on the same input."""
    fast = run(*args, input=data)
    with monkeypatch.context() as m:
        m.setattr(jsonrows, "FAST", False)
        m.setattr(jsontemplate, "FAST", False)
        slow = run(*args, input=data)
    return fast, slow


def assert_same(fast, slow) -> None:
    """Output, errors (in the same order, --on-error skip included: a skipped
    row is said in line order among the warnings, wherever the blocks are
    cut) and exit status the same."""
    assert fast.exit_code == slow.exit_code, (fast.output, slow.output)
    assert fast.stdout_bytes == slow.stdout_bytes
    assert fast.stderr_bytes == slow.stderr_bytes
