"""Robot, drone and photogrammetry logs by name (issue 13): EuRoC ground
truth and COLMAP images.txt, generated here, checked against scipy, and
read again from quatcli's own output. (PX4 and MAVLink names are in
test_formats.py.)"""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tests.cli_helpers import numbers, ok, run
from tests.rotations import assert_same_rotation, random_quats

EUROC_HEADER = ("#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], q_RS_z [], "
                "v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x [rad s^-1], "
                "b_w_RS_S_y [rad s^-1], b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], "
                "b_a_RS_S_z [m s^-2]")


def euroc(n=40, seed=80):
    q = random_quats(n, seed=seed)
    rng = np.random.default_rng(seed)
    stamps = [str(1403636579758555392 + 5_000_000 * i) for i in range(n)]
    rows = []
    for stamp, qi in zip(stamps, q):
        rest = [f"{v:.6f}" for v in rng.normal(size=12)]
        rows.append(",".join([stamp, *rest[:3], *(f"{v:.6f}" for v in qi), *rest[3:]]))
    q6 = np.array([[float(v) for v in row.split(",")[4:8]] for row in rows])
    return EUROC_HEADER + "\n" + "\n".join(rows) + "\n", stamps, q6 / np.linalg.norm(q6, axis=1)[:, None], rows


def test_euroc_ground_truth_is_read_by_its_comment_header_with_units():
    text, stamps, q, rows = euroc()
    out = ok("euler", "--quiet", input=text).stdout.splitlines()
    assert out[0].startswith("#timestamp,p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_Z1,q_RS_Y2,q_RS_X3,v_RS_R_x [m s^-1]")
    fields = [line.split(",") for line in out[1:]]
    assert [f[0] for f in fields] == stamps                        # ns timestamps byte for byte
    assert [f[1:4] + f[7:] for f in fields] == [r.split(",")[1:4] + r.split(",")[8:] for r in rows]
    angles = np.array([[float(v) for v in f[4:7]] for f in fields])
    assert_same_rotation(Rotation.from_euler("ZYX", angles, degrees=True).as_quat(scalar_first=True), q, atol=1e-8)


def test_euroc_out_is_euroc_in():
    text, stamps, q, _ = euroc(seed=81)
    once = ok("convert", "--quiet", "--precision", "exact", input=text).stdout
    assert once.startswith("#timestamp,")
    twice = ok("convert", "--quiet", "--precision", "exact", input=once).stdout
    assert twice == once
    assert [line.split(",")[0] for line in once.splitlines()[1:]] == stamps


def test_euroc_keyframes_resample_on_nanosecond_stamps():
    text, stamps, q, _ = euroc(n=3, seed=82)
    result = ok("slerp", "--at", stamps[1], "--quiet", input=text).stdout
    out = result.splitlines()
    # Still a comment header, as it came, every column in its place (SPEC §11).
    assert out[0].startswith("#timestamp,p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z []")
    assert out[1].split(",")[0] == stamps[1]                 # the ns stamp exact, an integer
    assert_same_rotation(numbers(out[1])[:, 4:8], q[1], atol=1e-8)


def test_euroc_resampled_at_200_hz_has_exact_distinct_nanosecond_stamps():
    text, stamps, q, _ = euroc(n=5, seed=84)
    result = run("slerp", "--fps", "400", input=text)
    assert result.exit_code == 0, result.stderr
    assert "in ns (from its values)" in result.stderr               # the unit found, said once
    got = [line.split(",")[0] for line in result.stdout.splitlines()[1:]]
    first = int(stamps[0])
    assert got == [str(first + 2_500_000 * k) for k in range(9)]    # every 2.5 ms, exact, keys included
    assert got[::2] == stamps


