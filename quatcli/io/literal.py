"""Rotations, poses and numbers as users type them: ``aa:0,0,1,90``,
``e:ZYX:10,20,30``, ``[0.5, 0.5, 0.5, 0.5]``, ``identity``, and poses
(SPEC §16): ``m:`` with 12 ([R|t]) or 16 numbers (4×4), ``pose:X,Y,Z,Q1…Q4``
and ``pose:X,Y,Z,A,B,C``."""

from __future__ import annotations

import re
from dataclasses import dataclass

KINDS = ("quat", "matrix", "axis-angle", "rotvec", "euler")
ALIASES = {"q": "quat", "m": "matrix", "aa": "axis-angle", "rv": "rotvec", "e": "euler"}
#: Input names: every kind, its alias, and identity (which takes no numbers).
INPUT_KINDS = KINDS + tuple(ALIASES) + ("identity",)
#: The prefix of a pose literal: a position x,y,z, then a quaternion (7
#: numbers) or Euler angles (6), in the convention's order and unit.
POSE = "pose"
#: What an argument may start with, as completion offers it.
PREFIXES = tuple(f"{alias}:" for alias in ALIASES) + tuple(f"{kind}:" for kind in KINDS) + (f"{POSE}:", "identity")
#: How many numbers a pose literal takes: 6 (x,y,z then Euler angles) or 7 (then a quaternion).
POSE_COUNTS = (6, 7)

_SEPARATORS = re.compile(r"[\s,]+")
_BRACKETS = "[]()"


class LiteralError(ValueError):
    """Text that is no rotation or no list of numbers; the message says what
    was expected and what was found."""


class UnknownKindError(LiteralError):
    """A ``KIND:`` prefix that names no kind: the command line's fault."""


@dataclass(frozen=True)
class Literal:
    """One rotation as written: its kind (``None`` when bare numbers leave it
    open), the Euler sequence it names (if any), and its numbers."""

    kind: str | None
    numbers: tuple[float, ...]
    seq: str | None = None


def kind_name(name: str) -> str:
    """The canonical kind for a name or alias, e.g. ``aa`` → ``axis-angle``."""
    lowered = name.strip().lower()
    lowered = ALIASES.get(lowered, lowered)
    if lowered not in KINDS and lowered not in ("identity", POSE):
        raise UnknownKindError(
            f"unknown rotation kind {name!r}: expected one of quat (q), matrix (m), "
            "axis-angle (aa), rotvec (rv), euler (e), identity, or pose"
        )
    return lowered


def to_number(text: str) -> float:
    """One number, in the grammar numpy's fast stream parser reads: Python's
    float() less its digit separators ("1_000"), so that a value means the
    same in an argument, on the row-by-row path and on the fast path.

    >>> to_number(" -1.5e3 ")
    -1500.0
    """
    if "_" in text:
        raise ValueError(f"could not convert string to float: {text!r}")
    return float(text)


def parse_numbers(text: str) -> tuple[float, ...]:
    """Numbers separated by commas and/or spaces, brackets ignored.

    >>> parse_numbers("[0.5, 0.5 0.5,0.5]")
    (0.5, 0.5, 0.5, 0.5)
    """
    cleaned = text.translate({ord(c): " " for c in _BRACKETS}).strip(" ,\t\n")
    if not cleaned:
        return ()
    out = []
    for field in _SEPARATORS.split(cleaned):
        try:
            out.append(to_number(field))
        except ValueError:
            raise LiteralError(f"expected a number, found {field!r} in {text.strip()!r}") from None
    return tuple(out)


def parse_rotation(text: str) -> Literal:
    """Split ``KIND:NUMBERS`` (or ``euler:SEQ:NUMBERS``, or bare numbers);
    ``pose:NUMBERS`` has the kind ``"pose"``. How many numbers a kind
    takes is the reader's to check.

    >>> parse_rotation("aa:0,0,1,90")
    Literal(kind='axis-angle', numbers=(0.0, 0.0, 1.0, 90.0), seq=None)
    >>> parse_rotation("e:xyz:10 20 30").seq
    'xyz'
    >>> parse_rotation("pose:1,2,3,0,0,0,1").kind
    'pose'
    """
    stripped = text.strip()
    if stripped.lower() == "identity":
        return Literal("identity", ())
    head, colon, rest = stripped.partition(":")
    if not colon:
        return Literal(None, parse_numbers(stripped))
    kind = kind_name(head)
    seq = None
    if kind == "euler":
        maybe_seq, colon, numbers = rest.partition(":")
        if colon:
            seq, rest = maybe_seq.strip(), numbers
    elif ":" in rest:
        raise LiteralError(f"only euler takes a sequence before its numbers, found {text.strip()!r}")
    if kind == "identity":
        if parse_numbers(rest):
            raise LiteralError(f"identity takes no numbers, found {text.strip()!r}")
        return Literal("identity", ())
    return Literal(kind, parse_numbers(rest), seq)
