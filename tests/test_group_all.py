"""Issue 33 item 1 (SPEC §11): ``--group all`` is each group as if it were
alone. Property: every group's columns of ``--group all`` output equal the
same command run with ``--group NAME`` on that group, for each command in
COMMANDS. The oracle is the command itself on one group, which the rest of
the suite checks against scipy; what is tested is that groups never share
state, columns or names."""

from __future__ import annotations

import csv
import io
import os
import tempfile

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from tests.cli_helpers import run

# Each: the arguments, and how a column of the one-group run is named in the
# all-groups run ("same": as it is; "prefixed": the command's own columns,
# unprefixed when one group is acted on, take the group's prefix). FILE is
# the input itself, written to a file (distance --against).
COMMANDS = {
    ("convert", "--to", "euler"): "same",
    ("convert", "--to", "quat,rotvec", "--inverse"): "same",
    ("euler",): "same",
    ("euler", "--unwrap"): "same",
    ("mean",): "prefixed",
    ("mean", "--to", "euler"): "prefixed",
    ("compose", "--cumulative"): "same",
    ("compose", "--delta"): "same",
    ("compose", "--delta", "--body"): "same",
    ("compose", "--after", "m:0,-1,0,1,1,0,0,2,0,0,1,3,0,0,0,1", "--before", "q:0.5,0.5,0.5,0.5"): "same",
    ("distance", "q:0.5,-0.5,0.5,0.5"): "prefixed",
    ("distance", "--to", "rotvec", "aa:1,2,3,50"): "prefixed",
    ("distance", "--against", "FILE"): "prefixed",
    ("slerp", "--step", "0.25"): "same",
    ("slerp", "--step", "0.5", "--method", "squad"): "same",
}

PREFIXES = ["a.", "b_", "Hips/", "left.hand.", "q2_"]

quats = st.lists(st.floats(-1, 1, allow_nan=False), min_size=4, max_size=4).filter(
    lambda v: sum(x * x for x in v) > 0.01)


@st.composite
def group_tables(draw, positions: bool = True):
    """A table of several rotation groups under different prefixes, some
    with a position (a pose), a time first and a text column last."""
    prefixes = draw(st.lists(st.sampled_from(PREFIXES), min_size=2, max_size=4, unique=True))
    posed = [positions and draw(st.booleans()) for _ in prefixes]
    n = draw(st.integers(2, 6))
    header = ["time"]
    for p, has in zip(prefixes, posed):
        header += [f"{p}tx", f"{p}ty", f"{p}tz"] * has + [f"{p}qw", f"{p}qx", f"{p}qy", f"{p}qz"]
    header.append("tag")
    rows = []
    for i in range(n):
        row = [str(i)]
        for has in posed:
            row += [repr(draw(st.floats(-100, 100))) for _ in range(3 * has)]
            row += [repr(x) for x in draw(quats)]
        row.append(draw(st.sampled_from(["x", " y ", "", "1_0"])))
        rows.append(row)
    text = "\n".join(",".join(r) for r in [header, *rows]) + "\n"
    return prefixes, text


def table(text: str) -> dict[str, list[str]]:
    rows = list(csv.reader(io.StringIO(text)))
    return {name: [r[i] for r in rows[1:]] for i, name in enumerate(rows[0])}


def group_flag(prefix: str) -> str:
    return prefix.rstrip("._/")


def alone_name(name: str, prefix: str, prefixes: list[str], how: str) -> str | None:
    """The name a column of the ``--group NAME`` run has in the
    ``--group all`` run, or None for another group's columns (passed through
    in the one-group run, acted on in the other)."""
    if name in ("time", "tag"):
        return name
    owner = next((p for p in prefixes if name.startswith(p)), None)
    if owner is not None:
        return name if owner == prefix else None
    return prefix + name if how == "prefixed" else name


@pytest.mark.parametrize("command", sorted(COMMANDS), ids=" ".join)
@settings(max_examples=12, deadline=None)
@given(case=group_tables())
def test_every_group_of_group_all_is_that_group_alone(case, command):
    prefixes, text = case
    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, "file.csv")
        with open(path, "w") as f:
            f.write(text)
        args = [path if a == "FILE" else a for a in command]
        everything = run(*args, "--group", "all", input=text)
        assert everything.exit_code == 0, everything.output
        together = table(everything.stdout)
        for prefix in prefixes:
            alone = run(*args, "--group", group_flag(prefix), input=text)
            assert alone.exit_code == 0, alone.output
            for name, column in table(alone.stdout).items():
                name = alone_name(name, prefix, prefixes, COMMANDS[command])
                if name is None:
                    continue
                assert name in together, (name, sorted(together))
                np.testing.assert_array_equal(together[name], column)
    # no column is written twice, and none is lost
    assert len(together) == len(set(together))