def colmap(n=6, seed=83):
    q = random_quats(n, seed=seed)
    t = np.random.default_rng(seed).normal(size=(n, 3))
    lines = ["# Image list with two lines of data per image:",
             "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME",
             "#   POINTS2D[] as (X, Y, POINT3D_ID)",
             f"# Number of images: {n}, mean observations per image: 2"]
    points = []
    for i, (qi, ti) in enumerate(zip(q, t)):
        lines.append(" ".join([str(i + 1), *(repr(float(v)) for v in qi), *(repr(float(v)) for v in ti), "1",
                               f"IMG_{i:04d}.JPG"]))
        p2d = "" if i % 3 == 1 else f"{100.5 + i} {200.25} {i * 7} {300.0} {400.5} -1"  # every third has no points
        points.append(p2d)
        lines.append(p2d)
    return "\n".join(lines) + "\n", q, t, points


def test_colmap_images_keep_their_points2d_lines():
    text, q, t, points = colmap()
    out = ok("convert", input=text).stdout.splitlines()
    # COLMAP's comment lines as COLMAP writes them (read_write_model.py's write_images_text), QW… included.
    assert [line for line in out if line.startswith("#")] == [line for line in text.splitlines() if line.startswith("#")]
    body = [line for line in out if not line.startswith("#")]
    assert len(body) == 2 * len(q)
    assert body[1::2] == points                                    # the POINTS2D lines unchanged, empty ones too
    images = [line.split(" ") for line in body[0::2]]
    assert [im[-1] for im in images] == [f"IMG_{i:04d}.JPG" for i in range(len(q))]
    got = np.array([[float(v) for v in im[1:8]] for im in images])
    assert_same_rotation(got[:, :4], q, atol=1e-8)
    np.testing.assert_allclose(got[:, 4:], t, atol=1e-9)


def test_colmap_in_out_in_gives_the_same_rows():
    text, *_ = colmap(seed=84)
    once = ok("convert", "--precision", "exact", input=text).stdout
    twice = ok("convert", "--precision", "exact", input=once).stdout
    assert twice == once


def test_colmap_camera_poses_are_the_inverse_rotations():
    # images.txt holds world-to-camera rotations; --inverse gives camera-to-world (COLMAP's format page).
    text, q, t, _ = colmap(seed=85)
    out = ok("convert", "--inverse", "--to", "matrix", input=text).stdout.splitlines()
    body = [line for line in out if not line.startswith("#")][0::2]
    R = np.array([[float(v) for v in line.split(" ")[1:10]] for line in body]).reshape(-1, 3, 3)
    np.testing.assert_allclose(R, Rotation.from_quat(q, scalar_first=True).inv().as_matrix(), atol=1e-9)


@pytest.mark.parametrize("on_error", ["fail", "skip"])
def test_a_bad_colmap_image_line_is_named_and_its_points_line_is_not_a_row(on_error):
    text, q, _, _ = colmap(n=3, seed=86)
    lines = text.splitlines()
    lines[6] = "2 0 0 0 0 1 2 3 1 BAD.JPG"  # a zero quaternion, on file line 7
    result = run("convert", "--on-error", on_error, input="\n".join(lines) + "\n")
    assert "line 7: a quaternion must be non-zero" in result.stderr
    body = [line for line in result.stdout.splitlines() if not line.startswith("#")]
    assert len(body) == (2 if on_error == "fail" else 4)
    assert result.exit_code == (1 if on_error == "fail" else 0)


def test_a_colmap_table_on_a_terminal_shows_the_points2d_lines(tmp_path):
    import shutil
    import subprocess
    import sys
    if not shutil.which("script"):
        pytest.skip("needs script(1)")
    text, q, t, points = colmap(n=3, seed=87)
    path = tmp_path / "images.txt"
    path.write_text(text)
    shown = subprocess.run(["script", "-qc", f"COLUMNS=250 NO_COLOR=1 {sys.executable} -m quatcli convert {path}", "/dev/null"],
                           capture_output=True, stdin=subprocess.DEVNULL, timeout=60).stdout.decode().replace("\r", "")
    lines = shown.splitlines()
    assert lines[0].split()[:2] == ["IMAGE_ID", "qw"]
    assert lines[2::2] == points  # under each image row, as in the file (an empty one too)
