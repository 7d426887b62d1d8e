"""JSON objects as rows' text (SPEC §4): each object flattened into named
fields (:func:`flatten`), a block of JSON lines decoded whole where it can
be (:func:`block_lines`), and a row spelled in the first object's names
(:func:`row_text`): what :mod:`.jsonrows` reads with and :mod:`.jsonfast`
is held to, wherever the block is parsed (a worker)."""

from __future__ import annotations

import json
import re
from collections.abc import Iterator

from ..lines import BYTES_KEPT, is_data_line
from ..rows import ROW_ERROR
from ..table import quote
from .jsonshape import Shape, matrix_fields, matrix_shape

#: A blank line or a comment (bytes.strip's white space, then nothing or ``#``): one search a block.
_NOT_DATA = re.compile(rb"(?m)^[ \t\r\x0b\x0c]*(?:#|$)")


class JsonRowError(ValueError):
    """Input that starts like JSON but is not an array or lines of objects."""


def _flatten(obj, prefix: str, out: dict[str, str], scalar_last: bool, shape: Shape | None = None) -> None:
    if isinstance(obj, dict) and shape is not None and sorted(obj) == ["w", "x", "y", "z"]:
        shape.quat_keys[prefix] = list(obj)
    if isinstance(obj, dict):
        for k, v in obj.items():
            _flatten_key(str(k), v, prefix, out, scalar_last, shape)
    elif (form := matrix_shape(obj, prefix.rsplit(".", 1)[-1])) is not None and prefix:
        # A nested array of numbers is a matrix by its shape, never rows of quaternions (SPEC §18).
        names, values = matrix_fields(obj, form)
        out.update({f"{prefix}.{n}": _text(v) for n, v in zip(names, values)})
        if shape is not None:
            shape.packed[prefix] = form
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            _flatten(v, f"{prefix}[{i}]", out, scalar_last, shape)
    else:
        out[prefix] = _text(obj)
        if shape is not None and isinstance(obj, str):
            shape.strings.add(prefix)


def _flatten_key(k: str, v, prefix: str, out: dict[str, str], scalar_last: bool, shape: Shape | None) -> None:
    name = f"{prefix}.{k}" if prefix else k
    own = _own_key(k, v, scalar_last)
    if own is not None:  # quatcli's own keys, under a group's name too ({"Chest": {"quat": …}})
        out.update({f"{prefix}.{n}" if prefix else n: text for n, text in own.items()})
        if shape is not None:
            shape.own.setdefault(prefix, []).append(k)
        return
    if isinstance(v, (dict, list)):
        _flatten(v, name, out, scalar_last, shape)
    else:
        out[name] = _text(v)
        if shape is not None and isinstance(v, str):
            shape.strings.add(name)


def _own_key(k: str, v, scalar_last: bool) -> dict[str, str] | None:
    """quatcli's own JSON keys as its column names, or None."""
    def numbers(x, n):
        return isinstance(x, list) and len(x) == n and all(isinstance(a, (int, float)) for a in x)

    if k == "quat" and numbers(v, 4):
        names = ("qx", "qy", "qz", "qw") if scalar_last else ("qw", "qx", "qy", "qz")
        return dict(zip(names, map(_text, v)))
    if k == "matrix" and isinstance(v, list) and len(v) == 3 and all(numbers(r, 3) for r in v):
        return {f"r{i + 1}{j + 1}": _text(v[i][j]) for i in range(3) for j in range(3)}
    if k == "axis_angle" and isinstance(v, dict) and numbers(v.get("axis"), 3) and "angle" in v:
        return {**dict(zip(("ax", "ay", "az"), map(_text, v["axis"]))), "angle": _text(v["angle"])}
    if k == "rotvec" and numbers(v, 3):
        return dict(zip(("rx", "ry", "rz"), map(_text, v)))
    if k == "euler" and isinstance(v, dict) and isinstance(v.get("seq"), str) and numbers(v.get("angles"), 3):
        seq = v["seq"]
        if len(seq) == 3:
            return {f"{letter}{n}": _text(a) for n, (letter, a) in enumerate(zip(seq, v["angles"]), start=1)}
    if k == "point" and numbers(v, 3):
        return dict(zip(("x", "y", "z"), map(_text, v)))
    return None


