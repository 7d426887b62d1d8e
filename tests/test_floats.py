"""The block parser's decimals (quatcli.io.floats) against Python's float(),
which rounds correctly (David Gay's dtoa): every value must be the same
double, bit for bit, and anything the fast road does not read must be left
to numpy's parser (None), never read wrong."""

from __future__ import annotations

import io
import struct

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from quatcli.io import floats
from quatcli.io.fastparse import parse
from quatcli.io.layout import Layout
from quatcli.io.rows import RawRows


def read(texts: list[str]) -> np.ndarray | None:
    """The fields as one comma-separated line, through parse_fields."""
    blob = (",".join(texts) + "\n").encode()
    codes = np.frombuffer(blob, dtype=np.uint8)
    ends = np.flatnonzero((codes == 44) | (codes == 10))
    starts = np.concatenate(([0], ends[:-1] + 1))
    return floats.parse_fields(codes, starts, ends)


def same_bits(got: np.ndarray, texts: list[str]) -> None:
    want = np.array([float(t) for t in texts])
    bad = np.flatnonzero(got.view(np.uint64) != want.view(np.uint64))
    assert not len(bad), [(texts[i], got[i], want[i]) for i in bad[:5]]


normal_doubles = st.floats(min_value=-1e300, max_value=1e300, allow_nan=False, allow_subnormal=False).filter(
    lambda x: x == 0 or abs(x) >= 1e-300)


@settings(max_examples=300, deadline=None)
@given(st.lists(normal_doubles, min_size=1, max_size=40),
       st.sampled_from(["%r", "%.17g", "%.16g", "%.15g", "%.9g", "%.6e", "%.3E", "%.1g"]))
def test_every_printed_double_reads_back_as_float_reads_it(values, fmt):
    texts = [repr(v) if fmt == "%r" else fmt % v for v in values]
    got = read(texts)
    assert got is not None, texts
    same_bits(got, texts)


@settings(max_examples=300, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 10**19 - 1), st.integers(-60, 40)), min_size=1, max_size=40))
def test_any_significand_of_up_to_19_digits_at_any_point(pairs):
    """Digits placed anywhere about the point: the cases where the
    significand needs all 64 bits and the second half of 5^q decides."""
    texts = []
    for digits, point in pairs:
        text = str(digits)
        if point < 0:
            text = "0." + "0" * (-point) + text if -point + len(text) <= 24 else text + f"e{point}"
        else:
            text = text + f"e{point}"
        texts.append(text)
    got = read(texts)
    if got is None:  # only a significand past 24 digits may be left to numpy
        assert any(sum(c.isdigit() for c in t.split("e")[0]) > 19 for t in texts)
        return
    same_bits(got, texts)


def test_halfway_cases_round_to_even():
    # 2^53 + 1 and 2^53 + 3 lie halfway between doubles: ties go to the even one.
    texts = ["9007199254740993", "9007199254740995", "9007199254740993e0", "90071992547409930e-1",
             "4.5", "0.5", "1.5", "2.5", "5e-1", "7205759403792794e1"]
    same_bits(read(texts), texts)
    assert read(["9007199254740993"])[0] == 9007199254740992.0


def test_extremes_of_the_normal_range():
    texts = ["1.7976931348623157e308", "2.2250738585072014e-308", "-1.7976931348623157E+308",
             "1e308", "1e-307", "4.9406564584124654e-300", "123456789012345678e-324"]
    same_bits(read(texts), texts)


@pytest.mark.parametrize("text", ["5e-324", "2.2250738585072011e-308", "1e-320", "1.8e308", "1e309", "2e400"])
def test_subnormal_or_infinite_values_are_left_to_numpy(text):
    assert read(["1.5", text]) is None


def test_signs_zeros_and_the_forms_strtod_takes():
    texts = ["-0.0", "0", "+0", "-0e5", "1.", ".5", "+.5", "-.5e1", "007", "1E+05", "1e-05", "1e5",
             "-2.5", "0000000000000001", "0.00000000000000000000001"]
    got = read(texts)
    same_bits(got, texts)
    assert np.signbit(got[0]) and np.signbit(got[3]) and not np.signbit(got[1])


