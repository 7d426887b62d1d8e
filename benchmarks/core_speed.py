"""quatcli's core against scipy's Rotation on 1e6 rotations, in one run.

Each operation is timed in alternating rounds (quatcli, scipy, quatcli, …)
and the medians are compared; the ratio is scipy's time over quatcli's.
Target: ≥ 2× on each.

    python benchmarks/core_speed.py [N] [ROUNDS]
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
import quatcli as qc  # noqa: E402
from tests.rotations import random_quats  # noqa: E402


def timed(fn) -> float:
    start = time.perf_counter()
    fn()
    return time.perf_counter() - start


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 1_000_000
    rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 7
    q = random_quats(n, seed=1)
    R = qc.matrix_from_quat(q)
    E = qc.euler_from_quat(q)
    keys = random_quats(1000, seed=2)
    key_times = np.arange(1000.0)
    query = np.sort(np.random.default_rng(3).uniform(0, 999, size=n))
    scipy_keys = Rotation.from_quat(keys, scalar_first=True)
    cases = {
        "quat→matrix": (lambda: qc.matrix_from_quat(q),
                        lambda: Rotation.from_quat(q, scalar_first=True).as_matrix()),
        "matrix→quat (validated)": (lambda: qc.quat_from_matrix(R),
                                    lambda: Rotation.from_matrix(R).as_quat(scalar_first=True)),
        "quat→Euler ZYX": (lambda: qc.euler_from_quat(q),
                           lambda: Rotation.from_quat(q, scalar_first=True).as_euler("ZYX", degrees=True)),
        "Euler ZYX→quat": (lambda: qc.quat_from_euler(E),
                           lambda: Rotation.from_euler("ZYX", E, degrees=True).as_quat(scalar_first=True)),
        "slerp (1e3 keys, resampled)": (lambda: qc.resample(key_times, keys, query),
                                        lambda: Slerp(key_times, scipy_keys)(query).as_quat(scalar_first=True)),
    }
    print(f"{n:,} rotations, median of {rounds} paired rounds\n")
    print("| operation | quatcli | scipy | scipy / quatcli |")
    print("|---|---:|---:|---:|")
    short = []
    for name, (ours, theirs) in cases.items():
        ours(), theirs()  # warm up
        a, b = [], []
        for _ in range(rounds):
            a.append(timed(ours))
            b.append(timed(theirs))
        ma, mb = statistics.median(a), statistics.median(b)
        print(f"| {name} | {ma * 1e3:.0f} ms | {mb * 1e3:.0f} ms | {mb / ma:.1f}× |")
        if mb / ma < 2:
            short.append(name)
    print("\nTarget ≥ 2× scipy: " + ("met on every operation" if not short else "short on " + ", ".join(short)))


if __name__ == "__main__":
    main()
