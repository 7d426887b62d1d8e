"""Stamps read exactly from their digits (SPEC §16, io/ticks.py): every
decimal as written, in any unit, is mantissa × 10^exponent with no float
between, checked against Python's Decimal; and several files' stamps are
integers of one unit whose differences are exact."""

from decimal import Decimal

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from quatcli.io.rows import TextSlots
from quatcli.io.ticks import common_ticks, decimals_of

UNITS = {"s": 0, "ms": -3, "us": -6, "ns": -9}


def value(d, i):
    return Decimal(int(d.mantissa[i])).scaleb(int(d.exponent[i]))


decimal_texts = st.builds(
    lambda sign, whole, frac, exp: f"{sign}{whole}{'.' + frac if frac is not None else ''}{exp}",
    st.sampled_from(["", "-", "+"]), st.from_regex(r"[0-9]{1,12}", fullmatch=True),
    st.none() | st.from_regex(r"[0-9]{0,10}", fullmatch=True),
    st.sampled_from(["", "e+09", "e-3", "E2", "e0"]))


@settings(max_examples=300, deadline=None)
@given(st.lists(decimal_texts, min_size=1, max_size=20), st.sampled_from(list(UNITS)))
def test_every_decimal_is_read_exactly(texts, unit):
    got = decimals_of(texts, unit)
    for i, text in enumerate(texts):
        assert value(got, i) == Decimal(text).scaleb(UNITS[unit]), text


@settings(max_examples=100, deadline=None)
@given(st.lists(st.integers(0, 10**19 - 1), min_size=1, max_size=30), st.integers(0, 9))
def test_uniform_columns_take_the_short_path_to_the_same_numbers(numbers, decimals):
    # One width, one point: %.Nf stamps of one decade, EuRoC's 19-digit ns.
    width = max(len(str(n)) for n in numbers)
    texts = [str(n).rjust(width, "0") for n in numbers]
    texts = [t[:len(t) - decimals] + "." + t[len(t) - decimals:] if decimals else t for t in texts]
    cells = np.array([t.encode() for t in texts], dtype=bytes)
    slots = TextSlots([cells.view(np.uint8).reshape(len(texts), -1)])
    got = decimals_of(slots, "ns")
    for i, text in enumerate(texts):
        assert value(got, i) == Decimal(text).scaleb(-9), text


def test_the_finest_unit_of_both_files_and_exact_differences():
    euroc = decimals_of(["1403715524907143168", "1403715524917143104"], "ns")
    tum = decimals_of(["1.403715529112143517e+09", "1305031098.6659"], "s")
    (a, b), k = common_ticks(euroc, tum)
    assert k == -9
    assert a.tolist() == [1403715524907143168, 1403715524917143104]
    assert b.tolist() == [1403715529112143517, 1305031098665900000]


def test_finer_than_a_nanosecond_since_1970_is_counted_from_a_common_second():
    rows = decimals_of(["1700000000.0049999999", "1700000000.005"], "s")
    ref = decimals_of(["1700000000.00", "1700000000.01"], "s")
    (r, f), k = common_ticks(rows, ref)
    assert k == -10
    assert (r - f[0]).tolist() == [49999999, 50000000] and int(f[1] - f[0]) == 100000000


def test_a_cell_that_is_no_decimal_takes_its_float_or_is_an_error():
    got = decimals_of(["1.5", "nan"], "s", fallback=np.array([1.5, 2.25]))
    assert value(got, 1) == Decimal("2.25")
    with pytest.raises(ValueError, match="expected a time"):
        decimals_of(["soon"], "s")
