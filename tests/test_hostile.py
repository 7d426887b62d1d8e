"""Named hostile inputs, each with the exit status and message it must give,
through a real process (the entry point users run)."""

import pytest

from tests.cli_helpers import process


def stderr_of(result) -> str:
    text = result.stderr.decode("utf-8", errors="replace")
    assert "Traceback" not in text
    return text


@pytest.mark.parametrize("row, message", [
    ("1e308,1e308,0,0", "quaternion norm is 1.41421356e+308, not 1: normalised"),
    ("5e-324,0,0,0", "quaternion norm is 4.94065646e-324, not 1: normalised"),
    ("1e-310,1e-310,0,0", "not 1: normalised"),
])
def test_extreme_but_valid_quaternions_are_normalised_with_a_warning(row, message):
    result = process("convert", input=row + "\n")
    assert result.returncode == 0
    assert message in stderr_of(result)
    assert result.stdout in (b"1,0,0,0\n", b"0.707106781,0.707106781,0,0\n")


@pytest.mark.parametrize("row, message", [
    ("0,0,0,0", "line 1: a quaternion must be non-zero, found norm 0"),
    ("nan,0,0,1", "line 1: a quaternion must be finite, found NaN or infinity"),
    ("1,inf,0,0", "line 1: a quaternion must be finite, found NaN or infinity"),
    ("1,0,0", "line 1: expected 4 fields, found 3 ('1,0,0')"),
])
def test_bad_quaternion_rows(row, message):
    result = process("convert", input=f"1,0,0,0\n{row}\n".replace("line 1", "line 2"))
    assert result.returncode == 1 and result.stdout == b"1,0,0,0\n"
    assert f"quatcli: error: {message.replace('line 1', 'line 2')}" in stderr_of(result)


def test_bytes_that_are_not_utf8_name_their_line():
    result = process("convert", input=b"qw,qx,qy,qz\n1,0,0,0\n\xff\xfe,0,0,0\n")
    assert result.returncode == 1 and result.stdout == b"qw,qx,qy,qz\n1,0,0,0\n"
    assert "quatcli: error: line 3: expected a number, found" in stderr_of(result)


def test_a_one_megabyte_line_is_one_bad_row_with_a_short_excerpt():
    result = process("convert", "--on-error", "skip", input="1,0,0,0\n" + "1," * 500_000 + "1\n0,0,0,1\n")
    text = stderr_of(result)
    assert result.returncode == 0 and result.stdout == b"1,0,0,0\n0,0,0,1\n"
    assert "line 2: expected 4 fields, found 500001" in text and len(text) < 400


def test_mixed_delimiters_and_ragged_rows():
    result = process("convert", "--on-error", "skip", input="1,0,0,0\n1\t0,0,0\n0 0 0 1\n1,0,0,0,0\n0,0,0,1\n")
    text = stderr_of(result)
    assert result.returncode == 0 and result.stdout == b"1,0,0,0\n0,0,0,1\n"
    assert [l.split(":")[2].strip() for l in text.splitlines()[:-1]] == ["line 2", "line 3", "line 4"]
    assert text.splitlines()[-1] == "quatcli: warning: skipped 3 bad rows of 5"


def test_header_and_no_rows_and_empty_input():
    assert process("convert", "--to", "euler", input="w,x,y,z\n").stdout == b"Z1,Y2,X3\n"
    empty = process("euler", input="")
    assert empty.returncode == 0 and empty.stdout == b"" and empty.stderr == b""


def test_crlf_and_bom():
    result = process("convert", "--to", "rotvec", input=b"\xef\xbb\xbfqw,qx,qy,qz\r\n0,0,0,1\r\n")
    assert result.returncode == 0 and result.stdout == b"rx,ry,rz\n0,0,180\n"


@pytest.mark.parametrize("args", [["slerp", "--fps", "2"], ["slerp", "--at", "0.5"]])
@pytest.mark.parametrize("times, line, says", [
    ((0, 1, 0.5), 4, "keyframe times (column 't') must increase strictly"),
    ((0, 1, 1), 4, "key time (column 't') 1 repeats the time of the key before it: --dedupe first|last")])
def test_decreasing_or_repeated_keyframe_times(args, times, line, says):
    data = "t,qw,qx,qy,qz\n" + "".join(f"{t},1,0,0,0\n" for t in times)
    result = process(*args, input=data)
    assert result.returncode == 1
    assert f"quatcli: error: line {line}: {says}" in stderr_of(result)


@pytest.mark.parametrize("args, status", [
    (["convert", "frob:1,2,3"], 2), (["convert", "e:QQQ:1,2,3"], 2), (["convert", "--format", "xml", "identity"], 2),
    (["convert", "--to", "quaternions", "identity"], 2), (["convert", "--wat", "identity"], 2), (["twist"], 2),
    (["euler", "--seq", "XYZW", "identity"], 2), (["convert", "--precision", "99", "identity"], 2),
])
def test_unknown_kinds_sequences_formats_and_options(args, status):
    result = process(*args)
    assert result.returncode == status
    text = stderr_of(result)
    assert ("quatcli: error:" if status == 1 else "Error:") in text


def test_a_stray_carriage_return_in_a_quoted_line_is_one_bad_row():
    # Found by the fuzz suite: the csv module raised on it.
    result = process("convert", "--on-error", "skip", input=b'qw,qx,qy,qz\n"a\rb",1,0,0\n1,0,0,0\n')
    assert result.returncode == 0 and result.stdout == b"qw,qx,qy,qz\n1,0,0,0\n"
    assert b"line 2" in result.stderr and b"Traceback" not in result.stderr
