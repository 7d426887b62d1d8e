"""glTF 2.0 nodes as rows (SPEC §18, issue 30 item 4): one row a node, its
local TRS; a node ``matrix`` (column-major, glTF 2.0 §5.25) decomposed so
that T·R·S, built again here with numpy and scipy, is the matrix."""

import csv
import json

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tests.cli_helpers import run


def gltf(nodes):
    return json.dumps({"asset": {"version": "2.0", "generator": "quatcli tests"}, "scene": 0,
                       "scenes": [{"nodes": [0]}], "nodes": nodes}, indent=2)


def rows(text):
    return list(csv.DictReader(text.splitlines()))


def test_nodes_are_rows_with_their_parents_and_local_trs(tmp_path):
    q = Rotation.random(2, random_state=12).as_quat()  # glTF's x, y, z, w
    nodes = [{"name": "root", "children": [1, 2], "translation": [1.5, -2.0, 3.25]},
             {"name": "arm, left", "rotation": q[0].tolist(), "scale": [2.0, 0.5, 1.0], "children": [3]},
             {"rotation": q[1].tolist()},
             {"name": "hand"}]
    path = tmp_path / "rig.gltf"
    path.write_text(gltf(nodes))
    out = run("convert", "--to", "quat", "--precision", "exact", str(path))
    assert out.exit_code == 0, out.stderr
    got = rows(out.stdout)
    assert [r["node"] for r in got] == ["root", "arm, left", "2", "hand"]
    assert [r["parent"] for r in got] == ["", "0", "0", "1"]
    assert [float(got[0][k]) for k in ("tx", "ty", "tz")] == [1.5, -2.0, 3.25]
    assert [float(got[1][k]) for k in ("sx", "sy", "sz")] == [2.0, 0.5, 1.0]
    for row, want in zip(got[1:3], q):
        wxyz = np.array([float(row[k]) for k in ("qw", "qx", "qy", "qz")])
        assert abs(np.dot(wxyz, want[[3, 0, 1, 2]])) == pytest.approx(1, abs=1e-15)
    # A node with none of them: the spec's defaults.
    assert [float(got[3][k]) for k in ("tx", "ty", "tz", "qw", "qx", "qy", "qz", "sx", "sy", "sz")] == \
        [0, 0, 0, 1, 0, 0, 0, 1, 1, 1]


def test_a_node_matrix_is_decomposed_into_translation_rotation_and_scale(tmp_path):
    R = Rotation.random(3, random_state=13).as_matrix()
    scales = np.array([[1, 1, 1], [2, 3, 0.5], [-1, 2, 2]], dtype=float)  # the last mirrored
    t = np.random.default_rng(13).normal(size=(3, 3))
    mats = []
    for r, s, p in zip(R, scales, t):
        M = np.eye(4)
        M[:3, :3], M[:3, 3] = r @ np.diag(s), p
        mats.append(M)
    path = tmp_path / "m.gltf"
    path.write_text(gltf([{"matrix": M.T.flatten().tolist()} for M in mats]))  # column-major
    out = run("convert", "--to", "quat", "--precision", "exact", str(path))
    assert out.exit_code == 0, out.stderr
    for row, M in zip(rows(out.stdout), mats):
        T = np.eye(4)
        T[:3, 3] = [float(row[k]) for k in ("tx", "ty", "tz")]
        q = [float(row[k]) for k in ("qx", "qy", "qz", "qw")]
        S = np.diag([float(row[k]) for k in ("sx", "sy", "sz")] + [1.0])
        Rm = np.eye(4)
        Rm[:3, :3] = Rotation.from_quat(q).as_matrix()
        np.testing.assert_allclose(T @ Rm @ S, M, atol=1e-12)
