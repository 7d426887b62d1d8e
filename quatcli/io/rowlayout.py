"""The layout of a stream's rows, as data: which columns a command reads,
in which order, and which pass through (made by :func:`quatcli.io.layout.make_layout`)."""

from __future__ import annotations

from dataclasses import dataclass, field

from .kinds import columns, pose_names
from .schema import Group, Schema


@dataclass
class Layout:
    """Where things are in each row. ``value_columns`` are the numeric
    columns the command reads, in the order it wants them (time first for
    keyframes, then the rotation's components, or the point's x, y, z);
    ``passthrough`` the others, written back unchanged in their places.
    ``degrees`` is the unit the header names for the angle columns (None:
    the command line's)."""

    delimiter: str | None  # None: runs of whitespace
    n_fields: int
    header: list[str] | None
    kind: str | None  # the rotation's kind; None for points
    seq: str | None
    value_columns: list[int]
    has_time: bool = False
    passthrough: list[int] = field(default_factory=list)
    degrees: bool | None = None
    #: Said once when the stream starts (how ambiguous names were read).
    warnings: list[str] = field(default_factory=list)
    #: How many values after the time are the rotation's; where in the
    #: values a translation tx, ty, tz is (a pose row, or named columns).
    rotation_width: int = 0
    translation_at: list[int] | None = None
    #: The translation's own column names when they are not tx, ty, tz (a
    #: position x, y, z read to be re-expressed in other axes).
    translation_names: list[str] | None = None
    #: Columns the output's own replace, when not all value columns (rotate
    #: per row reads a rotation it passes through, and writes the point).
    written: list[int] | None = None
    #: A last passthrough column written on its own line after its row
    #: (COLMAP's POINTS2D line), not beside it.
    trailer: bool = False
    #: Keyframes' other numeric columns, read as the last values (interpolated).
    extras: list[int] = field(default_factory=list)
    #: Euler columns found by their names (Z1, Y2, X3; yaw, pitch, roll) are
    #: picked in the sequence's own order: a preset's written order (Unity's
    #: x, y, z) no longer applies to them.
    in_sequence_order: bool = False
    #: The roles of every column (a stream with a header), for --explain
    #: and for the commands that treat each role its own way (slerp).
    schema: Schema | None = None
    #: The acted-on group's prefix (its output columns carry it: ``a.Z1``)
    #: and the position bound to it (a pose), when the header names them.
    prefix: str = ""
    suffix: str = ""
    #: The acted-on quaternion's own column names (w, x, y, z) when they are
    #: not ``qw…qz`` (``field.orientation.x…w``): a quaternion output keeps them.
    quat_names: list[str] | None = None
    position: list[int] | None = None
    #: More groups acted on, each as the first (--group all): their layouts
    #: share the rows' values, each reading its own slice (``rotation_at``).
    also: list[Group] = field(default_factory=list)
    subs: list["Layout"] = field(default_factory=list)
    #: Where in the values the rotation starts (after the time, if any).
    rotation_at: int = 0
    #: Keyframes: columns also read as text, exact (integer stamps): the
    #: last passthrough columns, which are not written as passed through.
    exact: list[int] = field(default_factory=list)
    #: Keyframes: the nanoseconds column of a split time (ROS 2's
    #: ``stamp.sec`` + ``stamp.nanosec``), second of ``exact``; None without.
    nanosec: int | None = None
    #: Keyframes: each extra's role (number, position, angle, time copy),
    #: and its form in the first row (None: an integer; else its decimals).
    extra_roles: list[str] = field(default_factory=list)
    extra_forms: list[int | None] = field(default_factory=list)
    #: --where (SPEC §17): the rows kept, an engine.where.RowFilter, or None.
    where: object | None = None

    def output_names(self, targets, conv) -> list[str]:
        """The names of the output's own columns for ``targets`` (SPEC §5,
        §11, §18): the group's prefix and suffix around quatcli's names
        (``a.Z1``), and a quaternion under the input's own names where it
        had them, in the order the switches say (``--scalar-last``)."""
        out = []
        for kind in targets:
            if kind == "quat" and self.quat_names:
                w, x, y, z = self.quat_names
                out += [x, y, z, w] if conv.scalar_last else [w, x, y, z]
                continue
            out += [f"{self.prefix}{n}{self.suffix}" for n in (pose_names(conv) if kind == "pose"
                                                               else columns(kind, conv))]
        return out

    @property
    def shown(self) -> list[int]:
        """The passthrough columns written beside the row: not the trailer
        (on its own line), not the time read as text (keyframes' integer
        stamps, written by the command itself)."""
        hidden = int(self.trailer) + len(self.exact)
        return self.passthrough[:len(self.passthrough) - hidden]

    @property
    def rotation_columns(self) -> list[int]:
        return self.value_columns[self.rotation_at:self.rotation_at + self.rotation_width]

    @property
    def default_anchor(self) -> int:
        """The input column the output's own columns stand in place of, when
        they do not say (the first column the command reads and replaces)."""
        own = self.written if self.written is not None else (
            self.rotation_columns if self.rotation_width else
            self.value_columns[1:] if self.has_time else self.value_columns)
        return min(own, default=0)

    def arrange(self, anchors: list[int | None]) -> list[tuple[str, int, int]]:
        """The output's order, nothing moved (SPEC §11): ``("own", i, i)`` for
        the command's i-th part, which stands at the input column
        ``anchors[i]`` (None: :attr:`default_anchor`), and ``("text", a, b)``
        for the passthrough columns ``passthrough[a:b]`` (the trailer left out)."""
        items = [((c, 1, k), ("text", k)) for k, c in enumerate(self.shown)]
        items += [((self.default_anchor if a is None else a, 0, i), ("own", i)) for i, a in enumerate(anchors)]
        out: list[tuple[str, int, int]] = []
        for _, (what, k) in sorted(items):
            if what == "text" and out and out[-1][0] == "text" and out[-1][2] == k:
                out[-1] = ("text", out[-1][1], k + 1)
            else:
                out.append((what, k, k + 1) if what == "text" else (what, k, k))
        return out

    def column_name(self, index: int) -> str:
        """How a message names a column: its header name, or its position."""
        return f"column {self.header[index]!r}" if self.header else f"column {index + 1}"

    @property
    def time_unit(self) -> str:
        """The unit of the time column the schema found (s without one)."""
        return self.schema.time_unit if self.schema is not None else "s"

    @property
    def time_name(self) -> str:
        return self.column_name(self.value_columns[0]) if self.has_time else ""
