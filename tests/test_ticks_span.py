"""Stamps whose finest digit and span together overflow an int64 (numpy's
``savetxt`` default ``%.18e`` of times from 0, ``%.17g`` of 0.01·k) are
counted from a common whole second in the finest unit that holds the span:
checked against that rule carried out with Python's integers, unit by
unit from the finest digit, as io/ticks.py did before it skipped the
units a float estimate rules out."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from quatcli.io.ticks import Decimals, common_ticks

LIMIT = 2 ** 62


def by_the_rule(columns: list[Decimals]) -> tuple[list[list[int]], int]:
    present = [c for c in columns if len(c.exponent)]
    k = min(c.finest for c in present)
    if all(abs(int(m)) * 10 ** (e - k) < LIMIT // 2 for c in present
           for m, e in zip(np.asarray(c.mantissa, dtype=object).tolist(), c.exponent.tolist())):
        return [[int(m) * 10 ** (e - k) for m, e in zip(np.asarray(c.mantissa, dtype=object).tolist(),
                                                        c.exponent.tolist())] for c in columns], k
    origin = math.floor(min(float(np.min(np.asarray(c.mantissa, dtype=np.float64) * 10.0 ** c.exponent))
                            for c in present))
    while True:
        out = []
        for c in columns:
            values = []
            for m, e in zip(np.asarray(c.mantissa, dtype=object).tolist(), c.exponent.tolist()):
                exact = int(m) * 10 ** (e - k) - origin * 10 ** -k if e >= k else None
                if exact is None:  # finer than the unit: rounded half away from zero
                    numerator, divisor = int(m) - origin * 10 ** -e, 10 ** (k - e)
                    q, r = divmod(abs(numerator), divisor)
                    exact = (q + (2 * r >= divisor)) * (1 if numerator >= 0 else -1)
                values.append(exact)
            out.append(values)
        if all(abs(v) < LIMIT for values in out for v in values):
            return out, k
        k += 1


stamps = st.lists(st.tuples(st.integers(0, 10 ** 18), st.integers(-24, -3)), min_size=1, max_size=30)


@settings(max_examples=200, deadline=None)
@given(stamps, stamps)
def test_stamps_too_fine_for_an_int64_are_counted_in_the_finest_unit_that_holds_their_span(a, b):
    columns = [Decimals(np.array([m for m, _ in c], dtype=np.int64), np.array([e for _, e in c])) for c in (a, b)]
    got, k = common_ticks(*columns)
    want, k_want = by_the_rule(columns)
    assert k == k_want
    assert [g.tolist() for g in got] == want


def test_savetxt_stamps_from_zero_keep_their_hundredths():
    text = [f"{t:.18e}" for t in np.arange(1000) * 0.01]  # '1.000000000000000021e-02', …
    from decimal import ROUND_HALF_UP, Decimal

    parts = [Decimal(x).as_tuple() for x in text]
    column = Decimals(np.array([int("".join(map(str, p.digits))) for p in parts], dtype=object),
                      np.array([p.exponent for p in parts]))
    (ticks,), k = common_ticks(column)
    # 10 s of span: 1e18 units of 1e-17 s fit below 2^62 (4.6e18), 1e19 of 1e-18 s do not.
    assert k == -17
    # Digits finer than the unit round half away from zero (ticks' rule): 4.099999999999999645 s is …965.
    assert ticks.tolist() == [int((Decimal(x) * 10 ** 17).to_integral_value(ROUND_HALF_UP)) for x in text]
