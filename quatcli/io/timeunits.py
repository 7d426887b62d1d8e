"""Time units: their names, and what integer stamps' size says of them
(SPEC §11, §18)."""

from __future__ import annotations

import re

from .lines import StreamError

TIME_UNITS = {"s": 1.0, "ms": 1e-3, "us": 1e-6, "ns": 1e-9}
_UNIT_WORDS = {"s": "s", "sec": "s", "secs": "s", "seconds": "s", "second": "s", "ms": "ms", "msec": "ms",
               "us": "us", "usec": "us", "µs": "us", "μs": "us", "ns": "ns", "nsec": "ns"}


def unit_of_values(text: str) -> str | None:
    """The unit integer stamps imply: ns since 1970 above 1e17, µs above
    1e14, ms above 1e11 (SPEC §11)."""
    t = text.strip()
    if not re.fullmatch(r"[+-]?\d+", t):
        return None
    v = abs(int(t))
    return "ns" if v > 1e17 else "us" if v > 1e14 else "ms" if v > 1e11 else None


#: Unix times of 2000-01-01 and 2100-01-01, in seconds: where stamps read by their size must fall.
UNIX_SPAN = (946684800, 4102444800)


def unix_year(text: str, unit: str) -> float:
    """The year an integer stamp falls in, read in ``unit`` since 1970."""
    return 1970 + int(text.strip()) * TIME_UNITS[unit] / 31556952


def plausible_unit(text: str) -> str | None:
    """:func:`unit_of_values`, where the stamp then falls between 2000 and
    2100 as a Unix time (SPEC §18); None otherwise (a boot clock, XrTime)."""
    unit = unit_of_values(text)
    if unit is None or not UNIX_SPAN[0] <= int(text.strip()) * TIME_UNITS[unit] < UNIX_SPAN[1]:
        return None
    return unit


def check_time_unit(text: str | None) -> str | None:
    """--time-unit's value: s, ms, us (µs) or ns."""
    if text is None:
        return None
    unit = _UNIT_WORDS.get(text.strip().lower())
    if unit is None:
        raise StreamError(f"--time-unit takes s, ms, us or ns, given {text!r}", usage=True)
    return unit
