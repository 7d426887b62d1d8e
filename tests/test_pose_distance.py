"""distance on poses through the command line (SPEC §16, issue 29 items 6
and 7): association on exact stamps (the nearer row, the later at a tie,
never a float of seconds since 1970), the relations' columns, the
alignment printed, and the usage each option needs."""

import os
import re
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tests.cli_helpers import numbers, run
from tests.trajectory_files import tum_pair

EUROC_HEAD = "#timestamp,p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z []\n"


def v102_like(tmp_path, seed=0, n=200):
    """The shape of issue 29's case: a EuRoC ground truth in ns at 100 Hz
    and a TUM estimate at 10 Hz whose stamps, written as numpy writes them
    (``1.403715529112143517e+09``, ns in 19 digits), sit about 5 ms from two
    ground-truth rows, the nearer by 1 to 300 ns: closer than a float of
    seconds since 1970 can tell (its step there is 238 ns)."""
    rng = np.random.default_rng(seed)
    gt = 1403715524907143168 + np.arange(n * 10) * 10_000_000 + rng.integers(-50, 50, n * 10)
    k = np.arange(5, n * 10 - 10, 10)
    middle = (gt[k] + gt[k + 1]) // 2
    est = middle + rng.choice([-1, 1], len(k)) * rng.integers(1, 300, len(k))
    rotations = Rotation.random(len(gt), random_state=seed)  # every gt row its own rotation: a wrong pair shows
    q = rotations.as_quat(scalar_first=True)
    p = rng.normal(size=(len(gt), 3))
    truth = tmp_path / "data.csv"
    truth.write_text(EUROC_HEAD + "".join(f"{s}," + ",".join(repr(float(v)) for v in (*a, *b)) + "\n"
                                          for s, a, b in zip(gt.tolist(), p, q)))
    estimate = tmp_path / "estimate.txt"
    est_q = Rotation.random(len(est), random_state=seed + 1).as_quat()  # x, y, z, w
    lines = [f"{int(s) // 10**9}.{int(s) % 10**9:09d}" for s in est]
    lines = [_e_notation(text) for text in lines]
    estimate.write_text("".join(f"{t} 0 0 0 " + " ".join(repr(float(v)) for v in r) + "\n"
                                for t, r in zip(lines, est_q)))
    return truth, estimate, gt, est, rotations, Rotation.from_quat(est_q)


def _e_notation(seconds: str) -> str:
    """1403715529.112143517 as 1.403715529112143517e+09, digit for digit."""
    whole, fraction = seconds.split(".")
    return f"{whole[0]}.{whole[1:]}{fraction}e+{len(whole) - 1:02d}"


def nearest_exact(gt, stamp):
    gaps = np.abs(gt - stamp)  # Python-sized integers: exact
    best = np.flatnonzero(gaps == gaps.min())
    return int(best[-1])  # the later at a tie


def test_the_nearer_row_is_paired_on_exact_stamps(tmp_path):
    truth, estimate, gt, est, rotations, est_r = v102_like(tmp_path)
    out = run("distance", "--against", str(truth), "--match-time", "10ms", "--in-format", "tum", "-q",
              "--precision", "exact", str(estimate))
    assert out.exit_code == 0, out.stderr
    got = numbers(out.stdout.split("\n", 1)[1])[:, -1]
    want = [np.degrees((rotations[nearest_exact(gt, s)].inv() * r).magnitude()) for s, r in zip(est, est_r)]
    np.testing.assert_allclose(got, want, atol=1e-9)
    # Seconds as floats would have paired some with the farther row: the case is a real one.
    floats = np.array([float(_e_notation(f"{int(s) // 10**9}.{int(s) % 10**9:09d}")) for s in est])
    by_float = [int(np.argmin(np.abs(gt / 1e9 - f))) for f in floats]
    assert sum(b != nearest_exact(gt, s) for b, s in zip(by_float, est)) > 0


EVO_DATA = os.environ.get("QUATCLI_EVO_DATA")  # a checkout's test/data of github.com/MichaelGrupp/evo (GPL-3)


@pytest.mark.skipif(not EVO_DATA, reason="QUATCLI_EVO_DATA names no copy of evo's test/data")
def test_issue_29s_case_on_evos_own_files(tmp_path):
    # V102.txt against its ground truth kept at 100 Hz (every other row): evo_ape 1.38.1 prints
    # mean 27.699064 (-r angle_deg), and 2.507292 / 0.081939 / 0.075413 m for trans_part without
    # alignment, with -a and with -as; floats of seconds had paired 203 rows with the farther row.
    lines = (Path(EVO_DATA) / "V102_groundtruth.csv").read_text().splitlines()
    truth = tmp_path / "gt100.csv"
    truth.write_text("\n".join([lines[0], *lines[1::2]]) + "\n")
    base = ["distance", "--against", str(truth), "--match-time", "10ms", "--in-format", "tum", "--summary", "-q",
            str(Path(EVO_DATA) / "V102.txt")]
    for extra, relation, n, mean in (([], "angle", 798, 27.699064), ([], "trans", 798, 2.507292),
                                     (["--align"], "trans", 798, 0.081939),
                                     (["--align", "--correct-scale"], "trans", 798, 0.075413)):
        out = run(*base, *extra, "--pose-relation", relation)
        head, row = out.stdout.splitlines()
        got = dict(zip(head.split(","), row.split(",")))
        assert int(got["n"]) == n and float(got["mean"]) == pytest.approx(mean, abs=5e-7), (extra, relation)


def tum_rows(stamps, angles_deg):
    return "".join(f"{s} 0 0 0 0 0 {float(np.sin(np.radians(a) / 2))!r} {float(np.cos(np.radians(a) / 2))!r}\n"
                   for s, a in zip(stamps, angles_deg))


