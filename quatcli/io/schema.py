"""The roles of a stream's columns (SPEC §11), decided once per stream from
the header (or the first row) and the flags, and stated by ``--explain``.

A row is a record: a **time** (with its unit) and **time copies**,
**rotation groups** (columns of one kind under one prefix: ``qw…``,
``Hips.Zrotation Hips.Xrotation Hips.Yrotation``, ``RB1 Rotation X…W``),
**positions** bound to a rotation group of the same body (together a pose),
single **angle** columns (a heading), **counters**, other **numbers** and
**text**. Every command reads the roles from here; none inspects names
itself. The schema is data: a list of :class:`Role` records.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from ..core import names as _names
from ..core.euler import SEQUENCES
from .lines import StreamError, is_number
from .positions import bind_positions, check_spelled_apart, position_groups
from .prefixes import bare, body, by_prefix, last_word, splits
from .timenames import is_header_stamp, is_time_name, split_stamps, time_like as _time_like
from .timeunits import _UNIT_WORDS, TIME_UNITS, check_time_unit, plausible_unit, unit_of_values, unix_year  # noqa: F401

ROTATION_KINDS = ("quat", "matrix", "axis-angle", "rotvec", "euler")
_COMPONENTS = {
    "matrix": _names.MATRIX_NAMES,
    "axis-angle": _names.AXIS_ANGLE_NAMES,
    "rotvec": _names.ROTVEC_NAMES,
}
_NUMBERED = re.compile(r"^([xyz])([123])$")
#: Euler angles named by their axis letter: BVH's channels (``Zrotation``),
#: and names of meaning, whose sequence is fixed (yaw about Z, …: ZYX).
_BY_LETTER = {"xrotation": "X", "yrotation": "Y", "zrotation": "Z"}
_YAW_PITCH_ROLL = {"yaw": "Z", "pitch": "Y", "roll": "X"}
#: Prefixes that say their x, y, z are Euler angles (Unity's ``eulerAngles.x``, Blender's ``rotation_euler.x``).
_EULER_WORDS = frozenset(("euler", "eulerangles", "localeulerangles", "euler_angles"))
#: Single angles that are no full rotation: a heading, a course.
_ANGLE_WORDS = frozenset(("yaw", "pitch", "roll", "heading", "azimuth", "course", "bearing"))
_COUNTER_WORDS = frozenset(("seq", "frame", "index", "id", "count", "frame_number", "framenumber", "idx"))
#: Single numbers of a known meaning that no rotation has as a component.
_SCALAR_WORDS = frozenset(("fov", "alt", "altitude", "speed", "quality", "weight"))
#: Words that say a prefix is a rotation's or a position's, not a body's.
_ROTATION_WORDS = frozenset(("orientation", "rotation", "rot", "quat", "quaternion", "q", "attitude", "att"))



@dataclass
class Group:
    """Columns of one rotation kind under one prefix. ``columns`` are in the
    kind's component order (w, x, y, z for a quaternion; an Euler group's in
    its sequence's order); ``position`` the x, y, z bound to it (a pose)."""

    prefix: str
    kind: str
    columns: list[int]
    seq: str | None = None
    #: Euler columns matched by their axis letters (sequence order).
    by_letters: bool = False
    #: Named yaw, pitch, roll (``columns`` in that order): their axes are the preset's words.
    words: bool = False
    #: How the quaternion's columns were spelled: named, indexed, mavlink.
    spelling: str = "named"
    position: list[int] | None = None
    #: pandas' mark of a repeated name (``qw.1``): part of the group's name.
    suffix: str = ""
    #: The base of indexed names (``q`` of ``q[0]…q[3]``), which names the group.
    base: str = ""
    #: A quaternion named other than ``qw…qz`` (``field.orientation.x…w``,
    #: ``q_w…``): its own column names, w, x, y, z, which a quaternion output keeps (SPEC §18).
    quat_names: list[str] | None = None

    @property
    def label(self) -> str:
        """The group's name for --group and messages: its prefix, bare."""
        return self.base or bare(self.prefix) + self.suffix

    @property
    def body(self) -> str:
        """The prefix without its rotation word (``RB1 Rotation`` is RB1's):
        --group takes either."""
        return body(self.prefix, _ROTATION_WORDS)


@dataclass
class Role:
    """One column's role: ``role`` is time, time copy, rotation, position,
    angle, counter, number or text; ``group`` the label of the rotation
    group it belongs to or is bound to; ``unit`` what its name or values say."""

    index: int
    name: str
    role: str
    group: str | None = None
    unit: str | None = None


