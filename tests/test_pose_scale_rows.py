"""``convert --to pose,scale`` on rows (SPEC §18): rows of 12 or 16 numbers
(or quatcli's own r11…tz columns) whose 3×3 block is R·diag(s), M = T·R·S
built here with numpy from scipy's random rotations, come back as the pose
[R|t] and sx,sy,sz that rebuild M; a mirror goes in sx < 0, a shear or a
zero scale is an error naming the row's line, the good rows before it kept
(SPEC §6)."""

import csv

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tests.cli_helpers import named, process, run

POSE = ["r11", "r12", "r13", "tx", "r21", "r22", "r23", "ty", "r31", "r32", "r33", "tz"]
COLUMN = [f"m{i}{j}" for j in range(1, 5) for i in range(1, 5)]  # a 4×4 column by column, as glTF stores it


def trs(seed, n, mirror=False):
    """(M, R, t, s): n 4×4s T·R·diag(s) with scipy's random rotations R."""
    rng = np.random.default_rng(seed)
    R = Rotation.random(n, random_state=seed).as_matrix()
    s = rng.uniform(0.2, 5, (n, 3))
    if mirror:
        s[::2, 0] *= -1  # every other matrix mirrored (det < 0)
    t = rng.normal(size=(n, 3)) * 10
    M = np.tile(np.eye(4), (n, 1, 1))
    M[:, :3, :3] = R * s[:, None, :]
    M[:, :3, 3] = t
    return M, R, t, s


def lines(rows):
    return "".join(",".join(repr(float(v)) for v in row) + "\n" for row in rows)


def rebuilt(text, column_major=False):
    """T·R·diag(s) of each output row, after checking R is a rotation."""
    R_t = named(text, COLUMN if column_major else POSE)
    if column_major:
        M = R_t.reshape(-1, 4, 4).transpose(0, 2, 1)
        np.testing.assert_array_equal(M[:, 3], np.tile([0, 0, 0, 1], (len(M), 1)))
    else:
        M = np.concatenate([R_t.reshape(-1, 3, 4), np.tile([[[0, 0, 0, 1]]], (len(R_t), 1, 1))], axis=1)
    R = M[:, :3, :3]
    np.testing.assert_allclose(np.einsum("nji,njk->nik", R, R), np.tile(np.eye(3), (len(R), 1, 1)), atol=1e-12)
    np.testing.assert_allclose(np.linalg.det(R), 1, atol=1e-12)
    s = named(text, "sx,sy,sz")
    out = M.copy()
    out[:, :3, :3] = R * s[:, None, :]
    return out, R, s


@pytest.mark.parametrize("width", [12, 16])
@pytest.mark.parametrize("mirror", [False, True])
def test_rows_decompose_into_t_r_s(width, mirror):
    M, R, t, s = trs(80 + width + mirror, 40, mirror)
    rows = M[:, :3].reshape(-1, 12) if width == 12 else M.reshape(-1, 16)
    out = run("convert", "--to", "pose,scale", "--header", "--precision", "exact", input=lines(rows))
    assert out.exit_code == 0, out.stderr
    got, R_got, s_got = rebuilt(out.stdout)
    np.testing.assert_allclose(got, M, atol=1e-12)
    np.testing.assert_allclose(named(out.stdout, "tx,ty,tz"), t, rtol=0, atol=0)  # the translation as written
    if mirror:
        assert (s_got[::2, 0] < 0).all() and (s_got[1::2] > 0).all() and (s_got[:, 1:] > 0).all()
        np.testing.assert_allclose(np.abs(s_got), np.abs(s), rtol=1e-13)
    else:
        np.testing.assert_allclose(s_got, s, rtol=1e-13)
        np.testing.assert_allclose(R_got, R, atol=1e-13)  # scipy's rotation


@pytest.mark.parametrize("flags", [["--convention", "gltf"], ["--convention", "threejs"], ["--convention", "webxr"],
                                   ["--matrix-order", "column"]])
def test_column_major_rows(flags):
    M, R, t, s = trs(90, 25, mirror=True)
    out = run("convert", *flags, "--to", "pose,scale", "--header", "--precision", "exact",
              input=lines(M.transpose(0, 2, 1).reshape(-1, 16)))
    assert out.exit_code == 0, out.stderr
    assert out.stdout.splitlines()[0].split(",") == COLUMN + ["sx", "sy", "sz"]  # as the argument path writes it
    got, _, _ = rebuilt(out.stdout, column_major=True)
    np.testing.assert_allclose(got, M, atol=1e-12)
    # the argument path gives the same numbers
    arg = run("convert", *flags, *("m:" + ",".join(map(repr, m.T.flatten().tolist())) for m in M[:3]),
              "--to", "pose,scale", "--header", "--precision", "exact")
    assert arg.stdout.splitlines() == out.stdout.splitlines()[:4]


