"""glTF 2.0 nodes as rows (SPEC §18, issue 30 item 4): ``convert FILE.gltf``
writes one row a node: ``node`` (its name, else its index), ``parent`` (the
index of the node whose ``children`` list it, empty for a root), its local
translation ``tx,ty,tz``, rotation ``qx,qy,qz,qw`` (glTF's x, y, z, w, named
so) and scale ``sx,sy,sz``. A node's ``matrix`` (16 numbers, column-major,
glTF 2.0 §5.25) is decomposed into T·R·S; defaults are the spec's (no
translation, the identity, unit scale).

``convert --world`` composes the parents (world = parent_world · local, as
4×4 matrices, then decomposed again); a ``.glb`` is read as its JSON chunk.
Animations are sampled by ``slerp`` (:mod:`.gltf_animation`).
"""

from __future__ import annotations

import csv
import io
import json

import numpy as np

from ..lines import BYTES_KEPT
from ..rows import Peeked
from . import Format, register
from .gltf_data import GltfError, load, looks_like_glb

NAMES = ("node", "parent", "tx", "ty", "tz", "qx", "qy", "qz", "qw", "sx", "sy", "sz")


def looks_like_gltf(head: bytes) -> bool:
    """A JSON object whose first bytes name glTF's ``asset`` (with its
    ``version``, which the spec requires) and its nodes or scenes."""
    if looks_like_glb(head):
        return True
    text = head.lstrip(b"\xef\xbb\xbf").lstrip()
    return text[:1] == b"{" and b'"asset"' in head and b'"version"' in head and \
        (b'"nodes"' in head or b'"scenes"' in head or b'"scene"' in head)


def trs_of_matrix(m: list[float]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A column-major 4×4's translation, x,y,z,w rotation and scale (a
    negative determinant is put in the x scale)."""
    if not isinstance(m, list) or len(m) != 16:
        raise GltfError(f"glTF: a node matrix has 16 numbers, found {m!r:.60}")
    return trs_of(np.asarray(m, dtype=np.float64).reshape(4, 4).T)  # glTF stores columns first


def trs_of(M: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A 4×4 (rows first) as T·R·S: translation, x,y,z,w rotation, scale."""
    from ...core.quaternion import to_scalar_last
    from ...core.trs import trs_from_matrix

    try:
        t, q, s = trs_from_matrix(M[None])
    except ValueError as exc:
        raise GltfError(f"glTF: a node matrix: {str(exc).split(': ', 1)[1]}") from None
    return t[0], to_scalar_last(q[0]), s[0]


def matrix_of(t, q, s) -> np.ndarray:
    """T·R·S as a 4×4 (rows first), q in glTF's x, y, z, w."""
    from ...core.matrix import matrix_from_quat

    M = np.eye(4)
    M[:3, :3] = matrix_from_quat(np.asarray(q, dtype=np.float64), scalar_last=True) * np.asarray(s)
    M[:3, 3] = t
    return M


def local_trs(node: dict) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A node's local translation, x,y,z,w rotation and scale (the spec's defaults)."""
    if "matrix" in node:
        return trs_of_matrix(node["matrix"])
    out = []
    for key, default in (("translation", [0.0, 0.0, 0.0]), ("rotation", [0.0, 0.0, 0.0, 1.0]),
                         ("scale", [1.0, 1.0, 1.0])):
        value = node.get(key, default)
        if not isinstance(value, list) or len(value) != len(default) or \
                not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
            raise GltfError(f"glTF: a node's {key} is {len(default)} numbers, found {json.dumps(value)[:60]}")
        out.append(np.asarray(value, dtype=np.float64))
    return out[0], out[1], out[2]


def parents(nodes: list) -> dict[int, int]:
    """Each child's parent index; a node listed by two parents, or a cycle, is an error."""
    parent: dict[int, int] = {}
    for i, n in enumerate(nodes):
        for c in n.get("children", []):
            if c in parent:
                raise GltfError(f"glTF: node {c} is a child of nodes {parent[c]} and {i}: a node has one parent")
            parent[c] = i
    for i in range(len(nodes)):
        seen, at = {i}, i
        while at in parent:
            at = parent[at]
            if at in seen:
                raise GltfError(f"glTF: node {i}'s parents make a cycle")
            seen.add(at)
    return parent


def world_matrices(nodes: list, local: list[np.ndarray]) -> list[np.ndarray]:
    """Each node's world 4×4: parent_world · local, from the roots down."""
    parent = parents(nodes)
    world: dict[int, np.ndarray] = {}

    def of(i: int) -> np.ndarray:
        if i not in world:
            world[i] = local[i] if i not in parent else of(parent[i]) @ local[i]
        return world[i]

    return [of(i) for i in range(len(nodes))]


def node_rows(doc: dict, *, world: bool = False) -> list[list[str]]:
    """The document's nodes as rows of NAMES: local TRS, or (``world``)
    the parents' composed in."""
    nodes = doc.get("nodes") or []
    parent = parents(nodes)
    trs = [local_trs(n) for n in nodes]
    if world:
        trs = [trs_of(M) for M in world_matrices(nodes, [matrix_of(*x) for x in trs])]
    return [[str(n.get("name", i)), str(parent.get(i, "")), *(repr(float(v)) for v in np.concatenate(trs[i]))]
            for i, n in enumerate(nodes)]


def as_rows(stream, *, world: bool = False) -> Peeked:
    """The glTF document (or .glb) as delimited rows with a header, for the row reader."""
    try:
        doc, _ = load(stream.read())
        rows = node_rows(doc, world=world)
    except GltfError as exc:
        raise ValueError(str(exc)) from None
    except (KeyError, IndexError, TypeError, AttributeError, ValueError) as exc:
        raise ValueError(f"glTF: the document does not hold what it names ({type(exc).__name__}: {exc})") from None
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(NAMES)
    writer.writerows(rows)
    return Peeked(io.BytesIO(b""), out.getvalue().encode("utf-8", BYTES_KEPT))


register(Format("gltf", looks_like_gltf, rewrite=as_rows, binary=True))
#: ``convert --world``: the same nodes, the parents composed; never detected, only named.
register(Format("gltf-world", lambda head: False, rewrite=lambda stream: as_rows(stream, world=True), binary=True))
