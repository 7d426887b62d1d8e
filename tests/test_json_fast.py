"""JSON lines read as columns and written from a template (io/formats/
jsonfast.py, jsontemplate.py) are byte for byte what the row-by-row path
gives: each object flattened to delimited text, parsed again, and each
output row nested and dumped (SPEC §4, §18). The reference is that path
itself, switched on in the same run; hypothesis writes the JSON lines:
nested objects, {x, y, z, w} in any order, arrays, escapes, unicode, lone
surrogates, exponents, long digits, NaN, bools, nulls and bad rows among
good ones."""

from __future__ import annotations

import json
import os

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from tests.cli_helpers import process, run
from tests.json_reference import assert_same, both

FUZZ = settings(max_examples=int(os.environ.get("QUATCLI_FUZZ_EXAMPLES", "40")), deadline=None,
                suppress_health_check=list(HealthCheck))


# --- numbers as JSON spells them, and as people write them -----------------

finite = st.floats(allow_nan=False, allow_infinity=False, width=64)


@st.composite
def number(draw) -> str:
    """A JSON number's text: repr, exponent forms, integers, long digits."""
    kind = draw(st.sampled_from(["repr", "exp", "EXP", "int", "long", "small", "zero"]))
    if kind == "int":
        return str(draw(st.integers(-10**30, 10**30)))
    if kind == "long":
        return ("-" if draw(st.booleans()) else "") + "0." + draw(st.text("0123456789", min_size=18, max_size=40))
    if kind == "zero":
        return draw(st.sampled_from(["0", "-0", "0.0", "-0.0", "0e0", "0E-5"]))
    x = draw(st.floats(-2.0, 2.0) if kind == "small" else finite)
    if kind == "exp":
        return f"{x:.17e}"
    if kind == "EXP":
        return f"{x:E}"
    return repr(x)


texts = st.text(st.characters(codec=None, exclude_categories=("Cs",)), max_size=8) | \
    st.sampled_from(["a,b", 'say "hi"', " edge ", "#tag", "tab\there", "line\nbreak", "é漢🙂", "\\", "", "007",
                     "1.5", "nan", "\u2028"])


def literal(value) -> str:
    """JSON text of a value whose numbers are already spelled (str wrapped in Num)."""
    if isinstance(value, Num):
        return value.text
    if isinstance(value, dict):
        return "{" + ", ".join(f"{json.dumps(k)}: {literal(v)}" for k, v in value.items()) + "}"
    if isinstance(value, list):
        return "[" + ", ".join(literal(v) for v in value) + "]"
    if isinstance(value, str) and value.startswith("\x00surrogate"):
        return '"\\ud83d x"'  # a lone surrogate, as JSON may escape one
    return json.dumps(value, ensure_ascii=bool(len(value) % 2) if isinstance(value, str) else True)


class Num:
    def __init__(self, text: str):
        self.text = text


#: The first object's layouts: the ROS message, quatcli's own keys, flat columns.
LAYOUTS = ["ros", "own", "flat", "pose"]


@st.composite
def row(draw, layout: str, shuffle):
    n = lambda: Num(draw(number()))  # noqa: E731
    if layout == "ros":
        quat = {k: n() for k in shuffle}
        return {"t": n(), "frame": draw(texts), "orientation": quat, "meta": {"seq": n(), "ok": "yes"}}
    if layout == "own":
        return {"label": draw(texts), "quat": [n(), n(), n(), n()], "tags": [draw(texts), n()]}
    if layout == "flat":
        return {"time": n(), "qw": n(), "qx": n(), "qy": n(), "qz": n()}
    return {"header": {"stamp": {"sec": Num(str(draw(st.integers(0, 2**31)))), "nanosec": n()},
                       "frame_id": draw(texts)},
            "pose": {"position": {"x": n(), "y": n(), "z": n()}, "orientation": {k: n() for k in shuffle}}}


def mutate(draw, obj: dict) -> str:
    """A row as text, now and then a bad or odd one."""
    how = draw(st.sampled_from(["good"] * 12 + ["drop", "extra", "bool", "null", "nan", "huge", "string",
                                                 "garbage", "blank", "comment", "two", "surrogate", "order"]))
    obj = dict(obj)
    key = draw(st.sampled_from(sorted(obj)))
    if how == "drop":
        del obj[key]
    elif how == "extra":
        obj["extra"] = Num("1")
    elif how in ("bool", "null", "nan", "huge", "string", "surrogate"):
        leaf = {"bool": True, "null": None, "nan": Num(draw(st.sampled_from(["NaN", "Infinity", "-Infinity"]))),
                "huge": Num("1" + "0" * 400), "string": "0.5", "surrogate": "\x00surrogate"}[how]
        target = obj
        while isinstance(target.get(key), (dict, list)) and draw(st.booleans()):
            inner = target[key]
            if isinstance(inner, list):
                break
            target, key = inner, draw(st.sampled_from(sorted(inner)))
        if isinstance(target.get(key), list):
            target[key] = list(target[key])
            target[key][0] = leaf
        else:
            target[key] = leaf
    elif how == "order":
        obj = dict(reversed(list(obj.items())))
    elif how == "garbage":
        return draw(st.sampled_from(['{"t": 1,', "not json", "[1, 2]", '"text"', "{} {}"]))
    elif how == "blank":
        return draw(st.sampled_from(["", "   ", "\t"]))
    elif how == "comment":
        return "# a comment"
    elif how == "two":
        return literal(obj) + " " + literal(obj)
    return literal(obj)


