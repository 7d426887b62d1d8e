"""glTF 2.0 nodes as rows (SPEC §18, issue 30 item 4): ``convert FILE.gltf``
writes one row a node: ``node`` (its name, else its index), ``parent`` (the
index of the node whose ``children`` list it, empty for a root), its local
translation ``tx,ty,tz``, rotation ``qx,qy,qz,qw`` (glTF's x, y, z, w, named
so) and scale ``sx,sy,sz``. A node's ``matrix`` (16 numbers, column-major,
glTF 2.0 §5.25) is decomposed into T·R·S; defaults are the spec's (no
translation, the identity, unit scale).

Not yet: animations (Appendix C's LINEAR, STEP, CUBICSPLINE sampling),
``--world`` (the parents composed), the binary .glb container.
"""

from __future__ import annotations

import csv
import io
import json

import numpy as np

from ..lines import BYTES_KEPT
from ..rows import Peeked
from . import Format, register

NAMES = ("node", "parent", "tx", "ty", "tz", "qx", "qy", "qz", "qw", "sx", "sy", "sz")


def looks_like_gltf(head: bytes) -> bool:
    """A JSON object whose first bytes name glTF's ``asset`` (with its
    ``version``, which the spec requires) and its nodes or scenes."""
    text = head.lstrip(b"\xef\xbb\xbf").lstrip()
    return text[:1] == b"{" and b'"asset"' in head and b'"version"' in head and \
        (b'"nodes"' in head or b'"scenes"' in head or b'"scene"' in head)


def trs_of_matrix(m: list[float]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A column-major 4×4's translation, x,y,z,w rotation and scale (a
    negative determinant is put in the x scale)."""
    from ...core.matrix import quat_from_matrix
    from ...core.quaternion import to_scalar_last

    M = np.asarray(m, dtype=np.float64).reshape(4, 4).T  # glTF stores columns first
    A = M[:3, :3]
    s = np.linalg.norm(A, axis=0)
    if np.linalg.det(A) < 0:
        s[0] = -s[0]
    if np.any(s == 0):
        raise ValueError("a node matrix with a zero scale has no rotation")
    q = to_scalar_last(quat_from_matrix(A / s, check=False))
    return M[:3, 3], q, s


def node_rows(doc: dict) -> list[list[str]]:
    """The document's nodes as rows of NAMES."""
    nodes = doc.get("nodes") or []
    parent = {c: i for i, n in enumerate(nodes) for c in n.get("children", [])}
    rows = []
    for i, n in enumerate(nodes):
        if "matrix" in n:
            t, q, s = trs_of_matrix(n["matrix"])
        else:
            t = np.asarray(n.get("translation", [0.0, 0.0, 0.0]), dtype=np.float64)
            q = np.asarray(n.get("rotation", [0.0, 0.0, 0.0, 1.0]), dtype=np.float64)
            s = np.asarray(n.get("scale", [1.0, 1.0, 1.0]), dtype=np.float64)
        rows.append([str(n.get("name", i)), str(parent.get(i, "")),
                     *(repr(float(v)) for v in (*t, *q, *s))])
    return rows


def as_rows(stream) -> Peeked:
    """The glTF document as delimited rows with a header, for the row reader."""
    text = stream.read().decode("utf-8", BYTES_KEPT)
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ValueError(f"glTF: line {exc.lineno}: not JSON: {exc.msg} at column {exc.colno}") from None
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(NAMES)
    writer.writerows(node_rows(doc))
    return Peeked(io.BytesIO(b""), out.getvalue().encode("utf-8", BYTES_KEPT))


register(Format("gltf", looks_like_gltf, rewrite=as_rows))
