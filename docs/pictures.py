"""Regenerates the README's pictures from the shipped examples, with the
command itself: ``python docs/pictures.py`` (needs ``pip install '.[plot]'``)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def quatcli(*args: str, stdin: bytes | None = None) -> bytes:
    done = subprocess.run([sys.executable, "-m", "quatcli", *args], input=stdin, capture_output=True, check=True,
                          cwd=ROOT)
    return done.stdout


def main() -> None:
    # A camera move through its keys, resampled as a spline at 30 fps: the Euler angles it turns through.
    keys = (ROOT / "examples" / "camera_path.csv").read_bytes()
    samples = quatcli("slerp", "--fps", "30", "--method", "spline", "--quiet", stdin=keys)
    quatcli("plot", "--width", "900", "--title", "examples/camera_path.csv, a spline at 30 fps",
            "-o", "docs/camera_path_euler.png", stdin=samples)
    quatcli("plot", "--triads", "--every", "6", "--width", "700", "--title", "examples/camera_path.csv",
            "-o", "docs/camera_path_triads.png", stdin=samples)


if __name__ == "__main__":
    main()
