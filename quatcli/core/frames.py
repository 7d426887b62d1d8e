"""Axes and the conventions of the ecosystems rotations come from.

Axes are three letters, the direction of x, y and z: F/B forward/back, L/R
left/right, U/D up/down (``FLU`` is ROS's base_link, ``RUF`` Unity's,
``FRD`` an aircraft's, ``RDF`` an OpenCV camera's). Left-handed sets are
allowed. An attitude (body to world) may name both, ``WORLD/BODY``
(``FRD/FRD`` for PX4's NED world, F = north; ``RFU/FLU`` for ROS's ENU
world with an FLU body, as mavros converts).

Going from axes A to axes B is the signed permutation C = M_Bᵀ·M_A (M's
columns: the axes' directions in F, L, U), a point p ↦ C·p, a rotation
R ↦ C_w·R·C_bᵀ. When C has determinant −1 (one side left-handed) the
quaternion's vector part turns as a pseudovector: C·R·Cᵀ = (−C)·R·(−C)ᵀ,
and −C is a rotation, so q ↦ q(−C)·q·q(−C)⁻¹ in quaternions.

:data:`~quatcli.core.presets.PRESETS` (in :mod:`.presets`) is one table of
records, read by code that has no case for any ecosystem (SPEC §9).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from .presets import PRESET_NAMES, PRESETS, Preset, preset  # noqa: F401  (the table lives there; read here too)
from .quaternion import FloatArray, as_quat, finish, hamilton, unit_inverse

#: Each letter's direction in the reference axes forward, left, up.
DIRECTIONS = {"F": (0, 1.0), "B": (0, -1.0), "L": (1, 1.0), "R": (1, -1.0), "U": (2, 1.0), "D": (2, -1.0)}

#: Geographic world frames by their usual names, as axes letters with F = north:
#: NED (x north, y east, z down), ENU (x east, y north, z up), NWU (x north, y west, z up).
WORLD_NAMES = {"NED": "FRD", "ENU": "RFU", "NWU": "FLU"}


def axes_matrix(letters: str) -> FloatArray:
    """The 3×3 matrix whose columns are the directions of x, y, z in forward,
    left, up coordinates, for three letters naming each of F/B, L/R, U/D once.

    >>> axes_matrix("RUF").astype(int).tolist()       # Unity: x right, y up, z forward
    [[0, 0, 1], [-1, 0, 0], [0, 1, 0]]
    """
    text = letters.strip().upper()
    if len(text) != 3 or any(c not in DIRECTIONS for c in text):
        raise ValueError(f"Expected axes as three letters of F/B, L/R, U/D (FLU, RUF, FRD…), got {letters!r}")
    m = np.zeros((3, 3))
    for column, letter in enumerate(text):
        row, sign = DIRECTIONS[letter]
        if m[row].any():
            raise ValueError(f"Expected axes naming each of F/B, L/R and U/D once, got {letters!r}")
        m[row, column] = sign
    return m


def is_right_handed(letters: str) -> bool:
    """Whether x × y = z for these axes (FLU, FRD, RDF yes; RUF, FRU no)."""
    return bool(np.linalg.det(axes_matrix(letters)) > 0)


def written_order(seq: str, order: str | None) -> list[int] | None:
    """Column positions of a sequence's angles as written in ``order``
    (letters of the sequence's axes), or None when they are the sequence's own.

    >>> written_order("zxy", "xyz")       # Unity: Euler(x, y, z), applied z, x, y
    [1, 2, 0]
    """
    if not order:
        return None
    letters = seq.lower()
    if len(set(letters)) != 3 or sorted(order.lower()) != sorted(letters):
        return None
    perm = [letters.index(c) for c in order.lower()]
    return None if perm == [0, 1, 2] else perm


@dataclass(frozen=True)
class Axes:
    """World and body axes of an attitude; one set of letters is both."""

    world: str
    body: str

    @classmethod
    def parse(cls, text: str) -> "Axes":
        """``"FLU"`` or ``"RFU/FLU"`` (world/body); ``NED``, ``ENU``, ``NWU``
        name the world letters (``ENU/FLU`` is ``RFU/FLU``).

        >>> Axes.parse("rfu/flu"), Axes.parse("NED")
        (Axes(world='RFU', body='FLU'), Axes(world='FRD', body='FRD'))
        """
        parts = [WORLD_NAMES.get(part, part) for part in text.strip().upper().split("/")]
        if len(parts) > 2 or not all(parts):
            raise ValueError(f"Expected axes as LETTERS or WORLD/BODY (FLU, RFU/FLU, NED/FRD), got {text!r}")
        world, body = parts if len(parts) == 2 else (parts[0], parts[0])
        axes_matrix(world), axes_matrix(body)  # checked
        if is_right_handed(world) != is_right_handed(body):
            raise ValueError(f"Expected world and body axes of the same handedness, got {text!r}: a rotation "
                             "from one to the other would be a reflection")
        return cls(world, body)

    def __str__(self) -> str:
        return self.world if self.world == self.body else f"{self.world}/{self.body}"


def change_matrix(source: str, target: str) -> FloatArray:
    """C with p_target = C·p_source, for axes letters.

    >>> change_matrix("RUF", "FLU").astype(int).tolist()   # Unity to ROS: (z, −x, y)
    [[0, 0, 1], [-1, 0, 0], [0, 1, 0]]
    """
    return axes_matrix(target).T @ axes_matrix(source)


def _proper_quat(c: FloatArray) -> FloatArray:
    """The quaternion of ±C, whichever is a rotation (C is a signed permutation)."""
    from .matrix import quat_from_matrix

    proper = c if np.linalg.det(c) > 0 else -c
    return quat_from_matrix(proper)


class FrameChange:
    """Re-expresses rotations, points and angular rates given in one set of
    axes in another (SPEC §9). ``FrameChange(Axes.parse("RUF"), Axes.parse("FLU"))``
    is Unity to ROS.

    >>> import numpy as np
    >>> unity_to_ros = FrameChange("RUF", "FLU")
    >>> unity_to_ros.points([1.0, 2.0, 3.0]).tolist()          # (z, −x, y)
    [3.0, -1.0, 2.0]
    """

    def __init__(self, source: Axes | str, target: Axes | str, *, scale: float = 1.0):
        source = Axes.parse(source) if isinstance(source, str) else source
        target = Axes.parse(target) if isinstance(target, str) else target
        for axes in (source, target):  # C_w·R·C_bᵀ is a rotation only if both change handedness alike
            if is_right_handed(axes.world) != is_right_handed(axes.body):
                raise ValueError(f"Expected world and body axes of the same handedness, got {axes}")
        self.source, self.target = source, target
        #: Positions are also multiplied by this (lengths between presets' units, --scale).
        self.scale = float(scale)
        self.world = change_matrix(source.world, target.world)
        self.body = change_matrix(source.body, target.body)
        self._qw = _proper_quat(self.world)
        self._qb_inverse = unit_inverse(_proper_quat(self.body))

    @property
    def identity(self) -> bool:
        return bool(np.array_equal(self.world, np.eye(3)) and np.array_equal(self.body, np.eye(3)))

    def rotations(self, q: ArrayLike, *, canonical: bool = True) -> FloatArray:
        """Rotations (..., 4) re-expressed: R ↦ C_w·R·C_bᵀ."""
        q = as_quat(q)
        shape = q.shape
        flat = q.reshape(-1, 4)
        out = hamilton(hamilton(np.broadcast_to(self._qw, flat.shape), flat), np.broadcast_to(self._qb_inverse,
                                                                                            flat.shape))
        return finish(out.reshape(shape), canonical=canonical)

    def unit_rotations(self, q: FloatArray) -> FloatArray:
        """:meth:`rotations` of unit (N, 4), unchecked, signs kept."""
        if self.identity:
            return q
        return hamilton(hamilton(np.broadcast_to(self._qw, q.shape), q), np.broadcast_to(self._qb_inverse, q.shape))

    def matrices(self, m: ArrayLike) -> FloatArray:
        """Rotation matrices (..., 3, 3) re-expressed: C_w·R·C_bᵀ."""
        return self.world @ np.asarray(m, dtype=np.float64) @ self.body.T + 0.0

    def points(self, p: ArrayLike) -> FloatArray:
        """Points or translations (..., 3), which live in the world axes: C_w·p."""
        return (np.asarray(p, dtype=np.float64) @ self.world.T) * self.scale + 0.0

    def rates(self, omega: ArrayLike, *, body: bool = True) -> FloatArray:
        """Angular velocities (..., 3), pseudovectors: det(C)·C·ω, with the
        body change for body rates and the world change for world rates."""
        c = self.body if body else self.world
        return np.linalg.det(c) * (np.asarray(omega, dtype=np.float64) @ c.T) + 0.0


@dataclass(frozen=True)
class Bridge:
    """A pair of ecosystems with a published converter, which the pair
    follows instead of its presets' axis letters (SPEC §9): the axes one
    side is taken in for this pair only (None: its preset's own)."""

    source: str
    target: str
    source_axes: str | None
    target_axes: str | None
    change: str
    reference: str


_UNITY_ROS = "Unity's ROS-TCP-Connector, ROSGeometry/CoordinateSpaces.cs (FLU: To<FLU>(), From<FLU>())"
_EPIC_GLTF = ("Epic's glTF importer and exporter, GLTFConversions (ConvertVec3: (x, z, y); ConvertQuat: "
              "(−x, −z, −y, w); metres × 100)")

#: The published converters between presets, kept as data beside them.
BRIDGES: tuple[Bridge, ...] = (
    Bridge("unity", "ros", None, "FLU", "position (z, −x, y), quaternion (q.z, −q.x, q.y, −q.w) up to sign: "
           "the bridge's FLU world, not REP 103's ENU", _UNITY_ROS),
    Bridge("ros", "unity", "FLU", None, "the inverse: position (−y, z, x)", _UNITY_ROS),
    Bridge("px4", "ros", None, None, "world NED → ENU: (y, x, −z); body FRD → FLU: (x, −y, −z); the presets' "
           "letters give the same", "mavros ftf_frame_conversions.cpp: NED_ENU_Q = rpy(π, 0, π/2), "
           "AIRCRAFT_BASELINK_Q = rpy(π, 0, 0); q_ros = NED_ENU_Q · q · AIRCRAFT_BASELINK_Q"),
    Bridge("ros", "px4", None, None, "the inverse of mavros' conversion", "mavros ftf_frame_conversions.cpp"),
    Bridge("gltf", "unity", None, None, "vector (−x, y, z), quaternion (x, −y, −z, w); the presets' letters give "
           "the same", "UnityGLTF SchemaExtensions: CoordinateSpaceConversionScale (−1, 1, 1), ToUnityQuaternionConvert"),
    Bridge("unity", "gltf", None, None, "the inverse (the exporter), the same change", "UnityGLTF SchemaExtensions"),
    Bridge("blender", "gltf", None, None, "vector (x, z, −y); the presets' letters give the same",
           "glTF-Blender-IO: the exporter's axis conversion [[1, 0, 0], [0, 0, 1], [0, −1, 0]] (Y up)"),
    Bridge("gltf", "blender", None, None, "the inverse (the importer): vector (x, −z, y)", "glTF-Blender-IO"),
    Bridge("gltf", "unreal", None, "LFU", "vector (x, y, z) ↦ (x, z, y), quaternion (−x, −z, −y, w): the importer "
           "keeps glTF's +X as Unreal's +X, where Unreal's documented axes (FRU) would make it −Y", _EPIC_GLTF),
    Bridge("unreal", "gltf", "LFU", None, "the inverse (the exporter): vector (x, z, y), quaternion (−x, −z, −y, w)",
           _EPIC_GLTF),
)


def bridge(source: str | None, target: str | None) -> Bridge | None:
    """The published converter from preset ``source`` to ``target``, if any."""
    for b in BRIDGES:
        if b.source == source and b.target == target:
            return b
    return None


def pair_axes(source: str | None, target: str | None) -> tuple[Axes | None, Axes | None]:
    """The axes a pair of presets (either may be None) is converted between:
    a bridge's where the pair has one, else each preset's own letters. A
    camera preset's letters are its camera's (the body's) only: its world
    is the other side's, so only the camera's axes change (an OpenCV camera
    to NeRF's is R·diag(1, −1, −1)); two cameras share a world. Against a
    left-handed world (Unity's) a camera's letters are both its axes."""
    b = bridge(source, target)
    own = [preset(name).axes if name else None for name in (source, target)]
    if b is not None:
        own = [b.source_axes or own[0], b.target_axes or own[1]]
    axes = [Axes.parse(a) if a else None for a in own]
    cameras = [bool(name) and preset(name).camera and b is None for name in (source, target)]
    if axes[0] is None or axes[1] is None:
        return axes[0], axes[1]
    if all(cameras):
        shared = axes[0].body
        return Axes(shared, axes[0].body), Axes(shared, axes[1].body)
    for i in (0, 1):  # a camera in a world of the other handedness (Unity's) keeps its letters for both
        world = axes[1 - i].world
        if cameras[i] and is_right_handed(world) == is_right_handed(axes[i].body):
            axes[i] = Axes(world, axes[i].body)
    return axes[0], axes[1]


def convert_between(q: ArrayLike, source: str, target: str, *, canonical: bool = True) -> FloatArray:
    """Rotations (..., 4), w,x,y,z, from one preset's axes to another's
    (``convert_between(q, "unity", "ros")``), following the pair's published
    converter where it has one (:data:`BRIDGES`); a preset without axes
    leaves them as they are (SPEC §9: nothing is re-expressed then).

    >>> import numpy as np
    >>> q_unity = [np.sqrt(0.5), 0, np.sqrt(0.5), 0]      # w,x,y,z: 90° about Unity's y (up)
    >>> np.round(convert_between(q_unity, "unity", "ros"), 6).tolist()   # …is −90° about ROS's z (up)
    [0.707107, 0.0, 0.0, -0.707107]
    """
    a, b = pair_axes(preset(source).name, preset(target).name)
    if a is None or b is None or a == b:
        return finish(as_quat(q), canonical=canonical)
    return FrameChange(a, b).rotations(q, canonical=canonical)
