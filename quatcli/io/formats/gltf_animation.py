"""A glTF 2.0 animation's channels, read for sampling (SPEC §18): each
channel's target node and property (``translation``, ``rotation``,
``scale``; ``weights`` are morph targets, no pose, and are skipped), its
sampler's interpolation, key times and values, from the document's
accessors (:mod:`.gltf_data`)."""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np

from .gltf_data import Buffers, GltfError, accessor, load
from .gltf import local_trs

PATHS = {"translation": 3, "rotation": 4, "scale": 3}


@dataclass
class Channel:
    node: int
    path: str
    interpolation: str
    times: np.ndarray
    values: np.ndarray


@dataclass
class Animation:
    name: str
    channels: list[Channel]
    #: Node names (the name, else the index) and their local translation, x,y,z,w rotation, scale.
    node_names: list[str]
    rest: list[tuple[np.ndarray, np.ndarray, np.ndarray]]

    @property
    def end(self) -> float:
        return max(float(c.times[-1]) for c in self.channels)

    @property
    def nodes(self) -> list[int]:
        """The animated nodes, in the document's order."""
        return sorted({c.node for c in self.channels})


def read_animation(data: bytes, path: str | None, choice: str | None) -> Animation:
    """The chosen animation (a name or an index; the only one when None) of
    the glTF or .glb bytes ``data``; ``path`` the file's (for buffers next
    to it), None on stdin."""
    doc, glb = load(data)
    animations = doc.get("animations") or []
    if not animations:
        raise GltfError("glTF: the file has no animations (convert --in-format gltf writes its nodes)")
    index = pick(animations, choice)
    anim = animations[index]
    buffers = Buffers(doc, glb, None if path is None else os.path.dirname(os.path.abspath(path)))
    nodes = doc.get("nodes") or []
    samplers = anim.get("samplers") or []
    channels, seen = [], set()
    for c in anim.get("channels") or []:
        target = c.get("target") or {}
        node, prop = target.get("node"), target.get("path")
        if node is None or prop == "weights" or prop not in PATHS:
            continue  # no node (an extension's target), morph weights, or a property no pose has
        if not isinstance(node, int) or not 0 <= node < len(nodes):
            raise GltfError(f"glTF: animation {index}: a channel targets node {node}, the file has {len(nodes)}")
        if (node, prop) in seen:
            raise GltfError(f"glTF: animation {index}: two channels target node {node}'s {prop}")
        seen.add((node, prop))
        sampler = samplers[c["sampler"]]
        interpolation = sampler.get("interpolation", "LINEAR")
        times = accessor(doc, buffers, sampler["input"])[:, 0]
        values = accessor(doc, buffers, sampler["output"])
        if values.shape[1] != PATHS[prop]:
            raise GltfError(f"glTF: animation {index}: node {node}'s {prop} needs {PATHS[prop]} numbers a key, "
                            f"its sampler's output has {values.shape[1]}")
        if prop == "rotation" and interpolation != "CUBICSPLINE":
            # Quantized keys (normalized integers) are unit only to within their rounding; slerp wants unit.
            norms = np.linalg.norm(values, axis=1, keepdims=True)
            if np.any(norms == 0):
                raise GltfError(f"glTF: animation {index}: node {node} has a rotation key of zero length")
            values = values / norms
        channels.append(Channel(node, prop, interpolation, times, values))
    if not channels:
        raise GltfError(f"glTF: animation {index} moves no node's translation, rotation or scale")
    return Animation(str(anim.get("name", index)), channels, [str(n.get("name", i)) for i, n in enumerate(nodes)],
                     [local_trs(n) for n in nodes])


def pick(animations: list, choice: str | None) -> int:
    """The index --animation names (a name first, else an index)."""
    names = [str(a.get("name", i)) for i, a in enumerate(animations)]
    listed = "; ".join(f"{i}: {n}" for i, n in enumerate(names))
    if choice is None:
        if len(animations) == 1:
            return 0
        raise GltfError(f"glTF: the file has {len(animations)} animations: name one with --animation NAME|INDEX "
                        f"({listed})")
    if choice in names:
        return names.index(choice)
    if choice.isdigit() and int(choice) < len(animations):
        return int(choice)
    raise GltfError(f"glTF: no animation {choice!r}: the file's animations are {listed}")
