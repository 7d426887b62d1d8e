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
    values = named(text, POSE[:3] + [T + f"rotation.{a}" for a in "xyzw"])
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


# --- Resampling refuses to blend two frames; --inverse swaps them (SPEC §17) ---

ROS2 = ("time,header.frame_id,child_frame_id,transform.translation.x,transform.translation.y,"
        "transform.translation.z,transform.rotation.x,transform.rotation.y,transform.rotation.z,transform.rotation.w")


def test_slerp_refuses_keys_of_two_frames_ros1():
    text, _ = tf_export(12)
    result = run("slerp", "--step", "5ms", input=text)
    assert result.exit_code == 1
    message = result.stderr
    # rows 1 and 2 of the export are lines 2 and 3 (after the header)
    assert "lines 2 and 3 are keys of different frames" in message
    assert "field.transforms0.header.frame_id, field.transforms0.child_frame_id: odom, base_link then map, odom" \
        in message
    assert "--where child_frame_id=base_link" in message
    assert result.stdout.count("\n") <= 2  # nothing blended across the frames


def test_slerp_one_frame_against_scipy():
    """With --where the odom→base_link keys are slerped as scipy's Slerp does."""
    from scipy.spatial.transform import Slerp

    text, rows = tf_export(24)
    result = run("slerp", "--step", "5ms", "--where", "child_frame_id=base_link", "--convention", "ros",
                 "--precision", "exact", input=text)
    assert result.exit_code == 0, result.output
    keys = [r for r in rows if r["field.transforms0.child_frame_id"] == "base_link"]
    stamps = np.array([int(r["%time"]) for r in keys])
    key_q = Rotation.from_quat([[float(r[T + f"rotation.{a}"]) for a in "xyzw"] for r in keys])
    got = list(csv.DictReader(io.StringIO(result.stdout)))
    times = np.array([int(r["%time"]) for r in got])
    assert times[0] == stamps[0] and times[-1] == stamps[-1] and np.all(np.diff(times) == 5_000_000)
    assert {r["field.transforms0.child_frame_id"] for r in got} == {"base_link"}
    expected = Slerp((stamps - stamps[0]) / 1e9, key_q)((times - stamps[0]) / 1e9).as_quat()
    q = np.array([[float(r[T + f"rotation.{a}"]) for a in "xyzw"] for r in got])
    np.testing.assert_allclose(np.abs(np.sum(q * expected, axis=1)), 1.0, atol=1e-12)


def test_slerp_refuses_two_frames_ros2_and_a_change_across_chunks():
    """A ROS 2 export (header.frame_id, child_frame_id): the frame changes
    only after 70 000 rows, in the second block of rows."""
    lines = [ROS2]
    for k in range(70_002):
        child = "base_link" if k < 70_000 else "laser"
        lines.append(f"{k * 0.01:.2f},odom,{child},0,0,0,0,0,0,1")
    result = run("slerp", "--step", "0.05", "--time-unit", "s", "--quiet", input="\n".join(lines) + "\n")
    assert result.exit_code == 1
    assert "lines 70001 and 70002 are keys of different frames (child_frame_id: base_link then laser)" \
        in result.stderr


@pytest.mark.parametrize("extra", [[], ["--line-buffered"]])
def test_inverse_swaps_frame_and_child_frame(extra):
    text, rows = tf_export(15)
    result = run("convert", "--inverse", "--convention", "ros", "--precision", "exact", *extra, input=text)
    assert result.exit_code == 0, result.output
    got = list(csv.DictReader(io.StringIO(result.stdout)))
    parent, child = "field.transforms0.header.frame_id", "field.transforms0.child_frame_id"
    assert [(r[parent], r[child]) for r in got] == [(r[child], r[parent]) for r in rows]
    for m_got, m in zip(output_matrices(result.stdout), matrices(rows), strict=True):
        np.testing.assert_allclose(m_got, np.linalg.inv(m), atol=1e-9)


def test_inverse_leaves_a_lone_frame_id():
    """A PoseStamped names one frame: nothing to swap with."""
    text = ("time,header.frame_id,pose.position.x,pose.position.y,pose.position.z,pose.orientation.x,"
            "pose.orientation.y,pose.orientation.z,pose.orientation.w\n1.0,map,1,2,3,0,0,0,1\n")
    result = run("convert", "--inverse", "--convention", "ros", input=text)
    assert result.exit_code == 0, result.output
    assert result.stdout.splitlines()[1].split(",")[1] == "map"


def test_where_on_a_long_stream_in_workers():
    """Blocks of rows parsed in worker processes keep the same rows, in order."""
    n = 150_000
    lines = ["t,child_frame_id,qw,qx,qy,qz"]
    lines += [f"{k},{'base_link' if k % 3 else 'odom'},1,0,0,0" for k in range(n)]
    result = run("convert", "--where", "child_frame_id!=odom", input="\n".join(lines) + "\n")
    assert result.exit_code == 0
    kept = [int(line.split(",", 1)[0]) for line in result.stdout.splitlines()[1:]]
    assert kept == [k for k in range(n) if k % 3]


def test_where_filters_the_stream_not_the_file(tmp_path):
    """distance --against FILE: FILE's rows are all read, the stream's filtered."""
    (tmp_path / "ref.csv").write_text("frame,qw,qx,qy,qz\nodom,1,0,0,0\nodom,1,0,0,0\n")
    rows = "frame,qw,qx,qy,qz\nmap,0,1,0,0\nodom,1,0,0,0\nmap,0,1,0,0\nodom,0.7071067811865476,0.7071067811865476,0,0\n"
    result = run("distance", "--against", str(tmp_path / "ref.csv"), "--where", "frame=odom", input=rows)
    assert result.exit_code == 0, result.output
    angles = [float(line.split(",")[1]) for line in result.stdout.splitlines()[1:]]
    assert angles == pytest.approx([0.0, 90.0])
