"""Accuracy of every conversion and round trip, quatcli against scipy.

Truth is computed in 50-digit mpmath from the *same float64 inputs* each
library was given; the error of an output is the angle (radians) of the
rotation between it, read exactly, and the truth: for quaternions the
geodesic distance, for matrices ‖R − R_true‖_F / √2 (the angle, to first
order). Inputs: the adversarial set of tests/rotations.py and N random
rotations (default 100,000; first argument to change it).

    python benchmarks/accuracy.py [N]
"""

from __future__ import annotations

import sys
import time
import warnings
from multiprocessing import Pool
from pathlib import Path

import mpmath as mp
import numpy as np
from scipy.spatial.transform import Rotation

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
import quatcli as qc  # noqa: E402
from tests.rotations import adversarial_quats, random_quats  # noqa: E402

mp.mp.dps = 50
SEQ = "ZYX"
DEG = mp.pi / 180


def m_unit(q):
    n = mp.sqrt(sum(x * x for x in q))
    return [x / n for x in q]


def m_mul(p, q):
    pw, px, py, pz = p
    qw, qx, qy, qz = q
    return [pw * qw - px * qx - py * qy - pz * qz, pw * qx + px * qw + py * qz - pz * qy,
            pw * qy - px * qz + py * qw + pz * qx, pw * qz + px * qy - py * qx + pz * qw]


def m_dist(p, q):
    minus = mp.sqrt(sum((a - b) ** 2 for a, b in zip(p, q)))
    plus = mp.sqrt(sum((a + b) ** 2 for a, b in zip(p, q)))
    return 4 * mp.atan2(min(minus, plus), max(minus, plus))  # as quaternion.distance, exactly


def m_matrix(q):
    w, x, y, z = q
    return [[w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), w * w - x * x + y * y - z * z, 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), w * w - x * x - y * y + z * z]]


def m_matrix_error(R, q_true):
    T = m_matrix(q_true)
    return mp.sqrt(sum((mp.mpf(R[i][j]) - T[i][j]) ** 2 for i in range(3) for j in range(3)) / 2)


def m_from_matrix(R):
    R = [[mp.mpf(v) for v in row] for row in R]
    tr = R[0][0] + R[1][1] + R[2][2]
    cands = [
        [1 + tr, R[2][1] - R[1][2], R[0][2] - R[2][0], R[1][0] - R[0][1]],
        [R[2][1] - R[1][2], 1 + R[0][0] - R[1][1] - R[2][2], R[0][1] + R[1][0], R[0][2] + R[2][0]],
        [R[0][2] - R[2][0], R[0][1] + R[1][0], 1 - R[0][0] + R[1][1] - R[2][2], R[1][2] + R[2][1]],
        [R[1][0] - R[0][1], R[0][2] + R[2][0], R[1][2] + R[2][1], 1 - R[0][0] - R[1][1] + R[2][2]],
    ]
    best = max(range(4), key=lambda k: cands[k][k])
    return m_unit(cands[best])


def m_axis(axis, half):
    q = [mp.cos(half), 0, 0, 0]
    q[axis + 1] = mp.sin(half)
    return q


def m_from_euler(angles, seq=SEQ):
    turns = [m_axis("XYZ".index(c), mp.mpf(a) * DEG / 2) for c, a in zip(seq.upper(), angles)]
    return m_mul(m_mul(turns[0], turns[1]), turns[2])


def m_from_axis_angle(axis, angle):
    axis = [mp.mpf(a) for a in axis]
    n = mp.sqrt(sum(a * a for a in axis))
    if n == 0:
        return [mp.mpf(1), 0, 0, 0]
    half = mp.mpf(angle) * DEG / 2
    return [mp.cos(half)] + [mp.sin(half) * a / n for a in axis]


def m_from_rotvec(r):
    r = [mp.mpf(a) for a in r]
    n = mp.sqrt(sum(a * a for a in r))
    return m_from_axis_angle(r, n) if n else [mp.mpf(1), 0, 0, 0]


