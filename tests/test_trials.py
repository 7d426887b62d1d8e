"""The two trials with real users (issues 8 and 14): each finding as a
class of input, through CliRunner or a real process where pipes, locales
and terminals matter. Expected numbers come from scipy or closed forms."""

import os
import re
import shutil
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation, Slerp

from tests.cli_helpers import numbers, ok, process, run
from tests.rotations import assert_same_rotation, random_quats

S = np.sqrt(0.5)


def quat_rows(q, header="qw,qx,qy,qz", digits=17):
    return header + "\n" + "".join(",".join(f"{v:.{digits}g}" for v in row) + "\n" for row in q)


def warnings_of(stderr):
    return [line for line in stderr.splitlines() if line.startswith("quatcli: warning:")]


# --- warnings that repeat: five, then one summary (8.12) -----------------------

def test_a_flood_of_norm_warnings_is_five_lines_and_a_summary():
    q = random_quats(2000, seed=50)
    text = quat_rows(np.round(q, 4), digits=6)
    norms = np.linalg.norm(np.round(q, 4), axis=1)
    off = np.flatnonzero(np.abs(norms - 1) > 1e-6)
    result = ok("convert", input=text)
    lines = warnings_of(result.stderr)
    assert len(lines) == 6
    assert [int(re.search(r"line (\d+)", w).group(1)) for w in lines[:5]] == list(off[:5] + 2)
    worst = off[np.argmax(np.abs(norms[off] - 1))]
    assert lines[5] == (f"quatcli: warning: {len(off) - 5:,} more rows had a non-unit norm, "
                        f"worst {norms[worst]:.9g} at line {worst + 2}")


def test_norm_tol_decides_which_norms_warn():
    text = quat_rows([[1.0001, 0, 0, 0], [1.00000001, 0, 0, 0]])
    assert len(warnings_of(ok("convert", input=text).stderr)) == 1
    assert warnings_of(ok("convert", "--norm-tol", "1e-3", input=text).stderr) == []
    assert len(warnings_of(ok("convert", "--norm-tol", "0", input=text).stderr)) == 2


def test_the_summary_is_the_same_with_workers_and_without():
    q = np.round(random_quats(30000, seed=51), 4)
    text = quat_rows(q, digits=6).encode()
    code = ("import sys, quatcli.io.reader as s; s.RowReader.BLOCK_BYTES = 65536; "
            "from quatcli.cli import main; main(sys.argv[1:])")
    outs = [subprocess.run([sys.executable, "-c", code, "euler"], input=text, capture_output=True, timeout=120,
                           env={**os.environ, "QUATCLI_WORKERS": w}) for w in ("1", "2")]
    assert outs[0].stdout == outs[1].stdout and outs[0].stderr == outs[1].stderr
    assert b"more rows had a non-unit norm" in outs[0].stderr


# --- gimbal-lock warnings wherever Euler angles are written (8.13, 14.6) --------

@pytest.mark.parametrize("args", [
    ["convert", "aa:0,1,0,89.5", "--to", "euler"],
    ["convert", "aa:0,1,0,89.5", "--to", "quat,euler"],
    ["slerp", "identity", "aa:0,1,0,90", "--t", "1", "--to", "euler"],
    ["euler", "aa:0,1,0,89.5"],
])
def test_every_command_writing_euler_angles_warns_near_gimbal_lock(args):
    assert "near gimbal lock" in run(*args).stderr


@pytest.mark.parametrize("args", [
    ["euler", "e:ZYX:10,90,20", "--to", "quat"],
    ["convert", "aa:0,1,0,89.5", "--to", "quat"],
    ["euler", "e:ZYX:10,90,20", "--to", "matrix", "--strict"],
])
def test_no_gimbal_warning_when_no_euler_angles_are_written(args):
    result = ok(*args)
    assert "gimbal" not in result.stderr


def test_euler_stream_honours_to():
    text = quat_rows(random_quats(5, seed=52))
    out = ok("euler", "--to", "quat,rotvec", input=text).stdout
    assert out.splitlines()[0] == "qw,qx,qy,qz,rx,ry,rz"
    got = numbers("\n".join(out.splitlines()[1:]))
    assert_same_rotation(got[:, :4], random_quats(5, seed=52), atol=1e-8)  # 9 decimals printed


