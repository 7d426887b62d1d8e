"""Positions under a prefix are bound to their group (SPEC §11, issue 33
item 2): one rule for every spelling — x, y, z under the prefix of a
rotation group (``b.x`` beside ``b.qw``, ``b_x`` beside ``b_qw``) are its
position, as ``b.tx``, ``b.pos_x``, ``b.position.x`` and bare ``x`` are;
``--inverse`` and ``compose`` move them as a pose. Checked against numpy
4×4 algebra."""

from __future__ import annotations

import csv
import io

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tests.cli_helpers import named, run

R = Rotation.random(8, random_state=21)
T = np.random.default_rng(21).normal(size=(8, 3)) * 3


def matrices(rot: Rotation, t: np.ndarray) -> np.ndarray:
    m = np.tile(np.eye(4), (len(t), 1, 1))
    m[:, :3, :3] = rot.as_matrix()
    m[:, :3, 3] = t
    return m


def text(position: list[str], quat: list[str], other: list[str] | None = None) -> str:
    """Rows of two bodies with the given column names (positions x, y, z
    then quaternion w, x, y, z), the second body's pose the first's inverse;
    ``other`` three more numbers (a velocity) that are no position."""
    names = ["t"] + [n.format(b="b") for n in position + quat] + [n.format(b="c") for n in position + quat]
    names += other or []
    inv = matrices(R, T)
    inv = np.linalg.inv(inv)
    lines = [",".join(names)]
    for k in range(len(T)):
        c = Rotation.from_matrix(inv[k, :3, :3])
        row = [k, *T[k], *R[k].as_quat(scalar_first=True), *inv[k, :3, 3], *c.as_quat(scalar_first=True)]
        row += [0.5, -0.25, 2.0] if other else []
        lines.append(",".join(repr(float(v)) for v in row))
    return "\n".join(lines) + "\n"


SPELLINGS = [
    (["{b}.x", "{b}.y", "{b}.z"], ["{b}.qw", "{b}.qx", "{b}.qy", "{b}.qz"]),
    (["{b}_x", "{b}_y", "{b}_z"], ["{b}_qw", "{b}_qx", "{b}_qy", "{b}_qz"]),
    (["{b}.tx", "{b}.ty", "{b}.tz"], ["{b}.qw", "{b}.qx", "{b}.qy", "{b}.qz"]),
    (["{b}.pos_x", "{b}.pos_y", "{b}.pos_z"], ["{b}.qw", "{b}.qx", "{b}.qy", "{b}.qz"]),
    (["{b}.position.x", "{b}.position.y", "{b}.position.z"],
     ["{b}.orientation.w", "{b}.orientation.x", "{b}.orientation.y", "{b}.orientation.z"]),
]


def poses(out: str, position: list[str], quat: list[str], b: str) -> np.ndarray:
    t = named(out, [n.format(b=b) for n in position])
    names = next(csv.reader(io.StringIO(out)))
    q_names = [n.format(b=b) for n in quat]
    q = named(out, q_names)
    assert [names.index(n) for n in q_names] == sorted(names.index(n) for n in q_names)
    return matrices(Rotation.from_quat(q, scalar_first=True), t)


@pytest.mark.parametrize("position, quat", SPELLINGS)
def test_explain_binds_a_prefixed_position_to_its_group(position, quat):
    result = run("convert", "--explain", input=text(position, quat, ["b.velocity.x", "b.velocity.y",
                                                                      "b.velocity.z"]))
    assert result.exit_code == 0
    roles = {line.split()[1]: line.split(None, 2)[2] for line in result.stderr.splitlines()
             if line.strip()[:1].isdigit()}
    for b in "bc":
        label = quat[0].format(b=b).rsplit(".", 1)[0].rsplit("_", 1)[0]  # the group's name: b, b.orientation
        for name in position:
            assert roles[name.format(b=b)] == f"position, group {label}"
    for a in "xyz":
        assert roles[f"b.velocity.{a}"] == "number"  # a velocity's x, y, z are no position


@pytest.mark.parametrize("position, quat", SPELLINGS)
def test_inverse_of_every_group_moves_its_position_as_a_pose(position, quat):
    result = run("convert", "--inverse", "--group", "all", input=text(position, quat))
    assert result.exit_code == 0, result.output
    expected = np.linalg.inv(matrices(R, T))
    np.testing.assert_allclose(poses(result.stdout, position, quat, "b"), expected, atol=1e-8)
    # c held the inverse: inverted again it is the original pose.
    np.testing.assert_allclose(poses(result.stdout, position, quat, "c"), matrices(R, T), atol=1e-8)


def test_compose_after_a_pose_moves_the_prefixed_position():
    position, quat = SPELLINGS[0]
    a = matrices(Rotation.from_rotvec([[0.2, 0.7, -0.4]]), np.array([[1.0, -2.0, 0.5]]))[0]
    result = run("compose", "--group", "b", "--after", "m:" + ",".join(repr(float(v)) for v in a.reshape(-1)),
                 input=text(position, quat, ["v.x", "v.y", "v.z"]))
    assert result.exit_code == 0, result.output
    np.testing.assert_allclose(poses(result.stdout, position, quat, "b"), a @ matrices(R, T), atol=1e-8)
    np.testing.assert_array_equal(named(result.stdout, ["v.x", "v.y", "v.z"]), [[0.5, -0.25, 2.0]] * len(T))


def test_a_quaternion_spelled_x_y_z_w_beside_a_qw_group_of_its_prefix_is_refused():
    rows = "b.x,b.y,b.z,b.w,b.qw,b.qx,b.qy,b.qz\n4,5,6,3,0,1,0,0\n"
    refused = run("convert", "--inverse", input=rows)
    assert refused.exit_code == 2
    said = " ".join(refused.stderr.split())
    assert "b.x, b.y, b.z, b.w" in said and "b.qw, b.qx, b.qy, b.qz" in said
    assert "--columns" in said and "Traceback" not in refused.stderr
    said = run("convert", "--inverse", "--columns", "b.qw,b.qx,b.qy,b.qz", "--position-columns", "b.x,b.y,b.z",
               input=rows)
    assert said.exit_code == 0, said.output
    # 180° about x: Rᵀ(4, 5, 6) = (4, -5, -6), so the inverse's position is (-4, 5, 6).
    assert said.stdout.splitlines()[1] == "-4,5,6,3,0,1,0,0"


def test_x_y_z_w_alone_is_still_a_quaternion():
    result = run("convert", "--to", "euler", input="x,y,z,w\n0,0,0.7071067811865476,0.7071067811865476\n")
    assert result.exit_code == 0
    assert result.stdout.splitlines() == ["Z1,Y2,X3", "90,0,0"]
