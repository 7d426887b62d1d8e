"""Two streams' rows paired by time on exact integers (SPEC §12, §16):
each side's stamps read from their digits (:mod:`quatcli.io.ticks`) in the
finest unit either is written in, the tolerance and the offset in that
unit too, then paired by :func:`quatcli.core.pairs.associate` (evo's rule:
the file with fewer rows is paired, each with the nearest row; the later
at an exact tie). No float of seconds since 1970 decides a pair."""

from __future__ import annotations

import math
import re
from decimal import ROUND_FLOOR, Decimal, InvalidOperation

import click
import numpy as np

from ..core import pairs
from ..io.schema import TIME_UNITS
from ..io.ticks import Decimals, common_ticks, decimal_exponent, decimals_of

_DURATION = re.compile(r"^\s*([0-9.eE+-]+)\s*(s|ms|us|µs|μs|ns)?\s*$")


def duration_seconds(text: str, unit: str, option: str = "--match-time") -> Decimal:
    """A time given on the command line as an exact decimal of seconds: a
    bare number in ``unit``, or with its own suffix (``10ms``)."""
    m = _DURATION.match(text)
    try:
        value = Decimal(m.group(1)) if m else None
    except InvalidOperation:
        value = None
    if value is None or not value.is_finite() or value < 0:
        raise click.BadParameter(f"expected a time from 0, optionally with a unit (20ms, 0.5s), found {text!r}",
                                 param_hint=option)
    given = {"µs": "us", "μs": "us"}.get(m.group(2), m.group(2)) or unit
    return value.scaleb(round(math.log10(TIME_UNITS[given])))


def stamps_of(cells, unit: str, seconds: np.ndarray) -> Decimals:
    """A time column's text as exact decimals (``seconds``, its floats,
    stand in for a cell that is no plain decimal)."""
    return decimals_of(cells, unit, fallback=seconds / TIME_UNITS[unit])


def associate_exact(reference: Decimals, rows: Decimals, tolerance: Decimal,
                    offset: str | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(reference indices, row indices) paired by time: ``tolerance`` exact
    seconds, ``offset`` (decimal text of seconds) added to the rows' times."""
    moved = offset is not None and Decimal(offset) != 0
    (ref_ticks, row_ticks), k = common_ticks(reference, rows, also=decimal_exponent(offset) if moved else None)
    shift = int(Decimal(offset).scaleb(-k).to_integral_value()) if moved else 0
    within = int(tolerance.scaleb(-k).to_integral_value(ROUND_FLOOR))  # |Δ| ≤ TOL on integers: floor of TOL
    return pairs.associate(ref_ticks, row_ticks, within, shift)
