"""align --against FILE (issue 29 item 4, SPEC §16): the similarity that
lays a trajectory's positions onto FILE's, paired as distance pairs them,
against Horn's closed form and evo; --apply writes the rows moved by it."""


import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tests.cli_helpers import numbers, run
from tests.test_pose_core import horn
from tests.trajectory_files import tum_pair, write_tum


def moved_pair(tmp_path, s=7.29979):
    """A reference and the same trajectory seen in another frame at another
    scale (a monocular SLAM run, a COLMAP model), with 0.1 mm of noise."""
    rng = np.random.default_rng(12)
    t = 1700000000 + np.arange(120) * 0.1
    p = np.column_stack((np.cos(t / 3), np.sin(t / 2), 0.1 * (t - t[0])))
    q = Rotation.random(120, random_state=12)
    R = Rotation.from_euler("ZYX", [110, 20, -5], degrees=True)
    offset = np.array([500.0, -20.0, 3.0])
    # Estimate = S⁻¹ · reference: positions R⁻¹(p − offset)/s, rotations R⁻¹·q.
    est_p = R.inv().apply(p - offset) / s + rng.normal(size=p.shape) * 1e-4
    est_q = R.inv() * q
    truth, estimate = tmp_path / "truth.tum", tmp_path / "estimate.tum"
    write_tum(truth, t, p, q.as_quat(scalar_first=True), 9, None)
    write_tum(estimate, t + 0.001, est_p, est_q.as_quat(scalar_first=True), 9, None)
    return truth, estimate, R, s, offset


def test_the_similarity_is_horns_fit_of_the_paired_positions(tmp_path):
    truth, estimate, R, s, offset = moved_pair(tmp_path)
    out = run("align", "--against", str(truth), "--against-in-format", "tum", "--in-format", "tum", "--match-time",
              "5ms", "--correct-scale", "--precision", "exact", str(estimate))
    assert out.exit_code == 0, out.stderr
    head, row = out.stdout.splitlines()
    assert head == "s,qw,qx,qy,qz,tx,ty,tz,n,rmsd"
    got = numbers(row)[0]
    a, b = np.loadtxt(truth), np.loadtxt(estimate)
    hs, hR, ht = horn(b[:, 1:4], a[:, 1:4], True)
    assert got[0] == pytest.approx(hs, rel=1e-9) and got[0] == pytest.approx(s, rel=1e-3)
    np.testing.assert_allclose(Rotation.from_quat(got[1:5], scalar_first=True).as_matrix(), hR, atol=1e-9)
    np.testing.assert_allclose(got[5:8], ht, atol=1e-6)
    assert got[8] == 120
    fit = hs * b[:, 1:4] @ hR.T + ht - a[:, 1:4]
    assert got[9] == pytest.approx(np.sqrt(np.mean(np.sum(fit ** 2, axis=1))), rel=1e-9)
    rigid = run("align", "--against", str(truth), "--against-in-format", "tum", "--in-format", "tum",
                "--match-time", "5ms", str(estimate))
    assert rigid.stdout.splitlines()[0] == "qw,qx,qy,qz,tx,ty,tz,n,rmsd"  # SE(3): no s


def test_apply_writes_every_row_moved_by_it(tmp_path):
    truth, estimate, *_ = moved_pair(tmp_path)
    base = ["align", "--against", str(truth), "--against-in-format", "tum", "--in-format", "tum", "--match-time",
            "5ms", "--correct-scale", "--precision", "exact"]
    found = numbers(run(*base, str(estimate)).stdout.splitlines()[1])[0]
    s, Ra, ta = found[0], Rotation.from_quat(found[1:5], scalar_first=True), found[5:8]
    out = run(*base, "--apply", str(estimate))
    assert out.exit_code == 0, out.stderr
    assert out.stdout.startswith("# timestamp tx ty tz qx qy qz qw\n")  # TUM in, TUM out
    got = numbers(out.stdout.split("\n", 1)[1])
    b = np.loadtxt(estimate)
    np.testing.assert_array_equal(got[:, 0], b[:, 0])
    np.testing.assert_allclose(got[:, 1:4], s * Ra.apply(b[:, 1:4]) + ta, atol=1e-9)
    turned = Ra * Rotation.from_quat(b[:, 4:8])
    assert np.max((Rotation.from_quat(got[:, 4:8]).inv() * turned).magnitude()) < 1e-9


def test_it_is_evos_alignment_where_evo_is_installed(tmp_path):
    pytest.importorskip("evo")
    from evo.core import sync
    from evo.tools import file_interface

    reference, estimate = tum_pair(tmp_path)
    ref, est = sync.associate_trajectories(file_interface.read_tum_trajectory_file(reference),
                                           file_interface.read_tum_trajectory_file(estimate), max_diff=0.01)
    r, t, c = est.align(ref, correct_scale=True)
    out = run("align", "--against", str(reference), "--in-format", "tum", "--match-time", "0.01", "--correct-scale",
              "--precision", "exact", str(estimate))
    got = numbers(out.stdout.splitlines()[1])[0]
    assert got[0] == pytest.approx(c, rel=1e-10)
    np.testing.assert_allclose(Rotation.from_quat(got[1:5], scalar_first=True).as_matrix(), r, atol=1e-10)
    np.testing.assert_allclose(got[5:8], t, atol=1e-10)
    assert got[8] == len(est.timestamps)


def test_usage_and_rows_without_positions():
    assert "give --against" in run("align", "--apply", input="ux,uy,uz,vx,vy,vz\n1,0,0,0,1,0\n").stderr
    out = run("align", "--against", __file__, input="qw,qx,qy,qz\n1,0,0,0\n")
    assert out.exit_code == 1 and "no position" in out.stderr and "Traceback" not in out.stderr