def _text(value) -> str:
    if value is None:
        return ""
    if value is True or value is False:
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def flatten(obj, *, scalar_last: bool = False, shape: Shape | None = None) -> dict[str, str]:
    """One JSON object as named text fields.

    >>> flatten({"t": 0.5, "quat": [1, 0, 0, 0], "orientation": {"x": 0, "w": 1}, "tag": "a,b"})
    {'t': '0.5', 'qw': '1', 'qx': '0', 'qy': '0', 'qz': '0', 'orientation.x': '0', 'orientation.w': '1', 'tag': 'a,b'}
    """
    if not isinstance(obj, dict):
        raise JsonRowError(f"expected a JSON object, found {type(obj).__name__} {json.dumps(obj)[:40]}")
    out: dict[str, str] = {}
    try:
        _flatten(obj, "", out, scalar_last, shape)
    except ValueError as exc:  # a 4×4 that is no pose
        raise JsonRowError(str(exc)) from None
    return out


def block_lines(raws: list[bytes], first_line: int, decoder) -> Iterator:
    """(line, value) of each line of a block, or the whole block as one
    :class:`_Decoded` when every line is one JSON value (JSON lines, the
    common case: decoded as one array, no Python call per line), else
    line by line, each bad line named."""
    # A blank or comment line (is_data_line's rule, on bytes) is skipped line by line.
    joined = b"\n".join(raws)
    # Every line an object ("{" first: the common case, two C scans), else no blank or comment line.
    if len(raws) > 1 and (joined[:1] == b"{" and joined.count(b"\n{") == len(raws) - 1
                          or not _NOT_DATA.search(joined)):
        try:
            values = json.loads(b"[" + b",".join(raws) + b"]")
        except (json.JSONDecodeError, UnicodeDecodeError):
            values = None
        if values is not None and len(values) == len(raws):
            yield _Decoded(first_line, values)
            return
    for i, raw in enumerate(raws):
        yield from one_line(raw, first_line + i, decoder)


def one_line(raw: bytes, line_no: int, decoder) -> Iterator[tuple[int, object]]:
    text = raw.decode("utf-8", BYTES_KEPT).strip()
    if not is_data_line(text):  # blank and comment lines, as in every stream
        return
    try:
        value, end = decoder.raw_decode(text)
    except json.JSONDecodeError as exc:
        yield line_no, JsonRowError(f"not JSON: {exc.msg} at column {exc.colno} ({text[:40]!r})")
        return
    if text[end:].strip():
        yield line_no, JsonRowError(f"expected one JSON object a line, found more after column {end}")
        return
    yield line_no, value

class _Decoded:
    """A block of JSON lines decoded whole: its objects, the first on ``first_line``."""

    __slots__ = ("first_line", "values")

    def __init__(self, first_line: int, values: list):
        self.first_line, self.values = first_line, values


def decoded_lines(raws: list[bytes], first_line: int) -> list[tuple[int, object]]:
    """(line, value or JsonRowError) of each data line of a block."""
    out = []
    for item in block_lines(raws, first_line, json.JSONDecoder()):
        if isinstance(item, _Decoded):
            out += enumerate(item.values, start=item.first_line)
        else:
            out.append(item)
    return out


def row_text(value, header: list[str], scalar_last: bool) -> str:
    """One object's row as delimited text in the first object's names
    (``header``), or ROW_ERROR and why it is no row."""
    if isinstance(value, JsonRowError):
        return f"{ROW_ERROR}{value}"
    try:
        fields = flatten(value, scalar_last=scalar_last)
    except JsonRowError as exc:
        return f"{ROW_ERROR}{exc}"
    if list(fields) != header:
        missing = [k for k in header if k not in fields]
        extra = [k for k in fields if k not in header]
        if missing or extra:
            what = (f"missing {', '.join(missing)}" if missing else "") + \
                   ("; " if missing and extra else "") + (f"extra {', '.join(extra)}" if extra else "")
            return f"{ROW_ERROR}expected the keys of the first object, {what}"
    return ",".join(quote(fields[k], ",") for k in header)
