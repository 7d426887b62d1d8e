"""distance and align --against with the stream driving (SPEC §17): two
COLMAP images.txt of the same photos in different orders, matched by NAME,
compared as COLMAP's model comparison does: a similarity (plain Umeyama
over all pairs) from the projection centres C = −Rᵀt of the world-to-camera
poses, then each image's rotation error. The truth here is computed
independently: images.txt parsed by hand, Umeyama (1991) written out."""

from __future__ import annotations

import csv
import io
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tests.cli_helpers import run

EXAMPLES = Path(__file__).resolve().parent.parent / "examples" / "colmap"


def read_images(path: Path) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """NAME → (R world-to-camera, t), from the image lines (every other data line)."""
    data = [line for line in path.read_text().splitlines() if not line.startswith("#")]  # POINTS2D lines may be empty
    out = {}
    for line in data[0::2]:
        f = line.split()
        q = [float(v) for v in f[1:5]]
        out[f[9]] = (Rotation.from_quat(q, scalar_first=True).as_matrix(), np.array([float(v) for v in f[5:8]]))
    return out


def umeyama(src: np.ndarray, dst: np.ndarray, with_scale: bool) -> tuple[float, np.ndarray, np.ndarray]:
    """s, R, t minimising Σ‖dst − (s·R·src + t)‖² (Umeyama 1991, eqs. 38–42)."""
    mu_s, mu_d = src.mean(0), dst.mean(0)
    a, b = src - mu_s, dst - mu_d
    cov = b.T @ a / len(src)
    u, d, vt = np.linalg.svd(cov)
    s_fix = np.eye(3)
    if np.linalg.det(u) * np.linalg.det(vt) < 0:
        s_fix[2, 2] = -1
    rot = u @ s_fix @ vt
    scale = np.trace(np.diag(d) @ s_fix) / (a ** 2).sum(1).mean() if with_scale else 1.0
    return scale, rot, mu_d - scale * rot @ mu_s


def colmap_comparison(one: Path, two: Path):
    """COLMAP's rule: images by NAME (those in both), the similarity taking
    one's centres onto two's, then each image's rotation error in degrees."""
    a, b = read_images(one), read_images(two)
    names = [n for n in a if n in b]
    c1 = np.array([-a[n][0].T @ a[n][1] for n in names])
    c2 = np.array([-b[n][0].T @ b[n][1] for n in names])
    s, rot, t = umeyama(c1, c2, with_scale=True)
    errors = []
    for n in names:
        moved = a[n][0] @ rot.T  # world-to-camera of the moved camera: (R_a·R_c2w)ᵀ
        cos = (np.trace(b[n][0] @ moved.T) - 1) / 2
        errors.append(np.degrees(np.arccos(np.clip(cos, -1, 1))))
    return names, np.array(errors), (s, rot, t)


def summary(text: str) -> dict[str, float]:
    row = next(csv.DictReader(io.StringIO(text)))
    return {k: float(v) for k, v in row.items()}


def test_shipped_models_compare_by_name_as_colmap():
    one, two = EXAMPLES / "run1_images.txt", EXAMPLES / "run2_images.txt"
    names, errors, (s, _, _) = colmap_comparison(one, two)
    assert len(names) == 12 and s == pytest.approx(0.37, abs=0.01)  # the similarity the files were made with
    result = run("distance", "--against", str(two), "--match-key", "NAME", "--align", "--correct-scale",
                 "--summary", "--precision", "exact", input=one.read_text())
    assert result.exit_code == 0, result.output
    got = summary(result.stdout)
    assert got["n"] == 12
    assert got["rms"] == pytest.approx(np.sqrt(np.mean(errors ** 2)), abs=1e-9)
    assert got["max"] == pytest.approx(errors.max(), abs=1e-9)
    assert got["mean"] == pytest.approx(errors.mean(), abs=1e-9)
    assert "centres C = −Rᵀt" in result.stderr


