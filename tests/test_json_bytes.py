"""JSON lines read from their bytes by the first line's fixed text
(io/formats/jsonbytes.py) give, byte for byte, what the row-by-row path
gives (each object flattened to delimited text, parsed again, each row
nested and dumped: SPEC §4, §18), output, errors, exit status and the good
rows before a bad one. The reference is that path itself, switched on in
the same run. Hypothesis writes blocks of lines that share one template
(the case this path takes) in every spelling JSON allows for their values:
exponents, integers past 2^53, -0 and -0.0, 17 digits, non-shortest
decimals passed through, plain and odd strings, compact and spaced
separators, CRLF, and now and then a line that breaks the template: a
blank line, another key order, an escape, NaN, a bad line."""

from __future__ import annotations

import json
import os
import sys

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from tests.cli_helpers import process, run
from tests.json_reference import assert_same, both

FUZZ = settings(max_examples=int(os.environ.get("QUATCLI_FUZZ_EXAMPLES", "60")), deadline=None,
                suppress_health_check=list(HealthCheck))

#: quatcli with its JSON fast paths off, as a process: the reference through workers too.
ROW_BY_ROW = ("import sys; import quatcli.io.formats.jsonrows as r, quatcli.io.formats.jsontemplate as t; "
              "r.FAST = t.FAST = False; from quatcli.launcher import main; sys.argv = ['quatcli', *sys.argv[1:]]; "
              "main()")


def sometimes(draw, rate: int) -> bool:
    """True about ``rate`` times in a hundred."""
    return draw(st.integers(0, 99)) < rate


@st.composite
def number(draw, odd: int = 5) -> str:
    """A JSON number's text, as programs write them, and (``odd`` in a
    hundred) some that only look like one, which Python's json refuses or
    reads otherwise, or that floats does not read (the block then goes
    another path)."""
    if sometimes(draw, odd):
        return draw(st.sampled_from(["+1", "01", ".5", "1.", "1.e5", "-", "1e", "NaN", "-Infinity", "1e400",
                                     "0x10", "1_0", "1e-400", "5e-324", "0." + "1" * 30, str(10**25), "-00"]))
    kind = draw(st.sampled_from(["repr"] * 6 + ["fixed", "exp", "EXP", "int", "bigint", "zero", "stamp"]))
    if kind == "int":
        return str(draw(st.integers(-10**6, 10**6)))
    if kind == "bigint":
        return str(draw(st.integers(-(10**19 - 1), 10**19 - 1)))
    if kind == "zero":
        return draw(st.sampled_from(["0", "-0", "0.0", "-0.0", "0e0", "-0E-5", "0.000"]))
    if kind == "stamp":
        return repr(draw(st.integers(0, 10**6)) * 0.01)
    wide = sometimes(draw, 15)  # subnormals and 1e308 included, which floats leaves to numpy
    x = draw(st.floats(allow_nan=False, allow_infinity=False) if wide else st.floats(-1e6, 1e6))
    if kind == "fixed":
        return f"{x:.{draw(st.integers(1, 12))}f}" if abs(x) < 1e12 else repr(x)
    if kind == "exp":
        return f"{x:.{draw(st.integers(0, 17))}e}"
    if kind == "EXP":
        return f"{x:E}"
    return repr(x)


plain = st.text(st.characters(min_codepoint=32, max_codepoint=126, exclude_characters="\"\\"), max_size=10)
odd_text = st.sampled_from(["a,b", 'say "hi"', " edge", "edge ", "#tag", "tab\there", "é漢", "\\", "", "007", "1.5",
                            "\x7f", "nan", "\u2028", "{}", "[1]", ": ,"])


@st.composite
def text(draw, odd: int = 5) -> str:
    return draw(odd_text if sometimes(draw, odd) else plain)


class Num:
    def __init__(self, text: str):
        self.text = text


def dump(value, item: str, key: str) -> str:
    """JSON text with ``item`` and ``key`` as separators (numbers spelled already)."""
    if isinstance(value, Num):
        return value.text
    if isinstance(value, dict):
        return "{" + item.join(f"{json.dumps(k)}{key}{dump(v, item, key)}" for k, v in value.items()) + "}"
    if isinstance(value, list):
        return "[" + item.join(dump(v, item, key) for v in value) + "]"
    # Some strings with non-ASCII escaped (\u00e9), some raw UTF-8.
    return json.dumps(value, ensure_ascii=isinstance(value, str) and len(value) % 2 == 0)


