"""Exit statuses, stderr and signals through a real process."""

import os
import signal
import subprocess
import sys
import time

import pytest

from tests.cli_helpers import process


@pytest.mark.parametrize("args, status, message", [
    (["convert", "q:0,0,0,0"], 1, "quatcli: error: argument 1: a quaternion must be non-zero, found norm 0"),
    (["convert", "q:nan,0,0,1"], 1, "NaN or infinity"),
    (["convert", "q:1,0,0"], 1, 'quat needs 4 numbers, found 3 ("q:1,0,0")'),
    (["convert", "m:1,0,0,0,1,0,0,0,-1"], 1, "det = -1 (a reflection)"),
    (["convert", "m:1,0.1,0,0,1,0,0,0,1"], 1, "found 0.142"),
    (["convert", "m:1,0,0,0,1,0,0,0,0"], 1, "quatcli: error:"),
    (["convert", "aa:0,0,0,45"], 1, "axis must be non-zero"),
    (["convert", "aa:0,0,1,x"], 1, "expected a number, found 'x'"),
    (["convert", "1,2"], 1, "found 2 numbers"),
    (["convert", "m:1,0,0,0,0,1,0,0,0,0,1,0,0.1,0,0,1"], 1, "last row 0,0,0,1"),
    (["convert", "q:1,0,0,0", "--to", "quaternion"], 2, "is not a kind"),
    (["convert", "xyz:1,2,3"], 2, "unknown rotation kind 'xyz'"),
    (["convert", "q:1,0,0,0", "--seq", "ZZY"], 2, "Error: Invalid value for '--seq'"),
    (["convert", "e:ZZY:1,2,3"], 2, "unknown Euler sequence 'ZZY'"),
    (["convert", "q:1,0,0,0", "--format", "yaml"], 2, "Invalid value for '--format'"),
    (["convert", "q:1,0,0,0", "--bogus"], 2, "No such option"),
    (["frobnicate"], 2, "No such command"),
    (["convert", "10,20,30"], 2, "--from"),
])
def test_exit_status_and_message(args, status, message):
    result = process(*args)
    assert result.returncode == status, result.stderr
    stderr = result.stderr.decode()
    assert message in stderr
    assert "Traceback" not in stderr
    assert result.stdout == b""


def test_success_and_warnings_to_stderr():
    result = process("convert", "q:0,0,0,2")
    assert result.returncode == 0
    assert result.stdout == b"0,0,0,1\n"
    assert result.stderr.decode().startswith("quatcli: warning: argument 1: quaternion norm is 2")
    strict = process("convert", "q:0,0,0,2", "--strict")
    assert strict.returncode == 1 and b"quatcli: error:" in strict.stderr and strict.stdout == b""
    quiet = process("convert", "q:0,0,0,2", "--quiet")
    assert quiet.returncode == 0 and quiet.stderr == b""


def test_homogeneous_matrix_is_a_pose_and_orthonormalize_repairs():
    # SPEC §16: a 4×4 argument is a pose; its translation is written before the rotation, as rows write it.
    result = process("convert", "m:0,-1,0,5,1,0,0,6,0,0,1,7,0,0,0,1")
    assert result.returncode == 0 and result.stderr == b""
    assert result.stdout == b"5,6,7,0.707106781,0,0,0.707106781\n"
    fixed = process("convert", "m:1,0.01,0,0,1,0,0,0,1", "--orthonormalize", "--to", "axis-angle")
    assert fixed.returncode == 0
    ax, ay, az, angle = map(float, fixed.stdout.decode().split(","))
    assert (ax, ay) == (0, 0) and abs(angle) < 0.3


def test_version_and_module_entry_point():
    result = process("--version")
    assert result.returncode == 0 and result.stdout.decode().startswith("quatcli, version ")


def test_no_ansi_when_not_a_terminal():
    result = process("convert", "aa:0,0,1,90", "--format", "table")
    assert result.returncode == 0 and b"\x1b[" not in result.stdout and b"qw" in result.stdout