def both(q):
    """Every conversion's output, quatcli's and scipy's, from the same inputs."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        r = Rotation.from_quat(q, scalar_first=True)
        R = qc.matrix_from_quat(q)
        E = qc.euler_from_quat(q, seq=SEQ)
        AX, AN = qc.axis_angle_from_quat(q)
        RV = qc.rotvec_from_quat(q)
        out = {
            "quatcli": {
                "quat→matrix": R,
                "matrix→quat": qc.quat_from_matrix(R, check=False),
                "quat→euler": E,
                "euler→quat": qc.quat_from_euler(E, seq=SEQ),
                "quat→axis-angle": (AX, AN),
                "axis-angle→quat": qc.quat_from_axis_angle(AX, AN),
                "quat→rotvec": RV,
                "rotvec→quat": qc.quat_from_rotvec(RV),
                "round trip via matrix": qc.quat_from_matrix(qc.matrix_from_quat(q), check=False),
                "round trip via euler": qc.quat_from_euler(qc.euler_from_quat(q, seq=SEQ), seq=SEQ),
                "round trip via rotvec": qc.quat_from_rotvec(qc.rotvec_from_quat(q)),
            },
            "scipy": {
                "quat→matrix": r.as_matrix(),
                "matrix→quat": Rotation.from_matrix(R).as_quat(scalar_first=True),
                "quat→euler": r.as_euler(SEQ, degrees=True),
                "euler→quat": Rotation.from_euler(SEQ, E, degrees=True).as_quat(scalar_first=True),
                "quat→axis-angle": None,
                "axis-angle→quat": Rotation.from_rotvec(AX * AN[:, None], degrees=True).as_quat(scalar_first=True),
                "quat→rotvec": r.as_rotvec(degrees=True),
                "rotvec→quat": Rotation.from_rotvec(RV, degrees=True).as_quat(scalar_first=True),
                "round trip via matrix": Rotation.from_matrix(r.as_matrix()).as_quat(scalar_first=True),
                "round trip via euler": Rotation.from_euler(SEQ, r.as_euler(SEQ, degrees=True),
                                                            degrees=True).as_quat(scalar_first=True),
                "round trip via rotvec": Rotation.from_rotvec(r.as_rotvec()).as_quat(scalar_first=True),
            },
        }
    return R, E, AX, AN, RV, out


def errors_for(args):
    """Worst error per (library, conversion) over a chunk of rows."""
    q, = args
    R, E, AX, AN, RV, out = both(q)
    worst: dict[tuple[str, str], float] = {}
    for i in range(len(q)):
        q_true = m_unit([mp.mpf(v) for v in q[i]])
        truths = {
            "matrix→quat": m_from_matrix(R[i]),
            "euler→quat": m_from_euler(E[i]),
            "axis-angle→quat": m_from_axis_angle(AX[i], AN[i]),
            "rotvec→quat": m_from_rotvec(RV[i]),
        }
        for lib, results in out.items():
            for name, value in results.items():
                if value is None:
                    continue
                if name == "quat→matrix":
                    err = m_matrix_error(value[i], q_true)
                elif name == "quat→euler":
                    err = m_dist(m_from_euler(value[i]), q_true)
                elif name == "quat→axis-angle":
                    err = m_dist(m_from_axis_angle(value[0][i], value[1][i]), q_true)
                elif name == "quat→rotvec":
                    err = m_dist(m_from_rotvec(value[i]), q_true)
                else:
                    truth = truths.get(name, q_true)
                    err = m_dist([mp.mpf(v) for v in value[i]], truth)
                key = (lib, name)
                worst[key] = max(worst.get(key, 0.0), float(err))
    return worst


def measure(q: np.ndarray, workers: int = 2) -> dict[tuple[str, str], float]:
    chunks = [(c,) for c in np.array_split(q, max(1, len(q) // 2000))]
    worst: dict[tuple[str, str], float] = {}
    with Pool(workers) as pool:
        for part in pool.imap_unordered(errors_for, chunks):
            for key, value in part.items():
                worst[key] = max(worst.get(key, 0.0), value)
    return worst


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 100_000
    start = time.time()
    sets = {"adversarial": adversarial_quats(), f"random ({n:,})": random_quats(n, seed=2026)}
    results = {name: measure(q) for name, q in sets.items()}
    names = list(next(iter(results.values())).keys())
    conversions = list(dict.fromkeys(name for _, name in names))
    print(f"Max rotation error in radians vs 50-digit mpmath ({time.time() - start:.0f} s)\n")
    head = "| conversion | " + " | ".join(f"quatcli {s} | scipy {s}" for s in sets) + " |"
    print(head)
    print("|---|" + "---:|" * (2 * len(sets)))
    fails = []
    for conv in conversions:
        cells = []
        for s in sets:
            ours = results[s].get(("quatcli", conv))
            theirs = results[s].get(("scipy", conv))
            cells.append(f"{ours:.2e}")
            cells.append("—" if theirs is None else f"{theirs:.2e}")
            if ours > 2e-15 or (theirs is not None and ours > theirs):
                fails.append(f"{conv} on {s}: {ours:.2e} (scipy {theirs})")
        print(f"| {conv} | " + " | ".join(cells) + " |")
    print("\nTarget ≤ 2e-15 rad and no worse than scipy: " + ("met" if not fails else "missed: " + "; ".join(fails)))


if __name__ == "__main__":
    main()
