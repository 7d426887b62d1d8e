"""Rows on stdin (SPEC §4): through CliRunner, and through real pipes."""

import subprocess
import sys

import numpy as np
import pytest
from scipy.spatial.transform import Rotation, Slerp

from tests.cli_helpers import named, numbers, process, run
from tests.rotations import assert_same_rotation, random_quats

S = np.sqrt(0.5)


def ok(*args, input):
    result = run(*args, input=input)
    assert result.exit_code == 0, result.output
    return result


def csv_rows(text):
    return [line.split(",") for line in text.strip().splitlines()]


# --- reading -----------------------------------------------------------------

@pytest.mark.parametrize("sep", [",", "\t", " ", "   "])
def test_delimiters(sep):
    data = sep.join(["1", "0", "0", "0"]) + "\n" + sep.join(["0", "0", "0", "1"]) + "\n"
    out = numbers(ok("convert", "--to", "rotvec", input=data).stdout)
    np.testing.assert_allclose(out, [[0, 0, 0], [0, 0, 180]], atol=1e-12)


def test_comments_blank_lines_crlf_and_bom_keep_line_numbers():
    data = "\ufeff# recorded 2026\r\nqw,qx,qy,qz\r\n\r\n1,0,0,0\r\n# note\r\n1,0,0\r\n"
    result = run("convert", input=data.encode())
    assert result.exit_code == 1
    assert result.stdout == "qw,qx,qy,qz\n1,0,0,0\n"
    assert "quatcli: error: line 6: expected 4 fields, found 3 ('1,0,0')" in result.stderr


@pytest.mark.parametrize("header, row", [
    ("w,x,y,z", "0.70710678118654757,0,0,0.70710678118654757"),
    ("x,y,z,w", "0,0,0.70710678118654757,0.70710678118654757"),
    ("q_w,q_x,q_y,q_z", "0.70710678118654757,0,0,0.70710678118654757"),
    ("qx,qy,qz,qw", "0,0,0.70710678118654757,0.70710678118654757"),
    ("r11,r12,r13,r21,r22,r23,r31,r32,r33", "0,-1,0,1,0,0,0,0,1"),
    ("ax,ay,az,angle", "0,0,1,90"),
    ("rx,ry,rz", "0,0,90"),
    ("Z1,Y2,X3", "90,0,0"),
    ("x1,y2,z3", "0,0,90"),
    ("Z1,X2,Z3", "45,0,45"),
    ("roll,pitch,yaw", "0,0,90"),
])
def test_known_header_names_need_no_flags(header, row):
    out = numbers(ok("convert", "--to", "axis-angle", input=f"{header}\n{row}\n").stdout.split("\n", 1)[1])
    np.testing.assert_allclose(out, [[0, 0, 1, 90]], atol=1e-9)


def test_own_output_reads_back():
    q = random_quats(50, seed=30)
    data = "qw,qx,qy,qz\n" + "\n".join(",".join(repr(v) for v in row) for row in q.tolist()) + "\n"
    everything = ok("convert", "--to", "all", "--precision", "exact", input=data).stdout
    for source in ("quat", "matrix", "axis-angle", "rotvec", "euler"):
        back = ok("convert", "--from", source, "--precision", "exact", input=everything).stdout
        # Read from the --from group's columns, written in their place; every other group passes
        # through, and the new quaternion, whose names the old one holds, is marked as pandas marks a repeat.
        new = "qw,qx,qy,qz" if source == "quat" else "qw.1,qx.1,qy.1,qz.1"
        assert_same_rotation(named(back, new), q, atol=4e-15)
        replaced = {"quat": 4, "matrix": 9, "axis-angle": 4, "rotvec": 3, "euler": 3}[source]
        assert len(back.splitlines()[0].split(",")) == len(everything.splitlines()[0].split(",")) - replaced + 4