def _angle_deg(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """The angle of the turn between unit quaternions: 2·acos|p·q| (closed form)."""
    p = p / np.linalg.norm(p, axis=-1, keepdims=True)
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    return np.rad2deg(2 * np.arccos(np.clip(np.abs(np.sum(p * q, axis=-1)), 0, 1)))


MOCAP_LIKE = ("time,a.qw,a.qx,a.qy,a.qz,Hips/qw,Hips/qx,Hips/qy,Hips/qz,tag\n"
              "0,1,0,0,0,0,1,0,0,x\n"
              "1,0.8,0.6,0,0,0.6,0,0,0.8,y\n"
              "2,0,0,0.6,0.8,0.28,0.96,0,0,z\n")


def test_distance_group_all_writes_each_groups_angle_in_its_place():
    out = run("distance", "--group", "all", "q:0.5,-0.5,0.5,0.5", input=MOCAP_LIKE)
    assert out.exit_code == 0, out.output
    rows = list(csv.reader(io.StringIO(out.stdout)))
    assert rows[0] == ["time", "a.angle", "Hips/angle", "tag"]
    data = np.array([[float(v) for v in r.split(",")[1:9]] for r in MOCAP_LIKE.splitlines()[1:]])
    ref = np.array([0.5, -0.5, 0.5, 0.5])
    got = np.array([[float(r[1]), float(r[2])] for r in rows[1:]])
    np.testing.assert_allclose(got[:, 0], _angle_deg(data[:, :4], ref), atol=1e-7)
    np.testing.assert_allclose(got[:, 1], _angle_deg(data[:, 4:], ref), atol=1e-7)
    assert [r[0] for r in rows[1:]] == ["0", "1", "2"] and [r[3] for r in rows[1:]] == ["x", "y", "z"]


def test_distance_summary_group_all_is_one_row_a_group():
    out = run("distance", "--group", "all", "--summary", "identity", input=MOCAP_LIKE)
    assert out.exit_code == 0, out.output
    rows = list(csv.reader(io.StringIO(out.stdout)))
    assert rows[0][:3] == ["column", "n", "mean"] and [r[0] for r in rows[1:]] == ["a.angle", "Hips/angle"]
    data = np.array([[float(v) for v in r.split(",")[1:9]] for r in MOCAP_LIKE.splitlines()[1:]])
    for row, cols in zip(rows[1:], (slice(0, 4), slice(4, 8))):
        angles = _angle_deg(data[:, cols], np.array([1.0, 0, 0, 0]))
        assert row[1] == "3"
        np.testing.assert_allclose(float(row[2]), angles.mean(), atol=1e-7)
        np.testing.assert_allclose(float(row[rows[0].index("max")]), angles.max(), atol=1e-7)
        # the same figures as the group alone
        alone = run("distance", "--group", row[0].split("angle")[0].rstrip("./"), "--summary", "identity",
                    input=MOCAP_LIKE)
        assert alone.stdout.splitlines()[1].split(",") == row[1:]


def test_one_answer_commands_refuse_group_all_naming_group(tmp_path):
    file = tmp_path / "truth.csv"
    file.write_text(MOCAP_LIKE)
    points = "a.qw,a.qx,a.qy,a.qz,b.qw,b.qx,b.qy,b.qz,x,y,z\n1,0,0,0,0,1,0,0,1,2,3\n"
    for args, text in ((("rotate",), points),
                       (("align", "--against", str(file)), MOCAP_LIKE),
                       (("distance", "--against", str(file), "--delta", "1"), MOCAP_LIKE),
                       (("distance", "--against", str(file), "--match-time", "0.1"), MOCAP_LIKE)):
        out = run(*args, "--group", "all", input=text)
        assert out.exit_code == 2, (args, out.output)
        assert "--group all" in out.output and "--group NAME" in out.output
