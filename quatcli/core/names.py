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
_INDEXED = re.compile(r"^(.*?)\[?(\d)\]?$")
#: A group named so wins over the others (orientation over angular_velocity).
PREFERRED = ("orientation", "rotation", "quat", "q")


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
    if text.endswith("°") and len(text) > 1:  # yaw° or yaw °: the degree sign is the unit
        return text[:-1].rstrip(), "°"
    m = _UNIT.match(text)
    if m and m.group(1) and not m.group(2).isdigit():  # q[0] is an index, not a unit
        return m.group(1), m.group(2).lower() or None
    return text, None


_DEGREE_WORDS = frozenset(("deg", "degree", "degrees", "°"))
_RADIAN_WORDS = frozenset(("rad", "radian", "radians"))


def angle_unit(name: str) -> str | None:
    """"deg" or "rad" where a column's name says its angles' unit: a suffix
    in brackets (``Z1[rad]``, ``angle (deg)``), with other words in it
    (``heading (azimuth °)``), or a bare ``°`` (``yaw°``).

    >>> angle_unit("yaw°"), angle_unit("heading (azimuth °)"), angle_unit("Z1[rad]"), angle_unit("x")
    ('deg', 'deg', 'rad', None)
    """
    _, unit = split_unit(name)
    words = set(re.split(r"[\s,;/]+", (unit or "").replace("°", " ° ").lower()))
    if words & _DEGREE_WORDS:
        return "deg"
    if words & _RADIAN_WORDS:
        return "rad"
    return None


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


class AmbiguousColumns(ValueError):
    """Two groups of columns name a rotation equally well."""


def groups(names: list[str], wanted: tuple[str, ...]) -> dict[str, list[int]]:
    """Every group of columns spelled ``prefix + wanted[i]``, by prefix: the
    whole name (prefix ""), or after a prefix ending in ``.``, ``_`` or ``/``
    (``field.orientation.x``, ``orientation_w``, ``q_RS_w``). Indices are in
    the order of ``wanted``; the first column of a name wins.

    >>> groups(["t", "field.orientation.x", "field.orientation.y", "field.orientation.z",
    ...         "field.orientation.w", "field.angular_velocity.x"], ("w", "x", "y", "z"))
    {'field.orientation.': [4, 1, 2, 3]}
    """
    by_prefix: dict[str, dict[str, int]] = {}
    for i, name in enumerate(names):
        k = key(name)
        splits = [("", k)] + [(k[:j + 1], k[j + 1:]) for j, ch in enumerate(k) if ch in "._/"]
        for prefix, rest in splits:
            if rest in wanted:
                by_prefix.setdefault(prefix, {}).setdefault(rest, i)
    return {p: [m[w] for w in wanted] for p, m in by_prefix.items() if len(m) == len(wanted)}


_COMPONENT = re.compile(r"^(.*?)(?:\[([012])\]|([xyz]))$")
_ATTITUDE_WORD = re.compile(r"(roll|pitch|yaw)")
_ATTITUDE_AXIS = {"roll": "x", "pitch": "y", "yaw": "z"}


def vector_groups(names: list[str]) -> list[list[int]]:
    """Groups of three columns named as the x, y, z parts of one vector, in
    that order: ``gyro_x…``, ``field.angular_velocity.x…``, ``vx, vy, vz``,
    ``acc[0], acc[1], acc[2]`` (with no ``acc[3]``), and roll, pitch, yaw
    of one quantity (PX4's ``rollspeed, pitchspeed, yawspeed``).

    >>> vector_groups(["t", "rollspeed", "pitchspeed", "yawspeed", "vx", "vy", "vz", "q[0]", "q[1]", "q[2]", "q[3]"])
    [[1, 2, 3], [4, 5, 6]]
    """
    parts: dict[str, dict[str, int]] = {}
    for i, name in enumerate(names):
        k = key(name)
        attitude = _ATTITUDE_WORD.search(k)
        if attitude:
            stem, axis = k[:attitude.start()] + "{}" + k[attitude.end():], _ATTITUDE_AXIS[attitude.group(1)]
        elif (match := _COMPONENT.match(k)) and match.group(1):
            stem, axis = match.group(1) + ("[]" if match.group(2) else ""), match.group(3) or "xyz"[int(match.group(2))]
        else:
            continue
        parts.setdefault(stem, {}).setdefault(axis, i)
    fourth = {match.group(1) + "[]" for k in map(key, names) if (match := re.match(r"^(.*)\[3\]$", k))}
    return [[found[a] for a in "xyz"] for stem, found in parts.items() if len(found) == 3 and stem not in fourth]


