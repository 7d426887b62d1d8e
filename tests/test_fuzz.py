"""Hostile input never crashes and never loses a row.

Generated command lines and stdin bytes go through every command. For each:
no exception escapes (a traceback), the exit status is 0, 1 or 2, a failure
says so in quatcli's words (or click's, for usage), and on a stream every
data row is either written or reported.

The normal run tries a few hundred inputs; QUATCLI_FUZZ_EXAMPLES=N raises
the count per test (a full run: QUATCLI_FUZZ_EXAMPLES=2500, over 10,000 inputs).
Every test runs on both byte paths, QUATCLI_READER=numpy and =arrow (the
``fast`` extra's compiled reader, forced onto every block; skipped when
pyarrow is not installed), so neither reader crashes or drops a row.
"""

from __future__ import annotations

import os
import re

import pytest
from click.testing import CliRunner
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from quatcli.cli import cli

EXAMPLES = int(os.environ.get("QUATCLI_FUZZ_EXAMPLES", "60"))
FUZZ = settings(max_examples=EXAMPLES, deadline=None, suppress_health_check=list(HealthCheck))


@pytest.fixture(autouse=True, params=["numpy", "arrow"])
def reader(request, monkeypatch):
    """The byte path every stream of the test is read by (subprocesses inherit it)."""
    if request.param == "arrow":
        pytest.importorskip("pyarrow")
    monkeypatch.setenv("QUATCLI_READER", request.param)
    return request.param

KINDS = ["q", "quat", "m", "matrix", "aa", "axis-angle", "rv", "rotvec", "e", "euler", "identity", "bogus", ""]
SEQS = ["ZYX", "xyz", "ZXZ", "zyz", "ZZX", "abc", ""]
NUMBERS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, 1.0, -1.0, 1e308, -1e308, 5e-324, 1e-310, 90.0, 180.0, 1e-9, 2.0]),
    st.integers(-1000, 1000).map(float),
)


def number_text(x: float) -> str:
    return repr(x)


@st.composite
def rotation_literal(draw) -> str:
    kind = draw(st.sampled_from(KINDS))
    count = draw(st.integers(0, 17))
    nums = [number_text(draw(NUMBERS)) for _ in range(count)]
    sep = draw(st.sampled_from([",", " ", ", ", ",,", "\t"]))
    body = sep.join(nums)
    if draw(st.booleans()):
        body = "[" + body + "]"
    if kind == "e" and draw(st.booleans()):
        body = draw(st.sampled_from(SEQS)) + ":" + body
    if kind == "identity":
        return "identity"
    return f"{kind}:{body}" if kind and draw(st.integers(0, 4)) else body


OPTIONS = [
    [], ["--to", "all"], ["--to", "euler,rotvec"], ["--to", "nonsense"], ["--scalar-last"], ["--radians"],
    ["--no-canonical"], ["--format", "json"], ["--format", "jsonl"], ["--format", "plain"], ["--format", "tsv"],
    ["--format", "yaml"], ["--precision", "exact"], ["--precision", "3"], ["--precision", "-1"], ["--strict"],
    ["--quiet"], ["--seq", "zxz"], ["--seq", "QQQ"], ["--from", "euler"], ["--from", "rotvec"], ["--from", "nope"],
    ["--orthonormalize"], ["--header"], ["--bogus-option"], ["--convention", "unity"],
    ["--in-convention", "aerospace", "--out-convention", "ros"], ["--in-axes", "RUF", "--out-axes", "FLU"],
    ["--in-axes", "FRD/FRD", "--out-axes", "RFU/FLU"], ["--in-axes", "XYZ"], ["--passive"], ["--degrees"],
]


def check(result) -> None:
    if result.exception is not None and not isinstance(result.exception, SystemExit):
        raise AssertionError(f"crashed: {result.exception!r}") from result.exception
    assert result.exit_code in (0, 1, 2), result.exit_code
    assert "Traceback" not in result.output
    if result.exit_code == 1:
        assert "quatcli: error:" in result.stderr, result.stderr
    if result.exit_code == 2:
        assert "Error:" in result.stderr, result.stderr


@FUZZ
@given(st.sampled_from(["convert", "compose", "euler"]), st.lists(rotation_literal(), min_size=1, max_size=3),
       st.sampled_from(OPTIONS))
def test_rotation_arguments(command, literals, options):
    check(CliRunner().invoke(cli, [command, *literals, *options]))


