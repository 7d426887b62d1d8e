"""Soak: 1e7 rows through `quatcli convert --to euler`, generated on the fly
and piped in, with the rows out counted and the peak memory taken.

    python benchmarks/soak.py [ROWS]

Passes when exactly as many rows come out as went in, the exit status is 0,
and peak RSS stays within the flat bound of the streams benchmark (64 MiB).
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import threading
import time

import numpy as np

BOUND_MIB = 64


def feed(pipe, rows: int) -> None:
    rng = np.random.default_rng(7)
    pipe.write(b"qw,qx,qy,qz\n")
    done = 0
    while done < rows:
        n = min(200_000, rows - done)
        q = rng.normal(size=(n, 4))
        q /= np.linalg.norm(q, axis=1, keepdims=True)
        # repr-style shortest round-trip text, as a logger would write it
        pipe.write(("\n".join(",".join(map(repr, r)) for r in q.tolist()) + "\n").encode())
        done += n
    pipe.close()


def main() -> None:
    rows = int(float(sys.argv[1])) if len(sys.argv) > 1 else 10_000_000
    quatcli = shutil.which("quatcli") or sys.exit("quatcli is not on PATH: pip install . first")
    start = time.perf_counter()
    proc = subprocess.Popen([quatcli, "convert", "--to", "euler"], stdin=subprocess.PIPE, stdout=subprocess.PIPE)
    feeder = threading.Thread(target=feed, args=(proc.stdin, rows))
    feeder.start()
    out_lines = 0
    for block in iter(lambda: proc.stdout.read(1 << 20), b""):
        out_lines += block.count(b"\n")
    feeder.join()
    _, status, usage = os.wait4(proc.pid, 0)
    elapsed = time.perf_counter() - start
    out_rows = out_lines - 1  # the header
    peak = usage.ru_maxrss / 1024
    print(f"rows in: {rows:,}; rows out: {out_rows:,}; exit status: {os.waitstatus_to_exitcode(status)}; "
          f"peak RSS: {peak:.0f} MiB (bound {BOUND_MIB}); wall: {elapsed:.1f} s (generation included)")
    ok = out_rows == rows and status == 0 and peak <= BOUND_MIB
    print("soak: " + ("passed" if ok else "FAILED"))
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
