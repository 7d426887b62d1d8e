"""distance --against and mean on 1e6 rows, against the scipy script a user
would write (loadtxt, Rotation, savetxt), paired whole-process runs,
medians of the rounds, peak RSS of each process. Target (issue 12): at
most 0.33× the script's time, flat memory.

    python benchmarks/measures.py [ROUNDS]
"""

from __future__ import annotations

import shutil
import statistics
import sys
import tempfile
from pathlib import Path

import numpy as np

from common import run  # noqa: E402  (benchmarks run as scripts from this folder)

DISTANCE = """
import sys
import numpy as np
from scipy.spatial.transform import Rotation
est = np.loadtxt(sys.argv[1], delimiter=",", skiprows=1)
truth = np.loadtxt(sys.argv[2], delimiter=",", skiprows=1)
a = Rotation.from_quat(est[:, 1:], scalar_first=True)
b = Rotation.from_quat(truth[:, 1:], scalar_first=True)
angle = np.degrees((a * b.inv()).magnitude())
np.savetxt(sys.stdout, np.column_stack((est[:, 0], angle)), fmt="%.10g", delimiter=",")
"""

MEAN = """
import sys
import numpy as np
from scipy.spatial.transform import Rotation
q = np.loadtxt(sys.argv[1], delimiter=",", skiprows=1)
r = Rotation.from_quat(q[:, 1:], scalar_first=True)
m = r.mean()
angles = np.degrees((r * m.inv()).magnitude())
print(*m.as_quat(scalar_first=True), len(q), np.sqrt(np.mean(angles ** 2)), angles.max(), sep=",")
"""


def write(path: Path, n: int, seed: int, noise: float = 0.0) -> None:
    rng = np.random.default_rng(seed)
    q = rng.normal(size=(n, 4))
    if noise:
        q = np.random.default_rng(0).normal(size=(n, 4)) + noise * q  # near the seed-0 truth
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    with open(path, "w") as f:
        f.write("time,qw,qx,qy,qz\n")
        np.savetxt(f, np.column_stack((np.arange(n) * 0.01, q)), fmt="%.17g", delimiter=",")


def main() -> None:
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    quatcli = shutil.which("quatcli") or sys.exit("quatcli is not on PATH: pip install . first")
    tmp = Path(tempfile.mkdtemp(prefix="quatcli-measures-"))
    try:
        truth, est = tmp / "truth.csv", tmp / "est.csv"
        write(truth, 1_000_000, seed=0)
        write(est, 1_000_000, seed=1, noise=0.01)
        (tmp / "distance.py").write_text(DISTANCE)
        (tmp / "mean.py").write_text(MEAN)
        cases = {
            "distance": ([quatcli, "distance", "--against", str(truth), str(est)],
                         [sys.executable, str(tmp / "distance.py"), str(est), str(truth)]),
            "mean": ([quatcli, "mean", str(est)], [sys.executable, str(tmp / "mean.py"), str(est)]),
        }
        print(f"1e6 rows, median of {rounds} paired rounds\n")
        print("| task | quatcli | peak RSS | scipy script | peak RSS | quatcli / scipy |")
        print("|---|---:|---:|---:|---:|---:|")
        for task, (ours_cmd, theirs_cmd) in cases.items():
            ours, theirs = [], []
            for _ in range(rounds):
                ours.append(run(ours_cmd))
                theirs.append(run(theirs_cmd))
            t_ours = statistics.median(t for t, _ in ours)
            t_theirs = statistics.median(t for t, _ in theirs)
            print(f"| {task} | {t_ours:.2f} s | {max(m for _, m in ours):.0f} MiB | {t_theirs:.2f} s | "
                  f"{max(m for _, m in theirs):.0f} MiB | {t_ours / t_theirs:.2f} |")
        small = tmp / "small.csv"
        write(small, 100_000, seed=2)
        print("\n| rows | `quatcli mean` peak RSS | `distance --against` peak RSS |\n|---:|---:|---:|")
        for path, n in ((small, 100_000), (est, 1_000_000)):
            print(f"| {n:,} | {run([quatcli, 'mean', str(path)])[1]:.0f} MiB | "
                  f"{run([quatcli, 'distance', '--against', str(path), str(path)])[1]:.0f} MiB |")
    finally:
        shutil.rmtree(tmp)


if __name__ == "__main__":
    main()
