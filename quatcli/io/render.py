"""Rich tables and panels for a terminal: the only module that imports rich,
and only ``table`` output or ``--to all`` on a terminal imports this one."""

from __future__ import annotations

from collections.abc import Sequence

from rich.console import Console, Group
from rich.panel import Panel
from rich.table import Table

from .table import Block, cells, header


def _console(no_color: bool) -> Console:
    # NO_COLOR means no escapes at all, not only no colour: bold is off too.
    return Console(color_system=None if no_color else "auto", highlight=False, soft_wrap=False)


def print_table(blocks: Sequence[Block], precision: int | None, *, no_color: bool = False,
                show_header: bool = True) -> None:
    """A table of the rows; one too wide for the terminal is shown as one
    record per row (name, value lines) instead, so no number is ever cut."""
    console = _console(no_color)
    names = header(blocks)
    rows = cells(blocks, precision)
    widths = [max([len(n), *(len(r[j]) for r in rows)]) for j, n in enumerate(names)]
    if sum(widths) + 2 * (len(widths) - 1) > console.width and len(names) > 1:
        _print_records(console, names, rows)
        return
    table = Table(box=None, header_style="bold", pad_edge=False, show_header=show_header)
    for name in names:
        table.add_column(name, justify="right", no_wrap=True)
    for row in rows:
        table.add_row(*row)
    console.print(table)


def _print_records(console: Console, names: Sequence[str], rows: Sequence[Sequence[str]]) -> None:
    label = max(len(n) for n in names)
    for i, row in enumerate(rows):
        grid = Table.grid(padding=(0, 2))
        grid.add_column(style="bold", justify="right", min_width=label)
        grid.add_column(justify="right", overflow="fold")
        for name, value in zip(names, row):
            grid.add_row(name, value)
        console.print(Panel(grid, title=f"row {i + 1}", expand=False, title_align="left"))


def print_panels(titles: Sequence[str], sections: Sequence[Sequence[tuple[str, str]]], *, no_color: bool = False) -> None:
    """One panel per rotation; each section line is (label, value text)."""
    console = _console(no_color)
    for title, lines in zip(titles, sections):
        grid = Table.grid(padding=(0, 2))
        grid.add_column(style="bold")
        grid.add_column()
        for label, value in lines:
            grid.add_row(label, value)
        console.print(Panel(Group(grid), title=title, expand=False))
