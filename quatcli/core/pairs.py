"""Pairs of two trajectories' rows as evo makes them (SPEC §12, §16, evo
1.38): its association of stamps (``evo.core.sync.associate_trajectories``,
here on exact integer stamps), its pairs of frames for the relative error
(``evo.core.filters.filter_pairs_by_index``), and the motions between
them; the errors themselves are in :mod:`quatcli.core.pose_errors`.

Stamps to associate are int64 counts of one unit (exact, never a float of
seconds since 1970); other stamps floats in seconds; quaternions are unit
(w, x, y, z), unchecked.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from .quaternion import FloatArray, hamilton, unit_inverse

IndexArray = NDArray[np.int64]


def nearest_in_time(stamps: FloatArray, targets: FloatArray) -> tuple[IndexArray, FloatArray]:
    """For each target, the index into ``stamps`` of the stamp nearest it
    and its distance, picked as evo's ``matching_time_indices`` (1.38)
    picks it: on ascending stamps by binary search, a tie going to the
    earlier stamp and, among equal stamps, to the last of them; on stamps
    out of order, as ``np.argmin(|stamps − target|)`` (the first in file
    order), in O((N + M) log N) either way."""
    stamps = np.asarray(stamps, dtype=np.float64)
    targets = np.asarray(targets, dtype=np.float64)
    n = len(stamps)
    if n == 0:
        return np.zeros(len(targets), dtype=np.int64), np.full(len(targets), np.inf)
    ascending = bool(np.all(np.diff(stamps) >= 0))
    order = np.arange(n) if ascending else np.argsort(stamps, kind="stable")
    ordered = stamps[order]
    above = np.minimum(np.searchsorted(ordered, targets, side="right"), n - 1)  # the first stamp past it
    below = np.maximum(above - 1, 0)
    if not ascending:  # argmin's pick among equal stamps: the first in file order, first when sorted stably
        below = np.searchsorted(ordered, ordered[below], side="left")
        above = np.searchsorted(ordered, ordered[above], side="left")
    candidates = np.stack((order[below], order[above]))
    distances = np.abs(stamps[candidates] - targets)
    if ascending:  # the earlier at a tie
        pick = np.where(distances[0] <= distances[1], 0, 1)
    else:  # at a tie, the one earlier in the file, as argmin does
        pick = np.where((distances[0] < distances[1])
                        | ((distances[0] == distances[1]) & (candidates[0] <= candidates[1])), 0, 1)
    columns = np.arange(len(targets))
    return candidates[pick, columns], distances[pick, columns]


def associate(reference: IndexArray, estimate: IndexArray, max_diff: int,
              offset: int = 0) -> tuple[IndexArray, IndexArray]:
    """The rows of two trajectories paired by time, as evo's
    ``associate_trajectories(reference, estimate, max_diff=…, offset_2=…)``
    pairs them, on exact integer stamps (int64 counts of one unit, SPEC
    §16): each row of the one with fewer rows (the estimate when they are
    as long) with the row of the other nearest in time, kept if at most
    ``max_diff`` away; ``offset`` is added to the estimate's stamps. On an
    exact tie the later row is taken; among equal stamps, the last of those
    at or before the time, the first of those after it (evo's binary search
    takes the same ones). Returns the reference's and the estimate's
    indices, in the shorter one's order (a row of the longer may come twice).

    >>> associate(np.array([0, 10, 20]), np.array([5, 14]), 5)
    (array([1, 1]), array([0, 1]))
    """
    reference = np.asarray(reference, dtype=np.int64)
    estimate = np.asarray(estimate, dtype=np.int64) + np.int64(offset)
    if len(estimate) > len(reference):
        short, long = nearest_ticks(reference, estimate, max_diff)
        return short, long
    short, long = nearest_ticks(estimate, reference, max_diff)
    return long, short


#: Stamps of the shorter side searched at a time: the search's temporaries
#: (a few int64 a stamp) stay a few MB whatever the length.
_BLOCK = 1 << 16


def nearest_ticks(short: IndexArray, long: IndexArray, max_diff: int) -> tuple[IndexArray, IndexArray]:
    """(indices into ``short`` that have a partner, their partners in
    ``long``): the nearest stamp, the later at a tie, within ``max_diff``;
    in O((N + M) log M), on stamps in any order."""
    n = len(long)
    if n == 0 or len(short) == 0:
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
    ascending = bool(np.all(long[1:] >= long[:-1]))
    order = None if ascending else np.argsort(long, kind="stable")
    ordered = long if order is None else long[order]
    found, partners = [], []
    far = np.iinfo(np.int64).max
    for first in range(0, len(short), _BLOCK):  # each stamp's search is its own: blocks change nothing
        part = short[first:first + _BLOCK]
        after = np.searchsorted(ordered, part, side="right")  # the first stamp past it
        before_gap = np.where(after > 0, part - ordered[np.maximum(after - 1, 0)], far)
        after_gap = np.where(after < n, ordered[np.minimum(after, n - 1)] - part, far)
        best = np.where(after_gap <= before_gap, after, after - 1)
        keep = np.minimum(before_gap, after_gap) <= max_diff
        found.append(np.flatnonzero(keep) + first)
        partners.append(best[keep] if order is None else order[best[keep]])
    return np.concatenate(found).astype(np.int64), np.concatenate(partners).astype(np.int64)


def frame_pairs(n: int, delta: int, *, all_pairs: bool = False) -> tuple[IndexArray, IndexArray]:
    """(i, j) of rows ``delta`` apart among ``n``: consecutive pairs (0, Δ),
    (Δ, 2Δ), … as ``evo_rpe --delta Δ --delta_unit f`` takes them, or with
    ``all_pairs`` every (i, i + Δ) (its ``--all_pairs``)."""
    if delta < 1:
        raise ValueError(f"a delta of frames is a whole number from 1, not {delta}")
    starts = np.arange(0, n - delta) if all_pairs else np.arange(0, n, delta)[:-1]
    return starts, starts + delta


def time_pairs(stamps: FloatArray, interval: float, *, all_pairs: bool = False) -> tuple[IndexArray, IndexArray]:
    """(i, j) of rows ``interval`` apart in time (stamps ascending): j is the
    first row at or after ``stamps[i] + interval``. Consecutive pairs start
    each at the last one's end, as :func:`frame_pairs` does; ``all_pairs``
    starts one at every row that has an end."""
    stamps = np.asarray(stamps, dtype=np.float64)
    if not interval > 0:
        raise ValueError(f"a time between the poses of a pair is above 0, not {interval}")
    ends = np.searchsorted(stamps, stamps + interval, side="left")
    if all_pairs:
        starts = np.flatnonzero(ends < len(stamps))
        return starts, ends[starts]
    starts = _orbit(ends, 0)
    return starts[:-1], starts[1:]


def _orbit(step: IndexArray, start: int) -> IndexArray:
    """start, step[start], step[step[start]], … while below len(step), by
    doubling (O(N log N) in arrays, not a Python step a pair)."""
    n = len(step)
    jump = np.append(np.minimum(step, n), n)  # n: past the end, where it stays
    visited = np.array([start], dtype=np.int64)
    while True:
        more = jump[visited]
        if more[0] >= n:  # the first of the new half already past the end: all were found
            break
        visited = np.concatenate((visited, more))
        jump = jump[jump]
    visited = visited[visited < n]
    return visited


def relative_motion(q: FloatArray, starts: IndexArray, ends: IndexArray) -> FloatArray:
    """q_i⁻¹·q_j for each pair: the motion from pose i to pose j, in i's frame."""
    return hamilton(unit_inverse(q[starts]), q[ends])


def error_rotation(reference: FloatArray, estimate: FloatArray) -> FloatArray:
    """A⁻¹·B for unit quaternions: the rotation that takes the reference A to
    the estimate B in A's own frame, evo's error E (its angle is
    ``unit_distance(A, B)``)."""
    return hamilton(unit_inverse(reference), estimate)


def turn_between(reference: FloatArray, q: FloatArray) -> FloatArray:
    """B·A⁻¹ for unit quaternions: the turn that takes the reference A to B
    in the fixed axes (what ``distance --to`` writes for a pair of rows)."""
    return hamilton(q, unit_inverse(reference))
