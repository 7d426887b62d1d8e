"""How a stream's rows are laid out: which columns the command reads (the
rotation, a time, a point, a translation, a keyframe's other numbers) and
which pass through, decided once from the header or the first row and the
flags."""

from __future__ import annotations

from dataclasses import replace

from ..core import names as _names
from .columns import (decimals_of as _decimals, find_time_column, group_seq, header_unit, is_integer as _integer,
                      kind_by_count, named_columns, partial_quaternions, preset_time_unit, resolve_columns)
from .positions import position_groups
from .schema import Group, Schema, decide, preferred
from .kinds import Conventions, count, vectors_left_alone
from .lines import StreamError, is_number
from .rowlayout import Layout

__all__ = ["Layout", "make_layout"]


def make_layout(*args, wants_translation: bool = False, extra: str | None = None, trailer: str | None = None,
                positions: list[int] | None = None, **kwargs) -> Layout:
    """Decide the columns from the header (or the first data row) and the
    flags; see :func:`_make_layout`. Names that tie are bad usage. Role
    ``"posed-points"``: rotate's rows (:func:`_posed_points`). ``extra``:
    one more value read last, ``"time"`` (the rows' time, which still passes through), ``"time?"``
    (the time if the rows have one: :attr:`Layout.written` says) or a column
    (a name or 1-based index: a weight, consumed). ``trailer``: the name of
    a reader's last column that goes on its own line (COLMAP's POINTS2D).
    ``positions``: the pose's x, y, z columns, as --position-columns names them."""
    if kwargs.get("role") == "posed-points":
        return _posed_points(*args, **kwargs)
    try:
        layout = _make_layout(*args, **kwargs)
    except _names.AmbiguousColumns as exc:
        raise StreamError(str(exc), usage=True) from None
    header = layout.header
    if trailer and header and header[-1] == trailer and layout.passthrough[-1:] == [layout.n_fields - 1]:
        layout.trailer = True
    first_rotation = layout.rotation_at = 1 if layout.has_time else 0
    layout.rotation_width = len(layout.value_columns) - first_rotation - len(layout.extras)
    layout.position = positions if positions is not None else layout.position
    if layout.kind == "pose":  # a column-major 4×4 has its translation in its last four numbers' first three
        layout.translation_at = [first_rotation + i for i in ((12, 13, 14) if _column_pose(layout, kwargs["conv"])
                                                              else (3, 7, 11))]
    elif wants_translation and layout.position is not None and not set(layout.position) & set(layout.value_columns):
        # A pose's position is read (and written back in its place, under its
        # own names) by the commands that move poses: --inverse, --after,
        # --delta, --to pose, axes (SPEC §11).
        found = layout.position
        layout.translation_names = [header[c] for c in found] if header else ["tx", "ty", "tz"]
        layout.translation_at = list(range(len(layout.value_columns), len(layout.value_columns) + 3))
        layout.value_columns = layout.value_columns + found
        layout.passthrough = [c for c in layout.passthrough if c not in found]
    for group in layout.also:
        _add_sub(layout, group, kwargs["conv"], wants_translation)
    if extra is not None:
        _read_extra(layout, extra, kwargs.get("time_column"))
    if note := vectors_left_alone(header, layout.passthrough + layout.extras, kwargs["conv"]):
        layout.warnings.append(note)
    return layout


def _column_pose(layout: Layout, conv: Conventions) -> bool:
    return conv.inp.column_major and layout.rotation_width == 16


def _add_sub(layout: Layout, group: Group, conv: Conventions, wants_translation: bool) -> None:
    """One more acted-on group (--group all): its columns are read after the
    others' and written back in their place, under its own prefix."""
    cols, seq = group_seq(group, layout.header, conv)
    at = len(layout.value_columns)
    layout.value_columns = layout.value_columns + cols
    moved = set(cols)
    sub = replace(layout, kind=group.kind, seq=seq, prefix=group.prefix, suffix=group.suffix, position=group.position,
                  quat_names=group.quat_names if group.kind == "quat" else None,
                  degrees=header_unit(layout.header, group.kind, cols, conv), rotation_at=at, rotation_width=len(cols),
                  translation_at=None, translation_names=None, also=[], subs=[], warnings=[], written=None,
                  in_sequence_order=group.kind == "euler")
    if wants_translation and group.position is not None:
        sub.translation_at = list(range(len(layout.value_columns), len(layout.value_columns) + 3))
        sub.translation_names = [layout.header[c] for c in group.position]
        layout.value_columns = layout.value_columns + group.position
        moved |= set(group.position)
    layout.passthrough = [c for c in layout.passthrough if c not in moved]
    layout.subs.append(sub)
    for s in layout.subs:
        s.value_columns, s.passthrough = layout.value_columns, layout.passthrough


