"""Files as other tools write them (issue 8 and 14's trials): the header
rule, comment headers, names that keep their meaning, units that travel,
time columns, JSON output a jq user can compute with. Every expected
number comes from scipy or a closed form, never from quatcli itself."""

import json

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from tests.cli_helpers import named, numbers, process, run
from tests.rotations import assert_same_rotation, random_quats

S = np.sqrt(0.5)


def ok(*args, input):
    result = run(*args, input=input)
    assert result.exit_code == 0, (result.stdout, result.stderr)
    return result


def lines(text):
    return [line for line in text.splitlines() if line]


# --- the header rule: a data row is never taken for a header -----------------

def _is_number(text):
    try:
        float(text)
    except ValueError:
        return False
    return True


# Labels that are not numbers (a label '0e0' is one, and then the first line is a header by the rule).
labels = st.text(alphabet="abcdefghijklmnopqrstuvwxyz_-:T0123456789", min_size=1, max_size=12).filter(
    lambda s: not _is_number(s))


@given(st.lists(labels, min_size=2, max_size=5), st.integers(0, 2**31))
def test_headerless_rows_with_a_text_field_lose_no_row(names, seed):
    # "a1,1,0,0,0": the first field is text in every row, so it is not a header.
    q = random_quats(len(names), seed=seed % 1000)
    data = "".join(f"{name},{','.join(repr(float(v)) for v in row)}\n" for name, row in zip(names, q))
    out = lines(ok("euler", "--columns", "2,3,4,5", "--quiet", input=data).stdout)
    assert [line.split(",")[0] for line in out] == names
    expected = Rotation.from_quat(q, scalar_first=True).as_euler("ZYX", degrees=True)
    got = numbers("\n".join(line.split(",", 1)[1] for line in out))
    assert_same_rotation(Rotation.from_euler("ZYX", got, degrees=True).as_quat(scalar_first=True),
                         Rotation.from_euler("ZYX", expected, degrees=True).as_quat(scalar_first=True), atol=1e-8)


def test_iso_timestamps_are_data_and_pass_through():
    data = "2024-01-01T00:00:00,1,0,0,0\n2024-01-01T00:00:01,0,0,0,1\n"
    assert ok("convert", "--to", "rotvec", input=data).stdout == (
        "2024-01-01T00:00:00,0,0,0\n2024-01-01T00:00:01,0,0,180\n")


def test_unknown_names_over_numbers_are_a_header():
    # A field that is a number in the next line but not in this one: a header.
    out = ok("convert", "--columns", "2,3,4,5", "--to", "rotvec", input="label,a,b,c,d\ntip,1,0,0,0\n").stdout
    assert out == "label,rx,ry,rz\ntip,0,0,0\n"


def test_no_header_says_the_first_line_is_data():
    result = run("convert", "--no-header", input="w,x,y,z\n1,0,0,0\n")
    assert result.exit_code == 1 and "line 1: the first row holds no numbers (w, x, y, z)" in result.stderr
    assert ok("convert", "--no-header", "--to", "rotvec", input="0,0,0,1\n").stdout == "0,0,180\n"


# --- TUM: the comment header, the delimiter, the round trip --------------------

def tum_text(n=50, seed=1):
    rng = np.random.default_rng(seed)
    q = random_quats(n, seed=seed)
    t = 1305031102.175304 + np.arange(n) * 0.0333
    p = rng.normal(size=(n, 3))
    rows = "".join(f"{ti:.6f} {p_[0]:.4f} {p_[1]:.4f} {p_[2]:.4f} {qi[1]:.9f} {qi[2]:.9f} {qi[3]:.9f} {qi[0]:.9f}\n"
                   for ti, p_, qi in zip(t, p, q))
    return "# ground truth trajectory\n# timestamp tx ty tz qx qy qz qw\n" + rows, t, p, q


def test_tum_comment_header_is_read_and_written_back_as_a_comment():
    text, t, p, q = tum_text()
    out = ok("convert", "--scalar-last", "--quiet", input=text).stdout
    first, *rows = out.splitlines()
    assert first == "# timestamp tx ty tz qx qy qz qw"
    got = numbers("\n".join(rows))
    np.testing.assert_array_equal(got[:, :4], numbers("\n".join(line for line in text.splitlines()[2:]))[:, :4])
    assert_same_rotation(np.roll(got[:, 4:], 1, axis=1), q, atol=1e-8)


def test_tum_round_trip_gives_the_same_rows():
    text, *_ = tum_text(seed=2)
    once = ok("convert", "--scalar-last", "--continuous", "--precision", "exact", "--quiet", input=text).stdout
    twice = ok("convert", "--scalar-last", "--continuous", "--precision", "exact", "--quiet", input=once).stdout
    assert twice == once