def test_header_only_order_of_output_follows_switches():
    # The header only says how to read; the order follows --scalar-last (SPEC §4), and a
    # quaternion named x, y, z, w keeps its own names (SPEC §18).
    out = ok("convert", "--scalar-last", input="x,y,z,w\n0,0,0,1\n").stdout
    assert out == "x,y,z,w\n0,0,0,1\n"
    out = ok("convert", input="x,y,z,w\n0,0,0,1\n").stdout
    assert out == "w,x,y,z\n1,0,0,0\n"
    out = ok("convert", "--scalar-last", input="qw,qx,qy,qz\n1,0,0,0\n").stdout
    assert out == "qx,qy,qz,qw\n0,0,0,1\n"


def test_columns_by_name_and_index_and_passthrough_in_place():
    data = "id,a,b,c,d,note\n7,1,0,0,0,start\n8,0,0,0,1,end\n"
    for spec in ("a,b,c,d", "2,3,4,5"):
        out = ok("convert", "--columns", spec, "--to", "rotvec", input=data).stdout
        assert out == "id,rx,ry,rz,note\n7,0,0,0,start\n8,0,0,180,end\n"
    bad = run("convert", "--columns", "a,b,zz,d", input=data)
    assert bad.exit_code == 2 and "no column named 'zz'" in bad.output


def test_passthrough_example_from_the_spec():
    out = ok("convert", "--to", "euler", input="time,qw,qx,qy,qz\n0.5,1,0,0,0\n").stdout
    assert out == "time,Z1,Y2,X3\n0.5,0,0,0\n"


def test_header_out_only_when_in_or_asked():
    assert ok("convert", input="1,0,0,0\n").stdout == "1,0,0,0\n"
    assert ok("convert", "--header", input="1,0,0,0\n").stdout == "qw,qx,qy,qz\n1,0,0,0\n"
    assert ok("convert", "-", input="1,0,0,0\n").stdout == "1,0,0,0\n"


def test_empty_input_and_header_alone():
    result = ok("convert", input="")
    assert result.stdout == "" and result.stderr == ""
    assert ok("convert", "--to", "rotvec", input="qw,qx,qy,qz\n").stdout == "rx,ry,rz\n"
    assert ok("convert", input="# only a comment\n\n").stdout == ""


def test_three_bare_numbers_need_from():
    assert run("convert", input="1,2,3\n").exit_code == 2
    out = ok("convert", "--from", "rotvec", "--to", "quat", input="0,0,180\n").stdout
    np.testing.assert_allclose(numbers(out), [[0, 0, 0, 1]], atol=1e-12)


def test_in_seq_converts_a_stream_between_sequences():
    angles = np.random.default_rng(31).uniform(-80, 80, size=(20, 3))
    data = "\n".join(",".join(map(repr, a)) for a in angles.tolist()) + "\n"
    out = numbers(ok("convert", "--from", "euler", "--in-seq", "XYZ", "--seq", "zxz", "--to", "euler",
                     "--precision", "exact", input=data).stdout)
    expected = Rotation.from_euler("XYZ", angles, degrees=True)
    assert_same_rotation(Rotation.from_euler("zxz", out, degrees=True).as_quat(scalar_first=True),
                         expected.as_quat(scalar_first=True), atol=1e-13)


# --- nothing lost silently ---------------------------------------------------

BAD = "qw,qx,qy,qz\n1,0,0,0\n0,0,0,0\n1,0,0\nnan,0,0,1\n0,0,0,1\nx,0,0,1\n0,1,0,0\n"


def test_fail_writes_good_rows_before_the_bad_one():
    result = run("convert", input=BAD)
    assert result.exit_code == 1
    assert result.stdout == "qw,qx,qy,qz\n1,0,0,0\n"
    assert result.stderr == "quatcli: error: line 3: a quaternion must be non-zero, found norm 0\n"


def test_skip_reports_every_bad_row_and_counts():
    result = run("convert", "--on-error", "skip", input=BAD)
    assert result.exit_code == 0
    assert result.stdout == "qw,qx,qy,qz\n1,0,0,0\n0,0,0,1\n0,1,0,0\n"
    lines = result.stderr.strip().splitlines()
    assert [l.split(":")[2].strip() for l in lines[:-1]] == ["line 3", "line 4", "line 5", "line 7"]
    assert lines[-1] == "quatcli: warning: skipped 4 bad rows of 7"
    # rows out + rows reported = rows in
    assert len(result.stdout.splitlines()) - 1 + 4 == 7


