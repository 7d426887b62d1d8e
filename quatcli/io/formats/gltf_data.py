"""glTF 2.0's containers and binary data (SPEC §18): a ``.gltf`` JSON
document or a ``.glb`` (a 12-byte header ``glTF``, version 2, length; a JSON
chunk; an optional BIN chunk, glTF 2.0 §4.4), its buffers (the GLB's BIN
chunk, base64 ``data:`` URIs, or files named relative to the document), and
accessors read as float64 (glTF 2.0 §3.6.2: ``byteStride`` from the buffer
view, normalized integers decoded as §3.11 says, sparse accessors applied)."""

from __future__ import annotations

import base64
import binascii
import json
import os
import struct
from urllib.parse import unquote

import numpy as np

GLB_MAGIC = b"glTF"
_JSON_CHUNK, _BIN_CHUNK = 0x4E4F534A, 0x004E4942
#: componentType → numpy dtype (little-endian, glTF 2.0 §3.6.2.2).
COMPONENTS = {5120: "<i1", 5121: "<u1", 5122: "<i2", 5123: "<u2", 5125: "<u4", 5126: "<f4"}
WIDTHS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}


class GltfError(ValueError):
    """A glTF file that does not say what the reader needs, with what was found."""


def looks_like_glb(head: bytes) -> bool:
    return head[:4] == GLB_MAGIC and len(head) >= 12 and struct.unpack_from("<I", head, 4)[0] == 2


def load(data: bytes) -> tuple[dict, bytes | None]:
    """The document and the GLB's BIN chunk (None for a ``.gltf``)."""
    if data[:4] == GLB_MAGIC:
        return _glb(data)
    try:
        return json.loads(data.decode("utf-8-sig")), None
    except UnicodeDecodeError:
        raise GltfError("glTF: neither JSON nor a .glb container (its first bytes are not 'glTF')") from None
    except json.JSONDecodeError as exc:
        raise GltfError(f"glTF: line {exc.lineno}: not JSON: {exc.msg} at column {exc.colno}") from None


def _glb(data: bytes) -> tuple[dict, bytes | None]:
    if len(data) < 20:
        raise GltfError(f"glb: a 12-byte header and a JSON chunk expected, found {len(data)} bytes")
    _, version, length = struct.unpack_from("<4sII", data, 0)
    if version != 2:
        raise GltfError(f"glb: container version 2 expected, found {version}")
    if length > len(data):
        raise GltfError(f"glb: the header says {length} bytes, the file has {len(data)}")
    doc, binary, at = None, None, 12
    while at + 8 <= length:
        size, kind = struct.unpack_from("<II", data, at)
        chunk = data[at + 8:at + 8 + size]
        if len(chunk) < size:
            raise GltfError(f"glb: a chunk at byte {at} says {size} bytes, {len(chunk)} are left")
        if doc is None:
            if kind != _JSON_CHUNK:
                raise GltfError(f"glb: the first chunk must be JSON (0x4E4F534A), found 0x{kind:08X}")
            try:
                doc = json.loads(chunk.decode("utf-8"))
            except (UnicodeDecodeError, json.JSONDecodeError) as exc:
                raise GltfError(f"glb: the JSON chunk is not JSON: {exc}") from None
        elif kind == _BIN_CHUNK and binary is None:
            binary = chunk
        at += 8 + size + (-size % 4)  # chunks are 4-byte aligned
    if doc is None:
        raise GltfError("glb: no JSON chunk")
    return doc, binary


