"""FILE of a two-stream command read whole into a
:class:`~quatcli.engine.association.PoseTable` (SPEC §17): its poses in the
input's axes, by its own header (stdin's --columns and --from do not reach
it), and only the one text column its match needs (the time, or the key),
never its other text."""

from __future__ import annotations

from contextlib import closing
from dataclasses import replace

import numpy as np

from ..io.table import Block
from .association import Match, PoseTable, index_keys, keys_of, sort_by_time, ticks_of
from .runtime import DataError, StreamOptions


def read_table(path: str, settings, reporter, match: Match, option: str) -> PoseTable:
    """FILE's rows as a table, for ``match``; a bad row of FILE is an error
    (what it holds must be sound), and so is a FILE of no rows."""
    from .joined_rows import joined_text
    from .plan import reading
    from .streaming import evaluated, open_sources, quats_of, translation_of
    from .where import find_column

    conv = replace(reading(settings.conv), in_seq=None)
    settings = replace(settings, source_kind=None, conv=conv)
    options = StreamOptions(on_error="fail", sources=[path], wants_translation=True)
    parts: list[tuple] = []
    has_positions = True
    unit = "s"
    timed = False

    def step(layout, values):
        q, notes = quats_of(layout, values, conv)
        t = translation_of(layout, values, conv)
        return [Block("quat", [], q), Block("position", [], np.zeros((len(q), 3)) if t is None else t)], notes

    with closing(open_sources(settings, reporter, options, "rotation", lambda _: [], writes_rows=False)) as sources:
        for reader, layout, _, accounting in sources:
            unit = layout.time_unit
            has_positions = layout.translation_at is not None
            timed = layout.schema is not None and layout.schema.time is not None
            column = None
            if match.how == "key":
                try:
                    column = find_column(match.key, layout.header, layout.n_fields)
                except ValueError as exc:
                    raise DataError(f"{option} {path}: {str(exc).replace('--where: ', '')} (--match-key)") from None
            elif match.how != "row":
                column = layout.schema.time if layout.schema is not None else None
                if column is None:
                    raise DataError(f"{option} {path}: its rows have no time column, which {match.explain()} needs")
            layout = replace(layout, passthrough=[column] if column is not None else [], trailer=False, exact=[],
                             where=None)
            for result in evaluated(reader, layout, accounting, step, settings, on_error="fail"):
                if result.bad:
                    line, message = result.bad[0]
                    raise DataError(f"{path}: line {line}: {message} ({option} needs every row sound)")
                if result.rows:
                    by_kind = {b.kind: b.values for b in result.blocks}
                    parts.append((result.lines, by_kind["quat"], by_kind["position"], by_kind.get("text")))
    if not parts:
        raise DataError(f"{option} {path}: no rows")
    table = PoseTable(path, np.concatenate([p[1] for p in parts]), np.concatenate([p[2] for p in parts]),
                      np.concatenate([p[0] for p in parts]), has_positions, timed=timed)
    if match.how == "row":
        return table
    cells = joined_text([p[3] for p in parts])
    if match.how == "key":
        table.keys = keys_of(cells.columns[0] if hasattr(cells, "columns") else cells)
        return index_keys(table)
    try:
        table.ticks = ticks_of(cells, unit)
    except ValueError as exc:
        raise DataError(f"{option} {path}: its time: {exc}") from None
    return sort_by_time(table) if match.how == "interpolate" else table