def _read_extra(layout: Layout, extra: str, time_column: str | None) -> None:
    """One more value column after the rotation's (see :func:`make_layout`);
    ``"time?"``: the time the schema found, if any (a picture's x axis)."""
    # The schema's time (which --time-column decides when given) is the one
    # every command reads: the same column slerp samples and plot draws against.
    schema = layout.schema
    found = schema.time if schema is not None and schema.time not in layout.value_columns else None
    if extra == "time?":
        if found is None and time_column is None:
            return
        extra = "time"
    if extra == "time":
        column = found if found is not None else \
            find_time_column(layout.header, layout.n_fields, layout.value_columns, time_column)
    else:
        column = resolve_columns(extra, layout.header, layout.n_fields, "--weights")[0]
    if column in layout.value_columns:
        raise StreamError(f"column {column + 1} is the rotation's, not a time or a weight", usage=True)
    layout.written = list(layout.value_columns)
    layout.value_columns = layout.value_columns + [column]
    if extra != "time":  # a time still passes through in its place; a weight is consumed
        layout.passthrough = [c for c in layout.passthrough if c != column]


VECTOR_NAMES = ("ux", "uy", "uz", "vx", "vy", "vz")


def _vectors(first, header, delimiter, n, columns) -> Layout:
    """Rows of two vectors u, v (``ux…vz``, or six numbers) and an optional
    ``weight``: the value columns are u, v, then the weight if any."""
    if columns:
        picked = resolve_columns(columns, header, n)
        if len(picked) not in (6, 7):
            raise StreamError(f"--columns: align needs 6 columns ux,uy,uz,vx,vy,vz (and a weight), "
                              f"given {len(picked)}", usage=True)
    else:
        found = _names.find(header, VECTOR_NAMES, "vector pair") if header else None
        weight = _names.find(header, ("weight",), "weight") if header else None
        if found:
            picked = found + (weight or [])
        elif n in (6, 7):
            picked = list(range(n))
        else:
            raise StreamError(f"cannot tell the vectors in rows of {n} fields: expected ux,uy,uz,vx,vy,vz columns "
                              "(and an optional weight), or rows of 6 numbers (7 with a weight)")
    passthrough = [i for i in range(n) if i not in picked]
    return Layout(delimiter, n, header, None, None, picked, passthrough=passthrough, rotation_width=6)


def _posed_points(first, header, delimiter, **kwargs) -> Layout:
    """rotate's rows: a point x, y, z, a rotation, and for a pose (SPEC §16) a
    position (bound to it, or tx, ty, tz) or 12 columns [R|t]; values are the
    point, the rotation, the position. A camera path's only x, y, z is the point."""
    rotation = make_layout(first, header, delimiter, wants_translation=True, **{**kwargs, "role": "rotation"})
    turned, position = rotation.rotation_columns, None
    if rotation.kind != "pose" and header:
        position = ([rotation.value_columns[i] for i in rotation.translation_at] if rotation.translation_at
                    else _names.groups(header, ("tx", "ty", "tz")).get(""))
    found = _names.groups(header, _names.POINT_NAMES) if header else {}
    points = [cols for cols in found.values() if not set(turned) & set(cols) and cols != position] or \
        ([position] if position else [])
    position = None if position in points else position
    if len(points) != 1:
        raise StreamError("rows for rotate without a rotation argument need a header naming the rotation and "
                          "one point x, y, z beside it" + (f" (found {len(points)} x,y,z groups)" if points else ""))
    n, w = len(header), len(turned)  # a pose's t is at 3, 7, 11 of its 12, after the point
    at = [6, 10, 14] if rotation.kind == "pose" else [3 + w, 4 + w, 5 + w] if position else None
    return Layout(delimiter, n, header, rotation.kind, rotation.seq, points[0] + turned + (position or []),
                  passthrough=[i for i in range(n) if i not in points[0]], degrees=rotation.degrees,
                  warnings=rotation.warnings, rotation_width=w, written=points[0],
                  in_sequence_order=rotation.in_sequence_order, translation_at=at)