@dataclass
class Schema:
    """The roles of every column of a stream (:func:`decide`)."""

    names: list[str]
    groups: list[Group]
    roles: list[Role]
    time: int | None = None
    time_unit: str = "s"
    #: Where the time unit came from: "--time-unit", "its name", "its values", "the file's shape", or None (assumed).
    time_unit_from: str | None = None
    notes: list[str] = field(default_factory=list)
    #: The nanoseconds column of a split time (``time`` then holds its whole
    #: seconds: ROS 2's ``header.stamp.sec`` + ``.nanosec``), or None.
    nanosec: int | None = None
    #: Other split stamps (seconds, nanoseconds columns): time copies.
    split_copies: list[tuple[int, int]] = field(default_factory=list)

    def of(self, role: str) -> list[int]:
        return [r.index for r in self.roles if r.role == role]

    def by_position(self) -> list[int]:
        """The columns a rotation may be read from by position, when the
        header names none: not the time, a counter (``seq``), a single angle
        (``heading``) or a known scalar (``fov``), which keep their meaning."""
        return [r.index for r in self.roles if r.role not in ("time", "time copy", "counter", "angle")
                and _names.key(r.name) not in _SCALAR_WORDS]

    def group_named(self, label: str) -> list[Group]:
        wanted = bare(label).lower()
        return [g for g in self.groups if g.label.lower() == wanted]

    def explain(self) -> list[str]:
        """One line per column: its name, role, group and unit (``--explain``)."""
        width = max((len(r.name) for r in self.roles), default=0)
        lines = []
        for r in self.roles:
            text = f"{r.index + 1:>3}  {r.name:<{width}}  {r.role}"
            if r.group is not None:
                text += f", group {r.group or '(no prefix)'}"
            if r.unit:
                text += f", {r.unit}"
            lines.append(text)
        return lines


def _euler_groups(names: list[str], taken: set[int], *, letters_xyz: bool) -> list[Group]:
    """Euler groups: numbered names (``Z1,Y2,X3``, the header telling the
    sequence), BVH's ``Zrotation Xrotation Yrotation`` (the file's order is
    the intrinsic sequence) and ``yaw, pitch, roll`` (ZYX) under any prefix;
    ``x, y, z`` under a prefix that says Euler (``eulerAngles.``,
    ``rotation_euler.``), and bare ones too where ``letters_xyz`` (--from euler)."""
    by: dict[tuple[str, str], dict] = {}
    for i, name in enumerate(names):
        if i in taken:
            continue
        for prefix, rest, suffix in splits(name):
            key = (prefix.lower(), suffix)
            m = _NUMBERED.match(rest)
            original = _names.split_unit(name)[0][len(prefix):]
            if m:
                by.setdefault((key, "numbered"), {"prefix": prefix, "suffix": suffix, "cols": {}})["cols"].setdefault(
                    int(m.group(2)), (i, original[0]))
            elif rest in _BY_LETTER or ((letters_xyz or last_word(prefix) in _EULER_WORDS) and rest in ("x", "y", "z")):
                letter = _BY_LETTER.get(rest, rest.upper())
                by.setdefault((key, "letters"), {"prefix": prefix, "suffix": suffix, "cols": {}})["cols"].setdefault(letter, i)
            elif rest in _YAW_PITCH_ROLL:
                by.setdefault((key, "ypr"), {"prefix": prefix, "suffix": suffix, "cols": {}})["cols"].setdefault(rest, i)
    groups = []
    for (_, how), entry in by.items():
        suffix = entry["suffix"]
        cols = entry["cols"]
        if len(cols) != 3:
            continue
        if how == "numbered":
            picked, letters = zip(*(cols[p] for p in (1, 2, 3)))
            seq = "".join(letters)
            if seq not in SEQUENCES:
                continue
            groups.append(Group(entry["prefix"], "euler", list(picked), seq, suffix=suffix))
        elif how == "letters":
            order = sorted(cols, key=lambda letter: cols[letter])
            groups.append(Group(entry["prefix"], "euler", [cols[c] for c in order], "".join(order), by_letters=True,
                                suffix=suffix))
        else:
            groups.append(Group(entry["prefix"], "euler", [cols["yaw"], cols["pitch"], cols["roll"]], "ZYX",
                                by_letters=True, words=True, suffix=suffix))
    return groups


