"""A JSON rotation stored as a nested matrix stays a matrix when no --to is
given (SPEC §18: JSON in is JSON out in the input's shape): nerf's
``transform_matrix`` 4×4, nerfstudio's flat ``camera_to_world``, a 3×3
``R``. Before, ``convert --inverse < transforms.json`` wrote each matrix as
an object ``{"quat": […], "tx": …}``. Checked against numpy's inverse."""

import json
import os
import subprocess
import sys

import numpy as np
from scipy.spatial.transform import Rotation

from tests.cli_helpers import run


def ok(*args, input=None):
    result = run(*args, input=input)
    assert result.exit_code == 0, (result.stdout, result.stderr)
    return result.stdout


def poses(n, seed):
    rng = np.random.default_rng(seed)
    T = np.tile(np.eye(4), (n, 1, 1))
    T[:, :3, :3] = Rotation.random(n, random_state=seed).as_matrix()
    T[:, :3, 3] = rng.normal(size=(n, 3))
    return T


def test_a_transforms_json_inverted_keeps_its_4x4_matrices_and_its_keys():
    T = poses(5, seed=2)
    doc = {"camera_angle_x": 0.69, "frames": [{"file_path": f"{i}.png", "transform_matrix": T[i].tolist()}
                                              for i in range(5)], "w": 800}
    out = json.loads(ok("convert", "--inverse", "--precision", "exact", input=json.dumps(doc, indent=2)))
    assert list(out) == ["camera_angle_x", "frames", "w"] and out["w"] == 800
    got = np.array([f["transform_matrix"] for f in out["frames"]], dtype=float)
    assert got.shape == (5, 4, 4)
    np.testing.assert_allclose(got, np.linalg.inv(T), atol=1e-12)
    assert [f["file_path"] for f in out["frames"]] == [f"{i}.png" for i in range(5)]


def test_a_flat_camera_to_world_stays_sixteen_numbers():
    T = poses(2, seed=3)
    doc = {"camera_path": [{"camera_to_world": T[i].reshape(-1).tolist(), "fov": 50} for i in range(2)]}
    out = json.loads(ok("convert", "--inverse", "--precision", "exact", input=json.dumps(doc)))
    got = np.array([c["camera_to_world"] for c in out["camera_path"]], dtype=float)
    np.testing.assert_allclose(got.reshape(2, 4, 4), np.linalg.inv(T), atol=1e-12)
    assert [c["fov"] for c in out["camera_path"]] == [50, 50]


def test_a_3x3_group_stays_3x3_and_what_the_user_asks_for_wins():
    R = Rotation.random(3, random_state=4).as_matrix()
    lines = "".join(json.dumps({"id": i, "R": R[i].tolist()}) + "\n" for i in range(3))
    out = [json.loads(line) for line in ok("convert", "--inverse", "--precision", "exact", input=lines).splitlines()]
    np.testing.assert_allclose(np.array([o["R"] for o in out]), np.transpose(R, (0, 2, 1)), atol=1e-12)
    asked = [json.loads(line) for line in ok("convert", "--to", "quat", input=lines).splitlines()]
    assert all(not isinstance(o["R"], list) for o in asked)  # --to quat: the quaternion, as asked
    csv = ok("convert", "--format", "csv", input=lines).splitlines()[0]
    assert csv == "id,R.qw,R.qx,R.qy,R.qz"  # another format than the input's: the default quaternion


def test_a_long_json_lines_stream_through_workers_keeps_its_matrices(tmp_path):
    T = poses(30000, seed=5)  # several blocks: the workers write what the parent chose
    text = "".join(json.dumps({"i": i, "transform_matrix": T[i].round(12).tolist()}) + "\n" for i in range(len(T)))
    env = {**os.environ, "QUATCLI_WORKERS": "2"}
    done = subprocess.run([sys.executable, "-m", "quatcli", "convert", "--inverse", "--precision", "exact"],
                          input=text.encode(), capture_output=True, env=env, timeout=600)
    assert done.returncode == 0, done.stderr.decode()
    rows = [json.loads(line) for line in done.stdout.decode().splitlines()]
    got = np.array([r["transform_matrix"] for r in rows], dtype=float)
    np.testing.assert_allclose(got, np.linalg.inv(T.round(12)), atol=1e-9)
    assert [r["i"] for r in rows] == list(range(len(T)))


def test_slerp_on_a_camera_path_writes_camera_to_world_as_sixteen_numbers():
    """nerfstudio's camera_path.json through slerp: each sample's
    camera_to_world is the keys' slerp (scipy's Slerp) with the position
    blended linearly, written in the document's own flat 16."""
    from scipy.spatial.transform import Slerp

    T = poses(2, seed=7)
    doc = {"seconds": 2, "camera_path": [{"camera_to_world": T[i].reshape(-1).tolist(), "fov": 50 + 10 * i,
                                          "time": 2 * i} for i in range(2)]}
    out = json.loads(ok("slerp", "--fps", "2", "--time-column", "time", "--precision", "exact",
                        input=json.dumps(doc)))
    got = np.array([c["camera_to_world"] for c in out["camera_path"]], dtype=float).reshape(-1, 4, 4)
    times = np.array([0, 0.5, 1, 1.5, 2])
    assert [c["time"] for c in out["camera_path"]] == [0, 0.5, 1, 1.5, 2]
    want_R = Slerp([0, 2], Rotation.from_matrix(T[:, :3, :3]))(times).as_matrix()
    want_t = T[0, :3, 3] + (times / 2)[:, None] * (T[1, :3, 3] - T[0, :3, 3])
    np.testing.assert_allclose(got[:, :3, :3], want_R, atol=1e-12)
    np.testing.assert_allclose(got[:, :3, 3], want_t, atol=1e-12)
    np.testing.assert_array_equal(got[:, 3], np.tile([0, 0, 0, 1], (5, 1)))