@st.composite
def json_lines(draw) -> bytes:
    layout = draw(st.sampled_from(LAYOUTS))
    shuffle = draw(st.permutations(["x", "y", "z", "w"]))
    first = row(layout, shuffle)
    lines = [literal(draw(first))]
    for _ in range(draw(st.integers(1, 24))):
        lines.append(mutate(draw, draw(row(layout, shuffle))) if draw(st.booleans()) else literal(draw(row(layout, shuffle))))
    end = "\n" if draw(st.booleans()) else ""
    return ("\n".join(lines) + end).encode("utf-8", "surrogatepass")


COMMANDS = [["convert", "--to", "euler"], ["convert", "--to", "quat", "--precision", "4"],
            ["convert", "--to", "matrix", "--on-error", "skip"], ["convert", "--to", "rotvec,euler", "--format", "csv"],
            ["convert", "--to", "quat", "--on-error", "skip", "--strict"], ["convert", "--to", "quat", "--inverse",
                                                                             "--on-error", "skip"]]


@FUZZ
@given(data=json_lines(), command=st.sampled_from(COMMANDS))
def test_fast_json_lines_are_the_row_by_row_path_byte_for_byte(monkeypatch, data, command):
    assert_same(*both(monkeypatch, command, data))


@pytest.mark.parametrize("from_bytes", [True, False])
def test_the_fast_path_takes_the_usual_rows(monkeypatch, from_bytes):
    """The columns path is the one taken for plain ROS rows (else the test
    above would compare the row-by-row path with itself): read from the
    bytes (jsonbytes.py), or with that off, from the decoded objects."""
    from quatcli.io.formats import jsonbytes, jsonfast

    taken = []
    spied = (jsonbytes, "block_chunk") if from_bytes else (jsonfast.JsonBlock, "chunk")
    real = getattr(*spied)

    def spy(*args):
        chunk = real(*args)
        taken.append(chunk is not None)
        return chunk

    monkeypatch.setattr(*spied, spy)
    monkeypatch.setattr(jsonfast, "BYTES", from_bytes)
    monkeypatch.setenv("QUATCLI_WORKERS", "1")  # the spy sees this process's chunks
    lines = [json.dumps({"t": i * 0.1, "orientation": {"x": 0.0, "y": 0.0, "z": np.sin(i / 2), "w": np.cos(i / 2)}})
             for i in range(50)]
    result = run("convert", "--to", "euler", input="\n".join(lines) + "\n")
    assert result.exit_code == 0 and taken == [True]
    # The yaw of a rotation by i radians about z, in the input's shape (SPEC §18).
    first = json.loads(result.stdout.splitlines()[3])
    assert first == {"t": 3 * 0.1, "orientation": {"euler": {"seq": "ZYX", "angles": [pytest.approx(np.degrees(3.0)),
                                                                                   0, 0]}}}


def test_a_long_stream_in_workers_writes_the_rows_input_shape(tmp_path):
    """A stream long enough for worker processes writes {x, y, z, w} back
    under its own keys and order, as a short one does (SPEC §18): the
    workers render through the input's shape, not a flat object."""
    rng = np.random.default_rng(7)
    q = rng.normal(size=(30000, 4))
    q /= np.linalg.norm(q, axis=1)[:, None]
    lines = "".join(json.dumps({"t": i / 100, "orientation": {"z": z, "w": w, "x": x, "y": y}}) + "\n"
                    for i, (w, x, y, z) in enumerate(q.tolist()))
    env = {**os.environ, "QUATCLI_WORKERS": "2"}
    long = process("convert", "--to", "quat", "--precision", "12", input=lines, env=env)
    short = process("convert", "--to", "quat", "--precision", "12", input="".join(lines.splitlines(True)[:100]))
    assert long.returncode == 0 and short.returncode == 0
    out = long.stdout.decode().splitlines()
    assert out[:100] == short.stdout.decode().splitlines()
    assert len(out) == 30000
    back = json.loads(out[-1])["orientation"]
    assert list(back) == ["z", "w", "x", "y"]
    got = np.array([back["w"], back["x"], back["y"], back["z"]])
    assert np.allclose(got, q[-1], atol=1e-11) or np.allclose(got, -q[-1], atol=1e-11)  # q and −q: one rotation
