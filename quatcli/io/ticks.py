"""Times as exact integers, from the digits as written (SPEC §16): the
association of two trajectories compares stamps, and a float of seconds
since 1970 holds them only to ~240 ns, so two candidates 222 ns apart in
their distance to a stamp may swap (evo's V102 against a 100 Hz ground
truth: 203 of 798 pairs). Each stamp becomes an integer count of the finest
unit present in either file's text (10⁻⁹ s for ``1.403715529112143517e+09``
beside EuRoC's ns), read from the bytes, vectorised.
"""

from __future__ import annotations

from decimal import Decimal
import math

import numpy as np
from numpy.typing import NDArray

from .rows import TextSlots
from .schema import TIME_UNITS

IntArray = NDArray[np.int64]

_BLOCK = 1 << 16
#: Stamps are kept below this, so that a difference of two stays an int64.
_LIMIT = 2 ** 62


class Decimals:
    """Stamps as ``mantissa × 10^exponent`` (per stamp, exponent in seconds'
    powers of ten): ``1305031098.6659`` s is 13050310986659 × 10⁻⁴,
    ``1403715524907143168`` ns is 1403715524907143168 × 10⁻⁹."""

    def __init__(self, mantissa: list[int] | NDArray, exponent: NDArray):
        self.mantissa = mantissa  # int64 array, or Python ints when one has more than 18 digits
        self.exponent = np.asarray(exponent, dtype=np.int64)

    @property
    def finest(self) -> int:
        return int(self.exponent.min()) if len(self.exponent) else 0

    def ticks(self, exponent: int) -> IntArray:
        """Each stamp in units of 10^exponent s, exact (finer digits rounded
        half away from zero); an error if one does not fit an int64."""
        shift = self.exponent - exponent
        if isinstance(self.mantissa, np.ndarray) and (shift >= 0).all() and (shift <= 18).all():
            magnitude = np.abs(self.mantissa).astype(np.float64) * 10.0 ** shift
            if (magnitude < _LIMIT / 2).all():
                return self.mantissa * (10 ** shift).astype(np.int64)
        out = []
        for m, s in zip(np.asarray(self.mantissa, dtype=object).tolist(), shift.tolist()):
            value = int(m) * 10 ** s if s >= 0 else _rounded(int(m), 10 ** -s)
            if abs(value) >= _LIMIT:
                raise ValueError(f"a time of {m}e{s + exponent} s is too large to be matched to 1e{exponent} s")
            out.append(value)
        return np.array(out, dtype=np.int64)


def joined_decimals(parts: list[Decimals]) -> Decimals:
    """The stamps of several blocks of one column, one after another: the
    same mantissas and exponents as :func:`decimals_of` finds in the
    column read whole (each cell is read on its own), so that a stream's
    stamps can be read a chunk at a time and its text let go."""
    if not parts:
        return Decimals(np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64))
    wide = any(not isinstance(p.mantissa, np.ndarray) or p.mantissa.dtype == object for p in parts)
    mantissa = np.concatenate([np.asarray(p.mantissa, dtype=object if wide else np.int64) for p in parts])
    return Decimals(mantissa, np.concatenate([p.exponent for p in parts]))


def _rounded(value: int, divisor: int) -> int:
    q, r = divmod(abs(value), divisor)
    q += 2 * r >= divisor
    return q if value >= 0 else -q