def test_radian_warnings_speak_radians_throughout():
    result = run("convert", "--radians", "--to", "euler", "e:ZYX:0.1,1.5707,0.2")
    warning = warnings_of(result.stderr)[0]
    assert "rad" in warning and "°" not in warning and "π/2" in warning


def test_exact_lock_prints_exact_angles():
    assert ok("euler", "e:ZYX:0,-90,0", "--precision", "exact", "-q").stdout == "0,-90,0\n"
    assert ok("euler", "e:ZYX:0,90,0", "--precision", "exact", "-q").stdout == "0,90,0\n"


# --- usage (8.14, 8.15, 8.17, 14.8) ----------------------------------------------

@pytest.mark.parametrize("args, status, words", [
    (["convert", "foo:1,2,3,4"], 2, "unknown rotation kind 'foo'"),
    (["convert", "-", "q:1,0,0,0"], 2, "'-' reads the rotations from stdin"),
    (["slerp", "--fps", "2", "--step", "0.1"], 2, "exactly one of --at T,T,…, --at-file FILE, --step DT or --fps F: given --step and --fps"),
    (["slerp", "identity", "aa:0,0,1,90", "--fps", "10"], 2, "--fps samples keyframes on stdin"),
    (["compose", "aa:0,0,1,90", "--before", "identity"], 2, "--before and --after compose each row"),
])
def test_usage_errors_say_what_was_meant(args, status, words):
    result = process(*args, input="t,qw,qx,qy,qz\n0,1,0,0,0\n1,1,0,0,0\n")
    assert result.returncode == status
    assert words in result.stderr.decode()


def test_compose_on_rows_without_before_or_after_is_a_usage_error_not_an_echo():
    result = process("compose", input="qw,qx,qy,qz\n1,0,0,0\n")
    assert result.returncode == 2 and result.stdout == b"" and b"--before" in result.stderr


def test_repeated_at_adds_up():
    keys = "t,qw,qx,qy,qz\n0,1,0,0,0\n1,0.7071067811865476,0,0,0.7071067811865476\n"
    out = ok("slerp", "--at", "0.5", "--at", "0.25,1", "--to", "rotvec", input=keys).stdout
    np.testing.assert_allclose(numbers(out.split("\n", 1)[1]), [[0.5, 0, 0, 45], [0.25, 0, 0, 22.5], [1, 0, 0, 90]],
                               atol=1e-9)


def test_all_seqs_names_the_input_of_each_row():
    out = ok("euler", "aa:0,0,1,90", "aa:1,0,0,30", "--all-seqs", "-q").stdout.splitlines()
    headed = ok("euler", "aa:0,0,1,90", "aa:1,0,0,30", "--all-seqs", "-q", "--header").stdout.splitlines()
    assert headed[0] == "input,seq,angle1,angle2,angle3" and headed[1:] == out
    rows = [line.split(",") for line in out]
    assert [r[0] for r in rows] == ["1"] * 24 + ["2"] * 24
    for r in rows:
        expected = Rotation.from_rotvec([0, 0, 90] if r[0] == "1" else [30, 0, 0], degrees=True)
        got = Rotation.from_euler(r[1], [float(v) for v in r[2:]], degrees=True)
        assert (got.inv() * expected).magnitude() < 1e-9
    single = ok("euler", "aa:0,0,1,90", "--all-seqs", "-q").stdout.splitlines()
    assert len(single) == 24 and not single[0].startswith("1,")


def test_skip_with_strict_fails_after_writing_the_good_rows():
    result = run("convert", "--on-error", "skip", "--strict", input="qw,qx,qy,qz\n1,0,0,0\n1,0,0\n0,0,0,1\n")
    assert result.exit_code == 1
    assert result.stdout == "qw,qx,qy,qz\n1,0,0,0\n0,0,0,1\n"
    assert "1 row was skipped" in result.stderr


def test_rotate_help_speaks_of_points():
    text = ok("rotate", "--help").stdout
    assert "hold the point x,y,z" in text
    assert "--no-canonical" not in text and "--continuous" not in text


# --- matrices: repair, not magic (8.7) --------------------------------------------

