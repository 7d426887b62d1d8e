"""The compiled reader (pyarrow, the ``fast`` extra) against the numpy byte
path: generated blocks of rows go through both, forced by QUATCLI_READER,
and stdout's bytes, stderr and the exit status must be the same (issue 34:
the extra may only make a stream faster, never change a byte of it).

The blocks hold what either reader could get wrong: quotes, comments,
blank lines, nan and inf, exponents, long significands, passed-through
text (spaces, NUL, bytes that are not UTF-8, ``#``), CRLF and bare CR, and
bad rows (a missing field, a word where a number is). The truth for the
values themselves is Python's float(), independent of both."""

from __future__ import annotations

import numpy as np
import pytest
from click.testing import CliRunner
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from quatcli.cli import cli
from quatcli.io import arrowparse, fastparse
from quatcli.io.rowlayout import Layout
from quatcli.io.rows import RawRows



@pytest.fixture(autouse=True)
def arrow(request):
    """The arrow side needs pyarrow (the fast extra): skipped cleanly without it."""
    if "no_pyarrow" not in request.node.name:
        pytest.importorskip("pyarrow")

CASES = settings(max_examples=120, deadline=None, suppress_health_check=list(HealthCheck))

DIGITS = st.text("0123456789", min_size=1, max_size=30)
NUMBER = st.one_of(
    st.floats(-2, 2, allow_nan=False).map(repr),
    st.floats(allow_nan=False, allow_infinity=False).map(lambda x: f"{x:.17g}"),
    st.builds(lambda s, a, b, e: f"{s}{a}.{b}e{e}", st.sampled_from(["", "-", "+"]), DIGITS, DIGITS,
              st.integers(-330, 310)),
    st.builds(lambda a, e: f"{a}E+{e:02d}", DIGITS, st.integers(0, 20)),
    st.sampled_from(["nan", "NaN", "-nan", "inf", "-Infinity", "-0", ".5", "5.", " 0.5", "0.5 ", "0.5\t", "1e400",
                     "4.9406564584124654e-324", "0x10", "1_0", "1d5", "", "abc", "NA", "0,5"]),
)
TEXT = st.one_of(
    st.text(st.characters(codec="utf-8", exclude_characters="\n\r,\t;\x00\""), max_size=8),
    st.sampled_from(["a b", " lead", "trail ", "#3", "x#", '"quoted"', '"a,b"', 'say ""hi""', "\x00", "caf\udce9",
                     "\t", "1305031102.175304", "", "ok"]),
)
LAYOUTS = [
    (["w", "x", "y", "z"], []),
    (["label", "w", "x", "y", "z"], [0]),
    (["time", "tx", "ty", "tz", "qw", "qx", "qy", "qz"], [0, 1, 2, 3]),
    (["qw", "qx", "qy", "qz", "note"], [4]),
]


@st.composite
def block(draw) -> bytes:
    """A header and up to 40 rows, mostly well formed (so that the plain
    blocks pyarrow takes are common), with odd lines and fields drawn in."""
    names, text_at = draw(st.sampled_from(LAYOUTS))
    # " " and "  ": white-space-separated rows (TUM, KITTI), which pyarrow
    # reads when every gap is one space and declines otherwise.
    delimiter = draw(st.sampled_from([",", "\t", ";", " ", "  "]))
    end = draw(st.sampled_from(["\n", "\n", "\r\n"]))
    odd = draw(st.floats(0, 0.3))
    lines = [delimiter.join(names)]
    for _ in range(draw(st.integers(1, 40))):
        fields = []
        for i in range(len(names)):
            if i in text_at:
                fields.append(draw(TEXT) if draw(st.floats(0, 1)) < odd else f"r{len(lines)}")
            else:
                fields.append(draw(NUMBER) if draw(st.floats(0, 1)) < odd else repr(draw(st.floats(-1, 1))))
        line = delimiter.join(fields)
        if draw(st.floats(0, 1)) < odd / 3:
            line = draw(st.sampled_from(["", "# a comment", "  # indented", " ", line + delimiter,
                                         delimiter.join(fields[:-1]), line + "\r", line.replace(delimiter, "\r", 1)]))
        lines.append(line)
    return (end.join(lines) + end).encode("utf-8", "surrogateescape")


def run(monkeypatch, reader: str, args: list[str], data: bytes):
    monkeypatch.setenv("QUATCLI_READER", reader)
    result = CliRunner().invoke(cli, args, input=data)
    return result.stdout_bytes, result.stderr_bytes, result.exit_code


@CASES
@given(block(), st.sampled_from([["convert", "--to", "euler"], ["convert", "--to", "quat", "--on-error", "skip"],
                                 ["convert", "--to", "matrix", "--format", "jsonl"], ["euler", "--quiet"],
                                 ["convert", "--to", "rotvec", "--precision", "exact"]]))
