"""Warnings about rows, as commands collect and report them."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np


class Note(NamedTuple):
    """A warning about one row. ``topic`` names warnings that repeat row
    after row (``"rows had a non-unit norm"``), so that after a few of them
    one summary says how many more there were and the worst: the row with
    the largest ``figure``, described by ``shown``."""

    row: int
    message: str
    topic: str | None = None
    figure: float = 0.0
    shown: str = ""
    #: An aggregate of many rows of one topic (the worst one is ``row``):
    #: how many, and which (so --strict can still fail each of them).
    count: int = 1
    rows: tuple[int, ...] | None = None


#: Warnings of one topic written out one by one per chunk; the rest of the
#: chunk's go into one aggregate note (the reporter shows 5 in all anyway).
ONE_BY_ONE = 5


def topic_notes(rows: np.ndarray, figures: np.ndarray, message, topic: str, shown, aggregate: str) -> Warnings:
    """Notes for ``rows`` of one repeating topic, without a Python object per
    row: the first :data:`ONE_BY_ONE` each with ``message(i)``, the rest as
    one aggregate at the worst row (``aggregate`` its message)."""
    rows = np.asarray(rows)
    notes = [Note(int(i), message(int(i)), topic, float(f), shown(int(i)))
             for i, f in zip(rows[:ONE_BY_ONE], figures[:ONE_BY_ONE])]
    rest, rest_figures = rows[ONE_BY_ONE:], figures[ONE_BY_ONE:]
    if len(rest):
        worst = int(np.argmax(rest_figures))
        i = int(rest[worst])
        notes.append(Note(i, aggregate, topic, float(rest_figures[worst]), shown(i), len(rest),
                          tuple(int(r) for r in rest)))
    return notes


Warnings = list[Note]
