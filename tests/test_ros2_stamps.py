"""ROS 2 split stamps (SPEC §18, issue 30 item 6): ``…stamp.sec`` +
``…stamp.nanosec`` are one exact ns time, written back split and
consistent at every sample; a message's header stamp is the time before a
bag's record time, which passes through as a time copy; integer ns copies
stay exact. Checked against exact integer arithmetic (Python ints), never
against floats of 1.7e18."""

from __future__ import annotations

import csv
import io

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from tests.cli_helpers import process, run

NS = 1_000_000_000
#: Keys 200 ms apart, the first a hair before a whole second, so that the
#: seconds field repeats while the nanoseconds differ, and samples carry.
BASE = 1_700_000_000 * NS + 999_999_990
KEYS = [BASE + k * 200_000_000 for k in range(6)]
RECORD = 12_345  # the bag's record time lags each message's own stamp
QUATS = Rotation.random(len(KEYS), random_state=3).as_quat()  # x, y, z, w


def bag_csv(extra_stamp: bool = False) -> str:
    """A ``ros2 bag`` export of geometry_msgs/PoseStamped as rosbags'
    dataframe writes it: the record time, then the message's fields."""
    header = ["timestamp", "header.stamp.sec", "header.stamp.nanosec"]
    if extra_stamp:
        header += ["child.header.stamp.sec", "child.header.stamp.nanosec"]
    header += ["header.frame_id", "pose.position.x", "pose.position.y", "pose.position.z",
               "pose.orientation.x", "pose.orientation.y", "pose.orientation.z", "pose.orientation.w"]
    lines = [",".join(header)]
    for k, (t, q) in enumerate(zip(KEYS, QUATS)):
        row = [t + RECORD, t // NS, t % NS]
        if extra_stamp:
            row += [(t + NS // 2) // NS, (t + NS // 2) % NS]
        row += ["map", k, 2 * k, -k, *map(repr, map(float, q))]
        lines.append(",".join(map(str, row)))
    return "\n".join(lines) + "\n"


def records(text: str) -> list[dict[str, str]]:
    return list(csv.DictReader(io.StringIO(text)))


def stamp(row: dict[str, str], prefix: str = "header.stamp.") -> int:
    sec, nanosec = row[prefix + "sec"], row[prefix + "nanosec"]
    assert sec.isdigit() and nanosec.isdigit(), (sec, nanosec)  # integers, never 1700000000.5
    assert 0 <= int(nanosec) < NS
    return int(sec) * NS + int(nanosec)


def test_split_stamps_are_one_time_written_back_split_at_every_sample():
    result = run("slerp", "--fps", "10", input=bag_csv())
    assert result.exit_code == 0, result.output
    assert "repeats the time" not in result.stderr
    rows = records(result.stdout)
    times = [stamp(r) for r in rows]
    assert times == [BASE + k * 100_000_000 for k in range(11)]  # exact ns, 10 per second
    # The record time moves with the grid as the same offset from its first key.
    assert [int(r["timestamp"]) for r in rows] == [t + RECORD for t in times]
    # Every key comes back as written, at its own time.
    for k, t in enumerate(KEYS):
        row = rows[times.index(t)]
        assert [float(row[f"pose.position.{a}"]) for a in "xyz"] == [k, 2 * k, -k]
    # Positions between keys are linear in exact time.
    x = np.array([float(r["pose.position.x"]) for r in rows])
    np.testing.assert_allclose(x, [(t - BASE) / 200_000_000 for t in times], atol=1e-9)


def test_the_header_stamp_is_the_time_before_the_record_time():
    result = run("slerp", "--fps", "10", "--explain", input=bag_csv())
    assert result.exit_code == 0, result.output
    roles = {line.split()[1]: " ".join(line.split()[2:]) for line in result.stderr.splitlines()
             if line.strip()[:1].isdigit()}
    assert roles["header.stamp.sec"].startswith("time,") and roles["header.stamp.nanosec"].startswith("time,")
    assert roles["timestamp"].startswith("time copy")
    assert "'header.stamp.sec' + 'header.stamp.nanosec', one stamp, in ns" in result.stderr


def test_another_split_stamp_is_a_copy_that_carries_its_nanoseconds():
    rows = records(run("slerp", "--fps", "10", input=bag_csv(extra_stamp=True)).stdout)
    assert len(rows) == 11
    for row in rows:
        assert stamp(row, "child.header.stamp.") == stamp(row) + NS // 2


def test_a_step_in_milliseconds_is_exact_over_a_whole_second_boundary():
    rows = records(run("slerp", "--step", "70ms", input=bag_csv()).stdout)
    assert [stamp(r) for r in rows] == [BASE + k * 70_000_000 for k in range(15)]


def test_a_nanosecond_field_that_is_no_integer_is_the_rows_error():
    text = bag_csv().splitlines()
    fields = text[3].split(",")
    fields[2] = "0.5"
    text[3] = ",".join(fields)
    result = run("slerp", "--fps", "10", input="\n".join(text) + "\n")
    assert result.exit_code == 1
    assert "line 4" in result.stderr and "'header.stamp.nanosec' must be an integer count of nanoseconds" in \
        result.stderr
    assert "Traceback" not in result.stderr


def test_at_file_reads_split_stamps_as_one_ns_time(tmp_path):
    at = tmp_path / "at.csv"
    wanted = [BASE + 50_000_000, BASE + 150_000_001, KEYS[3]]
    at.write_text("header.stamp.sec,header.stamp.nanosec\n" + "".join(f"{t // NS},{t % NS}\n" for t in wanted))
    rows = records(run("slerp", "--at-file", str(at), input=bag_csv()).stdout)
    assert [stamp(r) for r in rows] == wanted


#: ``rostopic echo -p /tf`` (ROS 1) of one transform: the stamp one integer ns column under a prefix.
TF_HEADER = ("%time,field.transforms0.header.seq,field.transforms0.header.stamp,field.transforms0.header.frame_id,"
             "field.transforms0.child_frame_id,field.transforms0.transform.translation.x,"
             "field.transforms0.transform.translation.y,field.transforms0.transform.translation.z,"
             "field.transforms0.transform.rotation.x,field.transforms0.transform.rotation.y,"
             "field.transforms0.transform.rotation.z,field.transforms0.transform.rotation.w")
TF_KEYS = [1_645_397_999_136_861_700 + k * 100_000_003 for k in range(5)]


def tf_csv() -> str:
    lines = [TF_HEADER]
    for k, (t, q) in enumerate(zip(TF_KEYS, QUATS)):
        lines.append(f"{t + 77},{k},{t},odom,base,{k},0,0," + ",".join(repr(float(v)) for v in q))
    return "\n".join(lines) + "\n"


def test_a_prefixed_header_stamp_is_the_time_and_every_stamp_stays_an_exact_integer():
    result = process("slerp", "--fps", "20", input=tf_csv())
    assert result.returncode == 0, result.stderr
    rows = records(result.stdout.decode())
    stamps = [int(r["field.transforms0.header.stamp"]) for r in rows]  # an integer, never 1.6453979991368617e+18
    assert stamps == [TF_KEYS[0] + k * 50_000_000 for k in range(len(rows))]
    assert [int(r["%time"]) for r in rows] == [s + 77 for s in stamps]
    assert stamps[-1] <= TF_KEYS[-1] < stamps[-1] + 50_000_000


def test_the_rotation_between_split_stamps_is_scipys_slerp_at_the_exact_fraction():
    rows = records(run("slerp", "--fps", "10", input=bag_csv()).stdout)
    times = np.array([stamp(r) - BASE for r in rows], dtype=np.float64)  # exact: offsets below 2**53
    got = np.array([[float(r[f"pose.orientation.{a}"]) for a in "xyzw"] for r in rows])
    expected = Slerp(np.array([t - BASE for t in KEYS], dtype=np.float64), Rotation.from_quat(QUATS))(times)
    assert (expected.inv() * Rotation.from_quat(got)).magnitude().max() < 1e-8


def test_with_another_time_column_the_split_stamps_are_copies_that_stay_split():
    result = run("slerp", "--fps", "10", "--time-column", "timestamp", input=bag_csv(extra_stamp=True))
    assert result.exit_code == 0, result.output
    rows = records(result.stdout)
    assert [int(r["timestamp"]) for r in rows] == [KEYS[0] + RECORD + k * 100_000_000 for k in range(11)]
    for row in rows:
        assert stamp(row) == int(row["timestamp"]) - RECORD
        assert stamp(row, "child.header.stamp.") == stamp(row) + NS // 2


def test_commands_that_match_one_time_column_take_the_record_time(tmp_path):
    """distance --match-time pairs rows on one column's exact text: on a bag
    that is the record time (the split stamp a copy), never whole seconds
    read as nanoseconds, which would pair rows 200 ms apart."""
    (tmp_path / "bag.csv").write_text(bag_csv())
    result = run("distance", "--against", str(tmp_path / "bag.csv"), "--match-time", "1ms", input=bag_csv())
    assert result.exit_code == 0, result.output
    assert [float(r["angle"]) for r in records(result.stdout)] == [0.0] * len(KEYS)
    explained = run("convert", "--explain", input=bag_csv()).stderr
    assert "time: 'timestamp' in ns" in explained