def test_both_readers_write_the_same_bytes(monkeypatch, data, args):
    numpy_side = run(monkeypatch, "numpy", args, data)
    arrow_side = run(monkeypatch, "arrow", args, data)
    assert arrow_side == numpy_side, data


def _layout(names, text_at) -> Layout:
    values = [i for i in range(len(names)) if i not in text_at]
    return Layout(",", len(names), names, "quat", None, values, passthrough=list(text_at))


@CASES
@given(st.sampled_from(LAYOUTS), st.lists(st.lists(NUMBER, min_size=8, max_size=8), min_size=1, max_size=30),
       st.lists(TEXT, min_size=4, max_size=4))
def test_a_block_pyarrow_takes_holds_the_numpy_paths_values_and_bytes(monkeypatch, layout, rows, texts):
    """Block by block, below the command: whenever pyarrow takes a block,
    its floats are the numpy path's bit for bit and its text slots the same
    bytes; a block it declines is the numpy path's alone."""
    names, text_at = layout
    lines = [",".join(texts[i % 4] if i in text_at else row[i] for i in range(len(names))) for row in rows]
    blob = ("\n".join(lines) + "\n").encode("utf-8", "surrogateescape")
    monkeypatch.setenv("QUATCLI_READER", "arrow")
    assert arrowparse.wanted(len(blob))
    got = arrowparse.parse_blob(blob, _layout(names, text_at), len(lines))
    if got is None:
        return
    want = fastparse._parse_blob(blob, _layout(names, text_at), len(lines))
    assert want is not None, blob  # pyarrow never takes a block the numpy path would send row by row
    assert np.array_equal(got[0].view(np.int64), want[0].view(np.int64))
    if text_at:
        assert [bytes(c.tobytes()) for c in got[1].columns] == [bytes(c.tobytes()) for c in want[1].columns]


@CASES
@given(st.sampled_from(LAYOUTS), st.lists(st.lists(NUMBER, min_size=8, max_size=8), min_size=1, max_size=30),
       st.lists(st.sampled_from(["r1", "a", "1305031102.175304", "x#"]), min_size=4, max_size=4),
       st.lists(st.sampled_from([" ", " ", " ", "  ", "\t", " \t"]), min_size=8, max_size=8))
def test_a_white_space_block_pyarrow_takes_holds_the_numpy_paths_values_and_bytes(monkeypatch, layout, rows, texts,
                                                                                   gaps):
    """White-space-separated rows (TUM, KITTI: the layout's delimiter None):
    pyarrow takes a block only where every gap is one space, and then its
    floats and text are the numpy path's, which splits at runs of white space."""
    names, text_at = layout
    lines = ["".join((texts[i % 4] if i in text_at else row[i]).strip() + (gaps[i] if i < len(names) - 1 else "")
                     for i in range(len(names))) for row in rows]
    blob = ("\n".join(lines) + "\n").encode("utf-8", "surrogateescape")
    spaced = Layout(None, len(names), names, "quat", None, [i for i in range(len(names)) if i not in text_at],
                    passthrough=list(text_at))
    monkeypatch.setenv("QUATCLI_READER", "arrow")
    assert arrowparse.wanted(len(blob))
    got = arrowparse.parse_blob(blob, spaced, len(lines))
    if got is None:
        return
    assert set(gaps[:len(names) - 1]) == {" "}, blob  # only single spaces are pyarrow's
    want = fastparse._parse_blob(blob, spaced, len(lines))
    assert want is not None, blob
    assert np.array_equal(got[0].view(np.int64), want[0].view(np.int64))
    if text_at:
        assert [bytes(c.tobytes()) for c in got[1].columns] == [bytes(c.tobytes()) for c in want[1].columns]


def test_a_tum_file_as_its_tools_write_it_is_read_by_pyarrow_as_float_reads_it(monkeypatch):
    """Not vacuous: single-spaced TUM rows are pyarrow's, their stamps kept as written."""
    rows = [f"{1403715524 + i * 0.01:.6f} {i * 0.5:.6f} 0.000000 1.5e-3 0 0 0.7071067811865476 0.7071067811865476"
            for i in range(500)]
    blob = ("\n".join(rows) + "\n").encode()
    layout = Layout(None, 8, None, "quat", None, [1, 2, 3, 4, 5, 6, 7, 0], passthrough=[0])
    monkeypatch.setenv("QUATCLI_READER", "arrow")
    assert arrowparse.wanted(len(blob))  # pyarrow loaded, whichever test ran first in this process
    got = arrowparse.parse_blob(blob, layout, len(rows))
    assert got is not None
    want = np.array([[float(x) for x in r.split()[1:] + r.split()[:1]] for r in rows])
    assert np.array_equal(got[0].view(np.int64), want.view(np.int64))
    assert got[1][499] == [rows[499].split()[0]]