@pytest.mark.parametrize("matrix, words", [
    ("m:0,0,0,0,0,0,0,0,0", "singular"),
    ("m:1,2,3,4,5,6,7,8,10", "reflection"),
    ("m:1,0,0,0,1,0,0,0,-1", "reflection"),
    ("m:1,2,3,4,5,6,7,8,9", "singular"),
])
def test_orthonormalize_refuses_what_is_no_rotation(matrix, words):
    result = process("convert", matrix, "--orthonormalize")
    assert result.returncode == 1 and words in result.stderr.decode()


def test_orthonormalize_warns_when_the_repair_is_more_than_drift():
    R = Rotation.from_euler("ZYX", [10, 20, 30], degrees=True).as_matrix()
    drift = R + 1e-7
    quiet = ok("convert", "m:" + ",".join(map(repr, drift.ravel().tolist())), "--orthonormalize")
    assert quiet.stderr == ""
    moved = R + np.array([[0.01, 0, 0], [0, 0, 0], [0, 0, 0]])
    loud = ok("convert", "m:" + ",".join(map(repr, moved.ravel().tolist())), "--orthonormalize")
    u, _, vt = np.linalg.svd(moved)
    assert f"moved the matrix by {np.linalg.norm(u @ vt - moved):.3g} (Frobenius norm)" in loud.stderr
    assert_same_rotation(numbers(loud.stdout), Rotation.from_matrix(u @ vt).as_quat(scalar_first=True), atol=1e-9)


# --- 180° turns: one row, one axis (8.10) -----------------------------------------

@pytest.mark.parametrize("literal", ["aa:0,0,1,-180", "aa:0,0,-1,180", "rv:0,0,-180", "q:0,0,0,-1", "e:ZYX:-180,0,0",
                                     "m:-1,0,0,0,-1,0,0,0,1"])
def test_half_turns_agree_across_representations(literal):
    out = numbers(ok("convert", literal, "--to", "quat,axis-angle,rotvec").stdout)[0]
    np.testing.assert_allclose(out, [0, 0, 0, 1, 0, 0, 1, 180, 0, 0, 180], atol=1e-12)


def test_rotate_is_exact_for_exact_turns_at_ecef_magnitudes():
    assert ok("rotate", "aa:0,0,1,90", "6378137,0,0").stdout == "0,6378137,0\n"
    assert ok("rotate", "e:ZYX:90,0,0", "6378137.123,-4.5,1e7").stdout == "4.5,6378137.123,10000000\n"


# --- slerp grids: no lost frame, no noisy or repeated time (8.3, 8.9, 14.1, 14.2) --

@given(st.sampled_from([1e9, 1.7e9, 1.7e18, 0.0, 12.5]), st.sampled_from([(100, None), (30, None), (None, 0.01),
                                                                          (None, 0.25), (None, 1e7)]),
       st.integers(1, 40))
def test_the_grid_keeps_the_last_key_when_it_falls_on_it(start, sampling, frames):
    fps, step = sampling
    spacing = 1.0 / fps if fps else step
    if start >= 1e16 and spacing < 1e6 or start > 0 and spacing < 1e-6 * start / 1e3:
        return  # below the time's own resolution: no grid to speak of
    end = float(repr(start + frames * spacing)) if step else start + frames / fps
    keys = f"t,qw,qx,qy,qz\n{start!r},1,0,0,0\n{end!r},0.7071067811865476,0,0,0.7071067811865476\n"
    args = ["--fps", repr(float(fps))] if fps else ["--step", repr(step)]
    out = ok("slerp", *args, input=keys).stdout.splitlines()[1:]
    times = [float(line.split(",")[0]) for line in out]
    assert len(times) == frames + 1
    assert times[-1] == end and times[0] == start
    assert len(set(line.split(",")[0] for line in out)) == len(out)  # no time printed twice


@pytest.mark.parametrize("fps", ["100", "30", "7"])
def test_many_keys_at_decimal_times_across_chunks(fps):
    # Keys at k·0.1 (0.30000000000000004 and friends), read in many blocks.
    q = random_quats(3000, seed=54)
    keys = "t,qw,qx,qy,qz\n" + "".join(f"{k * 0.1!r},{','.join(map(repr, row.tolist()))}\n" for k, row in enumerate(q))
    code = ("import sys, quatcli.io.reader as s; s.RowReader.BLOCK_BYTES = 8192; "
            "from quatcli.cli import main; main(sys.argv[1:])")
    result = subprocess.run([sys.executable, "-c", code, "slerp", "--fps", fps, "-q"], input=keys.encode(),
                            capture_output=True, timeout=120)
    assert result.returncode == 0, result.stderr
    got = numbers(result.stdout.decode().split("\n", 1)[1])
    assert len(got) == int(np.floor(299.9 * float(fps) + 1e-6)) + 1
    assert got[-1, 0] <= 299.9 + 1e-9
    ref = Slerp(np.arange(3000) * 0.1, Rotation.from_quat(q, scalar_first=True))
    assert_same_rotation(got[::37, 1:], ref(got[::37, 0]).as_quat(scalar_first=True), atol=1e-8)