@FUZZ
@given(st.lists(rotation_literal(), min_size=1, max_size=3), st.sampled_from(
    [[], ["--to", "rotvec"], ["--summary"], ["--radians"], ["--to", "pose"]]))
def test_distance_and_mean_arguments(literals, options):
    check(CliRunner().invoke(cli, ["distance", *literals, *options]))
    mean_options = [] if options == ["--summary"] else options
    check(CliRunner().invoke(cli, ["mean", *literals, *mean_options]))


@FUZZ
@given(st.lists(st.lists(NUMBERS.map(number_text), min_size=0, max_size=10).map(",".join), min_size=0, max_size=4),
       st.sampled_from([[], ["--tol", "1"], ["--tol", "-1"], ["--radians"], ["--format", "json"]]))
def test_identify_arguments(texts, options):
    check(CliRunner().invoke(cli, ["identify", *texts, *options]))


@FUZZ
@given(st.integers(-2, 70000), st.sampled_from([[], ["--seed", "3"], ["--seed", "-1"], ["--to", "all"],
                                               ["--to", "pose"], ["--format", "json"]]))
def test_random_arguments(n, options):
    check(CliRunner().invoke(cli, ["random", "-n", str(n), *options]))


@FUZZ
@given(rotation_literal(), rotation_literal(), st.sampled_from([["--t", "0.5"], ["--steps", "3"], ["--t", "nan"],
                                                                 ["--steps", "0"], [], ["--long", "--t", "2"]]),
       st.sampled_from(OPTIONS))
def test_slerp_arguments(a, b, how, options):
    check(CliRunner().invoke(cli, ["slerp", a, b, *how, *options]))


@FUZZ
@given(rotation_literal(), st.lists(st.lists(NUMBERS.map(number_text), min_size=0, max_size=4).map(",".join),
                                    min_size=1, max_size=3),
       st.sampled_from([[], ["--inverse"], ["--about", "1,2,3"], ["--about", "x"], ["--about", "1,2"]]))
def test_rotate_arguments(rotation, points, options):
    check(CliRunner().invoke(cli, ["rotate", rotation, *points, *options]))


HEADERS = ["", "qw,qx,qy,qz\n", "w,x,y,z\n", "x,y,z,w\n", "time,qw,qx,qy,qz\n", "t,qw,qx,qy,qz\n",
           "Z1,Y2,X3\n", "yaw,pitch,roll\n", "rx,ry,rz\n", "a,b,c,d\n", "r11,r12,r13,r21,r22,r23,r31,r32,r33\n",
           "x,y,z\n", "# comment\n", "\ufeffqw,qx,qy,qz\r\n", "# timestamp tx ty tz qx qy qz qw\n",
           "ux,uy,uz,vx,vy,vz\n", "qw,qx,qy,qz,x,y,z\n", "q[0],q[1],q[2],q[3]\n", "field.orientation.x,field.orientation.y,"
           "field.orientation.z,field.orientation.w\n", '"name","qw","qx","qy","qz"\n', '{"quat": [1, 0, 0, 0]}\n', "[\n"]


@st.composite
def stream_text(draw) -> tuple[bytes, int]:
    """(stdin bytes, number of data rows it holds)."""
    header = draw(st.sampled_from(HEADERS))
    width = draw(st.integers(1, 10))
    rows = []
    for _ in range(draw(st.integers(0, 8))):
        kind = draw(st.integers(0, 9))
        if kind == 0:
            rows.append(draw(st.text(max_size=30)).replace("\n", " ").replace("\r", " "))
        else:
            n = width if kind > 2 else draw(st.integers(0, 12))
            sep = draw(st.sampled_from([",", ",", "\t", " ", "  "]))
            rows.append(sep.join(number_text(draw(NUMBERS)) for _ in range(n)))
    extra = draw(st.sampled_from(["", "\n", "\n# trailing comment\n", "\n\n"]))
    text = header + "\n".join(rows) + extra
    data = text.encode("utf-8", errors="surrogatepass")
    if draw(st.booleans()):
        data += draw(st.binary(max_size=20))  # bytes that need not be UTF-8
    # Lines end at "\n" only (str.splitlines would also break at \x0b, \x1c, …).
    data_rows = sum(1 for r in _lines(data) if r.strip() and not r.lstrip().startswith("#"))
    return data, data_rows


