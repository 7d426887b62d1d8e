"""The order of operations, held as data (SPEC §16).

A command builds one :class:`Plan` from its options and applies it to every
block of poses it reads, arguments and stream chunks alike, so no two paths
can disagree about the order. The order is SPEC §16's, for every command:

    read (the input's convention) → inverse → before/after, cumulative/delta
    (in the input's axes) → axes in → out (world and body) → scale
    (positions, on output) → representation → write

Each step is a function on a block of poses: unit quaternions q (N, 4),
scalar first, and translations t (N, 3), or ``None`` for rows of rotations
alone (which stay rotation-only: a step's translation does not reach them).
``--explain`` prints :meth:`Plan.explain`; a model test runs random plans
against a plain 4×4 reference (tests/test_plan.py).

>>> import numpy as np
>>> z90 = np.array([[np.sqrt(0.5), 0, 0, np.sqrt(0.5)]])
>>> plan = Plan([Inverse(), Scale(2.0)])
>>> q, t = plan(z90, np.array([[1.0, 0.0, 0.0]]))
>>> np.round(t, 12).tolist()          # −Rᵀt = (0, 1, 0), then doubled
[[0.0, 2.0, 0.0]]
>>> plan.explain()
'inverse → scale 2'
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field, replace

import numpy as np

from ..core import measures, poses
from ..core.matrix import rotate_points
from ..core.quaternion import FloatArray, hamilton, unit_and_norm, unit_inverse

Translation = FloatArray | None


class Step:
    """One operation on a block of poses. ``moves_poses``: it changes a
    pose's position with its rotation, so rows' positions must be read."""

    moves_poses = True

    def __call__(self, q: FloatArray, t: Translation) -> tuple[FloatArray, Translation]:
        raise NotImplementedError

    def explain(self) -> str:
        raise NotImplementedError


class Inverse(Step):
    """P⁻¹ = [Rᵀ | −Rᵀt]; a rotation alone, Rᵀ."""

    def __call__(self, q, t):
        if t is None:
            return unit_inverse(q), None
        return poses.inverse_pose(q, t, canonical=False)

    def explain(self) -> str:
        return "inverse"


@dataclass
class Compose(Step):
    """A fixed pose composed with each row: ``after`` gives A·P (the row
    first, then A), ``before`` P·B. Only ``after`` may be a similarity
    (scale ``s``): P becomes (R_a·R, s·R_a·t + t_a), what a GPS similarity
    does to a trajectory (SPEC §16)."""

    side: str  # "before" or "after"
    q: FloatArray  # (4,)
    t: FloatArray  # (3,)
    text: str
    s: float = 1.0

    def __call__(self, q, t):
        fixed = np.broadcast_to(self.q, q.shape)
        if self.side == "after":
            rotated = unit_and_norm(hamilton(fixed, q))[0]
            if t is None:
                return rotated, None
            return rotated, self.s * rotate_points(fixed, t) + self.t
        rotated = unit_and_norm(hamilton(q, fixed))[0]
        if t is None:
            return rotated, None
        return rotated, rotate_points(q, np.broadcast_to(self.t, t.shape)) + t

    def explain(self) -> str:
        scale = f" (scale {self.s:g})" if self.s != 1.0 else ""
        return f"{self.side} {self.text}{scale}"


@dataclass
class ComposeFile(Step):
    """Each row composed with its own pose of FILE (SPEC §17), inside the
    fixed --before/--after: ``after`` gives A_FILE·P, ``before`` P·B_FILE.
    The partners come with each block (:meth:`Plan.__call__`'s
    ``partners``: (q, t) a row, in the input's axes); ``join`` is the
    :class:`~quatcli.engine.association.FileJoin` that finds them."""

    side: str
    path: str
    join: object = field(default=None, repr=False)

    def __call__(self, q, t, partner=None):
        fq, ft = partner
        if self.side == "after":
            rotated = unit_and_norm(hamilton(fq, q))[0]
            return rotated, None if t is None else rotate_points(fq, t) + ft
        rotated = unit_and_norm(hamilton(q, fq))[0]
        return rotated, None if t is None else rotate_points(q, ft) + t

    def explain(self) -> str:
        how = self.join.match.explain() if self.join is not None else "row by row"
        return f"{self.side} {self.path} ({how})"


@dataclass
class Chain(Step):
    """--cumulative (the running composition) or --delta (each row's step
    from the one before), world or ``body``. It keeps the last row of one
    block for the next: a stream read in chunks is one series."""

    delta: bool
    body: bool
    previous: tuple | FloatArray | None = field(default=None, repr=False)

    def __call__(self, q, t):
        if t is not None:
            if self.delta:
                out = poses.delta_poses(q, t, body=self.body, previous=self.previous, canonical=False)
                carry = (q[-1], t[-1]) if len(q) else self.previous
            else:
                out = poses.cumulative_poses(q, t, body=self.body, previous=self.previous, canonical=False)
                carry = (out[0][-1], out[1][-1]) if len(q) else self.previous
            self.previous = carry
            return out
        if self.delta:
            out = measures.delta(q, body=self.body, previous=self.previous, canonical=False)
            carry = q[-1] if len(q) else self.previous
        else:
            out = measures.cumulative(q, body=self.body, previous=self.previous, canonical=False)
            carry = out[-1] if len(out) else self.previous
        self.previous = carry
        return out, None

    def explain(self) -> str:
        return f"{'delta' if self.delta else 'cumulative'} ({'body' if self.body else 'world'})"


@dataclass
class Reframe(Step):
    """The axes change (SPEC §9): R ↦ C_w·R·C_bᵀ, t ↦ C_w·t, of a
    :class:`~quatcli.core.frames.FrameChange` (its length scale is the
    :class:`Scale` step's, on output)."""

    frame: object

    def __call__(self, q, t):
        q = self.frame.unit_rotations(q)
        return q, None if t is None else t @ self.frame.world.T + 0.0

    def explain(self) -> str:
        return f"axes {self.frame.source}→{self.frame.target}"


@dataclass
class Scale(Step):
    """Positions multiplied by k on output: the presets' length units
    (Unreal's centimetres) times --scale."""

    k: float

    def __call__(self, q, t):
        return q, None if t is None else t * self.k

    def explain(self) -> str:
        return f"scale {self.k:g}"


@dataclass
class Plan:
    """The ordered steps of one invocation; calling it applies them in turn."""

    steps: list[Step]
    #: The representations written at the end (--to), for :meth:`explain`.
    writes: tuple[str, ...] = ()

    def __call__(self, q: FloatArray, t: Translation = None,
                 partners: dict[str, tuple[FloatArray, FloatArray]] | None = None) -> tuple[FloatArray, Translation]:
        """The steps applied in turn; ``partners`` holds each
        :class:`ComposeFile` step's poses for these rows, by side."""
        for step in self.steps:
            q, t = step(q, t, partners[step.side]) if isinstance(step, ComposeFile) else step(q, t)
        return q, t

    @property
    def files(self) -> list["ComposeFile"]:
        """The steps that compose each row with a pose of FILE."""
        return [step for step in self.steps if isinstance(step, ComposeFile)]

    @property
    def moves_poses(self) -> bool:
        """Whether a row's position changes with its rotation (so it is read)."""
        return any(step.moves_poses for step in self.steps)

    @property
    def stateless(self) -> bool:
        """Each row's result depends on that row alone (workers may share a stream)."""
        return not any(isinstance(step, (Chain, ComposeFile)) for step in self.steps)

    def fresh(self) -> "Plan":
        """The same plan with its own state (a group of --group all): the
        stateful steps copied, the others (and a FILE's poses) shared."""
        return replace(self, steps=[copy.deepcopy(s) if isinstance(s, Chain) else s for s in self.steps])

    def explain(self) -> str:
        """The steps in order, as ``--explain`` prints them: framed by the
        read and the write when the plan knows what it writes."""
        middle = [step.explain() for step in self.steps]
        if not self.writes:
            return " → ".join(middle) or "none"
        return " → ".join(["read", *middle, f"write {','.join(self.writes)}"])


def build_plan(conv, targets=(), *, inverse: bool = False, before: Compose | None = None,
               after: Compose | None = None, chain: Chain | None = None,
               files: tuple[ComposeFile, ...] = ()) -> Plan:
    """The plan of SPEC §16's order from a command's options: ``conv`` (a
    :class:`~quatcli.io.kinds.Conventions`) gives the axes change and the
    output scale; rows and arguments are read without it, in the input's axes.
    ``files`` (SPEC §17) go inside the fixed poses: T = A·A_FILE·P·B_FILE·B."""
    steps: list[Step] = []
    if inverse:
        steps.append(Inverse())
    steps += sorted(files, key=lambda f: f.side != "before")
    steps += [s for s in (before, after, chain) if s is not None]
    frame = conv.frame
    if frame is not None and not frame.identity:
        steps.append(Reframe(frame))
    if frame is not None and frame.scale != 1.0:
        steps.append(Scale(frame.scale))
    return Plan(steps, tuple(targets))


def reading(conv):
    """The conventions rows and arguments are read in under a plan: the
    input's, with no axes change (the plan's :class:`Reframe` does it, after
    the steps that work in the input's axes)."""
    return conv if conv.frame is None else replace(conv, frame=None)