def test_skip_count_survives_quiet():
    result = run("convert", "--on-error", "skip", "--quiet", input=BAD)
    assert result.stderr == "quatcli: warning: skipped 4 bad rows of 7\n"


def test_warnings_name_lines_and_strict_stops_there():
    data = "qw,qx,qy,qz\n1,0,0,0\n2,0,0,0\n1,0,0,0\n"
    result = run("convert", input=data)
    assert result.exit_code == 0 and "line 3: quaternion norm is 2" in result.stderr
    strict = run("convert", "--strict", input=data)
    assert strict.exit_code == 1 and strict.stdout == "qw,qx,qy,qz\n1,0,0,0\n"
    assert "line 3" in strict.stderr


def test_errors_across_chunks_keep_line_numbers(monkeypatch):
    import quatcli.io.reader

    monkeypatch.setattr(quatcli.io.reader.RowReader.__init__, "__kwdefaults__",
                        {**quatcli.io.reader.RowReader.__init__.__kwdefaults__, "chunk_rows": 3, "line_buffered": False})
    data = "qw,qx,qy,qz\n" + "1,0,0,0\n" * 7 + "1,0,0\n" + "1,0,0,0\n"
    result = run("convert", input=data)
    assert result.exit_code == 1
    assert len(result.stdout.splitlines()) == 8
    assert "line 9:" in result.stderr
    skipped = run("convert", "--on-error", "skip", "--continuous", input=data)
    assert len(skipped.stdout.splitlines()) == 9 and "skipped 1 bad row of 9" in skipped.stderr


def test_reflection_matrix_row():
    result = run("convert", input="1,0,0,0,1,0,0,0,-1\n")
    assert result.exit_code == 1 and "line 1: a rotation matrix needs det = +1" in result.stderr


# --- commands on streams -------------------------------------------------------

def test_compose_before_after_is_after_row_before():
    q = random_quats(30, seed=32)
    data = "qw,qx,qy,qz\n" + "\n".join(",".join(map(repr, r)) for r in q.tolist()) + "\n"
    out = ok("compose", "--before", "aa:0,0,1,90", "--after", "e:ZYX:10,20,30", "--precision", "exact",
             input=data).stdout
    b = Rotation.from_rotvec([0, 0, 90], degrees=True)
    a = Rotation.from_euler("ZYX", [10, 20, 30], degrees=True)
    expected = (a * Rotation.from_quat(q, scalar_first=True) * b).as_quat(scalar_first=True)
    assert_same_rotation(numbers(out.split("\n", 1)[1]), expected, atol=2e-15)


def test_rotate_points_from_stdin_with_passthrough():
    out = ok("rotate", "aa:0,0,1,90", input="name,x,y,z\ntip,1,0,0\nbase,0,2,0\n").stdout
    assert out == "name,x,y,z\ntip,0,1,0\nbase,-2,0,0\n"
    out = ok("rotate", "aa:0,0,1,90", "--inverse", input="1 0 0\n").stdout
    assert out == "0 -1 0\n"  # the input's own delimiter (SPEC §4)
    assert ok("rotate", "aa:0,0,1,90", "--inverse", "--format", "csv", input="1 0 0\n").stdout == "0,-1,0\n"
    bad = run("rotate", "aa:0,0,1,90", input="1,0,0\n1,inf,0\n")
    assert bad.exit_code == 1 and bad.stdout == "0,1,0\n" and "line 2" in bad.stderr


def test_euler_stream_names_lines_in_gimbal_warnings():
    result = ok("euler", input="qw,qx,qy,qz\n1,0,0,0\n0.7071067811865476,0,0.7071067811865476,0\n")
    assert "line 3: near gimbal lock (ZYX)" in result.stderr
    assert "line 2" not in result.stderr


