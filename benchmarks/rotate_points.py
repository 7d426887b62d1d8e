"""One rotation applied to a point cloud: quatcli.rotate_points against
scipy's Rotation.apply, time and extra peak memory, at 1e6 and 1e7 points.

Each measurement runs in its own process (peak RSS is per process), the two
libraries alternating, median of the rounds: the first call (which pays the
page faults of a fresh result) and the best of five warm calls. Target
(SPEC §7, issue 14): at least scipy's speed; extra memory no more than the
result itself.

    python benchmarks/rotate_points.py [ROUNDS]
"""

from __future__ import annotations

import json
import statistics
import subprocess
import sys

CHILD = r"""
import json, resource, sys, time
import numpy as np
n, which = int(sys.argv[1]), sys.argv[2]
points = np.random.default_rng(0).normal(size=(n, 3))
q = np.array([0.8, 0.2, -0.4, 0.4]); q /= np.linalg.norm(q)
if which == "quatcli":
    import quatcli
    apply = lambda: quatcli.rotate_points(q, points)
else:
    from scipy.spatial.transform import Rotation
    r = Rotation.from_quat(q, scalar_first=True)
    apply = lambda: r.apply(points)
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
start = time.perf_counter(); out = apply(); first = time.perf_counter() - start
extra = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before
warm = []
for _ in range(5):
    del out
    start = time.perf_counter(); out = apply(); warm.append(time.perf_counter() - start)
print(json.dumps({"first": first, "warm": min(warm), "extra_mib": extra / 1024, "result_mib": out.nbytes / 2**20}))
"""


def measure(n: int, which: str) -> dict:
    out = subprocess.run([sys.executable, "-c", CHILD, str(n), which], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def main() -> None:
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    print("| points | call | quatcli | scipy apply | scipy / quatcli |")
    print("|---:|---|---:|---:|---:|")
    memory = []
    for n in (10**6, 10**7):
        runs = {"quatcli": [], "scipy": []}
        for _ in range(rounds):
            for which in runs:
                runs[which].append(measure(n, which))
        for call in ("first", "warm"):
            wall = {w: statistics.median(r[call] for r in rs) for w, rs in runs.items()}
            print(f"| {n:.0e} | {call} | {wall['quatcli'] * 1e3:.1f} ms | {wall['scipy'] * 1e3:.1f} ms | "
                  f"{wall['scipy'] / wall['quatcli']:.2f}× |")
        extra = {w: statistics.median(r["extra_mib"] for r in rs) for w, rs in runs.items()}
        memory.append(f"| {n:.0e} | {extra['quatcli']:.0f} MiB | {extra['scipy']:.0f} MiB | "
                      f"{runs['quatcli'][0]['result_mib']:.0f} MiB |")
    print("\n| points | quatcli extra peak | scipy extra peak | the result itself |\n|---:|---:|---:|---:|")
    print("\n".join(memory))


if __name__ == "__main__":
    main()
