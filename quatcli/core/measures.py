"""Measures of a series of rotations: mean, alignment of vectors, uniform
random rotations, and the running composition and its inverse.

Quaternions in and out follow the rule of :mod:`quatcli.quaternion` (w, x,
y, z unless ``scalar_last=True``; zero or non-finite raises; non-unit is
normalised; output canonical). Each measure that a stream needs is also
given as an accumulator over chunks, so memory stays flat: :class:`MeanSum`
for :func:`mean`, :class:`AlignSum` for :func:`align`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from .matrix import quat_from_matrix, rotate_points
from .quaternion import (FloatArray, as_array, as_quat, finish, hamilton, unit_and_norm, unit_distance,
                         unit_inverse)


# --- mean -------------------------------------------------------------------

class MeanSum:
    """Σ wᵢ qᵢ qᵢᵀ (4×4) and Σ wᵢ over chunks of unit quaternions: the
    chordal L2 mean is the eigenvector of the largest eigenvalue (Markley
    et al. 2007; scipy's ``Rotation.mean``). Signs do not matter: q qᵀ is
    the same for −q."""

    def __init__(self) -> None:
        self.matrix = np.zeros((4, 4))
        self.weight = 0.0
        self.count = 0

    def add(self, q: FloatArray, weights: FloatArray | None = None) -> None:
        w = np.ones(len(q)) if weights is None else np.asarray(weights, dtype=np.float64)
        self.matrix += (q * w[:, None]).T @ q
        self.weight += float(np.sum(w))
        self.count += len(q)

    def mean(self) -> FloatArray:
        if self.count == 0 or not self.weight > 0:
            raise ValueError("Expected at least one rotation with a positive weight, got none")
        _, vectors = np.linalg.eigh(self.matrix)
        return finish(vectors[:, -1])


def _weights(weights: ArrayLike | None, n: int, *, allow_inf: bool = False) -> FloatArray | None:
    if weights is None:
        return None
    w = np.asarray(weights, dtype=np.float64).reshape(-1)
    if w.shape != (n,):
        raise ValueError(f"Expected weights with shape ({n},), one per rotation, got {w.shape}")
    finite = ~np.isnan(w) & (np.isfinite(w) | (allow_inf & (w > 0)))
    if not finite.all() or (w < 0).any():
        raise ValueError("Expected finite, non-negative weights" + (" (or one inf)" if allow_inf else ""))
    return w


def mean(q: ArrayLike, weights: ArrayLike | None = None, *, scalar_last: bool = False) -> FloatArray:
    """The rotation (4,) minimising the weighted sum of squared chordal
    distances ‖R − Rᵢ‖²_F to rotations (N, 4): scipy's ``Rotation.mean``.

    >>> import numpy as np
    >>> z = [[np.cos(a / 2), 0, 0, np.sin(a / 2)] for a in np.radians([10, 20, 30])]
    >>> np.allclose(mean(z), [np.cos(np.radians(10)), 0, 0, np.sin(np.radians(10))])
    True
    """
    q = as_quat(q, scalar_last=scalar_last).reshape(-1, 4)
    acc = MeanSum()
    acc.add(q, _weights(weights, len(q)))
    out = acc.mean()
    return np.roll(out, -1) if scalar_last else out


def spread(q: ArrayLike, centre: ArrayLike, *, degrees: bool = True, scalar_last: bool = False) -> FloatArray:
    """Angles (N,) from each rotation to ``centre``, in degrees unless
    ``degrees=False``: what :func:`mean` leaves over."""
    q = as_quat(q, scalar_last=scalar_last).reshape(-1, 4)
    c = as_quat(centre, scalar_last=scalar_last, name="centre")
    angles = unit_distance(q, c)
    return np.rad2deg(angles) if degrees else angles


# --- align ------------------------------------------------------------------

class AlignSum:
    """Σ wᵢ vᵢ uᵢᵀ (3×3), the attitude profile matrix of Wahba's problem,
    over chunks of vector pairs; :meth:`solve` gives the rotation R
    minimising Σ wᵢ ‖vᵢ − R uᵢ‖² (Kabsch), and whether it is unique."""

    #: Singular values below this fraction of the largest count as zero:
    #: numpy's matrix_rank tolerance (3·ε), the rounding of B itself. A
    #: looser one (1e-10) took weights [1e10, 1] for a single direction.
    RANK_TOLERANCE = 3 * np.finfo(float).eps

    def __init__(self) -> None:
        self.matrix = np.zeros((3, 3))
        self.weight = 0.0
        self.count = 0

    def add(self, u: FloatArray, v: FloatArray, weights: FloatArray | None = None) -> None:
        w = np.ones(len(u)) if weights is None else weights
        self.matrix += (v * w[:, None]).T @ u
        self.weight += float(np.sum(w))
        self.count += len(u)

    def sensitivity(self) -> FloatArray:
        """scipy's sensitivity matrix (3, 3) of the solution:
        mean(w)/ζ · (κ·I + B·Bᵀ), from B's singular values s (the last one
        negated when the best fit had to undo a reflection), with
        ζ = (s₁+s₂)(s₂+s₃)(s₃+s₁) and κ = s₁s₂ + s₂s₃ + s₃s₁."""
        U, s, Vt = np.linalg.svd(self.matrix)
        if np.linalg.det(U @ Vt) < 0:
            s = s * np.array([1.0, 1.0, -1.0])
        zeta = (s[0] + s[1]) * (s[1] + s[2]) * (s[2] + s[0])
        kappa = s[0] * s[1] + s[1] * s[2] + s[2] * s[0]
        return (self.weight / self.count) / zeta * (kappa * np.eye(3) + self.matrix @ self.matrix.T)

    def solve(self) -> tuple[FloatArray, bool]:
        """(unit quaternion of R, unique?)."""
        if self.count == 0 or not self.weight > 0:
            raise ValueError("Expected at least one pair of vectors with a positive weight, got none")
        U, s, Vt = np.linalg.svd(self.matrix)
        d = 1.0 if np.linalg.det(U @ Vt) >= 0 else -1.0
        R = U @ np.diag([1.0, 1.0, d]) @ Vt
        scale = s[0] if s[0] > 0 else 1.0
        # Unique unless B has rank < 2, or a reflection had to be undone
        # with the two smallest singular values equal.
        unique = s[1] > self.RANK_TOLERANCE * scale and not (d < 0 and abs(s[1] - s[2]) <= self.RANK_TOLERANCE * scale)
        if not s[1] > self.RANK_TOLERANCE * scale:
            # One direction (a single pair, or all pairs parallel): any turn about
            # it is as good; the smallest one, as scipy returns.
            return exact_turn(Vt[0], U[:, 0]), False
        return quat_from_matrix(R), bool(unique)


def align(u: ArrayLike, v: ArrayLike, weights: ArrayLike | None = None, *, return_sensitivity: bool = False,
          scalar_last: bool = False) -> tuple[FloatArray, float, bool] | tuple[FloatArray, float, bool, FloatArray]:
    """The rotation R minimising Σ wᵢ ‖vᵢ − R·uᵢ‖² over vector pairs uᵢ, vᵢ
    (N, 3) (scipy's ``Rotation.align_vectors(v, u, weights)``), as
    ``(quaternion (4,), rmsd, unique)``: rmsd = √(Σ wᵢ ‖vᵢ − R·uᵢ‖² / Σ wᵢ),
    and ``unique`` False when the vectors do not fix the rotation (all
    parallel, or a single pair).

    One weight may be ``inf``: that pair is then aligned exactly (the
    smallest turn taking uᵢ's direction to vᵢ's) and the others fix only the
    turn about it, by their weights; rmsd is over the others. A single pair
    is aligned so too. ``return_sensitivity`` (finite weights only) adds
    scipy's sensitivity matrix (3, 3): the covariance of the estimate's
    rotation vector, up to the variance of the vectors' errors (Markley).

    >>> import numpy as np
    >>> q, rmsd, unique = align([[1, 0, 0], [0, 1, 0]], [[0, 1, 0], [-1, 0, 0]])
    >>> np.allclose(q, [np.sqrt(0.5), 0, 0, np.sqrt(0.5)]), round(rmsd, 12), unique
    (True, 0.0, True)
    """
    u = as_array(u, 3, "u").reshape(-1, 3)
    v = as_array(v, 3, "v").reshape(-1, 3)
    if u.shape != v.shape:
        raise ValueError(f"Expected u and v of the same shape, got u {u.shape} and v {v.shape}")
    if not (np.isfinite(u).all() and np.isfinite(v).all()):
        raise ValueError("Expected finite vectors, got NaN or infinity")
    w = _weights(weights, len(u), allow_inf=True)
    primary = np.flatnonzero(np.isinf(w)) if w is not None else np.array([], dtype=int)
    if len(primary) > 1:
        raise ValueError(f"Expected at most one infinite weight, got {len(primary)}")
    if return_sensitivity and (len(primary) or len(u) == 1):
        raise ValueError("Expected finite weights and more than one vector pair for the sensitivity matrix")
    if len(primary) or len(u) == 1:
        k = int(primary[0]) if len(primary) else 0
        if not (np.any(u[k]) and np.any(v[k])):  # no direction to align: scipy raises too
            raise ValueError(f"Cannot align zero length primary vectors (pair {k}: u {u[k].tolist()}, "
                             f"v {v[k].tolist()})")
    if len(primary):
        q, rmsd, unique = _align_to_primary(u, v, w, int(primary[0]))
        return (np.roll(q, -1) if scalar_last else q), rmsd, unique
    acc = AlignSum()
    acc.add(u, v, w)
    q, unique = acc.solve()
    rmsd = residual_rms(q, u, v, w)
    out = (np.roll(q, -1) if scalar_last else q), rmsd, unique
    return (*out, acc.sensitivity()) if return_sensitivity else out


def exact_turn(a: FloatArray, b: FloatArray) -> FloatArray:
    """The unit quaternion of the smallest rotation taking direction a to
    direction b (3,), from the half angle itself, so it stays exact near 0
    and near 180°; half a turn about the axis most perpendicular to a when
    they are exactly opposite (scipy's choice)."""
    a = a / np.linalg.norm(a)
    b = b / np.linalg.norm(b)
    cross = np.cross(a, b)
    size, dot = float(np.linalg.norm(cross)), float(a @ b)
    if dot >= 0:  # θ/2 from θ = atan2(|a×b|, a·b)
        half = np.arctan2(size, dot) / 2
        w, s = np.cos(half), np.sin(half)
    else:  # near a half turn, from what is left of it, δ = π − θ, which atan2 gives to full precision
        rest = np.arctan2(size, -dot) / 2
        w, s = np.sin(rest), np.cos(rest)
    if size <= 4 * np.finfo(float).eps:  # a × b is rounding alone: its direction says nothing
        if dot > 0:
            return np.array([1.0, 0.0, 0.0, 0.0])
        i = int(np.argmin(np.abs(a)))
        cross = np.zeros(3)
        cross[i - 1], cross[i - 2] = a[i - 2], -a[i - 1]
    axis = cross - (cross @ a) * a  # perpendicular to a, whatever rounding left in a × b
    return np.concatenate(([w], s * axis / np.linalg.norm(axis)))


def _align_to_primary(u: FloatArray, v: FloatArray, w: FloatArray | None, k: int) -> tuple[FloatArray, float, bool]:
    """Pair k aligned exactly, the others fixing the turn about v_k
    (scipy's ``_align_vectors_fixed``)."""
    if not (np.any(u[k]) and np.any(v[k])):
        raise ValueError("Expected non-zero vectors in the pair of infinite weight (or the only pair)")
    turn = exact_turn(u[k], v[k])
    axis = v[k] / np.linalg.norm(v[k])
    others = np.arange(len(u)) != k
    if not others.any():
        return finish(turn), 0.0, False
    weights = np.ones(len(u)) if w is None else w
    turned = rotate_points(turn, u[others])
    target, ws = v[others], weights[others]
    sin_terms = np.cross(turned, target) @ axis
    cos_terms = np.sum(turned * target, axis=1) - (turned @ axis) * (target @ axis)
    phi = np.arctan2(float(ws @ sin_terms), float(ws @ cos_terms))
    about = np.concatenate(([np.cos(phi / 2)], np.sin(phi / 2) * axis))
    q = finish(hamilton(about, turn))
    # Unique when some other pair has a component off the primary axis (in both vectors).
    off = np.linalg.norm(np.cross(turned, axis), axis=1) * np.linalg.norm(np.cross(target, axis), axis=1)
    unique = bool(np.any((ws > 0) & (off > 1e-12 * np.max(np.abs(np.concatenate((turned, target)))) ** 2)))
    rmsd = residual_rms(q, u[others], target, ws) if ws.sum() > 0 else 0.0
    return q, rmsd, unique


def residual_rms(q: FloatArray, u: FloatArray, v: FloatArray, weights: FloatArray | None = None) -> float:
    """√(Σ wᵢ ‖vᵢ − R·uᵢ‖² / Σ wᵢ), from the residuals themselves (no
    cancellation when the fit is near exact)."""
    d = v - rotate_points(q, u)
    squares = np.sum(d * d, axis=1)
    w = np.ones(len(u)) if weights is None else weights
    return float(np.sqrt(np.sum(w * squares) / np.sum(w)))


# --- random -----------------------------------------------------------------

def random(n: int | None = None, *, seed: int | np.random.Generator | None = None,
           scalar_last: bool = False) -> FloatArray:
    """Rotations uniform over SO(3), shape (4,) or (n, 4), canonical:
    normalised Gaussian 4-vectors are uniform on the unit sphere S³, and
    S³ covers SO(3) twice, evenly. ``seed`` (an int or a numpy Generator)
    makes them reproducible; the first k of n are the first k of any more.

    >>> random(2, seed=1).shape, bool(np.allclose(random(3, seed=7), random(3, seed=7)))
    ((2, 4), True)
    """
    rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)
    q = rng.standard_normal((1 if n is None else n, 4))
    # Gaussian samples neither overflow nor underflow a sum of squares, so one
    # scale a row does both the norm and the canonical sign (w ≥ 0).
    squares = np.einsum("ij,ij->i", q, q)
    odd = (squares == 0) | (q[:, 0] == 0)  # probability 0, handled all the same
    q *= (np.copysign(1.0, q[:, 0]) / np.sqrt(np.where(odd, 1.0, squares)))[:, None]
    if odd.any():
        q[odd] = finish(np.where(squares[odd, None] > 0, unit_and_norm(q[odd])[0], [1.0, 0.0, 0.0, 0.0]))
    q += 0.0  # an exact 0 component, negated, is no −0.0
    out = np.roll(q, -1, axis=-1) if scalar_last else q
    return out[0] if n is None else out


# --- series -----------------------------------------------------------------

def _product_scan(q: FloatArray, *, body: bool) -> FloatArray:
    """Running products (Hillis–Steele scan, log₂ N vectorised passes):
    row k is q_k·…·q_1 (world), or q_1·…·q_k with ``body``."""
    out = q.copy()
    shift = 1
    while shift < len(out):
        later, earlier = out[shift:], out[:-shift]
        out[shift:] = hamilton(earlier, later) if body else hamilton(later, earlier)
        shift *= 2
    return unit_and_norm(out)[0]


def cumulative(q: ArrayLike, *, body: bool = False, previous: ArrayLike | None = None,
               canonical: bool = True, scalar_last: bool = False) -> FloatArray:
    """The running composition of a series (N, 4): row k is r_k·…·r_1
    (each next rotation about the fixed axes), or r_1·…·r_k with ``body``
    (about the moving axes). ``previous`` is the composition of the rows
    before the series (for a stream read in chunks). The inverse of
    :func:`delta`.

    >>> import numpy as np
    >>> z45 = [np.cos(np.pi / 8), 0, 0, np.sin(np.pi / 8)]
    >>> np.allclose(cumulative([z45, z45])[1], [np.sqrt(0.5), 0, 0, np.sqrt(0.5)])
    True
    """
    q = as_quat(q, scalar_last=scalar_last).reshape(-1, 4)
    out = _product_scan(q, body=body)
    if previous is not None and len(out):
        p = as_quat(previous, scalar_last=scalar_last, name="previous")
        out = unit_and_norm(hamilton(p, out) if body else hamilton(out, p))[0]
    return finish(out, canonical=canonical, scalar_last=scalar_last)


def delta(q: ArrayLike, *, body: bool = False, previous: ArrayLike | None = None,
          canonical: bool = True, scalar_last: bool = False) -> FloatArray:
    """The rotation from each row of a series (N, 4) to the next: d_1 = q_1
    (or q_1·p⁻¹ after ``previous`` p), d_k = q_k·q_{k−1}⁻¹ (about the fixed
    axes), or q_{k−1}⁻¹·q_k with ``body``. :func:`cumulative` undoes it.

    >>> import numpy as np
    >>> q = np.array([[1.0, 0, 0, 0], [np.sqrt(0.5), 0, 0, np.sqrt(0.5)]])
    >>> np.allclose(cumulative(delta(q)), q)
    True
    """
    q = as_quat(q, scalar_last=scalar_last).reshape(-1, 4)
    before = np.empty_like(q)
    if len(q):
        first = (np.array([1.0, 0, 0, 0]) if previous is None
                 else as_quat(previous, scalar_last=scalar_last, name="previous"))
        before[0] = first
        before[1:] = q[:-1]
    inverse = unit_inverse(before)
    out = hamilton(inverse, q) if body else hamilton(q, inverse)
    return finish(unit_and_norm(out)[0] if len(out) else out, canonical=canonical, scalar_last=scalar_last)