@st.composite
def record(draw, layout: str, order: list[str], odd: int):
    n = lambda: Num(draw(number(odd)))  # noqa: E731
    t = lambda: draw(text(odd))  # noqa: E731
    if layout == "ros":
        return {"t": n(), "frame": t(), "orientation": {k: n() for k in order}}
    if layout == "own":
        return {"label": t(), "quat": [n(), n(), n(), n()]}
    if layout == "flat":
        return {"time": n(), "qw": n(), "qx": n(), "qy": n(), "qz": n(), "note": t()}
    return {"header": {"stamp": {"sec": n(), "nanosec": n()}, "frame_id": t()},
            "pose": {"position": {"x": n(), "y": n(), "z": n()}, "orientation": {k: n() for k in order}}}


@st.composite
def template_lines(draw) -> bytes:
    """Lines that share one template, now and then (how often is drawn
    too: often never) a line, a number or a string that does not fit it."""
    layout = draw(st.sampled_from(["ros", "own", "flat", "pose"]))
    order = draw(st.permutations(["x", "y", "z", "w"]))
    item, key = draw(st.sampled_from([(", ", ": "), (",", ":"), (" ,  ", " :")]))
    end = draw(st.sampled_from(["\n", "\r\n"]))
    odd = draw(st.sampled_from([0, 0, 1, 5, 30]))
    lines = []
    for _ in range(draw(st.integers(1, 30))):
        obj = draw(record(layout, order, odd))
        how = draw(st.sampled_from(["blank", "comment", "order", "space", "garbage", "null", "crlf"])) \
            if sometimes(draw, odd) else None
        line = dump(obj, item, key)
        if how == "blank":
            line = ""
        elif how == "comment":
            line = "# note"
        elif how == "order":
            line = dump(dict(reversed(list(obj.items()))), item, key)
        elif how == "space":
            line = " " + line
        elif how == "garbage":
            line = draw(st.sampled_from(['{"t": 1,', "not json", "[1, 2]", "{} {}", line[:-1]]))
        elif how == "null":
            line = dump({**obj, next(iter(obj)): None}, item, key)
        elif how == "crlf":
            line += "\r" if end == "\n" else ""
        lines.append(line)
    last = end if draw(st.booleans()) else ""
    return (end.join(lines) + last).encode("utf-8", "surrogatepass")


COMMANDS = [["convert", "--to", "euler"], ["convert", "--to", "quat"], ["convert", "--to", "quat", "--precision", "4"],
            ["convert", "--to", "matrix", "--on-error", "skip"], ["convert", "--to", "rotvec,euler", "--format", "csv"],
            ["convert", "--to", "quat", "--inverse", "--on-error", "skip"], ["convert", "--to", "euler", "--strict"]]


@FUZZ
@given(data=template_lines(), command=st.sampled_from(COMMANDS))
def test_lines_of_one_template_are_the_row_by_row_path_byte_for_byte(monkeypatch, data, command):
    assert_same(*both(monkeypatch, command, data))


def test_the_byte_path_takes_blocks_of_one_template(monkeypatch):
    """The path under test is taken: compact or spaced separators, CRLF,
    17 digits, exponents, -0.0, big integers passed through, strings with
    commas (else the test above would compare the row path with itself)."""
    from quatcli.io.formats import jsonbytes

    taken = []
    real = jsonbytes.block_chunk

    def spy(*args):
        chunk = real(*args)
        taken.append(chunk is not None)
        return chunk

    monkeypatch.setattr(jsonbytes, "block_chunk", spy)
    monkeypatch.setenv("QUATCLI_WORKERS", "1")
    for item, key, end in [(", ", ": ", "\n"), (",", ":", "\r\n")]:
        lines = [dump({"t": Num(t), "id": Num("123456789012345678901"), "frame": "base, link",
                       "orientation": {"x": Num("0"), "y": Num(y), "z": Num("-0.0"), "w": Num("1")}}, item, key)
                 for t, y in [("0.30000000000000004", "1e-3"), ("1700000000.05", "2.5E+0"), ("12", "-0.5")]]
        assert_same(*both(monkeypatch, ["convert", "--to", "quat"], (end.join(lines) + end).encode()))
    assert taken == [True, True]


