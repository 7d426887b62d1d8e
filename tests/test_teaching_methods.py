"""slerp's teaching methods and --explain (SPEC §19), each against a plain
numpy formula written here: Euler angles blended one by one the shorter
way round, matrix entries blended then projected by SVD, the raw linear
blend of quaternions, and the dot, flip and ψ of each segment."""

from __future__ import annotations

import re

import numpy as np
import pytest

from tests.cli_helpers import named, run
from tests.oracles.formulas import rx, ry, rz


def matrix_of(q):
    """Hamilton unit quaternion (w, x, y, z) → active rotation matrix."""
    w, x, y, z = np.asarray(q, dtype=float) / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def matrices(text: str) -> np.ndarray:
    return named(text, [f"r{i}{j}" for i in range(1, 4) for j in range(1, 4)]).reshape(-1, 3, 3)


def zyx(angles_deg):
    yaw, pitch, roll = np.radians(angles_deg)
    return rz(yaw) @ ry(pitch) @ rx(roll)


@pytest.mark.parametrize("a1, a2", [((10, 20, 30), (60, -40, 100)), ((170, 10, -170), (-170, 30, 170))])
def test_euler_method_blends_each_angle_the_shorter_way(a1, a2):
    result = run("slerp", f"e:ZYX:{','.join(map(str, a1))}", f"e:ZYX:{','.join(map(str, a2))}", "--steps", "5",
                 "--method", "euler", "--to", "matrix", "--header")
    assert result.exit_code == 0, result.output
    got = matrices(result.stdout)
    d = (np.subtract(a2, a1) + 180) % 360 - 180
    for k, t in enumerate(np.linspace(0, 1, 5)):
        np.testing.assert_allclose(got[k], zyx(np.add(a1, t * d)), atol=1e-9)


def test_euler_method_uses_keys_written_as_euler_angles_as_written():
    # ZYX (0, 100, 0) is also (180, 80, 180): as written, halfway is (0, 50, 0).
    keys = "t,Z1,Y2,X3\n0,0,0,0\n2,0,100,0\n"
    result = run("slerp", "--method", "euler", "--at", "1", "--to", "matrix", input=keys)
    assert result.exit_code == 0, result.output
    np.testing.assert_allclose(matrices(result.stdout)[0], zyx([0, 50, 0]), atol=1e-9)
    pair = run("slerp", "e:ZYX:0,0,0", "e:ZYX:0,100,0", "--t", "0.5", "--method", "euler", "--to", "matrix",
               "--header")
    np.testing.assert_allclose(matrices(pair.stdout)[0], zyx([0, 50, 0]), atol=1e-9)


def nearest_rotation(M):
    u, _, vt = np.linalg.svd(M)
    d = np.sign(np.linalg.det(u @ vt))
    return u @ np.diag([1, 1, d]) @ vt


def test_matrix_method_is_the_nearest_rotation_to_the_blend_with_its_defect():
    rng = np.random.default_rng(11)
    q1, q2 = rng.normal(size=4), rng.normal(size=4)
    q1, q2 = q1 / np.linalg.norm(q1), q2 / np.linalg.norm(q2)
    text = "t,qw,qx,qy,qz\n" + "".join(",".join(repr(float(v)) for v in (i, *q)) + "\n"
                                      for i, q in enumerate((q1, q2)))
    result = run("slerp", "--method", "matrix", "--step", "0.125", "--to", "matrix", input=text)
    assert result.exit_code == 0, result.output
    got, defect = matrices(result.stdout), named(result.stdout, "defect")[:, 0]
    R1, R2 = matrix_of(q1), matrix_of(q2)
    for k, t in enumerate(np.arange(9) / 8):
        M = (1 - t) * R1 + t * R2
        np.testing.assert_allclose(got[k], nearest_rotation(M), atol=1e-9)
        assert defect[k] == pytest.approx(np.linalg.norm(M.T @ M - np.eye(3)), abs=1e-9)
    assert defect[0] == 0 and defect[-1] == pytest.approx(0, abs=1e-12) and defect[4] > 0.01