def test_continuous_quaternions():
    path = Rotation.from_euler("z", np.linspace(0, 720, 50)[:, None], degrees=True).as_quat(scalar_first=True)
    data = "qw,qx,qy,qz\n" + "\n".join(",".join(map(repr, r)) for r in path.tolist()) + "\n"
    plain = numbers(ok("convert", "--precision", "exact", input=data).stdout.split("\n", 1)[1])
    smooth = numbers(ok("convert", "--continuous", "--precision", "exact", input=data).stdout.split("\n", 1)[1])
    assert (np.sum(plain[1:] * plain[:-1], axis=1) < 0).any()  # canonical signs jump
    assert (np.sum(smooth[1:] * smooth[:-1], axis=1) >= 0).all()
    assert_same_rotation(smooth, path, atol=2e-15)


def test_unwrap_keeps_angles_continuous():
    yaw = np.linspace(0, 720, 61)
    data = "yaw,pitch,roll\n" + "\n".join(f"{y},0,0" for y in yaw) + "\n"
    wrapped = numbers(ok("euler", input=data).stdout.split("\n", 1)[1])
    assert np.abs(np.diff(wrapped[:, 0])).max() > 180
    unwrapped = numbers(ok("euler", "--unwrap", input=data).stdout.split("\n", 1)[1])
    np.testing.assert_allclose(unwrapped[:, 0], yaw, atol=1e-9)


# --- slerp over keyframes ------------------------------------------------------

KEYS = "t,qw,qx,qy,qz\n0,1,0,0,0\n1,0.70710678118654757,0,0,0.70710678118654757\n3,0,0,0,1\n"


def test_slerp_fps_step_and_at_against_scipy():
    times = np.array([0.0, 1.0, 3.0])
    keys = Rotation.from_quat([[1, 0, 0, 0], [S, 0, 0, S], [0, 0, 0, 1]], scalar_first=True)
    oracle = Slerp(times, keys)
    out = numbers(ok("slerp", "--fps", "4", "--precision", "exact", input=KEYS).stdout.split("\n", 1)[1])
    np.testing.assert_allclose(out[:, 0], np.arange(13) / 4)
    assert_same_rotation(out[:, 1:], oracle(out[:, 0]).as_quat(scalar_first=True), atol=1e-15)
    step = numbers(ok("slerp", "--step", "0.7", input=KEYS).stdout.split("\n", 1)[1])
    np.testing.assert_allclose(step[:, 0], [0, 0.7, 1.4, 2.1, 2.8])
    at = numbers(ok("slerp", "--at", "2.5,0.5", "--to", "rotvec", input=KEYS).stdout.split("\n", 1)[1])
    np.testing.assert_allclose(at, [[2.5, 0, 0, 157.5], [0.5, 0, 0, 45]], atol=1e-9)


def test_slerp_keyframes_errors():
    outside = run("slerp", "--at", "4", input=KEYS)
    assert outside.exit_code == 1 and "query time 4 is outside the keyframes' [0, 3]" in outside.stderr
    held = ok("slerp", "--at", "-1,4", "--extrapolate", "hold", "--to", "rotvec", input=KEYS).stdout
    np.testing.assert_allclose(numbers(held.split("\n", 1)[1]), [[-1, 0, 0, 0], [4, 0, 0, 180]], atol=1e-9)
    back = run("slerp", "--fps", "2", input="t,qw,qx,qy,qz\n0,1,0,0,0\n2,1,0,0,0\n1,1,0,0,0\n")
    assert back.exit_code == 1 and "line 4: keyframe times (column 't') must increase strictly, found 1 after 2" in back.stderr
    assert numbers(back.stdout.split("\n", 1)[1])[:, 0].tolist() == [0, 0.5, 1, 1.5, 2]
    same = run("slerp", "--fps", "2", input="t,qw,qx,qy,qz\n0,1,0,0,0\n0,1,0,0,0\n")
    assert same.exit_code == 1 and "line 3" in same.stderr
    assert run("slerp", input=KEYS).exit_code == 2  # no --at/--step/--fps


def test_slerp_keyframes_warn_when_180_apart_and_survive_identical_keys():
    result = ok("slerp", "--fps", "1", input="t,qw,qx,qy,qz\n0,1,0,0,0\n1,0,1,0,0\n2,0,1,0,0\n")
    assert "lines 2–3: keyframes 180° apart" in result.stderr
    out = numbers(result.stdout.split("\n", 1)[1])
    assert np.isfinite(out).all() and len(out) == 3


# --- through real pipes --------------------------------------------------------

