"""Rotation and pose arguments through a plan (SPEC §16): read in the
input's axes, every step applied in the plan's order, then written. A pose
argument (``m:`` of 12 or 16 numbers, ``pose:…``) keeps its translation to
the output: tx, ty, tz before the rotation, or inside ``--to pose``."""

from __future__ import annotations

import sys
from collections.abc import Sequence
from dataclasses import replace

import click
import numpy as np

from ..core.quaternion import FloatArray
from ..io.literal import LiteralError, parse_rotation
from .plan import Plan, reading
from ..io.kinds import TRANSLATION_NAMES
from ..io.table import Block
from .runtime import Hemisphere, Reporter, Settings, emit, emit_rotations, read_poses, representation_blocks


def is_pose_text(text: str, source_kind: str | None) -> bool:
    """Whether an argument is written as a pose, with a translation of its
    own: a matrix of 12 or 16 numbers, or ``pose:…``."""
    stripped = text.strip()
    if stripped.lower().startswith("pose:"):
        return True
    try:
        lit = parse_rotation(stripped)
    except LiteralError:
        return False
    return (lit.kind or source_kind) == "matrix" and len(lit.numbers) in (12, 16)


def read_argument_poses(texts: Sequence[str], settings: Settings, reporter: Reporter, *,
                        similarity: bool = False) -> tuple[FloatArray, FloatArray, FloatArray, bool]:
    """Arguments as poses (q (N, 4), t (N, 3), s (N,)) in the input's axes,
    and whether any was written as a pose."""
    read = read_poses(texts, replace(settings, conv=reading(settings.conv)), reporter)
    q, t = read[0], read[1]
    s = read[2] if len(read) > 2 else np.ones(len(q))
    if not similarity and np.any(s != 1.0):
        bad = int(np.flatnonzero(s != 1.0)[0])
        raise click.UsageError(f"argument {bad + 1}: a similarity (scale {s[bad]:g}) is taken by compose --after "
                               "only; --orthonormalize takes its rotation")
    return q, t, s, any(is_pose_text(text, settings.source_kind) for text in texts)


def explain_arguments(plan: Plan) -> None:
    """--explain on arguments: the steps, in order, on stderr."""
    click.echo(f"quatcli: steps: {plan.explain()}", file=sys.stderr)


def emit_poses(q: FloatArray, t: FloatArray | None, targets: Sequence[str], settings: Settings, reporter: Reporter,
               hemisphere: Hemisphere | None = None) -> None:
    """Write poses (or rotations, ``t`` None) that went through a plan."""
    blocks, notes = representation_blocks(q, targets, settings.conv, hemisphere, t)
    for note in notes:
        reporter.note(f"argument {note.row + 1}", note)
    emit(blocks, settings)


def run_arguments(texts: Sequence[str], plan: Plan, targets: Sequence[str], settings: Settings, reporter: Reporter,
                  hemisphere: Hemisphere | None = None, *, explain: bool = False) -> None:
    """convert's argument path: each argument through ``plan``, written."""
    if explain:
        explain_arguments(plan)
        return
    q, t, _, posed = read_argument_poses(texts, settings, reporter)
    q, t = plan(q, t if posed else None)  # rotations alone stay rotations: --to pose needs a pose
    write_results(q, t, targets, settings, reporter, hemisphere)


def write_results(q: FloatArray, t: FloatArray | None, targets: Sequence[str], settings: Settings,
                  reporter: Reporter, hemisphere: Hemisphere | None = None) -> None:
    """Results of arguments: a pose's translation as tx, ty, tz before the
    rotation (as rows write it), or inside ``--to pose``."""
    if "pose" in targets:
        emit_poses(q, t, targets, settings, reporter, hemisphere)
        return
    leading = [] if t is None else [Block("translation", list(TRANSLATION_NAMES), t)]
    emit_rotations(q, targets, settings, reporter, leading=leading, hemisphere=hemisphere)
