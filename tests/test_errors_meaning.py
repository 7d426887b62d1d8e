"""Issue 33 item 8: errors that say what they mean (SPEC §6: what was
expected and what was found), not what a later check happened to see."""

from __future__ import annotations

import pytest

from tests.cli_helpers import process, run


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
    assert "carriage return" in err and "(CR)" in err and "tr '\\r' '\\n'" in err and "Traceback" not in err
    # the same bytes with LF endings read
    fixed = process("convert", input=text.replace(b"\r", b"\n"))
    assert fixed.returncode == 0, fixed.stderr


def test_crlf_is_still_read():
    result = process("convert", input=b"qw,qx,qy,qz\r\n1,0,0,0\r\n0,1,0,0\r\n")
    assert result.returncode == 0 and result.stdout == b"qw,qx,qy,qz\n1,0,0,0\n0,1,0,0\n"


@pytest.mark.parametrize("row", ['"open,1,0,0,0', '" a "b,1,0,0,0'])
@pytest.mark.parametrize("delimiter", [None, ",", ";"])
def test_a_quoted_field_running_past_its_line_is_named(row, delimiter):
    mark = delimiter or ","
    text = f"label,qw,qx,qy,qz\ntip,1,0,0,0\n{row}\nend,1,0,0,0\n".replace(",", mark)
    given = ["--delimiter", delimiter] if delimiter else []
    result = process("convert", *given, "--on-error", "skip", input=text)
    assert result.returncode == 0
    assert result.stdout == "label,qw,qx,qy,qz\ntip,1,0,0,0\nend,1,0,0,0\n".replace(",", mark).encode()
    assert b"line 3: a double quote opens a field and does not close" in result.stderr


FLAGS = [["--delimiter", ","], ["--delimiter", ";"], ["--delimiter", "\t"], ["--in-format", "tum"],
         ["--in-format", "kitti"]]


@pytest.mark.parametrize("flags,text", [(f, t) for f in FLAGS for t in ("qw,qx,qy,qz\r1,0,0,0\r0,1,0,0\r",
                                                                        "0.1 1 2 3 0 0 0 1\r0.2 1 2 3 0 0 0 1\r")]
                         + [(f, "qw;qx;qy;qz\n1;0;0;0\r0;1;0;0\r") for f in FLAGS[:3]])
def test_lone_cr_line_endings_are_named_whatever_the_delimiter(flags, text):
    # A given --delimiter (or a format's) skips detection, which was where CRs were noticed: never a
    # row "of 5 fields", nor (with ';') the whole file passed through as one header field, exit 0.
    result = run("convert", *flags, input=text)
    assert result.exit_code == 1, result.output
    assert "carriage return" in result.stderr and "tr '\\r' '\\n'" in result.stderr
    assert result.stdout == ""


def test_lone_cr_after_a_header_that_ends_in_lf_is_named_with_its_line():
    result = run("convert", input="w,x,y,z\n1,0,0,0\r0,1,0,0\r")
    assert result.exit_code == 1 and "line 2" in result.stderr and "carriage return" in result.stderr
    later = run("convert", input="w,x,y,z\n1,0,0,0\n0,1,0,0\r0,0,1,0\r")
    assert later.exit_code == 1 and later.stdout == "w,x,y,z\n1,0,0,0\n"  # a header keeps its own names (SPEC §18)
    assert "line 3" in later.stderr and "carriage return" in later.stderr


@pytest.mark.parametrize("row,found", [("1 2 3 0 0 0 1", 7), ("0.1 1 2 3 0 0 0 1 9", 9), ("t 1 2 3 0 0 0", 7),
                                       ("0.1 1 2 3 0 0", 6)])
def test_in_format_tum_on_rows_of_another_width_says_what_tum_rows_are(row, found):
    result = process("convert", "--in-format", "tum", input=f"# recorded\n\n{row}\n{row}\n")
    err = result.stderr.decode()
    assert result.returncode == 1 and result.stdout == b"", err
    assert "line 3" in err and "8 fields" in err and "timestamp tx ty tz qx qy qz qw" in err
    assert f"found {found}" in err and row in err
    assert "header" not in err and "Traceback" not in err  # no advice about a header the file does not have


def test_in_format_tum_with_commas_names_the_delimiter_and_then_reads():
    rows = "0.1,1,2,3,0,0,0.6,0.8\n0.2,1,2,3,0,0,0,1\n"
    result = run("convert", "--in-format", "tum", input=rows)
    assert result.exit_code == 1 and "found 1" in result.stderr and "--delimiter ','" in result.stderr
    said = run("convert", "--in-format", "tum", "--delimiter", ",", "--to", "euler", input=rows)
    assert said.exit_code == 0, said.output
    # qz=0.6, qw=0.8: a turn of 2·atan2(0.6, 0.8) about z
    import math
    yaw = float(said.stdout.splitlines()[1].split(",")[4])
    assert abs(yaw - math.degrees(2 * math.atan2(0.6, 0.8))) < 1e-7


def test_in_format_kitti_on_rows_of_11_numbers_says_what_kitti_rows_are():
    result = run("convert", "--in-format", "kitti", input="1 0 0 0 0 1 0 0 0 0 1\n")
    assert result.exit_code == 1 and "12 fields" in result.stderr and "found 11" in result.stderr
    assert "[R|t]" in result.stderr
