"""Regenerates the README's pictures: the shipped examples drawn by the
command itself, and the axes and Euler orders drawn with quatcli's core:
``python docs/pictures.py`` (needs ``pip install '.[plot]'``), the lecture's
too (examples/lecture/)."""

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

    euler_orders(ROOT / "docs" / "euler_orders.png")
    lecture()


def lecture() -> None:
    """The lecture's pictures (README, "Teaching with quatcli"): the lecture's
    keys sampled by slerp and by Euler-angle interpolation, drawn as the
    path of the camera's x axis on the sphere and as angular speed."""
    import tempfile

    keys = (ROOT / "examples" / "lecture" / "keys.csv").read_bytes()
    with tempfile.TemporaryDirectory() as folder:
        paths = []
        for method in ("slerp", "euler", "nlerp"):
            path = Path(folder) / f"{method}.csv"
            path.write_bytes(quatcli("slerp", "--fps", "30", "--method", method, "--quiet", stdin=keys))
            paths.append(str(path))
        quatcli("plot", "--to", "path", "--label", "slerp,euler", "--width", "700",
                "--title", "examples/lecture/keys.csv at 30 fps", "-o", "docs/lecture_path.png", *paths[:2])
        quatcli("plot", "--to", "speed", "--label", "slerp,euler,nlerp", "--width", "900",
                "--title", "examples/lecture/keys.csv at 30 fps: angular speed", "-o", "docs/lecture_speed.png",
                *paths)


def euler_orders(path: Path) -> None:
    """quatcli's axes (right-handed, a positive turn takes x towards y about
    z), and one rotation reached two ways: intrinsic ZYX 30, 40, 50 turns
    about the body's new axes, extrinsic xyz 50, 40, 30 about the fixed
    world axes, in the reverse order; both end in the same frame."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    import quatcli

    colors = {"x": "tab:red", "y": "tab:green", "z": "tab:blue"}
    steps = {
        "intrinsic ZYX 30, 40, 50: about the body's new axes": [("Z", 30), ("Y", 40), ("X", 50)],
        "extrinsic xyz 50, 40, 30: about the fixed world axes": [("x", 50), ("y", 40), ("z", 30)],
    }
    fig = plt.figure(figsize=(12, 7))
    for row, (title, turns) in enumerate(steps.items()):
        q = quatcli.identity()
        for col in range(4):
            ax = fig.add_subplot(2, 4, row * 4 + col + 1, projection="3d")
            label = "start: world = body"
            about = None
            if col:
                letter, degrees = turns[col - 1]
                turn = quatcli.quat_from_axis_angle(np.eye(3)["xyz".index(letter.lower())], degrees)
                body = letter.isupper()
                about = quatcli.rotate_points(q, np.eye(3)["xyz".index(letter.lower())]) if body else \
                    np.eye(3)["xyz".index(letter)]
                q = quatcli.multiply(q, turn) if body else quatcli.multiply(turn, q)
                label = f"{degrees}° about {'body' if body else 'world'} {letter.lower()}{chr(0x2032) * (col - 1) if body else ''}"
            frame = quatcli.matrix_from_quat(q)
            for i, name in enumerate("xyz"):
                ax.plot([0, 1.3 * np.eye(3)[i][0]], [0, 1.3 * np.eye(3)[i][1]], [0, 1.3 * np.eye(3)[i][2]],
                        color="0.75", linestyle="--", linewidth=1)
                tip = frame[:, i]
                ax.quiver(0, 0, 0, *tip, color=colors[name], linewidth=2.2, arrow_length_ratio=0.15)
                ax.text(*(1.15 * tip), name, color=colors[name], fontsize=11, weight="bold")
            if about is not None:
                ax.quiver(0, 0, 0, *(1.6 * about), color="black", linewidth=1, arrow_length_ratio=0.08)
            ax.set_xlim(-1, 1), ax.set_ylim(-1, 1), ax.set_zlim(-1, 1)
            ax.set_box_aspect((1, 1, 1))
            ax.view_init(elev=22, azim=35)
            ax.set_axis_off()
            ax.set_title(label, fontsize=10)
        fig.text(0.02, 0.955 - row * 0.455, title, fontsize=12, weight="bold")
    fig.text(0.02, 0.03, "Right-handed axes (dashed: the world's), active rotations: a positive turn about z takes x "
             "towards y. The black arrow is the axis of each turn.\nBoth rows end in the same frame: intrinsic "
             "ZYX (yaw, pitch, roll) is extrinsic xyz with the angles in reverse order.", fontsize=10)
    fig.subplots_adjust(left=0, right=1, top=0.9, bottom=0.1, wspace=0, hspace=0.3)
    fig.savefig(path, dpi=80)


if __name__ == "__main__":
    main()