@pytest.mark.parametrize("text", ["000000000000000000001.5", "1234567890123456789.5", "0.0000000000000000000000001",
                                  "99999999999999999999", "1" * 24 + "e-30"])
def test_long_significands_are_read_right_or_left_to_numpy(text):
    got = read(["0.5", text])
    if got is not None:
        same_bits(got, ["0.5", text])


@pytest.mark.parametrize("text", ["", ".", "-", "+", "e5", ".e5", "1e", "1e+", "1e-", "1.2.3", "--1", "+-1",
                                  "1-2", "1e5.0", "1e5e5", "1e5-", "nan", "NaN", "inf", "-Infinity", " 1",
                                  "1 ", "0x10", "1_000", "1,5", "١", "1e12345", "12345678901234567890123456"])
def test_anything_else_is_left_to_numpy(text):
    codes = np.frombuffer(b"1.5|" + text.encode() + b"|2\n", dtype=np.uint8)
    bars = np.flatnonzero((codes == ord("|")) | (codes == 10))
    starts, ends = np.concatenate(([0], bars[:-1] + 1)), bars
    assert floats.parse_fields(codes, starts, ends) is None


def test_the_tables_powers_of_five_match_fast_float():
    """Spot values of fast_float's include/fast_float/fast_table.h
    (power_of_five_128: 5^-342, 5^-1, 5^0, 5^1, 5^308)."""
    high, low = floats._powers_of_five()
    q = {-342: 0, -1: 341, 0: 342, 1: 343, 308: 650}
    assert (int(high[q[-342]]), int(low[q[-342]])) == (0xeef453d6923bd65a, 0x113faa2906a13b3f)
    assert (int(high[q[-1]]), int(low[q[-1]])) == (0xcccccccccccccccc, 0xcccccccccccccccd)
    assert (int(high[q[0]]), int(low[q[0]])) == (0x8000000000000000, 0x0)
    assert (int(high[q[1]]), int(low[q[1]])) == (0xa000000000000000, 0x0)
    assert (int(high[q[308]]), int(low[q[308]])) == (0x8e679c2f5e44ff8f, 0x570f09eaa7ea7648)


def blob_layout(n_fields: int, value_columns: list[int], passthrough: list[int]) -> Layout:
    return Layout(delimiter=",", n_fields=n_fields, header=None, kind="quat", seq=None,
                  value_columns=value_columns, passthrough=passthrough)


def test_blocks_read_as_numpy_reads_them_with_columns_in_any_order():
    rng = np.random.default_rng(7)
    rows = rng.normal(size=(500, 5)) * 10.0 ** rng.integers(-8, 12, size=(500, 5))
    text = "".join(",".join(f"{v:.17g}" for v in row) + "\r\n" for row in rows)
    for columns in ([1, 2, 3, 4], [4, 3, 2, 1], [0, 2, 2]):
        layout = blob_layout(5, columns, [c for c in range(5) if c not in columns])
        chunk = parse(RawRows(1, blob=text.encode(), count=500), layout)
        want = np.loadtxt(io.StringIO(text), delimiter=",", usecols=columns)
        assert chunk.values.view(np.uint64).tolist() == want.view(np.uint64).tolist()


def test_a_block_with_a_nan_is_read_by_numpy_to_the_same_values():
    text = "1.5,nan,2\n0.1,0.2,1e-5\n"
    chunk = parse(RawRows(1, blob=text.encode(), count=2), blob_layout(3, [0, 1, 2], []))
    assert np.isnan(chunk.values[0, 1]) and chunk.values[1].tolist() == [0.1, 0.2, 1e-5]


