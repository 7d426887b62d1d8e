"""--where COLUMN=VALUE (SPEC §17) on tf exports shaped as ROS writes them:
the rows kept are the ones whose text matches, as written, checked against
a plain csv filter; the numbers of the kept rows against numpy 4×4 algebra."""

from __future__ import annotations

import csv
import io

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tests.cli_helpers import named, run

ROS1 = ("%time,field.transforms0.header.seq,field.transforms0.header.stamp,field.transforms0.header.frame_id,"
        "field.transforms0.child_frame_id,field.transforms0.transform.translation.x,"
        "field.transforms0.transform.translation.y,field.transforms0.transform.translation.z,"
        "field.transforms0.transform.rotation.x,field.transforms0.transform.rotation.y,"
        "field.transforms0.transform.rotation.z,field.transforms0.transform.rotation.w")
T = "field.transforms0.transform."
POSE = [T + f"translation.{a}" for a in "xyz"] + [T + f"rotation.{a}" for a in "xyzw"]


def tf_export(n: int, seed: int = 3) -> tuple[str, list[dict]]:
    """``rostopic echo -p /tf``: odom→base_link and map→odom interleaved
    (and a third frame now and then), each row its own transform."""
    rng = np.random.default_rng(seed)
    q = Rotation.random(n, random_state=rng).as_quat()
    t = rng.uniform(-3, 3, (n, 3))
    frames = [("odom", "base_link"), ("map", "odom"), ("base_link", "laser")]
    lines = [ROS1]
    for k in range(n):
        parent, child = frames[0 if k % 2 == 0 else (1 if k % 5 else 2)]
        stamp = 1700000000000000000 + 10_000_000 * k
        lines.append(",".join([str(stamp), str(k), str(stamp), parent, child,
                               *(repr(float(v)) for v in t[k]), *(repr(float(v)) for v in q[k])]))
    text = "\n".join(lines) + "\n"
    return text, list(csv.DictReader(io.StringIO(text)))


def matrices(rows: list[dict]) -> list[np.ndarray]:
    out = []
    for r in rows:
        m = np.eye(4)
        m[:3, :3] = Rotation.from_quat([float(r[T + f"rotation.{a}"]) for a in "xyzw"]).as_matrix()
        m[:3, 3] = [float(r[T + f"translation.{a}"]) for a in "xyz"]
        out.append(m)
    return out


def output_matrices(text: str) -> list[np.ndarray]:
    """Poses as written: the rotation's columns named qx… as quatcli writes them."""
    values = named(text, POSE[:3] + [T + f"rotation.q{a}" for a in "xyzw"])
    out = []
    for v in values:
        m = np.eye(4)
        m[:3, :3] = Rotation.from_quat(v[3:]).as_matrix()
        m[:3, 3] = v[:3]
        out.append(m)
    return out


@pytest.mark.parametrize("extra", [[], ["--line-buffered"]])
def test_where_keeps_the_rows_whose_text_matches(extra):
    text, rows = tf_export(40)
    result = run("convert", "--where", "child_frame_id=base_link", "--to", "quat", "--convention", "ros",
                 "--precision", "exact", *extra, input=text)
    assert result.exit_code == 0, result.output
    kept = list(csv.DictReader(io.StringIO(result.stdout)))
    wanted = [r for r in rows if r[T.replace("transform.", "") + "child_frame_id"] == "base_link"]
    assert [r["%time"] for r in kept] == [r["%time"] for r in wanted]
    assert {r["field.transforms0.header.frame_id"] for r in kept} == {"odom"}
    assert result.stderr == ""  # rows left out are not skipped rows


def test_where_conditions_all_hold_and_not_equal():
    text, rows = tf_export(40)
    result = run("convert", "--where", "frame_id!=odom", "--where", "child_frame_id!=laser", "--convention", "ros",
                 input=text)
    assert result.exit_code == 0, result.output
    kept = list(csv.DictReader(io.StringIO(result.stdout)))
    wanted = [r for r in rows if r["field.transforms0.header.frame_id"] != "odom"
              and r["field.transforms0.child_frame_id"] != "laser"]
    assert len(wanted) > 5
    assert [r["%time"] for r in kept] == [r["%time"] for r in wanted]


def test_where_then_inverse_against_4x4():
    """convert --inverse on map→odom rows alone: each kept pose inverted."""
    text, rows = tf_export(30)
    result = run("convert", "--where", "field.transforms0.header.frame_id=map", "--inverse", "--convention", "ros",
                 "--precision", "exact", input=text)
    assert result.exit_code == 0, result.output
    wanted = [r for r in rows if r["field.transforms0.header.frame_id"] == "map"]
    for got, m in zip(output_matrices(result.stdout), matrices(wanted), strict=True):
        np.testing.assert_allclose(got, np.linalg.inv(m), atol=1e-9)


def test_where_value_is_exact_text():
    """``odom`` is not `` odom`` nor ``Odom``; ``""`` keeps empty cells."""
    text = "t,frame,qw,qx,qy,qz\n1,odom,1,0,0,0\n2,Odom,1,0,0,0\n3,,1,0,0,0\n4,odom2,1,0,0,0\n"
    assert [r.split(",")[0] for r in run("convert", "--where", "frame=odom", input=text).stdout.split()[1:]] == ["1"]
    assert [r.split(",")[0] for r in run("convert", "--where", "frame=", input=text).stdout.split()[1:]] == ["3"]


def test_where_explain_says_the_filter_applies():
    text, _ = tf_export(6)
    result = run("convert", "--where", "child_frame_id=base_link", "--explain", input=text)
    assert result.exit_code == 0
    assert "rows kept: those where field.transforms0.child_frame_id=base_link" in result.stderr


@pytest.mark.parametrize("where, message", [
    ("nope=1", "no column named 'nope'"),
    ("frame_id", "expected COLUMN=VALUE"),
    ("field.transforms0.transform.rotation.w=1", "read as numbers"),
])
def test_where_bad_usage(where, message):
    text, _ = tf_export(4)
    result = run("convert", "--where", where, input=text)
    assert result.exit_code == 2
    assert message in result.output
    assert "Traceback" not in result.output


def test_where_ambiguous_ending_names_the_columns():
    text = "a.frame_id,b.frame_id,qw,qx,qy,qz\nx,y,1,0,0,0\n"
    result = run("convert", "--where", "frame_id=x", input=text)
    assert result.exit_code == 2
    assert "a.frame_id, b.frame_id" in result.output


def test_where_on_mean_keeps_one_frame():
    """mean over the odom→base_link rows alone is numpy's chordal mean of them."""
    text, rows = tf_export(20)
    result = run("mean", "--where", "child_frame_id=base_link", "--convention", "ros", "--precision", "exact",
                 input=text)
    assert result.exit_code == 0, result.output
    wanted = matrices([r for r in rows if r["field.transforms0.child_frame_id"] == "base_link"])
    q = np.array([Rotation.from_matrix(m[:3, :3]).as_quat() for m in wanted])
    w, v = np.linalg.eigh(q.T @ q)
    mean = v[:, -1]
    got = named(result.stdout, "qx,qy,qz,qw")[0]
    assert min(np.abs(got - mean).max(), np.abs(got + mean).max()) < 1e-9
