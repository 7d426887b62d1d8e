"""Two streams (SPEC §17): --where on 1e6 tf rows, and compose --after-file
joining a 1e6-row stream with a 1e6-row FILE by time, interpolation and key.
Prints wall time and peak RSS (GNU time's %M) of each command.

    python benchmarks/two_streams.py [ROWS]
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile

import numpy as np


def write(path: str, n: int, offset_ns: int, seed: int, shuffled: bool) -> None:
    rng = np.random.default_rng(seed)
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1)[:, None]
    t = rng.normal(size=(n, 3))
    stamps = 1_700_000_000_000_000_000 + offset_ns + np.arange(n, dtype=np.int64) * 10_000_000
    names = rng.permutation(n) if shuffled else np.arange(n)
    frames = ["odom,base_link", "map,odom"]
    with open(path, "w") as f:
        f.write("time,NAME,frame_id,child_frame_id,x,y,z,qx,qy,qz,qw\n")
        f.write("".join(f"{stamps[i]},img{names[i]:07d}.jpg,{frames[i % 2]},{t[i, 0]:.6f},{t[i, 1]:.6f},"
                        f"{t[i, 2]:.6f},{q[i, 0]:.9f},{q[i, 1]:.9f},{q[i, 2]:.9f},{q[i, 3]:.9f}\n" for i in range(n)))


def measure(args: list[str], stdin: str) -> str:
    with open(stdin, "rb") as source:
        done = subprocess.run(["/usr/bin/time", "-f", "%e s, %M KB", sys.executable, "-m", "quatcli", *args],
                              stdin=source, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    return done.stderr.strip().splitlines()[-1]


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 1_000_000
    with tempfile.TemporaryDirectory() as tmp:
        stream, table = os.path.join(tmp, "stream.csv"), os.path.join(tmp, "file.csv")
        write(stream, n, 3_000_000, 1, False)
        write(table, n, 0, 2, True)
        runs = {
            "convert": ["convert", "--convention", "ros"],
            "convert --where child_frame_id=base_link": ["convert", "--convention", "ros", "--where",
                                                         "child_frame_id=base_link"],
            "compose --after pose:…": ["compose", "--after", "pose:1,2,3,0,0,0,1", "--convention", "ros"],
            "compose --after-file --match-time 5ms": ["compose", "--after-file", table, "--match-time", "5ms",
                                                      "--convention", "ros"],
            "compose --after-file --interpolate": ["compose", "--after-file", table, "--interpolate",
                                                   "--extrapolate", "hold", "--convention", "ros"],
            "compose --after-file --match-key NAME": ["compose", "--after-file", table, "--match-key", "NAME",
                                                      "--convention", "ros"],
        }
        for label, args in runs.items():
            print(f"{label:45s} {measure(args, stream)}")


if __name__ == "__main__":
    main()
