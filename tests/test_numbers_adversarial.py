"""The vectorised number spelling (io.numbers) against Python's own rule,
SPEC §5: ``format(x, '.9f')`` (correctly rounded, half to even on the exact
binary value) with trailing zeros and the point stripped and never ``-0``;
exponent form (the shortest round trip, ``repr``) from 1e16; ``repr`` for
``--precision exact``. Over the values where a shortcut goes wrong: ties at
the last decimal and their neighbours one ulp either side, the 1e16 edge,
subnormals, −0.0, 0.5e-9, and columns mixing tiny and large magnitudes (the
near-tie test takes one bound per column when its products are small)."""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from quatcli.io.numbers import format_lines, format_numbers, number_bytes


def python_rule(x: float, precision: int | None) -> str:
    if precision is None or abs(x) >= 1e16:
        text = repr(x + 0.0)
        return text[:-2] if text.endswith(".0") else text
    text = format(x, f".{precision}f")
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    return "0" if text == "-0" else text


def tie(k: int, precision: int, side: int) -> float:
    """The float nearest (k + ½)·10^-precision, or one ulp to either side."""
    x = (k + 0.5) / 10**precision
    for _ in range(abs(side)):
        x = math.nextafter(x, math.inf if side > 0 else -math.inf)
    return x


ties = st.builds(tie, st.integers(-10**12, 10**12), st.just(9), st.integers(-2, 2))
edges = st.sampled_from([
    0.0, -0.0, 0.5e-9, -0.5e-9, 1.5e-9, 2.5e-9, -2.5e-9, 4e-10, -4e-10, 6e-10, -6e-10, 5e-324, -5e-324,
    2.2250738585072014e-308, 1e-300, 1e16, -1e16, math.nextafter(1e16, 0.0), -math.nextafter(1e16, 0.0),
    9999999.5, 9007199.254740991, 9007199.254740993, 0.1 + 0.2, 180.0, -180.0, 89.9999999995, 1e15 + 0.5,
])
adversarial = st.one_of(
    ties, edges,
    st.floats(allow_nan=False, allow_infinity=False, min_value=-1e17, max_value=1e17),
    st.floats(allow_nan=False, allow_infinity=False, min_value=-1e-6, max_value=1e-6, allow_subnormal=True),
    st.floats(allow_nan=False, allow_infinity=False, min_value=-200.0, max_value=200.0),
)


@settings(max_examples=400, deadline=None)
@given(st.lists(adversarial, min_size=1, max_size=40), st.sampled_from([9, 9, 9, 0, 3, 6, None]))
def test_a_column_is_spelled_as_python_formats_each_value(values, precision):
    column = np.array(values)[:, None]
    expected = [python_rule(v, precision) for v in values]
    assert format_lines(column, precision, ",") == ("\n".join(expected) + "\n").encode()
    assert [row[0] for row in format_numbers(column, precision)] == expected


@settings(max_examples=200, deadline=None)
@given(st.lists(ties, min_size=1, max_size=40), st.sampled_from([[], [1e6], [1234567.0], [1e-300]]))
def test_ties_at_the_ninth_decimal_round_half_to_even_on_the_exact_value(values, company):
    # The company changes the column's largest product, hence which near-tie
    # bound is taken (one for the column, or each cell's own).
    column = np.array(values + company)
    slots = number_bytes(column, 9, spare=0)
    assert slots is not None
    texts = [bytes(row[row != 0]).decode() for row in slots]
    assert texts == [python_rule(v, 9) for v in values + company]


@settings(max_examples=200, deadline=None)
@given(st.lists(st.lists(adversarial, min_size=3, max_size=3), min_size=1, max_size=20))
def test_rows_of_three_with_the_delimiter_between(rows):
    values = np.array(rows)
    expected = "".join(",".join(python_rule(v, 9) for v in row) + "\n" for row in rows)
    assert format_lines(values, 9, ",") == expected.encode()


def test_named_edges():
    # By hand, from the exact binary values (fractions.Fraction): 5e-10 and
    # 2.5e-9 lie just above their ties, so they round up; 1.5e-9 lies just
    # below its tie, so it rounds down; a float holds no −0 worth writing.
    cases = {5e-10: "0.000000001", 2.5e-9: "0.000000003", 1.5e-9: "0.000000001", -0.0: "0", 5e-324: "0",
             -4e-10: "0", 9999999.5: "9999999.5", 1e16: "1e+16", math.nextafter(1e16, 0.0): "9999999999999998"}
    assert Fraction(5e-10) > Fraction(1, 2 * 10**9) and Fraction(1.5e-9) < Fraction(3, 2 * 10**9)
    column = np.array(list(cases))[:, None]
    assert format_lines(column, 9, ",").decode().split("\n")[:-1] == list(cases.values())
