from contextlib import closing
from dataclasses import replace

import click
import numpy as np

from ..io.kinds import Note
from ..core.quaternion import hamilton, unit_distance
from ..io.table import Block
from .options import ROTATION, KindList, QuatcliCommand, reference_options, shared_options, stream_options
from .runtime import (DataError, Reporter, StreamOptions, emit, read_rotations, representation_blocks,
                      representation_names, wants_stream)

#: evo's statistics, with the line of the largest (SPEC §12).
SUMMARY = ["n", "mean", "rms", "median", "p95", "min", "max", "std", "max_line"]


@click.command(cls=QuatcliCommand, epilog="""\b
Examples:
  quatcli distance aa:0,0,1,90 e:ZYX:80,0,0
  quatcli distance identity < attitude.csv
  quatcli distance --against truth.csv < estimate.csv --summary
  quatcli distance --against truth.txt --match-time 0.005 < estimate.txt
""")
@click.argument("rotations", nargs=-1, type=ROTATION)
@reference_options("Rows: each against the same row of FILE (its ground truth).",
                   "With --match-time: the rows' time column.")
@click.option("--time-offset", type=float, default=0.0, metavar="S",
              help="With --match-time: seconds added to the rows' times before they are matched (evo's --t_offset).")
@click.option("--summary", is_flag=True,
              help="One row instead: n, mean, rms, median, p95, min, max, std (as evo's), max_line.")
@click.option("--to", "targets", type=KindList(), default=None,
              help="Also write the relative rotation B·A⁻¹ in these representations.")
@stream_options
@shared_options
def distance(rotations, against, match_time, time_offset, summary, targets, stream, settings):
    """The angle between rotations, in degrees (--radians).

    distance A B: the angle of the rotation taking A to B. distance REF with
    rows: each row against REF. --against FILE: row k against row k of FILE,
    or with --match-time TOL against the row of FILE nearest in time (rows
    with no partner are reported and counted). --to adds the relative
    rotation B·A⁻¹ (row, or B, times the inverse of the reference).
    """
    reporter = Reporter(settings)
    targets = tuple(targets or ())
    if match_time is not None and against is None:
        raise click.UsageError("--match-time pairs rows with --against FILE's by time: give --against")
    if time_offset and match_time is None:
        raise click.UsageError("--time-offset moves the rows' times for --match-time: give --match-time")
    literals = [r for r in rotations if r != "-"]
    if against is None and len(literals) == 2 and not wants_stream(literals, StreamOptions()):
        q = read_rotations(literals, settings, reporter)
        angles = _angles(q[:1], q[1:], settings)
        blocks = [Block("angle", [_angle_name(settings)], angles[:, None])]
        rel, notes = representation_blocks(_relative(q[1:], q[:1]), targets, settings.conv)
        for note in notes:
            reporter.note("result", note)
        if summary:
            blocks = _summary_blocks(angles, np.array([1]), settings)
        emit([*blocks, *([] if summary else rel)], settings)
        return
    reference = None
    if against is None:
        if not literals:
            raise click.UsageError("distance needs A B, REF with rows on stdin or in files, or --against FILE")
        reference = read_rotations(literals[:1], settings, reporter)
        rest = literals[1:]
        if rest and not wants_stream(rest, stream):
            raise click.UsageError("after REF, give files of rows (or pipe rows into stdin)")
    elif literals and not wants_stream(literals, stream):
        raise click.UsageError("with --against FILE, the rows come from stdin or files, not rotation arguments")
    _distance_rows(settings, reporter, stream, targets, summary, reference, against, match_time, time_offset)


def _angle_name(settings) -> str:
    return "angle" if settings.conv.degrees else "angle[rad]"


def _angles(reference: np.ndarray, q: np.ndarray, settings) -> np.ndarray:
    angles = unit_distance(q, reference)
    return np.rad2deg(angles) if settings.conv.degrees else angles


