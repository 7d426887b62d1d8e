"""COLMAP's images.bin (SPEC §18, issue 30 item 4), written here with struct
exactly as COLMAP's scripts/python/read_write_model.py ``write_images_binary``
writes it (colmap/colmap before 3ce7f45c9, BSD licence), and read back as
its ``read_images_binary`` reads it; binary input to a text reader is an
error that names what it found and echoes none of its bytes."""

import struct

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tests.cli_helpers import process, run


def write_next_bytes(fid, data, format_char_sequence, endian_character="<"):
    if isinstance(data, (list, tuple)):
        fid.write(struct.pack(endian_character + format_char_sequence, *data))
    else:
        fid.write(struct.pack(endian_character + format_char_sequence, data))


def write_images_binary(images, path):
    """read_write_model.py's writer, line for line (images: id, qvec, tvec,
    camera_id, name, xys, point3D_ids)."""
    with open(path, "wb") as fid:
        write_next_bytes(fid, len(images), "Q")
        for img in images:
            write_next_bytes(fid, img["id"], "i")
            write_next_bytes(fid, img["qvec"].tolist(), "dddd")
            write_next_bytes(fid, img["tvec"].tolist(), "ddd")
            write_next_bytes(fid, img["camera_id"], "i")
            for char in img["name"]:
                write_next_bytes(fid, char.encode("utf-8"), "c")
            write_next_bytes(fid, b"\x00", "c")
            write_next_bytes(fid, len(img["point3D_ids"]), "Q")
            for xy, p3d_id in zip(img["xys"], img["point3D_ids"]):
                write_next_bytes(fid, [*xy, p3d_id], "ddq")


def model(n, seed=0):
    rng = np.random.default_rng(seed)
    q = Rotation.random(n, random_state=seed).as_quat(scalar_first=True)
    images = []
    for i in range(n):
        k = i % 3  # 0, 1 or 2 points: an image with none has an empty POINTS2D line
        images.append({"id": 3 * i + 1, "qvec": q[i], "tvec": rng.normal(size=3), "camera_id": 1 + i % 2,
                       "name": f"frame_{i:05d}.png", "xys": rng.uniform(0, 640, size=(k, 2)),
                       "point3D_ids": np.arange(k) - 1})
    return images


def data_lines(text):
    return [line for line in text.split("\n")[:-1] if not line.startswith("#")]


@pytest.mark.parametrize("n", [4, 91, 123])  # 91 and 123 images: the count's first byte is '[' or '{'
def test_images_bin_reads_as_read_write_model_does(tmp_path, n):
    images = model(n, seed=n)
    path = tmp_path / "images.bin"
    write_images_binary(images, path)
    out = run("convert", "--to", "quat", "--precision", "exact", str(path))
    assert out.exit_code == 0, out.stderr
    lines = data_lines(out.stdout)
    assert len(lines) == 2 * n  # an image line and its POINTS2D line each, as images.txt
    for img, line, points in zip(images, lines[0::2], lines[1::2]):
        f = line.split(" ")
        assert int(f[0]) == img["id"] and int(f[8]) == img["camera_id"] and f[9] == img["name"]
        # The same quaternion, written with qw ≥ 0 (SPEC §1's canonical sign).
        np.testing.assert_allclose([float(v) for v in f[1:5]], np.sign(img["qvec"][0]) * img["qvec"], atol=1e-15)
        assert [float(v) for v in f[5:8]] == img["tvec"].tolist()  # passed through exactly
        want = [v for xy, i in zip(img["xys"], img["point3D_ids"]) for v in (*xy, i)]
        assert [float(v) for v in points.split()] == want


def test_images_bin_inverse_gives_the_camera_centres(tmp_path):
    images = model(5, seed=9)
    path = tmp_path / "images.bin"
    write_images_binary(images, path)
    out = run("convert", "--inverse", "--precision", "exact", str(path))
    assert out.exit_code == 0, out.stderr
    lines = data_lines(out.stdout)[0::2]
    for img, line in zip(images, lines):
        R = Rotation.from_quat(img["qvec"], scalar_first=True).as_matrix()  # world-to-camera
        centre = -R.T @ img["tvec"]
        np.testing.assert_allclose([float(v) for v in line.split(" ")[5:8]], centre, atol=1e-12)


def test_a_cut_images_bin_is_an_error_naming_the_format(tmp_path):
    path = tmp_path / "images.bin"
    write_images_binary(model(3), path)
    path.write_bytes(path.read_bytes()[:-30])
    out = run("convert", str(path))
    assert out.exit_code == 1 and "COLMAP images.bin: the file ends or breaks inside an image" in out.stderr
    assert out.stdout == ""


@pytest.mark.parametrize("blob", [b"\x89PNG\r\n\x1a\n" + bytes(range(256)) * 8,
                                  struct.pack("<Q", 2) + struct.pack("<iiQQ", 1, 1, 640, 480) + b"\0" * 64])
def test_binary_input_is_refused_without_echoing_its_bytes(blob):
    """A PNG, and a cameras.bin (no rotations): no row of bytes reaches the
    terminal, the error says what was expected."""
    out = process("convert", "--to", "euler", input=blob)
    assert out.returncode == 1 and out.stdout == b""
    err = out.stderr.decode()
    assert "the input is binary, not rows of text" in err and "images.bin" in err
    assert all(c.isprintable() or c == "\n" for c in err)