def test_epoch_keys_lose_no_frame_and_print_no_noise():
    # The trial: 1700000000.000 and .050 at 100 fps gave 5 rows, and --at .05 printed .049999952.
    keys = "t,qw,qx,qy,qz\n1700000000.000,1,0,0,0\n1700000000.050,0.7071067811865476,0,0,0.7071067811865476\n"
    out = ok("slerp", "--fps", "100", input=keys).stdout.splitlines()
    assert [line.split(",")[0] for line in out[1:]] == [
        "1700000000", "1700000000.01", "1700000000.02", "1700000000.03", "1700000000.04", "1700000000.05"]
    assert ok("slerp", "--at", "1700000000.05", input=keys).stdout.splitlines()[1].startswith("1700000000.05,")


def test_precision_zero_never_repeats_a_generated_time():
    keys = "t,qw,qx,qy,qz\n0,1,0,0,0\n2,0,0,0,1\n"
    out = ok("slerp", "--step", "0.3", "--precision", "0", "-q", input=keys).stdout.splitlines()[1:]
    assert [line.split(",")[0] for line in out] == ["0", "0.3", "0.6", "0.9", "1.2", "1.5", "1.8"]


def test_dense_grids_stream_in_blocks_and_match_scipy():
    keys = "t,qw,qx,qy,qz\n0,1,0,0,0\n100,0.5,0.5,0.5,0.5\n"
    result = process("slerp", "--fps", "1000", "--format", "csv", input=keys)
    lines = result.stdout.splitlines()
    assert result.returncode == 0 and len(lines) == 1 + 100001
    got = numbers(b"\n".join(lines[1::997]).decode())
    ref = Slerp([0, 100], Rotation.from_quat([[1, 0, 0, 0], [0.5, 0.5, 0.5, 0.5]], scalar_first=True))
    assert_same_rotation(got[:, 1:], ref(got[:, 0]).as_quat(scalar_first=True), atol=1e-8)


