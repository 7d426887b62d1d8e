"""Issue 33 item 3 (SPEC §5): a passed-through field is written as it was
read, byte for byte: white space at its edges, a NUL, digits Python's
float() reads but JSON does not (``1_000``, ``١٢``). The oracle is the
input's own bytes, and for JSON the standard library's json reader."""

from __future__ import annotations

import json
import re

import pytest
from hypothesis import given, settings, strategies as st

from tests.cli_helpers import run

# Any character a field may hold unquoted, and the hostile ones weighted in.
field_chars = st.one_of(
    st.sampled_from([" ", "\t", "\x00", "_", "1", ".", "e", "-", "+", "١", "٢", "\u00a0", "x"]),
    st.characters(blacklist_categories=("Cs",), blacklist_characters=',"\n\r'),
)
fields = st.text(field_chars, min_size=0, max_size=8)
#: A row's first field: a line whose text starts with ``#`` is a comment, not a row (SPEC §4).
first_fields = fields.filter(lambda f: not f.lstrip().startswith("#"))

_JSON_DECIMAL = re.compile(r"[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?")


def rows_with(labels: list[str]) -> str:
    return "label,qw,qx,qy,qz\n" + "".join(f"{label},1,0,0,0\n" for label in labels)


@settings(max_examples=120, deadline=None)
@given(st.lists(first_fields, min_size=1, max_size=6))
def test_csv_writes_every_passed_through_field_as_it_came(labels):
    result = run("convert", input=rows_with(labels))
    assert result.exit_code == 0, result.output
    lines = result.stdout.split("\n")[1:-1]
    assert [line.rsplit(",", 4)[0] for line in lines] == labels


@settings(max_examples=120, deadline=None)
@given(st.lists(first_fields, min_size=1, max_size=6))
def test_json_keeps_text_as_text_and_only_json_numbers_as_numbers(labels):
    result = run("convert", "--format", "jsonl", input=rows_with(labels))
    assert result.exit_code == 0, result.output
    got = [json.loads(line)["label"] for line in result.stdout.splitlines()]
    for label, value in zip(labels, got):
        if isinstance(value, str):
            assert value == label
        else:  # a plain ASCII decimal, nothing Python alone would call a number
            assert _JSON_DECIMAL.fullmatch(label) and value == float(label)


@pytest.mark.parametrize("label", ["1_000", "1.501_000", "١٢", " 1", "1 ", "\t", "0x10", "1e5_0", "٣.٥"])
def test_numbers_only_python_reads_are_json_strings(label):
    result = run("convert", "--format", "json", input=rows_with([label]))
    assert json.loads(result.stdout)[0]["label"] == label


@pytest.mark.parametrize("first", ["\x00", "\x00x", "\x00\x00,"])
def test_a_row_that_starts_with_nul_is_data_not_the_readers_error_marker(first):
    text = f"{first}1,0,0,0\n" + ("b,0,1,0,0\n" if first.endswith(",") else "0,1,0,0\n")
    result = run("convert", "--no-header", "--columns", "2,3,4,5" if first.endswith(",") else "1,2,3,4",
                 input=text)
    if first.endswith(","):  # a label column, then the quaternion: the NULs pass through
        assert result.exit_code == 0 and result.stdout.split("\n")[0] == f"{first}1,0,0,0"
    else:  # the NUL is in a number: an error that names the line and the field
        assert result.exit_code == 1
        assert "line 1: expected a number, found " in result.output and repr(first + "1")[1:-1] in result.output


@pytest.mark.parametrize("rows", [
    ["1,0,0,0,", "1,0,0,0,5"],
    [",1,0,0,0", "7,1,0,0,0"],
    ["1,0,0,0,", "0,1,0,0,tip", "1,0,0,0,3"],
])
def test_a_headerless_first_row_with_an_empty_cell_is_data(rows):
    """An empty cell is a missing value, not a column's name: the row is
    written, not taken for a header and lost."""
    result = run("convert", "--columns", "2,3,4,5" if rows[0].startswith(",") else "1,2,3,4",
                 input="\n".join(rows) + "\n")
    assert result.exit_code == 0, result.output
    assert result.stdout.splitlines() == rows


@pytest.mark.parametrize("row", ['"open,1,0,0,0', '"a"b,1,0,0,0', 'x," 2,1,0,0'])
def test_a_quote_that_does_not_close_where_its_field_ends_is_named(row):
    result = run("convert", input=f"label,qw,qx,qy,qz\ntip,1,0,0,0\n{row}\n")
    assert result.exit_code == 1 and result.stdout == "label,qw,qx,qy,qz\ntip,1,0,0,0\n"
    assert "line 3: a double quote opens a field and does not close" in result.output
