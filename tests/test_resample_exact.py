"""Issue 33 items 6 and 7: resampling that keeps the input's own range and
grid, and FILE arguments that are not regular files."""

from __future__ import annotations

import os
import subprocess
import sys
import threading

import numpy as np
import pytest

from tests.cli_helpers import named, process, run


def heading_keys(seed: int, n: int = 9) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    t = np.concatenate(([0.0], np.cumsum(rng.uniform(0.3, 1.5, n - 1))))
    yaw = rng.uniform(0, 360, n)
    yaw[0], yaw[1] = 359.5, 0.25  # across north: the −180/180 and 0/360 seams both near
    return t, yaw


@pytest.mark.parametrize("method", ["slerp", "squad", "spline"])
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_headings_written_in_0_360_stay_there_and_keys_come_back_as_written(method, seed):
    t, yaw = heading_keys(seed)
    text = "t,yaw,pitch,roll\n" + "".join(f"{a!r},{b!r},0,0\n" for a, b in zip(t.tolist(), yaw.tolist()))
    at = ",".join(map(repr, t.tolist()))
    result = run("slerp", "--method", method, "--to", "euler", "--fps", "7", input=text)
    assert result.exit_code == 0, result.output
    out = named(result.stdout, "Z1")[:, 0]
    assert out.min() >= 0 and out.max() < 360
    keys = run("slerp", "--method", method, "--to", "euler", "--at", at, input=text)
    np.testing.assert_allclose(named(keys.stdout, "Z1")[:, 0], yaw, atol=1e-9)


@pytest.mark.parametrize("fps", [30, 24, 60, 29.97, 1000])
def test_the_fps_grid_is_k_over_fps_exactly(fps):
    """Keys authored at k/fps (as an animation tool writes them) come back
    at exactly k/fps: one division, not k·(1/fps)."""
    n = 3 * int(fps) + 1
    times = [k / fps for k in range(0, n, 7)]
    text = "t,qw,qx,qy,qz\n" + "".join(f"{x!r},1,0,0,0\n" for x in times)
    result = run("slerp", "--fps", str(fps), "--precision", "exact", input=text)
    got = named(result.stdout, "t")[:, 0]
    assert got.tolist() == [k / fps for k in range(len(got))]
    assert len(got) == int(round(times[-1] * fps)) + 1


@pytest.mark.parametrize("angle", [-1e-14, -1e-11, -4e-10, -0.0, 0.0, 1e-300, 359.99999999999994, -180.0])
def test_wrap_360_never_writes_360(angle):
    result = run("convert", f"e:{angle!r},0,0", "--wrap", "360", "--to", "euler")
    assert result.exit_code == 0
    first = float(result.stdout.split(",")[0])
    assert 0 <= first < 360 and result.stdout.split(",")[0] != "360"
    assert min(abs(first - angle % 360), abs(first - angle % 360 + 360), abs(first - angle % 360 - 360)) < 1e-9


ROWS = b"qw,qx,qy,qz\n1,0,0,0\n0,0,0,1\n"


def test_a_fifo_is_read_as_a_file():
    path = f"/tmp/quatcli-fifo-{os.getpid()}"
    os.mkfifo(path)
    try:
        writer = threading.Thread(target=lambda: open(path, "wb").write(ROWS))
        writer.start()
        result = process("convert", "--to", "euler", path)
        writer.join()
    finally:
        os.unlink(path)
    assert result.returncode == 0, result.stderr
    assert result.stdout == b"Z1,Y2,X3\n0,0,0\n180,0,0\n"


def test_dev_stdin_behind_a_pipe_and_dev_null_are_files():
    result = process("convert", "--to", "euler", "/dev/stdin", input=ROWS)
    assert result.returncode == 0 and result.stdout == b"Z1,Y2,X3\n0,0,0\n180,0,0\n"
    empty = process("convert", "/dev/null")
    assert empty.returncode == 0 and empty.stdout == b"" and b"neither" not in empty.stderr


def test_process_substitution_is_a_file():
    shell = subprocess.run(["bash", "-c", f"{sys.executable} -m quatcli convert --to euler <(printf "
                                          "'1,0,0,0\\n0,0,0,1\\n')"], capture_output=True)
    assert shell.returncode == 0, shell.stderr
    assert shell.stdout == b"0,0,0\n180,0,0\n"
