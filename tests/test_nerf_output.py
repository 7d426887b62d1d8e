"""``--format nerf`` (SPEC §18): rows written as a transforms.json, each
frame's ``transform_matrix`` camera-to-world in OpenGL camera axes. From
COLMAP (images.txt or images.bin) the matrix is nerfstudio's own
``colmap_to_json`` formula (the oracle of test_nerf_documents, written out
from nerfstudio's process_data/colmap_utils.py), ``file_path`` the image's
NAME and ``colmap_im_id`` its IMAGE_ID, as nerfstudio writes them; a
transforms.json written so reads back to itself (the matrices to an ulp)."""

import json

import numpy as np
from scipy.spatial.transform import Rotation

from tests.cli_helpers import run
from tests.test_colmap_bin import model, write_images_binary
from tests.oracles.formulas import nerfstudio_c2w


def images_txt(images):
    lines = ["# Image list with two lines of data per image:",
             "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME",
             "#   POINTS2D[] as (X, Y, POINT3D_ID)",
             f"# Number of images: {len(images)}, mean observations per image: 1"]
    for img in images:
        lines.append(" ".join(repr(float(v)) for v in (*img["qvec"], *img["tvec"])).join(
            [f"{img['id']} ", f" {img['camera_id']} {img['name']}"]))
        lines.append(" ".join(f"{float(x)!r} {float(y)!r} {int(p)}" for (x, y), p in zip(img["xys"], img["point3D_ids"])))
    return "\n".join(lines) + "\n"


def check_frames(doc, images):
    assert list(doc) == ["frames"] and len(doc["frames"]) == len(images)
    for frame, img in zip(doc["frames"], images):
        assert list(frame)[:2] == ["file_path", "transform_matrix"]
        assert frame["file_path"] == img["name"] and frame["colmap_im_id"] == img["id"]
        np.testing.assert_allclose(frame["transform_matrix"], nerfstudio_c2w(img["qvec"], img["tvec"]), atol=1e-12)
        assert "POINTS2D[]" not in frame


def test_images_txt_to_transforms_json_is_nerfstudios_colmap_to_json(tmp_path):
    images = model(6, seed=40)
    path = tmp_path / "images.txt"
    path.write_text(images_txt(images))
    for args, stdin in (([str(path)], None), ([], path.read_text()), (["--in-format", "colmap"], path.read_text())):
        out = run("convert", "--format", "nerf", "--precision", "exact", *args, input=stdin)
        assert out.exit_code == 0, out.stderr
        check_frames(json.loads(out.stdout), images)


def test_images_bin_to_transforms_json(tmp_path):
    images = model(4, seed=41)
    write_images_binary(images, tmp_path / "images.bin")
    out = run("convert", "--format", "nerf", "--precision", "exact", str(tmp_path / "images.bin"))
    assert out.exit_code == 0, out.stderr
    check_frames(json.loads(out.stdout), images)


def test_a_written_transforms_json_reads_back_to_itself(tmp_path):
    path = tmp_path / "images.txt"
    path.write_text(images_txt(model(5, seed=42)))
    first = run("convert", "--format", "nerf", "--precision", "exact", str(path))
    assert first.exit_code == 0, first.stderr
    again = run("convert", "--format", "nerf", "--precision", "exact", input=first.stdout)
    assert again.exit_code == 0, again.stderr
    # The same document, key for key; the matrices through their rotation's quaternion, to an ulp.
    a, b = json.loads(first.stdout), json.loads(again.stdout)
    assert [[k for k in f] for f in a["frames"]] == [[k for k in f] for f in b["frames"]]
    assert [{k: v for k, v in f.items() if k != "transform_matrix"} for f in a["frames"]] == \
        [{k: v for k, v in f.items() if k != "transform_matrix"} for f in b["frames"]]
    np.testing.assert_allclose([f["transform_matrix"] for f in a["frames"]],
                               [f["transform_matrix"] for f in b["frames"]], atol=1e-15)
    # And nerfstudio's way back (RFU world, RUB camera → COLMAP's RDF, then inverted) is COLMAP's qvec again.
    c2w = run("convert", "--in-axes", "RFU/RUB", "--out-axes", "RDF/RDF", "--to", "pose", "--format", "json",
              "--precision", "exact", input=first.stdout)
    assert c2w.exit_code == 0, c2w.stderr
    back = run("convert", "--inverse", "--to", "quat", "--format", "csv", "--precision", "exact", input=c2w.stdout)
    assert back.exit_code == 0, back.stderr
    lines = back.stdout.splitlines()
    col = lines[0].split(",")
    got = np.array([[float(line.split(",")[col.index("transform_matrix." + k)]) for k in ("qw", "qx", "qy", "qz")]
                    for line in lines[1:]])
    want = np.array([img["qvec"] for img in model(5, seed=42)])
    np.testing.assert_allclose(np.abs(np.sum(got * want, axis=1)), 1, atol=1e-12)


def test_rows_of_poses_become_frames_as_they_are(tmp_path):
    """Rows that are no COLMAP model are taken as camera-to-world already:
    the 4×4 is their pose, their other columns the frame's keys."""
    R = Rotation.random(2, random_state=43)
    t = np.array([[1.0, 2.0, 3.0], [-1.0, 0.5, 2.0]])
    q = R.as_quat(scalar_first=True)
    csv = "file_path,tx,ty,tz,qw,qx,qy,qz\n" + "".join(
        f"img{i}.png,{','.join(repr(float(v)) for v in (*t[i], *q[i]))}\n" for i in range(2))
    out = run("convert", "--format", "nerf", "--precision", "exact", input=csv)
    assert out.exit_code == 0, out.stderr
    frames = json.loads(out.stdout)["frames"]
    for i, frame in enumerate(frames):
        M = np.eye(4)
        M[:3, :3], M[:3, 3] = R[i].as_matrix(), t[i]
        assert frame["file_path"] == f"img{i}.png"
        np.testing.assert_allclose(frame["transform_matrix"], M, atol=1e-12)


def test_what_the_user_says_beats_the_colmap_default(tmp_path):
    images = model(3, seed=44)
    path = tmp_path / "images.txt"
    path.write_text(images_txt(images))
    # --inverse alone: camera-to-world in COLMAP's own axes, no re-expression.
    out = run("convert", "--format", "nerf", "--inverse", "--precision", "exact", str(path))
    assert out.exit_code == 0, out.stderr
    for frame, img in zip(json.loads(out.stdout)["frames"], images):
        w2c = np.eye(4)
        w2c[:3, :3], w2c[:3, 3] = Rotation.from_quat(img["qvec"], scalar_first=True).as_matrix(), img["tvec"]
        np.testing.assert_allclose(frame["transform_matrix"], np.linalg.inv(w2c), atol=1e-12)
    bad = run("convert", "--format", "nerf", "--to", "quat", str(path))
    assert bad.exit_code == 2 and "--to pose" in bad.stderr
    bad = run("convert", "--format", "nerf", "m:1,0,0,0,0,1,0,0,0,0,1,0")
    assert bad.exit_code == 2 and "Traceback" not in bad.stderr
