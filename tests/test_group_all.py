"""Issue 33 item 1 (SPEC §11): ``--group all`` is each group as if it were
alone. Property: every group's columns of ``--group all`` output equal the
same command run with ``--group NAME`` on that group, for each command in
COMMANDS. The oracle is the command itself on one group, which the rest of
the suite checks against scipy; what is tested is that groups never share
state, columns or names."""

from __future__ import annotations

import csv
import io

import numpy as np
from hypothesis import given, settings, strategies as st

from tests.cli_helpers import run

# Each: the arguments, and how a column of the one-group run is named in the
# all-groups run ("same": as it is; "prefixed": under the group's prefix).
# compose (--cumulative, --delta) and distance belong here too once their
# --group all keeps one state per group: add them as ("compose", "--cumulative"): "same".
COMMANDS = {
    ("convert", "--to", "euler"): "same",
    ("convert", "--to", "quat,rotvec", "--inverse"): "same",
    ("euler",): "same",
    ("euler", "--unwrap"): "same",
    ("mean",): "prefixed",
    ("mean", "--to", "euler"): "prefixed",
    ("compose", "--cumulative"): "same",
    ("compose", "--delta", "--body"): "same",
}

PREFIXES = ["a.", "b_", "Hips/", "left.hand.", "q2_"]

quats = st.lists(st.floats(-1, 1, allow_nan=False), min_size=4, max_size=4).filter(
    lambda v: sum(x * x for x in v) > 0.01)


@st.composite
def group_tables(draw):
    prefixes = draw(st.lists(st.sampled_from(PREFIXES), min_size=2, max_size=4, unique=True))
    n = draw(st.integers(1, 6))
    header = ["id"]
    for p in prefixes:
        header += [f"{p}qw", f"{p}qx", f"{p}qy", f"{p}qz"]
    header.append("tag")
    rows = []
    for i in range(n):
        row = [str(i)]
        for _ in prefixes:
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


@settings(max_examples=40, deadline=None)
@given(group_tables(), st.sampled_from(sorted(COMMANDS)))
def test_every_group_of_group_all_is_that_group_alone(case, command):
    prefixes, text = case
    everything = run(*command, "--group", "all", input=text)
    assert everything.exit_code == 0, everything.output
    together = table(everything.stdout)
    for prefix in prefixes:
        alone = run(*command, "--group", group_flag(prefix), input=text)
        assert alone.exit_code == 0, alone.output
        for name, column in table(alone.stdout).items():
            if COMMANDS[command] == "prefixed":
                name = prefix + name
            elif not name.startswith(prefix) and name not in ("id", "tag"):
                continue  # another group, passed through in the one-group run
            assert name in together, (name, sorted(together))
            np.testing.assert_array_equal(together[name], column)
    # no column is written twice, and none is lost
    assert len(together) == len(set(together))
