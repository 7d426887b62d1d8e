"""COLMAP images through ``slerp`` (SPEC §18): refused without
--time-column; with it, a valid images.txt, read back here as COLMAP's
scripts/python/read_write_model.py ``read_images_text`` reads it (its loop,
written out again: comments skipped, an image line then its POINTS2D line,
integer IDs, a dict by IMAGE_ID), keys as they were, new images after the
largest ID, and the cameras' centres C = −Rᵀt interpolated (scipy's Slerp
for the rotation), never TX,TY,TZ."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation, Slerp

from tests.cli_helpers import run
from tests.test_colmap_bin import model, write_images_binary
from tests.test_nerf_output import images_txt


def read_images_text(text):
    """read_write_model.py's read_images_text, on a string."""
    images = {}
    lines = iter(text.splitlines())
    for line in lines:
        line = line.strip()
        if len(line) > 0 and line[0] != "#":
            elems = line.split()
            image_id = int(elems[0])
            qvec = np.array(tuple(map(float, elems[1:5])))
            tvec = np.array(tuple(map(float, elems[5:8])))
            camera_id = int(elems[8])
            image_name = elems[9]
            elems = next(lines).split()
            xys = np.column_stack([tuple(map(float, elems[0::3])), tuple(map(float, elems[1::3]))])
            point3D_ids = np.array(tuple(map(int, elems[2::3])))
            images[image_id] = dict(id=image_id, qvec=qvec, tvec=tvec, camera_id=camera_id, name=image_name,
                                    xys=xys, point3D_ids=point3D_ids)
    return images


def centre(qvec, tvec):
    return -Rotation.from_quat(qvec, scalar_first=True).as_matrix().T @ tvec


def test_slerp_on_images_txt_needs_the_column_to_sample_by(tmp_path):
    path = tmp_path / "images.txt"
    path.write_text(images_txt(model(3, seed=50)))
    out = run("slerp", "--step", "1", str(path))
    assert out.exit_code == 2 and "--time-column IMAGE_ID" in out.stderr and out.stdout == ""


@pytest.mark.parametrize("source", ["txt", "bin"])
def test_resampled_images_txt_reads_back_as_colmap_reads_it(tmp_path, source):
    keys = model(5, seed=51)  # IDs 1, 4, 7, 10, 13; 0, 1 or 2 points each
    if source == "txt":
        path = tmp_path / "images.txt"
        path.write_text(images_txt(keys))
    else:
        path = tmp_path / "images.bin"
        write_images_binary(keys, path)
    out = run("slerp", "--time-column", "IMAGE_ID", "--step", "1", "--precision", "exact", str(path))
    assert out.exit_code == 0, out.stderr
    back = read_images_text(out.stdout)
    times = np.arange(1, 14)  # every IMAGE_ID from the first key's to the last's
    assert len(back) == len(times)
    key_ids = [k["id"] for k in keys]
    for k in keys:  # each key as it was, with its points
        got = back[k["id"]]
        np.testing.assert_allclose(got["qvec"], k["qvec"], atol=1e-15)
        np.testing.assert_allclose(got["tvec"], k["tvec"], atol=1e-15)
        np.testing.assert_allclose(got["xys"].reshape(-1, 2), k["xys"].reshape(-1, 2), atol=1e-12)
        assert got["point3D_ids"].tolist() == k["point3D_ids"].tolist() and got["name"] == k["name"]
    new = sorted(set(back) - set(key_ids))
    assert new == list(range(14, 14 + len(times) - len(keys)))  # integers after the largest key's
    rotations = Rotation.from_quat([k["qvec"] for k in keys], scalar_first=True)
    slerp = Slerp(key_ids, rotations)
    centres = np.array([centre(k["qvec"], k["tvec"]) for k in keys])
    # In the file's order: the new images between the keys, sampled at the IDs the keys do not have.
    order = [int(line.split()[0]) for line in out.stdout.splitlines()[4::2]]
    sampled = dict(zip(order, times))
    for image_id in new:
        got, time = back[image_id], sampled[image_id]
        assert got["point3D_ids"].size == 0 and got["xys"].size == 0
        R = Rotation.from_quat(got["qvec"], scalar_first=True)
        assert (slerp([time]).inv() * R).magnitude()[0] < 1e-9
        want_c = np.array([np.interp(time, key_ids, centres[:, j]) for j in range(3)])
        np.testing.assert_allclose(centre(got["qvec"], got["tvec"]), want_c, atol=1e-9)
        # The latest key's camera and name are held.
        latest = max(k for k in key_ids if k < time)
        assert got["camera_id"] == back[latest]["camera_id"] and got["name"] == back[latest]["name"]
    # Not TX,TY,TZ interpolated: the halfway image between the first two keys is elsewhere.
    mid = next(i for i in new if sampled[i] == 2)
    lerped = keys[0]["tvec"] + (keys[1]["tvec"] - keys[0]["tvec"]) / 3
    assert np.linalg.norm(back[mid]["tvec"] - lerped) > 1e-3
    # The count comment counts again.
    assert f"# Number of images: {len(times)}" in out.stdout and f"# Number of images: {len(keys)}" not in out.stdout


def test_at_times_and_their_edges(tmp_path):
    keys = model(3, seed=52)  # IDs 1, 4, 7
    path = tmp_path / "images.txt"
    path.write_text(images_txt(keys))
    out = run("slerp", "--time-column", "IMAGE_ID", "--at", "4,5.5", str(path))
    assert out.exit_code == 0, out.stderr
    back = read_images_text(out.stdout)
    assert sorted(back) == [4, 8]
    out = run("slerp", "--time-column", "IMAGE_ID", "--at", "9", str(path))
    assert out.exit_code == 1 and "--extrapolate hold" in out.stderr
    out = run("slerp", "--time-column", "IMAGE_ID", "--at", "9", "--extrapolate", "hold", str(path))
    assert out.exit_code == 0, out.stderr
    held = read_images_text(out.stdout)[8]
    np.testing.assert_allclose(centre(held["qvec"], held["tvec"]), centre(keys[2]["qvec"], keys[2]["tvec"]),
                               atol=1e-9)
    for args in (["--fps", "2"], ["--step", "1", "--to", "euler"], ["--step", "1", "--format", "csv"],
                 ["--step", "1", "--in-axes", "RDF", "--out-axes", "FLU"]):
        out = run("slerp", "--time-column", "IMAGE_ID", *args, str(path))
        assert out.exit_code == 2 and "Traceback" not in out.stderr, args


def test_on_stdin_from_a_pipe_and_from_a_file(tmp_path):
    """The format is found before the stream is read: from a pipe's first
    bytes (kept for the reader) and from a file on stdin (read in place)."""
    from tests.cli_helpers import process

    keys = model(3, seed=53)
    path = tmp_path / "images.txt"
    path.write_text(images_txt(keys))
    args = ("slerp", "--time-column", "IMAGE_ID", "--step", "1", "--precision", "exact")
    piped = process(*args, input=path.read_bytes())
    with open(path, "rb") as f:
        redirected = process(*args, stdin=f)
    for out in (piped, redirected):
        assert out.returncode == 0, out.stderr
        assert sorted(read_images_text(out.stdout.decode())) == [1, 4, 7, 8, 9, 10, 11]
    refused = process("slerp", "--step", "1", input=path.read_bytes())
    assert refused.returncode == 2 and b"--time-column" in refused.stderr
