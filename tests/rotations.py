"""Rotations for tests and benchmarks: random, adversarial, and a
sign-insensitive comparison."""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

from quatcli import SEQUENCES, distance, quat_from_axis_angle, quat_from_euler

AXES = np.array(
    [[1, 0, 0], [0, 1, 0], [0, 0, 1], [-1, 0, 0], [0, -1, 0], [0, 0, -1], [1, 1, 0], [1, -1, 0], [1, 1, 1]],
    dtype=float,
)


def random_quats(n: int, seed: int = 0) -> np.ndarray:
    """n unit quaternions uniform on SO(3) (normal 4-vectors, normalised)."""
    q = np.random.default_rng(seed).normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def adversarial_quats() -> np.ndarray:
    """Identity, 1e-9 rad, near and at 180° about each axis and about
    (1,1,0)/√2, axis-aligned quarter turns, and gimbal lock ± 1e-7 rad for
    every one of the 24 Euler conventions."""
    rows = [np.array([[1.0, 0, 0, 0]])]
    for angle_rad in (1e-9, -1e-9, 1e-7, np.pi / 2, np.pi - 1e-9, np.pi, np.pi + 1e-9):
        rows.append(quat_from_axis_angle(AXES, np.full(len(AXES), angle_rad), degrees=False))
    for seq in SEQUENCES:
        lock = 0.0 if seq[0] == seq[2] else np.pi / 2
        for middle in (lock, lock - 1e-7, lock + 1e-7, lock + np.pi, -lock, -lock + 1e-7):
            rows.append(quat_from_euler([[0.3, middle, -1.1], [2.0, middle, 2.0]], seq=seq, degrees=False))
    q = np.concatenate(rows)
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def assert_same_rotation(p, q, atol: float = 1e-12) -> None:
    """p and q are the same rotations (q or −q) to within ``atol`` radians."""
    d = np.atleast_1d(distance(np.asarray(p, float), np.asarray(q, float), degrees=False))
    worst = int(np.argmax(d))
    assert d[worst] <= atol, f"rotations differ by {d[worst]:.3g} rad at row {worst}: {p!r} vs {q!r}"


@st.composite
def unit_quats(draw) -> np.ndarray:
    """Hypothesis: random unit quaternions plus the adversarial kinds above
    (near identity, near 180°, near gimbal lock, axis-aligned)."""
    kind = draw(st.sampled_from(["random", "tiny", "half_turn", "gimbal", "axis"]))
    if kind == "random":
        v = np.array(draw(st.lists(st.floats(-1, 1), min_size=4, max_size=4)))
        if np.linalg.norm(v) < 1e-3:
            v = np.array([1.0, 0, 0, 0])
        return v / np.linalg.norm(v)
    axis = AXES[draw(st.integers(0, len(AXES) - 1))]
    if kind == "tiny":
        return quat_from_axis_angle(axis, draw(st.floats(-1e-6, 1e-6)), degrees=False)
    if kind == "half_turn":
        return quat_from_axis_angle(axis, np.pi + draw(st.floats(-1e-6, 1e-6)), degrees=False)
    if kind == "axis":
        return quat_from_axis_angle(axis, draw(st.sampled_from([90.0, -90.0, 180.0, 270.0])))
    seq = draw(st.sampled_from(SEQUENCES))
    lock = 0.0 if seq[0] == seq[2] else 90.0
    middle = draw(st.sampled_from([lock, -lock, lock + 180.0])) + draw(st.floats(-1e-5, 1e-5))
    outer = draw(st.lists(st.floats(-180, 180), min_size=2, max_size=2))
    return quat_from_euler([outer[0], middle, outer[1]], seq=seq)
