"""NeRF's transforms.json and nerfstudio's camera_path.json (SPEC §18, issue
30 item 4): ``transform_matrix`` / ``camera_to_world`` are camera-to-world
4×4s in OpenGL camera axes, read by their shape and written back in the
document's own shape. The truth is nerfstudio's own conversion,
process_data/colmap_utils.py ``colmap_to_json``:
``c2w = inv(w2c); c2w[0:3, 1:3] *= -1; c2w = c2w[[0, 2, 1, 3], :]; c2w[2, :] *= -1``."""

import json

import numpy as np
from scipy.spatial.transform import Rotation

from tests.cli_helpers import ok
from tests.oracles.formulas import nerfstudio_c2w


def colmap_images(n, seed):
    rng = np.random.default_rng(seed)
    q = Rotation.random(n, random_state=seed).as_quat(scalar_first=True)
    return q, rng.normal(size=(n, 3))


def test_transforms_json_back_to_colmap_world_to_camera():
    """nerfstudio's transforms.json read with its axes named (RFU world, RUB
    camera) and re-expressed in COLMAP's (RDF, RDF), then inverted: COLMAP's
    own qvec and tvec again."""
    q, t = colmap_images(5, seed=21)
    doc = {"camera_model": "OPENCV", "fl_x": 500.0,
           "frames": [{"file_path": f"images/frame_{i:05d}.png", "transform_matrix": nerfstudio_c2w(q[i], t[i]).tolist(),
                       "colmap_im_id": i + 1} for i in range(5)]}
    c2w = ok("convert", "--in-axes", "RFU/RUB", "--out-axes", "RDF/RDF", "--to", "pose", "--format", "json",
             "--precision", "exact", input=json.dumps(doc, indent=4)).stdout
    back = json.loads(c2w)
    assert back["camera_model"] == "OPENCV" and back["fl_x"] == 500.0
    assert [f["colmap_im_id"] for f in back["frames"]] == [1, 2, 3, 4, 5]
    w2c = json.loads(ok("convert", "--inverse", "--to", "pose", "--format", "json", "--precision", "exact",
                        input=c2w).stdout)
    M = np.array([f["transform_matrix"] for f in w2c["frames"]])
    np.testing.assert_allclose(M[:, :3, :3], Rotation.from_quat(q, scalar_first=True).as_matrix(), atol=1e-12)
    np.testing.assert_allclose(M[:, :3, 3], t, atol=1e-12)
    np.testing.assert_array_equal(M[:, 3], np.tile([0, 0, 0, 1], (5, 1)))


def test_camera_path_json_flat_matrices_are_poses_and_stay_flat():
    """camera_path.json's ``camera_to_world`` is 16 numbers, a 4×4 row by
    row (nerfstudio's render path): read as one pose, written back flat."""
    q, t = colmap_images(3, seed=22)
    mats = [nerfstudio_c2w(q[i], t[i]) for i in range(3)]
    doc = {"camera_type": "perspective", "render_height": 480, "seconds": 2.0,
           "camera_path": [{"camera_to_world": m.flatten().tolist(), "fov": 50.0, "aspect": 1.5} for m in mats]}
    text = json.dumps(doc, indent=2)
    quat = ok("convert", "--to", "quat", "--precision", "exact", "--format", "csv", input=text).stdout.splitlines()
    assert quat[0] == "camera_to_world.qw,camera_to_world.qx,camera_to_world.qy,camera_to_world.qz," \
                      "camera_to_world.tx,camera_to_world.ty,camera_to_world.tz,fov,aspect"
    got = np.array([[float(v) for v in line.split(",")[:4]] for line in quat[1:]])
    want = Rotation.from_matrix(np.array(mats)[:, :3, :3]).as_quat(scalar_first=True)
    np.testing.assert_allclose(np.abs(np.sum(got * want, axis=1)), 1, atol=1e-12)
    back = json.loads(ok("convert", "--to", "pose", "--format", "json", "--precision", "exact", input=text).stdout)
    assert {k: v for k, v in back.items() if k != "camera_path"} == {k: v for k, v in doc.items() if k != "camera_path"}
    flat = np.array([c["camera_to_world"] for c in back["camera_path"]])
    assert flat.shape == (3, 16)
    np.testing.assert_allclose(flat, np.array([m.flatten() for m in mats]), atol=1e-15)
    assert [c["fov"] for c in back["camera_path"]] == [50.0] * 3
