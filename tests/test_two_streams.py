"""compose --before-file/--after-file (SPEC §17): a stream composed with a
FILE's poses, the stream driving, on files shaped as ROS writes them; the
figures against numpy 4×4 products, scipy's Slerp (tf2's lookupTransform:
slerp, positions linear) and plain Python look-ups by name."""

from __future__ import annotations

import csv
import io

import numpy as np
import pytest
from scipy.spatial.transform import Rotation, Slerp

from tests.cli_helpers import run

T1 = "field.transforms0.transform."
TF_HEADER = ("%time,field.transforms0.header.seq,field.transforms0.header.stamp,field.transforms0.header.frame_id,"
             "field.transforms0.child_frame_id," + ",".join(T1 + f"translation.{a}" for a in "xyz") + ","
             + ",".join(T1 + f"rotation.{a}" for a in "xyzw"))
POSE_HEADER = ("time,header.frame_id,pose.position.x,pose.position.y,pose.position.z,pose.orientation.x,"
               "pose.orientation.y,pose.orientation.z,pose.orientation.w")


def matrix(q_xyzw, t) -> np.ndarray:
    m = np.eye(4)
    m[:3, :3] = Rotation.from_quat(q_xyzw).as_matrix()
    m[:3, 3] = t
    return m


def tf_export(rng, n_odom=40, n_map=9):
    """``rostopic echo -p /tf``: odom→base_link at 50 Hz, map→odom at 5 Hz,
    interleaved in stamp order; returns the text and each frame's (ns, 4×4)."""
    rows = []
    for k in range(n_odom):
        rows.append((1_700_000_000_000_000_000 + 20_000_000 * k + 3_000_000, "odom", "base_link"))
    for k in range(n_map):
        rows.append((1_700_000_000_000_000_000 + 200_000_000 * k, "map", "odom"))
    rows.sort()
    q = Rotation.random(len(rows), random_state=rng).as_quat()
    t = rng.uniform(-4, 4, (len(rows), 3))
    lines = [TF_HEADER]
    frames = {"base_link": [], "odom": []}
    for k, (stamp, parent, child) in enumerate(rows):
        lines.append(",".join([str(stamp), str(k), str(stamp), parent, child, *map(repr, t[k].tolist()),
                               *map(repr, q[k].tolist())]))
        frames[child].append((stamp, matrix(q[k], t[k])))
    return "\n".join(lines) + "\n", frames


def poses_out(text: str, prefix: str, names=("x", "y", "z"), quat="{}") -> list[np.ndarray]:
    out = []
    for r in csv.DictReader(io.StringIO(text)):
        t = [float(r[f"{prefix}translation.{a}"]) for a in names]
        q = [float(r[f"{prefix}rotation." + quat.format(a)]) for a in "xyzw"]
        out.append(matrix(q, t))
    return out


@pytest.fixture
def tf(tmp_path):
    """The export, and map→odom alone in a file of its own, as `convert --where` writes it."""
    text, frames = tf_export(np.random.default_rng(32))
    result = run("convert", "--where", "child_frame_id=odom", "--convention", "ros", "--precision", "exact",
                 input=text)
    assert result.exit_code == 0, result.output
    path = tmp_path / "map_odom.csv"
    path.write_text(result.stdout)
    return text, frames, str(path)


def test_tf_chain_by_nearest_time(tf):
    """map→odom ∘ odom→base_link (REP 105): each odom→base_link row with the
    map→odom row nearest in time, on exact ns stamps."""
    text, frames, path = tf
    result = run("compose", "--where", "child_frame_id=base_link", "--after-file", path, "--match-time", "100ms",
                 "--convention", "ros", "--precision", "exact", input=text)
    assert result.exit_code == 0, result.output
    map_stamps = np.array([s for s, _ in frames["odom"]])
    expected = []
    for stamp, m in frames["base_link"]:
        gaps = np.abs(map_stamps - stamp)
        k = int(np.flatnonzero(gaps == gaps.min())[-1])  # the later at a tie
        expected.append(frames["odom"][k][1] @ m)
    got = poses_out(result.stdout, T1)
    assert len(got) == len(expected)
    for g, e in zip(got, expected):
        np.testing.assert_allclose(g, e, atol=1e-9)


