"""The Python API against scipy's Rotation, call for call, in one process
(SPEC §13, issue 21): every row at or below scipy's time is the target.

Each row is timed in alternating rounds (quatcli, scipy, quatcli, …), best
of ROUNDS each, on the same inputs; the ratio is quatcli's time over
scipy's (≤ 1.0 meets the target). scipy's side includes building its
Rotation from the same w-first array, as a user holding arrays does.

    python benchmarks/api_speed.py [N] [ROUNDS]
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation, RotationSpline, Slerp

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
import quatcli as qc  # noqa: E402
from tests.rotations import random_quats  # noqa: E402
from common import best  # noqa: E402  (benchmarks run as scripts from this folder)


def cases(n: int) -> dict:
    q = random_quats(n, seed=1)
    p = random_quats(n, seed=2)
    E = qc.euler_from_quat(q)
    points = np.random.default_rng(3).normal(size=(n, 3))
    one = q[0]
    t = np.random.default_rng(4).uniform(size=n)
    u = np.random.default_rng(5).normal(size=(n, 3))
    v = qc.rotate_points(one, u) + 0.01 * np.random.default_rng(6).normal(size=(n, 3))
    k = 1000
    key_times = np.arange(float(k))
    keys = random_quats(k, seed=7)
    query = np.sort(np.random.default_rng(8).uniform(0, k - 1, size=n))
    scipy_keys = Rotation.from_quat(keys, scalar_first=True)
    path = qc.Keyframes(key_times, keys, method="spline")
    spline = RotationSpline(key_times, scipy_keys)

    def sq(x):
        return Rotation.from_quat(x, scalar_first=True)

    return {
        "quat→matrix": (lambda: qc.matrix_from_quat(q), lambda: sq(q).as_matrix()),
        "quat→euler ZYX": (lambda: qc.euler_from_quat(q), lambda: sq(q).as_euler("ZYX", degrees=True)),
        "euler ZYX→quat": (lambda: qc.quat_from_euler(E),
                           lambda: Rotation.from_euler("ZYX", E, degrees=True).as_quat(scalar_first=True)),
        "multiply": (lambda: qc.multiply(p, q), lambda: (sq(p) * sq(q)).as_quat(scalar_first=True)),
        "apply one to 1e6 points": (lambda: qc.rotate_points(one, points), lambda: sq(one).apply(points)),
        "apply 1e6 to 1e6 points": (lambda: qc.rotate_points(q, points), lambda: sq(q).apply(points)),
        "slerp (pairs at t)": (lambda: qc.slerp(p, q, t), lambda: _scipy_pairwise_slerp(p, q, t)),
        "slerp (1e3 keys, resampled)": (lambda: qc.resample(key_times, keys, query),
                                        lambda: Slerp(key_times, scipy_keys)(query).as_quat(scalar_first=True)),
        "mean": (lambda: qc.mean(q), lambda: sq(q).mean().as_quat(scalar_first=True)),
        "align (1e6 pairs)": (lambda: qc.align(u, v), lambda: Rotation.align_vectors(v, u)),
        "random": (lambda: qc.random(n, seed=9), lambda: Rotation.random(n, random_state=9).as_quat(scalar_first=True)),
        "spline (1e3 keys, built)": (lambda: qc.Keyframes(key_times, keys, method="spline"),
                                     lambda: RotationSpline(key_times, scipy_keys)),
        "spline (sampled)": (lambda: path.rotations(query), lambda: spline(query).as_quat(scalar_first=True)),
        "spline rates": (lambda: path.rates(query), lambda: spline(query, 1)),
    }


def _scipy_pairwise_slerp(p, q, t):
    """scipy has no pairwise slerp; the script a user writes: p·(p⁻¹q)^t."""
    a, b = Rotation.from_quat(p, scalar_first=True), Rotation.from_quat(q, scalar_first=True)
    return (a * Rotation.from_rotvec((a.inv() * b).as_rotvec() * t[:, None])).as_quat(scalar_first=True)


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 1_000_000
    rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    print(f"{n:,} rotations, best of {rounds} alternating rounds, one process\n")
    print("| call | quatcli | scipy | quatcli / scipy |")
    print("|---|---:|---:|---:|")
    short = []
    for name, (ours, theirs) in cases(n).items():
        ours(), theirs()  # warm up
        a, b = [], []
        for _ in range(rounds):
            a.append(best(ours, 1))
            b.append(best(theirs, 1))
        ratio = min(a) / min(b)
        print(f"| {name} | {min(a) * 1e3:.0f} ms | {min(b) * 1e3:.0f} ms | {ratio:.2f} |")
        if ratio > 1.0:
            short.append(f"{name} ({ratio:.2f})")
    print("\nTarget ≤ 1.0 on every row: " + ("met" if not short else "short on " + ", ".join(short)))


if __name__ == "__main__":
    main()
