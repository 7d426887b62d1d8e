"""How a keyframe stream's columns are read and written around the
rotation (SPEC §11): the time and its unit (:class:`Clock`), the other
numeric columns by role (:class:`Extras`: angles on the circle, time copies
regenerated), the names and places of the output's own columns."""

from __future__ import annotations

import re
from dataclasses import replace

import click
import numpy as np

from ..io.kinds import below_full
from ..io.numbers import integer_slots
from ..io.rows import TextSlots
from ..io.schema import TIME_UNITS
from ..io.table import Block


_STEP = re.compile(r"^\s*([0-9.eE+-]+)\s*(s|ms|us|µs|μs|ns)?\s*$")


UNIT_NAMES = {"s": "s", "ms": "ms", "us": "µs", "ns": "ns"}


def time_text(t: float) -> str:
    """A time in a message, in its shortest round-trip form."""
    return repr(float(t) + 0.0).removesuffix(".0")


def parse_step(text: str | None, unit: str) -> float | None:
    """--step's value in ticks of the time column: a bare number is in its
    unit, one with a suffix (``20ms``) in that unit."""
    return None if text is None else parse_duration(text, unit, "--step")


def parse_duration(text: str, unit: str, option: str, *, zero: bool = False) -> float:
    """A time given on the command line (--step, --match-time, --delta-time)
    in ``unit``: a bare number is already in it, one with a suffix (``20ms``,
    ``0.5s``) in the suffix's unit. Above 0, or from 0 with ``zero``."""
    m = _STEP.match(text)
    try:
        value = float(m.group(1)) if m else float("nan")
    except ValueError:
        value = float("nan")
    if not m or not np.isfinite(value) or value < 0 or (value == 0 and not zero):
        raise click.BadParameter(f"expected a {'' if zero else 'positive '}time"
                                 f"{' from 0' if zero else ''}, optionally with a unit (20ms, 0.5s), found {text!r}",
                                 param_hint=option)
    given = {"µs": "us", "μs": "us"}.get(m.group(2), m.group(2))
    return value if given is None else value * TIME_UNITS[given] / TIME_UNITS[unit]


