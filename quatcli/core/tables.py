"""Tables in and out of the API (SPEC §13): a pandas DataFrame, or a
one-row Series, is read by its column names (its index for a Series),
whatever the kind, with the stream's rules of :mod:`quatcli.core.names`;
columns the kind does not name (text, counters) are ignored, and a table
is never read by position. A function given a table answers with one: the
input's index, and quatcli's column names for what it returns.

pandas is never imported unless a table came in, so it is no dependency:
anything with ``columns``/``index`` and ``to_numpy`` is read the same way.
"""

from __future__ import annotations

import functools
import inspect
import re
from collections.abc import Callable

import numpy as np

from . import names as _names

#: quatcli's names for what the API returns, by kind.
OUTPUT_NAMES = {
    "rotvec": list(_names.ROTVEC_NAMES),
    "points": list(_names.POINT_NAMES),
    "matrix": list(_names.MATRIX_NAMES),
    "axis": list(_names.AXIS_ANGLE_NAMES[:3]),
    "mrp": ["mrp1", "mrp2", "mrp3"],
    "davenport": ["a1", "a2", "a3"],
}
_NUMBERED = re.compile(r"^([XYZxyz])([123])$")


def is_frame(obj) -> bool:
    return hasattr(obj, "columns") and hasattr(obj, "to_numpy")


def is_series(obj) -> bool:
    return not hasattr(obj, "columns") and hasattr(obj, "index") and hasattr(obj, "to_numpy") \
        and getattr(obj, "ndim", 1) == 1


def is_table(obj) -> bool:
    return is_frame(obj) or is_series(obj)


def _labels(obj) -> list[str]:
    return [str(c) for c in (obj.columns if is_frame(obj) else obj.index)]


def _numbers(obj, columns: list[int]) -> np.ndarray:
    """The picked columns as floats, the others (text among them) never converted."""
    if is_series(obj):
        return np.asarray(np.asarray(obj.to_numpy(), dtype=object)[columns], dtype=np.float64)
    if hasattr(obj, "iloc"):
        return np.asarray(obj.iloc[:, columns].to_numpy(dtype=np.float64), dtype=np.float64)
    return np.asarray(np.asarray(obj.to_numpy(), dtype=object)[:, columns], dtype=np.float64)


def _wanted(kind: str, labels: list[str]) -> list[int] | None:
    if kind == "quat":
        return _names.quat_columns(labels)
    if kind == "points":
        return _names.find(labels, _names.POINT_NAMES, "points")
    if kind == "rotvec":
        return _names.find(labels, _names.ROTVEC_NAMES)
    if kind == "matrix":
        return _names.find(labels, _names.MATRIX_NAMES)
    return None


_EXPECTED = {
    "quat": "w, x, y, z (or qw…, or x, y, z, w)",
    "points": "x, y, z",
    "rotvec": "rx, ry, rz",
    "matrix": "r11 … r33",
}


def read(obj, kind: str, name: str) -> np.ndarray:
    """A table's ``kind`` columns (quat w, x, y, z; points; rotvec;
    matrix r11…r33 as (N, 3, 3)) as floats, by their names."""
    labels = _labels(obj)
    picked = _wanted(kind, labels)
    if picked is None:
        raise ValueError(f"Expected {name} as columns named {_EXPECTED[kind]}, got columns {', '.join(labels)}")
    values = _numbers(obj, picked)
    return values.reshape(values.shape[:-1] + (3, 3)) if kind == "matrix" else values


def euler_seq_of(obj) -> str | None:
    """The sequence a table's numbered Euler columns name (``x1,y2,z3``:
    extrinsic xyz), or None when they name none."""
    keys = [_names.split_unit(n)[0] for n in _labels(obj)]
    numbered = {int(m.group(2)): m.group(1) for k in keys if (m := _NUMBERED.match(k))}
    return "".join(numbered[p] for p in (1, 2, 3)) if sorted(numbered) == [1, 2, 3] else None