class Buffers:
    """The document's buffers, each loaded on first use: ``base`` is the
    directory its relative URIs name files in (None: the document came on
    stdin, and an external buffer is an error saying so)."""

    def __init__(self, doc: dict, glb_binary: bytes | None, base: str | None):
        self.doc, self.glb, self.base = doc, glb_binary, base
        self._loaded: dict[int, bytes] = {}

    def __getitem__(self, index: int) -> bytes:
        if index not in self._loaded:
            self._loaded[index] = self._load(index)
        return self._loaded[index]

    def _load(self, index: int) -> bytes:
        buffers = self.doc.get("buffers") or []
        if not 0 <= index < len(buffers):
            raise GltfError(f"glTF: buffer {index} named, the document has {len(buffers)}")
        uri = buffers[index].get("uri")
        if uri is None:
            if self.glb is None:
                raise GltfError(f"glTF: buffer {index} has no uri and the file is no .glb with a BIN chunk")
            return self.glb
        if uri.startswith("data:"):
            try:
                return base64.b64decode(uri.split(",", 1)[1], validate=True)
            except (IndexError, binascii.Error) as exc:
                raise GltfError(f"glTF: buffer {index}'s data: URI is not base64 ({exc})") from None
        if self.base is None:
            raise GltfError(f"glTF: buffer {index} is the file {uri!r}: give the .gltf as FILE (not on stdin) "
                            "so that files next to it are found")
        path = os.path.join(self.base, unquote(uri))
        try:
            with open(path, "rb") as f:
                return f.read()
        except OSError as exc:
            raise GltfError(f"glTF: buffer {index}: cannot read {path}: {exc.strerror}") from None


def accessor(doc: dict, buffers: Buffers, index: int) -> np.ndarray:
    """Accessor ``index``'s elements as float64 (count, width): normalized
    integers decoded per glTF 2.0 §3.11 (unsigned c/(2ⁿ−1), signed
    max(c/(2ⁿ⁻¹−1), −1)), others as their numbers."""
    accessors = doc.get("accessors") or []
    if not isinstance(index, int) or not 0 <= index < len(accessors):
        raise GltfError(f"glTF: accessor {index} named, the document has {len(accessors)}")
    acc = accessors[index]
    ctype, kind, count = acc.get("componentType"), acc.get("type"), acc.get("count", 0)
    if ctype not in COMPONENTS or kind not in WIDTHS:
        raise GltfError(f"glTF: accessor {index}: componentType {ctype} and type {kind!r} are not ones glTF 2.0 has")
    dtype, width = np.dtype(COMPONENTS[ctype]), WIDTHS[kind]
    if "bufferView" in acc:
        view = doc["bufferViews"][acc["bufferView"]]
        data = buffers[view["buffer"]]
        start = view.get("byteOffset", 0) + acc.get("byteOffset", 0)
        stride = view.get("byteStride") or dtype.itemsize * width
        need = start + (count - 1) * stride + dtype.itemsize * width if count else start
        if need > view.get("byteOffset", 0) + view.get("byteLength", 0) or need > len(data):
            raise GltfError(f"glTF: accessor {index} reads bytes up to {need}, past its buffer view or buffer")
        raw = np.ndarray((count, width), dtype=dtype, buffer=data, offset=start, strides=(stride, dtype.itemsize))
        values = raw.astype(np.float64)
    else:
        values = np.zeros((count, width))  # glTF 2.0 §3.6.2.3: no buffer view reads as zeros
    if "sparse" in acc:
        sparse = acc["sparse"]
        at = _plain(doc, buffers, sparse["indices"], sparse["count"], 1).astype(np.int64)[:, 0]
        values[at] = _plain(doc, buffers, sparse["values"], sparse["count"], width, ctype)
    if acc.get("normalized") and ctype != 5126:
        values = normalized(values, ctype)
    return values


def _plain(doc, buffers, part: dict, count: int, width: int, ctype: int | None = None) -> np.ndarray:
    dtype = np.dtype(COMPONENTS[ctype if ctype is not None else part["componentType"]])
    view = doc["bufferViews"][part["bufferView"]]
    start = view.get("byteOffset", 0) + part.get("byteOffset", 0)
    return np.frombuffer(buffers[view["buffer"]], dtype=dtype, count=count * width,
                         offset=start).reshape(count, width).astype(np.float64)


def normalized(values: np.ndarray, ctype: int) -> np.ndarray:
    """Normalized integer components as floats (glTF 2.0 §3.11)."""
    dtype = np.dtype(COMPONENTS[ctype])
    top = float(np.iinfo(dtype).max)
    return np.maximum(values / top, -1.0) if dtype.kind == "i" else values / top
