"""The edges of a resampled stream (SPEC §8, §11): --at's times as
written, Euler samples kept in the keys' own range, no sample past float64
written, and samples rendered by workers written in order."""

from __future__ import annotations

import re
import sys
from contextlib import closing
from dataclasses import replace

import click
import numpy as np

from .keyframe_columns import Clock, on_circle, positive_range
from .runtime import DataError, Reporter


def in_input_range(blocks, layout, conv, positive) -> list:
    """Euler samples of keys written in [0, 360) (a heading) in that range
    too, when the samples are in the keys' own sequence and column order
    and --wrap does not say otherwise: keys written 350, 10 never give −10."""
    if positive is None or not positive.any() or conv.wrap or layout.kind != "euler":
        return blocks
    seq = layout.seq or conv.seq
    out = []
    for b in blocks:
        if b.kind == "euler" and b.seq == seq and not b.order and not conv.written_perm(seq):
            b = replace(b, values=on_circle(b.values, 360.0 if conv.degrees else 2 * np.pi, positive))
        out.append(b)
    return out


def euler_range(raw: np.ndarray, sub, degrees: bool) -> np.ndarray | None:
    """For an Euler group's columns, whether the input writes each in
    [0, 360) (:func:`positive_range`); None for other kinds."""
    if sub.kind != "euler":
        return None
    return positive_range(raw, 360.0 if (sub.degrees if sub.degrees is not None else degrees) else 2 * np.pi)


def write_in_order(tasks, work, workers: int, writer, reporter: Reporter) -> None:
    """``work(task)`` → (rendered bytes, [(where, note)]) for each task, on
    forked workers, written and reported in task order: the output is what
    one process would write."""
    from .parallel import in_order

    writer.out.flush()
    sys.stderr.flush()
    with closing(in_order(tasks, work, workers)) as results:
        for rendered, notes in results:
            for where, note in notes:
                reporter.note(where, note)
            writer.write_rendered(rendered)


def check_samples(blocks, times, spell) -> None:
    """No NaN or inf is written (SPEC §6): the curves are unit-free, so a
    sample is non-finite only where the exact curve passes float64 (keys
    near 1.8e308 overshooting): an error naming the sample's time."""
    numeric = [b.values for b in blocks if b.kind not in ("text", "trailer") and len(b)]
    if not numeric:
        return
    bad = ~np.isfinite(np.hstack(numeric)).all(axis=1)
    if bad.any():
        first = int(np.argmax(bad))
        raise DataError(f"the sample at time {spell(times[first])} passes float64's range (the curve through the "
                        "keyframes there is larger than 1.8e308): no inf or NaN is written")


def parse_at(at_text) -> list[str]:
    """--at's times as they were written (integer stamps stay exact)."""
    tokens = [t for text in at_text for t in re.split(r"[\s,\[\]()]+", text) if t]
    for token in tokens:
        try:
            if not np.isfinite(float(token)):
                raise ValueError
        except ValueError:
            raise click.UsageError(f"--at: expected finite times, found {token!r}") from None
    return tokens


def at_offset(token: str, clock: Clock) -> float:
    if clock.integer and token.lstrip("+-").isdigit():
        return float(int(token) - int(clock.origin))
    return clock.offset(float(token))
