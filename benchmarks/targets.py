"""Issue 34's targets, paired in one run: each quatcli command with the
numpy byte path (QUATCLI_READER=numpy, as without the ``fast`` extra) and
with the extra's pyarrow reader (the default when pyarrow is installed),
against the scipy script a user would write, round by round in turn.
Medians of the rounds, peak RSS of each process (and its workers), the
load average before and after (the machine may be shared: compare ratios).

| target | ratio to the scipy script |
|---|---|
| convert --to euler, 1e6 rows w,x,y,z | ≤ 0.15 |
| convert --to euler, 1e6 rows time,tx,ty,tz,qw,qx,qy,qz | ≤ 0.15 |
| distance --against, 1e6 rows each | ≤ 0.20 |
| slerp --method spline --rates body, 1e4 keys → 1e6 samples | ≤ 0.25 |
| start-up of a one-liner, against scipy's | ≤ 0.40 |
| peak RSS of the streams | ≤ 64 MiB |

    python benchmarks/targets.py [--rounds N]
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from common import run  # noqa: E402  (benchmarks run as scripts from this folder)
from keyframes import SCRIPT as KEYFRAMES, write_keys  # noqa: E402
from measures import DISTANCE, write as write_poses  # noqa: E402
from stream import SCIPY_RECORDS, SCIPY_SCRIPT, write_quats  # noqa: E402

ONE_LINER = ("from scipy.spatial.transform import Rotation as R; "
             "print(*R.from_rotvec([0, 0, 90], degrees=True).as_euler('ZYX', degrees=True), sep=',')")


def write_records(path: Path, n: int) -> None:
    rng = np.random.default_rng(3)
    with open(path, "w") as f:
        f.write("time,tx,ty,tz,qw,qx,qy,qz\n")
        for start in range(0, n, 500_000):
            m = min(500_000, n - start)
            q = rng.normal(size=(m, 4))
            q /= np.linalg.norm(q, axis=1, keepdims=True)
            t = 1305031102.175304 + 0.01 * np.arange(start, start + m)
            np.savetxt(f, np.column_stack((t, rng.normal(size=(m, 3)), q)),
                       fmt=["%.6f", "%.4f", "%.4f", "%.4f", "%.17g", "%.17g", "%.17g", "%.17g"], delimiter=",")


def with_reader(reader: str, argv: list[str]) -> list[str]:
    return ["env", f"QUATCLI_READER={reader}", *argv]


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args()
    quatcli = shutil.which("quatcli") or sys.exit("quatcli is not on PATH: pip install . first")
    try:
        import pyarrow  # noqa: F401
        readers = ["numpy", "auto"]
    except ImportError:
        readers = ["numpy"]
        print("pyarrow is not installed: the numpy path alone (pip install 'quatcli[fast]' for the other)\n")
    py = sys.executable
    tmp = Path(tempfile.mkdtemp(prefix="quatcli-targets-"))
    load = [os.getloadavg()[0]]
    try:
        bare, records, truth, est, keys = (tmp / f for f in ("q.csv", "rec.csv", "truth.csv", "est.csv", "keys.csv"))
        write_quats(bare, 1_000_000)
        write_records(records, 1_000_000)
        write_poses(truth, 1_000_000, seed=0)
        write_poses(est, 1_000_000, seed=1, noise=0.01)
        write_keys(keys, 10_000)
        scripts = {"euler": SCIPY_SCRIPT, "records": SCIPY_RECORDS, "distance": DISTANCE, "keys": KEYFRAMES}
        for name, text in scripts.items():
            (tmp / f"{name}.py").write_text(text)
        cases = [  # (label, target, quatcli argv, stdin, script argv, stdin)
            ("convert --to euler, 1e6 w,x,y,z", 0.15, [quatcli, "convert", "--to", "euler", "--quiet"], bare,
             [py, str(tmp / "euler.py")], bare),
            ("convert --to euler, 1e6 time,tx,ty,tz,qw,qx,qy,qz", 0.15,
             [quatcli, "convert", "--to", "euler", "--quiet"], records, [py, str(tmp / "records.py")], records),
            ("distance --against, 1e6 + 1e6", 0.20, [quatcli, "distance", "--against", str(truth), str(est)], None,
             [py, str(tmp / "distance.py"), str(est), str(truth)], None),
            ("slerp --method spline --rates body, 1e4 keys → 1e6", 0.25,
             [quatcli, "slerp", "--fps", "100", "--method", "spline", "--rates", "body", str(keys)], None,
             [py, str(tmp / "keys.py"), str(keys), "spline"], None),
            ("start-up: convert aa:0,0,1,90 --to euler", 0.40,
             [quatcli, "convert", "aa:0,0,1,90", "--to", "euler", "--format", "csv"], None, [py, "-c", ONE_LINER], None),
        ]
        print(f"median of {args.rounds} paired rounds; reader numpy = without the extra, "
              "auto = with it (pyarrow for big blocks)\n")
        print("| target | reader | quatcli | peak RSS | scipy script | peak RSS | ratio | target |")
        print("|---|---|---:|---:|---:|---:|---:|---:|")
        for label, target, ours, ours_in, theirs, theirs_in in cases:
            rounds = args.rounds * (5 if label.startswith("start-up") else 1)
            times: dict[str, list[tuple[float, float]]] = {r: [] for r in [*readers, "script"]}
            for _ in range(rounds):
                for reader in readers:
                    times[reader].append(run(with_reader(reader, ours), ours_in))
                times["script"].append(run(theirs, theirs_in))
            script_t = statistics.median(t for t, _ in times["script"])
            script_m = max(m for _, m in times["script"])
            for reader in readers:
                t = statistics.median(w for w, _ in times[reader])
                m = max(m for _, m in times[reader])
                print(f"| {label} | {reader} | {t:.2f} s | {m:.0f} MiB | {script_t:.2f} s | {script_m:.0f} MiB | "
                      f"{t / script_t:.2f} | ≤ {target:.2f} |")
            load.append(os.getloadavg()[0])
    finally:
        shutil.rmtree(tmp)
    print(f"\nload average (1 min) during the run: {min(load):.2f}–{max(load):.2f} on {os.cpu_count()} cores")


if __name__ == "__main__":
    main()