class Clock:
    """The time column of one stream: its unit, whether its stamps are
    integers, and the origin (the first key's own stamp) that times are
    kept relative to."""

    def __init__(self, layout, *, step_text: str | None, fps: float | None):
        self.unit = layout.time_unit
        self.per_second = 1.0 / TIME_UNITS[self.unit]   # ticks a second
        self.name = layout.header[layout.value_columns[0]] if layout.header else "time"
        self.integer = bool(layout.exact) and layout.exact[0] == layout.value_columns[0]
        #: A split time: whole seconds in the time column, nanoseconds in this one (ROS 2).
        self.nanosec = layout.nanosec if self.integer else None
        self.names = [self.name] + ([layout.header[self.nanosec]] if self.nanosec is not None else [])
        self.origin: int | float | None = None
        self.step = parse_step(step_text, self.unit) if step_text is not None else \
            (self.per_second / fps if fps is not None else None)
        if self.integer and self.step is not None and self.step < 1:
            raise click.UsageError(
                f"the time column {self.name!r} holds integer stamps in {UNIT_NAMES[self.unit]}: a step of "
                f"{self.step:g} {UNIT_NAMES[self.unit]} is below one tick, and samples would share a time "
                "(give a longer --step or a lower --fps)")

    def stamps(self, exact) -> list[int] | None:
        """Integer stamps from the rows' exact text (a split time's seconds
        and nanoseconds as one ns count), or None when the time is no integer."""
        if not self.integer:
            return None
        if self.nanosec is not None:
            return [int(row[0]) * 1_000_000_000 + int(row[1]) for row in exact]
        return [int(row[0]) for row in exact]

    def offsets(self, floats: np.ndarray, texts: list[int] | None) -> np.ndarray:
        """Key times as offsets from the origin, exact for integer stamps."""
        if self.integer:
            exact = np.array(texts, dtype=np.int64)
            if self.origin is None:
                self.origin = int(exact[0])
            return (exact - np.int64(self.origin)).astype(np.float64)
        if self.origin is None:
            self.origin = 0.0
        return floats

    def offset(self, t: float) -> float:
        """A time given on the command line (--start, --end, --at) as an offset."""
        return float(t) - (self.origin or 0)

    def block(self, offsets: np.ndarray, anchor: int | None) -> Block:
        if self.integer:
            stamps = np.int64(self.origin) + np.round(offsets).astype(np.int64)
            if self.nanosec is not None:  # written back split: seconds, and nanoseconds in 0..999999999
                seconds, nanoseconds = np.divmod(stamps, np.int64(1_000_000_000))
                return Block("text", self.names, TextSlots([integer_slots(seconds), integer_slots(nanoseconds)]),
                             anchor=anchor)
            return Block("text", [self.name], TextSlots([integer_slots(stamps)]), anchor=anchor)
        return Block("time", [self.name], offsets[:, None], anchor=anchor)

    def text(self, offset: float) -> str:
        if self.nanosec is not None:
            seconds, nanoseconds = divmod(int(self.origin + round(offset)), 1_000_000_000)
            return f"{seconds}.{nanoseconds:09d} s"
        return str(int(self.origin + round(offset))) if self.integer else time_text(offset)

    def prepare(self, layout):
        """For a split time: each chunk's time values made one number, the
        whole seconds' ns plus the nanoseconds (so keys 1 s apart with
        equal seconds are never "the same time"); a nanoseconds field
        that is no integer in 0..999999999 is the row's error. None otherwise."""
        if self.nanosec is None:
            return None
        at = layout.passthrough.index(self.nanosec)
        name = self.names[1]

        def prepare(chunk) -> None:
            if chunk.text is None or not len(chunk.lines):
                return
            cells = [row[0] for row in (chunk.text.select(at, at + 1) if hasattr(chunk.text, "select")
                                        else [r[at:at + 1] for r in chunk.text])]
            nanoseconds = np.full(len(cells), np.nan)
            for i, cell in enumerate(cells):
                text = cell.strip()
                if re.fullmatch(r"\d{1,9}", text):
                    nanoseconds[i] = int(text)
                elif i not in chunk.errors:
                    chunk.errors[i] = f"{name!r} must be an integer count of nanoseconds, 0 to 999999999, " \
                                      f"found {text!r}"
            chunk.values[:, 0] = chunk.values[:, 0] * 1e9 + nanoseconds

        return prepare


def rate_names(rates: str | None, conv) -> list[str]:
    """Angular rates are per second whatever the time's unit (SPEC §11)."""
    if not rates:
        return []
    unit = "deg/s" if conv.degrees else "rad/s"
    return [f"wx[{unit}]", f"wy[{unit}]", f"wz[{unit}]"]


def sub_conventions(sub, conv):
    """How another rotation group is read and written back: as it came, in
    the input's own conventions and order."""
    own = replace(conv.inp, reading=None, frame=None, angle_order=None)
    return replace(own, degrees=sub.degrees) if sub.degrees is not None else own


def positive_range(raw: np.ndarray, period) -> np.ndarray:
    """For each column of angles (n, m), whether the input writes it in
    [0, period) rather than (−½, ½]·period: some value past half a turn,
    none below 0 (a heading, ArduPilot's yaw)."""
    return (raw > np.asarray(period) / 2).any(axis=0) & (raw >= 0).all(axis=0)


def on_circle(angles: np.ndarray, period, positive: np.ndarray) -> np.ndarray:
    """Angles wrapped into the range each column uses: [0, period) where
    ``positive``, (−½, ½]·period elsewhere."""
    p = np.asarray(period, dtype=np.float64)
    wrapped = np.where(positive, below_full(np.mod(angles, p), p), -(np.mod(-angles + p / 2, p) - p / 2))
    return np.where(wrapped == -p / 2, p / 2, wrapped) + 0.0


