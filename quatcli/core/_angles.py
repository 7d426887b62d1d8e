"""Angle helpers shared by the representations: trigonometry of half angles in
either unit, and wrapping to the documented ranges."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

_SIN_SIGN = np.array([1.0, 1.0, -1.0, -1.0])
_COS_SIGN = np.array([1.0, -1.0, -1.0, 1.0])


def sin_cos(angle: FloatArray, *, degrees: bool) -> tuple[FloatArray, FloatArray]:
    """sin and cos of ``angle``; in degrees, exact at every multiple of 90°.

    Degrees are reduced to [−45°, 45°] *before* converting to radians: the
    reduction is exact in degrees (fmod, and a difference of nearby numbers),
    so cos 90° is 0 rather than 6.1e-17 and a 180° turn has w = 0 exactly;
    at 45° (half a quarter turn) sin and cos are the same float.
    """
    if not degrees:
        return np.sin(angle), np.cos(angle)
    reduced = np.fmod(angle, 360.0)
    quadrant = np.rint(reduced / 90.0)
    residual = reduced - 90.0 * quadrant
    rad = np.deg2rad(residual)
    s, c = np.sin(rad), np.cos(rad)
    # sin 45° and cos 45° round to different floats; equal halves make a
    # quarter turn's matrix exactly 0 and ±1, so it moves 6378137 exactly.
    eighth = np.abs(residual) == 45.0
    if np.any(eighth):
        s = np.where(eighth, np.copysign(np.sqrt(0.5), residual), s)
        c = np.where(eighth, np.sqrt(0.5), c)
    # Two's complement makes & 3 the mathematical modulo, for negative quadrants too.
    k = quadrant.astype(np.int64) & 3
    odd = (k & 1).astype(bool)
    return (np.where(odd, c, s) * _SIN_SIGN[k], np.where(odd, s, c) * _COS_SIGN[k])


def from_radians(angle: FloatArray, *, degrees: bool) -> FloatArray:
    return np.rad2deg(angle) if degrees else angle


def wrap_pi(angle: FloatArray) -> FloatArray:
    """Wrap radians in [−2π, 2π] into (−π, π]: +π stays +π, −π becomes +π.

    One conditional turn leaves in-range angles untouched; a remainder-based
    wrap would round every small angle through π ± angle.
    """
    return np.where(angle > np.pi, angle - 2.0 * np.pi, np.where(angle <= -np.pi, angle + 2.0 * np.pi, angle))