def rotation_groups(names: list[str], *, source_kind: str | None = None) -> list[Group]:
    """Every rotation group a header names, each column in one group at
    most; in order of kind (quat, matrix, axis-angle, rotvec, euler), then of
    first column. ``source_kind`` (--from) keeps only that kind."""
    taken: set[int] = set()
    groups: list[Group] = []

    def add(group: Group) -> None:
        if not taken & set(group.columns):
            taken.update(group.columns)
            groups.append(group)

    for kind in ROTATION_KINDS:
        if source_kind not in (None, kind):
            continue
        if kind == "quat":
            found: list[tuple[str, str, list[int], str, bool]] = []
            for k, spelling in enumerate(_names.QUAT_NAMES):
                found += [(p, x, c, "named", k > 0) for p, x, c in by_prefix(names, spelling, taken)]
            if not found:
                found = [(p.rstrip("["), "", c, "indexed", False) for p, c in _names.indexed(names, 0).items()]
            if not found:
                found = [(p.rstrip("["), "", c, "mavlink", False) for p, c in _names.indexed(names, 1).items()]
            for prefix, suffix, cols, spelling, own in sorted(found, key=lambda g: min(g[2])):
                # q[0]…q[3]: the base names the group; it is no prefix of the output's names.
                base = prefix if spelling != "named" else ""
                add(Group("" if base else prefix, "quat", cols, spelling=spelling, suffix=suffix, base=base,
                          quat_names=[names[c] for c in cols] if own else None))
        elif kind == "euler":
            for group in _euler_groups(names, taken, letters_xyz=source_kind == "euler"):
                add(group)
        else:
            for prefix, suffix, cols in by_prefix(names, _COMPONENTS[kind], taken):
                add(Group(prefix, kind, cols, suffix=suffix))
    return groups


def preferred(groups: list[Group]) -> tuple[Group, list[Group]]:
    """The group a command acts on when nothing says which, and the others:
    the only one named orientation, rotation, quat or q (SPEC §4), else the first."""
    named = [g for g in groups if last_word(g.base or g.prefix) in _names.PREFERRED]
    unprefixed = [g for g in groups if not g.prefix and not g.base]
    chosen = named[0] if len(named) == 1 else unprefixed[0] if unprefixed and not named else groups[0]
    return chosen, [g for g in groups if g is not chosen]


