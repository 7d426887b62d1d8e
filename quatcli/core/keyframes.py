"""Interpolants through keyframes: rotations (K, 4) at strictly increasing
times (K,), with any numeric columns (K, C) that go with them (a position,
a field of view), sampled at any times.

Quaternions are (w, x, y, z), Hamilton, active. Angular rates are radians
per time unit: ``body`` in the rotating axes (what a gyroscope measures, ω
with q̇ = ½·q·(0, ω)), ``world`` in the fixed axes (q̇ = ½·(0, ω)·q).

Methods (SPEC §8):

- ``slerp``: piecewise slerp, constant angular rate on each segment; numeric
  columns linear.
- ``nlerp``: the normalised linear blend on the shortest path (not constant
  speed); numeric columns linear.
- ``squad``: Shoemake's spherical quadrangle with time-aware tangents, C1 in
  time, as numpy-quaternion's ``quaternion.squad`` computes it on keys made
  hemisphere-continuous first; numeric columns by the cubic Hermite curve
  with finite-difference slopes m_i = (p_{i+1} − p_{i−1}) / (t_{i+1} − t_{i−1}),
  one-sided at the ends.
- ``spline``: the rotation vectors of each segment cubic in time with
  continuous angular rate and acceleration (C2), scipy's ``RotationSpline``
  (same equations, same fixed-point iteration, solved here by block cyclic
  reduction instead of a banded LU); numeric columns by the natural cubic
  spline.

With two keys every method is slerp, and the numeric columns linear.
Outside the keys' times, samples hold the first or last key (rates 0).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from . import _spline_calculus as calc
from .interpolate import check_times, unit_nlerp, unit_slerp
from .quaternion import FloatArray, as_quat, continuous, finish, hamilton, unit_inverse

METHODS = ("slerp", "nlerp", "squad", "spline")


class Keyframes:
    """An interpolant through keyframes, evaluated at any sample times.

    ``times`` (K,) strictly increasing, ``keys`` (K, 4) rotations, ``values``
    (K, C) numeric columns (optional), ``method`` one of :data:`METHODS`.
    ``shortest=False`` (slerp only) keeps the keys' own signs, the long way
    where they say so. Building solves over the keys (a few passes, or
    log₂ K levels for the spline); sampling is vectorised over the samples.

    >>> import numpy as np
    >>> z90 = [np.sqrt(0.5), 0, 0, np.sqrt(0.5)]
    >>> path = Keyframes([0.0, 2.0], [[1.0, 0, 0, 0], z90], values=[[0.0], [10.0]], method="spline")
    >>> q, p = path.sample([1.0])
    >>> np.allclose(q, [[np.cos(np.pi / 8), 0, 0, np.sin(np.pi / 8)]]), p.tolist()
    (True, [[5.0]])
    >>> np.allclose(np.rad2deg(path.rates([1.0])), [[0, 0, 45]])     # 90° in 2 time units
    True
    """

    def __init__(self, times: ArrayLike, keys: ArrayLike, values: ArrayLike | None = None, *,
                 method: str = "slerp", shortest: bool = True):
        if method not in METHODS:
            raise ValueError(f"Expected method one of {', '.join(METHODS)}, got {method!r}")
        if not shortest and method != "slerp":
            raise ValueError(f"shortest=False is slerp's long path; {method} always takes the shortest")
        self.t = check_times(times)
        q = as_quat(keys, name="keys")
        if q.shape != (len(self.t), 4):
            raise ValueError(f"Expected keys with shape ({len(self.t)}, 4), got {q.shape}")
        if len(self.t) == 0:
            raise ValueError("Expected at least one keyframe, got none")
        v = np.zeros((len(self.t), 0)) if values is None else np.asarray(values, dtype=np.float64)
        if v.ndim == 1:
            v = v[:, None]
        if v.shape[0] != len(self.t) or v.ndim != 2:
            raise ValueError(f"Expected values with shape ({len(self.t)}, C), got {v.shape}")
        if not np.isfinite(v).all():
            raise ValueError("Expected finite values, got NaN or infinity")
        # Unit-free: the curves are solved in u = (t − t₀)/(t_K − t₀) ∈ [0, 1]
        # and values divided by their columns' largest magnitude, so that
        # nanosecond stamps give the path seconds give (scipy's RotationSpline
        # in seconds), and 1e-300 s apart or 1e308 m away nothing overflows
        # where the exact curve is finite. Halves: t_K − t₀ may pass float64.
        self._origin = self.t[0] / 2
        self._half_span = self.t[-1] / 2 - self._origin if len(self.t) > 1 else 0.5
        self.u = self._unit(self.t)
        # Powers of two: scaling is exact, so a segment's samples do not depend
        # on which other keys came with it (slerp streams its keys in chunks).
        self._scale = np.ldexp(1.0, np.frexp(np.max(np.abs(v), axis=0, initial=0.0))[1] - 1)  # |v| / scale < 2
        self.method, self.shortest = method, shortest
        self.given = q  # the keys as given: what a sample at a key's time returns (its sign as the path has it)
        # squad's tangents take logs of neighbours' quotients with their signs,
        # as numpy-quaternion does on hemisphere-continuous keys; so do its keys.
        self.q = continuous(q) if method == "squad" else q
        self.values = v
        self.scaled = v / self._scale
        self.dt = np.diff(self.u)  # in u: every curve below is unit-free
        if len(self.t) > 2:
            if method == "squad":
                self._squad_tangents()
            elif method == "spline":
                self._spline_coefficients()
        self._value_slopes()

    def __len__(self) -> int:
        return len(self.t)

    def _unit(self, s: FloatArray) -> FloatArray:
        """Times in the keys' unit interval u."""
        return (s / 2 - self._origin) / self._half_span

    def _per_time(self, per_u: FloatArray, power: int = 1) -> FloatArray:
        """A derivative in u (d/du, or d²/du²) per time unit (d/dt)."""
        for _ in range(power):
            per_u = per_u / 2 / self._half_span
        return per_u

    # Building ----------------------------------------------------------------

    def _squad_tangents(self) -> None:
        q, t = self.q, self.t
        log_next = calc.log(hamilton(unit_inverse(q[:-1]), q[1:]))  # L_i = log(q_i⁻¹ q_{i+1}), i < K−1
        ratio = self.dt[1:] / self.dt[:-1]  # (t_{i+1} − t_i)/(t_i − t_{i−1}) at interior keys i
        a = q.copy()
        a[1:-1] = hamilton(q[1:-1], calc.exp(0.25 * (-log_next[1:] + log_next[:-1] * ratio[:, None])))
        b = np.empty((len(t) - 1, 4))  # b_i goes with q_{i+1}, the end of segment i
        b[:-1] = hamilton(q[1:-1], calc.exp(-0.25 * (log_next[1:] / ratio[:, None] - log_next[:-1])))
        b[-1] = q[-1]
        self.a, self.b = a, b

    def _spline_coefficients(self) -> None:
        """scipy's RotationSpline: rotation vectors r_i(τ) = c0·τ³ + c1·τ² + c2·τ
        from q_i on each segment, with the body rates at the inner keys
        solved for continuous angular acceleration (a fixed-point iteration
        on the nonlinear term, at most 10 passes, to 1e-9 relative)."""
        dt = self.dt
        rotvecs = 2.0 * calc.log(calc.shortest(hamilton(unit_inverse(self.q[:-1]), self.q[1:])))
        rates = rotvecs / dt[:, None]
        first = rates[0].copy()
        A = calc.rate_to_rotvec_dot(rotvecs)
        A_inv = calc.rotvec_dot_to_rate(rotvecs)
        n = len(dt) - 1
        diag = (4 * (1 / dt[:-1] + 1 / dt[1:]))[:, None, None] * np.identity(3)
        lower = np.zeros((n, 3, 3))
        upper = np.zeros((n, 3, 3))
        lower[1:] = 2 * A_inv[1:-1] / dt[1:-1, None, None]
        upper[:-1] = 2 * A[1:-1] / dt[1:-1, None, None]
        b0 = 6 * (rotvecs[:-1] * dt[:-1, None] ** -2 + rotvecs[1:] * dt[1:, None] ** -2)
        b0[0] -= 2 / dt[0] * A_inv[0] @ first
        b0[-1] -= 2 / dt[-1] * A[-1] @ rates[-1]
        system = calc.BlockTridiagonal(lower, diag, upper)  # the same matrix every pass: factored once
        for _ in range(10):
            rotvecs_dot = np.einsum("ijk,ik->ij", A, rates)
            b = b0 - calc.acceleration_nonlinear_term(rotvecs[:-1], rotvecs_dot[:-1])
            new = system.solve(b[:, :, None])[:, :, 0]
            delta = np.abs(new - rates[:-1])
            rates[:-1] = new
            if np.all(delta < 1e-9 * (1 + np.abs(new))):
                break
        rotvecs_dot = np.einsum("ijk,ik->ij", A, rates)
        rates = np.vstack((first, rates[:-1]))
        h = dt[:, None]
        self.coefficients = np.stack((
            (-2 * rotvecs + h * rates + h * rotvecs_dot) / h**3,
            (3 * rotvecs - 2 * h * rates - h * rotvecs_dot) / h**2,
            rates,
        ))

    def _value_slopes(self) -> None:
        v, t, dt = self.scaled, self.u, self.dt
        self.slopes = None
        if len(t) < 3 or not v.shape[1]:
            return
        if self.method == "squad":
            m = np.empty_like(v)
            m[1:-1] = (v[2:] - v[:-2]) / (t[2:] - t[:-2])[:, None]
            m[0] = (v[1] - v[0]) / dt[0]
            m[-1] = (v[-1] - v[-2]) / dt[-1]
            self.slopes = m
        elif self.method == "spline":
            # Natural cubic spline: second derivatives M, zero at both ends.
            secant = np.diff(v, axis=0) / dt[:, None]
            inner = calc.tridiagonal(dt[:-1], 2 * (dt[:-1] + dt[1:]), dt[1:], 6 * np.diff(secant, axis=0))
            self.second = np.vstack((np.zeros((1, v.shape[1])), inner, np.zeros((1, v.shape[1]))))
            self.slopes = True

    # Sampling ----------------------------------------------------------------

    @staticmethod
    def _query(query: ArrayLike) -> FloatArray:
        """Query times (M,): finite, one dimension (a scalar is one time)."""
        s = np.asarray(query, dtype=np.float64)
        if s.ndim > 1:
            raise ValueError(f"Expected query times of shape (M,), got {s.shape}")
        if not np.isfinite(s).all():
            raise ValueError("Expected finite query times, got NaN or infinity")
        return s.reshape(-1)

    def _segments(self, s: FloatArray) -> tuple[FloatArray, np.ndarray, FloatArray]:
        s = np.clip(self._query(s), self.t[0], self.t[-1])
        i = np.clip(np.searchsorted(self.t, s, side="right") - 1, 0, max(len(self.t) - 2, 0))
        if len(self.t) == 1:
            return s, i, np.zeros_like(s)
        # τ from the segment's own two times (halved: exact, and their
        # difference stays finite), whatever the other keys.
        t = self.t / 2
        return s, i, (s / 2 - t[i]) / (t[i + 1] - t[i])

    def sample(self, query: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Rotations (M, 4), signs as the path has them (continuous along a
        segment), and numeric columns (M, C) at ``query`` (M,)."""
        s, i, tau = self._segments(query)
        return self._rotations(s, i, tau), self._values(s, i, tau)

    def rotations(self, query: ArrayLike) -> FloatArray:
        s, i, tau = self._segments(query)
        return self._rotations(s, i, tau)

    def values_at(self, query: ArrayLike) -> FloatArray:
        s, i, tau = self._segments(query)
        return self._values(s, i, tau)

    def _rotations(self, s, i, tau) -> FloatArray:
        q, K = self.q, len(self.t)
        if K == 1:
            return np.repeat(self.given, len(s), axis=0)
        method = self.method if K > 2 or self.method == "nlerp" else "slerp"
        if method == "slerp":
            out = unit_slerp(q[i], q[i + 1], tau, shortest=self.shortest)
        elif method == "nlerp":
            out = unit_nlerp(q[i], q[i + 1], tau)
        elif method == "squad":
            # Shoemake: slerp(slerp(q_i, q_i+1, τ), slerp(a_i, b_i, τ), 2τ(1 − τ)).
            inner = unit_slerp(q[i], q[i + 1], tau)
            outer = unit_slerp(self.a[i], self.b[i], tau)
            out = unit_slerp(inner, outer, 2 * tau * (1 - tau))
        else:
            (rotvec,) = self._spline_rotvecs(s, i)
            out = hamilton(q[i], calc.exp(0.5 * rotvec))
        # At a key's own time, the key itself (not the path's rounding of it).
        at_start, at_end = s == self.t[i], s == self.t[np.minimum(i + 1, K - 1)]
        if at_start.any() or at_end.any():
            ref = np.where(at_start[:, None], self.given[i], self.given[np.minimum(i + 1, K - 1)])
            # ...with the sign the path has there, so a segment stays continuous.
            ref = ref * np.where(np.sum(ref * out, axis=1) < 0, -1.0, 1.0)[:, None]
            out = np.where((at_start | at_end)[:, None], ref, out)
        return out

    def _values(self, s, i, tau) -> FloatArray:
        v = self.scaled
        if len(self.t) == 1 or not v.shape[1]:
            return self.values[np.zeros(len(s), dtype=int) if len(self.t) == 1 else i]
        a, b = v[i], v[i + 1]
        w = tau[:, None]
        if self.slopes is None:
            out = (1.0 - w) * a + w * b
        elif self.method == "squad":
            h = self.dt[i][:, None]
            h00, h10 = (1 + 2 * w) * (1 - w) ** 2, w * (1 - w) ** 2
            h01, h11 = w * w * (3 - 2 * w), w * w * (w - 1)
            out = h00 * a + h10 * h * self.slopes[i] + h01 * b + h11 * h * self.slopes[i + 1]
        else:
            h = self.dt[i][:, None]
            ma, mb = self.second[i], self.second[i + 1]
            left, right = 1.0 - w, w
            out = left * a + right * b + h * h / 6.0 * ((left**3 - left) * ma + (right**3 - right) * mb)
        # Back to the values' own scale (inf only where the exact curve passes
        # float64), and exact at the keys, as written (the blends are within an ulp).
        with np.errstate(over="ignore"):
            out = out * self._scale
        out = np.where((s == self.t[i])[:, None], self.values[i], out)
        return np.where((s == self.t[i + 1])[:, None], self.values[i + 1], out)

    # Rates -------------------------------------------------------------------

    def rates(self, query: ArrayLike, *, frame: str = "body") -> FloatArray:
        """Angular velocity (M, 3) of the interpolant at ``query``, radians per
        time unit, in the ``body`` or ``world`` axes. At a key, the segment
        that starts there (the one that ends there at the last key); 0 where
        a sample holds a key beyond the keys' times."""
        _check_frame(frame)
        raw = self._query(query)
        s, i, tau = self._segments(raw)
        omega = self._rates(s, i, tau, frame)
        held = (raw < self.t[0]) | (raw > self.t[-1])
        return np.where(held[:, None], 0.0, omega) + 0.0

    def accelerations(self, query: ArrayLike, *, frame: str = "body") -> FloatArray:
        """Angular acceleration (M, 3) of the interpolant at ``query``, radians
        per time unit squared, in the ``body`` axes (scipy's
        ``RotationSpline(t, r)(query, 2)``) or the ``world`` axes (the same
        vector turned by the rotation: Ṙω adds nothing, ω × ω = 0).
        ``spline`` and ``slerp`` (constant rate within each segment: 0);
        at a key, the segment that starts there."""
        _check_frame(frame)
        if self.method not in ("spline", "slerp"):
            raise ValueError(f"Angular acceleration is given for the spline and slerp methods, not {self.method}")
        raw = self._query(query)
        alpha = np.zeros((len(raw), 3))
        if self.method == "spline" and len(self.t) > 2:
            s, i, tau = self._segments(raw)
            rotvec, rotvec_dot, rotvec_ddot = self._spline_rotvecs(s, i, 2)
            alpha = calc.rate_from_rotvec_dot(rotvec, rotvec_ddot) + calc.acceleration_nonlinear_term(rotvec, rotvec_dot)
            if frame == "world":
                alpha = _turn(self._rotations(s, i, tau), alpha)
            alpha = self._per_time(alpha, 2)
        held = (raw < self.t[0]) | (raw > self.t[-1])
        return np.where(held[:, None], 0.0, alpha) + 0.0

    def _spline_rotvecs(self, s, i, derivatives: int = 0) -> list[FloatArray]:
        """The spline's rotation vector r(x) = ((c0·x + c1)·x + c2)·x on segment i
        at x = u(s) − u_i, then as many of its derivatives as asked (up to 2), in u."""
        c = self.coefficients[:, i]
        x = (self._unit(s) - self.u[i])[:, None]
        out = [((c[0] * x + c[1]) * x + c[2]) * x]
        if derivatives >= 1:
            out.append((3 * c[0] * x + 2 * c[1]) * x + c[2])
        if derivatives >= 2:
            out.append(6 * c[0] * x + 2 * c[1])
        return out

    def _rates(self, s, i, tau, frame) -> FloatArray:
        K = len(self.t)
        if K == 1:
            return np.zeros((len(s), 3))
        q = self.q
        method = self.method if K > 2 or self.method == "nlerp" else "slerp"
        # Per time unit from the segment's own duration (a segment's rates do
        # not depend on the other keys); the spline's, solved in u, converted.
        h = 2 * (self.t[i + 1] / 2 - self.t[i] / 2)
        if method == "spline":
            rotvec, rotvec_dot = self._spline_rotvecs(s, i, 1)
            body = self._per_time(calc.rate_from_rotvec_dot(rotvec, rotvec_dot))
            omega = body if frame == "body" else _turn(self._rotations(s, i, tau), body)
        elif method == "slerp":
            rel = hamilton(unit_inverse(q[i]), q[i + 1])
            if self.shortest:
                rel = calc.shortest(rel)
            body = 2.0 * calc.log(rel) / h[:, None]
            omega = body if frame == "body" else _turn(self._rotations(s, i, tau), body)
        else:
            if method == "nlerp":
                b = q[i + 1] * np.where(np.sum(q[i] * q[i + 1], axis=1) < 0, -1.0, 1.0)[:, None]
                mix = (1.0 - tau)[:, None] * q[i] + tau[:, None] * b
                norm = np.sqrt(np.sum(mix * mix, axis=1))[:, None]
                path = mix / norm
                dmix = b - q[i]
                dq = (dmix - path * np.sum(path * dmix, axis=1)[:, None]) / norm
            else:
                zero, one = np.zeros((len(s), 4)), np.ones(len(s))
                inner, d_inner = calc.dslerp(q[i], zero, q[i + 1], zero, tau, one)
                outer, d_outer = calc.dslerp(self.a[i], zero, self.b[i], zero, tau, one)
                path, dq = calc.dslerp(inner, d_inner, outer, d_outer, 2 * tau * (1 - tau), 2 - 4 * tau)
            dq = dq / h[:, None]  # per time unit, not per segment
            product = hamilton(unit_inverse(path), dq) if frame == "body" else hamilton(dq, unit_inverse(path))
            omega = 2.0 * product[:, 1:]
        return omega

    def corners(self) -> np.ndarray:
        """Indices of the inner keys where the angular rate jumps: the rate
        at the end of the segment before differs from that at the start of
        the one after by more than 1e-6 of its size. Every key of a path
        that turns for slerp and nlerp; none for the spline; for squad, the
        keys where very uneven times with large turns push the tangents'
        control points so far that one of squad's blends goes the other way
        round (numpy-quaternion's squad has the same corners)."""
        K = len(self.t)
        if K < 3:
            return np.zeros(0, dtype=int)
        before = np.arange(K - 2)
        after = before + 1
        left = self._rates(self.t[after], before, np.ones(K - 2), "body")
        right = self._rates(self.t[after], after, np.zeros(K - 2), "body")
        size = np.maximum(np.linalg.norm(left, axis=1), np.linalg.norm(right, axis=1))
        return after[np.linalg.norm(left - right, axis=1) > 1e-6 * np.maximum(size, 1e-300)]


def _check_frame(frame: str) -> None:
    if frame not in ("body", "world"):
        raise ValueError(f"Expected frame 'body' or 'world', got {frame!r}")


def _turn(q: FloatArray, v: FloatArray) -> FloatArray:
    """v (N, 3) rotated by q (N, 4): body axes to world axes."""
    p = np.concatenate((np.zeros((len(v), 1)), v), axis=1)
    return hamilton(hamilton(q, p), unit_inverse(q))[:, 1:]


def interpolate_keyframes(times: ArrayLike, keys: ArrayLike, query: ArrayLike, *, method: str = "slerp",
                          values: ArrayLike | None = None, extrapolate: str = "error", shortest: bool = True,
                          canonical: bool = True) -> FloatArray | tuple[FloatArray, FloatArray]:
    """Sample keyframes with any method: rotations (M, 4) at ``query`` (M,),
    and the numeric ``values`` (M, C) too when they are given. Outside the
    keys' times ``extrapolate="error"`` raises ValueError and ``"hold"`` holds
    the first or last key. ``shortest=False`` is slerp's long path (the
    keys' own signs). See :class:`Keyframes` for the methods.

    >>> import numpy as np
    >>> keys = [[1.0, 0, 0, 0], [np.sqrt(0.5), 0, 0, np.sqrt(0.5)], [0.0, 0, 0, 1]]
    >>> q = interpolate_keyframes([0, 1, 2], keys, [0, 1, 2], method="squad")
    >>> np.allclose(q, keys)
    True
    """
    path = Keyframes(times, keys, values, method=method, shortest=shortest)
    shape = np.shape(query)  # the samples come back in the query's own shape: (2, 2) gives (2, 2, 4)
    s = np.asarray(query, dtype=np.float64).reshape(-1)
    if not np.isfinite(s).all():
        raise ValueError("Expected finite query times, got NaN or infinity")
    if extrapolate not in ("error", "hold"):
        raise ValueError(f"Expected extrapolate 'error' or 'hold', got {extrapolate!r}")
    outside = (s < path.t[0]) | (s > path.t[-1])
    if extrapolate == "error" and outside.any():
        first = s[np.flatnonzero(outside)[0]]
        raise ValueError(f"query time {first:g} is outside the keyframes' [{path.t[0]:g}, {path.t[-1]:g}]")
    q, v = path.sample(s)
    q = finish(q, canonical=canonical).reshape(shape + (4,))
    return (q, (v + 0.0).reshape(shape + v.shape[-1:])) if values is not None else q


def resample(
    times: ArrayLike, keys: ArrayLike, query: ArrayLike, *, extrapolate: str = "error", shortest: bool = True,
    canonical: bool = True,
) -> FloatArray:
    """Piecewise slerp through keyframes: ``keys`` (K, 4) at strictly
    increasing ``times`` (K,), sampled at ``query`` (M,), on each segment the
    shortest path (or, ``shortest=False``, the one the keys' signs give).
    Outside [times[0], times[-1]] ``extrapolate="error"`` raises ValueError
    and ``"hold"`` holds the first or last key.

    >>> import numpy as np
    >>> keys = [[1.0, 0, 0, 0], [np.sqrt(0.5), 0, 0, np.sqrt(0.5)]]
    >>> np.allclose(resample([0, 2], keys, [1.0]), [[np.cos(np.pi / 8), 0, 0, np.sin(np.pi / 8)]])
    True
    """
    return interpolate_keyframes(times, keys, query, method="slerp", extrapolate=extrapolate, shortest=shortest,
                                 canonical=canonical)
