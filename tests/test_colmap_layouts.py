"""COLMAP images.txt layouts that survive (SPEC §18, issue 30 item 7): the
input's comment lines come back in their places, and quatcli's own
images.txt-shaped output in any representation reads back as COLMAP."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tests.cli_helpers import run


def images_txt(n=4, seed=31):
    q = Rotation.random(n, random_state=seed).as_quat(scalar_first=True)
    t = np.random.default_rng(seed).normal(size=(n, 3))
    lines = ["# Image list with two lines of data per image:", "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME",
             "#   POINTS2D[] as (X, Y, POINT3D_ID)", f"# Number of images: {n}, mean observations per image: 1"]
    for i in range(n):
        lines += [" ".join([str(i + 1), *map(repr, q[i].tolist()), *map(repr, t[i].tolist()), "1", f"im{i}.jpg"]),
                  f"{10.5 + i} 20.25 {i}" if i % 2 == 0 else ""]
    return "\n".join(lines) + "\n", q, t


def ok(*args, input=None):
    out = run(*args, input=input)
    assert out.exit_code == 0, out.stderr
    return out.stdout


def test_comment_lines_pass_through_in_their_places():
    text, _, _ = images_txt()
    out = ok("convert", "--to", "quat", input=text).splitlines()
    assert out[0] == "# Image list with two lines of data per image:"
    assert out[2:4] == ["#   POINTS2D[] as (X, Y, POINT3D_ID)", "# Number of images: 4, mean observations per image: 1"]
    assert out[5] == "10.5 20.25 0" and out[7] == ""  # the POINTS2D lines, the empty one too


@pytest.mark.parametrize("to", ["matrix", "pose", "euler", "rotvec", "axis-angle"])
def test_quatclis_own_colmap_shaped_output_reads_back(to):
    text, q, t = images_txt(seed=32)
    written = ok("convert", "--to", to, "--precision", "exact", "--quiet", input=text)
    assert "# Number of images: 4" in written
    back = ok("convert", "--to", "quat", "--precision", "exact", "--quiet", input=written).splitlines()
    images = [line.split(" ") for line in back[4::2]]
    assert [f[0] for f in images] == ["1", "2", "3", "4"] and [f[-1] for f in images] == [f"im{i}.jpg" for i in range(4)]
    got = np.array([[float(v) for v in f[1:5]] for f in images])
    np.testing.assert_allclose(np.abs(np.sum(got * q, axis=1)), 1, atol=1e-12)
    np.testing.assert_allclose(np.array([[float(v) for v in f[5:8]] for f in images]), t, atol=1e-12)
    assert back[5] == "10.5 20.25 0"