def test_closed_pipe_is_quiet():
    args = ["convert", *["aa:0,0,1,%d" % i for i in range(2000)]]
    p = subprocess.Popen([sys.executable, "-m", "quatcli", *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    first = p.stdout.readline()
    p.stdout.close()
    _, err = p.communicate(timeout=60)
    assert first == b"1,0,0,0\n"
    assert err == b""
    assert p.returncode in (0, -signal.SIGPIPE)


def test_interrupt_exits_130_without_traceback():
    # A command made to block mid-run, so that SIGINT arrives inside it.
    code = ("import sys, time\n"
            "from quatcli.cli import main\n"
            "import quatcli.engine.arguments as arguments\n"
            "def slow(*a, **k):\n"
            "    print('ready', flush=True); time.sleep(30)\n"
            "arguments.read_poses = slow\n"
            "main(['convert', 'identity'])\n")
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    assert p.stdout.readline() == b"ready\n"
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=30)
    assert p.returncode == 130
    assert b"Traceback" not in err


def run_on_terminal(*args: str, env_extra: dict | None = None) -> bytes:
    """Run quatcli with stdout on a pseudo-terminal; return what it showed."""
    import pty

    master, slave = pty.openpty()
    env = {**os.environ, "COLUMNS": "100", **(env_extra or {})}
    env.pop("NO_COLOR", None) if not env_extra or "NO_COLOR" not in env_extra else None
    p = subprocess.Popen([sys.executable, "-m", "quatcli", *args], stdout=slave, stderr=subprocess.PIPE, env=env)
    os.close(slave)
    chunks = []
    while True:
        try:
            data = os.read(master, 65536)
        except OSError:
            break
        if not data:
            break
        chunks.append(data)
    p.wait(timeout=60)
    os.close(master)
    return b"".join(chunks)


def test_terminal_gets_a_table_and_panels():
    shown = run_on_terminal("convert", "aa:0,0,1,90")
    assert b"qw" in shown and b"0.707106781" in shown and b"," not in shown
    panels = run_on_terminal("convert", "aa:0,0,1,90", "--to", "all")
    assert b"rotation 1" in panels and b"euler ZYX" in panels and b"angle" in panels


def test_no_color_means_no_escapes_on_a_terminal():
    assert b"\x1b[" in run_on_terminal("convert", "aa:0,0,1,90")
    assert b"\x1b[" not in run_on_terminal("convert", "aa:0,0,1,90", "--to", "all", env_extra={"NO_COLOR": "1"})


def test_interrupt_during_a_long_stream_with_workers():
    # Enough rows that workers start, then a pipe that stays open: quatcli
    # waits on stdin, with its workers alive, when SIGINT arrives.
    import threading

    rows = ("qw,qx,qy,qz\n" + "0.5,0.5,0.5,0.5\n" * 400_000).encode()
    env = {**os.environ, "QUATCLI_WORKERS": "2"}
    p = subprocess.Popen([sys.executable, "-m", "quatcli", "convert"], stdin=subprocess.PIPE,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env)
    out = []
    drain = threading.Thread(target=lambda: out.append(p.stdout.read()))
    drain.start()
    p.stdin.write(rows)  # not closed: quatcli goes on waiting for more
    p.stdin.flush()
    time.sleep(1.0)
    children = subprocess.run(["pgrep", "-P", str(p.pid)], capture_output=True, text=True).stdout.split()
    assert children, "the workers should be running"
    p.send_signal(signal.SIGINT)
    p.wait(timeout=30)
    drain.join(timeout=30)
    err = p.stderr.read()
    p.stdin.close()
    assert p.returncode == 130
    assert b"Traceback" not in err
    assert out[0].startswith(b"qw,qx,qy,qz\n0.5,0.5,0.5,0.5\n")
    for pid in children:  # no worker outlives it
        assert subprocess.run(["kill", "-0", pid], capture_output=True).returncode != 0


def test_own_output_without_its_header_says_to_add_header():
    # SPEC §14: rows quatcli wrote without a header that cannot be read back say what to add.
    for first, second in ([["slerp", "identity", "aa:0,0,1,90", "--steps", "3"], ["euler"]],
                          [["random", "--to", "euler", "--seed", "1"], ["convert"]]):
        written = process(*first)
        read = process(*second, input=written.stdout)
        assert read.returncode in (1, 2) and b"add --header to the command that wrote it" in read.stderr
        again = process(*second, input=process(*first, "--header").stdout)
        assert again.returncode == 0, again.stderr