def test_tf_chain_interpolated_as_lookup_transform(tf):
    """--interpolate: map→odom slerped (positions linearly) at each row's stamp,
    against scipy's Slerp; rows past FILE's span are an error, held with --extrapolate hold."""
    text, frames, path = tf
    map_stamps = np.array([s for s, _ in frames["odom"]])
    slerp = Slerp((map_stamps - map_stamps[0]) / 1e9, Rotation.from_matrix([m[:3, :3] for _, m in frames["odom"]]))
    positions = np.array([m[:3, 3] for _, m in frames["odom"]])
    args = ["compose", "--where", "child_frame_id=base_link", "--after-file", path, "--interpolate",
            "--convention", "ros", "--precision", "exact"]
    # odom rows run to 0.783 s, map→odom to 1.6 s: all inside
    result = run(*args, input=text)
    assert result.exit_code == 0, result.output
    got = poses_out(result.stdout, T1)
    for g, (stamp, m) in zip(got, frames["base_link"], strict=True):
        s = (stamp - map_stamps[0]) / 1e9
        a = np.eye(4)
        a[:3, :3] = slerp(s).as_matrix()
        a[:3, 3] = [np.interp(s, (map_stamps - map_stamps[0]) / 1e9, positions[:, j]) for j in range(3)]
        np.testing.assert_allclose(g, a @ m, atol=1e-9)


def test_interpolate_outside_the_span(tmp_path):
    rng = np.random.default_rng(3)
    file_rows = [POSE_HEADER] + [f"{10 + k},map,{k},0,0,0,0,0,1" for k in range(3)]
    (tmp_path / "f.csv").write_text("\n".join(file_rows) + "\n")
    stream = "\n".join([POSE_HEADER, "10.5,odom,0,0,0,0,0,0,1", "13,odom,1,0,0,0,0,0,1"]) + "\n"
    result = run("compose", "--after-file", str(tmp_path / "f.csv"), "--interpolate", "--convention", "ros",
                 input=stream)
    assert result.exit_code == 1
    assert "line 3: its time is outside" in result.stderr and "--extrapolate hold" in result.stderr
    held = run("compose", "--after-file", str(tmp_path / "f.csv"), "--interpolate", "--extrapolate", "hold",
               "--convention", "ros", input=stream)
    assert held.exit_code == 0, held.output
    x = [float(r["pose.position.x"]) for r in csv.DictReader(io.StringIO(held.stdout))]
    assert x == pytest.approx([0.5, 3.0])  # 0 + 0.5 (between the first two), 1 + 2 (held at the last)
    del rng


def test_hand_eye_check_by_row(tmp_path):
    """A hand-eye check: T_base_tool_i · X · T_cam_marker_i, the robot's poses
    on stdin, the camera's in a FILE, row by row (neither has a time)."""
    rng = np.random.default_rng(7)
    n = 6
    x = matrix(Rotation.random(random_state=rng).as_quat(), rng.uniform(-0.1, 0.1, 3))
    tool = [matrix(Rotation.random(random_state=rng).as_quat(), rng.uniform(-1, 1, 3)) for _ in range(n)]
    marker = [matrix(Rotation.random(random_state=rng).as_quat(), rng.uniform(-1, 1, 3)) for _ in range(n)]

    def text(ms):
        lines = ["tx,ty,tz,qx,qy,qz,qw"]
        for m in ms:
            lines.append(",".join(map(repr, [*m[:3, 3].tolist(), *Rotation.from_matrix(m[:3, :3]).as_quat().tolist()])))
        return "\n".join(lines) + "\n"

    (tmp_path / "cam_marker.csv").write_text(text(marker))
    xq = Rotation.from_matrix(x[:3, :3]).as_quat()
    result = run("compose", "--before", "pose:" + ",".join(map(repr, [*x[:3, 3].tolist(), *xq.tolist()])), "--before-file",
                 str(tmp_path / "cam_marker.csv"), "--convention", "ros", "--to", "pose", "--precision", "exact",
                 input=text(tool))
    assert result.exit_code == 0, result.output
    rows = [list(map(float, line.split(","))) for line in result.stdout.strip().splitlines()[1:]]
    assert len(rows) == n
    for row, a, b in zip(rows, tool, marker):
        # T = P·B_FILE·B: the FILE's pose inside --before's
        expected = a @ b @ x
        np.testing.assert_allclose(np.array(row).reshape(3, 4), expected[:3], atol=1e-9)


