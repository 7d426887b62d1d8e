"""Errors and warnings name the value the user wrote (SPEC §6): by its place
on the command line (``argument 2``), however the command splits its
arguments (a rotation and its points), and an option's rotation by the
option's name (``--after``), never by its index in some inner list."""

import re

import pytest

from tests.cli_helpers import process, run

CASES = [
    # (command line, the label the message must give)
    (["rotate", "q:1,0,0,0", "not-a-point"], "argument 2"),
    (["rotate", "q:1,0,0,0", "1,2,3", "1,2"], "argument 3"),
    (["rotate", "--inverse", "q:1,0,0,0", "-1,2,3", "-1,2,x"], "argument 3"),  # options and negatives between
    (["rotate", "q:1,0,0", "1,2,3"], "argument 1"),
    (["compose", "--after", "junk", "identity"], "--after"),
    (["compose", "--before", "junk", "identity"], "--before"),
    (["compose", "--before", "identity", "--after", "q:1,0,0"], "--after"),
    (["compose", "--after", "identity", "--before", "q:1,0"], "--before"),
    (["compose", "--body", "identity", "junk"], "argument 2"),
    (["compose", "identity", "q:1,0,0", "identity"], "argument 2"),
    (["convert", "identity", "identity", "q:1,0,0"], "argument 3"),
    (["slerp", "identity", "junk", "--t", "0.5"], "argument 2"),
    (["slerp", "--t", "0.5", "junk", "identity"], "argument 1"),
    (["distance", "identity", "q:1,0,0"], "argument 2"),
    (["euler", "identity", "identity", "q:1,0,0"], "argument 3"),
    (["mean", "identity", "junk"], "argument 2"),
]


def labels_in(text):
    return set(re.findall(r"argument \d+|--after|--before", text))


@pytest.mark.parametrize("args,label", CASES, ids=[" ".join(a) for a, _ in CASES])
def test_an_error_names_the_value_where_the_user_wrote_it(args, label):
    out = run(*args, input="")
    assert out.exit_code == 1, (out.exit_code, out.stderr)
    message = out.stderr.strip().splitlines()[-1]
    assert message.startswith(f"quatcli: error: {label}: ") and "Traceback" not in out.stderr, message
    assert labels_in(message.split(": ", 2)[2]) <= {label}, message  # no other value named


@pytest.mark.parametrize("args,label", [
    (["compose", "--after", "q:2,0,0,0"], "--after"),
    (["compose", "--before", "identity", "--after", "q:2,0,0,0"], "--after"),
    (["rotate", "q:2,0,0,0", "1,2,3"], "argument 1"),
    (["slerp", "identity", "q:2,0,0,0", "--t", "0.5"], "argument 2"),
])
def test_a_warning_names_it_too(args, label):
    out = run(*args, input="1,0,0,0\n" if args[0] == "compose" else None)
    assert out.exit_code == 0, out.stderr
    assert f"quatcli: warning: {label}: quaternion norm is 2" in out.stderr, out.stderr


def test_through_a_real_process():
    out = process("compose", "--after", "junk", "identity")
    assert out.returncode == 1 and out.stderr.decode().startswith("quatcli: error: --after: "), out.stderr
    out = process("rotate", "q:1,0,0,0", "not-a-point")
    assert out.returncode == 1 and out.stderr.decode().startswith("quatcli: error: argument 2: "), out.stderr