def _relative(q: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """B·A⁻¹: the rotation that takes the reference A to the row B."""
    return hamilton(q, reference * np.array([1.0, -1.0, -1.0, -1.0]))


class Reference:
    """--against FILE's rotations, in file order (row by row), or all of
    them sorted by time (--match-time). A bad row in FILE is an error: the
    reference must be sound."""

    def __init__(self, path: str, settings, reporter, *, timed: bool, time_column: str | None):
        from .streaming import evaluated, open_sources, quats_of

        options = StreamOptions(on_error="fail", extra_time=timed, time_column=time_column, sources=[path])
        self.path = path
        self.blocks: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []  # (lines, quats, times)

        def step(layout, values):
            q, notes = quats_of(layout, values, settings.conv)
            times = values[:, -1:] if timed else np.zeros((len(q), 1))
            return [Block("quat", [], q), Block("time", [], times)], notes

        self._sources = closing(open_sources(settings, reporter, options, "rotation", lambda _: [], writes_rows=False))
        self._iter = self._read(evaluated, step, settings)
        if timed:
            parts = list(self._iter)
            lines = np.concatenate([p[0] for p in parts]) if parts else np.zeros(0, dtype=np.int64)
            q = np.concatenate([p[1] for p in parts]) if parts else np.zeros((0, 4))
            times = np.concatenate([p[2] for p in parts]) if parts else np.zeros(0)
            order = np.argsort(times, kind="stable")
            self.lines, self.q, self.times = lines[order], q[order], times[order]
        self._buffer = (np.zeros(0, dtype=np.int64), np.zeros((0, 4)))

    def _read(self, evaluated, step, settings):
        with self._sources as sources:
            for reader, layout, _, accounting in sources:
                for result in evaluated(reader, layout, accounting, step, settings, on_error="fail"):
                    if result.bad:
                        line, message = result.bad[0]
                        raise DataError(f"{self.path}: line {line}: {message} (--against needs every row sound)")
                    if result.rows:
                        by_kind = {b.kind: b.values for b in result.blocks}
                        yield result.lines, by_kind["quat"], by_kind["time"][:, 0]

    def take(self, n: int) -> np.ndarray:
        """The next ``n`` rotations of FILE (row by row); fewer rows is an error."""
        lines, q = self._buffer
        while len(q) < n:
            part = next(self._iter, None)
            if part is None:
                raise DataError(f"--against {self.path} has fewer rows than the input: its last row is line "
                                f"{int(lines[-1]) if len(lines) else 0}, the input has more")
            lines, q = np.concatenate((lines, part[0])), np.concatenate((q, part[1]))
        self._buffer = (lines[n:], q[n:])
        return q[:n]

    def left_over(self) -> int:
        return len(self._buffer[1]) + sum(len(p[1]) for p in self._iter)

    def nearest(self, times: np.ndarray, tol: float) -> tuple[np.ndarray, np.ndarray]:
        """(index of the nearest row of FILE in time, whether within tol)."""
        if len(self.times) == 0:
            return np.zeros(len(times), dtype=np.int64), np.zeros(len(times), dtype=bool)
        right = np.clip(np.searchsorted(self.times, times), 0, len(self.times) - 1)
        left = np.clip(right - 1, 0, len(self.times) - 1)
        pick = np.where(np.abs(self.times[left] - times) <= np.abs(self.times[right] - times), left, right)
        return pick, np.abs(self.times[pick] - times) <= tol


def _distance_rows(settings, reporter, stream, targets, summary, reference, against, match_time,
                   time_offset: float = 0.0) -> None:
    from ..io.schema import TIME_UNITS
    from .streaming import evaluated, open_sources, quats_of

    conv = settings.conv
    timed = match_time is not None
    stream.extra_time = timed
    ref = Reference(against, settings, reporter, timed=timed, time_column=stream.time_column) if against else None
    own = [_angle_name(settings), *representation_names(targets, conv)]
    all_angles, all_lines = [], []
    seen = {"matched": 0, "low": np.inf, "high": -np.inf, "unit": "s"}  # for the message when nothing pairs

    def step(layout, values):
        q, notes = quats_of(layout, values, conv)
        left_out = None
        if ref is None:
            base = np.broadcast_to(reference, q.shape)
        elif timed:
            unit = layout.schema.time_unit if layout.schema is not None else "s"
            times = values[:, layout.rotation_width] + time_offset / TIME_UNITS[unit]
            pick, matched = ref.nearest(times, match_time)
            seen.update(matched=seen["matched"] + int(matched.sum()), low=min(seen["low"], float(times.min())),
                        high=max(seen["high"], float(times.max())), unit=unit)
            base = ref.q[pick]
            left_out = ~matched
            notes = notes + [Note(int(i), f"no row of {ref.path} within {match_time:g} of time {float(times[i])!r} "
                                           "(row left out)", "rows had no partner in time, left out")
                             for i in np.flatnonzero(left_out)]
        else:
            base = values[:, -4:]
        angles = _angles(base, q, settings)
        blocks = [Block("angle", [own[0]], angles[:, None])]
        rel, more = representation_blocks(_relative(q, base), targets, conv)
        return ([*blocks, *rel], notes + more, left_out) if left_out is not None else ([*blocks, *rel], notes + more)

    def pair(chunk):
        if ref is not None and not timed:
            # Row k against row k of FILE, bad rows included: the pairing is by position.
            chunk.values = np.hstack((chunk.values, ref.take(len(chunk.lines))))

    accounting = None
    with closing(open_sources(settings, reporter, stream, "rotation", lambda layout: own,
                              writes_rows=not summary)) as sources:
        for reader, layout, writer, accounting in sources:
            for result in evaluated(reader, layout, accounting, step, settings, prepare=pair):
                if summary:
                    if result.rows:
                        all_angles.append(next(b for b in result.blocks if b.kind == "angle").values[:, 0])
                        all_lines.append(result.lines)
                elif result.rows:
                    writer.write(result.blocks)
                accounting.report_bad(result)
    if timed and seen["matched"] == 0 and np.isfinite(seen["low"]):
        span = f"[{ref.times[0]:.17g}, {ref.times[-1]:.17g}]" if len(ref.times) else "(no rows)"
        raise DataError(f"no row has a partner in {ref.path} within {match_time:g} in time: the rows' times span "
                        f"[{seen['low']:.17g}, {seen['high']:.17g}] ({seen['unit']}), {ref.path}'s {span}; "
                        "are they in the same unit and clock? (--time-unit, --time-offset)")
    if ref is not None and not timed:
        extra = ref.left_over()
        if extra:
            raise DataError(f"--against {ref.path} has {extra:,} more row{'s' if extra != 1 else ''} than the input")
    if summary:
        angles = np.concatenate(all_angles) if all_angles else np.zeros(0)
        lines = np.concatenate(all_lines) if all_lines else np.zeros(0, dtype=np.int64)
        emit(_summary_blocks(angles, lines, settings), replace(settings, header=True))
    if accounting is not None:
        accounting.finish()


def _summary_blocks(angles: np.ndarray, lines: np.ndarray, settings) -> list[Block]:
    """n, mean, rms, median, p95, min, max and std of the angles (std as
    evo's: the population's), and the line of the max."""
    unit = "" if settings.conv.degrees else "[rad]"
    names = ["n", *(f"{n}{unit}" for n in SUMMARY[1:-1])]
    if len(angles) == 0:  # no rows: no figures, and no NaN written
        return [Block("text", [*names, "max_line"], [["0"] + [""] * (len(names) - 1) + [""]])]
    worst = int(np.argmax(angles))
    values = [float(len(angles)), float(np.mean(angles)), float(np.sqrt(np.mean(angles ** 2))),
              float(np.median(angles)), float(np.percentile(angles, 95)), float(np.min(angles)), float(angles[worst]),
              float(np.std(angles))]
    return [Block("summary", names, np.array([values])), Block("text", ["max_line"], [[str(int(lines[worst]))]])]
