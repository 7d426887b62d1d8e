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


MATRIX_NAMES = tuple(f"r{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3))
AXIS_ANGLE_NAMES = ("ax", "ay", "az", "angle")
ROTVEC_NAMES = ("rx", "ry", "rz")
#: Names of a keyframe's time, in the order they are looked for.
TIME_NAMES = ("time", "t", "timestamp", "stamp", "%time")
_EULER_NAME = re.compile(r"^[XYZxyz][123]$")
#: Names quatcli writes or knows beside the rotations: a line holding one is a header.
OTHER_NAMES = frozenset(("yaw", "pitch", "roll", "input", "seq", "angle1", "angle2", "angle3", "tx", "ty", "tz"))


def split_unit(name: str) -> tuple[str, str | None]:
    """A column name without its unit suffix (case kept), and the unit in
    lower case.

    >>> split_unit("Z1[rad]"), split_unit(" angle (deg) "), split_unit("qw")
    (('Z1', 'rad'), ('angle', 'deg'), ('qw', None))
    """
    text = name.strip().strip('"').strip()
    m = _UNIT.match(text)
    if m and m.group(1):
        return m.group(1), m.group(2).lower() or None
    return text, None


def key(name: str) -> str:
    """The name as matching sees it: lower case, unit dropped."""
    return split_unit(name)[0].lower()


def is_known(name: str) -> bool:
    """A name quatcli writes or maps without flags (SPEC §4, §5).

    >>> is_known("QW"), is_known("Z1[rad]"), is_known("timestamp"), is_known("a1")
    (True, True, True, False)
    """
    k = key(name)
    return (any(k in group for group in QUAT_NAMES) or k in MATRIX_NAMES or k in AXIS_ANGLE_NAMES
            or k in ROTVEC_NAMES or k in TIME_NAMES or k in OTHER_NAMES
            or bool(_EULER_NAME.match(split_unit(name)[0])))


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
