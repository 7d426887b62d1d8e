"""``slerp --in-format gltf FILE --fps F [--animation NAME|INDEX]`` (SPEC
§18): a glTF animation sampled from 0 to its last key, one row per animated
node per sample (``time,node,tx,ty,tz,`` the rotation as --to asks,
``sx,sy,sz``), each channel by its own sampler's interpolation (glTF 2.0
Appendix C, :mod:`quatcli.core.channels`), the properties no channel targets
held at the node's own values."""

from __future__ import annotations

import sys
from dataclasses import replace

import numpy as np

from ..core.channels import sample_channel
from ..core.quaternion import from_scalar_last
from ..io.table import Block
from .runtime import DataError, Reporter, Settings, StreamOptions, emit, representation_blocks


def grid(end: float, fps: float) -> np.ndarray:
    """k/F for k = 0, 1, … while k/F is at most ``end`` (the last key's time
    within float32's rounding: key times are float32 in the file)."""
    count = int(np.floor(end * fps * (1 + 1e-7))) + 1
    return np.arange(count) / fps


def sample_animation(settings: Settings, reporter: Reporter, stream: StreamOptions, targets, hemisphere, *,
                     fps: float, animation: str | None) -> None:
    from ..io.formats.gltf_animation import read_animation
    from ..io.formats.gltf_data import GltfError

    sources = stream.sources or []
    if len(sources) > 1:
        raise DataError(f"--in-format gltf samples one file's animation, given {len(sources)} files")
    path = sources[0] if sources else None
    try:
        if path is None:
            data = sys.stdin.buffer.read()
        else:
            with open(path, "rb") as f:
                data = f.read()
        anim = read_animation(data, path, animation)
        times = grid(anim.end, fps)
        nodes = anim.nodes
        # (samples, nodes, n) for each property: the node's own value unless a channel says otherwise.
        props = {name: np.repeat(np.stack([anim.rest[n][i] for n in nodes])[None], len(times), axis=0)
                 for i, name in enumerate(("translation", "rotation", "scale"))}
        for c in anim.channels:
            try:
                props[c.path][:, nodes.index(c.node)] = sample_channel(c.times, c.values, c.interpolation, times,
                                                                       rotation=c.path == "rotation")
            except ValueError as exc:
                raise GltfError(f"glTF: animation {anim.name!r}: node {anim.node_names[c.node]}'s {c.path}: {exc}") \
                    from None
    except GltfError as exc:
        raise DataError(str(exc)) from None
    except (KeyError, IndexError, TypeError, AttributeError, ValueError) as exc:
        raise DataError(f"glTF: the document does not hold what it names ({type(exc).__name__}: {exc})") from None
    except OSError as exc:
        raise DataError(f"{path}: {exc.strerror}") from None
    rows = len(times) * len(nodes)
    q = from_scalar_last(props["rotation"].reshape(rows, 4))
    q = q / np.linalg.norm(q, axis=1, keepdims=True)  # quantized keys and lerps are near unit, not unit
    blocks, notes = representation_blocks(q, targets, settings.conv, hemisphere,
                                          translation=props["translation"].reshape(rows, 3))
    names = [[anim.node_names[n]] for n in nodes] * len(times)

    def label(row: int) -> str:
        return f"time {times[row // len(nodes)]:g}, node {names[row][0]}"

    for note in notes:
        reporter.note(label(note.row), note)
    emit([Block("time", ["time"], np.repeat(times, len(nodes))[:, None]), Block("text", ["node"], names),
          *blocks, Block("scale", ["sx", "sy", "sz"], props["scale"].reshape(rows, 3))],
         replace(settings, header=True), label)  # rows from a file: a header, as every stream's
