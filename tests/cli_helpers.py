"""Running quatcli the two ways users do: in-process through click's
CliRunner, and as a real process for pipes, exit codes and signals."""

from __future__ import annotations

import re
import subprocess
import sys

import numpy as np
from click.testing import CliRunner

from quatcli.cli import cli


def run(*args: str, input: str | None = None):
    return CliRunner().invoke(cli, list(args), input=input)


def ok(*args: str, input: str | None = None):
    """:func:`run`, which must exit 0 (its output and errors shown if not)."""
    result = run(*args, input=input)
    assert result.exit_code == 0, (result.stdout, result.stderr)
    return result


def numbers(text: str) -> np.ndarray:
    """The numeric rows of delimited output (comma, tab or space), as a 2-D array."""
    rows = [re.split(r"[,\t ]+", line.strip()) for line in text.strip().splitlines() if line]
    return np.array(rows, dtype=float)


def process(*args: str, input: str | bytes | None = None, **kwargs) -> subprocess.CompletedProcess:
    data = input.encode() if isinstance(input, str) else input
    return subprocess.run([sys.executable, "-m", "quatcli", *args], input=data, capture_output=True, timeout=120,
                          **kwargs)


def named(text: str, names: list[str] | str, delimiter: str = ",") -> np.ndarray:
    """The columns called ``names`` (a list, or comma-separated) of csv
    output with a header, as floats: rows are records, so tests pick the
    columns they mean by name (SPEC §11)."""
    import csv

    wanted = names.split(",") if isinstance(names, str) else names
    rows = list(csv.reader(text.strip().splitlines(), delimiter=delimiter))
    header = [h.lstrip("# ") if i == 0 else h for i, h in enumerate(rows[0])]
    missing = [n for n in wanted if n not in header]
    assert not missing, f"no column {missing} in {header}"
    return np.array([[float(row[header.index(n)]) for n in wanted] for row in rows[1:]], dtype=float)