COMMANDS = [["convert"], ["convert", "--to", "euler"], ["compose", "--before", "aa:0,0,1,90"], ["euler"],
            ["euler", "--unwrap"], ["convert", "--continuous"], ["rotate", "aa:0,0,1,90"],
            ["slerp", "--fps", "2"], ["slerp", "--at", "0.5"], ["convert", "--from", "euler"],
            ["convert", "--columns", "2,3,4,5"], ["convert", "--format", "json"],
            ["compose", "--cumulative"], ["compose", "--delta", "--body"], ["convert", "--inverse"],
            ["convert", "--to", "pose"], ["convert", "--delimiter", ";"], ["rotate"], ["distance", "identity"],
            ["distance", "identity", "--summary"], ["mean"], ["align"], ["euler", "--no-header"],
            ["slerp", "--fps", "3", "--rates", "body"], ["slerp", "--step", "0.5", "--start", "-1", "--end", "9",
                                                         "--extrapolate", "hold", "--rates", "world"],
            ["slerp", "--fps", "2", "--method", "squad", "--rates", "body"],
            ["slerp", "--fps", "2", "--method", "spline", "--rates", "world"],
            ["slerp", "--at", "0.5,1", "--method", "nlerp"],
            ["convert", "--in-convention", "unity", "--out-convention", "ros"],
            ["rotate", "aa:0,0,1,90", "--in-axes", "RDF", "--out-axes", "FLU"]]
#: Commands that write one row for all rows (no per-row accounting to check).
SUMMARIES = ("mean", "align")


@FUZZ
@given(st.sampled_from(COMMANDS), stream_text(), st.sampled_from(["fail", "skip"]))
def test_streams(command, stream, on_error):
    data, rows = stream
    result = CliRunner().invoke(cli, [*command, "--on-error", on_error], input=data)
    check(result)
    # Every data row is written or reported (a header line is not a data row).
    if (on_error == "skip" and result.exit_code == 0 and command[0] not in ("slerp", *SUMMARIES)
            and "--summary" not in command):
        out = [line for line in result.stdout.splitlines() if line and not line.startswith("#")]  # a comment header
        reported = len(re.findall(r"\(row skipped\)", result.stderr))
        json_in = starts_like_json(data)
        had_header = not json_in and _first_is_header(data)
        written = len(out) - (1 if had_header and out else 0)
        # JSON in is JSON out (SPEC §18): JSON lines give a line a row and no header; a document
        # (an array, an object over several lines) spans lines, so there is no count to check.
        document = json_in and not all(line.startswith("{") for line in out)
        if "--format" not in command and not document:
            assert written + reported == rows - (1 if had_header else 0), (data, result.stdout, result.stderr)


def starts_like_json(data: bytes) -> bool:
    from quatcli.io.formats.jsonrows import starts_like_json as rule

    return rule(data)


def _lines(data: bytes) -> list[str]:
    text = data.decode("utf-8", errors="replace")
    return [line.rstrip("\r") for line in text.removeprefix("\ufeff").split("\n")]


def _first_is_header(data: bytes) -> bool:
    from quatcli.io.lines import detect_delimiter, is_header, split

    rows = [line for line in _lines(data) if line.strip() and not line.lstrip().startswith("#")]
    if not rows:
        return False
    delimiter = detect_delimiter(rows[0])
    return is_header(split(rows[0], delimiter), split(rows[1], delimiter) if len(rows) > 1 else None)


@FUZZ
@given(st.binary(max_size=200), st.sampled_from(COMMANDS))
def test_random_bytes_on_stdin(data, command):
    check(CliRunner().invoke(cli, command, input=data))


# --- records: any mix of groups, prefixes and roles (SPEC §11) -------------------------

_GROUPS = [["qw", "qx", "qy", "qz"], ["x", "y", "z", "w"], ["Z1", "Y2", "X3"], ["yaw", "pitch", "roll"],
           ["Zrotation", "Xrotation", "Yrotation"], ["rx", "ry", "rz"], ["q[0]", "q[1]", "q[2]", "q[3]"],
           ["tx", "ty", "tz"], ["x", "y", "z"], ["Xposition", "Yposition", "Zposition"]]
_SINGLES = ["t", "time", "TimeUS", "t_ns", "seconds_elapsed", "%time", "seq", "frame", "heading", "label", "fov",
            "Z1", "yaw", "qw"]
_PREFIXES = ["", "a.", "b.", "Hips.", "RB1 ", "pose/", "p_", "Des"]