def test_lerp_is_the_raw_blend_with_no_flip_and_its_norm():
    q1 = np.array([1.0, 0, 0, 0])
    q2 = -np.array([np.cos(np.radians(40)), 0, 0, np.sin(np.radians(40))])   # q1·q2 < 0: slerp would flip
    result = run("slerp", "q:" + ",".join(repr(float(v)) for v in q1), "q:" + ",".join(repr(float(v)) for v in q2),
                 "--steps", "5",
                 "--method", "lerp", "--header")
    assert result.exit_code == 0, result.output
    got = named(result.stdout, "qw,qx,qy,qz")
    norm = named(result.stdout, "norm")[:, 0]
    t = np.linspace(0, 1, 5)[:, None]
    want = (1 - t) * q1 + t * q2
    np.testing.assert_allclose(got, want, atol=1e-9)
    np.testing.assert_allclose(norm, np.linalg.norm(want, axis=1), atol=1e-9)
    assert norm[2] < 0.35                                     # through near the origin: no flip


@pytest.mark.parametrize("args", [["--method", "lerp", "--to", "euler"], ["--method", "matrix", "--rates", "body"]])
def test_teaching_methods_refuse_what_they_cannot_show(args):
    result = run("slerp", "--step", "0.5", *args, input="t,qw,qx,qy,qz\n0,1,0,0,0\n1,0,0,0,1\n")
    assert result.exit_code == 2 and result.stdout == ""


EXPLAIN = re.compile(r"dot q1·q2 = (\S+); (q2 flipped|q2 kept)[^;]*; ψ = (\S+)° \(a turn of (\S+)°\); (.*)$")


def explained(stderr: str) -> list[re.Match]:
    return [m for m in (EXPLAIN.search(line) for line in stderr.splitlines() if "explain:" in line) if m]


def test_explain_gives_each_segments_dot_flip_and_psi():
    keys = np.array([[1, 0, 0, 0], [np.cos(0.6), 0, np.sin(0.6), 0], [-np.cos(0.1), -np.sin(0.1), 0, 0],
                     [-np.cos(0.1), -np.sin(0.1), 0, 0]])
    text = "t,qw,qx,qy,qz\n" + "".join(",".join(repr(float(v)) for v in (i, *q)) + "\n" for i, q in enumerate(keys))
    result = run("slerp", "--step", "0.5", "--explain", input=text)
    assert result.exit_code == 0, result.output
    lines = explained(result.stderr)
    assert len(lines) == 3 and "how the columns are read" in result.stderr
    assert named(result.stdout, "qw").shape == (7, 1)      # the samples are written too
    for k, m in enumerate(lines):
        dot = float(np.dot(keys[k], keys[k + 1]))
        psi = np.degrees(np.arccos(min(abs(dot), 1.0)))
        assert float(m.group(1)) == pytest.approx(dot, abs=1e-5)
        assert (m.group(2) == "q2 flipped") == (dot < 0)
        assert float(m.group(3)) == pytest.approx(psi, abs=1e-4)
        assert float(m.group(4)) == pytest.approx(2 * psi, abs=1e-4)
    psi0 = np.arccos(np.dot(keys[0], keys[1]))
    w = np.sin(psi0 / 2) / np.sin(psi0)                          # the lecture's sin((1−t)ψ)/sin ψ at t = ½
    assert f"weights {w:.6g}, {w:.6g} beside the linear 0.5, 0.5" in lines[0].group(5)
    assert "0/0" in lines[2].group(5)                                  # the same key twice: ψ = 0


def test_explain_names_the_small_angle_case():
    result = run("slerp", "identity", "aa:0,0,1,2", "--t", "0.5", "--explain")   # ψ = 1°: dot > 0.9995
    (m,) = explained(result.stderr)
    assert "needs no division by sin ψ" in m.group(5) and "blends linearly instead" in m.group(5)
    radians = run("slerp", "identity", f"aa:0,0,1,{np.pi / 2!r}", "--t", "0.5", "--explain", "--radians")
    assert re.search(r"ψ = 0\.785398 rad", radians.stderr)     # a 90° turn: ψ = π/4, in the output's unit
