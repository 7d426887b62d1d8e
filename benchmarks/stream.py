"""Streams: quatcli against the plain scipy script a user would write, on
1e6 seeded random quaternions (header w,x,y,z, 17 significant digits).

Paired whole-process runs, medians of several rounds; peak RSS of each
process (wait4); memory flatness over 1e5, 1e6 (and with --large, 1e7)
rows; rows/s of euler, rotate and slerp --fps.

    python benchmarks/stream.py [--rounds N] [--large]
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from common import run  # noqa: E402  (benchmarks run as scripts from this folder)

#: The same job on rows that are records (SPEC §11): a time and a position
#: beside the rotation, which the script must carry through itself.
SCIPY_RECORDS = """
import sys
import numpy as np
from scipy.spatial.transform import Rotation
rows = np.loadtxt(sys.stdin, delimiter=",", skiprows=1)
e = Rotation.from_quat(rows[:, 4:8], scalar_first=True).as_euler("ZYX", degrees=True)
np.savetxt(sys.stdout, np.column_stack((rows[:, :4], e)), fmt="%.10g", delimiter=",")
"""

SCIPY_SCRIPT = """
import sys
import numpy as np
from scipy.spatial.transform import Rotation
q = np.loadtxt(sys.stdin, delimiter=",", skiprows=1)
e = Rotation.from_quat(q, scalar_first=True).as_euler("ZYX", degrees=True)
np.savetxt(sys.stdout, e, fmt="%.10g", delimiter=",")
"""


def write_quats(path: Path, n: int, seed: int = 0) -> None:
    rng = np.random.default_rng(seed)
    with open(path, "w") as f:
        f.write("w,x,y,z\n")
        for start in range(0, n, 500_000):
            q = rng.normal(size=(min(500_000, n - start), 4))
            q /= np.linalg.norm(q, axis=1, keepdims=True)
            np.savetxt(f, q, fmt="%.17g", delimiter=",")


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--large", action="store_true", help="also 1e7 rows for the memory check (820 MB file)")
    args = parser.parse_args()
    quatcli = shutil.which("quatcli") or sys.exit("quatcli is not on PATH: pip install . first")
    tmp = Path(tempfile.mkdtemp(prefix="quatcli-bench-"))
    try:
        script = tmp / "scipy_script.py"
        script.write_text(SCIPY_SCRIPT)
        big = tmp / "q1e6.csv"
        write_quats(big, 1_000_000)
        ours_cmd = [quatcli, "convert", "--to", "euler"]
        theirs_cmd = [sys.executable, str(script)]
        ours, theirs = [], []
        for _ in range(args.rounds):
            ours.append(run(ours_cmd, big))
            theirs.append(run(theirs_cmd, big))
        t_ours = statistics.median(t for t, _ in ours)
        t_theirs = statistics.median(t for t, _ in theirs)
        print(f"1e6 rows, median of {args.rounds} paired rounds\n")
        print("| command | wall | peak RSS |")
        print("|---|---:|---:|")
        print(f"| `quatcli convert --to euler` | {t_ours:.2f} s | {max(m for _, m in ours):.0f} MiB |")
        print(f"| scipy script (loadtxt → as_euler → savetxt) | {t_theirs:.2f} s | {max(m for _, m in theirs):.0f} MiB |")
        print(f"\nquatcli / scipy = {t_ours / t_theirs:.2f} (target ≤ 0.30); "
              f"{1e6 / t_ours:,.0f} rows/s")

        sizes = [100_000, 1_000_000] + ([10_000_000] if args.large else [])
        print("\n| rows | quatcli peak RSS | wall |")
        print("|---:|---:|---:|")
        for n in sizes:
            path = big if n == 1_000_000 else tmp / f"q{n}.csv"
            if n != 1_000_000:
                write_quats(path, n, seed=1)
            t, rss = run(ours_cmd, path)
            print(f"| {n:,} | {rss:.0f} MiB | {t:.2f} s |")
            if path != big:
                path.unlink()

        points = tmp / "points.csv"
        rng = np.random.default_rng(2)
        with open(points, "w") as f:
            f.write("x,y,z\n")
            np.savetxt(f, rng.normal(size=(1_000_000, 3)) * 10, fmt="%.17g", delimiter=",")
        keys = tmp / "keys.csv"
        with open(keys, "w") as f:
            f.write("t,qw,qx,qy,qz\n")
            q = rng.normal(size=(10_000, 4))
            q /= np.linalg.norm(q, axis=1, keepdims=True)
            np.savetxt(f, np.column_stack((np.arange(10_000) * 0.1, q)), fmt="%.17g", delimiter=",")
        print("\n| command | input rows | output rows | wall | rows/s |")
        print("|---|---:|---:|---:|---:|")
        for label, argv, path, rows_in, rows_out in [
            ("`quatcli euler --quiet`", [quatcli, "euler", "--quiet"], big, 1_000_000, 1_000_000),
            ("`quatcli rotate e:ZYX:30,20,10`", [quatcli, "rotate", "e:ZYX:30,20,10"], points, 1_000_000, 1_000_000),
            ("`quatcli slerp --fps 100`", [quatcli, "slerp", "--fps", "100"], keys, 10_000, 99_991),
        ]:
            t = statistics.median(run(argv, path)[0] for _ in range(args.rounds))
            print(f"| {label} | {rows_in:,} | {rows_out:,} | {t:.2f} s | {rows_out / t:,.0f} |")
        input_formats(quatcli, big, tmp, args.rounds)
        records(quatcli, tmp, args.rounds)
    finally:
        shutil.rmtree(tmp)


def records(quatcli: str, tmp: Path, rounds: int) -> None:
    """Rows with a time and a position beside the rotation (TUM-like, with
    a header ``time,tx,ty,tz,qw,qx,qy,qz``): the other columns pass through
    on the byte path, against the script that carries them itself."""
    rng = np.random.default_rng(3)
    path, script = tmp / "records.csv", tmp / "scipy_records.py"
    script.write_text(SCIPY_RECORDS)
    with open(path, "w") as f:
        f.write("time,tx,ty,tz,qw,qx,qy,qz\n")
        for start in range(0, 1_000_000, 500_000):
            q = rng.normal(size=(500_000, 4))
            q /= np.linalg.norm(q, axis=1, keepdims=True)
            t = 1305031102.175304 + 0.01 * np.arange(start, start + 500_000)
            np.savetxt(f, np.column_stack((t, rng.normal(size=(500_000, 3)), q)),
                       fmt=["%.6f", "%.4f", "%.4f", "%.4f", "%.17g", "%.17g", "%.17g", "%.17g"], delimiter=",")
    del q, t  # a forked child counts the parent's pages until it execs: keep them out of its peak
    ours, theirs = [], []
    for _ in range(rounds):
        ours.append(run([quatcli, "convert", "--to", "euler"], path))
        theirs.append(run([sys.executable, str(script)], path))
    t_ours, t_theirs = (statistics.median(t for t, _ in runs) for runs in (ours, theirs))
    print("\n1e6 records time,tx,ty,tz,qw,qx,qy,qz through `convert --to euler`\n")
    print("| command | wall | peak RSS |")
    print("|---|---:|---:|")
    print(f"| `quatcli convert --to euler` | {t_ours:.2f} s | {max(m for _, m in ours):.0f} MiB |")
    print(f"| scipy script (loadtxt → as_euler → savetxt) | {t_theirs:.2f} s | {max(m for _, m in theirs):.0f} MiB |")
    print(f"\nquatcli / scipy = {t_ours / t_theirs:.2f} (target ≤ 0.30)")


def input_formats(quatcli: str, big: Path, tmp: Path, rounds: int) -> None:
    """The same 1e6 rotations as plain CSV on stdin, as a file argument, as
    spreadsheet-style quoted CSV (a quoted label holding the delimiter, and
    quoted numbers), and as JSON lines, through `quatcli convert --to euler`."""
    q = np.loadtxt(big, delimiter=",", skiprows=1)
    quoted, jsonl = tmp / "quoted.csv", tmp / "q.jsonl"
    with open(quoted, "w") as f:
        f.write('"label","qw","qx","qy","qz"\n')
        f.writelines(f'"row {i}, a",{w!r},{x!r},"{y!r}",{z!r}\n' for i, (w, x, y, z) in enumerate(q.tolist()))
    with open(jsonl, "w") as f:
        f.writelines(f'{{"label": "row {i}", "quat": [{w!r}, {x!r}, {y!r}, {z!r}]}}\n'
                     for i, (w, x, y, z) in enumerate(q.tolist()))
    del q  # a forked child counts the parent's pages until it execs: keep them out of its peak
    cmd = [quatcli, "convert", "--to", "euler", "--quiet"]
    cases = [("plain CSV on stdin", cmd, big), ("the same file as an argument", [*cmd, str(big)], None),
             ("quoted CSV (spreadsheet export)", cmd, quoted), ("JSON lines", cmd, jsonl)]
    times: dict[str, list[tuple[float, float]]] = {label: [] for label, _, _ in cases}
    for _ in range(rounds):
        for label, argv, stdin in cases:
            times[label].append(run(argv, stdin))
    print("\n1e6 rows through `quatcli convert --to euler`, by input format\n")
    print("| input | wall | rows/s | peak RSS |")
    print("|---|---:|---:|---:|")
    for label, runs in times.items():
        t = statistics.median(r[0] for r in runs)
        print(f"| {label} | {t:.2f} s | {1e6 / t:,.0f} | {max(r[1] for r in runs):.0f} MiB |")


if __name__ == "__main__":
    main()
