"""Column names, as headers, DataFrames and JSON keys spell them (SPEC §4).

Shared by the core (a DataFrame is read by its names) and the stream reader,
so both follow one rule: names match case-insensitively, and a unit after
the name, past a space or in brackets (``angle [deg]``, ``Z1[rad]``), is
not part of it. This module knows names only: it imports no numpy.
"""

from __future__ import annotations

import re

#: Quaternion column groups, each spelled w, x, y, z in that order.
QUAT_NAMES = (("qw", "qx", "qy", "qz"), ("w", "x", "y", "z"), ("q_w", "q_x", "q_y", "q_z"))
POINT_NAMES = ("x", "y", "z")

_UNIT = re.compile(r"^(.*?)\s*[\[(]\s*([^\])]*?)\s*[\])]\s*$")


def split_unit(name: str) -> tuple[str, str | None]:
    """A column name without its unit suffix, lower case, and the unit.

    >>> split_unit("Z1[rad]"), split_unit(" angle (deg) "), split_unit("qw")
    (('z1', 'rad'), ('angle', 'deg'), ('qw', None))
    """
    text = name.strip().strip('"').strip()
    m = _UNIT.match(text)
    if m and m.group(1):
        return m.group(1).lower(), m.group(2).lower() or None
    return text.lower(), None


def key(name: str) -> str:
    """The name as matching sees it: lower case, unit dropped."""
    return split_unit(name)[0]


def find(names: list[str], wanted: tuple[str, ...]) -> list[int] | None:
    """Indices of ``wanted`` names among ``names`` (in the order of
    ``wanted``), or None unless every one is there."""
    index: dict[str, int] = {}
    for i, n in enumerate(names):
        index.setdefault(key(n), i)
    if all(w in index for w in wanted):
        return [index[w] for w in wanted]
    return None


def quat_columns(names: list[str]) -> list[int] | None:
    """Where a quaternion's w, x, y, z are among ``names``, in that order,
    whatever order the names come in (``x,y,z,w`` is scalar last).

    >>> quat_columns(["time", "x", "y", "z", "w"])
    [4, 1, 2, 3]
    """
    for group in QUAT_NAMES:
        found = find(names, group)
        if found:
            return found
    return None