def _last_word(prefix: str) -> str:
    return re.split(r"[._/\[]", prefix.rstrip("._/["))[-1] if prefix else ""


POINT_PREFERRED = ("position", "point", "p", "translation")


def choose(found: dict[str, list[int]], what: str, preferred_names: tuple[str, ...] = PREFERRED) -> list[int] | None:
    """One group of several: the only one, else the one named orientation,
    rotation, quat or q (``preferred_names``), else the unprefixed one; a
    true tie raises :class:`AmbiguousColumns`."""
    if len({tuple(cols) for cols in found.values()}) <= 1:  # one group, however spelled
        return next(iter(found.values()), None)
    preferred = [p for p in found if _last_word(p) in preferred_names]
    if len(preferred) == 1:
        return found[preferred[0]]
    if "" in found and not preferred:
        return found[""]
    tied = preferred or list(found)
    raise AmbiguousColumns(f"{len(tied)} groups of columns could be the {what}: "
                           f"{'; '.join(p.rstrip('._/[') or '(no prefix)' for p in tied)} "
                           "(say which with --columns)")


def find(names: list[str], wanted: tuple[str, ...], what: str = "rotation") -> list[int] | None:
    """Indices of ``wanted`` names among ``names`` (in the order of
    ``wanted``), with or without a common prefix (see :func:`groups`), or
    None unless every one is there."""
    return choose(groups(names, wanted), what, POINT_PREFERRED if wanted == POINT_NAMES else PREFERRED)


def indexed(names: list[str], first: int) -> dict[str, list[int]]:
    """Groups of four indexed columns, ``base[first]…base[first+3]`` or
    ``base{first}…``, by base name (PX4's ``q[0]…q[3]``, MAVLink's ``q1…q4``)."""
    by_base: dict[str, dict[int, int]] = {}
    for i, name in enumerate(names):
        m = _INDEXED.match(key(name))
        if m and m.group(1):
            by_base.setdefault(m.group(1) + "[", {}).setdefault(int(m.group(2)), i)
    wanted = range(first, first + 4)
    return {b: [m[n] for n in wanted] for b, m in by_base.items() if all(n in m for n in wanted)}


def quat_columns(names: list[str], *, with_spelling: bool = False):
    """Where a quaternion's w, x, y, z are among ``names``, in that order,
    whatever order the names come in (``x,y,z,w`` is scalar last): named
    ``qw…``, ``w…`` or ``q_w…`` with or without a prefix, or indexed
    ``q[0]…q[3]`` / ``q0…q3`` (w first, as PX4 writes them) or ``q1…q4``
    (MAVLink's w, x, y, z). With ``with_spelling``, also says which:
    "named", "indexed" or "mavlink" (which deserves a warning).

    >>> quat_columns(["time", "x", "y", "z", "w"])
    [4, 1, 2, 3]
    >>> quat_columns(["timestamp", "q[0]", "q[1]", "q[2]", "q[3]", "delta_q_reset[0]", "delta_q_reset[1]",
    ...               "delta_q_reset[2]", "delta_q_reset[3]"])
    [1, 2, 3, 4]
    """
    found: dict[str, list[int]] = {}
    for group in QUAT_NAMES:
        for prefix, cols in groups(names, group).items():
            found.setdefault(prefix, cols)
    spelling = "named"
    if not found:
        found, spelling = indexed(names, 0), "indexed"
    if not found:
        found, spelling = indexed(names, 1), "mavlink"
    cols = choose(found, "quaternion")
    return (cols, spelling if cols else None) if with_spelling else cols
