"""Issue 33 item 4: inputs and faults that used to end in an internal error,
a traceback or a silent 141. Each is a class of inputs, run through a real
process (the entry point users run, with its workers)."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading

import pytest

from tests.cli_helpers import process

WORKERS = dict(os.environ, QUATCLI_WORKERS="2")


def clean(result) -> str:
    text = result.stderr.decode("utf-8", errors="replace")
    assert "Traceback" not in text and "internal error" not in text
    return text


@pytest.mark.parametrize("n_rows", [2, 3, 7])
@pytest.mark.parametrize("bad_at", [0, 1, 2])
@pytest.mark.parametrize("bad", ["0 0 0 0", "nan 0 0 1", "0 0 1"])
def test_a_bad_row_in_a_tum_stream_is_named_wherever_its_block_starts(n_rows, bad_at, bad):
    """TUM in, TUM out (a picker takes the columns by name): a chunk whose
    rows are all bad has no columns for the picker, and must say its line."""
    if bad_at >= n_rows or (bad_at == 0 and bad == "0 0 1"):
        pytest.skip("no such row, or a first row that sets the stream's shape")
    rows = [f"{i}.5 1 2 3 0 0 0 1" for i in range(n_rows)]
    rows[bad_at] = f"{bad_at}.5 1 2 3 {bad}"
    text = "# timestamp tx ty tz qx qy qz qw\n" + "\n".join(rows) + "\n"
    for on_error in ("fail", "skip"):
        result = process("convert", "--in-format", "tum", "--format", "tum", "--on-error", on_error,
                         input=text, env=WORKERS)
        err = clean(result)
        assert f"line {bad_at + 2}:" in err  # the header is line 1
        written = result.stdout.decode().splitlines()
        good = [r for i, r in enumerate(rows) if i != bad_at]
        if on_error == "fail":
            assert result.returncode == 1 and written[1:] == rows[:bad_at]
        else:
            assert result.returncode == 0 and written[1:] == good


SURROGATES = ["\ud800", "\udbff", "\udfff", "a\ud800b", "\udc00x", "\ud800\ud800"]


@pytest.mark.parametrize("text", SURROGATES)
@pytest.mark.parametrize("where", ["value", "key"])
def test_a_json_lone_surrogate_passes_through_every_output_format(text, where):
    """Python's json reads a lone ``\\ud800`` escape as a lone surrogate, which
    UTF-8 cannot encode: JSON output escapes it again (the same document), a
    delimited output writes UTF-8's own three bytes for it (WTF-8)."""
    key, value = ("tag", text) if where == "value" else ("tag" + text, "x")
    doc = json.dumps([{key: value, "qw": 1, "qx": 0, "qy": 0, "qz": 0}] * 2)
    for fmt in ("json", "jsonl"):
        result = process("convert", "--format", fmt, input=doc)
        clean(result)
        assert result.returncode == 0
        objects = json.loads(result.stdout) if fmt == "json" else \
            [json.loads(line) for line in result.stdout.splitlines()]
        assert [o[key] for o in objects] == [value, value]
    result = process("convert", "--format", "csv", input=doc)
    clean(result)
    assert result.returncode == 0
    expect = f"{key},qw,qx,qy,qz\n" + f"{value},1,0,0,0\n" * 2
    assert result.stdout == expect.encode("utf-8", "surrogatepass")


@pytest.mark.skipif(not os.path.exists("/proc/self/task"), reason="finds the workers through /proc")
def test_a_killed_worker_is_a_plain_error_naming_it_not_a_closed_pipe():
    """The OOM killer's SIGKILL on a worker, with stdout a pipe: exit 1 and a
    message naming the worker and the signal, never 141 (SIGPIPE from the dead
    worker's task pipe), whose silence is the same as ``| head``'s."""
    proc = subprocess.Popen([sys.executable, "-m", "quatcli", "convert", "--to", "euler"], stdin=subprocess.PIPE,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=WORKERS)
    got: dict[str, bytes] = {}
    readers = [threading.Thread(target=lambda k=k, s=s: got.__setitem__(k, s.read()))
               for k, s in (("out", proc.stdout), ("err", proc.stderr))]
    for t in readers:
        t.start()
    killed = None
    block = b"1,0,0,0\n" * 50_000
    try:
        for i in range(400):
            proc.stdin.write(block)
            if killed is None and i >= 4:
                children = open(f"/proc/{proc.pid}/task/{proc.pid}/children").read().split()
                if children:
                    killed = int(children[0])
                    os.kill(killed, signal.SIGKILL)
        proc.stdin.close()
    except BrokenPipeError:
        pass  # the parent stopped reading: it has seen the death
    proc.wait(timeout=120)
    for t in readers:
        t.join()
    assert killed is not None, "the run forked no worker"
    err = got["err"].decode()
    assert proc.returncode == 1, (proc.returncode, err)
    assert f"pid {killed}" in err and "SIGKILL" in err and "Traceback" not in err
    assert "internal error" not in err
    written = got["out"].count(b"\n")
    assert 0 < written < 400 * 50_000 and written % 1 == 0


def test_the_package_imports_nothing_before_the_launcher_has_its_handler():
    """The console script imports quatcli/__init__.py before the launcher's
    Ctrl-C handler exists: that window holds no import (typing took 4 ms)."""
    code = ("import sys; before = set(sys.modules); import quatcli, quatcli.launcher; "
            "print(sorted(set(sys.modules) - before))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert json.loads(out.replace("'", '"')) == ["quatcli", "quatcli.launcher"]


@pytest.mark.parametrize("argv0, quiet", [("/usr/local/bin/quatcli", True), ("my_script.py", False)])
def test_ctrl_c_while_the_package_loads_prints_no_traceback_for_the_console_script(argv0, quiet):
    """A KeyboardInterrupt raised once quatcli/__init__.py has begun (here just
    after it, where the rest of the console script's imports run) ends with
    status 130 and a new line for the command; a library user's program keeps
    Python's own traceback."""
    code = f"import sys; sys.argv[0] = {argv0!r}; import quatcli; raise KeyboardInterrupt"
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode in (130, -signal.SIGINT)
    assert ("Traceback" not in result.stderr) == quiet
