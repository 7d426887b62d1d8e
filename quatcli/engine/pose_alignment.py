"""align --against FILE (SPEC §16): the similarity that lays the stream's
positions onto FILE's, paired as distance pairs them (by row, or by time as
evo associates trajectories, on exact stamps), estimated by Umeyama's
method; written as one row, or applied to every row of the stream (evo_traj
``--align [--correct_scale] --save_as_tum``)."""

from __future__ import annotations

from contextlib import closing
from dataclasses import replace

import numpy as np

from ..core.alignment import DegenerateAlignment, Similarity, umeyama
from ..io.rows import CHUNK_ROWS, TextSlots
from ..io.schema import TIME_UNITS
from ..io.table import Block
from ..core.poses import inverse_pose
from .association import key_column, stamps_of, world_to_camera
from .evaluation import Pairing, Reading, Reference, Rows, paired_indices, report_unmatched
from .joined_rows import joined, row_keys, taken
from .runtime import DataError, representation_blocks


def align_against(settings, reporter, stream, targets, against: str, pairing: Pairing, reading: Reading, *,
                  apply: bool) -> tuple[Similarity, int, float] | None:
    """Read the stream whole, pair it with FILE's rows, find the similarity
    from the pairs' positions; with ``apply`` write every row moved by it
    (and return None), else return (similarity, pairs, rmsd of the fit)."""
    from .streaming import evaluated, open_sources, output_columns, quats_of, translation_anchor, translation_of

    conv = settings.conv
    stream.extra_time = pairing.timed
    stream.wants_translation = True
    stream.targets = tuple(targets)
    reference = Reference(against, settings, reporter, timed=pairing.timed, time_column=stream.time_column,
                          reading=reading, positions="align --against", key=pairing.key)
    time_name: list[str] = []
    key_name: list[str] = []
    facing: list[bool] = []

    def step(layout, values):
        q, notes = quats_of(layout, values, conv)
        t = translation_of(layout, values, conv)
        seconds = values[:, layout.rotation_width] * TIME_UNITS[layout.time_unit] if pairing.timed else \
            np.zeros(len(q))
        if pairing.timed:
            names = layout.header or [f"column{c + 1}" for c in range(layout.n_fields)]
            time_name[:] = [names[layout.value_columns[-1]]]
        out = []
        if apply:  # the row's own columns, to be replaced by the moved pose when written
            out, more = representation_blocks(q, targets, conv, None, t, translation_names=layout.translation_names,
                                              translation_anchor=translation_anchor(layout))
            notes = notes + more
        return [*out, Block("pair-quat", [], q), Block("pair-time", [], seconds[:, None]),
                Block("pair-position", [], t)], notes

    results, accounting, unit, writer = [], None, None, None
    with closing(open_sources(settings, reporter, stream, "rotation",
                              lambda layout: output_columns(layout, targets, conv), writes_rows=apply)) as sources:
        for reader, layout, writer, accounting in sources:
            unit = unit or layout.time_unit
            if layout.translation_at is None:
                raise DataError("the rows carry no position (a TUM, EuRoC or KITTI row, tx,ty,tz columns), which "
                                "align --against needs")
            if pairing.key is not None:
                names = layout.header or [f"column{c + 1}" for c in range(layout.n_fields)]
                key_name[:] = [names[key_column(pairing.key, layout)]]
            facing[:] = [world_to_camera(reader, layout)]
            for result in evaluated(reader, layout, accounting, step, settings):
                results.append(result)
                accounting.report_bad(result)
        if accounting is None:
            raise DataError("no rows to align: the input has no data rows")
        rows = _rows(results, unit or "s", time_name)
        results.clear()  # the chunks' blocks, now joined, are let go
        if key_name and rows.blocks:
            rows.keys = row_keys(rows.blocks, key_name[0])
        rows.world_to_camera = bool(facing and facing[0])
        ref_index, row_index = paired_indices(rows, reference, pairing)
        _, ref_q, _ = reference.whole()
        unmatched = _unmatched(len(rows.q), len(ref_q), ref_index, row_index)
        report_unmatched(unmatched, rows, reference, pairing, reporter, accounting.where)
        # World-to-camera poses (COLMAP) are aligned by their centres C = −Rᵀt (SPEC §17).
        source = centres(rows.q[row_index], rows.positions[row_index]) if rows.world_to_camera else \
            rows.positions[row_index]
        target = centres(reference.q[ref_index], reference.positions[ref_index]) if reference.world_to_camera else \
            reference.positions[ref_index]
        try:
            found = umeyama(source, target, with_scale=pairing.correct_scale)
        except DegenerateAlignment as exc:
            raise DataError(f"cannot align: {exc}") from None
        rmsd = float(np.sqrt(np.mean(np.sum((found.scale * (source @ found.matrix.T) + found.translation - target)
                                            ** 2, axis=1))))
        if apply:
            _write_moved(writer, rows, found, targets, conv)
    accounting.finish()
    return None if apply else (found, len(row_index), rmsd)


def centres(q, t):
    """Projection centres C = −Rᵀt of world-to-camera poses."""
    return inverse_pose(q, t, canonical=False)[1]


def _unmatched(n_rows: int, n_ref: int, ref_index, row_index):
    from .evaluation import Evaluation, _left

    none = np.zeros(0, dtype=np.int64)
    # The stream drives (SPEC §17): only rows go without a partner.
    return Evaluation({}, row_index, None, _left(n_rows, row_index), none)


def _rows(results, unit: str, time_name: list[str]) -> Rows:
    blocks = joined(results)
    by_kind = {b.kind: b.values for b in blocks}
    lines = np.concatenate([r.lines for r in results if r.rows]) if blocks else np.zeros(0, dtype=np.int64)
    seconds = by_kind["pair-time"][:, 0] if blocks else np.zeros(0)
    cells = []
    if time_name and blocks:
        block = next(b for b in blocks if b.kind == "text" and time_name[0] in b.names)
        j = block.names.index(time_name[0])
        cells = block.values.select(j, j + 1) if isinstance(block.values, TextSlots) else \
            [row[j:j + 1] for row in block.values]
    return Rows(blocks, by_kind.get("pair-quat", np.zeros((0, 4))), seconds, lines, unit,
                by_kind.get("pair-position", np.zeros((0, 3))), stamps_of(cells, unit, seconds) if time_name else None)


def _write_moved(writer, rows: Rows, found: Similarity, targets, conv) -> None:
    """Every row of the stream, its pose moved by ``found``, a block of rows at a time."""
    everyone = np.arange(len(rows.q))
    for start in range(0, len(everyone), CHUNK_ROWS):
        part = everyone[start:start + CHUNK_ROWS]
        q, t = rows.q[part], rows.positions[part]
        if rows.world_to_camera:  # moved as cameras, written back world-to-camera
            q, t = inverse_pose(*found.apply(*inverse_pose(q, t, canonical=False)), canonical=False)
        else:
            q, t = found.apply(q, t)
        moved, _ = representation_blocks(q, targets, conv, None, t)
        by_kind = {b.kind: b.values for b in moved}
        out = [replace(b, values=by_kind[b.kind]) if b.kind in by_kind else b
               for b in taken(rows.blocks, part) if not b.kind.startswith("pair-")]
        writer.write(out)