def _make_layout(
    first: list[str],
    header: list[str] | None,
    delimiter: str | None,
    *,
    role: str,
    conv: Conventions,
    source_kind: str | None,
    columns: str | None,
    time_column: str | None = None,
    group: str | None = None,
    time_unit: str | None = None,
) -> Layout:
    """Decide the columns from the header (or the first data row) and the
    flags. ``role`` is ``"rotation"``, ``"keyframes"`` (a time, then a
    rotation) or ``"points"`` (x, y, z). With a header, the roles of every
    column are decided once (:func:`~quatcli.io.schema.decide`): the group
    the command acts on (``group``: --group, a label or ``all``) is read,
    and every other column passes through."""
    n = len(header) if header else len(first)
    time_col: list[int] = []
    degrees = None
    by_names = False
    chosen: Group | None = None
    named_group: Group | None = None  # the group --columns names by its names
    schema: Schema | None = None
    also: list[Group] = []
    notes: list[str] = []
    if role == "vectors":
        return _vectors(first, header, delimiter, n, columns)
    if columns:
        if group is not None:
            raise StreamError("--columns and --group both say which columns to read: give one", usage=True)
        picked = resolve_columns(columns, header, n)
        if role == "points":
            if len(picked) != 3:
                raise StreamError(f"--columns: points need 3 columns x,y,z, given {len(picked)}", usage=True)
            kind, seq = None, None
        else:
            named = named_columns(columns, picked, header, source_kind, conv)
            by_names = bool(named)
            if named:
                kind, picked, seq, named_group = named
            else:
                kind = kind_by_count(len(picked), source_kind)
                seq = conv.input_seq if kind == "euler" else None
            if len(picked) not in count(kind):
                raise StreamError(f"--columns: {kind} needs {' or '.join(map(str, count(kind)))} columns, "
                                  f"given {len(picked)}", usage=True)
    elif role == "points":
        found = _names.find(header, _names.POINT_NAMES) if header else None
        if found is None and n != 3:
            raise StreamError(f"cannot tell the point in rows of {n} fields: expected x,y,z columns "
                              "(a header naming x, y, z, or --columns)")
        picked, kind, seq = found or [0, 1, 2], None, None
    else:
        schema = _schema(header, first, n, source_kind, time_column, time_unit, None, conv, role) if header else None
        groups = schema.groups if schema is not None else []
        if groups:
            chosen, also, notes = _choose(groups, group, header, role)
            picked, seq = group_seq(chosen, header, conv)
            kind, by_names = chosen.kind, True
            if chosen.spelling == "mavlink":
                notes.append("read the columns " + ", ".join(header[c] for c in chosen.columns) +
                             " as MAVLink's q1…q4 = w, x, y, z; for x, y, z, w data, name the columns by "
                             "position (--columns) with --scalar-last")
        else:
            if group is not None:
                raise StreamError(f"--group {group}: the header names no rotation group ({', '.join(header or [])})",
                                  usage=True)
            for found, missing in partial_quaternions(header, set()) if header else []:
                raise StreamError(f"the header names {', '.join(found)} but no {missing}: a quaternion needs all "
                                  "four; name the missing column, or the rotation's columns with --columns", usage=True)
            said = "".join(f" ({n})" for n in schema.notes) if schema is not None else ""
            if header and position_groups(header, set()):
                raise StreamError(f"no rotation columns in the header ({', '.join(header)}){said}: x,y,z are a "
                                  "point's (to turn points, use quatcli rotate ROT), or name the rotation's "
                                  "columns with --columns")
            # Without a header, text in the first row (a label, an ISO time)
            # is passed through and the rotation read from the numbers.
            candidates = schema.by_position() if schema is not None else \
                [i for i, f in enumerate(first) if is_number(f)]
            if role == "keyframes":
                time_col = [find_time_column(header, n, [], time_column, candidates)]
            rest = [i for i in candidates if i not in time_col]
            if not rest:
                raise StreamError(f"the first row holds no numbers ({', '.join(first)}): expected a rotation "
                                  "(a header line with known names is read as one; --no-header says there is none)")
            if header is None and source_kind is None and role == "rotation":
                _refuse_ros_echo(first, rest)
            kind = kind_by_count(len(rest), source_kind)
            if len(rest) not in count(kind):
                raise StreamError(f"{kind} needs {' or '.join(map(str, count(kind)))} numbers a row, "
                                  f"the rows have {len(rest)} (name the columns with --columns)")
            picked, seq = rest, (conv.input_seq if kind == "euler" else None)
    if role != "points" and chosen is None:
        if header:
            schema = _schema(header, first, n, source_kind, time_column, time_unit, picked, conv, role)
        else:  # no names: the roles of positions (the rotation by count, a time by --time-column)
            schema = decide([f"column{i + 1}" for i in range(n)], first, time_column=time_col[0] if time_col else None,
                            time_unit=time_unit, preset_unit=preset_time_unit(conv), acted=picked, acted_label="(by position)" if not columns else "--columns")
    if role == "keyframes" and not time_col:
        if schema is not None and schema.time is not None and time_column is None:
            time_col = [schema.time]
        else:
            time_col = [find_time_column(header, n, picked, time_column)]
        if time_col[0] in picked:
            raise StreamError(f"--time-column: column {time_col[0] + 1} is one of the rotation's", usage=True)
    if role != "points":
        degrees = header_unit(header, kind, picked, conv)
    value_columns = time_col + picked
    passthrough = [i for i in range(n) if i not in value_columns]
    extras: list[int] = []
    keyframe_roles: dict[int, str] = {}
    exact: list[int] = []
    if role == "keyframes":
        # SPEC §8, §11: every other column of a keyframe comes out at each
        # sample, each as its role says: other rotation groups as rotations,
        # numbers, positions, angles and time copies interpolated (angles on
        # the circle, copies regenerated), counters and text held.
        roles = {r.index: r.role for r in schema.roles} if schema is not None else {}
        also = [g for g in schema.groups if g is not chosen] if schema is not None else []
        in_groups = {c for g in also for c in g.columns}
        extras = [i for i in passthrough if i < len(first) and is_number(first[i]) and i not in in_groups
                  and roles.get(i) not in ("counter", "time")]
        passthrough = [i for i in passthrough if i not in extras and i not in in_groups]
        keyframe_roles = {i: roles.get(i, "number") for i in extras}
        ticks = schema is not None and schema.time == time_col[0] and schema.time_unit != "s"
        # Integer stamps (ns since 1970) are exact as text, never as a float:
        # the time and its integer copies are read as text too (last of the
        # passthrough, not written there), and written back as integers.
        # A split time (ROS 2's sec + nanosec) is read as text whole: both columns.
        split = [schema.nanosec] if ticks and schema.nanosec is not None else []
        exact = (time_col + split if ticks and _integer(first[time_col[0]]) else []) + \
            [i for i in extras if keyframe_roles[i] == "time copy" and _integer(first[i])]
        passthrough = [i for i in passthrough if i not in split] + exact
    layout = Layout(delimiter, n, header, kind, seq, value_columns + extras, bool(time_col), passthrough, degrees)
    layout.extras = extras
    layout.exact = exact
    layout.nanosec = exact[1] if role == "keyframes" and schema is not None and schema.nanosec is not None and \
        exact[1:2] == [schema.nanosec] else None
    layout.extra_roles = [keyframe_roles.get(i, "number") for i in extras]
    layout.extra_forms = [None if _integer(first[i]) else _decimals(first[i]) for i in extras]
    layout.in_sequence_order = kind == "euler" and by_names
    layout.warnings += notes + (schema.notes if schema is not None and chosen is not None else [])
    layout.schema = schema
    if chosen is not None:
        layout.prefix, layout.suffix = chosen.prefix, chosen.suffix
        layout.position = chosen.position
    elif named_group is not None and named_group.prefix[-1:] in (".", "_", "/", " ", ""):
        # As --group names them (a.Z1); a camel-case step (DesRoll) is no prefix of new names.
        layout.prefix, layout.suffix = named_group.prefix, named_group.suffix
    if (chosen or named_group) is not None and kind == "quat":
        layout.quat_names = (chosen or named_group).quat_names
    layout.also = also
    return layout