def test_a_grid_of_a_trillion_samples_streams_until_the_pipe_closes():
    keys = b"t,qw,qx,qy,qz\n0,1,0,0,0\n1e9,0.7071067811865476,0,0,0.7071067811865476\n"
    proc = subprocess.Popen([sys.executable, "-m", "quatcli", "slerp", "--fps", "1000"], stdin=subprocess.PIPE,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    proc.stdin.write(keys)
    proc.stdin.close()
    head = [proc.stdout.readline() for _ in range(3)]
    proc.stdout.close()
    assert proc.wait(timeout=60) in (0, -13, 141) and proc.stderr.read() == b""
    assert head[1].startswith(b"0,1,0,0,0") and head[2].startswith(b"0.001,")


def test_long_path_near_a_full_turn_follows_the_relative_axis():
    # slerp q:1,0,0,0 q:-1,0,0,1e-8 --long turned 90° about x.
    out = numbers(ok("slerp", "q:1,0,0,0", "q:-1,0,0,1e-8", "--t", "0.25", "--long", "--to", "axis-angle").stdout)
    np.testing.assert_allclose(out[0, 1:4], [0, 0, 1], atol=1e-9)
    np.testing.assert_allclose(out[0, 4], 90.0, atol=1e-5)
    assert "q and −q" in run("slerp", "q:1,0,0,0", "q:-1,0,0,0", "--t", "0.25", "--long").stderr


# --- locales: ASCII fallback, one encoding (14.4) ----------------------------------

@pytest.mark.parametrize("encoding", ["latin-1", "ascii"])
@pytest.mark.parametrize("args", [["--help"], ["rotate", "--help"], ["slerp", "--help"], ["euler", "aa:0,1,0,89.5"],
                                  ["slerp", "identity", "aa:1,1,0,180", "--t", "0.5"]])
def test_help_and_warnings_never_fail_for_want_of_a_character(encoding, args):
    result = process(*args, env={**os.environ, "PYTHONIOENCODING": encoding})
    assert result.returncode == 0, result.stderr
    assert b"internal error" not in result.stderr
    result.stderr.decode(encoding)  # every byte of the messages in the stream's own encoding
    if encoding == "latin-1":
        assert "Â" not in result.stderr.decode("latin-1")  # no UTF-8 behind a Latin-1 stream


def test_ascii_warnings_spell_the_degree():
    result = process("euler", "aa:0,1,0,89.5", env={**os.environ, "PYTHONIOENCODING": "ascii"})
    assert b"89.5 deg, 0.5 deg from +/-90 deg" in result.stderr


# --- terminal tables (8.18, 8.19) ---------------------------------------------------

needs_pty = pytest.mark.skipif(not shutil.which("script"), reason="needs script(1) for a real pseudo-terminal")


def in_terminal(command: str, columns: int = 80, stdin_file=None) -> str:
    line = f"stty cols {columns}; NO_COLOR=1 {sys.executable} -m quatcli {command}"
    if stdin_file:
        line += f" < {stdin_file}"
    out = subprocess.run(["script", "-qc", line, "/dev/null"], capture_output=True, timeout=120,
                         stdin=subprocess.DEVNULL).stdout
    return out.decode().replace("\r", "")


@needs_pty
@pytest.mark.parametrize("columns", [40, 80, 200])
def test_a_terminal_table_never_cuts_a_number(columns, tmp_path):
    args = "convert e:ZYX:10,20,30 q:0.3,0.2,0.1,0.9 aa:1,2,3,1e-7 --to matrix,euler,rotvec -q"
    shown = in_terminal(args, columns)
    assert "…" not in shown
    csv = process(*args.split(), "--format", "csv").stdout.decode()
    for number in re.split(r"[,\n]", csv.strip()):
        assert number in shown.replace("│", " ").split(), number


@needs_pty
def test_a_stream_on_a_terminal_shows_every_row_aligned(tmp_path):
    q = random_quats(3000, seed=53)
    t = 1305031102.175304 + np.arange(3000) * 0.01
    path = tmp_path / "tum.txt"
    path.write_text("# timestamp qx qy qz qw\n" + "".join(
        f"{ti:.6f} {r[1]!r} {r[2]!r} {r[3]!r} {r[0]!r}\n" for ti, r in zip(t.tolist(), q.tolist())))
    shown = in_terminal("euler -q", 120, path).splitlines()
    assert "…" not in "\n".join(shown)
    assert shown[0].split() == ["timestamp", "Z1", "Y2", "X3"]
    rows = [line for line in shown[1:] if line.strip()]
    assert len(rows) == 3000
    assert len({len(line) for line in rows}) == 1  # one width for every row
    assert [r.split()[0] for r in rows] == [f"{ti:.6f}" for ti in t.tolist()]
    piped = process("euler", "-q", "--format", "csv", input=path.read_bytes()).stdout.decode().splitlines()[1:]
    assert [r.split() for r in rows] == [p.split(",") for p in piped]


@pytest.mark.parametrize("args", [["euler", "--format", "table"], ["convert", "--format", "table", "--to", "all"]])
def test_a_table_into_a_pipe_has_no_escapes(args):
    # SPEC §5: no terminal means no ANSI escapes at all, even when a table is asked for.
    result = process(*args, input="time,qw,qx,qy,qz\n0,1,0,0,0\n1,0.5,0.5,0.5,0.5\n")
    assert result.returncode == 0 and b"\x1b" not in result.stdout
    assert result.stdout.split()[:2] == [b"time", b"qw" if "convert" in args else b"Z1"]


def test_strict_fails_every_warned_row_even_past_the_first_five():
    rows = "".join(f"{1 + k / 10},0,0,0\n" for k in range(1, 9))
    result = run("convert", "--strict", "--on-error", "skip", input="qw,qx,qy,qz\n" + rows + "1,0,0,0\n")
    assert result.exit_code == 1 and result.stdout == "qw,qx,qy,qz\n1,0,0,0\n"
    assert len(re.findall(r"\(row skipped\)", result.stderr)) == 8 and "8 rows were skipped" in result.stderr
