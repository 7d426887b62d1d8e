"""Keyframes with a position column through every `slerp --method`, against
the script a user would write, paired whole-process runs (medians of the
rounds), and peak RSS as the grid grows (issue 10).

1. 1e4 keys (uneven times stamped to the millisecond, t,x,y,z,qw,qx,qy,qz) →
   1e6 samples at --fps 100.
   The script for each method: loadtxt, the rotation interpolant
   (scipy's Slerp, RotationSpline; numpy-quaternion's squad; nlerp has none,
   so Slerp stands in), the positions (np.interp, CubicHermiteSpline,
   CubicSpline natural), savetxt. Target: quatcli at most 0.5× its time.
2. Peak RSS of `--method spline` and `--method slerp` with 1e5, 1e6 and 1e7
   samples over the same keys (target: flat).

    python benchmarks/keyframes.py [ROUNDS]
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
from scipy.spatial.transform import Rotation, RotationSpline, Slerp
from scipy.interpolate import CubicHermiteSpline, CubicSpline
method = sys.argv[2]
keys = np.loadtxt(sys.argv[1], delimiter=",", skiprows=1)
t, pos, quat = keys[:, 0], keys[:, 1:4], keys[:, 4:8]
s = np.arange(t[0], t[-1], 0.01)
if method == "squad":
    import quaternion
    q = quaternion.as_float_array(quaternion.squad(quaternion.unflip_rotors(quaternion.as_quat_array(quat)), t, s))
    m = np.gradient(pos, t, axis=0, edge_order=1)
    p = CubicHermiteSpline(t, pos, m)(s)
    rates = np.zeros((len(s), 0))
else:
    r = Rotation.from_quat(quat, scalar_first=True)
    if method == "spline":
        spline = RotationSpline(t, r)
        q = spline(s).as_quat(scalar_first=True)
        rates = np.degrees(spline(s, 1))
        p = CubicSpline(t, pos, bc_type="natural")(s)
    else:
        q = Slerp(t, r)(s).as_quat(scalar_first=True)
        rates = np.zeros((len(s), 0))
        p = np.column_stack([np.interp(s, t, pos[:, j]) for j in range(3)])
np.savetxt(sys.stdout, np.column_stack((s, q, rates, p)), fmt="%.9f", delimiter=",")
"""



def write_keys(path: Path, n: int, *, stamps: bool = True) -> None:
    rng = np.random.default_rng(0)
    t = np.cumsum(rng.uniform(0.5, 1.5, n))
    if stamps:
        t = np.round(t, 3)  # uneven, stamped to the millisecond as recorders do
    q = rng.normal(size=(n, 4)) * 0.3 + np.array([1.0, 0, 0, 0])
    q = np.cumsum(q, axis=0)  # a wandering path, not random jumps
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    pos = np.cumsum(rng.normal(size=(n, 3)), axis=0)
    with open(path, "w") as f:
        f.write("t,x,y,z,qw,qx,qy,qz\n")
        np.savetxt(f, np.column_stack((t, pos, q)), fmt="%.17g", delimiter=",")


def main() -> None:
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    quatcli = shutil.which("quatcli") or sys.exit("quatcli is not on PATH: pip install . first")
    tmp = Path(tempfile.mkdtemp(prefix="quatcli-keyframes-"))
    try:
        keys = tmp / "keys.csv"
        write_keys(keys, 10_000)
        (tmp / "script.py").write_text(SCRIPT)
        print("| 1e4 keys → 1e6 samples | quatcli | script | ratio | quatcli RSS | script RSS |")
        print("|---|---:|---:|---:|---:|---:|")
        for method in ("slerp", "nlerp", "squad", "spline"):
            ours, theirs = [], []
            rates = ["--rates", "body"] if method == "spline" else []
            for _ in range(rounds):
                ours.append(run([quatcli, "slerp", "--fps", "100", "--method", method, *rates, str(keys)]))
                theirs.append(run([sys.executable, str(tmp / "script.py"), str(keys), method]))
            a, b = statistics.median(w for w, _ in ours), statistics.median(w for w, _ in theirs)
            label = f"`--method {method}`" + (" `--rates body`" if rates else "")
            print(f"| {label} | {a:.2f} s | {b:.2f} s | {a / b:.2f}× | {max(m for _, m in ours):.0f} MiB "
                  f"| {max(m for _, m in theirs):.0f} MiB |")
        # Key times with all 17 digits: the grid's times have no short decimal form,
        # and each is spelled by repr (the one column quatcli formats per value).
        raw = tmp / "raw.csv"
        write_keys(raw, 10_000, stamps=False)
        ours, theirs = [], []
        for _ in range(rounds):
            ours.append(run([quatcli, "slerp", "--fps", "100", "--method", "spline", "--rates", "body", str(raw)]))
            theirs.append(run([sys.executable, str(tmp / "script.py"), str(raw), "spline"]))
        a, b = statistics.median(w for w, _ in ours), statistics.median(w for w, _ in theirs)
        print(f"| `--method spline` `--rates body`, 17-digit key times | {a:.2f} s | {b:.2f} s | {a / b:.2f}× "
              f"| {max(m for _, m in ours):.0f} MiB | {max(m for _, m in theirs):.0f} MiB |")
        print("\n| samples over 1e4 keys | `--method slerp` RSS | `--method spline` RSS | spline wall |")
        print("|---:|---:|---:|---:|")
        for fps in (10, 100, 1000):
            slerp = run([quatcli, "slerp", "--fps", str(fps), str(keys)])
            spline = run([quatcli, "slerp", "--fps", str(fps), "--method", "spline", str(keys)])
            print(f"| {fps * 10_000:.0e} | {slerp[1]:.0f} MiB | {spline[1]:.0f} MiB | {spline[0]:.1f} s |")
    finally:
        shutil.rmtree(tmp)


if __name__ == "__main__":
    main()