def test_tum_to_euler_keeps_the_timestamps_byte_for_byte():
    text, t, p, q = tum_text(seed=3)
    out = ok("euler", "--quiet", input=text).stdout.splitlines()
    assert out[0] == "# timestamp tx ty tz Z1 Y2 X3"
    assert [r.split(" ")[0] for r in out[1:]] == [r.split(" ")[0] for r in text.splitlines()[2:]]
    angles = numbers("\n".join(out[1:]))[:, 4:]
    expected = Rotation.from_quat(q, scalar_first=True)
    assert_same_rotation(Rotation.from_euler("ZYX", angles, degrees=True).as_quat(scalar_first=True),
                         expected.as_quat(scalar_first=True), atol=1e-8)


def test_a_comment_that_names_nothing_is_not_a_header():
    out = ok("convert", "--to", "rotvec", input="# recorded by hand, 2026\n1,0,0,0\n").stdout
    assert out == "0,0,0\n"


# --- names keep their meaning -------------------------------------------------

@pytest.mark.parametrize("order", ["qx,qy,qz,qw", "qw,qx,qy,qz", "qz,qw,qy,qx", "x,y,z,w", "w,z,y,x"])
def test_columns_by_name_read_what_the_names_say(order):
    # The trial: --columns qx,qy,qz,qw on a qx,qy,qz,qw file read w,x,y,z (yaw 180, not 90).
    names = order.split(",")
    q = Rotation.from_euler("ZYX", [90, 10, 5], degrees=True).as_quat(scalar_first=True)
    value = {"w": q[0], "x": q[1], "y": q[2], "z": q[3]}
    header = ",".join(["label", *names])
    row = ",".join(["a", *(repr(float(value[n[-1]])) for n in names)])
    out = ok("euler", "--columns", order, input=f"{header}\n{row}\n").stdout
    np.testing.assert_allclose(numbers(out.splitlines()[1].split(",", 1)[1]), [[90, 10, 5]], atol=1e-9)


def test_columns_by_position_follow_the_order_switch():
    out = ok("euler", "--columns", "1,2,3,4", "--scalar-last", input="0,0,0.7071067811865476,0.7071067811865476\n")
    np.testing.assert_allclose(numbers(out.stdout), [[90, 0, 0]], atol=1e-12)


def test_points_are_no_rotation():
    result = run("convert", input="name,x,y,z\ntip,1,0,0\n")
    assert result.exit_code == 1
    assert "no rotation columns in the header" in result.stderr and "rotate" in result.stderr


# --- units travel with the data -----------------------------------------------

@given(st.lists(st.lists(st.floats(-3, 3), min_size=3, max_size=3), min_size=1, max_size=5),
       st.sampled_from(["euler", "axis-angle", "rotvec", "euler,rotvec"]))
def test_radians_survive_a_pipe(angles, to):
    rows = "Z1,Y2,X3\n" + "".join(",".join(repr(a) for a in row) + "\n" for row in angles)
    q = ok("convert", "--quiet", input=rows).stdout
    out = ok("convert", "--to", to, "--radians", "--precision", "exact", "--quiet", input=q).stdout
    back = ok("convert", "--precision", "exact", "--quiet", input=out).stdout
    # The first group of the output is read back, in its place; the others pass through (SPEC §11).
    got = named(back, [n for n in back.splitlines()[0].split(",") if n.startswith("q")][:4])
    assert_same_rotation(got, numbers(q.split("\n", 1)[1]), atol=1e-12)
    assert "[rad]" in out.splitlines()[0]


def test_radian_columns_are_named_with_their_unit():
    out = ok("convert", "aa:0,0,1,1.5", "--to", "euler,axis-angle,rotvec", "--radians", "--header",
             input=None).stdout
    assert out.splitlines()[0] == "Z1[rad],Y2[rad],X3[rad],ax,ay,az,angle[rad],rx[rad],ry[rad],rz[rad]"


def test_a_unit_that_contradicts_radians_is_bad_usage():
    result = run("convert", "--radians", input="Z1[deg],Y2[deg],X3[deg]\n90,0,0\n")
    assert result.exit_code == 2 and "degrees" in result.stderr
    # Without --radians the header's own unit decides.
    out = ok("convert", "--to", "rotvec", input=f"Z1[rad],Y2[rad],X3[rad]\n{np.pi / 2!r},0,0\n").stdout
    np.testing.assert_allclose(numbers(out.splitlines()[1]), [[0, 0, 90]], atol=1e-12)


# --- keyframe time columns ----------------------------------------------------

KEYS = [(0.0, [1, 0, 0, 0]), (2.0, [S, 0, 0, S])]


def keyframes(header, time_at=0, extra="x"):
    names = header.split(",")
    out = [header]
    for t, q in KEYS:
        row = [repr(float(v)) for v in q]
        row.insert(time_at, repr(t))
        if len(names) > 5:
            row.insert(len(row), extra)
        out.append(",".join(row))
    return "\n".join(out) + "\n"


@pytest.mark.parametrize("header, time_at", [
    ("t,qw,qx,qy,qz", 0), ("time,qw,qx,qy,qz", 0), ("timestamp,qw,qx,qy,qz", 0), ("stamp,qw,qx,qy,qz", 0),
    ("%time,qw,qx,qy,qz", 0), ("qw,qx,qy,qz,sec", 4), ("qw,qx,qy,qz,Time", 4),
])
def test_the_time_column_is_found_by_name_or_as_the_first_other_column(header, time_at):
    out = ok("slerp", "--at", "1", "--to", "rotvec", input=keyframes(header, time_at)).stdout
    time = header.split(",")[time_at]
    assert out.splitlines()[0].split(",").index(time) == (0 if time_at == 0 else 3)   # in its place, by its name
    np.testing.assert_allclose(named(out, [time, "rx", "ry", "rz"]), [[1, 0, 0, 45]], atol=1e-9)