@st.composite
def record_stream(draw):
    names: list[str] = []
    for _ in range(draw(st.integers(1, 4))):
        group, prefix = draw(st.sampled_from(_GROUPS)), draw(st.sampled_from(_PREFIXES))
        names += [prefix + n for n in group]
    for _ in range(draw(st.integers(0, 3))):
        single = draw(st.sampled_from(_SINGLES))
        if single not in names:  # the input's own repeats are its own
            names.insert(draw(st.integers(0, len(names))), single)
    if len(set(names)) != len(names):
        names = list(dict.fromkeys(names))
    rows = draw(st.integers(1, 4))
    lines = [",".join(names)]
    for r in range(rows):
        fields = []
        for n in names:
            if n == "label":
                fields.append(draw(st.sampled_from(["walk", "run", "a b"])))
            elif n in ("seq", "frame"):
                fields.append(str(r))
            elif n in ("t", "time", "TimeUS", "t_ns", "seconds_elapsed", "%time"):
                fields.append(str(1_000_000 * (r + 1)))
            else:
                fields.append(repr(draw(st.floats(-2, 2, allow_nan=False))))
        lines.append(",".join(fields))
    return names, "\n".join(lines) + "\n"


@FUZZ
@given(record_stream(), st.sampled_from([["convert", "--to", "euler"], ["convert", "--group", "all", "--to", "quat"],
                                         ["convert", "--inverse"], ["compose", "--delta", "--body"],
                                         # a step in the time column's unit: the stamps are 1e6 units
                                         # apart, which --fps 2 would fill with 2e6 samples of seconds
                                         ["slerp", "--step", "500000"], ["convert", "--explain"],
                                         ["euler", "--group", "a"]]))
def test_records_never_crash_delete_or_repeat_a_name(stream, command):
    names, text = stream
    result = CliRunner().invoke(cli, command, input=text)
    assert result.exit_code in (0, 1, 2), (command, text, result.output)
    assert "Traceback" not in result.output and "internal error" not in result.output, (command, text, result.output)
    if result.exit_code != 0 or "--explain" in command:
        return
    header = result.stdout.splitlines()[0].lstrip("# ").split(",")
    assert len(header) == len(set(header)), (command, text, header)         # never a name twice
    if command[0] != "slerp":
        assert len(result.stdout.splitlines()) == len(text.splitlines())  # a row out for every row in
    # Whatever the command did not act on keeps its name (and so its place's meaning).
    kept = [n for n in names if n in ("label", "seq", "frame", "fov", "heading")]
    assert all(n in header for n in kept), (command, text, header)


# --- issue 33: the families the fuzz lacked ------------------------------------------------

_SPECIAL = st.sampled_from(["1e308", "-1e308", "1.7976931348623157e308", "5e-324", "-0.0", "0", "1e-310",
                            "nan", "inf", "-inf", "NaN", "1e400", "0x1p3", "1_0", "١", " 1", "+.5"])
_BAD_OUT = re.compile(r"(^|[,\t ])[-+]?(nan|inf|infinity)($|[,\t ])", re.IGNORECASE | re.MULTILINE)


def clean_check(result) -> None:
    check(result)
    assert "internal error" not in result.output, result.output


@FUZZ
@given(st.lists(st.sampled_from(["a.", "b_", "Hips/", "left.hand.", "q2_"]), min_size=2, max_size=4, unique=True),
       st.lists(st.lists(_SPECIAL | NUMBERS.map(number_text), min_size=4, max_size=4), min_size=1, max_size=5),
       st.sampled_from([["convert", "--to", "euler"], ["euler"], ["mean"], ["convert", "--inverse", "--to", "all"],
                        ["euler", "--unwrap"], ["mean", "--to", "rotvec"]]),
       st.sampled_from(["fail", "skip"]))
def test_several_groups_with_prefixes_and_special_numbers(prefixes, quats, command, on_error):
    header = ["id"] + [f"{p}{n}" for p in prefixes for n in ("qw", "qx", "qy", "qz")]
    rows = [[str(i)] + [x for _ in prefixes for x in q] for i, q in enumerate(quats)]
    text = "\n".join(",".join(r) for r in [header, *rows]) + "\n"
    result = CliRunner().invoke(cli, [*command, "--group", "all", "--on-error", on_error], input=text)
    clean_check(result)
    assert not _BAD_OUT.search(result.stdout), (text, result.stdout)  # SPEC §6: no NaN or inf written
    if result.exit_code == 0 and command[0] != "mean":
        out_header = result.stdout.splitlines()[0].split(",")
        assert len(out_header) == len(set(out_header))
        assert all(any(n.startswith(p) for n in out_header) for p in prefixes)
        skipped = len(re.findall(r"\(row skipped\)", result.stderr))
        assert len(result.stdout.splitlines()) - 1 + skipped == len(rows)