def test_eight_digit_packing():
    words = np.array([struct.unpack("<Q", bytes(int(c) for c in digits))[0]
                      for digits in ("12345678", "00000001", "99999999", "10000000")], dtype=np.uint64)
    assert floats._eight_digits(words).tolist() == [12345678, 1, 99999999, 10000000]


def test_the_forms_real_logs_print_take_the_fast_road():
    """Fields as evo's KITTI_00_gt.txt, TUM files, EuRoC's data.csv (stamps
    in ns, 19 digits) and pyulog's ulog2csv print them: None here would
    send every such block back to loadtxt, correct but twice as slow."""
    texts = ["1.000000e+00", "9.043680e-12", "-2.066935e-03", "5.551115e-17",  # KITTI
             "1305031102.175304", "1.3563", "-0.6305", "0.1261",  # TUM
             "1403715273262142976", "4.688319", "-0.829794",  # EuRoC
             "112574307", "-0.00042592664", "0.9545906"]  # PX4 via ulog2csv
    got = read(texts)
    assert got is not None
    same_bits(got, texts)


QUOTED_ROWS = [
    '"Shot 1",0.5,0.5,0.5,0.5',          # a spreadsheet's quoted label
    '"cube","0.7071","0","0","0.7071"',  # every field quoted ("quote all")
    '"",1,0,0,0',                        # an empty label
    'plain,1,0,0,0',
    '"row 7, a",1,0,0,"0"',           # the delimiter inside quotes
]
LEFT_TO_ROWS = [
    '"say ""hi""",1,0,0,0',   # doubled quotes
    'x"y",1,0,0,0',           # a quote inside a field
    '\t"tabbed",1,0,0,0',     # the csv reader keeps a tab before a quote
    '"open,1,0,0,0',          # a quote never closed
]


def test_a_line_break_inside_quotes_is_left_to_the_row_path():
    from quatcli.io.fastparse import _parse_blob

    assert _parse_blob(b'"Shot 1",1,0,0,0\n"two\nlines",1,0,0,0\n', quoted_layout(), 3) is None


def quoted_layout() -> Layout:
    return blob_layout(5, [1, 2, 3, 4], [0])


@pytest.mark.parametrize("ending", ["\n", "\r\n"])
def test_quoted_fields_take_the_fast_road_and_read_as_the_csv_reader_reads_them(ending):
    """The row path (csv.reader, then strip) is the oracle: the same values
    and the same text, with the fast road taken."""
    text = "".join(row + ending for row in QUOTED_ROWS)
    raw = RawRows(1, blob=text.encode(), count=len(QUOTED_ROWS))
    fast = parse(raw, quoted_layout())
    assert fast.text is not None and not isinstance(fast.text, list)  # byte slots: the fast road
    rows = parse(RawRows(1, rows=list(QUOTED_ROWS), lines=np.arange(1, len(QUOTED_ROWS) + 1)), quoted_layout())
    assert fast.values.tolist() == rows.values.tolist()
    assert [list(t) for t in fast.text] == [list(t) for t in rows.text] == [
        ["Shot 1"], ["cube"], [""], ["plain"], ["row 7, a"]]


@pytest.mark.parametrize("row, text", [
    (' "spaced" ,  0.5 ,0.5,0.5,0.5', "spaced"),    # spaces outside the quotes are not the field's
    ('" inner ",0.5,0.5,0.5,0.5', " inner "),       # those inside it are (SPEC §5)
    (' bare ,0.5,0.5,0.5,0.5', " bare "),           # and so are an unquoted field's
    ('\t,0.5,0.5,0.5,0.5', "\t"),
])
def test_white_space_of_a_passed_through_field_is_kept_on_either_road(row, text):
    block = QUOTED_ROWS[0] + "\n" + row + "\n"
    fast = parse(RawRows(1, blob=block.encode(), count=2), quoted_layout())
    rows = parse(RawRows(1, rows=[QUOTED_ROWS[0], row], lines=np.arange(1, 3)), quoted_layout())
    assert [list(t) for t in fast.text] == [list(t) for t in rows.text] == [["Shot 1"], [text]]
    assert fast.values[1].tolist() == [0.5] * 4


