"""SPEC §19: each of the README's two set-up commands works as printed in
a fresh shell on a machine with only python3 (PEP 668: pip refuses to
install outside a venv; there may be no ``python``). The second may use
what the first left on disk (.venv), not its activation.

Both run from a temporary copy of the repository, each in its own ``sh -c``
with a bare environment (the system's PATH, no venv, no PYTHONPATH). They
need the package index: the test is skipped without it, and carries the
``network`` mark (``-m 'not network'`` deselects it). The second command's
pytest is narrowed, through PYTEST_ADDOPTS and not by changing the command,
to one file: the suite is not run twice, nor this test inside itself."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
SYSTEM_PATH = "/usr/local/bin:/usr/bin:/bin"
INNER = "QUATCLI_SETUP_COMMANDS_INNER"

pytestmark = [pytest.mark.network,
              pytest.mark.skipif(os.environ.get(INNER) == "1", reason="inside the set-up test's own run")]


def setup_commands() -> list[str]:
    """The commands of the README's first ``sh`` block, comments left out."""
    block = re.search(r"```sh\n(.*?)```", (ROOT / "README.md").read_text(encoding="utf-8"), flags=re.S).group(1)
    return [line for line in block.splitlines() if line.strip() and not line.lstrip().startswith("#")]


def bare_environment(**more: str) -> dict[str, str]:
    env = {"PATH": SYSTEM_PATH, "HOME": os.environ.get("HOME", "/tmp"), "LANG": "C.UTF-8", INNER: "1"}
    env.update(more)
    return env


def fresh_shell(command: str, cwd: Path, timeout: float, **env: str) -> subprocess.CompletedProcess:
    return subprocess.run(["sh", "-c", command], cwd=cwd, env=bare_environment(**env), capture_output=True,
                          text=True, timeout=timeout)


@pytest.fixture(scope="module")
def system_python3() -> str:
    found = shutil.which("python3", path=SYSTEM_PATH)
    if found is None:
        pytest.skip("no python3 on the system PATH")
    return found


@pytest.fixture(scope="module")
def index_reachable(tmp_path_factory, system_python3):
    probe = tmp_path_factory.mktemp("probe")
    made = subprocess.run([system_python3, "-m", "venv", str(probe / "venv")], capture_output=True, timeout=120)
    if made.returncode:
        pytest.skip(f"python3 -m venv does not work here: {made.stderr.decode(errors='replace')[-200:]}")
    got = subprocess.run([str(probe / "venv" / "bin" / "pip"), "download", "--no-deps", "--quiet", "-d",
                          str(probe / "d"), "click"], capture_output=True, timeout=120, env=bare_environment())
    if got.returncode:
        pytest.skip("no network to the package index")


@pytest.fixture(scope="module")
def copy(tmp_path_factory) -> Path:
    target = tmp_path_factory.mktemp("repo") / "quatcli"
    shutil.copytree(ROOT, target, ignore=shutil.ignore_patterns(".git", ".venv", "__pycache__", ".hypothesis",
                                                                "*.egg-info", "build", ".pytest_cache"))
    return target


def test_the_readme_has_two_setup_commands():
    commands = setup_commands()
    assert len(commands) == 2
    # Neither leans on a bare `python` or on a pip outside the venv.
    assert not any(re.search(r"(^|[\s;&|])python(\s|$)", c) for c in commands), commands
    assert not re.search(r"(^|&&\s*)pip\s", commands[1]), commands[1]


def test_both_setup_commands_work_as_printed_in_fresh_shells(index_reachable, copy):
    first, second = setup_commands()
    done = fresh_shell(first, copy, timeout=900)
    assert done.returncode == 0, done.stderr[-2000:]
    expected = subprocess.run([sys.executable, "-m", "quatcli", "convert", "--to", "euler"],
                              stdin=open(ROOT / "examples" / "camera_path.csv", "rb"), capture_output=True, text=True,
                              cwd=ROOT, timeout=120)
    # pip's own lines come first on stdout; the command's rows end it.
    assert expected.stdout.startswith("t,x,y,z,Z1,Y2,X3") and done.stdout.endswith(expected.stdout)
    # A new shell: nothing of the first's activation, only its .venv on disk.
    done = fresh_shell(second, copy, timeout=1800, PYTEST_ADDOPTS="-p no:cacheprovider tests/test_euler.py")
    assert done.returncode == 0, (done.stdout + done.stderr)[-2000:]
    assert re.search(r"\d+ passed", done.stdout), done.stdout[-2000:]
