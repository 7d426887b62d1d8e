"""Soak: 1e7 rows through `quatcli convert --to euler`, generated on the fly
and piped in, with the rows out counted and the whole run's memory taken.

    python benchmarks/soak.py [ROWS] [--slow MIB_PER_S]

``--slow`` reads quatcli's output at that rate (a slow consumer: a pager, a
network pipe), so quatcli spends the run blocked on a full stdout; its
memory must stay what a fast reader gives (SPEC §11: backpressure, the
parent never queues results).

Memory is the whole process tree's: quatcli and its worker processes,
sampled every 50 ms from /proc (the sum of their RSS, which counts pages
a forked worker shares with its parent twice, and the sum of their PSS,
which shares them out), and each process's own peak (wait4's ru_maxrss for
quatcli; VmHWM for each worker, read while it lives). Passes when exactly
as many rows come out as went in, the exit status is 0, and the sampled
PSS sum (the memory the run takes from the machine, each shared page
once) stays within 128 MiB (issue 33).
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import threading
import time

import numpy as np

BOUND_MIB = 128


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


def _field(path: str, name: str) -> int:
    """A kB figure of a /proc status-like file (0 when the process is gone)."""
    try:
        with open(path) as f:
            for line in f:
                if line.startswith(name):
                    return int(line.split()[1])
    except (OSError, ValueError, IndexError):
        pass
    return 0


def _tree(root: int) -> list[int]:
    """``root`` and its descendants, from /proc's parent links."""
    children: dict[int, list[int]] = {}
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                with open(f"/proc/{entry}/stat") as f:
                    ppid = int(f.read().rsplit(")", 1)[1].split()[1])
            except (OSError, ValueError, IndexError):
                continue
            children.setdefault(ppid, []).append(int(entry))
    out, todo = [], [root]
    while todo:
        pid = todo.pop()
        out.append(pid)
        todo += children.get(pid, [])
    return out


class Sampler(threading.Thread):
    """The process tree's memory every 50 ms: peak sums of RSS and PSS (kB),
    the most processes seen at once, and each worker's own peak (VmHWM)."""

    def __init__(self, root: int):
        super().__init__(daemon=True)
        self.root, self.stop = root, threading.Event()
        self.rss = self.pss = self.processes = 0
        self.worker_peaks: dict[int, int] = {}

    def run(self) -> None:
        while not self.stop.is_set():
            pids = _tree(self.root)
            rss = sum(_field(f"/proc/{p}/status", "VmRSS:") for p in pids)
            pss = sum(_field(f"/proc/{p}/smaps_rollup", "Pss:") for p in pids)
            for p in pids[1:]:
                self.worker_peaks[p] = max(self.worker_peaks.get(p, 0), _field(f"/proc/{p}/status", "VmHWM:"))
            self.rss, self.pss = max(self.rss, rss), max(self.pss, pss)
            self.processes = max(self.processes, len(pids))
            self.stop.wait(0.05)


def main() -> None:
    args = sys.argv[1:]
    rate = None
    if "--slow" in args:
        i = args.index("--slow")
        rate = float(args[i + 1]) * (1 << 20)
        del args[i:i + 2]
    rows = int(float(args[0])) if args else 10_000_000
    quatcli = shutil.which("quatcli") or sys.exit("quatcli is not on PATH: pip install . first")
    start = time.perf_counter()
    proc = subprocess.Popen([quatcli, "convert", "--to", "euler"], stdin=subprocess.PIPE, stdout=subprocess.PIPE)
    sampler = Sampler(proc.pid)
    sampler.start()
    feeder = threading.Thread(target=feed, args=(proc.stdin, rows))
    feeder.start()
    out_lines = out_bytes = 0
    read = (lambda: proc.stdout.read1(1 << 16)) if rate else (lambda: proc.stdout.read(1 << 20))
    for block in iter(read, b""):
        out_lines += block.count(b"\n")
        out_bytes += len(block)
        if rate:  # at most `rate` bytes a second since the start
            ahead = out_bytes / rate - (time.perf_counter() - start)
            if ahead > 0:
                time.sleep(ahead)
    feeder.join()
    _, status, usage = os.wait4(proc.pid, 0)
    sampler.stop.set()
    sampler.join()
    elapsed = time.perf_counter() - start
    out_rows = out_lines - 1  # the header
    mib = 1 / 1024
    workers = sorted(sampler.worker_peaks.values(), reverse=True)
    print(f"rows in: {rows:,}; rows out: {out_rows:,}; exit status: {os.waitstatus_to_exitcode(status)}; "
          f"out: {out_bytes / (1 << 20):.0f} MiB; reader: {'%.1f MiB/s' % (rate / (1 << 20)) if rate else 'as fast as it can'}; "
          f"wall: {elapsed:.1f} s (generation included)")
    print(f"memory: whole tree peak RSS sum {sampler.rss * mib:.0f} MiB, PSS sum {sampler.pss * mib:.0f} MiB "
          f"(bound {BOUND_MIB}), {sampler.processes} processes at most; wait4's peak (the largest single process) "
          f"{usage.ru_maxrss * mib:.0f} MiB; workers' peaks "
          f"{', '.join(f'{w * mib:.0f}' for w in workers) or 'none'} MiB")
    ok = out_rows == rows and status == 0 and sampler.pss * mib <= BOUND_MIB
    print("soak: " + ("passed" if ok else "FAILED"))
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