@pytest.mark.parametrize("row", LEFT_TO_ROWS)
def test_quotes_anywhere_else_are_left_to_the_row_path(row):
    text = QUOTED_ROWS[0] + "\n" + row + "\n"
    raw = RawRows(1, blob=text.encode(), count=2)
    chunk = parse(raw, quoted_layout())
    assert isinstance(chunk.text, list)  # the row path's strings
    want = parse(RawRows(1, rows=[QUOTED_ROWS[0], row], lines=np.arange(1, 3)), quoted_layout())
    assert chunk.text == want.text and chunk.errors == want.errors


numbers_printed = st.one_of(
    st.floats(allow_nan=False, allow_infinity=False).map(repr),
    st.floats(min_value=-1e6, max_value=1e6).map(lambda v: f"{v:.6f}"),
    st.floats(allow_nan=False, allow_infinity=False).map(lambda v: f"{v:.17e}"),
    st.integers(-10**20, 10**20).map(str),
    st.sampled_from(["nan", "-inf"]),  # numpy's parser reads these: the block leaves the fast road
)
field_text = st.one_of(
    numbers_printed, numbers_printed, numbers_printed,
    numbers_printed.map(lambda t: f'"{t}"'),
    numbers_printed.map(lambda t: f" {t} "),
    st.text(alphabet="ab ,x1", max_size=6).map(lambda t: f'"{t}"'),
    st.lists(st.integers(0, 9).map(str), min_size=2, max_size=4).map(lambda d: '"' + ",".join(d) + '"'),
    st.text(alphabet='0123456789+-.eE ",\tab\r', max_size=8),
)


@settings(max_examples=500, deadline=None)
@given(st.one_of(st.lists(st.lists(field_text, min_size=5, max_size=5), min_size=1, max_size=4),
                 st.lists(st.lists(numbers_printed, min_size=5, max_size=5), min_size=1, max_size=8)),
       st.sampled_from([[1, 2, 3, 4], [4, 3, 2, 1], [0, 1, 2, 3]]))
def test_any_block_reads_as_the_row_path_reads_it(rows, columns):
    """Differential: a block the fast road takes gives the row path's values
    (bit for bit), text and errors; any other block is the row path's."""
    lines = [",".join(fields) for fields in rows]
    if any("\n" in line or "\r" in line.rstrip("\r")[:-1] for line in lines):
        return
    layout = blob_layout(5, columns, [c for c in range(5) if c not in columns])
    blob = "".join(line + "\n" for line in lines).encode()
    fast = parse(RawRows(1, blob=blob, count=len(lines)), layout)
    raw = RawRows(1, blob=blob, count=len(lines)).split()
    slow = parse(RawRows(1, rows=raw.rows, lines=raw.lines), layout)
    assert fast.lines.tolist() == slow.lines.tolist()
    assert fast.errors == slow.errors
    good = [i for i in range(len(slow.lines)) if i not in slow.errors]
    assert fast.values[good].view(np.uint64).tolist() == slow.values[good].view(np.uint64).tolist()
    if slow.text is not None:
        assert [list(fast.text[i]) for i in good] == [list(slow.text[i]) for i in good]


def test_a_quoted_block_that_needs_numpys_parser_goes_row_by_row():
    """A nan in a block whose label holds commas: numpy's parser would split
    the label and read 7, 8, 9 from it; the row path reads 1, 2, nan."""
    layout = blob_layout(4, [1, 2, 3], [0])
    blob = b'"x,7,8,9,y",1,2,nan\n"plain",4,5,6\n'
    chunk = parse(RawRows(1, blob=blob, count=2), layout)
    np.testing.assert_array_equal(chunk.values, [[1, 2, np.nan], [4, 5, 6]])
    assert [list(t) for t in chunk.text] == [["x,7,8,9,y"], ["plain"]]
