"""``convert --to pose,scale`` (SPEC §18): a 4×4 (or 3×4) with a per-axis
scale, M = T·R·S as glTF nodes and three.js's Matrix4.compose make it,
written as the pose [R|t] and sx,sy,sz; built again here with numpy and
scipy, it is M. A mirror goes in sx < 0 (three.js Matrix4.decompose's
choice); a shear, which no T·R·S has, is an error."""

import csv

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tests.cli_helpers import run


def literal(values):
    return "m:" + ",".join(repr(float(v)) for v in values)


def composed(rng, n, mirror=False):
    R = Rotation.random(n, random_state=rng.integers(1 << 30)).as_matrix()
    s = rng.uniform(0.2, 5, (n, 3)) * np.where(rng.random((n, 3)) < 0.3, -1, 1)
    if not mirror:
        s = np.abs(s)
    t = rng.normal(size=(n, 3)) * 10
    M = np.tile(np.eye(4), (n, 1, 1))
    M[:, :3, :3] = R * s[:, None, :]  # R·diag(s)
    M[:, :3, 3] = t
    return M


def rebuilt(row, column_major=False):
    names = ["r11", "r12", "r13", "tx", "r21", "r22", "r23", "ty", "r31", "r32", "r33", "tz"]
    if column_major:
        M = np.array([float(row[f"m{i}{j}"]) for j in range(1, 5) for i in range(1, 5)]).reshape(4, 4).T
    else:
        M = np.eye(4)
        M[:3, :] = np.array([float(row[k]) for k in names]).reshape(3, 4)
    R = M[:3, :3]
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)
    assert np.linalg.det(R) == pytest.approx(1, abs=1e-12)
    out = np.eye(4)
    out[:3, :3] = R @ np.diag([float(row[k]) for k in ("sx", "sy", "sz")])
    out[:3, 3] = M[:3, 3]
    return out


@pytest.mark.parametrize("mirror", [False, True])
def test_scaled_poses_decompose_into_t_r_s(mirror):
    rng = np.random.default_rng(70 + mirror)
    mats = composed(rng, 6, mirror)
    out = run("convert", *(literal(M.flatten()) for M in mats), "--to", "pose,scale", "--header",
              "--precision", "exact")
    assert out.exit_code == 0, out.stderr
    got = list(csv.DictReader(out.stdout.splitlines()))
    for row, M in zip(got, mats):
        np.testing.assert_allclose(rebuilt(row), M, atol=1e-12)
        if np.linalg.det(M[:3, :3]) < 0:
            assert float(row["sx"]) < 0 and float(row["sy"]) > 0 and float(row["sz"]) > 0
        else:
            assert min(float(row[k]) for k in ("sx", "sy", "sz")) > 0


def test_column_major_under_gltf_and_the_node_reader_agree(tmp_path):
    import json

    mats = composed(np.random.default_rng(72), 3)
    out = run("convert", "--convention", "gltf", *(literal(M.T.flatten()) for M in mats), "--to", "pose,scale",
              "--header", "--precision", "exact")
    assert out.exit_code == 0, out.stderr
    got = list(csv.DictReader(out.stdout.splitlines()))
    for row, M in zip(got, mats):
        np.testing.assert_allclose(rebuilt(row, column_major=True), M, atol=1e-12)
    path = tmp_path / "m.gltf"
    path.write_text(json.dumps({"asset": {"version": "2.0"}, "nodes": [{"matrix": M.T.flatten().tolist()}
                                                                       for M in mats]}))
    nodes = list(csv.DictReader(run("convert", "--precision", "exact", str(path)).stdout.splitlines()))
    for row, node in zip(got, nodes):
        assert [float(row[k]) for k in ("sx", "sy", "sz")] == pytest.approx(
            [float(node[k]) for k in ("sx", "sy", "sz")], abs=1e-13)


@pytest.mark.parametrize("args,status,says", [
    (["m:1,1,0,0,0,1,0,0,0,0,1,0", "--to", "pose,scale"], 1, "shear"),
    (["m:0,0,0,0,0,1,0,0,0,0,1,0", "--to", "pose,scale"], 1, "zero scale"),
    (["m:2,0,0,0,0,1,0,0,0,0,1,0,1,0,0,1", "--to", "pose,scale"], 1, "last row"),
    (["q:1,0,0,0", "--to", "pose,scale"], 1, "pose matrix"),
    (["m:2,0,0,0,0,1,0,0,0,0,1,0", "--to", "euler,scale"], 2, "pose,scale"),
    (["m:2,0,0,0,0,1,0,0,0,0,1,0", "--to", "pose,scale", "--inverse"], 2, "--inverse"),
])
def test_what_no_t_r_s_is_is_refused(args, status, says):
    out = run("convert", *args)
    assert out.exit_code == status and says in out.stderr and "Traceback" not in out.stderr, out.stderr


def test_scale_is_convert_s_alone():
    out = run("slerp", "identity", "identity", "--t", "0.5", "--to", "pose,scale")
    assert out.exit_code == 2 and "scale" in out.stderr
