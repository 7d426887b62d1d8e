"""``--format nerf`` (SPEC §18): rows written as a NeRF ``transforms.json``
document, ``{"frames": [{"file_path": …, "transform_matrix": 4×4, …}]}``,
the 4×4 rows first (camera-to-world in OpenGL camera axes: the command's
plan puts the poses so, :func:`colmap_to_nerf` for COLMAP's). Reading a
transforms.json or camera_path.json is :mod:`.jsonrows`'s; this writes one
from rows that are no such document (COLMAP's images.txt, a CSV of poses).

Columns map to a frame's keys as nerfstudio's ``colmap_to_json`` writes them:
COLMAP's ``NAME`` is ``file_path``, ``IMAGE_ID`` is ``colmap_im_id``; the
other columns keep their names; COLMAP's POINTS2D lines are left out (a
frame has no such key).
"""

from __future__ import annotations

from .jsonshape import POSE_NAMES, Shape, ShapeWriter

#: COLMAP's column names → nerfstudio's frame keys (colmap_utils.colmap_to_json).
RENAMED = {"NAME": "file_path", "IMAGE_ID": "colmap_im_id"}
#: The axes nerfstudio's colmap_to_json changes COLMAP's poses between, after inverting them:
#: OpenCV's camera (RDF) to OpenGL's (RUB), the world's y and z swapped and z negated (RDF → RFU).
COLMAP_AXES = ("RDF/RDF", "RFU/RUB")


class NerfWriter(ShapeWriter):
    """A ShapeWriter whose shape is a transforms.json document, indented as
    nerfstudio writes it (4 spaces)."""

    def __init__(self, names: list[str], out, precision: int | None):
        missing = [n for n in POSE_NAMES if n not in names]
        if missing:
            raise ValueError(f"--format nerf writes each row's transform_matrix: the rows need a pose (--to pose), "
                             f"missing {', '.join(missing)}")
        keyed = [f"transform_matrix.{n}" if n in POSE_NAMES else RENAMED.get(n, n) for n in names]
        shape = Shape("document", records="frames", skeleton={"frames": None}, indent=4,
                      strings={"file_path"}, packed={"transform_matrix": "4x4"}, names=set(keyed))
        super().__init__(shape, keyed, out, precision)

    def _objects(self, blocks) -> list[dict]:
        first = ("file_path", "transform_matrix")  # in nerfstudio's order, then the rest as they came
        return [{**{k: o[k] for k in first if k in o}, **{k: v for k, v in o.items() if k not in first}}
                for o in super()._objects(blocks)]


def nerf_writer(names: list[str], out, precision: int | None) -> NerfWriter:
    return NerfWriter(names, out, precision)
