"""COLMAP's ``images.bin``, read as COLMAP's ``read_write_model.py``
(``read_images_binary``) reads it, and binary input refused by the text
readers (SPEC §18).

The file is little-endian: the number of images (uint64), then for each
image its ID (int32), QW, QX, QY, QZ and TX, TY, TZ (float64: the
world-to-camera rotation and translation), its CAMERA_ID (int32), its NAME
ending in a NUL byte, the number of its 2-D points (uint64) and for each
X, Y (float64) and POINT3D_ID (int64, −1 for none). The images become the
lines of an ``images.txt`` (the form COLMAP's model_converter writes) for
:class:`~.colmap.ColmapRowReader`: the output is a valid images.txt.
"""

from __future__ import annotations

import io
import math
import struct

import numpy as np

from . import Format, register
from .colmap import HEADER, ColmapRowReader

_IMAGE = struct.Struct("<idddddddi")  # 64 bytes: IMAGE_ID, QW…QZ, TX…TZ, CAMERA_ID
_POINT = np.dtype([("x", "<f8"), ("y", "<f8"), ("id", "<i8")])
#: Names longer than this are no image's (the signature gives up).
_NAME_BYTES = 4096


class BinaryInputError(ValueError):
    """Binary input where rows of text were expected."""


def _first_image(head: bytes) -> bool:
    if len(head) < 8 + _IMAGE.size + 1:
        return False
    count = struct.unpack_from("<Q", head)[0]
    if not 0 < count < 1 << 32:
        return False
    _, qw, qx, qy, qz, tx, ty, tz, _ = _IMAGE.unpack_from(head, 8)
    if not all(math.isfinite(v) for v in (qw, qx, qy, qz, tx, ty, tz)):
        return False
    if abs(math.sqrt(qw * qw + qx * qx + qy * qy + qz * qz) - 1) > 1e-3:
        return False
    name = head[8 + _IMAGE.size:8 + _IMAGE.size + _NAME_BYTES]
    end = name.find(b"\0")
    if end <= 0:
        return False
    try:
        return name[:end].decode("utf-8").isprintable()
    except UnicodeDecodeError:
        return False


def looks_like_images_bin(head: bytes) -> bool:
    """Whether the first bytes read as images.bin: a count, then an image
    whose quaternion has norm 1 and whose name is printable UTF-8."""
    return _first_image(head)


def images_txt(data: bytes) -> bytes:
    """images.bin's images as images.txt's lines (numbers in their shortest
    exact form, so nothing is lost), after COLMAP's comment header."""
    try:
        count = struct.unpack_from("<Q", data)[0]
        at, lines = 8, ["# Image list with two lines of data per image:",
                        "#   " + ", ".join(HEADER), "#   POINTS2D[] as (X, Y, POINT3D_ID)",
                        f"# Number of images: {count}"]
        for _ in range(count):
            image_id, qw, qx, qy, qz, tx, ty, tz, camera_id = _IMAGE.unpack_from(data, at)
            at += _IMAGE.size
            end = data.index(b"\0", at)
            name = data[at:end].decode("utf-8")
            at = end + 1
            n = struct.unpack_from("<Q", data, at)[0]
            at += 8
            points = np.frombuffer(data, dtype=_POINT, count=n, offset=at)
            at += n * _POINT.itemsize
            lines.append(" ".join([str(image_id), *map(repr, (qw, qx, qy, qz, tx, ty, tz)), str(camera_id), name]))
            lines.append(" ".join(f"{x!r} {y!r} {i}" for x, y, i in zip(points["x"].tolist(), points["y"].tolist(),
                                                                        points["id"].tolist())))
    except (struct.error, ValueError, UnicodeDecodeError) as exc:
        raise BinaryInputError(f"COLMAP images.bin: the file ends or breaks inside an image ({exc}); "
                               "expected the layout of COLMAP's read_write_model.py") from None
    return ("\n".join(lines) + "\n").encode("utf-8")


def open_images_bin(stream, *, line_buffered: bool = False, **_) -> ColmapRowReader:
    return ColmapRowReader(io.BytesIO(images_txt(stream.read())), line_buffered=line_buffered)


#: The first bytes of binary files people pipe by mistake: PNG, JPEG, gzip, zip, a ROS 1 bag, SQLite (a ROS 2 bag).
BINARY_MAGIC = (b"\x89PNG", b"\xff\xd8\xff", b"\x1f\x8b", b"PK\x03\x04", b"#ROSBAG", b"SQLite format 3\0")


def refuse_binary(head: bytes) -> None:
    """Binary input to a text reader: an error naming what it looks like,
    never its bytes (they would be echoed to the terminal in a row's error)."""
    first = head[:4096]
    # A NUL or a control byte inside a text field is data (SPEC §5 passes it through);
    # binary files show runs of NULs (a little-endian count's high bytes) or a known magic.
    if b"\0\0\0\0" not in first and not first.startswith(BINARY_MAGIC):
        return
    raise BinaryInputError("the input is binary, not rows of text (NUL runs or a binary signature in its first "
                           f"{min(len(head), 4096)} bytes); quatcli reads text rows, JSON, COLMAP images.txt and "
                           "images.bin (an image count, then images whose quaternions have norm 1)")


register(Format("colmap-bin", looks_like_images_bin, open_images_bin))
