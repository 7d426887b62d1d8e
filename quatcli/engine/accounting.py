"""Every input data row is written or reported (SPEC §4): the count of
rows seen and skipped over every source of a run, and what a bad row does
under --on-error."""

from __future__ import annotations

from typing import TYPE_CHECKING

from .runtime import DataError, Reporter

if TYPE_CHECKING:
    from .chunks import ChunkResult


class RowAccounting:
    """Every input data row is written or reported: this counts both, over
    every source. ``prefix`` names the file being read in messages."""

    def __init__(self, reporter: Reporter, on_error: str):
        self.reporter = reporter
        self.on_error = on_error
        self.seen = 0
        self.skipped = 0
        self.prefix = ""

    def where(self, line: int) -> str:
        return f"{self.prefix}line {line}"

    def bad(self, line: int, message: str) -> None:
        if self.on_error == "fail":
            raise DataError(f"{self.where(line)}: {message}")
        self.skipped += 1
        self.reporter.warn(f"{self.where(line)}: {message} (row skipped)", strict_applies=False)

    def say_notes(self, result: "ChunkResult") -> None:
        """A chunk's warnings; under --on-error skip with its bad rows among
        them in line order (then taken off the result, so that
        :meth:`report_bad` has nothing left to say): where a stream's blocks
        are cut (1 MiB reads, the JSON paths' unended last line, workers)
        then changes nothing on stderr."""
        if result.bad and result.warnings and self.on_error != "fail":
            merged = sorted([(line, 0, note) for line, note in result.warnings] +
                            [(line, 1, message) for line, message in result.bad], key=lambda event: event[0])
            for line, bad, said in merged:
                if bad:
                    self.bad(line, said)
                else:
                    self.reporter.note(self.where(line), said)
            result.bad = []
            return
        for line, note in result.warnings:
            self.reporter.note(self.where(line), note)

    def report_bad(self, result: "ChunkResult") -> None:
        """A chunk's bad rows, after its good ones were used (stops the
        stream under --on-error fail)."""
        for line, message in result.bad:
            self.bad(line, message)

    def finish(self) -> None:
        if self.skipped:
            self.reporter.warn(f"skipped {self.skipped:,} bad row{'s' if self.skipped != 1 else ''} "
                               f"of {self.seen:,}", strict_applies=False, always=True)
            if self.reporter.strict:
                raise DataError(f"{self.skipped:,} row{'s were' if self.skipped != 1 else ' was'} skipped "
                                "(--strict makes that a failure)")