def read_euler(obj, seq: str) -> np.ndarray:
    """Euler angles in the order of ``seq``, from columns that name their
    axis: numbered as quatcli writes them (``Z1,Y2,X3``: the header tells
    the sequence, which must be ``seq``), or ``yaw, pitch, roll`` (ZYX
    intrinsic, which is xyz extrinsic), in any column order."""
    labels = _labels(obj)
    keys = [_names.split_unit(n)[0] for n in labels]
    numbered = {int(m.group(2)): (i, m.group(1)) for i, k in enumerate(keys) if (m := _NUMBERED.match(k))}
    if sorted(numbered) == [1, 2, 3]:
        named_seq = "".join(numbered[p][1] for p in (1, 2, 3))
        if named_seq != seq:
            raise ValueError(f"Expected Euler angles in the sequence {seq}, got columns naming {named_seq} "
                             f"({', '.join(labels[numbered[p][0]] for p in (1, 2, 3))}); pass seq={named_seq!r}")
        return _numbers(obj, [numbered[p][0] for p in (1, 2, 3)])
    by_meaning = {k.lower(): i for i, k in enumerate(keys)}
    if all(w in by_meaning for w in ("yaw", "pitch", "roll")):
        order = {"ZYX": ("yaw", "pitch", "roll"), "xyz": ("roll", "pitch", "yaw")}.get(seq)
        if order is None:
            raise ValueError(f"Expected seq 'ZYX' (or 'xyz') for columns yaw, pitch, roll, which are those "
                             f"angles; got seq={seq!r}")
        return _numbers(obj, [by_meaning[w] for w in order])
    raise ValueError(f"Expected Euler angles as columns named by axis and place ({seq[0]}1, {seq[1]}2, {seq[2]}3) "
                     f"or yaw, pitch, roll, got columns {', '.join(labels)}")


def output_names(kind: str, *, seq: str = "ZYX", scalar_last: bool = False) -> list[str]:
    if kind == "quat":
        w_first = list(_names.QUAT_NAMES[0])
        return w_first[1:] + w_first[:1] if scalar_last else w_first
    if kind == "euler":
        return [f"{letter}{i + 1}" for i, letter in enumerate(seq)]
    return OUTPUT_NAMES[kind]


def answer(result, like, kind: str, **naming):
    """``result`` (an array over the table's rows) as a table like ``like``:
    its index, quatcli's names; one number a row (an angle, a flag) as a
    Series named ``kind``."""
    values = np.asarray(result)
    try:
        import pandas as pd
    except ImportError:  # a table-like that is no pandas table, and no pandas: the array
        return values
    index = getattr(like, "index", None)
    if kind not in OUTPUT_NAMES and kind not in ("quat", "euler"):
        if is_series(like):
            return values.item()
        return pd.Series(values, index=index, name=kind)
    columns = output_names(kind, **naming)
    if kind == "matrix":
        values = values.reshape(values.shape[:-2] + (9,))
    if is_series(like):
        return pd.Series(values, index=columns, name=getattr(like, "name", None))
    return pd.DataFrame(values, index=index, columns=columns)


def tabular(*kinds: str, tables: tuple[str, ...] = (), naming: Callable[[dict], dict] | None = None):
    """Decorate an API function so that, given a table in one of its
    ``tables`` arguments (the first found gives the index), it answers with
    tables of ``kinds`` (one a returned value; see :func:`answer`);
    ``naming(arguments)`` gives the output's sequence or order. Arrays in,
    arrays out, untouched."""

    def wrap(func):
        signature = inspect.signature(func)

        @functools.wraps(func)
        def wrapper(*args, **kwargs):
            result = func(*args, **kwargs)
            if not any(is_table(a) for a in (*args, *kwargs.values())):
                return result
            bound = signature.bind(*args, **kwargs)
            bound.apply_defaults()
            like = next((bound.arguments[t] for t in tables if is_table(bound.arguments.get(t))), None)
            if like is None:
                return result
            extra = naming(bound.arguments) if naming else {}
            if isinstance(result, tuple):  # (axis, angle), (angles, degenerate)
                return tuple(answer(r, like, k, **(extra if i == 0 else {}))
                             for i, (r, k) in enumerate(zip(result, kinds)))
            return answer(result, like, kinds[0], **extra)

        return wrapper

    return wrap


def scalar_last_of(arguments: dict) -> dict:
    return {"scalar_last": bool(arguments.get("scalar_last"))}


def seq_of(arguments: dict) -> dict:
    return {"seq": arguments.get("seq", "ZYX")}
