"""Trajectory files by name (SPEC §12): TUM, KITTI and EuRoC as evo reads
them, by position. Reading one is reading its columns under their names
(a TUM file's, whatever its header says); writing one is picking, from a
row's blocks, the time, the position and the rotation by their names, in
the format's own order and form, and nothing else.

- TUM: ``timestamp tx ty tz qx qy qz qw``, spaces, a ``# `` header comment.
- KITTI: the 12 numbers of [R|t] row-major, spaces, no header, no time.
- EuRoC: ``#timestamp,p_RS_R_x [m],…,q_RS_w [],q_RS_x [],…``, commas, ns stamps.
"""

from __future__ import annotations

from dataclasses import dataclass
from decimal import ROUND_HALF_UP, Decimal

import numpy as np

from .numbers import integer_slots
from .rows import TextSlots
from .schema import TIME_UNITS
from .table import Block


@dataclass(frozen=True)
class Trajectory:
    name: str
    names: tuple[str, ...]
    delimiter: str
    header_prefix: str | None  # None: no header line
    #: The rotation's kind and the order its columns are written in.
    kind: str
    order: tuple[str, ...]
    timed: bool
    #: The unit its stamps are written in.
    time_unit: str = "s"


TUM = Trajectory("tum", ("timestamp", "tx", "ty", "tz", "qx", "qy", "qz", "qw"), " ", "# ", "quat",
                 ("qx", "qy", "qz", "qw"), True)
KITTI = Trajectory("kitti", tuple(f"r{i}{j}" if j < 4 else "" for i in (1, 2, 3) for j in (1, 2, 3, 4)), " ", None,
                   "pose", (), False)
EUROC = Trajectory("euroc", ("timestamp", "p_RS_R_x [m]", "p_RS_R_y [m]", "p_RS_R_z [m]", "q_RS_w []", "q_RS_x []",
                             "q_RS_y []", "q_RS_z []"), ",", "#", "quat", ("qw", "qx", "qy", "qz"), True, "ns")
TRAJECTORIES = {t.name: t for t in (TUM, KITTI, EUROC)}
#: The names a format's files are read with when their own header is not
#: to be trusted (``--in-format``): KITTI's are found by count.
READ_AS = {"tum": list(TUM.names), "euroc": list(EUROC.names)}


def is_tum(header: list[str] | None, prefix: str) -> bool:
    """Whether a stream's header is TUM's own comment header."""
    return prefix.startswith("#") and header is not None and [h.strip().lower() for h in header] == list(TUM.names)


class Picker:
    """Picks a trajectory's columns out of a row's blocks, by their names:
    ``time`` (the time column's), ``position`` (the three position names),
    the rotation's block by its kind. ``time_unit`` is the stream's (EuRoC
    writes ns)."""

    def __init__(self, trajectory: Trajectory, time: str | None, position: list[str] | None, time_unit: str = "s"):
        self.trajectory, self.time, self.position, self.time_unit = trajectory, time, position, time_unit

    def missing(self) -> str | None:
        """What the rows lack to be written so, or None."""
        if self.trajectory.timed and self.time is None:
            return "time column"
        if self.trajectory.kind == "quat" and self.position is None:
            return "position (tx,ty,tz, x,y,z, p_*_x, a pose row)"
        return None

    def __call__(self, blocks: list[Block]) -> list[Block]:
        if self.trajectory.kind == "pose":
            return [b for b in blocks if b.kind == "pose"]
        out = [self._time(blocks)] if self.trajectory.timed else []
        out += [_column(blocks, name) for name in self.position]
        rotation = next(b for b in blocks if b.kind == "quat")
        components = [_component(n) for n in rotation.names]
        order = [components.index(n) for n in self.trajectory.order]
        out.append(Block("quat", list(self.trajectory.order), rotation.values[:, order]))
        return out

    def _time(self, blocks: list[Block]) -> Block:
        """The time in the format's own unit (TUM seconds, EuRoC ns), converted
        from the digits as written, exactly: 1305031098.6659 s is
        1305031098665900000 ns, and 1403715524907143168 ns 1403715524.907143168 s."""
        block = _column(blocks, self.time)
        if self.time_unit == self.trajectory.time_unit:
            return block
        texts = [r[0] for r in block.values] if block.kind == "text" else [repr(float(v)) for v in block.values[:, 0]]
        shift = round(np.log10(TIME_UNITS[self.time_unit] / TIME_UNITS[self.trajectory.time_unit]))
        if shift < 0:
            return Block("text", [self.time], [[shifted_decimal(text, -shift)] for text in texts])
        stamps = np.array([decimal_ticks(text, shift) for text in texts], dtype=np.int64)
        return Block("text", [self.time], TextSlots([integer_slots(stamps)]))


def shifted_decimal(text: str, digits: int) -> str:
    """A decimal divided by 10^digits, in its own digits: ``1403715524907143168``
    ns is ``1403715524.907143168`` s."""
    t = text.strip()
    if "e" in t.lower():  # 1.403715529112143517e+09: its digits, not a float's
        return _plain(Decimal(t).scaleb(-digits))
    sign = "-" if t.startswith("-") else ""
    whole, _, fraction = t.lstrip("+-").partition(".")
    whole = whole.rjust(digits + 1, "0")
    head, tail = whole[:-digits].lstrip("0") or "0", (whole[-digits:] + fraction).rstrip("0")
    return sign + head + ("." + tail if tail else "")


def _plain(value: Decimal) -> str:
    """A decimal in positional digits, without trailing zeros."""
    text = format(value, "f")
    return text.rstrip("0").rstrip(".") if "." in text else text


def decimal_ticks(text: str, digits: int) -> int:
    """A decimal written in seconds (or ms, µs) as an integer of 10^-digits of
    it, exact from its digits, rounded half up past them."""
    t = text.strip()
    if "e" in t.lower():
        return int(Decimal(t).scaleb(digits).to_integral_value(ROUND_HALF_UP))
    sign = -1 if t.startswith("-") else 1
    whole, _, fraction = t.lstrip("+-").partition(".")
    kept, rest = (fraction + "0" * digits)[:digits], fraction[digits:]
    value = int(whole or "0") * 10**digits + int(kept or "0") + (1 if rest[:1] >= "5" and rest else 0)
    return sign * value


def _component(name: str) -> str:
    """A quaternion column's component, whatever its group's prefix or
    repeat mark: ``q_RS_qw`` and ``qw.1`` are ``qw``."""
    base = name.rsplit(".", 1)[0] if name.rsplit(".", 1)[-1].isdigit() else name
    return base[-2:]


def _column(blocks: list[Block], name: str) -> Block:
    """The column called ``name`` among the blocks, as a block of its own."""
    for block in blocks:
        if name in block.names:
            j = block.names.index(name)
            if block.kind in ("text", "trailer"):
                values = block.values.select(j, j + 1) if isinstance(block.values, TextSlots) else \
                    [row[j:j + 1] for row in block.values]
                return Block("text", [name], values)
            return Block(block.kind, [name], block.values[:, j:j + 1])
    raise KeyError(name)