def test_a_plain_pose_has_unit_scale():
    R = Rotation.random(30, random_state=5).as_matrix()
    t = np.random.default_rng(5).normal(size=(30, 3))
    rows = np.concatenate([R, t[:, :, None]], axis=2).reshape(-1, 12)
    out = run("convert", "--to", "pose,scale", "--header", "--precision", "exact", input=lines(rows))
    assert out.exit_code == 0, out.stderr
    np.testing.assert_array_equal(named(out.stdout, "sx,sy,sz"), np.ones((30, 3)))
    np.testing.assert_allclose(named(out.stdout, ",".join(POSE)), rows, atol=1e-15)


def test_bad_rows_are_named_by_line_and_the_good_ones_before_kept():
    M, _, _, _ = trs(7, 4)
    rows = M[:, :3].reshape(-1, 12)
    shear = np.array([1, 0.5, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0.0])
    zero = np.array([1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0.0])
    text = "name," + ",".join(POSE) + "\n" + "".join(
        f"n{i}," + line for i, line in enumerate(lines([rows[0], rows[1], shear, rows[2], zero, rows[3]]).splitlines(True)))
    out = run("convert", "--to", "pose,scale", "--precision", "exact", input=text)
    assert out.exit_code == 1
    assert "line 4:" in out.stderr and "shear" in out.stderr and "Traceback" not in out.stderr
    got = list(csv.DictReader(out.stdout.splitlines()))
    assert [r["name"] for r in got] == ["n0", "n1"]  # the name passes through, the good rows before line 4 written
    skipped = run("convert", "--to", "pose,scale", "--on-error", "skip", "--precision", "exact", input=text)
    assert skipped.exit_code == 0
    assert "line 4:" in skipped.stderr and "line 6:" in skipped.stderr and "zero scale" in skipped.stderr
    assert [r["name"] for r in csv.DictReader(skipped.stdout.splitlines())] == ["n0", "n1", "n3", "n5"]
    np.testing.assert_allclose(rebuilt(skipped.stdout)[0], M, atol=1e-12)


@pytest.mark.parametrize("row,says", [
    ("1,0,0,0", "found quat rows (4 numbers)"),
    ("2,0,0,0,0,1,0,0,0,0,1,0,1,2,3,1", "looks transposed"),
    ("2,0,0,0,0,1,0,0,0,0,1,nan", "finite"),
])
def test_what_is_no_scaled_pose_is_refused(row, says):
    out = run("convert", "--to", "pose,scale", input=row + "\n")
    assert out.exit_code == 1 and says in out.stderr and "Traceback" not in out.stderr, out.stderr


def test_through_a_pipe_and_back():
    """A subprocess pipe; the output's pose read back by convert --to quat is
    scipy's rotation, and its scale columns pass through unchanged."""
    M, R, t, s = trs(11, 50)
    first = process("convert", "--to", "pose,scale", "--header", "--precision", "exact",
                    input=lines(M.reshape(-1, 16)))
    assert first.returncode == 0, first.stderr
    back = process("convert", "--to", "quat", "--precision", "exact", input=first.stdout)
    assert back.returncode == 0, back.stderr
    q = named(back.stdout.decode(), "qw,qx,qy,qz")
    truth = Rotation.from_matrix(R).as_quat(scalar_first=True)
    np.testing.assert_allclose(np.abs(np.sum(q * truth, axis=1)), 1, atol=1e-13)
    np.testing.assert_allclose(named(back.stdout.decode(), "tx,ty,tz,sx,sy,sz"), np.hstack([t, s]), rtol=1e-13)
    # and once more through --to pose,scale: quatcli's own r11…tz columns, decomposed to the same figures
    again = process("convert", "--to", "pose,scale", "--precision", "exact", input=first.stdout)
    assert again.returncode == 0, again.stderr
    np.testing.assert_allclose(named(again.stdout.decode(), ",".join(POSE)), named(first.stdout.decode(), ",".join(POSE)),
                               atol=1e-15)


def test_a_nerf_document_keeps_its_4x4_with_the_scale_beside_it():
    import json

    M, R, t, s = trs(13, 3)
    doc = {"camera_model": "OPENCV", "frames": [{"file_path": f"{i}.png", "transform_matrix": m.tolist()}
                                                for i, m in enumerate(M)]}
    out = run("convert", "--to", "pose,scale", "--precision", "exact", input=json.dumps(doc, indent=2))
    assert out.exit_code == 0, out.stderr
    got = json.loads(out.stdout)
    assert got["camera_model"] == "OPENCV" and [f["file_path"] for f in got["frames"]] == ["0.png", "1.png", "2.png"]
    for frame, m, r, scale in zip(got["frames"], M, R, s):
        pose = np.array(frame["transform_matrix"])
        np.testing.assert_allclose(pose[:3, :3], r, atol=1e-13)  # scipy's rotation, the scale taken out
        np.testing.assert_array_equal(pose[:3, 3], m[:3, 3])
        np.testing.assert_allclose([frame["sx"], frame["sy"], frame["sz"]], scale, rtol=1e-13)
