"""Which conventions make several texts of numbers the same rotation.

"scipy gives me different numbers than Unity": given the same rotation
written two (or more) ways, list every reading of each (quaternion in either
order; Euler angles in each of the 24 conventions, degrees or radians, or in
a preset's own written order; a rotation vector; a matrix, active or
passive) under which they all agree, best first (SPEC §9).

Each reading carries the error its printed digits allow: numbers written
with d decimals are off by at most e = ½·10⁻ᵈ each, which moves the
rotation by at most 4e radians for a quaternion, 3e for a matrix, 3e (in the
angles' unit) for Euler angles and 2e for a rotation vector. Two readings
agree when their rotations are within the sum of their errors (or within
``tol`` when it is given).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import ArrayLike

from .axisangle import quat_from_rotvec
from .euler import SEQUENCES, quat_from_euler
from .frames import PRESETS, Preset, is_right_handed, written_order
from .matrix import nearest_rotation, quat_from_matrix
from .quaternion import FloatArray, from_scalar_last, unit_distance


@dataclass(frozen=True)
class Reading:
    """One way of reading a text's numbers: the rotation it gives and the
    error (radians) the printed digits allow."""

    kind: str  # quat, euler, rotvec, matrix
    q: FloatArray
    error: float
    scalar_last: bool = False
    seq: str = ""
    order: str = ""
    degrees: bool = True
    passive: bool = False
    #: Each angle's sign in sequence order where a preset turns some the other way (FRotator's "+--").
    signs: str = ""
    #: The norm a quaternion was written with, when far from 1 (glm's 1,2,3,4): read normalised.
    normalised_from: float | None = None
    #: Read in the mirror handedness (x flipped: a left-handed engine's numbers against a
    #: right-handed one's, Unity's against three.js's, as UnityGLTF converts them).
    mirrored: bool = False
    #: A matrix off a rotation by more than its digits allow (the matrix of a quaternion
    #: printed with fewer digits, scipy issue 12304's): read as the nearest rotation.
    orthonormalised_from: float | None = None

    @property
    def label(self) -> str:
        text = self._label()
        if self.normalised_from is not None:
            text += f" (normalised from norm {self.normalised_from:.6g})"
        if self.orthonormalised_from is not None:
            text += f" (the nearest rotation: off one by {self.orthonormalised_from:.2g})"
        if self.mirrored:
            text += ", mirrored (x flipped: left- against right-handed)"
        return text

    def _label(self) -> str:
        unit = "degrees" if self.degrees else "radians"
        if self.kind == "quat":
            return "quaternion " + ("x,y,z,w" if self.scalar_last else "w,x,y,z")
        if self.kind == "euler":
            kind = "intrinsic" if self.seq.isupper() else "extrinsic"
            written = f" written {','.join(self.order)}" if self.order else ""
            signs = f" signs {self.signs}" if self.signs else ""
            return f"euler {self.seq} ({kind}){written}{signs}, {unit}"
        if self.kind == "rotvec":
            return f"rotation vector, {unit}"
        return "matrix, " + ("passive (or active, column-major)" if self.passive else "active")

    def presets(self) -> list[str]:
        """The presets that read these numbers this way."""
        return [p.name for p in PRESETS if _reads(p, self)]


def _reads(p: Preset, r: Reading) -> bool:
    if r.kind == "quat":
        return p.scalar_last is not None and p.scalar_last == r.scalar_last
    if r.kind == "euler":
        own_order = written_order(p.euler, p.angle_order) if p.euler else None
        return (p.euler == r.seq and p.degrees == r.degrees and p.angle_signs == r.signs
                and (own_order is not None) == bool(r.order) and (not r.order or p.angle_order == r.order))
    if r.kind == "rotvec":
        return p.rotvec and p.degrees == r.degrees
    # A column-major active matrix (glTF's, three.js's) is written as a row-major passive one.
    return (p.passive != (p.matrix_order == "column")) == r.passive


def printed_error(decimals: int) -> float:
    """How far a number written with this many decimals may be from its value."""
    return 0.5 * 10.0 ** (-decimals)


#: A float32 (PX4, ArduPilot, phones) printed with 7 or more significant digits is off
#: its value by up to about 6e-8 relative, and a float32 quaternion's norm by up to 3e-7.
FLOAT32_RELATIVE, FLOAT32_NORM = 6e-8, 3e-7


def readings(numbers: ArrayLike, decimals, *, significant: int = 0, tol: float | None = None,
             mirrors: bool = True) -> list[Reading]:
    """Every reading of 3, 4 or 9 numbers written with ``decimals``
    decimals (one for all, or one a number), ``significant`` the most
    significant digits any shows (7 or more: float32 is allowed for).
    Quaternions within what the digits allow of norm 1 (widened by ``tol``)
    are read as written; others normalised, and the reading says so.
    Matrices must be rotations to within the digits. ``mirrors`` adds each
    reading in the other handedness."""
    v = np.asarray(numbers, dtype=np.float64).reshape(-1)
    each = np.broadcast_to(printed_error_of(decimals), v.shape)
    e = float(np.max(each)) if v.size else 0.0
    f32 = significant >= 7
    if f32:  # float32's rounding, in the numbers' own unit
        e += FLOAT32_RELATIVE * float(np.max(np.abs(v), initial=0.0))
    out: list[Reading] = []
    if len(v) == 4:
        norm = float(np.linalg.norm(v))
        if norm == 0:
            return out
        gate = float(np.sum(np.abs(v) * each)) + (FLOAT32_NORM if f32 else 0.0) + 1e-12 + (tol or 0.0)
        far = abs(norm - 1.0) > gate
        for scalar_last in (False, True):
            q = from_scalar_last(v) if scalar_last else v
            out.append(Reading("quat", q / norm, 4 * e / min(norm, 1.0), scalar_last=scalar_last,
                               normalised_from=norm if far else None))
    elif len(v) == 3:
        for degrees in (True, False):
            unit_error = np.radians(e) if degrees else e
            for seq in SEQUENCES:
                out.append(Reading("euler", quat_from_euler(v, seq=seq, degrees=degrees), 3 * unit_error,
                                   seq=seq, degrees=degrees))
            for p in PRESETS:  # a preset's own written order (Unity's x,y,z of z-x-y), and signs (FRotator's)
                perm = written_order(p.euler, p.angle_order) if p.euler else None
                if (perm or p.angle_signs) and not any(r.seq == p.euler and r.order == (p.angle_order or "") and
                                                       r.signs == p.angle_signs and r.degrees == degrees for r in out):
                    angles = v[np.argsort(perm)] if perm else v
                    if p.angle_signs:
                        angles = angles * np.array([-1.0 if c == "-" else 1.0 for c in p.angle_signs])
                    out.append(Reading("euler", quat_from_euler(angles, seq=p.euler, degrees=degrees),
                                       3 * unit_error, seq=p.euler, order=p.angle_order if perm else "",
                                       degrees=degrees, signs=p.angle_signs))
            out.append(Reading("rotvec", quat_from_rotvec(v, degrees=degrees), 2 * unit_error, degrees=degrees))
    elif len(v) == 9:
        m = v.reshape(3, 3)
        defect = float(np.max(np.abs(m @ m.T - np.eye(3))))
        allowed = 6 * e + 1e-12
        # A matrix computed from a quaternion of fewer digits is off a rotation by what
        # those digits allow, not its own (scipy issue 12304): up to MATRIX_DEFECT, read
        # as the nearest rotation, its error widened by how far off it is.
        if defect <= max(allowed + (tol or 0.0), MATRIX_DEFECT) and np.linalg.det(m) > 0:
            far = defect > allowed + (tol or 0.0)
            for passive in (False, True):
                r = nearest_rotation(m.T if passive else m)
                out.append(Reading("matrix", quat_from_matrix(r), 3 * e + (2 * defect if far else 0.0),
                                   passive=passive, orthonormalised_from=defect if far else None))
    else:
        raise ValueError(f"Expected 3 numbers (Euler angles, a rotation vector), 4 (a quaternion) or 9 "
                         f"(a matrix), got {len(v)}")
    if mirrors:
        out += [replace(r, q=r.q * _MIRROR, mirrored=True) for r in out]
    return out


#: A 9-number text further than this from a rotation (the largest entry of
#: M·Mᵀ − I) is no matrix: a float32 or a 4-digit quaternion's matrix is within it.
MATRIX_DEFECT = 1e-3

#: q in the mirror handedness (x flipped): the vector part turns as a pseudovector, (w, x, −y, −z).
_MIRROR = np.array([1.0, 1.0, -1.0, -1.0])


def printed_error_of(decimals) -> FloatArray:
    """:func:`printed_error` of one count of decimals, or of one a number."""
    return 0.5 * 10.0 ** (-np.asarray(decimals, dtype=np.float64))


@dataclass(frozen=True)
class Match:
    """Readings, one a text, under which the texts are one rotation; the
    residual is the largest angle (radians) between any two of them."""

    readings: tuple[Reading, ...]
    residual: float
    #: The presets that read each text so, all of one handedness but where a
    #: mirrored reading turns it; None: each reading's own.
    presets: tuple[tuple[str, ...], ...] | None = None
    #: Equal numbers from a left- and a right-handed program: mirror images.
    mirror_images: bool = False

    def presets_of(self, i: int) -> list[str]:
        return list(self.presets[i]) if self.presets is not None else self.readings[i].presets()


def right_handed(p: Preset) -> bool:
    """Whether a preset's world axes are right-handed (no axes: the maths', right)."""
    return p.axes is None or is_right_handed(p.axes.split("/")[0])


_HAND = {p.name: right_handed(p) for p in PRESETS}


def by_handedness(m: Match) -> list[Match]:
    """A match as one row a consistent handedness: text 1's presets of one
    hand, the others' of the same (or the other for a mirrored reading); and
    where the same numbers are read by programs of both hands, a row of them
    marked as mirror images (SPEC §18)."""
    lists = [r.presets() for r in m.readings]
    if len({_HAND[n] for names in lists for n in names}) < 2:
        return [replace(m, presets=tuple(tuple(x) for x in lists))]
    rows = []
    for cross in (False, True):
        for hand in (True, False):
            picked = []
            for i, (r, names) in enumerate(zip(m.readings, lists)):
                want = hand if i == 0 else hand != (r.mirrored != cross)
                picked.append(tuple(n for n in names if _HAND[n] == want))
            if cross and not any(not r.mirrored for r in m.readings[1:]):
                continue
            if all(p or not names for p, names in zip(picked, lists)) and any(picked):
                rows.append(replace(m, presets=tuple(picked), mirror_images=cross))
    return rows or [replace(m, presets=tuple(tuple(x) for x in lists))]


#: At most this many matches are listed: a rotation every convention writes
#: alike (the identity, a turn about one axis) agrees in millions of ways.
MATCH_LIMIT = 1000


def identify(texts: list[tuple[ArrayLike, int]], *, tol: float | None = None,
             limit: int = MATCH_LIMIT, fixed: dict[int, str] | None = None) -> list[Match]:
    """Every combination of readings (one for each ``(numbers, decimals)``)
    that gives one rotation, best first: smallest residual, then the most
    presets that read the texts so; at most ``limit`` of them (see
    :func:`count_matches` for how many there are). ``tol`` (radians)
    replaces the printed digits' errors. ``fixed`` maps a text's index to
    the preset whose own Euler reading alone it has (its labels said so:
    Unreal's ``P= Y= R=``).

    Readings of one text that give the same rotation are searched as one
    (the 50 readings of ``0,0,0`` are all the identity), so the search grows
    with the distinct rotations, not with the product of every reading.

    >>> import numpy as np
    >>> s = np.sqrt(0.5)
    >>> best = identify([([0, 0, s, s], 9), ([0, 0, 90], 0)])[0]
    >>> [r.label for r in best.readings][:1], best.residual < 1e-9
    (['quaternion x,y,z,w'], True)
    """
    combos = _cluster_combos(texts, tol, fixed)
    matches: list[Match] = []
    for group in combos:
        for chosen in itertools.product(*group):
            if all(_agree(a, b, tol) for a, b in itertools.combinations(chosen, 2)):
                matches.append(Match(chosen, max(float(unit_distance(a.q, b.q))
                                                 for a, b in itertools.combinations(chosen, 2))))
                if len(matches) >= limit:
                    break
        if len(matches) >= limit:
            break
    ranked = sorted(matches, key=lambda m: (round(m.residual, 12), sum(r.mirrored for r in m.readings),
                                            sum(r.normalised_from is not None for r in m.readings),
                                            -sum(bool(r.presets()) for r in m.readings)))
    rows = [row for m in ranked for row in by_handedness(m)]
    # Mirror images after every reading of one handedness, keeping the order otherwise.
    return sorted(rows, key=lambda m: m.mirror_images)[:limit]


def count_matches(texts: list[tuple[ArrayLike, int]], *, tol: float | None = None,
                  fixed: dict[int, str] | None = None) -> int:
    """How many combinations of readings agree, without listing them (at
    most the product of the agreeing groups' sizes: a group's readings give
    one rotation, so they agree alike but for their error bounds)."""
    return sum(int(np.prod([len(g) for g in group])) for group in _cluster_combos(texts, tol, fixed))


def _cluster_combos(texts, tol, fixed=None) -> list[tuple[list[Reading], ...]]:
    """Combinations of reading groups that agree, best first; a group is the
    readings of one text that give the same rotation (within 1e-12 rad),
    the most-preset readings first."""
    if len(texts) < 2:
        raise ValueError(f"Expected at least two texts to compare, got {len(texts)}")
    groups = []
    for i, (numbers, decimals, *significant) in enumerate(texts):  # the first text is never mirrored
        found = readings(numbers, decimals, significant=significant[0] if significant else 0, tol=tol, mirrors=i > 0)
        if fixed and i in fixed:
            found = [r for r in found if r.kind == "euler" and fixed[i] in r.presets()]
        groups.append(_groups(found))
    combos: list[tuple[list[Reading], ...]] = [(g,) for g in groups[0]]
    for later in groups[1:]:
        combos = [combo + (g,) for combo in combos for g in later
                  if all(_groups_agree(a, g, tol) for a in combo)]
    residual = lambda combo: max(float(unit_distance(a[0].q, b[0].q)) for a, b in itertools.combinations(combo, 2))  # noqa: E731
    return sorted(combos, key=lambda c: round(residual(c), 12))


def _groups(found: list[Reading]) -> list[list[Reading]]:
    groups: list[list[Reading]] = []
    for r in found:
        for g in groups:
            if float(unit_distance(g[0].q, r.q)) <= 1e-12:
                g.append(r)
                break
        else:
            groups.append([r])
    for g in groups:
        g.sort(key=lambda r: -len(r.presets()))
    return groups


def _groups_agree(a: list[Reading], b: list[Reading], tol: float | None) -> bool:
    """Whether some reading of a agrees with some of b: the groups' rotations
    are one within the largest bounds of either (each pair is checked again
    when the groups are expanded)."""
    limit = tol if tol is not None else max(r.error for r in a) + max(r.error for r in b) + 3e-12
    return float(unit_distance(a[0].q, b[0].q)) <= limit


def _agree(a: Reading, b: Reading, tol: float | None) -> bool:
    limit = tol if tol is not None else a.error + b.error + 1e-12
    return float(unit_distance(a.q, b.q)) <= limit
