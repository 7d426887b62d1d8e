"""Series for pictures (SPEC §15): a long series reduced to each pixel
column's minimum and maximum, accumulated a block at a time so that any
length plots in flat memory, and the angular rate between neighbouring rows.

>>> import numpy as np
>>> bins = MinMaxBins(0.0, 10.0, width=5, series=1)
>>> bins.add(np.arange(11.0), np.arange(11.0)[:, None] ** 2)
>>> x, y = bins.polyline()
>>> x.tolist()[:4], y[:4, 0].tolist()
([1.0, 1.0, 3.0, 3.0], [0.0, 1.0, 4.0, 9.0])
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from .quaternion import FloatArray, as_quat, hamilton, unit_inverse


class MinMaxBins:
    """The minimum and maximum of each of ``series`` columns of y over
    ``width`` equal bins of x in [x0, x1], added a block at a time. A line
    through each bin's (min, max) in order draws every excursion a pixel
    column can show, whatever the number of points."""

    def __init__(self, x0: float, x1: float, *, width: int, series: int):
        if width < 1:
            raise ValueError(f"Expected a width of at least 1 bin, got {width}")
        self.x0, self.x1, self.width = float(x0), float(x1), int(width)
        self.low = np.full((self.width, series), np.inf)
        self.high = np.full((self.width, series), -np.inf)

    def bins_of(self, x: FloatArray) -> np.ndarray:
        span = self.x1 - self.x0
        if span <= 0:
            return np.zeros(len(x), dtype=np.intp)
        return np.clip(((x - self.x0) / span * self.width).astype(np.intp), 0, self.width - 1)

    def add(self, x: ArrayLike, y: ArrayLike) -> None:
        """Fold a block of points (x (n,), y (n, series)) in; NaN is skipped."""
        x = np.asarray(x, dtype=np.float64)
        y = np.asarray(y, dtype=np.float64).reshape(len(x), -1)
        b = self.bins_of(x)
        for j in range(y.shape[1]):
            keep = ~np.isnan(y[:, j])
            np.minimum.at(self.low[:, j], b[keep], y[keep, j])
            np.maximum.at(self.high[:, j], b[keep], y[keep, j])

    def polyline(self) -> tuple[FloatArray, FloatArray]:
        """x (2m,) at the centres of the m filled bins, each twice, and y
        (2m, series): each bin's minimum, then its maximum."""
        filled = np.isfinite(self.low).any(axis=1)
        centres = self.x0 + (np.flatnonzero(filled) + 0.5) * (self.x1 - self.x0) / self.width
        y = np.stack((self.low[filled], self.high[filled]), axis=1).reshape(-1, self.low.shape[1])
        y[~np.isfinite(y)] = np.nan
        return np.repeat(centres, 2), y


def segment_rates(q: ArrayLike, t: ArrayLike, *, previous: tuple[ArrayLike, float] | None = None,
                  degrees: bool = True) -> FloatArray:
    """The body angular rate (N, 3) of the slerp from each row to the next,
    2·log(q_k⁻¹·q_{k+1}) / (t_{k+1} − t_k), per unit of t: what a gyroscope
    read between two samples measures (SPEC §8's slerp rate). Row k holds
    the rate of the segment that ends at it; the first row, with no
    ``previous`` (q, t) before it, is NaN."""
    q = as_quat(q).reshape(-1, 4)
    t = np.asarray(t, dtype=np.float64).reshape(-1)
    if previous is not None:
        before_q = np.concatenate((as_quat(previous[0]).reshape(1, 4), q[:-1]))
        before_t = np.concatenate(([float(previous[1])], t[:-1]))
    else:
        before_q = np.concatenate((np.full((1, 4), np.nan), q[:-1]))
        before_t = np.concatenate(([np.nan], t[:-1]))
    rel = hamilton(unit_inverse(before_q), q)
    rel = np.where(rel[:, :1] < 0, -rel, rel)  # the shortest way
    s = np.linalg.norm(rel[:, 1:], axis=1)
    angle = 2 * np.arctan2(s, rel[:, 0])
    with np.errstate(invalid="ignore", divide="ignore"):
        axis = np.where(s[:, None] > 0, rel[:, 1:] / np.where(s > 0, s, 1)[:, None], 0.0)
        rates = axis * (angle / (t - before_t))[:, None]
    return np.rad2deg(rates) if degrees else rates
