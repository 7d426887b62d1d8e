"""The times of another file's rows, as written (slerp --at-file, SPEC
§12): another sensor's stamps, found by the schema's rule for a time column
(its name, else the first time-like column; a file without a header,
TUM's or one of bare times, has them first), in that file's unit."""

from __future__ import annotations

import math
from dataclasses import dataclass

from .lines import StreamError, is_number, split_rows
from .reader import open_reader
from .schema import TIME_UNITS, decide, unit_of_values
from .trajectory import decimal_ticks, shifted_decimal


@dataclass
class Stamps:
    """Times as their text (integer stamps stay exact), the unit they are
    in, the column they came from, and each one's line."""

    texts: list[str]
    unit: str
    column: str
    lines: list[int]

    def texts_in(self, unit: str) -> list[str]:
        """The times in ``unit``, exactly from their digits (s into ns, ns
        into s), as a trajectory's stamps are converted when written."""
        digits = round(math.log10(TIME_UNITS[self.unit] / TIME_UNITS[unit]))
        if digits > 0:
            return [str(decimal_ticks(t, digits)) for t in self.texts]
        return [shifted_decimal(t, -digits) for t in self.texts] if digits else self.texts


def read_stamps(path: str, *, in_format: str | None = None, time_unit: str | None = None) -> Stamps:
    """Every row's time in the file at ``path``. A row without a number
    there is an error naming its line."""
    with open(path, "rb") as stream:
        reader = open_reader(stream, in_format=in_format)
        first = reader.start()
        if first is None:
            raise StreamError(f"--at-file {path}: no rows, so no times to sample at")
        names = reader.header or [f"column{i + 1}" for i in range(len(first))]
        schema = decide(names, first, time_unit=time_unit)
        column = schema.time if schema.time is not None else 0 if reader.header is None else None
        if column is None:
            raise StreamError(f"--at-file {path}: cannot tell its time column among {', '.join(names)}: expected "
                              "one named t, time, timestamp, stamp (or with a unit, t_ns), or rows without a header "
                              "whose first column is the time")
        split = schema.nanosec if schema.time is not None else None
        texts, lines = [], []
        for raw in reader.chunks():
            raw.split()
            for line, fields in zip(raw.lines.tolist(), split_rows(raw.rows, reader.delimiter)):
                text = fields[column].strip() if column < len(fields) else ""
                if not is_number(text):
                    raise StreamError(f"--at-file {path}: line {line}: expected a time in column {column + 1} "
                                      f"({names[column]}), found {text!r}")
                if split is not None:  # ROS 2's sec + nanosec: one exact ns stamp
                    nanoseconds = fields[split].strip() if split < len(fields) else ""
                    if not (nanoseconds.isdigit() and len(nanoseconds) <= 9 and text.lstrip("+-").isdigit()):
                        raise StreamError(f"--at-file {path}: line {line}: expected integer seconds and nanoseconds "
                                          f"in {names[column]}, {names[split]}, found {text!r}, {nanoseconds!r}")
                    text = str(int(text) * 1_000_000_000 + int(nanoseconds))
                texts.append(text)
                lines.append(line)
    unit = schema.time_unit if schema.time is not None else time_unit or unit_of_values(first[column]) or "s"
    return Stamps(texts, unit, names[column], lines)
