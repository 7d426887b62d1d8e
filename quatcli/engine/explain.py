"""--explain: how each column of a stream is read (SPEC §11) and the
steps applied to each row, in order (SPEC §16), on stderr."""

from __future__ import annotations

import sys

import click

from ..io.layout import Layout


def explain(layout: Layout, label: str = "", plan=None) -> None:
    """--explain: one line a column on stderr, how it is read (SPEC §11),
    and the steps applied to each row, in order (SPEC §16)."""
    schema = layout.schema
    click.echo(f"quatcli: {label}how the columns are read:", file=sys.stderr)
    for line in schema.explain() if schema is not None else []:
        click.echo(f"  {line}", file=sys.stderr)
    if layout.kind is not None:
        cols = layout.rotation_columns
        seq = f" {layout.seq}" if layout.kind == "euler" else ""
        click.echo(f"  acts on: {', '.join(layout.header[c] if layout.header else f'column{c + 1}' for c in cols)} "
                   f"({layout.kind}{seq})" + "".join(f"; and {g.label or g.kind} ({g.kind})" for g in layout.also),
                   file=sys.stderr)
    if schema is not None and schema.time is not None:
        source = schema.time_unit_from or "assumed: no name or value says"
        name = repr(schema.names[schema.time]) + (f" + {schema.names[schema.nanosec]!r}, one stamp,"
                                                  if schema.nanosec is not None else "")
        click.echo(f"  time: {name} in {schema.time_unit} ({source})", file=sys.stderr)
    if layout.where is not None and layout.where.conditions:
        click.echo(f"  rows kept: those where {layout.where.explain()} (--where; the others are left out, "
                   "not counted as skipped)", file=sys.stderr)
    if plan is not None:
        click.echo(f"  steps: {plan.explain()}", file=sys.stderr)
