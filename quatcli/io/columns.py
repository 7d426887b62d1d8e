"""Which columns of a header hold what: the rotation of each kind, its
Euler sequence and angle unit, a time, and columns named on the command
line (``--columns``, ``--time-column``)."""

from __future__ import annotations

import re
from dataclasses import replace

from ..core import names as _names
from .kinds import Conventions, kind_for_count
from .lines import StreamError
from .schema import Group, preferred, rotation_groups
from .prefixes import splits as name_splits


#: A BVH channel's name (``Hips.Zrotation``): its place in the file is its place in the sequence.
_BVH_CHANNEL = re.compile(r"(?:^|[^a-z])[xyz]rotation\s*(?:[\[(].*)?$", re.IGNORECASE)

#: Which columns of each kind hold angles, whose unit a header may name.
_ANGLE_COLUMNS = {"euler": (0, 1, 2), "axis-angle": (3,), "rotvec": (0, 1, 2)}


def in_reading_order(group: Group, conv: Conventions) -> list[int]:
    """A group's columns in the order the readers take them: a quaternion's
    as --scalar-last expects (reading follows the output's order switch)."""
    cols = group.columns
    return cols[1:] + cols[:1] if group.kind == "quat" and conv.inp.scalar_last else list(cols)


def group_seq(group: Group, names: list[str], conv: Conventions) -> tuple[list[int], str | None]:
    """The columns and Euler sequence a group is read with (SPEC §11, §18):
    numbered names (``Z1,X2,Y3``) tell the sequence, and --in-seq that
    contradicts their letters is bad usage; columns named by axis letter
    (``Zrotation``, ``eulerAngles.x``, ``yaw``) only say which angle is which:
    they are matched to the axes of --in-seq, else of the preset's sequence
    (Unity's z-x-y whatever the file's order), else the file's order is the
    sequence, intrinsic, as BVH defines its channels."""
    cols = in_reading_order(group, conv)
    if group.kind == "matrix" and conv.inp.column_major:
        # Named r11…r33 say each element for sure: handed on in the order column-major reading expects.
        return [cols[i] for i in (0, 3, 6, 1, 4, 7, 2, 5, 8)], None
    if group.kind != "euler":
        return cols, None
    reading = conv.inp
    wanted = conv.in_seq
    letters = group.seq.upper()
    if group.by_letters:
        if group.words:
            letters = _word_letters(group, names, reading, in_seq=bool(wanted))
        if not wanted and reading.seq_said:
            wanted = reading.seq
    if not wanted or wanted == group.seq and letters == group.seq.upper():
        return cols, group.seq
    if not group.by_letters:
        if wanted.lower() != group.seq.lower():
            raise StreamError(f"the header names the Euler sequence {group.seq} "
                              f"({', '.join(names[c] for c in cols)}) but --in-seq says {wanted}: drop --in-seq, "
                              "or fix the header", usage=True)
        return cols, wanted
    if conv.in_seq and all(_BVH_CHANNEL.search(names[c]) for c in cols):
        # BVH defines a joint's rotation order as its channels' order: --in-seq cannot say another (SPEC §11).
        raise StreamError(f"the BVH channels {', '.join(names[c] for c in cols)} are the Euler sequence "
                          f"{group.seq} by their order, but --in-seq says {wanted}: drop --in-seq, or reorder "
                          "the columns", usage=True)
    if len(set(wanted.upper())) != 3:
        raise StreamError(f"the columns {', '.join(names[c] for c in cols)} name their axes, so they take a "
                          f"sequence of three different axes; --in-seq {wanted} repeats one", usage=True)
    return [cols[letters.index(c)] for c in wanted.upper()], wanted


def _word_letters(group: Group, names: list[str], reading: Conventions, *, in_seq: bool) -> str:
    """The axis letters of a yaw, pitch, roll group's columns (in that
    order): the preset's own names where it has them (Core Motion's pitch is
    about x, Unreal's about y), yaw z, pitch y, roll x otherwise; a preset
    with its own sequence but no such names is refused, not guessed."""
    p = reading.own_preset()
    mapping = p.letter_of() if p is not None else None
    if mapping is not None:
        return "".join(mapping[w].upper() for w in ("yaw", "pitch", "roll"))
    if p is not None and p.euler and reading.seq == p.euler and not in_seq:
        shown = ", ".join(names[c] for c in group.columns)
        raise StreamError(f"the columns {shown} say yaw, pitch and roll, but {p.name} names no angles so: which of "
                          f"its axes each turns about is not sure; name the columns by axis "
                          f"(x, y, z) or give --in-seq (then yaw is about z, pitch y, roll x)", usage=True)
    return group.seq.upper()


def rotation_from_header(names: list[str], kind: str | None, conv: Conventions) -> tuple[str, list[int], str | None] | None:
    """The rotation a header names when nothing says which group (the one
    named orientation, rotation, quat or q, else the unprefixed one, else
    the first), or the one of ``kind`` when --from says which: its kind,
    columns in reading order, and Euler sequence."""
    groups = rotation_groups(names, source_kind=kind)
    if not groups:
        return None
    group = preferred(groups)[0]
    cols, seq = group_seq(group, names, conv)
    return group.kind, cols, seq


#: Said when rows cannot be read by count: quatcli's own output without its header is
#: the commonest case (SPEC §14), and the header is what lets the next command read it.
OWN_OUTPUT_HINT = "; quatcli's own output? add --header to the command that wrote it"


