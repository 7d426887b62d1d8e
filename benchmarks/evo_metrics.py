"""distance --align --correct-scale --summary on 1e6 paired TUM rows
(issue 29), against the numpy script a user would write (loadtxt, nearest
stamps by searchsorted, Umeyama by SVD, the translation errors' statistics)
and against evo_ape where it is installed: paired whole-process runs,
medians of the rounds, peak RSS of each process (and its children). Target:
at most 0.33× the script's time.

    PYTHONPATH=. python benchmarks/evo_metrics.py [ROUNDS] [ROWS]

quatcli is run as ``python -m quatcli`` from the checkout on PYTHONPATH.
"""

from __future__ import annotations

import shutil
import statistics
import sys
import tempfile
from pathlib import Path

import numpy as np

from common import run  # noqa: E402  (benchmarks run as scripts from this folder)

SCRIPT = """
import sys
import numpy as np
truth = np.loadtxt(sys.argv[1])
est = np.loadtxt(sys.argv[2])
# evo's association: each row of the shorter file with the nearest of the other, within 5 ms.
k = np.clip(np.searchsorted(truth[:, 0], est[:, 0]), 1, len(truth) - 1)
k -= est[:, 0] - truth[k - 1, 0] <= truth[k, 0] - est[:, 0]
keep = np.abs(truth[k, 0] - est[:, 0]) <= 0.005
x, y = est[keep, 1:4], truth[k[keep], 1:4]
# Umeyama 1991 with scale (evo's geometry.umeyama_alignment).
mx, my = x.mean(axis=0), y.mean(axis=0)
var = np.mean(np.sum((x - mx) ** 2, axis=1))
u, d, vt = np.linalg.svd((y - my).T @ (x - mx) / len(x))
s = np.eye(3)
if np.linalg.det(u) * np.linalg.det(vt) < 0:
    s[2, 2] = -1
r = u @ s @ vt
c = np.trace(np.diag(d) @ s) / var
t = my - c * r @ mx
e = np.linalg.norm(c * x @ r.T + t - y, axis=1)
print("n,mean,rms,median,p95,min,max,std")
print(len(e), e.mean(), np.sqrt(np.mean(e ** 2)), np.median(e), np.percentile(e, 95), e.min(), e.max(), e.std(),
      sep=",")
"""


def write(directory: Path, n: int) -> tuple[Path, Path]:
    """truth.tum at 100 Hz and est.tum, 1 ms late, in another frame and at a
    quarter of the scale, with 1 cm of noise: every row has a partner."""
    rng = np.random.default_rng(0)
    t = 1403715524.0 + np.arange(n) * 0.01
    s = np.arange(n) * 0.01
    p = np.column_stack((np.cos(s / 30) * 20, np.sin(s / 20) * 15, np.sin(s / 7)))
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    truth, est = directory / "truth.tum", directory / "est.tum"
    np.savetxt(truth, np.column_stack((t, p, q)), fmt="%.6f")
    turn = np.array([[0.0, -1, 0], [1, 0, 0], [0, 0, 1]])
    np.savetxt(est, np.column_stack((t + 0.001, (p @ turn) / 4 + rng.normal(size=p.shape) * 0.01, q)), fmt="%.6f")
    return truth, est


def main() -> None:
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    n = int(float(sys.argv[2])) if len(sys.argv) > 2 else 1_000_000
    tmp = Path(tempfile.mkdtemp(prefix="quatcli-evo-"))
    try:
        truth, est = write(tmp, n)
        (tmp / "script.py").write_text(SCRIPT)
        ours_cmd = [sys.executable, "-m", "quatcli", "distance", "--against", str(truth), "--in-format", "tum",
                    "--against-in-format", "tum", "--match-time", "5ms", "--align", "--correct-scale",
                    "--pose-relation", "trans", "--summary", "-q", str(est)]
        script_cmd = [sys.executable, str(tmp / "script.py"), str(truth), str(est)]
        evo = shutil.which("evo_ape")
        evo_cmd = [evo, "tum", str(truth), str(est), "-as", "--t_max_diff", "0.005", "--no_warnings"] if evo else None
        print(f"{n:,} rows each, median of {rounds} paired rounds\n")
        times: dict[str, list[tuple[float, float]]] = {"quatcli": [], "numpy script": [], "evo_ape": []}
        for _ in range(rounds):
            times["quatcli"].append(run(ours_cmd))
            times["numpy script"].append(run(script_cmd))
            if evo_cmd and (rounds == 1 or n <= 200_000 or not times["evo_ape"]):
                times["evo_ape"].append(run(evo_cmd))
        base = statistics.median(t for t, _ in times["numpy script"])
        print("| run | wall | peak RSS | / numpy script |")
        print("|---|---:|---:|---:|")
        for name, got in times.items():
            if got:
                wall = statistics.median(t for t, _ in got)
                rss = max(m for _, m in got)
                print(f"| {name} | {wall:.2f} s ({min(t for t, _ in got):.2f}–{max(t for t, _ in got):.2f}) | "
                      f"{rss:.0f} MiB | {wall / base:.2f} |")
    finally:
        shutil.rmtree(tmp)


if __name__ == "__main__":
    main()
