"""``convert --to pose,scale`` (SPEC §18): pose matrices with a per-axis
scale (a 4×4 or 3×4 whose 3×3 block is R·diag(sx, sy, sz), as glTF nodes,
game engines and three.js keep them) written as the pose [R|t] and
``sx,sy,sz``, instead of the error an uneven block is for ``--to pose``."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..core.trs import trs_from_matrix
from ..io.arguments import POSE_MATRIX, ArgumentError, argument_label, parse_arguments
from ..io.kinds import row_major
from ..io.table import Block
from .runtime import DataError, Reporter, Settings, emit, representation_blocks

SCALE_NAMES = ["sx", "sy", "sz"]


def run_scaled(texts: Sequence[str], settings: Settings, reporter: Reporter) -> None:
    """Each matrix argument decomposed into translation, rotation and scale."""
    try:
        args = parse_arguments(texts, settings.source_kind)
    except ArgumentError as exc:
        raise DataError(str(exc)) from None
    for i, arg in enumerate(args):
        if arg.kind != POSE_MATRIX:
            raise DataError(f"{argument_label(i)}: --to pose,scale decomposes a pose matrix (12 or 16 numbers), "
                            f"found {arg.kind} {arg.text!r}")
    mats = []
    for i, arg in enumerate(args):
        values = np.array(arg.numbers, dtype=np.float64)[None]
        if values.shape[1] == 16:
            if settings.conv.inp.column_major:
                values = row_major(values)
            if not np.array_equal(values[0, 12:], [0.0, 0.0, 0.0, 1.0]):
                raise DataError(f"{argument_label(i)}: a 4×4 pose needs the last row 0,0,0,1, found "
                                + ",".join(f"{v:g}" for v in values[0, 12:]))
        if not np.isfinite(values).all():
            raise DataError(f"{argument_label(i)}: a pose matrix must be finite, found NaN or infinity")
        mats.append(values[0, :12].reshape(3, 4))
    try:
        t, q, s = trs_from_matrix(np.array(mats))
    except ValueError as exc:
        number, reason = str(exc).split(": ", 1)
        raise DataError(f"{argument_label(int(number.split()[1]) - 1)}: {reason}") from None
    blocks, notes = representation_blocks(q, ["pose"], settings.conv, None, t)
    for note in notes:
        reporter.note(argument_label(note.row), note)
    emit([*blocks, Block("scale", SCALE_NAMES, s)], settings)