def test_time_column_option_and_errors_name_the_column():
    data = "qw,qx,qy,qz,frame,sec\n1,0,0,0,0,5\n0.7071067811865476,0,0,0.7071067811865476,1,4\n"
    result = run("slerp", "--at", "0.5", "--time-column", "sec", input=data)
    assert result.exit_code == 1 and "column 'sec'" in result.stderr and "found 4 after 5" in result.stderr
    out = ok("slerp", "--at", "0.5", "--time-column", "frame", "--to", "rotvec", input=data).stdout
    assert out.splitlines()[0] == "rx,ry,rz,frame,sec"
    np.testing.assert_allclose(numbers(out.splitlines()[1]), [[0, 0, 45, 0.5, 4.5]], atol=1e-9)
    assert run("slerp", "--at", "0.5", "--time-column", "qw", input=data).exit_code == 2


# --- JSON a jq user can compute with ------------------------------------------

def test_json_passthrough_numbers_are_numbers_and_text_is_text():
    data = "qw,qx,qy,qz,gx,id,name\n1,0,0,0,1.5,007,tip\n1,0,0,0,-2e-3,12,base\n"
    objects = json.loads(ok("convert", "--format", "json", input=data).stdout)
    assert [o["gx"] for o in objects] == [1.5, -0.002]
    assert [o["id"] for o in objects] == ["007", 12]
    assert [o["name"] for o in objects] == ["tip", "base"]


@pytest.mark.parametrize("command", [["convert"], ["euler"], ["rotate", "identity"], ["slerp", "--fps", "1"]])
def test_json_of_no_rows_is_an_empty_array(command):
    assert json.loads(process(*command, "--format", "json", input="").stdout) == []
    assert process(*command, "--format", "jsonl", input="").stdout == b""


# --- numbers that are never NaN, inf or 300 digits ---------------------------

@pytest.mark.parametrize("args", [
    ["convert", "rv:1e300,0,0"], ["euler", "rv:1e300,1e300,0", "--from", "rotvec"],
    ["rotate", "aa:0,0,1,45", "1.5e308,1.5e308,0"], ["slerp", "rv:1e300,0,0", "identity", "--t", "0.5"],
])
def test_overflow_is_an_error_never_nan_or_inf(args):
    result = process(*args)
    assert result.returncode == 1
    assert b"nan" not in result.stdout.lower() and b"inf" not in result.stdout.lower()
    assert b"quatcli: error: argument" in result.stderr


def test_overflowing_rows_are_errors_naming_the_line_and_keep_the_rows_before():
    result = run("rotate", "aa:0,0,1,45", input="1,0,0\n1.5e308,1.5e308,0\n")
    assert result.exit_code == 1 and result.stdout.count("\n") == 1 and "line 2" in result.stderr


def test_huge_magnitudes_print_in_exponent_form():
    out = ok("rotate", "identity", "6.378137e21,0,1e-3", input=None).stdout
    assert out == "6.378137e+21,0,0.001\n"


@given(st.sampled_from([",", "\t", " ", "   ", ";"]), st.integers(0, 3), st.integers(0, 1000),
       st.sampled_from(["euler", "convert --to rotvec,quat", "convert --to quat --scalar-last", "rotate identity"]))
def test_the_fast_path_writes_what_the_row_by_row_path_writes(sep, extra, seed, command):
    # Passed-through numeric columns (timestamps, positions) are cut from the bytes on the
    # fast path; a comment line in the block sends the same rows down the row-by-row path.
    rng = np.random.default_rng(seed)
    q = random_quats(20, seed=seed)
    stamps = [f"{1305031102 + i * 0.0333:.6f}" for i in range(20)]
    cols = [rng.normal(size=20) * 10.0 ** rng.integers(-3, 9) for _ in range(extra)]
    is_rotate = command.startswith("rotate")
    names = ["timestamp", *[f"c{j}" for j in range(extra)], *(["x", "y", "z"] if is_rotate else ["qw", "qx", "qy", "qz"])]
    body = []
    for i in range(20):
        numbers_ = [f"{c[i]:.7g}" for c in cols] + [f"{v:.9f}" for v in (q[i, 1:] if is_rotate else q[i])]
        body.append(sep.join([stamps[i], *numbers_]))
    delimiter = ["--delimiter", ";"] if sep == ";" else []
    fast = "\n".join([sep.join(names), *body]) + "\n"
    slow = "\n".join([sep.join(names), body[0], "# a comment sends this block row by row", *body[1:]]) + "\n"
    args = [*command.split(), "--quiet", *delimiter]
    assert ok(*args, input=fast).stdout == ok(*args, input=slow).stdout