class Extras:
    """The keyframes' other numeric columns by role: angles unwrapped across
    keys (and chunks) and written back in the range the input uses; time
    copies regenerated as the same offset from their first key."""

    def __init__(self, layout, conv, clock: Clock):
        self.roles = layout.extra_roles
        self.columns = layout.extras
        schema = layout.schema
        units = {r.index: r.unit for r in schema.roles} if schema is not None else {}
        default = "deg" if conv.inp.degrees else "rad"
        self.angles = [i for i, r in enumerate(self.roles) if r == "angle"]
        self.period = np.array([360.0 if (units.get(self.columns[i]) or default) == "deg" else 2 * np.pi
                                for i in self.angles])
        self.unwrap = Unwrapper(self.period)  # one path across chunks
        self.positive: np.ndarray | None = None  # per angle: written in [0, period) rather than (−½, ½]
        self.copies = [i for i, r in enumerate(self.roles) if r == "time copy"]
        # Ticks of the copy per tick of the time; a copy whose unit nothing says has the time's.
        self.ratio = np.array([1.0 / (TIME_UNITS[units[self.columns[i]]] * clock.per_second)
                               if units.get(self.columns[i]) in TIME_UNITS else 1.0 for i in self.copies])
        #: How each copy is written: None for integers, else its decimals as the input writes them.
        self.forms = [layout.extra_forms[i] for i in self.copies]
        self.copy_first: np.ndarray | None = None
        self.first_offset: float | None = None
        self.exact: dict[int, int] = {}
        # Split copies (another message's sec + nanosec): copy index of the seconds → of the nanoseconds.
        where = {self.columns[j]: k for k, j in enumerate(self.copies)}
        self.split = {where[s]: where[n] for s, n in (schema.split_copies if schema is not None else [])
                      if s in where and n in where}

    def read(self, extra: np.ndarray, offsets: np.ndarray) -> np.ndarray:
        """A chunk of keys' extras as they are interpolated."""
        if self.angles and len(extra):
            raw = extra[:, self.angles]
            if self.positive is None:
                self.positive = positive_range(raw, self.period)
            extra = extra.copy()
            extra[:, self.angles] = self.unwrap(raw)
        if self.copies and self.copy_first is None and len(extra):
            self.copy_first, self.first_offset = extra[0, self.copies].copy(), float(offsets[0])
        return extra

    def exact_first(self, texts: dict[int, str]) -> None:
        """The first key's integer copies as written: kept exact (a ns stamp
        is no float), their offsets added to them as integers."""
        self.exact = {k: int(texts[self.columns[j]]) for k, j in enumerate(self.copies)
                      if self.columns[j] in texts}

    def write(self, numbers: np.ndarray, offsets: np.ndarray) -> np.ndarray:
        """Interpolated extras as written: angles wrapped, copies regenerated."""
        if not (self.angles or self.copies) or not len(numbers):
            return numbers
        out = numbers.copy()
        if self.angles:
            out[:, self.angles] = on_circle(out[:, self.angles], self.period, self.positive)
        if self.copies:
            copies = self.copy_first + self._moved(offsets)
            out[:, self.copies] = np.column_stack([np.round(copies[:, k], d) if d is not None else copies[:, k]
                                                   for k, d in enumerate(self.forms)])
        return out

    def _split(self, k: int, offsets: np.ndarray, stamps: np.ndarray) -> np.ndarray:
        """A split copy's seconds or nanoseconds, moved as one ns stamp: the
        nanoseconds carry into the seconds, and stay in 0..999999999."""
        seconds = k if k in self.split else next((s for s, n in self.split.items() if n == k), None)
        if seconds is None or seconds not in self.exact or self.split[seconds] not in self.exact:
            return stamps
        n = self.split[seconds]
        whole = np.int64(self.exact[seconds]) * np.int64(1_000_000_000) + np.int64(self.exact[n]) + \
            np.round(self._moved(offsets)[:, n]).astype(np.int64)
        return np.divmod(whole, np.int64(1_000_000_000))[0 if k == seconds else 1]

    def _moved(self, offsets: np.ndarray) -> np.ndarray:
        """How far each time copy moved from its first key, in its own ticks."""
        return (offsets[:, None] - self.first_offset) * self.ratio

    def blocks(self, numbers: np.ndarray, offsets: np.ndarray, names: list[str]) -> list[Block]:
        """The extras of samples at ``offsets`` as written, each in its
        column's place: a time copy keeps its own form (an integer stamp
        stays an exact integer), every other extra is a number."""
        numbers = self.write(numbers, offsets)
        out = []
        for j, column in enumerate(self.columns):
            values = numbers[:, j:j + 1]
            if self.roles[j] != "time copy":
                out.append(Block("extras", [names[column]], values, anchor=column))
                continue
            k = self.copies.index(j)
            if self.forms[k] is None:
                stamps = np.int64(self.exact[k]) + np.round(self._moved(offsets)[:, k]).astype(np.int64) \
                    if k in self.exact else np.round(values[:, 0]).astype(np.int64)
                stamps = self._split(k, offsets, stamps)
                out.append(Block("text", [names[column]], TextSlots([integer_slots(stamps)]), anchor=column))
            else:
                out.append(Block("time", [names[column]], values, anchor=column))
        return out