@CASES
@given(st.lists(st.tuples(NUMBER, st.lists(NUMBER, min_size=4, max_size=4)), min_size=1, max_size=30))
def test_a_time_both_read_and_kept_as_text_is_the_numpy_paths(monkeypatch, rows):
    """A column that is a value and passes through (distance's timed
    pairing keeps the time's text): read as bytes, its numbers by the numpy
    path's own parser, the same floats and the same bytes."""
    blob = "".join(f"{t},{','.join(q)}\n" for t, q in rows).encode()
    layout = Layout(",", 5, None, "quat", None, [1, 2, 3, 4, 0], passthrough=[0])
    monkeypatch.setenv("QUATCLI_READER", "arrow")
    assert arrowparse.wanted(len(blob))
    got = arrowparse.parse_blob(blob, layout, len(rows))
    if got is None:
        return
    want = fastparse._parse_blob(blob, layout, len(rows))
    assert want is not None, blob
    assert np.array_equal(got[0].view(np.int64), want[0].view(np.int64))
    assert got[1].columns[0].tobytes() == want[1].columns[0].tobytes()
    assert got[0][:, 4].tolist() == [float(t) for t, _ in rows]


def test_plain_rows_are_taken_and_read_as_float_reads_them(monkeypatch):
    """The differential above is not vacuous: a block of plain long-digit
    rows with a passed-through label is pyarrow's, and its values are
    float()'s, the correctly rounded doubles."""
    rng = np.random.default_rng(7)
    texts = [[f"{rng.integers(1, 10)}.{''.join(map(str, rng.integers(0, 10, 21)))}e{rng.integers(-300, 300)}"
              for _ in range(4)] for _ in range(2000)]
    blob = "".join(f"row {i},{','.join(t)}\r\n" for i, t in enumerate(texts)).encode()
    monkeypatch.setenv("QUATCLI_READER", "arrow")
    parsed = fastparse.parse(RawRows(1, blob=blob, count=len(texts)), _layout(["label", "w", "x", "y", "z"], [0]))
    want = np.array([[float(x) for x in t] for t in texts])
    assert np.array_equal(parsed.values.view(np.int64), want.view(np.int64))
    assert parsed.text[1999] == ["row 1999"]
    assert arrowparse.parse_blob(blob, _layout(["label", "w", "x", "y", "z"], [0]), len(texts)) is not None


def test_a_small_stream_does_not_import_pyarrow():
    """Start-up: a one-liner's block is small, so pyarrow is not imported
    for it by default (QUATCLI_READER unset)."""
    import subprocess
    import sys

    code = ("import sys; from click.testing import CliRunner; from quatcli.cli import cli; "
            "r = CliRunner().invoke(cli, ['convert', '--to', 'euler'], input=b'w,x,y,z\\n1,0,0,0\\n'); "
            "print(r.exit_code, 'pyarrow' in sys.modules)")
    env = {k: v for k, v in __import__("os").environ.items() if k != "QUATCLI_READER"}
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True)
    assert done.stdout.split() == ["0", "False"]


def test_an_unknown_reader_is_named(monkeypatch):
    monkeypatch.setenv("QUATCLI_READER", "polars")
    result = CliRunner().invoke(cli, ["convert", "--to", "euler"], input=b"w,x,y,z\n1,0,0,0\n")
    assert result.exit_code == 2
    assert "QUATCLI_READER takes numpy, arrow or auto; found 'polars'" in result.stderr


def test_forcing_the_compiled_reader_with_no_pyarrow_is_bad_usage_naming_the_extra():
    """Where pyarrow is not installed (it is hidden here), QUATCLI_READER=arrow
    says what to install, exit 2, no traceback; the default reads as ever."""
    import os
    import subprocess
    import sys

    code = ("import sys; sys.modules['pyarrow'] = None; from quatcli.cli import main; "
            "sys.argv = ['quatcli', 'convert', '--to', 'euler']; main()")
    rows = b"w,x,y,z\n" + b"1,0,0,0\n" * 5
    for reader, status in (("arrow", 2), ("auto", 0)):
        env = {**os.environ, "QUATCLI_READER": reader}
        done = subprocess.run([sys.executable, "-c", code], input=rows, capture_output=True, env=env)
        assert done.returncode == status, done.stderr
        assert b"Traceback" not in done.stderr
    assert b"QUATCLI_READER=arrow needs pyarrow: pip install 'quatcli[fast]'" in \
        subprocess.run([sys.executable, "-c", code], input=rows, capture_output=True,
                       env={**os.environ, "QUATCLI_READER": "arrow"}).stderr
