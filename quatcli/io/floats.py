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
_PAD = np.zeros(_MAX_DIGITS, dtype=np.uint8)
#: _KEEP[v]: the top v bytes of a little-endian word (the last v digits read).
_KEEP = np.array([((1 << 64) - 1) ^ ((1 << (8 * (8 - v))) - 1) for v in range(9)], dtype=_U64)
_KEPT_ZEROS = _KEEP & _U64(0x3030303030303030)
_LOW32 = _U64(0xFFFFFFFF)
_POW10 = np.array([10**k for k in range(20)], dtype=_U64)


@lru_cache(maxsize=1)
def _powers_of_five() -> tuple[NDArray[np.uint64], NDArray[np.uint64]]:
    """5^q for q in [-342, 308] as 128-bit (high, low) words, normalised so
    the top bit is set: fast_float's script/table_generation.py, verbatim in
    arithmetic (truncated for q >= 0, rounded up for q < 0)."""
    high, low = [], []
    for q in range(_Q_MIN, _Q_MAX + 1):
        if q < 0:
            power5 = 5 ** -q
            z = power5.bit_length()  # the least z with 2^z > 5^-q: no power of 5 is one of 2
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


def _run_values(padded: NDArray[np.uint8], end: np.ndarray, length: np.ndarray) -> NDArray[np.uint64] | None:
    """The number each run of digits ``padded[end - length:end]`` spells
    (runs of all digits, at most 24 long), or None when one would not fit
    in 64 bits. ``padded`` has 24 bytes before the text, so no word read
    here starts before it."""
    view = np.ndarray((len(padded) - 7,), dtype="<u8", buffer=padded, strides=(1,))
    value = np.zeros(len(end), dtype=_U64)
    longest = int(length.max(initial=0))
    for word in range((longest + 7) // 8):
        kept = np.clip(length - 8 * word, 0, 8)
        # Bytes before the run are masked off before the '0's are taken away: no borrow.
        digits = _eight_digits((view[end - 8 * (word + 1)] & _KEEP[kept]) - _KEPT_ZEROS[kept])
        if word == 2 and digits.max() > 1843:  # 1844·10^16 passes 2^64
            return None
        value += digits * _U64(10 ** (8 * word))
    return value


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
    # Every byte that is no digit, in order: field i's are the n_others[i] from first_other[i].
    others = np.flatnonzero(~is_digit)
    if not len(others):
        others = np.zeros(1, dtype=np.int64)
    first_other = starts - digits_before[starts]
    n_others = (ends - starts) - (digits_before[ends] - digits_before[starts])
    if n_others.max() > 4:
        return None

    # Walk [sign] [.] [e [sign]]: each step takes the field's next non-digit if it is the one due.
    taken = np.zeros(m, dtype=np.int64)
    last = len(others) - 1

    def next_other() -> tuple[np.ndarray, np.ndarray]:
        at = others[np.minimum(first_other + taken, last)]
        return at, np.where(taken < n_others, codes[at], np.uint8(0))

    at, char = next_other()
    signed = ((char == 43) | (char == 45)) & (at == starts)
    negative = signed & (char == 45)
    taken += signed
    dot_at, char = next_other()
    has_dot = char == 46
    taken += has_dot
    exp_at, char = next_other()
    has_exp = (char | np.uint8(0x20)) == 101
    taken += has_exp
    at, char = next_other()
    exp_signed = has_exp & ((char == 43) | (char == 45)) & (at == exp_at + 1)
    taken += exp_signed
    if not np.array_equal(taken, n_others):
        return None  # a non-digit out of place: a space, a second point, a letter

    significand_end = np.where(has_exp, exp_at, ends)
    whole_end = np.where(has_dot, dot_at, significand_end)
    whole_length = whole_end - starts - signed
    fraction_length = np.where(has_dot, significand_end - dot_at - 1, 0)
    if whole_length.max() > _MAX_DIGITS or fraction_length.max() > _MAX_DIGITS:
        return None
    n_digits = whole_length + fraction_length
    if n_digits.min() < 1:
        return None
    padded = np.concatenate((_PAD, codes, _PAD[:8]))
    whole = _run_values(padded, whole_end + len(_PAD), whole_length)
    fraction = _run_values(padded, significand_end + len(_PAD), fraction_length)
    if whole is None or fraction is None:
        return None
    if np.any((n_digits > 19) & (whole != 0)):
        return None  # the significand itself would not fit in 64 bits
    w = whole * _POW10[np.minimum(fraction_length, 19)] + fraction

    q = -fraction_length
    if has_exp.any():
        rows = np.flatnonzero(has_exp)
        exp_length = ends[rows] - exp_at[rows] - 1 - exp_signed[rows]
        if exp_length.min() < 1 or exp_length.max() > 4:
            return None
        exponent = _run_values(padded, ends[rows] + len(_PAD), exp_length).astype(np.int64)
        q[rows] += np.where(codes[exp_at[rows] + 1] == 45, -exponent, exponent)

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
