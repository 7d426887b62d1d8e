"""Paired distance (issue 34 item 4): `distance --against truth.csv
--match-time 5ms` with --summary, with --summary --align and writing every
pair, on 1e6 rows against 1e6 (time,tx,ty,tz,qw,qx,qy,qz, the rows 1.3 ms
later), the rows held whole as before (QUATCLI_PAIRED=whole) against
spooled, round by round in turn: wall time and peak RSS of the process
and its helper (GNU time), medians and maxima of the rounds, and whether
the two wrote the same bytes.

    python benchmarks/paired.py [ROWS] [ROUNDS]
"""

from __future__ import annotations

import hashlib
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from common import run  # noqa: E402  (benchmarks run as scripts from this folder)


def write_poses(path: Path, n: int, seed: int, noise: float = 0.0, late: float = 0.0) -> None:
    """TUM-like rows at 100 Hz: %.6f stamps from 1305031102.175304 s (+ ``late``),
    a walk of positions, quaternions near the seed-0 truth with ``noise``."""
    rng = np.random.default_rng(seed)
    with open(path, "w") as f:
        f.write("time,tx,ty,tz,qw,qx,qy,qz\n")
        truth = np.random.default_rng(0)
        walk = np.zeros(3)
        for start in range(0, n, 250_000):
            m = min(250_000, n - start)
            q = truth.normal(size=(m, 4)) + noise * rng.normal(size=(m, 4))
            q /= np.linalg.norm(q, axis=1, keepdims=True)
            steps = truth.normal(size=(m, 3))
            t = walk + np.cumsum(steps, axis=0) + noise * rng.normal(size=(m, 3))
            walk = walk + steps.sum(axis=0)
            stamps = 1305031102.175304 + late + 0.01 * np.arange(start, start + m)
            np.savetxt(f, np.column_stack((stamps, t, q)),
                       fmt=["%.6f", "%.4f", "%.4f", "%.4f", "%.17g", "%.17g", "%.17g", "%.17g"], delimiter=",")


def digest(argv: list[str], stdin: Path, env: dict) -> str:
    with open(stdin, "rb") as src:
        out = subprocess.run(argv, stdin=src, capture_output=True, env=env, check=True)
    return hashlib.sha256(out.stdout + out.stderr).hexdigest()[:12]


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 1_000_000
    rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 3
    quatcli = shutil.which("quatcli") or sys.exit("quatcli is not on PATH: pip install . first")
    tmp = Path(tempfile.mkdtemp(prefix="quatcli-paired-"))
    try:
        truth, est = tmp / "truth.csv", tmp / "est.csv"
        write_poses(truth, n, seed=0)
        write_poses(est, n, seed=1, noise=0.01, late=0.0013)
        base = [quatcli, "distance", "--against", str(truth), "--match-time", "5ms", "-q"]
        cases = {"--summary": ["--summary"], "--summary --align": ["--summary", "--align"], "every pair": []}
        print(f"{n:,} rows against {n:,}, median wall and max peak RSS of {rounds} rounds, load "
              f"{os.getloadavg()[0]:.2f} at the start\n")
        print("| distance --against --match-time 5ms | whole (before) | peak RSS | spooled | peak RSS | same bytes |")
        print("|---|---:|---:|---:|---:|---|")
        for label, extra in cases.items():
            times: dict[str, list[tuple[float, float]]] = {"whole": [], "spooled": []}
            for _ in range(rounds):
                for mode in times:
                    times[mode].append(run(["env", f"QUATCLI_PAIRED={mode}", *base, *extra], est))
            same = len({digest(base + extra, est, {**os.environ, "QUATCLI_PAIRED": mode}) for mode in times}) == 1
            cells = []
            for mode in times:
                cells += [f"{statistics.median(t for t, _ in times[mode]):.2f} s",
                          f"{max(m for _, m in times[mode]):.0f} MiB"]
            print(f"| {label} | {' | '.join(cells)} | {'yes' if same else 'NO'} |")
    finally:
        shutil.rmtree(tmp)
    print(f"\nload average (1 min) at the end: {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")


if __name__ == "__main__":
    main()
