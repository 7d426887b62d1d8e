"""What a stream's output looks like before any row is written: its format
(JSON in is JSON out, SPEC §18), its delimiter (the input's, SPEC §4) and
its header (the passthrough columns around the command's own, SPEC §11)."""

from __future__ import annotations

import sys

from ..io.layout import Layout
from ..io.reader import RowReader
from .runtime import Settings


def output_delimiter(settings: Settings, reader: RowReader) -> str | None:
    """A stream's csv output keeps the input's delimiter unless --format
    names one (SPEC §4): a space-separated TUM file stays space-separated."""
    if settings.fmt is None and stream_output_format(settings, reader) == "csv":
        own = getattr(reader, "output_delimiter", reader.delimiter)
        return own if own is not None else " "
    return None


def stream_output_format(settings: Settings, reader: RowReader) -> str:
    """--format, else a table on a terminal, else the input's own format
    where its reader has one (JSON in is JSON out, SPEC §18), else csv."""
    if settings.fmt or sys.stdout.isatty():
        return settings.output_format
    return getattr(reader, "output_format", "csv")


def output_names(layout: Layout, own: list[str] | list[tuple[int | None, list[str]]]) -> list[str]:
    """The output header: the passthrough columns in their places around
    the command's own parts, names or (anchor, names) pairs (a trailer,
    written on its own line, has none). No name is written twice: an own
    column that would repeat a passed-through name takes pandas' mark of a
    repeat, ``qw.1`` (the original stays as it is)."""
    parts = own if own and isinstance(own[0], tuple) else [(None, list(own))]
    text = [layout.header[c] if layout.header else f"column{c + 1}" for c in layout.shown]
    taken = set(text)
    renamed = []
    for _, names in parts:
        fresh = []
        for name in names:
            unique, k = name, 0
            while unique in taken:
                k += 1
                unique = f"{name}.{k}"
            taken.add(unique)
            fresh.append(unique)
        renamed.append(fresh)
    out: list[str] = []
    for what, i, j in layout.arrange([a for a, _ in parts]):
        out += renamed[i] if what == "own" else text[i:j]
    return out


#: How a JSON reader's nested number array (io.formats.jsonshape.matrix_shape) is written back.
_STORED = {"4x4": "pose", "3x4": "pose", "flat4x4": "pose", "3x3": "matrix"}


def stored_matrix(reader: RowReader, layout: Layout) -> str | None:
    """"pose" or "matrix" when the rows' rotation comes from a JSON value
    stored as a nested matrix (nerf's ``transform_matrix``, nerfstudio's
    ``camera_to_world``), else None: what keeps that value a matrix when
    no --to is given, instead of an object where the input had an array."""
    shape = getattr(reader, "shape", None)
    if shape is None or not layout.header or not layout.rotation_columns:
        return None
    name = layout.header[min(layout.rotation_columns)]
    form = _STORED.get(shape.packed.get(name.rsplit(".", 1)[0] if "." in name else ""))
    # A pose needs the position beside it: bound to the rows (translation_at) or, for keyframes,
    # the columns slerp interpolates (position); without it only the rotation was asked for.
    positioned = layout.translation_at is not None or len(getattr(layout, "position", None) or []) == 3
    return None if form == "pose" and not positioned else form


def keep_stored_form(settings: Settings, options, targets: list[str], plan=None) -> None:
    """With no --to (``targets`` the default ["quat"], changed in place):
    once a source opens, a JSON document's rotation stored as a nested
    matrix is to be written as that matrix again, as long as the output is
    the input's own format (SPEC §18)."""

    def keep(reader: RowReader, layout: Layout) -> None:
        form = stored_matrix(reader, layout)
        own_shape = stream_output_format(settings, reader) == getattr(reader, "output_format", None)
        if form is not None and own_shape and targets == ["quat"]:
            targets[:] = [form]
            options.targets = (form,)
            if plan is not None:
                plan.writes = (form,)

    options.on_open = keep
