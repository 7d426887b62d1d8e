"""Which columns are times by their names (SPEC §4, §11, §18): ``t``,
``time``, ``timestamp``, ``stamp``, ``%time``, names with a unit
(``TimeUS``, ``t_ns``), a message's header stamp under any prefix
(``field.transforms0.header.stamp``), and ROS 2's split stamps
(``…stamp.sec`` + ``…stamp.nanosec``: one time, exact integer ns)."""

from __future__ import annotations

import re

from ..core import names as _names
from .lines import is_number
from .timeunits import _UNIT_WORDS

_TIME_NAME = re.compile(r"^(%?time|t|timestamp|stamp|seconds_elapsed|elapsed)(?:_?(s|sec|secs|seconds|ms|msec|us|usec|"
                        r"µs|ns|nsec))?$")
#: builtin_interfaces/Time's fields (ROS 2) and ROS 1's (bagpy, rosbag_pandas): whole seconds, then nanoseconds.
_SPLIT_FIELDS = (("sec", "nanosec"), ("secs", "nsecs"))
_INTEGER = re.compile(r"\s*[+-]?\d+\s*")


def _prefixes(base: str) -> list[tuple[str, str]]:
    """(prefix, rest) for every split of ``base`` after a ``.``, ``_`` or ``/``."""
    return [(base[:j + 1], base[j + 1:]) for j, ch in enumerate(base) if ch in "._/" and j + 1 < len(base)]


def _last_word(prefix: str) -> str:
    words = [w for w in re.split(r"[._/\s]+", prefix.lower()) if w]
    return words[-1] if words else ""


def is_time_name(name: str) -> tuple[bool, str | None]:
    """Whether a name is a time's, and the unit it names (``TimeUS``,
    ``t_ns``, ``time [ns]``, ``Time (Seconds)``); under a message's header
    (``field.header.``, ``transforms0.header.``) its stamp is one."""
    base, unit = _names.split_unit(name)
    low = base.lower()
    for prefix, rest in [("", low)] + [(p, r) for p, r in _prefixes(low) if _last_word(p) == "header"]:
        m = _TIME_NAME.match(rest)
        if m:
            word = _UNIT_WORDS.get(m.group(2) or "") or _UNIT_WORDS.get(unit or "")
            if word is None and rest in ("seconds_elapsed", "elapsed", "time_elapsed"):
                word = "s"  # Sensor Logger's seconds since the recording began
            return True, word
    if low.endswith(("timestamp", "time")) or low.startswith(("timestamp", "time_")):
        return True, _UNIT_WORDS.get(unit or "")
    return False, None


def is_header_stamp(name: str) -> bool:
    """A message's own time (``field.header.stamp``), which comes before a
    bag's record time (``%time``, ``timestamp``) as the rows' time (SPEC §18)."""
    low = _names.split_unit(name)[0].lower()
    return any(_last_word(p) == "header" and r == "stamp" for p, r in _prefixes(low))


def split_stamps(names: list[str], first: list[str]) -> list[tuple[int, int]]:
    """(seconds column, nanoseconds column) of every split stamp:
    ``P.sec`` and ``P.nanosec`` (or ``P.secs``, ``P.nsecs``) under one
    prefix ``P`` whose last word is ``stamp`` or ``time``, both integers in
    the first row; in the order of their seconds column."""
    by: dict[tuple[str, int], dict[str, int]] = {}
    for i, name in enumerate(names):
        low = _names.split_unit(name)[0].lower()
        for prefix, rest in _prefixes(low):
            if _last_word(prefix) in ("stamp", "time"):
                for k, pair in enumerate(_SPLIT_FIELDS):
                    if rest in pair:
                        by.setdefault((prefix, k), {}).setdefault(rest, i)
    out = []
    for (_, k), cols in by.items():
        sec, nsec = _SPLIT_FIELDS[k]
        if sec in cols and nsec in cols and all(
                cols[f] < len(first) and (first[cols[f]] == names[cols[f]] or _INTEGER.fullmatch(first[cols[f]]))
                for f in (sec, nsec)):
            out.append((cols[sec], cols[nsec]))
    return sorted(out)


def time_like(names: list[str], first: list[str], taken) -> list[tuple[int, str | None]]:
    """(column, unit its name says) of every time-named column not in
    ``taken`` whose first value is a number."""
    found = [(i, is_time_name(n)) for i, n in enumerate(names) if i not in taken]
    return [(i, unit) for i, (yes, unit) in found if yes and i < len(first) and is_number(first[i])]
