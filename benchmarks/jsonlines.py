"""JSON lines in, JSON lines out (SPEC §4, §18): 1e6 ROS-style records
``{"t", "frame", "orientation": {x, y, z, w}}`` and 1e6 records with
quatcli's own ``quat`` key, through ``quatcli convert --to euler`` and
``--to quat``, paired in one run with the Python script a user would write
(json.loads a line, scipy's as_euler on the block, json.dumps a line).
quatcli's row-by-row JSON path (every object flattened to CSV text and
parsed again, each output row nested and dumped: the reference the
differential test holds the fast path to) is timed too, in the same run.

    python benchmarks/jsonlines.py [--rounds N] [--rows N]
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

#: The user's script: the same records out, each orientation replaced by its
#: Euler angles (ZYX, degrees), as quatcli writes them.
SCIPY_SCRIPT = """
import json
import sys
import numpy as np
from scipy.spatial.transform import Rotation
rows = [json.loads(line) for line in sys.stdin]
q = np.array([[r["orientation"][k] for k in "xyzw"] for r in rows])
e = Rotation.from_quat(q).as_euler("ZYX", degrees=True).round(9).tolist()
for r, angles in zip(rows, e):
    r["orientation"] = {"euler": {"seq": "ZYX", "angles": angles}}
    sys.stdout.write(json.dumps(r) + "\\n")
"""

#: quatcli with its JSON fast paths off: the row-by-row reference.
ROW_BY_ROW = """
import sys
import quatcli.io.formats.jsonrows as rows, quatcli.io.formats.jsontemplate as template
rows.FAST = template.FAST = False
from quatcli.launcher import main
sys.argv = ["quatcli", *sys.argv[1:]]
main()
"""


def write_records(path: Path, n: int, own: bool, seed: int = 0) -> None:
    rng = np.random.default_rng(seed)
    with open(path, "w") as f:
        for start in range(0, n, 200_000):
            q = rng.normal(size=(min(200_000, n - start), 4))
            q /= np.linalg.norm(q, axis=1, keepdims=True)
            if own:
                f.writelines(f'{{"label": "row {start + i}", "quat": [{w!r}, {x!r}, {y!r}, {z!r}]}}\n'
                             for i, (w, x, y, z) in enumerate(q.tolist()))
            else:
                f.writelines(f'{{"t": {(start + i) * 0.01!r}, "frame": "imu", "orientation": '
                             f'{{"x": {x!r}, "y": {y!r}, "z": {z!r}, "w": {w!r}}}}}\n'
                             for i, (w, x, y, z) in enumerate(q.tolist()))


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--rows", type=int, default=1_000_000)
    parser.add_argument("--no-reference", action="store_true", help="skip the row-by-row path (slow)")
    args = parser.parse_args()
    quatcli = shutil.which("quatcli") or "quatcli"
    tmp = Path(tempfile.mkdtemp())
    try:
        ros, own = tmp / "ros.jsonl", tmp / "own.jsonl"
        write_records(ros, args.rows, own=False)
        write_records(own, args.rows, own=True)
        script, reference = tmp / "scipy_json.py", tmp / "row_by_row.py"
        script.write_text(SCIPY_SCRIPT)
        reference.write_text(ROW_BY_ROW)
        cases = [("ROS records, `convert --to euler`", [quatcli, "convert", "--to", "euler", "--quiet"], ros),
                 ("ROS records, `convert --to quat`", [quatcli, "convert", "--to", "quat", "--quiet"], ros),
                 ("`quat` records, `convert --to euler`", [quatcli, "convert", "--to", "euler", "--quiet"], own),
                 ("`quat` records, `convert --to quat`", [quatcli, "convert", "--to", "quat", "--quiet"], own),
                 ("json + scipy script (ROS records → euler)", [sys.executable, str(script)], ros)]
        if not args.no_reference:
            cases.append(("row-by-row path (ROS records → euler)",
                          [sys.executable, str(reference), "convert", "--to", "euler", "--quiet"], ros))
        times: dict[str, list[tuple[float, float]]] = {label: [] for label, _, _ in cases}
        for _ in range(args.rounds):
            for label, argv, path in cases:
                times[label].append(run(argv, path))
        print(f"\n{args.rows:,} JSON lines in, JSON lines out (medians of {args.rounds} paired rounds)\n")
        print("| command | wall | peak RSS |")
        print("|---|---:|---:|")
        for label, runs in times.items():
            print(f"| {label} | {statistics.median(t for t, _ in runs):.2f} s | {max(m for _, m in runs):.0f} MiB |")
        ours = statistics.median(t for t, _ in times[cases[0][0]])
        theirs = statistics.median(t for t, _ in times[cases[4][0]])
        print(f"\nquatcli / json+scipy script = {ours / theirs:.2f}")
    finally:
        shutil.rmtree(tmp)


if __name__ == "__main__":
    main()
