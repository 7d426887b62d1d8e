"""How a column name splits into a group's prefix and a component's name
(SPEC §11: ``a.qw``, ``Hips.Xrotation``, ``Left X``, ``DesRoll``), and the
words a prefix is made of: the one way every part of the schema compares
prefixes."""

from __future__ import annotations

import re

from ..core import names as _names


def bare(prefix: str) -> str:
    """A prefix as a group is named: without its separator (``a.`` → ``a``)."""
    return prefix.strip().rstrip("._/ ").strip()


DUPLICATE = re.compile(r"^(.*\D)\.(\d+)$")


def splits(name: str) -> list[tuple[str, str, str]]:
    """(prefix, rest, suffix) for every way a name splits into a prefix
    ending in ``.``, ``_``, ``/`` or a space (or at a camel-case step,
    ``DesRoll``) and the rest, the whole name first; rest in lower case,
    unit dropped. ``suffix`` is pandas' mark of a repeated name (``qw.1``),
    which quatcli writes too when an output column would repeat a name."""
    base = _names.split_unit(name)[0]
    suffix = ""
    m = DUPLICATE.match(base)
    if m:
        base, suffix = m.group(1), "." + m.group(2)
    low = base.lower()
    out = [("", low, suffix)]
    for j, ch in enumerate(base):
        if ch in "._/ " and j + 1 < len(base):
            out.append((base[:j + 1], low[j + 1:].strip(), suffix))
        elif j and ch.isupper() and base[j - 1].islower():
            out.append((base[:j], low[j:], suffix))
    return out


def by_prefix(names: list[str], wanted: tuple[str, ...], taken: set[int]) -> list[tuple[str, str, list[int]]]:
    """Every complete group ``prefix + wanted[i]`` (in ``wanted``'s order),
    as (prefix, suffix, columns) by prefix (compared without case), in the
    order of their first column."""
    found: dict[str, tuple[str, dict[str, int]]] = {}
    for i, name in enumerate(names):
        if i in taken:
            continue
        for prefix, rest, suffix in splits(name):
            if rest in wanted:
                entry = found.setdefault((prefix.lower(), suffix), (prefix, suffix, {}))
                entry[2].setdefault(rest, i)
    groups = [(p, x, [m[w] for w in wanted]) for p, x, m in found.values() if len(m) == len(wanted)]
    return sorted(groups, key=lambda g: min(g[2]))


def words(prefix: str) -> list[str]:
    """A prefix's words, lower case (``RB1 Rotation`` → rb1, rotation)."""
    return [w for w in re.split(r"[._/\s\[]+", prefix.lower()) if w]


def last_word(prefix: str) -> str:
    found = words(prefix)
    return found[-1] if found else ""


def body(prefix: str, role_words: frozenset[str]) -> str:
    """The prefix without its role word at either end (``field.pose.orientation``
    → ``field.pose``; ``p_RS_R_`` → ``rs.r``): the body it belongs to."""
    found = words(prefix)
    if found and found[-1] in role_words:
        found = found[:-1]
    elif found and found[0] in role_words:
        found = found[1:]
    return ".".join(found)
