"""Decimal text to float64 for many fields at once, correctly rounded.

numpy's parser (``loadtxt``) reads about 2.5 million numbers a second on
one core and is most of a long stream's cost. This module reads the plain
decimals a log is made of (``-0.19154726415914522``, ``1305031102.1753``,
``1e-05``) with whole-array operations: the digits are packed eight at a
time from the bytes (Lemire's SWAR trick), and the significand ``w`` and
decimal exponent ``q`` are turned into the nearest double by the
Eisel-Lemire algorithm, a port of fast_float's ``compute_float``
(github.com/fastfloat/fast_float, MIT; D. Lemire, "Number Parsing at a
Gigabyte per Second", 2021; N. Mushtak and D. Lemire, "Fast Number Parsing
Without Fallback", 2023, which proves the 128-bit product always enough).
The result is the correctly rounded double, the one ``float(text)`` gives.

Anything else - ``nan``, ``inf``, spaces inside a field, more than 24
significand digits, a result that is subnormal or overflows - makes
:func:`parse_fields` answer None, and the caller reads the block with
numpy's parser as before: this is only a faster road to the same values.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from numpy.typing import NDArray

from ..core.quaternion import FloatArray

_U64 = np.uint64
#: w·10^q with q outside this range is 0 or infinity for any 64-bit w
#: (fast_float's smallest/largest_power_of_ten for binary64).
_Q_MIN, _Q_MAX = -342, 308
#: Up to three words of eight digits make a significand; more is left to numpy.
_MAX_DIGITS = 24
_ZERO_DIGITS = np.full(_MAX_DIGITS, ord("0"), dtype=np.uint8)
_ASCII_ZEROS = _U64(0x3030303030303030)
#: _KEEP[v]: the top v bytes of a little-endian word (the last v digits read).
_KEEP = np.array([((1 << 64) - 1) ^ ((1 << (8 * (8 - v))) - 1) for v in range(9)], dtype=_U64)
_LOW32 = _U64(0xFFFFFFFF)


@lru_cache(maxsize=1)
def _powers_of_five() -> tuple[NDArray[np.uint64], NDArray[np.uint64]]:
    """5^q for q in [-342, 308] as 128-bit (high, low) words, normalised so
    the top bit is set: fast_float's script/table_generation.py, verbatim in
    arithmetic (truncated for q >= 0, rounded up for q < 0)."""
    high, low = [], []
    for q in range(_Q_MIN, _Q_MAX + 1):
        if q < 0:
            power5 = 5 ** -q
            z = power5.bit_length() if power5 & (power5 - 1) else power5.bit_length() - 1
            c = 2 ** (z + 127 if q >= -27 else 2 * z + 128) // power5 + 1
            c >>= max(0, c.bit_length() - 128)
        else:
            power5 = 5 ** q
            shift = 128 - power5.bit_length()
            c = power5 << shift if shift >= 0 else power5 >> -shift
        high.append(c >> 64)
        low.append(c & ((1 << 64) - 1))
    return np.array(high, dtype=_U64), np.array(low, dtype=_U64)


def _full_multiply(a: NDArray[np.uint64], b: NDArray[np.uint64]) -> tuple[NDArray[np.uint64], NDArray[np.uint64]]:
    """The 128-bit products a·b as (high, low) 64-bit words, from 32-bit halves."""
    a_lo, a_hi = a & _LOW32, a >> _U64(32)
    b_lo, b_hi = b & _LOW32, b >> _U64(32)
    lo_lo = a_lo * b_lo
    hi_lo = a_hi * b_lo
    lo_hi = a_lo * b_hi
    middle = (lo_lo >> _U64(32)) + (hi_lo & _LOW32) + (lo_hi & _LOW32)
    high = a_hi * b_hi + (hi_lo >> _U64(32)) + (lo_hi >> _U64(32)) + (middle >> _U64(32))
    low = (middle << _U64(32)) | (lo_lo & _LOW32)
    return high, low


def _eight_digits(words: NDArray[np.uint64]) -> NDArray[np.uint64]:
    """Each word's eight bytes (digit values 0-9, the first in the low
    byte) as one number below 10^8: Lemire's parse_eight_digits_unrolled."""
    words = (words * _U64(2561)) >> _U64(8)
    words = ((words & _U64(0x00FF00FF00FF00FF)) * _U64(6553601)) >> _U64(16)
    return (((words & _U64(0x0000FFFF0000FFFF)) * _U64(42949672960001)) >> _U64(32)) & _LOW32


