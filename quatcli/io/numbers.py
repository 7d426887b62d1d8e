"""Numbers as text, vectorised (SPEC §5): 9 decimals with trailing zeros
stripped, never ``-0``, exponent form from 1e16, the shortest round-trip
form for ``--precision exact`` and for times; spelled into fixed-width byte
slots by numpy so that a million rows never pass through Python one number
at a time."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from ..core.quaternion import FloatArray


ZERO = np.uint8(0)  # a byte no output contains: marks the slots a number leaves empty


# Each two-digit remainder's tens and ones digit as ASCII: numbers are spelled
# two digits per division, and np.take on a flat table is far faster than 2-D
# fancy indexing.
_TENS = np.array([48 + i // 10 for i in range(100)], dtype=np.uint8)
_ONES = np.array([48 + i % 10 for i in range(100)], dtype=np.uint8)


_ZERO_DIGIT = np.uint8(ord("0"))


def number_bytes(values: FloatArray, precision: int, *, spare: int = 0) -> NDArray[np.uint8] | None:
    """:func:`number_rows` turned: an (m, W + spare) array, a number a row."""
    rows = number_rows(values, precision, spare=spare)
    return None if rows is None else rows.T.copy()


def number_rows(values: FloatArray, precision: int, *, spare: int = 0) -> NDArray[np.uint8] | None:
    """Numbers (m,) as fixed-width ASCII slots, vectorised, transposed: a (W +
    spare, m) uint8 array whose column i's non-zero bytes, in order, spell
    number i (the ``spare`` rows at the end are left 0 for the caller). ``None`` when
    some value is too large for the integer path (|x|·10^precision ≥ 2^53)
    or not finite; callers then format the values one by one.

    Rounds half to even at the last decimal, strips trailing zeros and the
    point, and never writes ``-0``. Work is column by column over 1-D
    arrays: numpy's reductions along a short axis are ten times slower.
    """
    v = np.asarray(values, dtype=np.float64).reshape(-1)
    with np.errstate(over="ignore", invalid="ignore"):  # too large: the check below sends it elsewhere
        product = v * 10.0**precision
    scaled = np.round(product)
    largest = float(np.max(np.abs(scaled), initial=0.0))
    if not largest < 2.0**53:  # also NaN
        return None
    # The product is off by up to half an ulp, which can move a value across
    # a rounding tie: those few cells are rounded exactly, as format() does.
    # One bound for the block picks the candidates (a cheap pass), the exact
    # per-value bound then the cells.
    candidates = np.flatnonzero(np.abs(product - scaled) >= 0.5 - (largest + 1.0) * 2.0**-52)
    near_tie = candidates[np.abs(np.abs(product[candidates] - scaled[candidates]) - 0.5)
                          <= np.abs(product[candidates]) * 2.0**-52]
    if near_tie.size:
        from fractions import Fraction  # rarely needed: kept off start-up

        for i in near_tie:
            scaled[i] = round(Fraction(float(v[i])) * 10**precision)
    magnitude = np.abs(scaled).astype(np.int64)
    whole = magnitude // 10**precision
    width = max(1, len(str(int(whole.max(initial=0)))))
    total = width + precision
    n = len(v)
    # Built transposed, one contiguous row per digit place, and turned once at
    # the end: numpy's passes over a column of an (n, W) array are strided,
    # and cost three times as much.
    digits = np.empty((total + (total & 1), n), dtype=np.uint8)
    rest, pair = magnitude, np.empty(n, dtype=np.int64)
    for k in range((total + 1) // 2 - 1, -1, -1):
        # Floor division by a constant is numpy's fast integer path; divmod
        # and % are not (five times slower): the remainder is multiplied back.
        higher = rest // 100
        np.subtract(rest, higher * 100, out=pair)
        np.take(_TENS, pair, out=digits[2 * k])
        np.take(_ONES, pair, out=digits[2 * k + 1])
        rest = higher
    digits = digits[total & 1:]

    out = np.zeros((total + 2 + spare, n), dtype=np.uint8)
    np.multiply(scaled < 0, np.uint8(ord("-")), out=out[0])  # rounding first: −4e-10 gives 0, not −0
    # The whole part from its first significant digit (a lone 0 stays).
    for j in range(width - 1):
        np.multiply(digits[j], whole >= 10 ** (width - 1 - j), out=out[1 + j])
    out[width] = digits[width - 1]
    # The fraction up to its last non-zero digit, and the point only before one.
    later_nonzero = np.zeros(n, dtype=bool)
    for j in range(total - 1, width - 1, -1):
        later_nonzero |= digits[j] != _ZERO_DIGIT
        np.multiply(digits[j], later_nonzero, out=out[2 + j])
    if precision:
        np.multiply(later_nonzero, np.uint8(ord(".")), out=out[1 + width])
    return out


#: From this magnitude on, numbers are written in exponent form
#: (``6.378137e+21``): their decimals are all zeros, their digits noise.
EXPONENT_FROM = 1e16


def _one_number(v: float, precision: int | None) -> str:
    if precision is None or abs(v) >= EXPONENT_FROM:
        # repr is the shortest round-trip form (exponent form from 1e16);
        # + 0.0 turns −0.0 into 0.0.
        return _strip_point_zero(repr(v + 0.0))
    return _strip(format(v, f".{precision}f"))


def format_numbers(values: FloatArray, precision: int | None) -> list[list[str]]:
    """Numbers as text: ``precision`` decimals with trailing zeros stripped
    (``None`` means the shortest string that round-trips the float64), never
    ``-0``, never ``1e-17`` noise, never hundreds of digits: magnitudes from
    :data:`EXPONENT_FROM` on are written in exponent form.

    >>> format_numbers(np.array([[0.70710678118654757, -1e-17, 90.0, 1.5e-12, -2.5]]), 9)
    [['0.707106781', '0', '90', '0', '-2.5']]
    >>> format_numbers(np.array([[0.1, -0.0, 90.0, 6.378137e21]]), None)
    [['0.1', '0', '90', '6.378137e+21']]
    >>> format_numbers(np.array([[1e300, -1.5e16, 9999999.5]]), 9)
    [['1e+300', '-1.5e+16', '9999999.5']]
    """
    values = np.asarray(values, dtype=np.float64).reshape(len(values), -1)
    slots = number_slots(values, precision)
    if slots is None:
        if precision is not None and np.ndim(precision):
            precision = None  # per-value decimals that do not fit: shortest form, which they were
        return [[_one_number(v, precision) for v in row] for row in values.tolist()]
    n, k = values.shape
    texts = [bytes(cell[cell != ZERO]).decode("ascii") for cell in slots]
    return [texts[i * k:(i + 1) * k] for i in range(n)]


def spelled_slots(values: FloatArray, precision, *, spare: int = 0) -> NDArray[np.uint8]:
    """Byte slots like :func:`slots`, always: the vectorised spelling where
    it can, else each number spelled by Python (shortest round-trip times,
    exponent-form magnitudes) and packed into slots, so that one such
    column costs a call per number of its own and not of the whole row."""
    slots = number_slots(values, precision, spare=spare)
    if slots is not None:
        return slots
    if precision is not None and np.ndim(precision):
        precision = None  # as in format_numbers: the shortest form
    flat = np.asarray(values, dtype=np.float64).reshape(-1)
    if precision is None and len(flat):
        # repr is the shortest round-trip form, in exponent form from 1e16 as
        # _one_number writes it; numpy packs the strings into NUL-padded slots.
        packed = np.array(list(map(repr, (flat + 0.0).tolist())), dtype="S")
        slots = packed.view(np.uint8).reshape(len(flat), -1)
        length = np.count_nonzero(slots, axis=1)
        rows = np.arange(len(flat))
        point_zero = (length >= 2) & (slots[rows, length - 1] == ord("0")) & (slots[rows, length - 2] == ord("."))
        slots = slots.copy()
        slots[point_zero, length[point_zero] - 1] = 0
        slots[point_zero, length[point_zero] - 2] = 0
        return np.concatenate((slots, np.zeros((len(flat), spare), dtype=np.uint8)), axis=1) if spare else slots
    texts = [_one_number(x, precision).encode("ascii") for x in flat.tolist()]
    width = max((len(t) for t in texts), default=1) + spare
    packed = b"".join(t.ljust(width, b"\0") for t in texts)
    return np.frombuffer(packed, dtype=np.uint8).reshape(-1, width).copy()


def time_decimals(values: FloatArray) -> NDArray[np.int64] | None:
    """For each value, the fewest decimals (at most 9) with which it is
    written in its shortest round-trip form, or None when some value needs
    more (then :func:`format_numbers` with precision None writes them all).
    Times that quatcli generates are written this way, whatever --precision
    says (SPEC §5): ``1700000000.05``, never ``1700000000.049999952``.

    >>> time_decimals(np.array([0.0, 0.25, 1700000000.05])).tolist(), time_decimals(np.array([0.1 + 0.2]))
    ([0, 2, 2], None)
    """
    v = np.asarray(values, dtype=np.float64).reshape(-1)
    if not np.isfinite(v).all():
        return None
    decimals = np.full(len(v), -1, dtype=np.int64)
    for d in range(10):
        scale = 10.0**d
        whole = np.round(v * scale)
        if not np.all(np.abs(whole) < 2.0**53):
            return None
        # k / 10^d (correctly rounded, as a parser reads "k·10⁻ᵈ") is v:
        # the d-decimal text is a round trip.
        decimals[(decimals < 0) & (whole / scale == v)] = d
        if np.all(decimals >= 0):
            return decimals
    return None


def number_slots(values: FloatArray, precision, *, spare: int = 0) -> NDArray[np.uint8] | None:
    """:func:`number_bytes` with one precision, or with one per value (an
    array): each group of equal precision is spelled on its own, and the
    narrower slots are padded with the empty byte, which output drops."""
    if precision is None:
        return None
    if np.ndim(precision) == 0:
        return number_bytes(values, int(precision), spare=spare)
    v = np.asarray(values, dtype=np.float64).reshape(-1)
    groups = {int(d): np.flatnonzero(precision == d) for d in np.unique(precision)}
    spelled = {d: number_bytes(v[rows], d, spare=spare) for d, rows in groups.items()}
    if any(slots is None for slots in spelled.values()):
        return None
    out = np.zeros((len(v), max(slots.shape[1] for slots in spelled.values())), dtype=np.uint8)
    for d, rows in groups.items():
        width = spelled[d].shape[1]
        out[rows, :width - spare] = spelled[d][:, :width - spare]
    return out


def format_lines(values: FloatArray, precision: int | None, delimiter: str,
                 groups: Sequence[tuple[int, int | None]] | None = None) -> bytes:
    """Rows of numbers (N, k) as delimited text lines, without one Python
    call per number when the precision is a number of decimals: this is the
    path a million-row stream takes. ``groups`` gives (columns, precision)
    for consecutive column groups that differ in precision.

    >>> format_lines(np.array([[1.0, -0.5], [0.25, 1e-12]]), 9, ",")
    b'1,-0.5\\n0.25,0\\n'
    >>> format_lines(np.array([[0.5, 1 / 3]]), 3, ",", groups=[(1, None), (1, 3)])
    b'0.5,0.333\\n'
    """
    values = np.asarray(values, dtype=np.float64)
    n, k = values.shape
    if n == 0:
        return b""
    groups = list(groups or [(k, precision)])
    # Every cell's slot as rows of one (bytes, n) array, turned into lines
    # once at the end: a column spelled by number_rows goes in as it is.
    parts, start = [], 0
    for width, decimals in groups:
        parts += delimited_cells(values[:, start:start + width], decimals, ord(delimiter))
        start += width
    rows = np.concatenate(parts, axis=0) if len(parts) > 1 else parts[0]
    rows[-1] = ord("\n")  # the last delimiter of each row ends it
    flat = rows.T.reshape(-1)
    return flat[flat != ZERO].tobytes()


def delimited_cells(values: FloatArray, precision, separator: int) -> list[NDArray[np.uint8]]:
    """Numbers (n, k) spelled as the cells of text lines, transposed: byte
    rows (W + 1, n) whose last row is ``separator``, one array a column
    where :func:`number_rows` spells them (one decimals for all), else one
    for the whole block (:func:`spelled_slots`: per-value decimals, the
    shortest form). Concatenated along axis 0 (or, turned, along axis 1 of
    (n, …) rows), their non-zero bytes are the lines."""
    n, k = values.shape
    if precision is not None and np.ndim(precision) == 0:
        columns = [number_rows(values[:, j], int(precision), spare=1) for j in range(k)]
        if all(c is not None for c in columns):
            for column in columns:
                column[-1] = separator
            return columns
    slots = spelled_slots(values, precision, spare=1)
    cells = slots.reshape(n, k, -1)
    cells[:, :, -1] = separator
    return [slots.reshape(n, -1).T]


def _strip_point_zero(text: str) -> str:
    return text[:-2] if text.endswith(".0") else text


def _strip(text: str) -> str:
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    return "0" if text == "-0" else text


def right_justified(slots: NDArray[np.uint8]) -> NDArray[np.uint8]:
    """Byte slots (n, W) whose non-empty bytes spell one cell each, moved to
    the right end of their slot in order, blanks in front; columns blank in
    every row are dropped."""
    order = np.argsort(slots != ZERO, axis=1, kind="stable")
    packed = np.take_along_axis(slots, order, axis=1)
    used = np.flatnonzero((packed != ZERO).any(axis=0))
    packed = packed[:, used[0]:] if used.size else packed[:, :0]
    return np.where(packed == ZERO, np.uint8(ord(" ")), packed)


def integer_slots(values: NDArray[np.int64]) -> NDArray[np.uint8]:
    """Integers (m,) spelled exactly, vectorised: an (m, W) uint8 array,
    each row's digits left-aligned and padded with 0. For stamps that no
    float holds exactly (ns since 1970: 1403715273262142976).

    >>> bytes(integer_slots(np.array([1403715273262142976, -5, 0]))[0]).rstrip(b"\\0")
    b'1403715273262142976'
    """
    values = np.asarray(values, dtype=np.int64)
    negative = values < 0
    magnitude = np.abs(values).astype(np.uint64)
    digits = np.zeros((len(values), 20), dtype=np.uint8)
    rest = magnitude.copy()
    for j in range(19, -1, -1):  # least significant digit last
        digits[:, j] = (rest % 10).astype(np.uint8) + 48
        rest //= 10
    first = np.argmax(digits != 48, axis=1)
    width = np.where(magnitude > 0, 20 - first, 1)
    count = width + negative
    out = np.zeros((len(values), int(count.max(initial=1))), dtype=np.uint8)
    index = np.arange(out.shape[1])
    start = 20 - width
    source = start[:, None] + index[None, :] - negative[:, None]
    take = (index[None, :] >= negative[:, None]) & (index[None, :] < count[:, None])
    out[take] = digits[np.nonzero(take)[0], source[take]]
    out[negative, 0] = ord("-")
    return out
