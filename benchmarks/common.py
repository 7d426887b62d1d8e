"""What the benchmarks share: timing one whole process, and the best of
several in-process calls."""

from __future__ import annotations

import os
import subprocess
import tempfile
import time
from pathlib import Path


def run(argv: list[str], stdin: Path | None = None) -> tuple[float, float]:
    """Wall seconds and peak RSS (MiB) of one process reading ``stdin``
    (default /dev/null), as GNU time reports it for the process and its
    children (quatcli's workers): a fork of this one would count our pages
    (numpy, the arrays a benchmark generated) in its peak until it execs.
    Bytecode is cached as in any install (a PYTHONDONTWRITEBYTECODE
    environment would recompile quatcli's modules on every run, 0.1 s)."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    with tempfile.NamedTemporaryFile() as report, open(stdin or os.devnull, "rb") as src:
        start = time.perf_counter()
        subprocess.run(["/usr/bin/time", "-f", "%M", "-o", report.name, *argv], check=True,
                       stdout=subprocess.DEVNULL, stdin=src, env=env)
        wall = time.perf_counter() - start
        return wall, int(open(report.name).read().split()[-1]) / 1024


def best(fn, rounds: int) -> float:
    """The fastest of ``rounds`` calls of ``fn``, in seconds (in-process: the
    minimum is the figure least moved by the rest of the machine)."""
    times = []
    for _ in range(rounds):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)
