"""Animation channels sampled as glTF 2.0 Appendix C says (SPEC §18).

A channel is key times ``t_k`` (K,), strictly increasing, and values: (K, n)
for STEP and LINEAR, (3K, n) for CUBICSPLINE (each key's in-tangent a_k,
value v_k, out-tangent b_k, in that order). Rotations are unit quaternions in
glTF's own x, y, z, w order (the order does not matter to any formula here).

Before the first key a channel holds its first value, after the last its last
(Appendix C: the animation is clamped). Between keys k and k+1, with
td = t_{k+1} − t_k and u = (t − t_k)/td:

- STEP: v_k.
- LINEAR: (1−u)·v_k + u·v_{k+1}; rotations by slerp on the shortest path.
- CUBICSPLINE: the cubic Hermite (2u³−3u²+1)·v_k + td(u³−2u²+u)·b_k +
  (−2u³+3u²)·v_{k+1} + td(u³−u²)·a_{k+1}; a rotation's result is normalised.
"""

from __future__ import annotations

import numpy as np

from .quaternion import FloatArray

INTERPOLATIONS = ("LINEAR", "STEP", "CUBICSPLINE")


def check_keys(times: FloatArray, values: FloatArray, interpolation: str) -> None:
    """Raise ValueError unless the keys make a channel: finite, strictly
    increasing times and as many values as the interpolation needs."""
    if interpolation not in INTERPOLATIONS:
        raise ValueError(f"interpolation must be one of {', '.join(INTERPOLATIONS)}, found {interpolation!r}")
    if len(times) == 0:
        raise ValueError("a channel needs at least one key time, found none")
    if not np.isfinite(times).all() or np.any(np.diff(times) <= 0):
        raise ValueError("key times must be finite and strictly increasing")
    want = 3 * len(times) if interpolation == "CUBICSPLINE" else len(times)
    if len(values) != want:
        raise ValueError(f"{interpolation} with {len(times)} key times needs {want} values, found {len(values)}")


def sample_channel(times: FloatArray, values: FloatArray, interpolation: str, t: FloatArray, *,
                   rotation: bool = False) -> FloatArray:
    """The channel's values at the query times ``t`` (M,): (M, n).
    ``rotation`` says the values are unit quaternions (slerp, normalised
    splines); otherwise each component is interpolated on its own."""
    times = np.asarray(times, dtype=np.float64)
    values = np.asarray(values, dtype=np.float64)
    t = np.asarray(t, dtype=np.float64)
    check_keys(times, values, interpolation)
    cubic = interpolation == "CUBICSPLINE"
    keys = values[1::3] if cubic else values
    if len(times) == 1:
        return np.repeat(keys[:1], len(t), axis=0)
    # The segment each sample falls in; clamped ends are segment 0 at u = 0 or the last at u = 1.
    k = np.clip(np.searchsorted(times, t, side="right") - 1, 0, len(times) - 2)
    td = times[k + 1] - times[k]
    u = np.clip((t - times[k]) / td, 0.0, 1.0)
    v0, v1 = keys[k], keys[k + 1]
    if interpolation == "STEP":
        return np.where((t >= times[-1])[:, None], keys[-1], v0)
    if not cubic:
        if rotation:
            from .interpolate import unit_slerp

            return unit_slerp(v0, v1, u)
        return (1.0 - u)[:, None] * v0 + u[:, None] * v1
    b0, a1 = values[3 * k + 2], values[3 * (k + 1)]
    u2, u3 = u * u, u * u * u
    h = [2 * u3 - 3 * u2 + 1, td * (u3 - 2 * u2 + u), -2 * u3 + 3 * u2, td * (u3 - u2)]
    out = h[0][:, None] * v0 + h[1][:, None] * b0 + h[2][:, None] * v1 + h[3][:, None] * a1
    if rotation:
        out = out / np.linalg.norm(out, axis=1, keepdims=True)
    return out
