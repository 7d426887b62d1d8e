"""Issue 33 item 8: errors that say what they mean (SPEC §6: what was
expected and what was found), not what a later check happened to see."""

from __future__ import annotations

import pytest

from tests.cli_helpers import process


@pytest.mark.parametrize("text", [
    b"qw,qx,qy,qz\r1,0,0,0\r0,1,0,0\r",
    b"1,0,0,0\r0,1,0,0\r",
    b"1 0 0 0\r0 1 0 0\r",
    b"t\tqw\tqx\tqy\tqz\r0\t1\t0\t0\t0\r",
])
def test_lone_cr_line_endings_are_named(text):
    result = process("convert", input=text)
    assert result.returncode == 1 and result.stdout == b""
    err = result.stderr.decode()
    assert "carriage returns (CR)" in err and "tr '\\r' '\\n'" in err and "Traceback" not in err
    # the same bytes with LF endings read
    fixed = process("convert", input=text.replace(b"\r", b"\n"))
    assert fixed.returncode == 0, fixed.stderr


def test_crlf_is_still_read():
    result = process("convert", input=b"qw,qx,qy,qz\r\n1,0,0,0\r\n0,1,0,0\r\n")
    assert result.returncode == 0 and result.stdout == b"qw,qx,qy,qz\n1,0,0,0\n0,1,0,0\n"


@pytest.mark.parametrize("row", ['"open,1,0,0,0', '" a "b,1,0,0,0'])
def test_a_quoted_field_running_past_its_line_is_named(row):
    text = f"label,qw,qx,qy,qz\ntip,1,0,0,0\n{row}\nend,1,0,0,0\n"
    result = process("convert", "--on-error", "skip", input=text)
    assert result.returncode == 0
    assert result.stdout == b"label,qw,qx,qy,qz\ntip,1,0,0,0\nend,1,0,0,0\n"
    assert b"line 3: a double quote opens a field and does not close" in result.stderr
