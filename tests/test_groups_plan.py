"""--group all runs the plan once per group (SPEC §11, §16): every group's
columns equal the same command run with --group NAME on that group alone.
A series (--cumulative, --delta) keeps one state per group; b's chain never
starts from a's last row."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.spatial.transform import Rotation

from tests.cli_helpers import named, run

GROUPS = ("a", "b", "c")


def rows_text(q: np.ndarray, t: np.ndarray) -> str:
    names = [f"{g}.{n}" for g in GROUPS for n in ("tx", "ty", "tz", "qw", "qx", "qy", "qz")]
    lines = [",".join(names)]
    for k in range(q.shape[1]):
        lines.append(",".join(repr(float(v)) for g in range(len(GROUPS)) for v in (*t[g, k], *q[g, k])))
    return "\n".join(lines) + "\n"


COMMANDS = [
    ["compose", "--cumulative"], ["compose", "--delta", "--body"], ["compose", "--cumulative", "--body"],
    ["compose", "--after", "m:0,-1,0,1,1,0,0,2,0,0,1,3"], ["convert", "--inverse"],
    ["convert", "--in-axes", "RDF", "--out-axes", "FLU"],
]


@pytest.mark.parametrize("command", COMMANDS, ids=" ".join)
@settings(max_examples=6, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), rows=st.integers(1, 6))
def test_each_group_of_group_all_is_the_group_alone(command, seed, rows):
    rng = np.random.default_rng(seed)
    q = Rotation.random(len(GROUPS) * rows, random_state=rng).as_quat(scalar_first=True).reshape(len(GROUPS), rows, 4)
    t = rng.uniform(-5, 5, (len(GROUPS), rows, 3))
    text = rows_text(q, t)
    together = run(*command, "--group", "all", "--precision", "exact", input=text)
    assert together.exit_code == 0, together.output
    header = together.stdout.splitlines()[0].split(",")
    for group in GROUPS:
        alone = run(*command, "--group", group, "--precision", "exact", input=text)
        assert alone.exit_code == 0, alone.output
        own = [n for n in alone.stdout.splitlines()[0].split(",") if n.startswith(f"{group}.")]
        assert own and all(n in header for n in own), (own, header)
        np.testing.assert_array_equal(named(together.stdout, own), named(alone.stdout, own), err_msg=str(command))


@pytest.mark.parametrize("series, expected_b", [("--cumulative", [[0, 0, 0], [0, 0, 0]]),
                                                 ("--delta", [[0, 0, 0], [0, 0, 0]])])
def test_a_later_groups_series_starts_from_nothing(series, expected_b):
    text = ("a.qw,a.qx,a.qy,a.qz,b.qw,b.qx,b.qy,b.qz\n" +
            "0.7071067811865476,0,0,0.7071067811865476,1,0,0,0\n" * 2)
    result = run("compose", series, "--group", "all", "--to", "rotvec", input=text)
    assert result.exit_code == 0
    np.testing.assert_allclose(named(result.stdout, "b.rx,b.ry,b.rz"), expected_b, atol=1e-12)
