"""mean on rows that carry positions (issue 29 item 4, SPEC §16): the
(weighted) mean position beside the mean rotation, no longer dropped."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tests.cli_helpers import numbers, run
from tests.trajectory_files import kitti_pair, tum_pair


def test_a_tum_files_mean_pose_is_numpys_mean_position_and_scipys_mean_rotation(tmp_path):
    reference, _ = tum_pair(tmp_path)
    out = run("mean", "--in-format", "tum", "--precision", "exact", str(reference))
    assert out.exit_code == 0, out.stderr
    head, row = out.stdout.splitlines()
    assert head == "tx,ty,tz,qw,qx,qy,qz,n,rms,max"
    got = numbers(row)[0]
    rows = np.loadtxt(reference)
    np.testing.assert_allclose(got[:3], rows[:, 1:4].mean(axis=0), atol=1e-12)
    want = Rotation.from_quat(rows[:, 4:8]).mean()
    assert (Rotation.from_quat(got[3:7], scalar_first=True).inv() * want).magnitude() < 1e-9
    assert got[7] == len(rows)


def test_weights_weigh_the_position_as_the_rotation(tmp_path):
    rng = np.random.default_rng(4)
    t, w = rng.normal(size=(30, 3)), rng.uniform(0, 2, 30)
    q = Rotation.random(30, random_state=4).as_quat(scalar_first=True)
    text = "x,y,z,qw,qx,qy,qz,weight\n" + "".join(",".join(map(repr, map(float, (*a, *b, c)))) + "\n"
                                            for a, b, c in zip(t, q, w))
    out = run("mean", "--weights", "weight", "--precision", "exact", input=text)
    assert out.exit_code == 0, out.stderr
    assert out.stdout.splitlines()[0].startswith("x,y,z,qw")  # the position under its own names
    np.testing.assert_allclose(numbers(out.stdout.splitlines()[1])[0][:3], w @ t / w.sum(), atol=1e-12)


def test_kitti_rows_give_their_mean_translation(tmp_path):
    reference, _ = kitti_pair(tmp_path)
    out = run("mean", "--precision", "exact", str(reference))
    assert out.exit_code == 0, out.stderr
    got = numbers(out.stdout.splitlines()[1])[0]
    np.testing.assert_allclose(got[:3], np.loadtxt(reference)[:, [3, 7, 11]].mean(axis=0), atol=1e-9)


def test_rotations_alone_give_the_rotation_alone():
    out = run("mean", input="qw,qx,qy,qz\n1,0,0,0\n0,0,0,1\n")
    assert out.stdout.splitlines()[0] == "qw,qx,qy,qz,n,rms,max"
    args = run("mean", "aa:0,0,1,20", "aa:0,0,1,40", "--to", "aa")
    assert args.exit_code == 0 and numbers(args.stdout.splitlines()[0])[0][3] == pytest.approx(30)
