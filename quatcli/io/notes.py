"""Warnings about rows, as commands collect and report them."""

from __future__ import annotations

from collections.abc import Callable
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
    #: An aggregate's own note for each row it stands for (``each(row)``),
    #: made only where one row's words are needed: --strict fails a row in
    #: its own words, and rows renumbered one by one. Never pickled (a
    #: worker's notes reach its parent without it).
    each: Callable[[int], "Note"] | None = None

    def __reduce__(self):
        # A worker sends notes to its parent: the per-row words stay behind.
        return Note, (*self[:-1], None)


#: Warnings of one topic written out one by one per chunk; the rest of the
#: chunk's go into one aggregate note (the reporter shows 5 in all anyway).
ONE_BY_ONE = 5


def topic_notes(rows: np.ndarray, figures: np.ndarray, message, topic: str, shown, aggregate: str, *,
                each: bool = False) -> Warnings:
    """Notes for ``rows`` (ascending) of one repeating topic, without a Python
    object per row: the first :data:`ONE_BY_ONE` each with ``message(i)``,
    the rest as one aggregate at the worst row (``aggregate`` its message;
    the first of equal figures, a NaN never the worst, as the reporter
    compares them one by one). ``each``: the aggregate can give each of its
    rows' own note (:attr:`Note.each`)."""
    rows, figures = np.asarray(rows), np.asarray(figures, dtype=np.float64)
    notes = [Note(int(i), message(int(i)), topic, float(f), shown(int(i)))
             for i, f in zip(rows[:ONE_BY_ONE], figures[:ONE_BY_ONE])]
    rest, rest_figures = rows[ONE_BY_ONE:], figures[ONE_BY_ONE:]
    if len(rest):
        worst = int(np.argmax(np.where(np.isnan(rest_figures), -np.inf, rest_figures)))
        i = int(rest[worst])

        def one(row: int) -> Note:
            k = int(np.searchsorted(rows, row))
            return Note(row, message(row), topic, float(figures[k]), shown(row))

        notes.append(Note(i, aggregate, topic, float(rest_figures[worst]), shown(i), len(rest),
                          tuple(rest.tolist()), one if each else None))
    return notes


def before(note: Note, keep) -> Note | None:
    """An aggregate of only its rows that ``keep`` (a row-mask function)
    keeps, its worst among them (as the reporter would have found it one
    by one); None when it keeps none. --on-error fail reports only the rows
    before the first bad one, whatever chunk the aggregate's rows are in."""
    rows = [r for r in note.rows if keep(r)]
    if not rows:
        return None
    if len(rows) == len(note.rows):
        return note
    ones = [note.each(r) for r in rows]
    figures = np.array([n.figure for n in ones])
    worst = ones[int(np.argmax(np.where(np.isnan(figures), -np.inf, figures)))]
    return note._replace(row=worst.row, figure=worst.figure, shown=worst.shown, count=len(rows), rows=tuple(rows))


def one_by_one(notes: Warnings) -> Warnings:
    """Aggregates that can say each row in its own words (:attr:`Note.each`)
    spelled out again, one note a row, where the aggregate stood: the list
    its topic would have made row by row."""
    if not any(n.each is not None for n in notes):
        return notes
    return [m for n in notes for m in ([n.each(r) for r in n.rows] if n.each is not None else [n])]


Warnings = list[Note]