@pytest.mark.parametrize("stamp, offset, paired_with", [
    ("1700000000.005", None, 20),            # exactly between 1700000000.00 and .01: the later
    ("1700000000.0049999999", None, 10),     # 0.1 ns nearer the earlier: the earlier
    ("1700000000.004", "0.001", 20),         # moved onto the tie by --time-offset, exactly
    ("1700000000.006", "-0.0010000001", 10),  # moved 0.1 ns past it
])
def test_a_tie_goes_to_the_later_row_and_the_offset_is_added_exactly(tmp_path, stamp, offset, paired_with):
    truth = tmp_path / "truth.tum"
    truth.write_text(tum_rows(["1700000000.00", "1700000000.01", "1700000000.02"], [10, 20, 30]))
    args = ["--time-offset", offset] if offset else []
    out = run("distance", "--against", str(truth), "--match-time", "10ms", "--in-format", "tum",
              "--against-in-format", "tum", *args, "-q",
              input=tum_rows([stamp], [0]))
    assert out.exit_code == 0, out.stderr
    assert numbers(out.stdout.split("\n", 1)[1])[0, -1] == pytest.approx(paired_with)


def test_each_relation_is_a_column_named_by_it(tmp_path):
    reference, estimate = tum_pair(tmp_path)
    out = run("distance", "--against", str(reference), "--in-format", "tum", "--match-time", "0.01",
              "--pose-relation", "trans,angle", "--radians", "-q", str(estimate))
    assert out.exit_code == 0, out.stderr
    assert out.stdout.splitlines()[0] == "# timestamp tx ty tz trans angle[rad]"
    alone = run("distance", "--against", str(reference), "--in-format", "tum", "--match-time", "0.01",
                "--pose-relation", "trans", "--summary", "-q", str(estimate))
    assert alone.stdout.splitlines()[0] == "n,mean,rms,median,p95,min,max,std,max_line"


def test_the_alignment_found_is_printed_and_is_the_fit_of_the_paired_positions(tmp_path):
    reference, estimate = tum_pair(tmp_path)
    out = run("distance", "--against", str(reference), "--in-format", "tum", "--match-time", "0.01", "--align",
              "--correct-scale", "--pose-relation", "trans", "--summary", str(estimate))
    assert out.exit_code == 0, out.stderr
    m = re.search(r"alignment \(Sim\(3\) Umeyama, from 315 pairs\): s (\S+), q \(w,x,y,z\) (.+), t (.+)", out.stderr)
    s = float(m.group(1).rstrip(","))
    q = [float(v) for v in m.group(2).split(",")]
    t = [float(v) for v in m.group(3).split(",")]
    # The fit itself, with numpy: the paired estimate rows moved by (s, R, t) land on the reference's.
    ref, est = np.loadtxt(reference), np.loadtxt(estimate)
    moved = s * Rotation.from_quat(q, scalar_first=True).apply(est[:, 1:4]) + t
    rms = float(numbers(out.stdout.split("\n", 1)[1])[0, 2])
    nearest = np.array([np.argmin(np.abs(ref[:, 0] - e)) for e in est[:, 0]])
    keep = np.abs(ref[nearest, 0] - est[:, 0]) <= 0.01
    assert keep.sum() == 315
    assert np.sqrt(np.mean(np.sum((moved[keep] - ref[nearest[keep], 1:4]) ** 2, axis=1))) == pytest.approx(rms)


@pytest.mark.parametrize("args, message", [
    (["--align", "--align-origin"], "give one"),
    (["--n-to-align", "5"], "--n-to-align"),
    (["--pose-relation", "angle,yaw"], "expected relations among angle, trans, full, rot, point"),
    (["--pose-relation", "trans,trans"], "each once"),
    (["--delta", "1.5"], "whole number of frames"),
    (["--delta", "-1", "--delta-unit", "m"], "metres above 0"),
    (["--delta-unit", "m"], "give it"),
    (["--time-offset", "soon"], "expected seconds"),
])
def test_usage_errors_name_what_is_expected(tmp_path, args, message):
    reference, estimate = tum_pair(tmp_path)
    out = run("distance", "--against", str(reference), "--in-format", "tum", "--match-time", "0.01", *args,
              str(estimate))
    assert out.exit_code == 2 and message in out.stderr, out.stderr
    assert "Traceback" not in out.stderr


def test_rows_without_positions_are_an_error_naming_what_needs_them(tmp_path):
    truth = tmp_path / "truth.csv"
    truth.write_text("qw,qx,qy,qz\n1,0,0,0\n1,0,0,0\n")
    out = run("distance", "--against", str(truth), "--pose-relation", "angle,trans", input="qw,qx,qy,qz\n1,0,0,0\n"
                                                                                           "1,0,0,0\n")
    assert out.exit_code == 1 and "no position" in out.stderr and "--pose-relation trans" in out.stderr
    rot = run("distance", "--against", str(truth), "--pose-relation", "rot", input="qw,qx,qy,qz\n1,0,0,0\n1,0,0,0\n")
    assert rot.exit_code == 0 and numbers(rot.stdout.split("\n", 1)[1]).tolist() == [[0.0], [0.0]]


def test_collinear_positions_cannot_be_aligned(tmp_path):
    rows = "".join(f"{k} {k * 0.5} {k} 0 0 0 0 1\n" for k in range(10))
    truth = tmp_path / "truth.tum"
    truth.write_text(rows)
    out = run("distance", "--against", str(truth), "--in-format", "tum", "--against-in-format", "tum", "--align",
              input=rows)
    assert out.exit_code == 1 and "do not fix a rotation" in out.stderr and "Traceback" not in out.stderr