def test_a_passed_through_decimal_is_written_as_python_reads_it():
    """The row path reads a passed-through number as Python's json does and
    writes its repr: 1.50 is 1.5, 1e2 is 100.0, 0.1000000000000000055511 is
    0.1; an integer stays as written (SPEC §5: a number as a JSON number)."""
    lines = "".join(json.dumps({"t": 0, "orientation": {"x": 0, "y": 0, "z": 0, "w": 1}}).replace('"t": 0', f'"t": {t}')
                    + "\n" for t in ["1.50", "1e2", "0.1000000000000000055511", "12345678901234567890", "2.0"])
    out = run("convert", "--to", "quat", input=lines)
    assert out.exit_code == 0
    assert [json.loads(line)["t"] for line in out.stdout.splitlines()] == [1.5, 100.0, 0.1, 12345678901234567890, 2.0]
    assert [line.split(",")[0] for line in out.stdout.splitlines()] == [
        '{"t": 1.5', '{"t": 100.0', '{"t": 0.1', '{"t": 12345678901234567890', '{"t": 2.0']


def _lines(n: int, rng, *, crlf: bool = False, bad: int | None = None) -> bytes:
    """n ROS records, unit quaternions away from gimbal lock spelled with
    12 decimals or more (so no row warns: a chunk's warnings are reported
    before its bad rows, and chunks are cut where each path cuts them)."""
    q = rng.normal(size=(2 * n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    w, x, y, z = q.T
    q = q[np.abs(2 * (w * y - z * x)) < 0.9][:n]  # sin of the ZYX middle angle
    spelled = [repr, lambda v: f"{v:.12f}", lambda v: f"{v:.17e}", lambda v: repr(round(v, 13))]
    end = "\r\n" if crlf else "\n"
    out = []
    for i, (w, x, y, z) in enumerate(q.tolist()):
        f = spelled[(i // 5000) % len(spelled)]  # each block its spelling, several blocks a spelling
        out.append(f'{{"t": {f(i * 0.01)}, "frame": "imu {i % 7}", "orientation": '
                   f'{{"x": {f(x)}, "y": {f(y)}, "z": {f(z)}, "w": {f(w)}}}}}')
    if bad is not None:
        out[bad] = out[bad].replace('"w": ', '"w": "', 1)  # a string that never closes: not JSON
    return (end.join(out) + end).encode()


@pytest.mark.parametrize("crlf, bad, command", [
    (False, None, ["convert", "--to", "euler"]),
    (True, None, ["convert", "--to", "quat", "--precision", "12"]),
    (False, 12345, ["convert", "--to", "quat"]),
    (False, 12345, ["convert", "--to", "euler", "--on-error", "skip"]),
])
def test_many_blocks_through_two_workers_are_the_row_by_row_path(crlf, bad, command):
    """Several blocks (4096 lines each) through two worker processes: the
    output, the errors and the exit status are the reference's, and under
    --on-error fail every good row before the bad one is written."""
    data = _lines(20000, np.random.default_rng(3), crlf=crlf, bad=bad)
    env = {**os.environ, "QUATCLI_WORKERS": "2"}
    fast = process(*command, input=data, env=env)
    slow = subprocess_reference(command, data, env)
    assert fast.returncode == slow.returncode
    assert fast.stderr == slow.stderr
    assert fast.stdout == slow.stdout
    if bad is not None and "skip" not in command:
        assert fast.returncode != 0 and f"line {bad + 1}" in fast.stderr.decode()
        assert fast.stdout.count(b"\n") == bad  # the rows before it, all of them
    else:
        assert fast.stdout.count(b"\n") == 20000 - (bad is not None)


def subprocess_reference(command, data, env):
    import subprocess

    return subprocess.run([sys.executable, "-c", ROW_BY_ROW, *command], input=data, capture_output=True,
                          timeout=600, env=env)