def _digits_before(stream: NDArray[np.uint8], end: np.ndarray, count: np.ndarray, word: int) -> NDArray[np.uint64]:
    """The value of digits [end - 8·(word+1), end - 8·word) of the digit
    stream, only the last ``count - 8·word`` of them kept (0 when none)."""
    view = np.ndarray((len(stream) - 7,), dtype="<u8", buffer=stream, strides=(1,))
    words = view[end - 8 * (word + 1)] - _ASCII_ZEROS  # every byte of the stream is a digit: no borrow
    kept = np.clip(count - 8 * word, 0, 8)
    return _eight_digits(words & _KEEP[kept])


def _fields_holding(positions: np.ndarray, starts: np.ndarray, ends: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(field index, position) of each position that falls inside a field."""
    field = np.searchsorted(starts, positions, side="right") - 1
    inside = field >= 0
    inside[inside] = positions[inside] < ends[field[inside]]
    return field[inside], positions[inside]


def _one_per_field(positions: np.ndarray, starts: np.ndarray, ends: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """(whether each field holds the character, its position or -1), or
    None when a field holds it twice."""
    field, where = _fields_holding(positions, starts, ends)
    at = np.full(len(starts), -1, dtype=np.int64)
    if len(field) and np.any(np.diff(field) == 0):
        return None
    at[field] = where
    return at >= 0, at


def parse_fields(codes: NDArray[np.uint8], starts: np.ndarray, ends: np.ndarray) -> FloatArray | None:
    """The numbers in ``codes[starts[i]:ends[i]]``, fields in increasing,
    non-overlapping order, as the correctly rounded float64 values, or None
    unless every field is a plain decimal ``[+-]digits[.digits][(e|E)[+-]digits]``
    (either side of the point may be empty, not both) whose value is a
    normal double or zero."""
    m = len(starts)
    if m == 0:
        return np.zeros(0)
    starts = starts.astype(np.int64, copy=False)
    ends = ends.astype(np.int64, copy=False)
    if np.any(ends <= starts):
        return None
    is_digit = (codes - np.uint8(48)) < 10
    # digits_before[p]: the digits in codes[:p]; int32, since a wider sum costs several times more.
    digits_before = np.zeros(len(codes) + 1, dtype=np.int32)
    np.cumsum(is_digit.view(np.uint8), dtype=np.int32, out=digits_before[1:])

    first = codes[starts]
    negative = first == 45
    signed = negative | (first == 43)
    dots = _one_per_field(np.flatnonzero(codes == 46), starts, ends)
    exps = _one_per_field(np.flatnonzero((codes | np.uint8(0x20)) == 101), starts, ends)
    if dots is None or exps is None:
        return None
    has_dot, dot_at = dots
    has_exp, exp_at = exps
    exp_signed = np.zeros(m, dtype=bool)
    after_exp = np.minimum(exp_at + 1, len(codes) - 1)  # a field's last byte may end the buffer
    if has_exp.any():
        exp_signed[has_exp] = np.isin(codes[after_exp[has_exp]], (43, 45)) & (after_exp[has_exp] < ends[has_exp])
        if np.any(has_dot & has_exp & (dot_at > exp_at)):
            return None
    # Every byte that is no digit must be the sign, the point, the e or the exponent's sign.
    others = (ends - starts) - (digits_before[ends] - digits_before[starts])
    if not np.array_equal(others, signed.astype(np.int64) + has_dot + has_exp + exp_signed):
        return None

    significand_end = np.where(has_exp, exp_at, ends)
    digit_end = digits_before[significand_end]  # in the stream of digits alone
    n_digits = digit_end - digits_before[starts]
    if n_digits.min() < 1 or n_digits.max() > _MAX_DIGITS:
        return None
    stream = np.concatenate((_ZERO_DIGITS, codes[is_digit]))
    end = digit_end + _MAX_DIGITS
    top = _digits_before(stream, end, n_digits, 2)
    if top.max() > 1843:  # w would not fit in 64 bits
        return None
    w = top * _U64(10**16) + _digits_before(stream, end, n_digits, 1) * _U64(10**8) + _digits_before(stream, end, n_digits, 0)

    q = -np.where(has_dot, digit_end - digits_before[np.maximum(dot_at, 0)], 0)
    if has_exp.any():
        rows = np.flatnonzero(has_exp)
        exp_end = digits_before[ends[rows]]
        exp_digits = exp_end - digits_before[exp_at[rows]]
        if exp_digits.min() < 1 or exp_digits.max() > 4:
            return None
        exponent = _digits_before(stream, exp_end + _MAX_DIGITS, exp_digits, 0).astype(np.int64)
        q[rows] += np.where(codes[after_exp[rows]] == 45, -exponent, exponent)

    nonzero = w != 0
    bits = np.zeros(m, dtype=_U64)
    if nonzero.any():
        if not nonzero.all():
            w, q = w[nonzero], q[nonzero]
        if q.min() < _Q_MIN or q.max() > _Q_MAX:
            return None
        value_bits = _eisel_lemire(w, q)
        if value_bits is None:
            return None
        bits[nonzero] = value_bits
    bits |= negative.astype(_U64) << _U64(63)
    return bits.view(np.float64)


def _bit_length(w: NDArray[np.uint64]) -> NDArray[np.int64]:
    """Bits in each (nonzero) w: from the double's exponent, less one where
    rounding to 53 bits carried into the next power of two."""
    length = np.frexp(w.astype(np.float64))[1].astype(np.int64)
    return length - ((w >> (length - 1).astype(_U64)) == 0)


def _eisel_lemire(w: NDArray[np.uint64], q: NDArray[np.int64]) -> NDArray[np.uint64] | None:
    """The bits of the double nearest w·10^q (w > 0, q in range), or None
    when any is subnormal or infinite: fast_float's compute_float for
    binary64, branch for branch, over arrays."""
    high5, low5 = _powers_of_five()
    leading = 64 - _bit_length(w)
    w = w << leading.astype(_U64)
    index = q - _Q_MIN
    high, low = _full_multiply(w, high5[index])
    # When the top 55 bits may still change, the next 64 bits of 5^q decide.
    unsure = (high & _U64(0x1FF)) == _U64(0x1FF)
    if unsure.any():
        second_high, _ = _full_multiply(w[unsure], low5[index[unsure]])
        summed = low[unsure] + second_high
        high[unsure] += (second_high > summed).astype(_U64)
        low[unsure] = summed
    upper = (high >> _U64(63)).astype(np.int64)
    shift = (upper + 9).astype(_U64)
    mantissa = high >> shift
    power2 = ((217706 * q) >> 16) + 63 + upper - leading + 1023
    if power2.min() <= 0:
        return None
    # Exactly halfway (only possible for small q): round to even, down.
    halfway = (low <= _U64(1)) & (q >= -4) & (q <= 23) & ((mantissa & _U64(3)) == _U64(1))
    halfway &= (mantissa << shift) == high
    mantissa &= ~halfway.astype(_U64)
    mantissa = (mantissa + (mantissa & _U64(1))) >> _U64(1)
    carried = mantissa >= _U64(1 << 53)
    mantissa[carried] = _U64(1 << 52)
    power2 += carried
    if power2.max() >= 0x7FF:
        return None
    return (power2.astype(_U64) << _U64(52)) | (mantissa & _U64((1 << 52) - 1))
