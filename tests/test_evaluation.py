"""distance against a reference trajectory as evo measures it (issue 19,
SPEC §12): evo's association of stamps, its absolute and relative angle
errors, on TUM, KITTI and EuRoC-shaped files, and --against read by its own
header."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from quatcli.core import pairs
from tests.cli_helpers import numbers, run
from tests.trajectory_files import euroc_pair, kitti_pair, tum_pair

#: What evo v1.38.1 gives on the files of tests/trajectory_files.py, printed
#: by ``PYTHONPATH=. /tmp/evoenv/bin/python tests/oracles/evo_figures.py``
#: (its docstring says how to make that venv). Angles in degrees.
EVO_FIGURES = {
    "tum ape": {"n": 315, "rmse": 3.7931744818108353, "mean": 3.4093206097788946, "median": 3.2831855558663787,
                "std": 1.6627403974155919, "min": 0.3674909960771239, "max": 7.859088463339133},
    "tum ape offset": {"n": 315, "rmse": 3.9953524553930606, "mean": 3.6181241128127106,
                       "median": 3.5150458395470614, "std": 1.6947032622552516, "min": 0.3787686675561889,
                       "max": 7.859088463339133},
    "tum rpe 1": {"n": 314, "rmse": 1.4189077841810205, "mean": 1.3070356197890474, "median": 1.2727548642326296,
                  "std": 0.5522292898897653, "min": 0.16617794632950153, "max": 3.2626652722137055},
    "tum rpe 5 all": {"n": 310, "rmse": 1.4447922645015534, "mean": 1.3357835498161086,
                      "median": 1.3127019821847998, "std": 0.5505515376458433, "min": 0.16202913007334063,
                      "max": 2.833597765856103},
    "tum ape swapped": {"n": 315, "rmse": 3.7931744818108353, "mean": 3.4093206097788946,
                        "median": 3.2831855558663787, "std": 1.6627403974155919, "min": 0.3674909960771239,
                        "max": 7.859088463339133},
    "kitti ape": {"n": 400, "rmse": 2.059855822426283, "mean": 1.8949047491552715, "median": 1.842372298931045,
                  "std": 0.8076769161070878, "min": 0.23029423159292875, "max": 4.36357367044672},
    "kitti rpe 1": {"n": 399, "rmse": 2.9122725570231953, "mean": 2.6902337221963775, "median": 2.5484867511593037,
                    "std": 1.1153358087804088, "min": 0.2663414095670077, "max": 6.672581862715988},
    "kitti rpe 10": {"n": 39, "rmse": 2.652938331135481, "mean": 2.385049230237724, "median": 2.0759329406955644,
                     "std": 1.1617323091617744, "min": 0.523694454946099, "max": 5.424108407088494},
    "euroc ape": {"n": 148, "rmse": 1.5223995422559737, "mean": 1.4096136195585225, "median": 1.4063619386268438,
                  "std": 0.5750563536005145, "min": 0.36449624210563464, "max": 2.9964983436852126},
    "euroc rpe 1": {"n": 147, "rmse": 2.1256363856268976, "mean": 1.9421770121761857,
                    "median": 1.8208307645963078, "std": 0.8638741211978548, "min": 0.41894531977899824,
                    "max": 4.425036021492454},
}

CASES = {
    # name: (files, the quatcli arguments that evo's call corresponds to)
    "tum ape": (tum_pair, ["--in-format", "tum", "--match-time", "0.01"]),
    "tum ape offset": (tum_pair, ["--in-format", "tum", "--match-time", "10ms", "--time-offset", "-0.003"]),
    "tum rpe 1": (tum_pair, ["--in-format", "tum", "--match-time", "0.01", "--delta", "1"]),
    "tum rpe 5 all": (tum_pair, ["--in-format", "tum", "--match-time", "0.01", "--delta", "5", "--all-pairs"]),
    "tum ape swapped": (tum_pair, ["--against-in-format", "tum", "--match-time", "0.01"]),
    "kitti ape": (kitti_pair, []),
    "kitti rpe 1": (kitti_pair, ["--delta", "1"]),
    "kitti rpe 10": (kitti_pair, ["--delta", "10"]),
    "euroc ape": (euroc_pair, ["--match-time", "10ms"]),
    "euroc rpe 1": (euroc_pair, ["--match-time", "10ms", "--delta", "1"]),
}


def summary(*args):
    result = run("distance", "--summary", "-q", "--precision", "exact", *args)
    assert result.exit_code == 0, result.stderr
    head, line = result.stdout.splitlines()
    return dict(zip(head.split(","), line.split(",")))


@pytest.mark.parametrize("case", list(CASES))
def test_distance_gives_evos_figures(case, tmp_path):
    make, args = CASES[case]
    reference, estimate = make(tmp_path)
    if case == "tum ape swapped":  # the estimate as evo's reference: the file with fewer rows is FILE
        reference, estimate = estimate, reference
    got = summary("--against", str(reference), *args, str(estimate))
    evo = EVO_FIGURES[case]
    assert int(got["n"]) == evo["n"]
    for ours, theirs in (("mean", "mean"), ("rms", "rmse"), ("median", "median"), ("std", "std"),
                         ("min", "min"), ("max", "max")):
        assert float(got[ours]) == pytest.approx(evo[theirs], abs=1e-6), ours


def test_the_oracle_script_agrees_where_evo_is_installed(tmp_path):
    pytest.importorskip("evo")  # the figures above, made again by evo itself
    from tests.oracles import evo_figures

    reference, estimate = tum_pair(tmp_path)
    from evo.tools import file_interface
    tum = file_interface.read_tum_trajectory_file
    again = evo_figures.figures(tum(reference), tum(estimate), associate=True, delta=1)
    assert again == pytest.approx(EVO_FIGURES["tum rpe 1"], abs=1e-12)


def test_rows_with_a_delta_are_the_rows_that_end_each_interval(tmp_path):
    reference, estimate = tum_pair(tmp_path)
    out = run("distance", "--against", str(reference), "--in-format", "tum", "--match-time", "0.01", "--delta", "10",
              "-q", "--precision", "exact", str(estimate))
    assert out.exit_code == 0, out.stderr
    assert out.stdout.startswith("# timestamp tx ty tz angle\n")
    got = numbers(out.stdout.split("\n", 1)[1])
    ref, est = np.loadtxt(reference), np.loadtxt(estimate)  # TUM: comment lines skipped
    i_ref, i_est = evo_associate(ref[:, 0], est[:, 0], 0.01, 0.0)
    a = Rotation.from_quat(ref[i_ref, 4:8])
    b = Rotation.from_quat(est[i_est, 4:8])
    i, j = np.arange(0, len(a), 10)[:-1], np.arange(0, len(a), 10)[1:]
    # Each row is the estimate's row that ends an interval: its time and position pass through.
    np.testing.assert_array_equal(got[:, :4], est[np.array(i_est)[j], :4])
    expected = ((a[i].inv() * a[j]).inv() * (b[i].inv() * b[j])).magnitude()
    np.testing.assert_allclose(got[:, 4], np.degrees(expected), atol=1e-9)


# --- evo's association, pair for pair ---------------------------------------------------

def evo_matching_time_indices(stamps_1, stamps_2, max_diff, offset_2=0.0):
    """evo 1.38.1's ``sync.matching_time_indices``, line for line (GPL-3,
    reproduced as a test oracle only): binary search on sorted stamps,
    argmin otherwise."""
    stamps_2 = np.asarray(stamps_2, dtype=float) + offset_2
    m1, m2 = [], []
    if not np.all(np.diff(stamps_2) >= 0):
        for i1, s1 in enumerate(stamps_1):
            diffs = np.abs(stamps_2 - s1)
            i2 = int(np.argmin(diffs))
            if diffs[i2] <= max_diff:
                m1.append(i1)
                m2.append(i2)
        return m1, m2
    for i1, s1 in enumerate(stamps_1):
        if s1 < stamps_2[0] - max_diff or s1 > stamps_2[-1] + max_diff:
            continue
        i2 = min(int(np.searchsorted(stamps_2, s1, side="right")), len(stamps_2) - 1)
        ub = stamps_2[i2] - s1
        lb = s1 - stamps_2[i2 - 1] if i2 > 0 else float("inf")
        if ub <= max_diff and ub < lb:
            best = i2
        elif lb <= max_diff and lb <= ub:
            best = i2 - 1
        else:
            continue
        m1.append(i1)
        m2.append(best)
    return m1, m2


def evo_associate(ref, est, max_diff, offset):
    second_longer = len(est) > len(ref)
    short, long = (ref, est) if second_longer else (est, ref)
    i_short, i_long = evo_matching_time_indices(short, long, max_diff, offset if second_longer else -offset)
    return (i_short, i_long) if second_longer else (i_long, i_short)


def nearest_rule(short, long, max_diff):
    """SPEC §16's rule, stamp by stamp: the nearest; at an exact tie the
    later; among equal stamps the last (in the file) at or before the time,
    the first after it."""
    got_short, got_long = [], []
    for i, s in enumerate(short):
        before = [k for k, v in enumerate(long) if v <= s]
        after = [k for k, v in enumerate(long) if v > s]
        gap_b = s - max(long[k] for k in before) if before else None
        gap_a = min(long[k] for k in after) - s if after else None
        if gap_a is not None and (gap_b is None or gap_a <= gap_b):
            gap, pick = gap_a, min(k for k in after if long[k] - s == gap_a)
        elif gap_b is not None:
            gap, pick = gap_b, max(k for k in before if s - long[k] == gap_b)
        else:
            continue
        if gap <= max_diff:
            got_short.append(i)
            got_long.append(pick)
    return got_short, got_long


def rule_associate(ref, est, max_diff, offset):
    est = [e + offset for e in est]
    if len(est) > len(ref):
        return nearest_rule(ref, est, max_diff)
    i_est, i_ref = nearest_rule(est, ref, max_diff)
    return i_ref, i_est


stamp_lists = st.lists(st.integers(0, 40), min_size=0, max_size=25)


@settings(max_examples=300, deadline=None)
@given(stamp_lists, stamp_lists, st.sampled_from([0, 1, 2, 3]), st.sampled_from([0, 1, -2]), st.booleans(),
       st.booleans())
def test_association_takes_the_nearer_and_the_later_at_a_tie(ref, est, max_diff, offset, sort_ref, sort_est):
    # Integer stamps: ties, repeated stamps, stamps out of order, empty files.
    ref, est = (sorted(ref) if sort_ref else ref), (sorted(est) if sort_est else est)
    got = pairs.associate(np.array(ref, dtype=np.int64), np.array(est, dtype=np.int64), max_diff, offset)
    want = rule_associate(ref, est, max_diff, offset)
    assert got[0].tolist() == list(want[0]) and got[1].tolist() == list(want[1])


@settings(max_examples=200, deadline=None)
@given(st.lists(st.integers(0, 10**6), unique=True, max_size=30), st.lists(st.integers(0, 10**6), unique=True,
                                                                               max_size=30),
       st.integers(0, 10**5), st.booleans())
def test_association_is_evos_where_no_two_stamps_are_as_near(ref, est, max_diff, sort):
    # Without ties evo's float search (exact on these small integers) and the exact one agree.
    from hypothesis import assume

    ref, est = (sorted(ref), sorted(est)) if sort else (ref, est)
    short, long = (ref, est) if len(est) > len(ref) else (est, ref)
    assume(all(len({abs(v - s) for v in long}) == len(long) for s in short))
    got = pairs.associate(np.array(ref, dtype=np.int64), np.array(est, dtype=np.int64), max_diff)
    want = evo_associate(np.array(ref, dtype=float), np.array(est, dtype=float), max_diff, 0.0)
    assert got[0].tolist() == list(want[0]) and got[1].tolist() == list(want[1])


def test_frame_pairs_are_evos_consecutive_or_all_pairs():
    # evo.core.filters.filter_pairs_by_index: ids 0, Δ, 2Δ … paired with the next, or every (i, i+Δ).
    for n in range(0, 12):
        for delta in (1, 2, 3, 5):
            ids = list(range(0, n, delta))
            i, j = pairs.frame_pairs(n, delta)
            assert list(zip(i.tolist(), j.tolist())) == list(zip(ids, ids[1:]))
            i, j = pairs.frame_pairs(n, delta, all_pairs=True)
            assert list(zip(i.tolist(), j.tolist())) == [(k, k + delta) for k in range(n) if k + delta < n]


@given(st.lists(st.floats(0.001, 0.2), min_size=1, max_size=60), st.floats(0.01, 1.0), st.booleans())
def test_time_pairs_start_where_the_last_ended(gaps, interval, all_pairs):
    stamps = np.cumsum(gaps)
    i, j = pairs.time_pairs(stamps, interval, all_pairs=all_pairs)
    expected, k = [], 0
    for start in (range(len(stamps)) if all_pairs else [None]):
        if all_pairs:
            end = next((m for m in range(len(stamps)) if stamps[m] >= stamps[start] + interval), None)
            if end is not None:
                expected.append((start, end))
            continue
        while True:
            end = next((m for m in range(len(stamps)) if stamps[m] >= stamps[k] + interval), None)
            if end is None:
                break
            expected.append((k, end))
            k = end
    assert list(zip(i.tolist(), j.tolist())) == expected


# --- --against FILE read by its own header ----------------------------------------------

def test_against_file_is_read_by_its_own_header_not_stdins_options(tmp_path):
    # SPEC §12, issue 19 item 6: an Euler stream against a quaternion file.
    truth = Rotation.random(20, random_state=4)
    est = truth * Rotation.from_rotvec(np.random.default_rng(5).normal(size=(20, 3)) * 0.05)
    path = tmp_path / "truth.csv"
    q = truth.as_quat(scalar_first=True)
    path.write_text("qw,qx,qy,qz\n" + "".join(",".join(map(repr, r)) + "\n" for r in q.tolist()))
    xyz = est.as_euler("XYZ", degrees=True)
    stream = "a,b,c\n" + "".join(",".join(map(repr, r)) + "\n" for r in xyz.tolist())
    out = run("distance", "--against", str(path), "--columns", "a,b,c", "--from", "euler", "--in-seq", "XYZ",
              "--precision", "exact", input=stream)
    assert out.exit_code == 0, out.stderr
    expected = np.degrees((truth.inv() * est).magnitude())
    np.testing.assert_allclose(numbers(out.stdout.split("\n", 1)[1])[:, -1], expected, atol=1e-9)


def test_against_columns_and_from_name_how_file_is_read(tmp_path):
    truth = Rotation.random(10, random_state=6)
    path = tmp_path / "truth.csv"
    rv = truth.as_rotvec(degrees=True)  # quatcli's rotation vectors are in degrees unless --radians
    path.write_text("u,v,w,name\n" + "".join(f"{a!r},{b!r},{c!r},k{i}\n" for i, (a, b, c) in enumerate(rv.tolist())))
    q = truth.as_quat(scalar_first=True)
    stream = "qw,qx,qy,qz\n" + "".join(",".join(map(repr, r)) + "\n" for r in q.tolist())
    bare = run("distance", "--against", str(path), input=stream)
    assert bare.exit_code != 0  # u,v,w name no rotation
    out = run("distance", "--against", str(path), "--against-columns", "u,v,w", "--against-from", "rotvec",
              "--precision", "exact", input=stream)
    assert out.exit_code == 0, out.stderr
    np.testing.assert_allclose(numbers(out.stdout.split("\n", 1)[1])[:, -1], 0, atol=1e-9)


def test_times_in_different_units_are_matched_in_seconds(tmp_path):
    # Rows stamped in ns against a file in s; TOL with a suffix, or in the rows' own unit.
    t = 1_700_000_000 + np.arange(50) * 0.02
    truth = Rotation.random(50, random_state=8)
    path = tmp_path / "truth.csv"
    path.write_text("t,qw,qx,qy,qz\n" + "".join(f"{s!r}," + ",".join(map(repr, r)) + "\n"
                                                for s, r in zip(t.tolist(), truth.as_quat(scalar_first=True).tolist())))
    ns = (np.arange(0, 50, 2) * 20_000_000 + 1_700_000_000 * 10**9 + 3_000_000)  # every other row, 3 ms late
    stream = "t_ns,qw,qx,qy,qz\n" + "".join(f"{s}," + ",".join(map(repr, r)) + "\n"
                                            for s, r in zip(ns.tolist(), truth[::2].as_quat(scalar_first=True).tolist()))
    for tol in ("5ms", "5000000"):
        result = run("distance", "--against", str(path), "--match-time", tol, "--summary", input=stream)
        assert result.exit_code == 0, result.stderr
        values = numbers(result.stdout.split("\n", 1)[1])[0]
        assert values[0] == 25 and values[6] < 1e-6, tol  # every row paired with its own rotation
    too_tight = run("distance", "--against", str(path), "--match-time", "2ms", input=stream)
    assert too_tight.exit_code == 1 and "read in ns" in too_tight.stderr and "read in s" in too_tight.stderr


def test_usage_errors_name_what_is_missing():
    assert "give --against" in run("distance", "--delta", "1", "identity", input="qw,qx,qy,qz\n1,0,0,0\n").stderr
    bad_tol = run("distance", "--against", __file__, "--match-time", "soon", input="qw,qx,qy,qz\n1,0,0,0\n")
    assert bad_tol.exit_code == 2 and "found 'soon'" in bad_tol.stderr


def test_a_bad_row_stops_after_the_pairs_before_it_are_written(tmp_path):
    path = tmp_path / "truth.csv"
    path.write_text("t,qw,qx,qy,qz\n" + "".join(f"{k},1,0,0,0\n" for k in range(5)))
    stream = "t,qw,qx,qy,qz\n0,1,0,0,0\n1,1,0,0,0\n2,0,0,0,0\n3,1,0,0,0\n"
    out = run("distance", "--against", str(path), "--match-time", "0.1", input=stream)
    assert out.exit_code == 1 and "line 4" in out.stderr
    assert numbers(out.stdout.split("\n", 1)[1])[:, 0].tolist() == [0, 1]


# --- slerp at another sensor's stamps, and keys that share a time ---------------------

def keyframes_text(t, q):
    return "t,qw,qx,qy,qz\n" + "".join(f"{s!r}," + ",".join(map(repr, r)) + "\n" for s, r in zip(t, q.tolist()))


def test_slerp_at_file_samples_at_the_files_stamps_in_its_unit(tmp_path):
    keys = Rotation.random(6, random_state=11)
    t = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]
    camera = tmp_path / "camera.txt"  # a TUM file's stamps (its first column), in seconds
    camera.write_text("# timestamp tx ty tz qx qy qz qw\n" + "".join(f"{s} 0 0 0 0 0 0 1\n" for s in (0.5, 2.25, 4.75)))
    ns = tmp_path / "stamps_ns.csv"  # the same instants in ns, named so
    ns.write_text("t_ns\n" + "".join(f"{int(s * 1e9)}\n" for s in (0.5, 2.25, 4.75)))
    from scipy.spatial.transform import Slerp
    expected = Slerp(t, keys)([0.5, 2.25, 4.75]).as_quat(scalar_first=True)
    bare = tmp_path / "estimate.txt"  # a TUM file without its comment: the stamps come first, as evo reads them
    bare.write_text("".join(f"{s} 0 0 0 0 0 0 1\n" for s in (0.5, 2.25, 4.75)))
    for path in (camera, ns, bare):
        out = run("slerp", "--at-file", str(path), "--precision", "exact",
                  input=keyframes_text(t, keys.as_quat(scalar_first=True)))
        assert out.exit_code == 0, out.stderr
        got = numbers(out.stdout.split("\n", 1)[1])
        np.testing.assert_allclose(got[:, 0], [0.5, 2.25, 4.75])
        assert np.allclose(np.abs(np.sum(got[:, 1:] * expected, axis=1)), 1, atol=1e-12)
    many = tmp_path / "many.txt"  # more stamps than a shell takes as arguments
    many.write_text("".join(f"{k * 5e-5!r}\n" for k in range(100_000)))
    out = run("slerp", "--at-file", str(many), input=keyframes_text(t, keys.as_quat(scalar_first=True)))
    assert out.exit_code == 0 and len(out.stdout.splitlines()) == 100_001


def test_at_file_stamps_are_converted_exactly_from_their_digits(tmp_path):
    # EuRoC-like keys in ns, and a camera's stamps in s: 1403715608.412143517 s is the last key's own
    # ns, which a float (a multiple of 256 ns there) would put 157 ns before it.
    keys = "t_ns,qw,qx,qy,qz\n1403715607412143517,1,0,0,0\n1403715608412143517,0,0,0,1\n"
    camera = tmp_path / "camera.txt"
    camera.write_text("1403715607.912143517 0 0 0 0 0 0 1\n1403715608.412143517 0 0 0 0 0 0 1\n")
    out = run("slerp", "--at-file", str(camera), "--precision", "exact", input=keys)
    assert out.exit_code == 0, out.stderr
    lines = out.stdout.splitlines()
    assert [line.split(",")[0] for line in lines[1:]] == ["1403715607912143517", "1403715608412143517"]
    assert numbers(lines[2])[0, 1:].tolist() == [0, 0, 0, 1]  # the last key as written
    written = tmp_path / "numpy.txt"  # as np.savetxt writes them (%.18e): still their digits, not a float's
    written.write_text("1.403715607912143517e+09\n")
    out = run("slerp", "--at-file", str(written), input=keys)
    assert out.exit_code == 0 and out.stdout.splitlines()[1].startswith("1403715607912143517,"), out.stderr
    late = tmp_path / "late.txt"
    late.write_text("1403715608.412143518\n")
    outside = run("slerp", "--at-file", str(late), input=keys)
    assert outside.exit_code == 1 and "--at-file: query time" in outside.stderr


@pytest.mark.parametrize("chunk_rows", [3, 4096])
@pytest.mark.parametrize("dedupe", ["first", "last"])
@pytest.mark.parametrize("sampling", [["--step", "0.25"], ["--at", "0.3,1,1.7,2.5,4,5.5"], ["--step", "0.5",
                                                                                             "--method", "spline"]])
def test_dedupe_keeps_one_key_of_a_time_as_if_the_others_were_not_there(dedupe, sampling, chunk_rows, monkeypatch):
    import quatcli.io.reader

    monkeypatch.setattr(quatcli.io.reader.RowReader.__init__, "__kwdefaults__",
                        {**quatcli.io.reader.RowReader.__init__.__kwdefaults__, "chunk_rows": chunk_rows,
                         "line_buffered": False})
    # Repeats inside a chunk and across the boundary of chunks of 3 (rows 3-4 and 6-7), and three in a row.
    t = [0, 1, 2, 2, 3, 4, 4, 4, 5, 6]
    q = Rotation.random(len(t), random_state=12).as_quat(scalar_first=True)
    keep = [i for i in range(len(t)) if (dedupe == "first" and (i == 0 or t[i] != t[i - 1]))
            or (dedupe == "last" and (i == len(t) - 1 or t[i] != t[i + 1]))]
    deduped = run("slerp", "--dedupe", dedupe, *sampling, "--precision", "exact", input=keyframes_text(t, q))
    assert deduped.exit_code == 0, deduped.stderr
    assert f"{len(t) - len(keep)} keys shared a time with another: kept the {dedupe}" in deduped.stderr
    alone = run("slerp", *sampling, "--precision", "exact",
                input=keyframes_text([t[i] for i in keep], q[keep]))
    assert deduped.stdout == alone.stdout


def test_keys_that_share_a_time_are_an_error_naming_the_line_and_dedupe():
    out = run("slerp", "--step", "1", input="t,qw,qx,qy,qz\n0,1,0,0,0\n1,1,0,0,0\n1,0,0,0,1\n")
    assert out.exit_code == 1 and "line 4" in out.stderr and "--dedupe first|last" in out.stderr
    assert out.stdout.splitlines()[:2] == ["t,qw,qx,qy,qz", "0,1,0,0,0"]  # the samples before it are out


def test_to_writes_evos_error_rotation_with_a_delta_and_the_turn_without(tmp_path):
    reference, estimate = kitti_pair(tmp_path)
    ref, est = numbers(reference.read_text()), numbers(estimate.read_text())

    def rotations(m):
        return Rotation.from_matrix(m[:, [0, 1, 2, 4, 5, 6, 8, 9, 10]].reshape(-1, 3, 3))
    a, b = rotations(ref), rotations(est)
    i, j = np.arange(0, 395, 5), np.arange(5, 400, 5)
    cases = {("--delta", "5"): (a[i].inv() * a[j]).inv() * (b[i].inv() * b[j]),  # evo's E
             (): b * a.inv()}  # B·A⁻¹, row by row
    for args, expected in cases.items():
        out = run("distance", "--against", str(reference), *args, "--to", "quat", "--precision", "exact",
                  str(estimate))
        assert out.exit_code == 0, out.stderr
        got = numbers(out.stdout)
        np.testing.assert_allclose(got[:, 0], np.degrees(expected.magnitude()), atol=1e-9)
        dots = np.abs(np.sum(got[:, 1:] * expected.as_quat(scalar_first=True), axis=1))
        np.testing.assert_allclose(dots, 1, atol=1e-12)


@pytest.mark.parametrize("workers", ["1", "2"])  # FILE parsed in this process, or in a helper beside the rows
def test_against_file_read_in_chunks_is_the_same_and_its_bad_row_is_named(workers, tmp_path, monkeypatch):
    import quatcli.io.reader

    monkeypatch.setenv("QUATCLI_WORKERS", workers)
    monkeypatch.setattr(quatcli.io.reader.RowReader.__init__, "__kwdefaults__",
                        {**quatcli.io.reader.RowReader.__init__.__kwdefaults__, "chunk_rows": 3, "line_buffered": False})
    truth, est = Rotation.random(10, random_state=20), Rotation.random(10, random_state=21)

    def text(r, bad=None):
        rows = [",".join(map(repr, q)) for q in r.as_quat(scalar_first=True).tolist()]
        if bad is not None:
            rows[bad] = "1,0,0"
        return "name,qw,qx,qy,qz\n" + "".join(f"k{i},{row}\n" for i, row in enumerate(rows))
    path = tmp_path / "truth.csv"
    path.write_text(text(truth))
    out = run("distance", "--against", str(path), "--precision", "exact", input=text(est))
    assert out.exit_code == 0, out.stderr
    got = numbers(out.stdout.split("\n", 1)[1].replace("k", ""))  # name,angle: k0 → 0
    np.testing.assert_allclose(got[:, 1], np.degrees((est * truth.inv()).magnitude()), atol=1e-9)
    path.write_text(text(truth, bad=6))
    bad = run("distance", "--against", str(path), input=text(est))
    assert bad.exit_code == 1 and f"{path}: line 8:" in bad.stderr and "Traceback" not in bad.stderr


def test_paired_rows_past_one_block_are_written_whole_and_right(tmp_path):
    """Pairs by time are written a block of rows at a time: more rows than
    one block (65,536) must come out once each, under one header, with the
    angle and the relative rotation of their own pair (scipy as the oracle)."""
    n = 70_000
    rng = np.random.default_rng(19)
    truth, est = rng.normal(size=(n, 4)), rng.normal(size=(n, 4))
    truth /= np.linalg.norm(truth, axis=1, keepdims=True)
    est /= np.linalg.norm(est, axis=1, keepdims=True)
    times = np.arange(n) * 0.01
    for path, q in ((tmp_path / "truth.csv", truth), (tmp_path / "est.csv", est)):
        np.savetxt(path, np.column_stack((times, q)), fmt="%.17g", delimiter=",", header="time,qw,qx,qy,qz",
                   comments="")
    result = run("distance", "--against", str(tmp_path / "truth.csv"), "--match-time", "0.001", "--to", "quat",
                 str(tmp_path / "est.csv"))
    assert result.exit_code == 0, result.stderr
    lines = result.stdout.splitlines()
    assert lines[0] == "time,angle,qw,qx,qy,qz" and len(lines) == n + 1
    got = numbers("\n".join(lines[1:]))
    np.testing.assert_allclose(got[:, 0], times, atol=1e-12)
    a, b = Rotation.from_quat(est, scalar_first=True), Rotation.from_quat(truth, scalar_first=True)
    np.testing.assert_allclose(got[:, 1], np.degrees((a * b.inv()).magnitude()), atol=1e-7)
    relative = Rotation.from_quat(got[:, 2:], scalar_first=True)
    assert np.degrees((relative * (a * b.inv()).inv()).magnitude()).max() < 1e-6


@settings(max_examples=50, deadline=None)
@given(st.integers(2, 60), st.integers(1, 5), st.integers(1, 9), st.booleans())
def test_relative_angles_a_block_at_a_time_are_the_relative_errors(n, delta, block, all_pairs):
    """RPE angles computed a block of pairs at a time (memory bounded) equal
    the whole computation, and each is the angle of scipy's
    (A_i⁻¹A_j)⁻¹(B_i⁻¹B_j)."""
    from quatcli.core.pose_errors import relative_errors

    a = Rotation.random(n, random_state=n).as_quat(scalar_first=True)
    b = Rotation.random(n, random_state=n + 1).as_quat(scalar_first=True)
    i, j = pairs.frame_pairs(n, delta, all_pairs=all_pairs)
    blocked = relative_errors(a, None, b, None, i, j, ("angle",), block=block)["angle"]
    whole = relative_errors(a, None, b, None, i, j, ("angle",))["angle"]
    np.testing.assert_array_equal(blocked, whole)
    A, B = Rotation.from_quat(a, scalar_first=True), Rotation.from_quat(b, scalar_first=True)
    want = ((A[i].inv() * A[j]).inv() * (B[i].inv() * B[j])).magnitude() if len(i) else np.zeros(0)
    np.testing.assert_allclose(blocked, want, atol=1e-12)
