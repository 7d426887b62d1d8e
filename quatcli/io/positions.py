"""Which x, y, z columns are a position, and the rotation group each
belongs to (SPEC §11: together a pose). One rule: three columns spelled as
a position's components under one prefix are a position when the spelling
says so (``tx``, BVH's ``Xposition``), when the prefix says so
(``position.``, ``pos_``, ``p_RS_R_``), when there is no prefix, or when
the prefix is a rotation group's own body (``b.x`` beside ``b.qw``); a
velocity's or a bias's x, y, z are numbers."""

from __future__ import annotations

from .lines import StreamError
from .prefixes import body, by_prefix, words

POSITION_WORDS = frozenset(("position", "pos", "p", "translation", "trans", "t", "location", "loc"))
#: Spellings of a position's components; only the first leaves the prefix to say what they are.
POSITION_NAMES = (("x", "y", "z"), ("tx", "ty", "tz"), ("xposition", "yposition", "zposition"))


def position_groups(names: list[str], taken: set[int], bodies: frozenset[str] = frozenset()
                    ) -> list[tuple[str, list[int]]]:
    """(prefix, columns x, y, z) of every position (the rule above);
    ``bodies`` are the rotation groups' bodies, ``taken`` the columns
    already a rotation's."""
    out = []
    taken = set(taken)
    for wanted in POSITION_NAMES:
        for prefix, _, cols in by_prefix(names, wanted, taken):
            found = words(prefix)
            says = wanted != POSITION_NAMES[0] or not found or found[0] in POSITION_WORDS or \
                found[-1] in POSITION_WORDS
            if says or body(prefix, POSITION_WORDS) in bodies:
                out.append((prefix, cols))
                taken |= set(cols)
    return sorted(out, key=lambda g: min(g[1]))


def bind_positions(groups, positions: list[tuple[str, list[int]]]) -> None:
    """Each position joins the rotation group of the same body (the prefix
    without its rotation or position word: ``field.pose.position`` and
    ``field.pose.orientation``; ``b.x`` and ``b.qw``; BVH's ``Hips.Xposition``
    and ``Hips.Zrotation``); one rotation and one position always pair
    (EuRoC's ``p_RS_R_`` and ``q_RS_``)."""
    unbound = list(positions)
    for group in groups:
        match = [p for p in unbound if body(p[0], POSITION_WORDS) == group.body]
        if len(match) == 1:
            group.position = match[0][1]
            unbound.remove(match[0])
    free = [g for g in groups if g.position is None]
    if len(free) == 1 and len(unbound) == 1 and len(groups) == 1:
        free[0].position = unbound[0][1]


def check_spelled_apart(groups, names: list[str]) -> None:
    """Two quaternions under one prefix, one spelled ``qw…`` and one ``w,x,y,z``
    (``b.qw…`` beside ``b.x,b.y,b.z,b.w``): the second could as well be the
    first's position and a number. Bad usage naming the columns, not a guess."""
    by: dict[str, list] = {}
    for g in groups:
        if g.kind == "quat" and g.spelling == "named":
            by.setdefault(g.prefix.lower() + g.suffix, []).append(g)
    for same in by.values():
        if len(same) > 1 and any(g.quat_names for g in same):
            shown = "; ".join(", ".join(names[c] for c in sorted(g.columns)) for g in same)
            raise StreamError(f"the header names two quaternions under one prefix ({shown}): the one spelled "
                              "x, y, z, w could be a second rotation or a position and a number; say which with "
                              "--columns (the rotation's columns) and --position-columns", usage=True)
