"""What the benchmarks share: timing one whole process."""

from __future__ import annotations

import subprocess
import tempfile
import time


def run(argv: list[str]) -> tuple[float, float]:
    """Wall seconds and peak RSS (MiB) of one process, as GNU time reports it
    for the process itself (a fork of this one would count our pages)."""
    with tempfile.NamedTemporaryFile() as report:
        start = time.perf_counter()
        subprocess.run(["/usr/bin/time", "-f", "%M", "-o", report.name, *argv], check=True,
                       stdout=subprocess.DEVNULL, stdin=subprocess.DEVNULL)
        wall = time.perf_counter() - start
        return wall, int(open(report.name).read().split()[-1]) / 1024
