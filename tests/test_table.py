import json

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from quatcli.io.numbers import format_lines, format_numbers, time_decimals
from quatcli.io.table import Block, write


def reference(v: float, precision: int) -> str:
    """Python's own correctly rounded fixed-point text, stripped the same way."""
    text = format(round(v, precision) + 0.0, f".{precision}f")
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    return "0" if text == "-0" else text


finite = st.floats(allow_nan=False, allow_infinity=False, min_value=-1e7, max_value=1e7)


@given(st.lists(finite, min_size=1, max_size=30), st.integers(0, 9))
def test_vectorised_numbers_match_python_formatting(values, precision):
    out = format_numbers(np.array([values]), precision)[0]
    assert out == [reference(v, precision) for v in values]


def test_no_negative_zero_or_noise():
    assert format_numbers(np.array([[-0.0, -1e-17, 6.123e-17, -4e-10, -6e-10]]), 9) == [["0", "0", "0", "0", "-0.000000001"]]


@given(st.floats(min_value=1e16, max_value=1.7e308), st.sampled_from([None, 0, 3, 9, 17]))
def test_huge_magnitudes_are_exponent_form_and_round_trip(v, precision):
    # Never 200 digits (SPEC §5): from 1e16, exponent form, the float's own digits.
    for x in (v, -v):
        text = format_numbers(np.array([[x]]), precision)[0][0]
        assert "e+" in text and len(text) <= 24, text
        assert float(text) == x
        assert format_lines(np.array([[x, 1.0]]), precision, ",") == f"{text},1\n".encode()


def test_just_below_exponent_form_stays_positional():
    assert format_numbers(np.array([[9999999999999998.0, 6378137.123456789]]), 9) == [
        ["9999999999999998", "6378137.123456789"]]


@given(st.lists(st.floats(-1e12, 1e12, allow_nan=False), min_size=1, max_size=20))
def test_times_are_written_in_their_shortest_round_trip_form(times):
    values = np.array(times)
    decimals = time_decimals(values)
    texts = [row[0] for row in format_numbers(values[:, None], decimals)]
    assert [float(t) for t in texts] == [v + 0.0 for v in times]
    # No more significant digits than Python's shortest repr needs.
    digits = lambda text: len(text.split("e")[0].replace("-", "").replace(".", "").strip("0"))
    assert all(digits(t) <= digits(repr(v)) for t, v in zip(texts, times))


def test_lines_and_formats():
    values = np.array([[1.0, -0.5], [0.25, 2.0]])
    assert format_lines(values, 9, ",") == b"1,-0.5\n0.25,2\n"
    assert format_lines(values, None, "\t") == b"1\t-0.5\n0.25\t2\n"
    assert format_lines(np.zeros((0, 2)), 9, ",") == b""


def test_json_shapes():
    import io

    blocks = [Block("time", ["time"], np.array([[0.5]])), Block("text", ["name"], [["a\"b"]]),
              Block("euler", ["Z1", "Y2", "X3"], np.array([[1.0, 2, 3]]), seq="ZYX")]
    out = io.StringIO()
    write(out, blocks, "json", 9, with_header=False)
    assert json.loads(out.getvalue()) == [{"time": 0.5, "name": "a\"b", "euler": {"seq": "ZYX", "angles": [1, 2, 3]}}]


@given(st.lists(st.floats(allow_nan=False, allow_infinity=False), min_size=1, max_size=40),
       st.integers(0, 12))
def test_a_column_spelled_in_python_leaves_the_rest_vectorised_and_the_text_unchanged(values, precision):
    """A shortest-form column (times with all their digits) beside fixed
    decimals: every cell as Python's repr or format would write it."""
    v = np.array(values)
    rows = np.column_stack((v, v[::-1], v * 0.5))
    text = format_lines(rows, precision, ",", groups=[(1, None), (2, precision)]).decode()
    expected = [",".join([format_numbers(r[:1, None], None)[0][0], *format_numbers(r[None, 1:], precision)[0]])
                for r in rows]
    assert text.splitlines() == expected
    for line, r in zip(text.splitlines(), rows):
        assert float(line.split(",")[0]) == r[0]  # the shortest form round-trips


@given(st.lists(st.text(alphabet="ab ,\t;x1é", max_size=8), min_size=1, max_size=30),
       st.sampled_from([",", " ", ";", "\t"]))
def test_text_slots_are_quoted_as_the_string_writer_quotes_them(labels, delimiter):
    """Text read from inside quotes may hold the delimiter: the byte-slot
    writer must put it in quotes exactly where quote() does (the oracle)."""
    from quatcli.io.rows import TextSlots
    from quatcli.io.table import delimited_lines, slot_lines

    encoded = [label.encode() for label in labels]
    width = max(1, max(len(e) for e in encoded))
    cells = np.zeros((len(labels), width), dtype=np.uint8)
    for i, e in enumerate(encoded):
        cells[i, :len(e)] = np.frombuffer(e, dtype=np.uint8)
    values = np.arange(len(labels), dtype=float)[:, None]
    as_slots = [Block("text", ["label"], TextSlots([cells])), Block("t", ["t"], values)]
    as_strings = [Block("text", ["label"], [[label] for label in labels]), Block("t", ["t"], values)]
    got = slot_lines(as_slots, None, delimiter)
    assert got is not None
    assert got.decode() == "".join(line + "\n" for line in delimited_lines(as_strings, None, delimiter))