def test_pipe_into_itself():
    first = process("convert", "--to", "all", "--header", input="1,0,0,0\n0,0,0,1\n")
    second = process("convert", "--from", "euler", "--to", "quat", input=first.stdout)
    assert second.returncode == 0, second.stderr
    # The Euler columns become a quaternion in their place; the others pass through (SPEC §11).
    assert second.stdout.decode().splitlines()[0].endswith("rx,ry,rz,qw.1,qx.1,qy.1,qz.1")
    np.testing.assert_array_equal(named(second.stdout.decode(), "qw.1,qx.1,qy.1,qz.1"), [[1, 0, 0, 0], [0, 0, 0, 1]])


def test_pipe_exit_status_and_good_rows():
    result = process("convert", input=BAD)
    assert result.returncode == 1
    assert result.stdout == b"qw,qx,qy,qz\n1,0,0,0\n"
    assert b"line 3" in result.stderr and b"Traceback" not in result.stderr


def test_head_closes_the_pipe_quietly():
    rows = "qw,qx,qy,qz\n" + "1,0,0,0\n" * 300_000
    p = subprocess.Popen([sys.executable, "-m", "quatcli", "convert", "--to", "euler"], stdin=subprocess.PIPE,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    head = subprocess.Popen(["head", "-1"], stdin=p.stdout, stdout=subprocess.PIPE)
    p.stdout.close()
    try:
        p.stdin.write(rows.encode())
        p.stdin.close()
    except BrokenPipeError:
        pass
    out, _ = head.communicate(timeout=60)
    err = p.stderr.read()
    p.wait(timeout=60)
    assert out == b"Z1,Y2,X3\n"
    assert err == b""


def test_line_buffered_answers_each_line_as_it_arrives():
    p = subprocess.Popen([sys.executable, "-m", "quatcli", "convert", "--line-buffered", "--to", "rotvec"],
                         stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        for row, expected in (("1,0,0,0", b"0,0,0\n"), ("0,0,0,1", b"0,0,180\n")):
            p.stdin.write((row + "\n").encode())
            p.stdin.flush()
            assert p.stdout.readline() == expected  # answered before the next line is written
    finally:
        p.stdin.close()
        p.wait(timeout=60)
    assert p.returncode == 0


# --- long streams: many chunks, in one process and in workers --------------------

def long_input(n=5000, bad_every=None):
    q = random_quats(n, seed=33)
    rows = [",".join(repr(v) for v in r) for r in q.tolist()]
    if bad_every:
        for i in range(bad_every, n, bad_every):
            rows[i] = "1,0,0"
    return q, "qw,qx,qy,qz\n" + "\n".join(rows) + "\n"


@pytest.mark.parametrize("workers", ["1", "2"])
def test_many_chunks_lose_nothing(workers):
    q, data = long_input()
    env = {**__import__("os").environ, "QUATCLI_WORKERS": workers}
    # Small blocks force many chunks; a real process is needed for the workers.
    code = ("import sys, quatcli.io.reader as s; s.RowReader.BLOCK_BYTES = 4096; "
            "from quatcli.cli import main; main(sys.argv[1:])")
    result = subprocess.run([sys.executable, "-c", code, "convert", "--precision", "exact"], input=data.encode(),
                            capture_output=True, env=env, timeout=120)
    assert result.returncode == 0, result.stderr
    out = numbers(result.stdout.decode().split("\n", 1)[1])
    assert len(out) == len(q)
    assert_same_rotation(out, q, atol=2e-15)


@pytest.mark.parametrize("workers", ["1", "2"])
def test_many_chunks_errors_and_skips_like_one_process(workers):
    _, data = long_input(bad_every=700)
    env = {**__import__("os").environ, "QUATCLI_WORKERS": workers}
    code = ("import sys, quatcli.io.reader as s; s.RowReader.BLOCK_BYTES = 4096; "
            "from quatcli.cli import main; main(sys.argv[1:])")
    fail = subprocess.run([sys.executable, "-c", code, "convert"], input=data.encode(), capture_output=True,
                          env=env, timeout=120)
    assert fail.returncode == 1
    assert len(fail.stdout.splitlines()) == 1 + 700  # header + the good rows before line 702
    assert fail.stderr.decode() == "quatcli: error: line 702: expected 4 fields, found 3 ('1,0,0')\n"
    skip = subprocess.run([sys.executable, "-c", code, "convert", "--on-error", "skip"], input=data.encode(),
                          capture_output=True, env=env, timeout=120)
    assert skip.returncode == 0
    warnings = skip.stderr.decode().splitlines()
    assert [w.split(":")[2].strip() for w in warnings[:-1]] == [f"line {i + 2}" for i in range(700, 5000, 700)]
    assert warnings[-1] == "quatcli: warning: skipped 7 bad rows of 5,000"
    assert len(skip.stdout.splitlines()) == 1 + 5000 - 7


def test_slerp_keyframes_long_path_and_hold():
    keys = "t,qw,qx,qy,qz\n0,1,0,0,0\n1,-0.7071067811865476,0,0,0.7071067811865476\n"  # 270° about z
    short = ok("slerp", "--at", "0.5", "--to", "rotvec", input=keys).stdout
    np.testing.assert_allclose(numbers(short.split("\n", 1)[1]), [[0.5, 0, 0, -45]], atol=1e-9)
    long = ok("slerp", "--at", "0.5,2", "--long", "--extrapolate", "hold", "--to", "rotvec", input=keys).stdout
    np.testing.assert_allclose(numbers(long.split("\n", 1)[1]), [[0.5, 0, 0, 135], [2, 0, 0, -90]], atol=1e-9)
    grid = ok("slerp", "--step", "0.5", "--long", "--to", "rotvec", input=keys).stdout
    np.testing.assert_allclose(numbers(grid.split("\n", 1)[1]), [[0, 0, 0, 0], [0.5, 0, 0, 135], [1, 0, 0, -90]],
                               atol=1e-9)


def test_digit_separators_are_not_numbers_on_any_path():
    assert run("convert", "q:1_0,0,0,0").exit_code == 1
    result = run("convert", "--on-error", "skip", input="1,0,0,0\n1_0,0,0,0\n")
    assert result.stdout == "1,0,0,0\n" and "line 2: expected a number, found '1_0'" in result.stderr


def test_json_streams_are_valid_with_times_as_numbers():
    import json

    data = "time,qw,qx,qy,qz,name\n0,1,0,0,0,a\n+.5,0,0,0,1,007\n"
    rows = json.loads(ok("convert", "--format", "json", "--to", "euler", input=data).stdout)
    assert rows == [{"time": 0, "euler": {"seq": "ZYX", "angles": [0, 0, 0]}, "name": "a"},
                    {"time": 0.5, "euler": {"seq": "ZYX", "angles": [180, 0, 0]}, "name": "007"}]
    lines = ok("slerp", "--at", "0.25", "--format", "jsonl", input=KEYS).stdout.splitlines()
    assert json.loads(lines[0])[KEYS.split(",", 1)[0]] == 0.25      # the time keeps its own name (SPEC §11)
    assert ok("convert", "--format", "json", input="qw,qx,qy,qz\n").stdout == "[]\n"


def test_keyframe_header_alone_gives_the_output_header():
    assert ok("slerp", "--fps", "2", input="t,qw,qx,qy,qz\n").stdout == "t,qw,qx,qy,qz\n"
    assert ok("slerp", "--fps", "2", "--to", "euler", input="t,qw,qx,qy,qz\n").stdout == "t,Z1,Y2,X3\n"


def test_a_peeked_stream_reads_into_a_buffer_head_first():
    """The reader fills one reused buffer (readinto): the bytes peeked to
    choose a reader come first, then the stream's, none lost or repeated."""
    import io

    from quatcli.io.rows import Peeked

    for inner in (io.BytesIO(b"3,4\n5,6\n"), io.BufferedReader(io.BytesIO(b"3,4\n5,6\n"))):
        stream, buffer, got = Peeked(inner, b"w,x\n1,2\n"), bytearray(5), b""
        while n := stream.readinto(buffer):
            got += bytes(buffer[:n])
        assert got == b"w,x\n1,2\n3,4\n5,6\n"
