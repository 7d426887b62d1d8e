"""Rotation and pose arguments through a plan (SPEC §16): read in the
input's axes, every step applied in the plan's order, then written. A pose
argument (``m:`` of 12 or 16 numbers, ``pose:…``) keeps its translation to
the output: tx, ty, tz before the rotation, or inside ``--to pose``."""

from __future__ import annotations

import sys
from collections.abc import Sequence

import click

from ..core.quaternion import FloatArray
from ..io.arguments import argument_label, parse_arguments
from ..io.kinds import TRANSLATION_NAMES
from ..io.table import Block
from .plan import Plan, reading
from .runtime import Hemisphere, Reporter, Settings, emit, emit_rotations, read_poses, representation_blocks


def read_argument_poses(texts: Sequence[str], settings: Settings, reporter: Reporter, *,
                        similarity: bool = False) -> tuple[FloatArray, FloatArray, FloatArray, bool]:
    """Arguments as poses (q (N, 4), t (N, 3), s (N,)) in the input's axes
    (a plan changes the axes after its other steps), and whether any was
    written as a pose."""
    q, t, s = read_poses(texts, settings, reporter, conv=reading(settings.conv), similarity=similarity)
    return q, t, s, any(arg.has_translation for arg in parse_arguments(texts, settings.source_kind))


def explain_arguments(plan: Plan) -> None:
    """--explain on arguments: the steps, in order, on stderr."""
    click.echo(f"quatcli: steps: {plan.explain()}", file=sys.stderr)


def emit_poses(q: FloatArray, t: FloatArray | None, targets: Sequence[str], settings: Settings, reporter: Reporter,
               hemisphere: Hemisphere | None = None) -> None:
    """Write poses (or rotations, ``t`` None) that went through a plan."""
    blocks, notes = representation_blocks(q, targets, settings.conv, hemisphere, t)
    for note in notes:
        reporter.note(argument_label(note.row), note)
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
