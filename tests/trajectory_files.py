"""Trajectory files of the shapes evo's users have (TUM, KITTI, EuRoC),
made here from a seed so that no GPL file is copied: a reference sampled
densely with jittered stamps (as a motion-capture ground truth) and an
estimate at another rate, late, noisy and drifting (as a SLAM run).

``tests/oracles/evo_figures.py`` runs evo on these very files; the figures
it printed are stored in ``test_evaluation.py`` with the evo version.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np


def _motion(t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Positions and unit quaternions (w, x, y, z) of a smooth hand-held
    motion: turning through all of yaw, some pitch and roll."""
    yaw, pitch, roll = 1.3 * t, 0.4 * np.sin(0.7 * t), 0.3 * np.cos(1.1 * t)
    cy, sy, cp, sp, cr, sr = (np.cos(yaw / 2), np.sin(yaw / 2), np.cos(pitch / 2), np.sin(pitch / 2),
                              np.cos(roll / 2), np.sin(roll / 2))
    q = np.column_stack((cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
                         cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy))
    p = np.column_stack((np.cos(0.3 * t), np.sin(0.3 * t), 0.1 * t))
    return p, q


def _noisy(q: np.ndarray, rng: np.random.Generator, scale: float) -> np.ndarray:
    """Each quaternion turned by a small random rotation (radians ~ scale)."""
    v = rng.normal(size=(len(q), 3)) * scale
    angle = np.linalg.norm(v, axis=1, keepdims=True)
    dq = np.hstack((np.cos(angle / 2), np.sinc(angle / (2 * np.pi)) / 2 * v))
    w1, v1 = q[:, :1], q[:, 1:]
    w2, v2 = dq[:, :1], dq[:, 1:]
    out = np.hstack((w1 * w2 - np.sum(v1 * v2, axis=1, keepdims=True), w1 * v2 + w2 * v1 + np.cross(v1, v2)))
    return out * np.where(out[:, :1] < 0, -1, 1)  # either sign is the same rotation; keep w ≥ 0 like most logs


def stamps(rng: np.random.Generator, start: float, rate: float, seconds: float, jitter: float) -> np.ndarray:
    t = start + np.arange(0, seconds, 1 / rate)
    return t + rng.uniform(-jitter, jitter, len(t))


def write_tum(path: Path, t: np.ndarray, p: np.ndarray, q: np.ndarray, decimals: int, header: str | None) -> None:
    """t tx ty tz qx qy qz qw, space-separated (the TUM RGB-D benchmark's)."""
    rows = np.column_stack((t, p, q[:, 1:], q[:, :1]))
    text = "".join(f"{r[0]:.6f} " + " ".join(f"{v:.{decimals}f}" for v in r[1:]) + "\n" for r in rows)
    path.write_text((header + "\n" if header else "") + text)


def tum_pair(directory: Path, *, seed: int = 7) -> tuple[Path, Path]:
    """groundtruth.txt (100 Hz, 4 decimals, TUM's comment lines) and
    estimate.txt (30 Hz from 0.5 s late to 1 s before the end, no header)."""
    rng = np.random.default_rng(seed)
    t_ref = stamps(rng, 1305031102.175304, 100.0, 12.0, 0.002)
    p, q = _motion(t_ref - t_ref[0])
    reference = directory / "groundtruth.txt"
    write_tum(reference, t_ref, p, q, 4, "# ground truth trajectory\n# file: 'synthetic.bag'\n"
                                         "# timestamp tx ty tz qx qy qz qw")
    t_est = stamps(rng, t_ref[0] + 0.5, 30.0, 10.5, 0.001)
    p_est, q_est = _motion(t_est - t_ref[0] + 0.003)  # the estimate's clock runs 3 ms late
    drift = np.column_stack((np.cos(0.01 * (t_est - t_est[0]) / 2), np.zeros((len(t_est), 2)),
                             np.sin(0.01 * (t_est - t_est[0]) / 2)))  # yaw drift 0.01 rad/s
    q_est = _noisy(_hamilton(drift, q_est), rng, 0.01)
    estimate = directory / "estimate.txt"
    write_tum(estimate, t_est, p_est + rng.normal(size=p_est.shape) * 0.01, q_est, 6, None)
    return reference, estimate


def _hamilton(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    w1, v1, w2, v2 = a[:, :1], a[:, 1:], b[:, :1], b[:, 1:]
    return np.hstack((w1 * w2 - np.sum(v1 * v2, axis=1, keepdims=True), w1 * v2 + w2 * v1 + np.cross(v1, v2)))


def _matrices(q: np.ndarray) -> np.ndarray:
    w, x, y, z = q.T
    return np.stack((1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
                     2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
                     2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)), axis=1).reshape(-1, 3, 3)


def write_kitti(path: Path, p: np.ndarray, q: np.ndarray) -> None:
    """12 numbers a row, [R|t] row by row, printed as float32 in C's %e
    (KITTI's devkit writes them so): the matrices are a few ulps of float32
    off orthonormal."""
    m = np.concatenate((_matrices(q), p[:, :, None]), axis=2).reshape(-1, 12).astype(np.float32)
    path.write_text("".join(" ".join(f"{v:e}" for v in row) + "\n" for row in m))


def kitti_pair(directory: Path, *, seed: int = 8) -> tuple[Path, Path]:
    """00.txt (the reference) and 00_est.txt, 400 poses each, row by row."""
    rng = np.random.default_rng(seed)
    t = np.arange(400) * 0.1
    p, q = _motion(t)
    reference, estimate = directory / "00.txt", directory / "00_est.txt"
    write_kitti(reference, p * 10, q)
    write_kitti(estimate, p * 10 + rng.normal(size=p.shape) * 0.05, _noisy(q, rng, 0.02))
    return reference, estimate


def euroc_pair(directory: Path, *, seed: int = 9) -> tuple[Path, Path]:
    """data.csv (EuRoC's ground truth: ns stamps, p, q w-first and the
    velocity and biases after, 200 Hz) and a TUM estimate in seconds at 20
    Hz: matched in seconds whatever the units."""
    rng = np.random.default_rng(seed)
    t_ns = 1403715523912143104 + np.arange(0, 8 * 10 ** 9, 5 * 10 ** 6, dtype=np.int64) \
        + rng.integers(-20_000, 20_000, 1600)
    seconds = (t_ns - t_ns[0]) / 1e9
    p, q = _motion(seconds)
    rest = rng.normal(size=(len(t_ns), 9)) * 0.1
    head = ("#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], q_RS_z [], "
            "v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x [rad s^-1], "
            "b_w_RS_S_y [rad s^-1], b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], "
            "b_a_RS_S_z [m s^-2]\n")
    reference = directory / "data.csv"
    reference.write_text(head + "".join(f"{s}," + ",".join(f"{v:.6f}" for v in (*a, *b, *c)) + "\n"
                                        for s, a, b, c in zip(t_ns.tolist(), p, q, rest)))
    t_est = t_ns[0] / 1e9 + np.arange(0.2, 7.6, 0.05) + rng.uniform(-0.001, 0.001, 148)
    p_est, q_est = _motion(t_est - t_ns[0] / 1e9)
    estimate = directory / "euroc_estimate.txt"
    write_tum(estimate, t_est, p_est, _noisy(q_est, rng, 0.015), 7, "# timestamp tx ty tz qx qy qz qw")
    return reference, estimate
