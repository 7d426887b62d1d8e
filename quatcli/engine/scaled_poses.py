"""``convert --to pose,scale`` (SPEC §18): pose matrices with a per-axis
scale (a 4×4 or 3×4 whose 3×3 block is R·diag(sx, sy, sz), as glTF nodes,
game engines and three.js keep them) written as the pose [R|t] and
``sx,sy,sz``, instead of the error an uneven block is for ``--to pose``:
matrix arguments, and rows of 12 or 16 numbers (all of a chunk's rows at
once, bad ones named by their line as any row's error is)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..core.quaternion import FloatArray, InvalidRotationError
from ..core.trs import trs_from_matrix
from ..io import kinds
from ..io.arguments import POSE_MATRIX, ArgumentError, argument_label, parse_arguments
from ..io.layout import Layout
from ..io.table import Block
from .runtime import DataError, Reporter, Settings, StreamOptions, emit, representation_blocks

SCALE_NAMES = ["sx", "sy", "sz"]


def decomposed(values: FloatArray, conv: kinds.Conventions) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Translations, quaternions (w, x, y, z) and scales of rows of 12
    ([R|t] by rows) or 16 numbers (a 4×4, column-major where ``conv.inp``
    says so). InvalidRotationError names every bad row (its index)."""
    written = np.asarray(values, dtype=np.float64)
    if written.shape[1] == 16:
        values = kinds.row_major(written) if conv.inp.column_major else written
        ok = np.all(values[:, 12:] == np.array([0.0, 0.0, 0.0, 1.0]), axis=1)
        if not ok.all():
            raise InvalidRotationError.where(
                ~ok, lambda i: "a 4×4 pose needs the last row 0,0,0,1, found "
                               + ",".join(f"{v:g}" for v in values[i, 12:]) + kinds.transposed_hint(written, i, conv.inp))
        return trs_from_matrix(values.reshape(-1, 4, 4))
    return trs_from_matrix(written.reshape(-1, 3, 4))


def run_scaled(texts: Sequence[str], settings: Settings, reporter: Reporter) -> None:
    """Each matrix argument decomposed into translation, rotation and scale."""
    try:
        args = parse_arguments(texts, settings.source_kind)
    except ArgumentError as exc:
        raise DataError(str(exc)) from None
    for i, arg in enumerate(args):
        if arg.kind != POSE_MATRIX:
            raise DataError(f"{argument_label(i, arg.text)}: --to pose,scale decomposes a pose matrix (12 or 16 numbers), "
                            f"found {arg.kind} {arg.text!r}")
    mats = []
    for i, arg in enumerate(args):
        try:
            mats.append(decomposed(np.array(arg.numbers, dtype=np.float64)[None], settings.conv))
        except InvalidRotationError as exc:
            raise DataError(f"{argument_label(i, arg.text)}: {exc.reasons[0]}") from None
    t, q, s = (np.concatenate(part) for part in zip(*mats))
    blocks, notes = representation_blocks(q, ["pose"], settings.conv, None, t)
    for note in notes:
        reporter.note(argument_label(note.row), note)
    emit([*blocks, Block("scale", SCALE_NAMES, s)], settings)


def run_scaled_rows(settings: Settings, reporter: Reporter, options: StreamOptions) -> None:
    """Rows of 12 or 16 numbers (a pose, with its other columns passed
    through) written as the pose and sx,sy,sz, in the argument path's order."""
    from .plan import build_plan
    from .rotation_rows import group_blocks
    from .streaming import output_columns, run_rows

    conv = settings.conv
    options.targets = ("pose",)
    options.wants_translation = True
    options.plan = build_plan(conv, ("pose",), inverse=False)
    options.plan.writes = ("pose", "scale")  # what --explain says it writes

    def names_for(layout: Layout):
        if not (layout.kind == "pose" or _named_pose(layout)) or layout.subs:
            found = f"{layout.kind} rows ({layout.rotation_width} numbers)" if not layout.subs else "several groups"
            raise DataError(f"--to pose,scale decomposes rows of one pose matrix (12 or 16 numbers), found {found}; "
                            "name the matrix's columns with --columns")
        # sx,sy,sz unprefixed, beside the pose (one group only): a JSON document's
        # transform_matrix then stays its 4×4, with the scale next to it.
        return [*output_columns(layout, ("pose",), conv), (None, SCALE_NAMES)]

    def step(layout: Layout, values: FloatArray):
        rotation = values[:, layout.rotation_at:layout.rotation_at + layout.rotation_width]
        if _named_pose(layout):  # r11…r33 and tx,ty,tz by name (--to pose's own columns): [R|t] by rows
            R = kinds.row_major(rotation) if conv.inp.column_major else rotation
            rotation = np.concatenate([R.reshape(-1, 3, 3), values[:, layout.translation_at, None]], axis=2)
            rotation = rotation.reshape(-1, 12)
        t, q, s = decomposed(rotation, conv)
        blocks, notes = group_blocks(layout, 0, q, t, ("pose",), conv)
        return [*blocks, Block("scale", SCALE_NAMES, s)], notes

    run_rows(settings, reporter, options, role="rotation", names_for=names_for, step=step, stateless=True)


def _named_pose(layout: Layout) -> bool:
    """A 3×3 matrix's nine columns with a position's three beside them."""
    return layout.kind == "matrix" and layout.rotation_width == 9 and layout.translation_at is not None