def decimals_of(cells, unit: str, fallback: NDArray | None = None) -> Decimals:
    """The stamps of one text column (an (n, W) byte array of a fast-path
    block, or a list of one-field rows), in ``unit`` (s, ms, us, ns) as
    exact decimals. A cell that is no plain decimal (``nan``, a hex float)
    is taken from ``fallback``, its float value, at 10⁻⁹ s."""
    cells = _bytes(cells)
    n, width = cells.shape
    power = round(math.log10(TIME_UNITS[unit]))
    uniform = _uniform(cells, power)
    if uniform is not None:
        return uniform
    # Column by column over the transposed bytes (each a contiguous row of
    # n), a small state machine for every stamp at once. Unsigned: ns since
    # 1970 has 19 digits, past int64 from 9.2e18 on.
    mantissa, exp = np.zeros(n, dtype=np.uint64), np.zeros(n, dtype=np.int64)
    count, decimals, dots, es = (np.zeros(n, dtype=np.int64) for _ in range(4))
    in_exp, seen_dot, negative, e_negative = (np.zeros(n, dtype=bool) for _ in range(4))
    plain = np.ones(n, dtype=bool)
    ten = np.uint64(10)
    for column in cells.T:
        digit = (column >= 48) & (column <= 57)
        value = column.astype(np.int64) - 48
        is_e, is_dot, minus = (column == 101) | (column == 69), column == 46, column == 45
        in_exp |= is_e
        es += is_e
        in_mantissa = digit & ~in_exp
        mantissa = np.where(in_mantissa, mantissa * ten + value.astype(np.uint64), mantissa)
        count += in_mantissa
        decimals += in_mantissa & seen_dot
        seen_dot |= is_dot
        dots += is_dot
        exp = np.where(digit & in_exp, exp * 10 + value, exp)
        negative |= minus & ~in_exp
        e_negative |= minus & in_exp
        plain &= digit | is_e | is_dot | minus | (column == 0) | (column == 32) | (column == 43)
    plain &= (count > 0) & (dots <= 1) & (es <= 1)
    exponent = np.where(e_negative, -exp, exp) - decimals + power
    long = (count > 19) | (mantissa >= np.uint64(2 ** 63))  # past an int64: Python's integers for those
    mantissa = mantissa.astype(np.int64)  # wraps where long: those are read again below
    mantissa = np.where(negative, -mantissa, mantissa)
    if (long | ~plain).any():
        out: list[int] = mantissa.tolist()
        for i in np.flatnonzero(long | ~plain).tolist():
            text = bytes(cells[i][cells[i] != 0]).decode("ascii", "replace").strip()
            try:
                sign, digits, e = Decimal(text).as_tuple()
                if not isinstance(e, int):
                    raise ValueError
                out[i] = int("".join(map(str, digits)) or "0") * (-1 if sign else 1)
                exponent[i] = e + power
            except (ArithmeticError, ValueError):
                if fallback is None or not np.isfinite(fallback[i]):
                    raise ValueError(f"expected a time, found {text!r}") from None
                out[i] = int(round(float(fallback[i]) * TIME_UNITS[unit] * 1e9))
                exponent[i] = -9
        return Decimals(np.array(out, dtype=object) if long.any() else np.array(out, dtype=np.int64), exponent)
    return Decimals(mantissa, exponent)


def _uniform(cells: NDArray[np.uint8], power: int) -> Decimals | None:
    """The common case at a few operations a stamp: every cell as wide as
    the others, digits but for a point in one same place (``%.6f`` stamps
    of one decade, EuRoC's ns), at most 19 digits. None otherwise."""
    n, width = cells.shape
    if n == 0:
        return None
    dots = np.flatnonzero(cells[0] == 46)
    if len(dots) > 1 or width - len(dots) > 19:
        return None
    digits = np.delete(cells, dots, axis=1) if len(dots) else cells
    if not (((digits >= 48) & (digits <= 57)).all() and (len(dots) == 0 or (cells[:, dots[0]] == 46).all())):
        return None
    # Two halves of at most 10 digits, each exact in a float64 product with its places; a block of
    # rows at a time, so the temporaries stay small (a (1e6, 16) uint64 is 128 MB of fresh pages).
    k = digits.shape[1]
    high, low = max(k - 10, 0), min(k, 10)
    place_high = np.array([10.0 ** i for i in range(high - 1, -1, -1)])
    place_low = np.array([10.0 ** i for i in range(low - 1, -1, -1)])
    mantissa = np.empty(n, dtype=np.uint64)
    for first in range(0, n, _BLOCK):
        block = digits[first:first + _BLOCK].astype(np.float64) - 48.0
        part = (block[:, :high] @ place_high).astype(np.uint64) * np.uint64(10 ** low) if high else 0
        mantissa[first:first + _BLOCK] = part + (block[:, high:] @ place_low).astype(np.uint64)
    if (mantissa >= np.uint64(2 ** 63)).any():
        return None
    decimals = width - 1 - int(dots[0]) if len(dots) else 0
    return Decimals(mantissa.astype(np.int64), np.full(n, power - decimals, dtype=np.int64))