def _refuse_ros_echo(first: list[str], numbers: list[int]) -> None:
    """A headerless row that starts as ``ros2 topic echo --csv`` writes a
    stamped message (its header's stamp sec and nanosec, then frame_id, then
    the fields in order, no names) is refused, not read by count: the
    stamps would be taken into the rotation (SPEC §18)."""
    if len(first) < 4 or numbers[:2] != [0, 1] or is_number(first[2]) or \
            not (_integer(first[0]) and _integer(first[1]) and 0 <= float(first[1]) < 1e9):
        return
    texts = [i for i, f in enumerate(first) if not is_number(f)]
    tail = len(first) - 1 - texts[-1]  # the numbers after the last text field (child_frame_id's, if any)
    at = texts[-1] + 2
    if tail == 7:  # geometry_msgs/Pose (PoseStamped, TransformStamped): position, then quaternion x,y,z,w
        said = f"--columns {','.join(map(str, range(at + 3, at + 7)))} --scalar-last --position-columns " \
               f"{','.join(map(str, range(at, at + 3)))}"
    elif tail == 4:  # geometry_msgs/QuaternionStamped
        said = f"--columns {','.join(map(str, range(at, at + 4)))} --scalar-last"
    else:
        said = "--columns naming the quaternion's x,y,z,w, with --scalar-last"
    raise StreamError(f"a headerless row that starts as ros2 topic echo --csv writes a stamped message (sec "
                      f"{first[0]}, nanosec {first[1]}, frame_id {first[2]!r}, then its fields in order, no names): "
                      f"which columns hold the rotation is not sure; say it: {said}")


