"""``slerp --time-column IMAGE_ID --step N < images.txt`` (SPEC §18): a
COLMAP model's images resampled into a valid images.txt. COLMAP's poses are
world-to-camera (R, t): what moves smoothly is the camera, so each key's
centre C = −Rᵀt is interpolated (by --method's rule for numbers) with its
rotation (slerp is bi-invariant: the world-to-camera rotations' path is the
camera's, inverted), and the new image's t = −R·C. A sample at a key's time
is that key's two lines as read; a new image gets the next integer IMAGE_ID
after the largest key's, CAMERA_ID and NAME held from the latest key, and an
empty POINTS2D line. Comments are kept; "Number of images" counts again."""

from __future__ import annotations

import re
import sys

import numpy as np

from ..core.keyframes import Keyframes
from ..core.matrix import matrix_from_quat
from ..io.lines import BYTES_KEPT, BYTES_WRITTEN, is_data_line
from ..io.numbers import format_numbers
from .runtime import DataError

_COUNT = re.compile(r"^#\s*Number of images:\s*\d+(\s*,\s*mean observations per image:\s*[\d.eE+-]+)?\s*$")
NAMES = ["IMAGE_ID", "QW", "QX", "QY", "QZ", "TX", "TY", "TZ", "CAMERA_ID", "NAME"]


def read_images(text: str) -> tuple[list[str], list[tuple[int, list[str], str, str]]]:
    """The comment lines before the first image, and each image as (line
    number, its fields, its line as read, its POINTS2D line)."""
    lines = text.split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    comments, images, i = [], [], 0
    while i < len(lines) and not is_data_line(lines[i].rstrip("\r")):
        if lines[i].strip():
            comments.append(lines[i].rstrip("\r"))
        i += 1
    while i < len(lines):
        line = lines[i].rstrip("\r").lstrip("\ufeff")
        if not line.strip():
            i += 1
            continue
        fields = line.split(None, 9)
        if len(fields) < 10:
            raise DataError(f"line {i + 1}: an image line has IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, "
                            f"NAME, found {len(fields)} fields")
        points = lines[i + 1].rstrip("\r") if i + 1 < len(lines) else ""
        images.append((i + 1, fields, line, points))
        i += 2
    return comments, images


def time_index(column: str) -> int:
    """--time-column as an index into the image line's fields."""
    if column.isdigit() and 1 <= int(column) <= len(NAMES):
        return int(column) - 1
    upper = column.upper()
    if upper in NAMES[:8] + ["CAMERA_ID"]:
        return NAMES.index(upper)
    raise DataError(f"--time-column {column}: an images.txt column of numbers expected "
                    f"({', '.join(NAMES[:9])}, or 1–9)")


def resample_images(data: bytes, *, time_column: str, query: np.ndarray | None, step: float | None,
                    method: str, extrapolate: str, precision: int | None) -> None:
    """Write the resampled images.txt of ``data`` (images.txt bytes) to stdout."""
    comments, images = read_images(data.decode("utf-8", BYTES_KEPT))
    if not images:
        raise DataError("images.txt: no image lines")
    col = time_index(time_column)
    try:
        numbers = np.array([[float(v) for v in f[:8]] + [float(f[col]) if col != 9 else 0.0] for _, f, _, _ in images])
        ids = np.array([int(f[0]) for _, f, _, _ in images])
    except ValueError as exc:
        raise DataError(f"images.txt: an image line's IMAGE_ID, QW…TZ and --time-column must be numbers ({exc})") \
            from None
    order = np.argsort(numbers[:, 8], kind="stable")
    numbers, images = numbers[order], [images[i] for i in order]
    t = numbers[:, 8]
    if not np.isfinite(numbers).all():
        raise DataError("images.txt: an image line holds a number that is not finite")
    repeat = np.flatnonzero(np.diff(t) == 0)
    if len(repeat):
        a, b = images[repeat[0]][0], images[repeat[0] + 1][0]
        raise DataError(f"images.txt: lines {a} and {b} share the time {NAMES[col]} = {t[repeat[0]]:g}")
    q = numbers[:, 1:5]
    norms = np.linalg.norm(q, axis=1)
    if np.any(np.abs(norms - 1) > 1e-3):
        bad = int(np.flatnonzero(np.abs(norms - 1) > 1e-3)[0])
        raise DataError(f"line {images[bad][0]}: QW, QX, QY, QZ must be a unit quaternion, found norm {norms[bad]:.6g}")
    q = q / norms[:, None]
    R = matrix_from_quat(q)
    centres = -np.einsum("kji,kj->ki", R, numbers[:, 5:8])  # C = −Rᵀt
    if query is None:
        count = int(np.floor((t[-1] - t[0]) / step * (1 + 1e-12))) + 1
        query = t[0] + np.arange(count) * step
    outside = (query < t[0]) | (query > t[-1])
    if outside.any() and extrapolate != "hold":
        raise DataError(f"--at: time {query[outside][0]:g} is outside the images' {NAMES[col]} "
                        f"[{t[0]:g}, {t[-1]:g}] (--extrapolate hold holds the first and last)")
    # A key's own lines only at its own time (a time past the ends, held, is a new image: IDs stay unique).
    at_key = np.minimum(np.searchsorted(t, query), len(t) - 1)
    is_key = t[at_key] == query
    once = np.zeros(len(query), dtype=bool)
    once[np.unique(query, return_index=True)[1]] = True
    is_key &= once  # the same time asked twice: the key once, then a new image
    query = np.clip(query, t[0], t[-1])
    if len(t) == 1:
        q_new, c_new = np.repeat(q, len(query), axis=0), np.repeat(centres, len(query), axis=0)
    else:
        q_new, c_new = Keyframes(t, q, centres, method=method).sample(query)
    q_new = q_new * np.where(q_new[:, :1] < 0, -1.0, 1.0)  # COLMAP writes qw ≥ 0
    t_new = -np.einsum("kij,kj->ki", matrix_from_quat(q_new), c_new)  # t = −R·C
    held = np.clip(np.searchsorted(t, query, side="right") - 1, 0, len(t) - 1)
    pose_text = format_numbers(np.hstack([q_new, t_new]), precision)
    out, next_id, points = [], int(ids.max()) + 1, 0
    for k in range(len(query)):
        if is_key[k]:
            _, _, line, pts = images[at_key[k]]
            out += [line, pts]
            points += len(pts.split()) // 3
        else:
            _, fields, _, _ = images[held[k]]
            out += [" ".join([str(next_id), *pose_text[k], fields[8], fields[9]]), ""]
            next_id += 1
    mean = points / len(query)
    head = [(f"# Number of images: {len(query)}" + (f", mean observations per image: {mean:.15g}"
                                                    if _COUNT.match(c).group(1) else "")) if _COUNT.match(c) else c
            for c in comments]
    if not comments:
        head = ["# Image list with two lines of data per image:",
                "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME",
                "#   POINTS2D[] as (X, Y, POINT3D_ID)"]
    sys.stdout.buffer.write(("\n".join(head + out) + "\n").encode("utf-8", BYTES_WRITTEN))
    sys.stdout.flush()