def _bytes(cells) -> NDArray[np.uint8]:
    """One column of text as an (n, W) byte array, left-aligned, 0-padded."""
    if isinstance(cells, TextSlots):
        cells = cells.columns[0]
    if isinstance(cells, np.ndarray) and cells.dtype == np.uint8:
        return cells if cells.ndim == 2 and cells.shape[1] else np.zeros((len(cells), 1), dtype=np.uint8)
    texts = [(row[0] if isinstance(row, (list, tuple)) else row).strip().encode() for row in cells]
    width = max((len(t) for t in texts), default=1) or 1
    return np.frombuffer(b"".join(t.ljust(width, b"\0") for t in texts), dtype=np.uint8).reshape(len(texts), width) \
        if texts else np.zeros((0, 1), dtype=np.uint8)


def common_ticks(*columns: Decimals, also: int | None = None) -> tuple[list[IntArray], int]:
    """The stamps of several columns as integers of one unit, 10^k s: the
    finest any of them (or ``also``: an offset's) is written in. Stamps too
    large for an int64 in it (finer than 1 ns since 1970) are counted from
    a common whole second instead (the same origin for all, so differences
    are exact); only a span too long even so coarsens the unit."""
    present = [c for c in columns if len(c.exponent)]
    k = min([c.finest for c in present] + ([also] if also is not None else []), default=0)
    largest = max((float(np.max(np.abs(np.asarray(c.mantissa, dtype=np.float64)) * 10.0 ** (c.exponent - k)))
                   for c in present), default=0.0)
    if largest < _LIMIT / 2:
        return [c.ticks(k) for c in columns], k
    origin = math.floor(min(float(np.min(np.asarray(c.mantissa, dtype=np.float64) * 10.0 ** c.exponent))
                            for c in present))
    # Each try below is a Python loop over every stamp: the units in which
    # the span is over twice the limit by floats (their error is nowhere near
    # a factor of two) cannot hold it and are skipped, so the first try is the
    # finest unit that may (%.18e stamps from 0 tried six, 14 s at 1e6 rows).
    span = max(float(np.max(np.abs(np.asarray(c.mantissa, dtype=np.float64) * 10.0 ** c.exponent - origin)))
               for c in present)
    if span > 0 and math.isfinite(span):
        k = max(k, math.ceil(math.log10(span / (2 * _LIMIT))))
    while True:
        exact = [[int(m) * 10 ** (e - k) - origin * 10 ** -k if e >= k else
                  _rounded(int(m) * 10 ** 0 - origin * 10 ** -e, 10 ** (k - e))
                  for m, e in zip(np.asarray(c.mantissa, dtype=object).tolist(), c.exponent.tolist())]
                 for c in columns]
        if all(abs(v) < _LIMIT for column in exact for v in column):
            return [np.array(column, dtype=np.int64) for column in exact], k
        k += 1  # a span of more than 146 years in 1e-10 s: 1e-9 s, …


def decimal_exponent(text: str) -> int:
    """The power of ten of a decimal's last digit: ``-0.003`` is −3."""
    e = Decimal(text).normalize().as_tuple().exponent
    return int(e) if isinstance(e, int) else 0