def _schema(header, first, n, source_kind, time_column, time_unit, acted, conv, role) -> Schema:
    given = resolve_columns(time_column, header, n, "--time-column") if time_column is not None else None
    if given is not None and len(given) != 1:
        raise StreamError(f"--time-column takes one column, given {time_column!r}", usage=True)
    return decide(header, first, source_kind=source_kind, time_column=given[0] if given else None,
                  time_unit=time_unit, acted=acted, preset_unit=preset_time_unit(conv),
                  # Keyframes read a split stamp whole; the commands that match rows by
                  # one time column's text take the record time, the split stamp a copy.
                  split_time=role == "keyframes")


def _describe(group: Group, names: list[str]) -> str:
    # A group whose name is only pandas' repeat mark (qw.1, …) is named by its
    # columns: ".1 (quat)" names nothing a reader can find in the header.
    if group.label and group.label != group.suffix:
        return f"{group.label} ({group.kind})"
    return ",".join(names[c] for c in sorted(group.columns))


def _choose(groups: list[Group], wanted: str | None, names: list[str], role: str) -> tuple[Group, list[Group], list[str]]:
    """The group a command acts on, the others it acts on too (--group
    all), and what to say about it: with several groups and no choice, the
    preferred one (SPEC §4) and one warning naming the others."""
    if wanted is not None and wanted.lower() == "all":
        return groups[0], groups[1:], []
    if wanted is not None:
        found = [g for g in groups if g.label.lower() == wanted.strip().rstrip("._/ ").lower()] or \
            [g for g in groups if g.body.lower() == wanted.strip().rstrip("._/ ").lower()]
        if not found:
            raise StreamError(f"--group {wanted}: no rotation group of that name; the header has "
                              f"{'; '.join(_describe(g, names) for g in groups)}", usage=True)
        return found[0], [], []
    chosen, others = preferred(groups)
    notes = []
    if others:
        notes.append(f"the rows hold {len(groups)} rotation groups: read {_describe(chosen, names)}; "
                     f"{'; '.join(_describe(g, names) for g in others)} "
                     f"{'pass' if len(others) > 1 else 'passes'} through unchanged "
                     "(--group NAME picks one, --group all acts on each; --columns names columns)")
    return chosen, [], notes