_FIELD_BYTES = st.text(st.sampled_from(["\x00", " ", "\t", "_", "1", ".", "e", "-", "١", "é", "x", "\x0b", "\x1f"]),
                       max_size=6)


@FUZZ
@given(st.lists(_FIELD_BYTES, min_size=1, max_size=6), st.sampled_from([",", "\t", ";"]),
       st.sampled_from([["convert"], ["convert", "--to", "euler"], ["euler"], ["compose", "--before", "q:1,0,0,0"]]))
def test_passed_through_bytes_come_back_as_they_went(labels, delimiter, command):
    if delimiter != ",":
        labels = [label.replace(delimiter, "") for label in labels]
        if delimiter == "\t":  # a field of white space alone at an edge of a tab row is its delimiter's
            labels = [label.strip(" \t") or "x" for label in labels]
    rows = [delimiter.join([label, "1", "0", "0", "0"]) for label in labels]
    text = delimiter.join(["label", "qw", "qx", "qy", "qz"]) + "\n" + "\n".join(rows) + "\n"
    args = [*command, "--delimiter", delimiter] if delimiter == ";" else command
    result = CliRunner().invoke(cli, args, input=text)
    clean_check(result)
    assert result.exit_code == 0, (text, result.output)
    got = [line.split(delimiter)[0] for line in result.stdout.split("\n")[1:-1]]
    assert got == labels, (text, result.stdout)


_JSON_ODD = st.sampled_from(['"\\ud800"', '"\\udfff\\ud800"', '"\\u0000"', '" x "', '"\\t"', "1e400", "-0",
                             '"1_000"', "null", "true", "[]", "{}", '"١٢"', "1e-400", '"\\n"'])


@FUZZ
@given(st.lists(_JSON_ODD, min_size=1, max_size=4), st.sampled_from(['"tag"', '"t\\ud800g"', '"\\u0000"', '" k "']),
       st.sampled_from(["json", "jsonl", "csv", "tsv"]), st.booleans())
def test_json_oddities_in_values_and_keys(values, key, fmt, lines):
    objects = [f'{{{key}: {v}, "qw": 1, "qx": 0, "qy": 0, "qz": 0}}' for v in values]
    text = "\n".join(objects) + "\n" if lines else "[" + ",\n".join(objects) + "]\n"
    result = CliRunner().invoke(cli, ["convert", "--format", fmt], input=text.encode("utf-8"))
    clean_check(result)
    if result.exit_code == 0 and fmt == "json":
        import json

        json.loads(result.stdout_bytes)  # a JSON document out, lone surrogates and all


@FUZZ
@given(st.sampled_from(["fifo", "/dev/stdin", "/dev/null"]), st.lists(st.lists(NUMBERS.map(number_text), min_size=4,
                                                                                 max_size=4).map(",".join), max_size=4),
       st.sampled_from([["convert"], ["euler"], ["mean"], ["convert", "--to", "euler"]]))
def test_files_that_are_not_regular_files_are_read(kind, rows, command):
    import threading

    data = ("\n".join(rows) + "\n").encode() if rows else b""
    if kind == "fifo":
        path = f"/tmp/quatcli-fuzz-{os.getpid()}-{threading.get_ident()}"
        os.mkfifo(path)
        feeder = threading.Thread(target=lambda: open(path, "wb").write(data))
        feeder.start()
        try:
            result = CliRunner().invoke(cli, [*command, path])
        finally:
            feeder.join()
            os.unlink(path)
    elif kind == "/dev/null":
        data = b""
        result = CliRunner().invoke(cli, [*command, "/dev/null"])
    else:
        import subprocess
        import sys

        result = subprocess.run([sys.executable, "-m", "quatcli", *command, "/dev/stdin"], input=data,
                                capture_output=True, timeout=120)
        assert result.returncode in (0, 1) and b"Traceback" not in result.stderr
        assert b"neither a rotation nor a file" not in result.stderr
        return
    clean_check(result)
    assert "neither a rotation nor a file" not in result.output
    if not data:
        assert result.exit_code in (0, 1) and (result.exit_code == 0 or command == ["mean"])