def test_row_by_row_would_pair_other_photos():
    """The same files row by row pair different photos: what the issue found (errors of tens of degrees)."""
    one, two = EXAMPLES / "run1_images.txt", EXAMPLES / "run2_images.txt"
    result = run("distance", "--against", str(two), "--summary", input=one.read_text())
    assert summary(result.stdout)["mean"] > 30


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_random_models_in_any_order_against_numpy(tmp_path, seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(5, 30))
    names = [f"p{k:03d}.png" for k in range(n)]

    def write(path, order, rots, centres):
        lines = ["# Image list with two lines of data per image:",
                 "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME",
                 "#   POINTS2D[] as (X, Y, POINT3D_ID)"]
        for i, k in enumerate(order):
            w2c = rots[k].T
            q = Rotation.from_matrix(w2c).as_quat(scalar_first=True)
            lines.append(" ".join([str(i + 1), *map(repr, q.tolist()), *map(repr, (-w2c @ centres[k]).tolist()), "1",
                                   names[k]]))
            lines.append("")  # an image with no points
        path.write_text("\n".join(lines) + "\n")

    rots = Rotation.random(n, random_state=rng).as_matrix()
    centres = rng.uniform(-10, 10, (n, 3))
    ra = Rotation.random(random_state=rng).as_matrix()
    s, ta = float(rng.uniform(0.1, 5)), rng.uniform(-3, 3, 3)
    rots2 = [ra @ Rotation.from_rotvec(rng.normal(scale=0.05, size=3)).as_matrix() @ r for r in rots]
    centres2 = [s * ra @ (c + rng.normal(scale=0.1, size=3)) + ta for c in centres]
    drop = rng.integers(0, n)  # one photo the second model did not register
    write(tmp_path / "a.txt", rng.permutation(n), rots, centres)
    write(tmp_path / "b.txt", [k for k in rng.permutation(n) if k != drop], rots2, centres2)
    names_in_both, errors, (s_true, r_true, t_true) = colmap_comparison(tmp_path / "a.txt", tmp_path / "b.txt")
    result = run("distance", "--against", str(tmp_path / "b.txt"), "--match-key", "NAME", "--align",
                 "--correct-scale", "--summary", "--precision", "exact", input=(tmp_path / "a.txt").read_text())
    assert result.exit_code == 0, result.output
    got = summary(result.stdout)
    assert got["n"] == n - 1
    assert got["rms"] == pytest.approx(np.sqrt(np.mean(errors ** 2)), abs=1e-8)
    assert got["max"] == pytest.approx(errors.max(), abs=1e-8)
    assert "1 row had no partner" in result.stderr
    aligned = run("align", "--against", str(tmp_path / "b.txt"), "--match-key", "NAME", "--correct-scale",
                  "--precision", "exact", input=(tmp_path / "a.txt").read_text())
    assert aligned.exit_code == 0, aligned.output
    row = summary(aligned.stdout)
    assert row["s"] == pytest.approx(s_true, rel=1e-9) and row["n"] == n - 1
    q = Rotation.from_quat([row["qw"], row["qx"], row["qy"], row["qz"]], scalar_first=True).as_matrix()
    np.testing.assert_allclose(q, r_true, atol=1e-9)
    np.testing.assert_allclose([row["tx"], row["ty"], row["tz"]], t_true, atol=1e-8)


def test_align_by_time_the_stream_drives(tmp_path):
    """align --match-time: each row with FILE's nearest row (FILE's rows may
    serve twice), even with FILE the shorter, unlike evo's rule in distance."""
    rng = np.random.default_rng(9)
    truth_t = np.arange(0, 10, 0.5)  # 2 Hz
    est_t = np.arange(0, 10, 0.1)  # 10 Hz
    truth = rng.uniform(-5, 5, (len(truth_t), 3))
    s, ra, ta = 2.0, Rotation.random(random_state=rng).as_matrix(), np.array([1.0, 2.0, 3.0])

    def tum(ts, ps):
        return "\n".join(f"{t:.3f} {p[0]:.12f} {p[1]:.12f} {p[2]:.12f} 0 0 0 1" for t, p in zip(ts, ps)) + "\n"

    k = np.rint(est_t / 0.5).astype(int).clip(0, len(truth_t) - 1)
    near = np.abs(est_t - truth_t[k]) <= 0.1 + 1e-9
    est = (truth[k] - ta) @ ra / s + rng.normal(scale=1e-3, size=(len(est_t), 3))  # s·R·est + t ≈ truth
    (tmp_path / "truth.tum").write_text(tum(truth_t, truth))
    result = run("align", "--against", str(tmp_path / "truth.tum"), "--match-time", "0.1", "--correct-scale",
                 "--in-format", "tum", "--against-in-format", "tum", "--precision", "exact", input=tum(est_t, est))
    assert result.exit_code == 0, result.output
    row = summary(result.stdout)
    expected = umeyama(est[near], truth[k[near]], with_scale=True)
    assert row["n"] == near.sum()
    assert row["s"] == pytest.approx(expected[0], rel=1e-9)
    np.testing.assert_allclose([row["tx"], row["ty"], row["tz"]], expected[2], atol=1e-8)
