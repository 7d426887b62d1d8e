"""The shape of a JSON input (SPEC §18), kept so that JSON in is JSON out
as it came: JSON lines stay lines, an array an array, one object one
object, and a document (``transforms.json``'s ``frames`` beside its other
keys) a document with its other keys where they were. Rows are flattened
by :mod:`.jsonrows` into dotted names (``orientation.x``), indexed names
(``tags[0]``) and, for nested number arrays, a matrix's own names by its
shape (``transform_matrix.r11`` … ``.tz``); :func:`nest` puts them back.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field

#: A 3×4 or 4×4 matrix's names in row order (a pose: quatcli's own names).
POSE_NAMES = ("r11", "r12", "r13", "tx", "r21", "r22", "r23", "ty", "r31", "r32", "r33", "tz")
MATRIX_NAMES = ("r11", "r12", "r13", "r21", "r22", "r23", "r31", "r32", "r33")
#: The lists of records the formats name, looked for in this order.
RECORD_KEYS = ("frames", "camera_path")


@dataclass
class Shape:
    """How the input was laid out: ``kind`` is "lines", "array", "object"
    or "document"; a document's ``skeleton`` is its top-level object with
    the records' list under ``records``; ``strings`` are the flattened
    names whose first values were JSON strings (written back as strings,
    whatever they look like); ``packed`` maps a nested array's prefix to
    how it was spelled (4×4, 3×4, 3×3, or quatcli's own keys)."""

    kind: str
    records: str | None = None
    skeleton: dict | None = None
    indent: int | None = None
    strings: set[str] = field(default_factory=set)
    packed: dict[str, str] = field(default_factory=dict)
    #: quatcli's own keys (``quat``, ``matrix``, …) by the prefix they stood under.
    own: dict[str, list[str]] = field(default_factory=dict)
    scalar_last: bool = False
    #: A quaternion object's own keys by its prefix ({"orientation": ["x", "y", "z", "w"]}).
    quat_keys: dict[str, list[str]] = field(default_factory=dict)
    #: The input's flattened names: an own key is packed for names the input did not have.
    names: set[str] = field(default_factory=set)


def _numbers(x, n: int) -> bool:
    return isinstance(x, list) and len(x) == n and all(
        isinstance(a, (int, float)) and not isinstance(a, bool) for a in x)


#: Flat lists of 16 numbers that are a 4×4 row by row, by their key:
#: nerfstudio's camera_path.json ``camera_to_world``.
FLAT_POSES = ("camera_to_world",)


def matrix_shape(value, key: str = "") -> str | None:
    """"4x4", "3x4" or "3x3" for a nested list of numbers of that shape
    (rows first, as nerf's ``transform_matrix`` and quatcli's ``matrix``
    are written), "flat4x4" for nerfstudio's ``camera_to_world``, else None:
    such arrays are matrices, never quaternions."""
    if key in FLAT_POSES and _numbers(value, 16):
        return "flat4x4"
    if isinstance(value, list) and len(value) in (3, 4) and isinstance(value[0], list) and \
            all(_numbers(r, len(value[0])) for r in value):
        cols = len(value[0])
        shape = f"{len(value)}x{cols}"
        return shape if shape in ("4x4", "3x4", "3x3") else None
    return None


def matrix_fields(value, shape: str) -> tuple[list[str], list]:
    """The names and numbers of a matrix of :func:`matrix_shape`'s shape;
    a 4×4's last row must be 0, 0, 0, 1 (it is not kept: it is written
    back so)."""
    if shape == "3x3":
        return list(MATRIX_NAMES), [a for row in value for a in row]
    if shape == "flat4x4":
        value = [value[0:4], value[4:8], value[8:12], value[12:16]]
        shape = "4x4"
    if shape == "4x4" and [float(a) for a in value[3]] != [0.0, 0.0, 0.0, 1.0]:
        raise ValueError(f"a 4×4 matrix's last row must be 0, 0, 0, 1, found {', '.join(map(str, value[3]))}")
    return list(POSE_NAMES), [a for row in value[:3] for a in row]


_PART = re.compile(r"\[(\d+)\]|\.?([^.\[]+)")


def path(name: str) -> list[str | int]:
    """A flattened name's path: ``a.b[2].c`` → ['a', 'b', 2, 'c']."""
    return [int(i) if i else k for i, k in _PART.findall(name)]


_OWN = {"matrix": MATRIX_NAMES, "rotvec": ("rx", "ry", "rz"), "point": ("x", "y", "z")}


_EULER = re.compile(r"^[XYZxyz][123]$")


def _own(node: dict, keys: list[str], shape: Shape, prefix: str) -> dict:
    """quatcli's own keys spelled again as they came ({"quat": [w, x, y, z]}),
    and for the names a command wrote (no input's), as SPEC §5 spells them."""
    scalar_last = shape.scalar_last
    spelled = {**_OWN, "quat": ("qx", "qy", "qz", "qw") if scalar_last else ("qw", "qx", "qy", "qz"),
               "axis_angle": ("ax", "ay", "az", "angle")}
    dot = f"{prefix}." if prefix else ""
    fresh = [own for own, names in spelled.items() if own not in keys and own != "point"
             and all(n in node for n in names) and not any(dot + n in shape.names for n in names)]
    keys = list(keys) + fresh
    euler = sorted((k for k in node if isinstance(k, str) and _EULER.match(k) and dot + k not in shape.names),
                   key=lambda k: k[1])
    out, done = {}, set()
    for k, v in node.items():
        if len(euler) == 3 and k in euler:
            if "euler" not in done:
                out["euler"] = {"seq": json.dumps("".join(e[0] for e in euler)), "angles": [node[e] for e in euler]}
                done.add("euler")
            continue
        for own in keys:
            names = spelled.get(own, ())
            if k in names and all(n in node for n in names):
                if own not in done:
                    values = [node[n] for n in names]
                    out[own] = ([values[0:3], values[3:6], values[6:9]] if own == "matrix" else
                                {"axis": values[:3], "angle": values[3]} if own == "axis_angle" else values)
                    done.add(own)
                break
        else:
            out[k] = v
    return out


def _pack(node: dict, shape: Shape, prefix: str):
    """A nested object's values back in the arrays they came from."""
    spelled = shape.packed.get(prefix)
    theirs = shape.quat_keys.get(prefix)
    if theirs is not None and all(n in node for n in ("qw", "qx", "qy", "qz")):
        # {x, y, z, w} comes back under its own keys, in its own order (SPEC §18).
        mine = dict(zip(("w", "x", "y", "z"), ("qw", "qx", "qy", "qz")))
        values = {k: node[mine[k]] for k in theirs}
        node = {**{k: v for k, v in node.items() if k not in mine.values() or k == "qw"}}
        node = {kk: vv for k, v in node.items() for kk, vv in (values.items() if k == "qw" else [(k, v)])}
    elif theirs is not None and all(n in node for n in theirs):
        # Its own keys written in the switches' order (a CSV's rule): back in the input's.
        first = next(k for k in node if k in theirs)
        node = {kk: vv for k, v in node.items() if k not in theirs or k == first
                for kk, vv in ([(t, node[t]) for t in theirs] if k == first else [(k, v)])}
    node = _own(node, shape.own.get(prefix, []), shape, prefix)
    for k, v in list(node.items()):
        if isinstance(v, dict):
            node[k] = _pack(v, shape, f"{prefix}.{k}" if prefix else str(k))
    if spelled == "flat4x4" and set(node) == set(POSE_NAMES):
        return [node[n] for n in POSE_NAMES] + ["0", "0", "0", "1"]
    if spelled in ("4x4", "3x4") and set(node) == set(POSE_NAMES):
        rows = [[node[n] for n in POSE_NAMES[i:i + 4]] for i in (0, 4, 8)]
        return rows + [["0", "0", "0", "1"]] if spelled == "4x4" else rows
    if spelled == "3x3" and all(n in node for n in MATRIX_NAMES) and len(node) == 9:
        return [[node[n] for n in MATRIX_NAMES[i:i + 3]] for i in (0, 3, 6)]
    if node and all(isinstance(k, int) for k in node):
        return [node[i] for i in sorted(node)]
    return node


def nest(names: list[str], literals: list[str], shape: Shape) -> dict:
    """One row's flattened names and JSON literals as the nested object
    they were read from."""
    root: dict = {}
    for name, literal in zip(names, literals):
        parts = path(name)
        node = root
        for part in parts[:-1]:
            node = node.setdefault(part, {})
            if not isinstance(node, dict):  # a name that is both a value and a group: keep it flat
                node = root
                parts = [name]
                break
        node[parts[-1]] = literal
    return _pack(root, shape, "")


def dump(value, indent: int | None, level: int = 0) -> str:
    """JSON text of a nested value whose leaves are JSON literals already
    (numbers as the writer formatted them)."""
    if isinstance(value, str):
        return value
    pad = "" if indent is None else "\n" + " " * (indent * (level + 1))
    end = "" if indent is None else "\n" + " " * (indent * level)
    sep = ", " if indent is None else ","
    if isinstance(value, list):
        if all(isinstance(v, str) for v in value):  # a row of numbers on one line, as people write matrices
            return "[" + ", ".join(value) + "]"
        return "[" + sep.join(pad + dump(v, indent, level + 1) for v in value) + end + "]"
    items = [pad + json.dumps(str(k)) + ": " + dump(v, indent, level + 1) for k, v in value.items()]
    return "{" + sep.join(items) + end + "}" if items else "{}"


def document_parts(shape: Shape) -> tuple[str, str, int]:
    """The document's text before and after its records' list, and the
    records' indentation level."""
    marker = "\x00records\x00"
    skeleton = dict(shape.skeleton or {})
    skeleton[shape.records] = marker
    text = json.dumps(skeleton, indent=shape.indent, ensure_ascii=False)
    before, after = text.split(json.dumps(marker), 1)
    return before, after, 1


class ShapeWriter:
    """Writes a stream's rows as JSON in the input's shape, a chunk at a
    time (a document's text before its records first, after them at the
    close; one object is held until the close, to be written bare)."""

    def __init__(self, shape: Shape, names: list[str], out, precision: int | None):
        self.shape, self.names, self.out, self.precision = shape, names, out, precision
        self.count = 0
        self.held: list[dict] = []
        self.template = None  # JSON lines' row text with a slot per value, made at the first chunk
        if shape.kind == "document":
            self.before, self.after, _ = document_parts(shape)
        self.level = 1 if shape.kind in ("array", "document") else 0
        if shape.kind == "document":
            self.level = 2 if shape.indent is not None else 1

    def _objects(self, blocks) -> list[dict]:
        from ..table import block_texts, json_value

        columns: list[list[str]] = []
        for block in blocks:
            texts = block_texts(block, self.precision)
            for j, name in enumerate(block.names):
                if block.kind in ("text", "trailer"):
                    string = block.kind == "trailer" or name in self.shape.strings
                    columns.append([json.dumps(row[j]) if string else json_value(row[j]) for row in texts])
                else:
                    columns.append([json_value(row[j]) for row in texts])
        return [nest(self.names, [c[i] for c in columns], self.shape) for i in range(len(blocks[0]))]

    def render(self, blocks) -> bytes:
        """JSON lines of a chunk's rows (the "lines" shape: each row alone,
        so chunks render anywhere, in a worker, and concatenate)."""
        if not blocks or not len(blocks[0]):
            return b""
        if self.template is None:
            from .jsontemplate import LineTemplate, marks

            self.template = LineTemplate(dump(nest(self.names, marks(len(self.names)), self.shape), None), self.names)
        fast = self.template.render(blocks, self.precision, self.shape.strings)
        if fast is not None:
            return fast
        return ("\n".join(dump(o, None) for o in self._objects(blocks)) + "\n").encode()

    def _item(self, obj: dict) -> str:
        indent = self.shape.indent
        if indent is None:
            return dump(obj, None)
        return " " * (indent * self.level) + dump(obj, indent, self.level)

    def write(self, blocks) -> None:
        if not blocks or not len(blocks[0]):
            return
        kind = self.shape.kind
        if kind == "lines":
            self.out.write(self.render(blocks))
            self.count += len(blocks[0])
            return
        objects = self._objects(blocks)
        if kind == "object":
            self.held.extend(objects)
        else:
            sep = "," if self.shape.indent is None else ",\n"
            head = (self.before + "[" if kind == "document" else "[") if self.count == 0 else sep
            first = "" if self.shape.indent is None or self.count else "\n"
            self.out.write((head + first + sep.join(self._item(o) for o in objects)).encode())
        self.count += len(objects)

    def close(self) -> None:
        kind, indent = self.shape.kind, self.shape.indent
        if kind == "object" and len(self.held) == 1:
            self.out.write((dump(self.held[0], indent) + "\n").encode())
        elif kind == "object":  # one object made several rows (a resampling): an array of them
            self.shape.kind, held = "array", self.held
            self.write_objects(held)
            self.close()
        elif kind in ("array", "document"):
            end = "" if indent is None or not self.count else "\n" + " " * (indent * (self.level - 1))
            text = ("[" if not self.count else "") + end + "]"
            if kind == "document":
                text = (self.before if not self.count else "") + text + self.after
            self.out.write((text + "\n").encode())

    def write_objects(self, objects: list[dict]) -> None:
        sep = "," if self.shape.indent is None else ",\n"
        first = "" if self.shape.indent is None else "\n"
        self.out.write(("[" + first + sep.join(self._item(o) for o in objects)).encode())
        self.count += len(objects)