def keyframe_parts(layout, targets, conv, rates, method: str = "slerp") -> list[tuple[int | None, list[str]]]:
    """The output's own parts, each in its input column's place (SPEC §11):
    the time under its own name, the rotation (and rates) under the group's
    prefix, each extra, each other group under its own names."""
    time = layout.value_columns[0]
    names = layout.header or [f"column{c + 1}" for c in range(layout.n_fields)]
    own = layout.output_names(targets, conv)
    from .teaching import EXTRA_NAMES, check_teaching

    check_teaching(method, targets, rates, len(layout.subs))
    stamp = [names[time], names[layout.nanosec]] if layout.nanosec is not None else \
        [names[time] if layout.header else "time"]
    parts = [(time, stamp), (None, own + EXTRA_NAMES.get(method, []))]
    if rates:
        parts.append((None, rate_names(rates, conv)))
    moved = pose_position(layout, targets)
    parts += [(c, [names[c]]) for c in layout.extras if c not in moved]
    parts += [(c, [names[c]]) for sub in layout.subs for c in sub.rotation_columns]
    return parts


def pose_position(layout, targets) -> list[int]:
    """--to pose: the keyframes' position columns (tx, ty, tz beside the
    rotation) that go into the [R|t] rows instead of their own places.
    Checked here, before any header is written: --to pose without a
    position is bad usage."""
    if "pose" not in targets:
        return []
    position = layout.position or []
    if len(position) != 3 or not set(position) <= set(layout.extras):
        raise click.UsageError("--to pose needs a translation: keyframes with tx,ty,tz (or x,y,z) columns beside "
                               "the rotation")
    return list(position)


class Unwrapper:
    """--unwrap: adds whole turns so that no angle jumps by more than half a
    turn from one row to the next, across the chunks of a stream."""

    def __init__(self, period: float):
        self.period = period
        self.last = None

    def __call__(self, angles):
        if len(angles) == 0:
            return angles
        series = angles if self.last is None else np.vstack((self.last, angles))
        # np.unwrap keeps the first row as it is: here the previous chunk's
        # last row, already unwrapped, so the chunks join without a jump.
        out = np.unwrap(series, period=self.period, axis=0)
        if self.last is not None:
            out = out[1:]
        self.last = out[-1]
        return out
