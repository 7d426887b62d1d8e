"""Whole-process start-up: a quatcli one-liner against the same conversion
as a scipy one-liner and against bare `import numpy, click`.

Rounds alternate the three commands; medians are compared.
Targets: quatcli ≤ 0.4× the scipy one-liner and ≤ 1.25× numpy+click.

    python benchmarks/startup.py [ROUNDS]
"""

from __future__ import annotations

import os
import shutil
import statistics
import subprocess
import sys
import time


def main() -> None:
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 21
    quatcli = shutil.which("quatcli") or sys.exit("quatcli is not on PATH: pip install . first")
    commands = {
        "quatcli convert aa:0,0,1,90 --to euler --format csv":
            [quatcli, "convert", "aa:0,0,1,90", "--to", "euler", "--format", "csv"],
        "scipy one-liner": [sys.executable, "-c",
                            "from scipy.spatial.transform import Rotation as R; "
                            "print(*R.from_rotvec([0, 0, 90], degrees=True).as_euler('ZYX', degrees=True), sep=',')"],
        "python -c 'import numpy, click'": [sys.executable, "-c", "import numpy, click"],
    }
    # As after a normal `pip install`, byte-compiled modules are used: a
    # PYTHONDONTWRITEBYTECODE environment would recompile quatcli each run.
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    times: dict[str, list[float]] = {name: [] for name in commands}
    for _ in range(rounds + 1):
        for name, argv in commands.items():
            start = time.perf_counter()
            subprocess.run(argv, check=True, stdout=subprocess.DEVNULL, env=env)
            times[name].append(time.perf_counter() - start)
    med = {name: statistics.median(t[1:]) for name, t in times.items()}  # the first round warms caches
    ours, scipy_t, base = med.values()
    print(f"median of {rounds} rounds\n")
    print("| command | median |")
    print("|---|---:|")
    for name, value in med.items():
        print(f"| `{name}` | {value * 1e3:.0f} ms |")
    print(f"\nquatcli / scipy one-liner = {ours / scipy_t:.2f} (target ≤ 0.4); "
          f"quatcli / numpy+click = {ours / base:.2f} (target ≤ 1.25)")


if __name__ == "__main__":
    main()
