"""slerp over two keyframes at growing density, and a stream on a
terminal against the same stream piped.

1. Peak RSS of `quatcli slerp --fps F` with 1e3, 1e6 and 1e7 samples
   between two keys (issue 8: flat, at most 64 MiB).
2. A slow consumer of a 1e7-sample grid (reading 16 KiB, then sleeping
   1 ms) against a fast one: peak RSS within 1.5× (SPEC §11).
3. `quatcli euler` over 1e5 rows in a real pseudo-terminal (script(1))
   against the same command piped to a file (target: at most 2×).

    python benchmarks/slerp_grid.py [ROUNDS]
"""

from __future__ import annotations

import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np


def peak_rss_kib(argv: list[str], stdin: bytes) -> tuple[int, float, int]:
    """(peak RSS in KiB, wall seconds, output lines) of one run, via GNU time."""
    with tempfile.NamedTemporaryFile() as report:
        start = time.perf_counter()
        out = subprocess.run(["/usr/bin/time", "-f", "%M", "-o", report.name, *argv], input=stdin,
                             capture_output=True, check=True)
        wall = time.perf_counter() - start
        return int(open(report.name).read().split()[-1]), wall, out.stdout.count(b"\n")


def slow_consumer(quatcli: str, keys: bytes) -> None:
    """Peak RSS of a 1e7-sample grid read as fast as it comes, and slowly."""
    argv = [quatcli, "slerp", "--fps", "10000"]   # 1e7 samples between keys 1000 s apart
    print("\n| 1e7-sample grid, consumer | peak RSS | wall |\n|---|---:|---:|")
    for label, pause in (("fast", 0.0), ("slow (16 KiB, then 1 ms)", 0.001)):
        with tempfile.NamedTemporaryFile() as report:
            start = time.perf_counter()
            proc = subprocess.Popen(["/usr/bin/time", "-f", "%M", "-o", report.name, *argv], stdin=subprocess.PIPE,
                                    stdout=subprocess.PIPE)
            proc.stdin.write(keys)
            proc.stdin.close()
            while proc.stdout.read(1 << 14):
                if pause:
                    time.sleep(pause)
            proc.wait()
            wall = time.perf_counter() - start
            rss = int(open(report.name).read().split()[-1]) / 1024
        print(f"| {label} | {rss:.0f} MiB | {wall:.1f} s |")


def main() -> None:
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    quatcli = shutil.which("quatcli") or sys.exit("quatcli is not on PATH: pip install . first")
    keys = b"t,qw,qx,qy,qz\n0,1,0,0,0\n1000,0.5,0.5,0.5,0.5\n"
    print("| samples between two keys | peak RSS | wall |")
    print("|---:|---:|---:|")
    for fps in (1, 1000, 10000):
        runs = [peak_rss_kib([quatcli, "slerp", "--fps", str(fps)], keys) for _ in range(rounds)]
        rss = max(r[0] for r in runs)
        print(f"| {runs[0][2] - 1:,} | {rss / 1024:.0f} MiB | {statistics.median(r[1] for r in runs):.2f} s |")

    slow_consumer(quatcli, keys)

    if not shutil.which("script"):
        print("\n(no script(1): terminal timing skipped)")
        return
    q = np.random.default_rng(0).normal(size=(100_000, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    t = 1305031102.175304 + np.arange(len(q)) * 0.01
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "tum.txt")
        with open(path, "w") as f:
            f.write("# timestamp qx qy qz qw\n")
            f.writelines(f"{ti:.6f} {r[1]!r} {r[2]!r} {r[3]!r} {r[0]!r}\n" for ti, r in zip(t.tolist(), q.tolist()))
        terminal, piped = [], []
        for _ in range(rounds):
            start = time.perf_counter()
            subprocess.run(["script", "-qc", f"{quatcli} euler -q < {path}", "/dev/null"], check=True,
                           stdout=subprocess.DEVNULL, stdin=subprocess.DEVNULL)
            terminal.append(time.perf_counter() - start)
            start = time.perf_counter()
            with open(path, "rb") as f:
                subprocess.run([quatcli, "euler", "-q"], stdin=f, stdout=subprocess.DEVNULL, check=True)
            piped.append(time.perf_counter() - start)
        term, pipe = statistics.median(terminal), statistics.median(piped)
        print(f"\n| 1e5-row stream, `quatcli euler` | wall |\n|---|---:|\n| in a pseudo-terminal (script) | "
              f"{term:.2f} s |\n| piped | {pipe:.2f} s |\n| terminal / piped | {term / pipe:.2f}× |")


if __name__ == "__main__":
    main()
