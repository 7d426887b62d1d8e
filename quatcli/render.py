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
    table = Table(box=None, header_style="bold", pad_edge=False, show_header=show_header)
    for name in header(blocks):
        table.add_column(name, justify="right")
    for row in cells(blocks, precision):
        table.add_row(*row)
    _console(no_color).print(table)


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