def test_by_key_gps_fixes_by_image_name(tmp_path):
    """--match-key NAME: each camera with the GPS fix of its image, by exact
    text; a camera without a fix is left out with one warning giving the count."""
    rng = np.random.default_rng(11)
    names = [f"frame_{k:04d}.jpg" for k in range(12)]
    cams = {n: matrix(Rotation.random(random_state=rng).as_quat(), rng.uniform(-2, 2, 3)) for n in names}
    fixes = {n: matrix(Rotation.random(random_state=rng).as_quat(), rng.uniform(-50, 50, 3)) for n in names[:9]}
    order = rng.permutation(list(fixes))
    lines = ["NAME,x,y,z,qx,qy,qz,qw"]
    for n in order:
        m = fixes[n]
        lines.append(",".join([n, *map(repr, m[:3, 3].tolist()), *map(repr, Rotation.from_matrix(m[:3, :3]).as_quat().tolist())]))
    (tmp_path / "gps.csv").write_text("\n".join(lines) + "\n")
    stream = ["image,x,y,z,qx,qy,qz,qw"]
    for n in names:
        m = cams[n]
        stream.append(",".join([n, *map(repr, m[:3, 3].tolist()), *map(repr, Rotation.from_matrix(m[:3, :3]).as_quat().tolist())]))
    args = ["compose", "--after-file", str(tmp_path / "gps.csv"), "--match-key", "NAME", "--convention", "ros",
            "--precision", "exact"]
    # the key column is NAME in FILE, and must be NAME in the rows too: these call it image
    assert run(*args, input="\n".join(stream) + "\n").exit_code == 2
    stream[0] = stream[0].replace("image", "NAME")
    result = run(*args, input="\n".join(stream) + "\n")
    assert result.exit_code == 0, result.output
    assert result.stderr.strip() == ("quatcli: warning: 3 rows had no partner in "
                                     f"{tmp_path / 'gps.csv'} (by NAME): left out")
    got = list(csv.DictReader(io.StringIO(result.stdout)))
    assert [r["NAME"] for r in got] == names[:9]
    for r in got:
        g = matrix([float(r[f"q{a}"]) for a in "xyzw"], [float(r[a]) for a in "xyz"])
        np.testing.assert_allclose(g, fixes[r["NAME"]] @ cams[r["NAME"]], atol=1e-8)
    strict = run(*args, "--strict", input="\n".join(stream) + "\n")
    assert strict.exit_code == 1
    assert "line 11: no partner" in strict.stderr


def test_both_timed_without_a_match_is_usage(tf):
    text, _, path = tf
    result = run("compose", "--after-file", path, "--where", "child_frame_id=base_link", input=text)
    assert result.exit_code == 2
    for choice in ("--match-time TOL", "--interpolate", "--match-key NAME", "--match row"):
        assert choice in result.output
    assert result.stdout.count("\n") <= 3  # no rows written, only the usage text


def test_by_row_counts_must_agree(tmp_path):
    (tmp_path / "f.csv").write_text("qw,qx,qy,qz\n1,0,0,0\n1,0,0,0\n")
    three = "qw,qx,qy,qz\n1,0,0,0\n1,0,0,0\n1,0,0,0\n"
    one = "qw,qx,qy,qz\n1,0,0,0\n"
    for rows, found in ((three, "has 2 rows and the input more"), (one, "has 2 rows and the input 1")):
        result = run("compose", "--after-file", str(tmp_path / "f.csv"), input=rows)
        assert result.exit_code == 1
        assert found in result.stderr


def test_explain_names_the_file_step(tf):
    text, _, path = tf
    result = run("compose", "--after-file", path, "--match-time", "5ms", "--after", "aa:0,0,1,90", "--explain",
                 input=text)
    assert result.exit_code == 0
    assert f"steps: read → after {path} (nearest in time within 5ms) → after aa:0,0,1,90 → write quat" in result.stderr