def decide(names: list[str], first: list[str], *, source_kind: str | None = None, time_column: int | None = None,
           time_unit: str | None = None, acted: list[int] | None = None, acted_label: str = "--columns",
           preset_unit: tuple[str, str] | None = None, split_time: bool = True) -> Schema:
    """The schema of a stream whose header is ``names`` and whose first data
    row is ``first``. ``time_column`` (from --time-column) and ``time_unit``
    (--time-unit) win over names and values, and ``preset_unit`` (a preset's
    time unit, and its name) over values; ``acted`` are columns named by
    --columns, which are then the one rotation group. Integer stamps whose
    unit only their size would say are read so only where they fall between
    2000 and 2100 as Unix times; otherwise bad usage asking for --time-unit.
    ``split_time``: a split stamp (``stamp.sec`` + ``.nanosec``) may be the
    time; without it (a reader of one time column) split stamps are copies."""
    groups = rotation_groups(names, source_kind=source_kind)
    if acted is not None:
        groups = [g for g in groups if not set(g.columns) & set(acted)]
    # SPEC §18: a text column is never a rotation component, whatever its name.
    texts = {c: first[c] for g in groups for c in g.columns if c < len(first) and first[c].strip() and
             not is_number(first[c])} if first != names else {}  # (a header alone has no first row)
    dropped = [g for g in groups if set(g.columns) & set(texts)]
    groups = [g for g in groups if g not in dropped]
    taken = {c for g in groups for c in g.columns} | set(acted or [])
    check_spelled_apart(groups, names)
    positions = position_groups(names, set(taken), frozenset(g.body for g in groups))
    bind_positions(groups, positions)
    roles: dict[int, Role] = {}
    for g in groups:
        for c in g.columns:
            roles[c] = Role(c, names[c], "rotation", g.label, _angle_unit(names[c]))
        for c in g.position or []:
            roles[c] = Role(c, names[c], "position", g.label, _names.split_unit(names[c])[1])
    for prefix, cols in positions:
        for c in cols:
            roles.setdefault(c, Role(c, names[c], "position", None, _names.split_unit(names[c])[1]))
    for c in acted or []:
        roles[c] = Role(c, names[c], "rotation", acted_label)
    split_pairs = [p for p in split_stamps(names, first) if not set(p) & set(roles)]
    in_splits = {c for p in split_pairs for c in p}
    time_like = _time_like(names, first, set(roles) | in_splits)
    time = time_column
    # A message's header stamp is its time, before a bag's record time (SPEC §18).
    stamp = [i for i, _ in time_like if is_header_stamp(names[i])]
    nanosec = next((n for s, n in split_pairs if s == time), None) if time is not None and split_time else None
    if time is None and split_pairs and split_time:
        time, nanosec = split_pairs[0]
    elif time is None and stamp:
        time = stamp[0]
    elif time is None:
        for word in _names.TIME_NAMES:
            hit = [i for i, _ in time_like if _names.split_unit(names[i])[0].lower().split(".")[-1] == word]
            if hit:
                time = hit[0]
                break
        else:
            time = time_like[0][0] if time_like else None
    schema = Schema(names, groups, [], time, nanosec=nanosec, split_copies=[p for p in split_pairs if p[0] != time])
    schema.notes += [f"column {names[c]!r} holds text ({texts[c].strip()!r}), so it is no rotation component"
                     for c in sorted(texts)]
    if nanosec is not None:  # whole seconds and nanoseconds: one exact ns stamp
        schema.time_unit, schema.time_unit_from = "ns", f"its names: {names[time]} + {names[nanosec]}"
        roles[time] = Role(time, names[time], "time", None, "s")
        roles[nanosec] = Role(nanosec, names[nanosec], "time", None, "ns")
    elif time is not None:
        named_unit = dict(time_like).get(time) if time_column is None else is_time_name(names[time])[1]
        if time_unit is not None:
            schema.time_unit, schema.time_unit_from = time_unit, "--time-unit"
        elif named_unit:
            schema.time_unit, schema.time_unit_from = named_unit, "its name"
        elif preset_unit:
            schema.time_unit, schema.time_unit_from = preset_unit
        elif time < len(first) and unit_of_values(first[time]):
            if not plausible_unit(first[time]):
                unit = unit_of_values(first[time])
                raise StreamError(f"the time column {names[time]!r} holds integers ({first[time].strip()}) whose unit "
                                  f"only their size would say: as {unit} since 1970 they fall in "
                                  f"{unix_year(first[time], unit):.0f}, not between 2000 and 2100, so they are no Unix "
                                  "time (XrTime? a boot clock?); say the unit with --time-unit s|ms|us|ns", usage=True)
            schema.time_unit, schema.time_unit_from = unit_of_values(first[time]), "its values"
        elif _px4_shape(names, groups, time):
            schema.time_unit, schema.time_unit_from = "us", "the file's shape (PX4's ulog CSV stamps µs)"
        roles[time] = Role(time, names[time], "time", None, schema.time_unit)
    for i, unit in time_like:
        roles.setdefault(i, Role(i, names[i], "time copy", None, unit or (plausible_unit(first[i]) or "")))
    for sec, nsec in schema.split_copies:
        roles.setdefault(sec, Role(sec, names[sec], "time copy", None, "s"))
        roles.setdefault(nsec, Role(nsec, names[nsec], "time copy", None, "ns"))
    for i, name in enumerate(names):
        if i in roles:
            continue
        value = first[i] if i < len(first) else ""
        rest = splits(name)[-1][1] if name else ""
        key = _names.key(name)
        if not is_number(value):
            roles[i] = Role(i, name, "text")
        elif rest in _ANGLE_WORDS or key in _ANGLE_WORDS or _NUMBERED.match(rest):
            roles[i] = Role(i, name, "angle", None, _angle_unit(name))
        elif (rest in _COUNTER_WORDS or key in _COUNTER_WORDS or key.endswith((".seq", "_seq"))) \
                and _is_integer_text(value):
            roles[i] = Role(i, name, "counter")
        else:
            roles[i] = Role(i, name, "number", None, _names.split_unit(name)[1])
    schema.roles = [roles[i] for i in range(len(names))]
    return schema


def _is_integer_text(text: str) -> bool:
    return bool(re.fullmatch(r"\s*[+-]?\d+\s*", text))


def _angle_unit(name: str) -> str | None:
    return _names.angle_unit(name)


def _px4_shape(names: list[str], groups: list[Group], time: int) -> bool:
    """PX4's ulog2csv writes ``timestamp`` (µs since boot) beside indexed
    ``q[0]…q[3]``: its stamps are µs whatever their size."""
    return _names.key(names[time]) == "timestamp" and any(g.spelling == "indexed" for g in groups)