def kind_by_count(n: int, source_kind: str | None) -> str:
    kind = source_kind or kind_for_count(n, rows=True)
    if kind:
        return kind
    if n == 3:
        raise StreamError("rows of 3 numbers could be Euler angles or rotation vectors: "
                          f"say which with --from euler or --from rotvec{OWN_OUTPUT_HINT}", usage=True)
    hint = " (a TUM trajectory, timestamp tx ty tz qx qy qz qw? --in-format tum reads it so)" if n == 8 else ""
    raise StreamError(f"cannot tell the rotation in rows of {n} fields: expected 4 (quat), 9 (matrix) or 12 "
                      f"or 16 (a pose), or name its columns with --columns and its kind with --from{hint}"
                      f"{OWN_OUTPUT_HINT}")


def resolve_columns(spec: str, header: list[str] | None, n_fields: int, option: str = "--columns") -> list[int]:
    cols = []
    keys = [_names.key(h) for h in header] if header else []
    for item in (s.strip() for s in spec.split(",") if s.strip()):
        if item.isdigit():
            i = int(item) - 1
            if not 0 <= i < n_fields:
                raise StreamError(f"{option}: column {item} does not exist, the rows have {n_fields}", usage=True)
        elif header and item in header:
            i = header.index(item)
        elif header and _names.key(item) in keys:
            i = keys.index(_names.key(item))
        else:
            raise StreamError(f"{option}: no column named {item!r}" +
                              (f" (the header has {', '.join(header)})" if header else " (the input has no header)"),
                              usage=True)
        cols.append(i)
    return cols


def named_columns(spec: str, picked: list[int], header: list[str] | None, source_kind: str | None,
                   conv: Conventions) -> tuple[str, list[int], str | None, Group] | None:
    """--columns given by names that name a rotation keep their meaning:
    ``--columns qx,qy,qz,qw`` is x, y, z, w whatever the flags' order; and
    the group they name (its prefix names the output's columns, ``a.Z1``,
    as --group's do), with its columns as the whole header numbers them."""
    items = [s.strip() for s in spec.split(",") if s.strip()]
    if not header or any(i.isdigit() for i in items):
        return None
    groups = rotation_groups([header[c] for c in picked], source_kind=source_kind)
    if not groups:
        return None
    group = preferred(groups)[0]
    local, seq = group_seq(group, [header[c] for c in picked], conv)
    if len(local) != len(picked):
        return None
    whole = replace(group, columns=[picked[i] for i in group.columns], position=None)
    return group.kind, [picked[i] for i in local], seq, whole


def header_unit(header: list[str] | None, kind: str | None, columns: list[int], conv: Conventions) -> bool | None:
    """The angle unit the header's suffixes name (``Z1[rad]``), True for
    degrees, or None when they name none; a unit that contradicts
    --radians, or two units in one rotation, is bad usage."""
    if not header or kind not in _ANGLE_COLUMNS:
        return None
    units = {_names.angle_unit(header[columns[i]]) for i in _ANGLE_COLUMNS[kind]} - {None}
    if not units:
        return None
    if len(units) > 1:
        raise StreamError("the header names both degrees and radians for one rotation's angles", usage=True)
    degrees = units == {"deg"}
    if not conv.inp.degrees and degrees and conv.inp.unit_given:  # a preset's radians yield to the header
        raise StreamError("the header says the angles are in degrees ([deg]) but --radians says radians: "
                          "drop --radians, or fix the header", usage=True)
    return degrees


def find_time_column(header: list[str] | None, n: int, rotation: list[int], time_column: str | None,
                 candidates: list[int] | None = None) -> int:
    """The keyframes' time: --time-column, else a column named as a time,
    else the first (numeric) column not used by the rotation."""
    if time_column is not None:
        picked = resolve_columns(time_column, header, n, "--time-column")
        if len(picked) != 1:
            raise StreamError(f"--time-column takes one column, given {time_column!r}", usage=True)
        return picked[0]
    if header:
        for name in _names.TIME_NAMES:
            found = _names.find(header, (name,)) or _names.find(header, (f"field.header.{name}",))
            if found:
                return found[0]
    rest = [i for i in (range(n) if candidates is None else candidates) if i not in rotation]
    if not rest:
        raise StreamError("keyframes need a time column besides the rotation: none is left "
                          "(name it with --time-column)", usage=True)
    return rest[0]


def is_integer(text: str) -> bool:
    t = text.strip()
    return bool(t) and t.lstrip("+-").isdigit()


def decimals_of(text: str) -> int | None:
    """The decimals a number is written with (``0.003`` → 3), None with an exponent."""
    t = text.strip().lower()
    if "e" in t or "." not in t:
        return None if "e" in t else 0
    return len(t.split(".", 1)[1])


def preset_time_unit(conv: Conventions) -> tuple[str, str] | None:
    """The unit a preset gives a time column that names none (OpenXR's XrTime
    ns, WebXR's ms), and where it comes from; None without one."""
    p = conv.inp.own_preset()
    return (p.time_unit, f"the {p.name} preset") if p is not None and p.time_unit else None


def partial_quaternions(names: list[str], taken: set[int]) -> list[tuple[list[str], str]]:
    """Quaternions a header names three components of (``qw,qx,qy`` without
    ``qz``): the names found and the one missing, which SPEC §18 refuses to
    guess around (read as Euler angles, they would be wrong)."""
    out = []
    for spelling in _names.QUAT_NAMES[:1] + _names.QUAT_NAMES[2:]:  # bare w, x, y: too common to be sure of
        found: dict[tuple[str, str], tuple[str, dict[str, int]]] = {}
        for i, name in enumerate(names):
            if i not in taken:
                for prefix, rest, suffix in name_splits(name):
                    if rest in spelling:
                        found.setdefault((prefix.lower(), suffix), (prefix, {}))[1].setdefault(rest, i)
        for prefix, cols in found.values():
            if len(cols) == 3:
                missing = next(w for w in spelling if w not in cols)
                out.append(([names[c] for c in sorted(cols.values())], prefix + missing))
    return out
