"""distance --against with rows paired before they are measured (issue 34
item 4): the rows are spooled, not held whole, and every output is the
one the rows read whole give, byte for byte. The whole-read path is kept
behind QUATCLI_PAIRED=whole, so each case here runs both and compares
stdout, stderr and the exit status; the pairs themselves are checked
against evo's rule (nearest, later at a tie, the shorter file's rows) as
numpy states it here, and against evo itself on its own test files."""

from __future__ import annotations

import subprocess

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from quatcli.io.ticks import decimals_of, joined_decimals
from tests.cli_helpers import run

EVO = "/work/.mirror/MichaelGrupp+evo/repo"


def small_chunks(monkeypatch, rows: int = 5, written: int = 7) -> None:
    """Chunks of a few rows and writes of a few pairs, so that a handful of
    rows crosses many spooled chunks and windows."""
    import quatcli.engine.paired_rows
    import quatcli.io.reader

    monkeypatch.setattr(quatcli.io.reader.RowReader.__init__, "__kwdefaults__",
                        {**quatcli.io.reader.RowReader.__init__.__kwdefaults__, "chunk_rows": rows,
                         "line_buffered": False})
    monkeypatch.setattr(quatcli.engine.paired_rows, "CHUNK_ROWS", written)


def both(monkeypatch, *args: str, input: str):
    """The command run spooled and whole: both results, after checking they agree."""
    monkeypatch.delenv("QUATCLI_PAIRED", raising=False)
    spooled = run(*args, input=input)
    monkeypatch.setenv("QUATCLI_PAIRED", "whole")
    whole = run(*args, input=input)
    monkeypatch.delenv("QUATCLI_PAIRED")
    assert (spooled.exit_code, spooled.stdout, spooled.stderr) == (whole.exit_code, whole.stdout, whole.stderr)
    return spooled


def poses(rng, stamps: list[str], extra: bool = False) -> str:
    """A csv of poses at these stamps (text as given), positions on a walk."""
    n = len(stamps)
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    t = np.cumsum(rng.normal(size=(n, 3)), axis=0)
    head = "time,tx,ty,tz,qw,qx,qy,qz" + (",name" if extra else "")
    rows = [f"{s}," + ",".join(f"{v:.6f}" for v in (*t[i], *q[i])) + (f",r{i}" if extra else "")
            for i, s in enumerate(stamps)]
    return head + "\n" + "\n".join(rows) + "\n"


def stamps_text(ticks: np.ndarray, decimals: int = 3) -> list[str]:
    return [f"{t / 10 ** decimals:.{decimals}f}" for t in ticks]


OPTIONS = [
    [],
    ["--summary"],
    ["--summary", "--align"],
    ["--align", "--correct-scale"],
    ["--correct-scale", "--summary"],
    ["--align-origin"],
    ["--align", "--n-to-align", "4", "--summary"],
    ["--pose-relation", "trans,angle,full"],
    ["--pose-relation", "point", "--summary"],
    ["--delta", "2"],
    ["--delta", "1", "--all-pairs", "--summary"],
    ["--delta-time", "0.05"],
    ["--delta", "0.5", "--delta-unit", "m"],
    ["--to", "quat,rotvec"],
    ["--time-offset", "-0.005"],
    ["--time-offset", "0.01", "--summary"],
]


@pytest.mark.parametrize("lengths", [(40, 25), (25, 40), (30, 30)], ids=["rows-shorter", "file-shorter", "equal"])
@pytest.mark.parametrize("options", OPTIONS, ids=lambda o: " ".join(o) or "rows")
def test_spooled_rows_write_what_the_rows_read_whole_write(monkeypatch, tmp_path, lengths, options):
    small_chunks(monkeypatch)
    rng = np.random.default_rng(len(options) * 100 + lengths[0])
    n_file, n_rows = lengths
    # 10 ms apart, the rows 2.7 ms later with a few gaps: some rows and FILE rows go unpaired.
    file_ticks = np.arange(n_file) * 10
    row_ticks = np.delete(np.arange(n_rows + 3) * 10 + 3, [5, 6, 17])[:n_rows]
    truth = poses(rng, stamps_text(file_ticks + 100_000))
    rows = poses(rng, [f"{t / 10000:.4f}" for t in (row_ticks * 10 + 7 + 1_000_000)], extra=True)
    path = _write(tmp_path, "truth.csv", truth)
    result = both(monkeypatch, "distance", "--against", path, "--match-time", "4ms", *options, input=rows)
    assert result.exit_code == 0, result.stderr
    assert result.stdout


@pytest.mark.parametrize("case", ["ties", "duplicates", "unsorted-rows", "unsorted-file", "unsorted-both"])
@pytest.mark.parametrize("shorter", ["rows", "file"])
@pytest.mark.parametrize("options", [[], ["--summary"], ["--align", "--summary"], ["--to", "quat"]],
                         ids=lambda o: " ".join(o) or "rows")
def test_ties_duplicates_and_unsorted_stamps_pair_as_before(monkeypatch, tmp_path, case, shorter, options):
    small_chunks(monkeypatch, rows=3, written=4)
    rng = np.random.default_rng(7)
    a = np.arange(0, 300, 10)  # FILE every 10 ms
    b = np.arange(5, 300, 20)  # the rows exactly between two of FILE's: a tie each
    if case == "duplicates":
        a, b = np.repeat(a, 2)[:40], np.sort(np.concatenate((b, b[::3])))
    if case.startswith("unsorted"):
        b = b + rng.integers(-3, 4, size=len(b))
    if case in ("unsorted-rows", "unsorted-both"):
        b = rng.permutation(b)
    if case in ("unsorted-file", "unsorted-both"):
        a = rng.permutation(a)
    file_ticks, row_ticks = (a, b) if shorter == "rows" else (b, a)
    path = _write(tmp_path, "truth.csv", poses(rng, stamps_text(file_ticks)))
    result = both(monkeypatch, "distance", "--against", path, "--match-time", "5ms", *options,
                  input=poses(rng, stamps_text(row_ticks), extra=True))
    assert result.exit_code == 0, result.stderr
    if not options:
        # The pairs are evo's: each row of the shorter side with its nearest, the later at a tie.
        written = [line.split(",")[0] for line in result.stdout.splitlines()[1:]]
        expected = _evo_pairs(file_ticks, row_ticks, 5)
        assert written == stamps_text(row_ticks[expected])


def _evo_pairs(file_ticks: np.ndarray, row_ticks: np.ndarray, within: int) -> np.ndarray:
    """The rows written, in order, by evo's rule stated from scratch."""
    return _brute_pairs(file_ticks, row_ticks, within)[1]


def _brute_pairs(file_ticks: np.ndarray, row_ticks: np.ndarray, within: int) -> tuple[np.ndarray, np.ndarray]:
    """(FILE's, the rows' indices) of the pairs by evo's rule, from an
    O(N·M) table of distances: each row of the shorter side (the rows when
    as long) with its nearest, if within ``within``, in its order."""
    rows_short = len(row_ticks) <= len(file_ticks)
    short, long = (row_ticks, file_ticks) if rows_short else (file_ticks, row_ticks)
    gaps = np.abs(short[:, None] - long[None, :])
    out = []
    for i, row in enumerate(gaps):
        best = row.min()
        if best > within:
            continue
        # Among the nearest: the later in time; among equal stamps, the first of those after the time, the
        # last of those at or before it (file order: evo's binary search over a stable sort).
        near = np.flatnonzero(row == best)
        later = near[long[near] > short[i]]
        j = later[0] if len(later) else near[-1]
        out.append((j, i) if rows_short else (i, j))
    pairs = np.array(out, dtype=np.int64).reshape(-1, 2)
    return pairs[:, 0], pairs[:, 1]


@settings(max_examples=150, deadline=None)
@given(st.lists(st.integers(-50, 50), max_size=25), st.lists(st.integers(-50, 50), max_size=25),
       st.integers(0, 6), st.integers(-5, 5), st.booleans())
def test_pairs_found_a_block_at_a_time_are_evos(file_ticks, row_ticks, within, offset, ordered):
    """pairs.associate searches the shorter side's stamps a block at a
    time: on random stamps (duplicates, ties, out of order or sorted, an
    offset, either side the shorter) its pairs are those of the rule
    stated from scratch."""
    from quatcli.core import pairs

    a, b = np.array(file_ticks, dtype=np.int64), np.array(row_ticks, dtype=np.int64)
    if ordered:
        a, b = np.sort(a), np.sort(b)
    old, pairs._BLOCK = pairs._BLOCK, 3  # blocks of 3 stamps: most examples cross several
    try:
        got = pairs.associate(a, b, within, offset)
    finally:
        pairs._BLOCK = old
    expected = _brute_pairs(a, b + offset, within) if len(a) and len(b) else (np.zeros(0), np.zeros(0))
    assert got[0].tolist() == expected[0].tolist() and got[1].tolist() == expected[1].tolist()


@pytest.mark.parametrize("args, rows, status", [
    (["--match-time", "1ms"], "time,qw,qx,qy,qz\n5.5,1,0,0,0\n", 1),  # no pair at all
    (["--match-time", "5ms", "--on-error", "fail"], "time,qw,qx,qy,qz\n0.01,1,0,0,0\n0.02,1,x,0,0\n0.03,1,0,0,0\n", 1),
    (["--match-time", "5ms", "--on-error", "skip"], "time,qw,qx,qy,qz\n0.01,1,0,0,0\n0.02,1,x,0,0\n0.03,1,0,0,0\n", 0),
    (["--match-time", "5ms"], "time,qw,qx,qy,qz\n", 0),  # no rows
    (["--delta", "1"], "time,qw,qx,qy,qz\n0.01,1,0,0,0\n", 1),  # by position: the counts differ
    (["--match-time", "5ms", "--delta", "1", "--summary"], "time,qw,qx,qy,qz\n0.01,1,0,0,0\n0.03,0,1,0,0\n", 0),
])
def test_errors_and_empty_inputs_end_as_before(monkeypatch, tmp_path, args, rows, status):
    small_chunks(monkeypatch, rows=1, written=2)
    truth = "time,qw,qx,qy,qz\n" + "".join(f"0.0{i},1,0,0,0\n" for i in range(1, 5))
    path = _write(tmp_path, "truth.csv", truth)
    result = both(monkeypatch, "distance", "--against", path, *args, input=rows)
    assert result.exit_code == status, result.stderr


def test_group_and_several_rotations_columns_pair_as_before(monkeypatch, tmp_path):
    small_chunks(monkeypatch)
    rng = np.random.default_rng(3)
    q = rng.normal(size=(12, 8))
    rows = "time,a.qw,a.qx,a.qy,a.qz,b.qw,b.qx,b.qy,b.qz\n" + "".join(
        f"{i * 0.01:.2f}," + ",".join(f"{v:.5f}" for v in q[i]) + "\n" for i in range(12))
    path = _write(tmp_path, "truth.csv", poses(rng, stamps_text(np.arange(0, 150, 10) + 1)))
    result = both(monkeypatch, "distance", "--against", path, "--match-time", "3ms", "--group", "b", input=rows)
    assert result.exit_code == 0, result.stderr


@settings(max_examples=40, deadline=None)
@given(st.lists(st.one_of(st.integers(0, 10 ** 12).map(str),
                          st.tuples(st.integers(0, 10 ** 9), st.integers(0, 10 ** 6)).map(lambda p: f"{p[0]}.{p[1]}"),
                          st.decimals(0, 10 ** 6, places=9).map(str),
                          st.just("12345678901234567890.5"), st.just("1.5e3"), st.just("+7.25"),
                          st.just("-3.5")),
                min_size=1, max_size=30),
       st.lists(st.integers(1, 6), min_size=1, max_size=10))
def test_stamps_read_a_chunk_at_a_time_are_the_stamps_read_whole(cells, cuts):
    """The spooled path reads each chunk's stamps on its own: the exact
    decimals, and their ticks, are those of the column read whole."""
    fallback = np.array([float(c) for c in cells])
    whole = decimals_of([[c] for c in cells], "s", fallback=fallback)
    parts, start = [], 0
    for size in cuts * len(cells):
        if start >= len(cells):
            break
        parts.append(decimals_of([[c] for c in cells[start:start + size]], "s",
                                 fallback=fallback[start:start + size]))
        start += size
    joined = joined_decimals(parts)
    assert [int(m) for m in np.asarray(joined.mantissa, dtype=object)] == \
        [int(m) for m in np.asarray(whole.mantissa, dtype=object)]
    assert joined.exponent.tolist() == whole.exponent.tolist()


def _write(folder, name: str, text: str) -> str:
    path = folder / name
    path.write_text(text)
    return str(path)


def _evo_file(name: str, tmp_path) -> str:
    try:
        data = subprocess.run(["git", f"--git-dir={EVO}", "show", f"HEAD:test/data/{name}"], capture_output=True,
                              check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        pytest.skip("evo's test data is not here (fetch MichaelGrupp/evo)")
    path = tmp_path / name
    path.write_bytes(data)
    return str(path)


@pytest.mark.parametrize("swapped", [False, True], ids=["estimate-shorter", "file-shorter"])
def test_spooled_pairs_are_evos_on_its_own_files(tmp_path, swapped):
    """fr2_desk ORB against its ground truth (evo's test data), both ways
    round: the rows written are the estimate's evo pairs, and each angle
    is evo's APE angle_deg of that pair."""
    pytest.importorskip("evo")
    from evo.core import metrics, sync
    from evo.tools import file_interface

    est, truth = _evo_file("fr2_desk_ORB.txt", tmp_path), _evo_file("fr2_desk_groundtruth.txt", tmp_path)
    ref_path, rows_path = (est, truth) if swapped else (truth, est)
    rows_text = open(rows_path).read()
    result = run("distance", "--against", ref_path, "--match-time", "10ms", "--in-format", "tum",
                 "--against-in-format", "tum", input=rows_text)
    assert result.exit_code == 0, result.stderr
    ref, rows = file_interface.read_tum_trajectory_file(ref_path), file_interface.read_tum_trajectory_file(rows_path)
    ref, rows = sync.associate_trajectories(ref, rows, max_diff=0.01)
    ape = metrics.APE(metrics.PoseRelation.rotation_angle_deg)
    ape.process_data((ref, rows))
    lines = [line.split() for line in result.stdout.splitlines() if line and not line.startswith("#")]
    stamps = np.array([float(line[0]) for line in lines])
    angles = np.array([float(line[-1]) for line in lines])
    assert len(lines) == len(rows.timestamps)
    # evo decides on floats of seconds since 1970 (~240 ns apart), quatcli on the digits (SPEC §16): a pair
    # may differ only at an exact tie, where quatcli takes the later and evo's floats either.
    short, partner = (ref.timestamps, rows.timestamps) if swapped else (rows.timestamps, ref.timestamps)
    longer = file_interface.read_tum_trajectory_file(rows_path if swapped else ref_path).timestamps
    gaps = np.abs(np.abs(longer[None, :] - short[:, None]) - np.abs(partner - short)[:, None])
    tie = ((gaps < 1e-6) & (longer[None, :] > partner[:, None])).any(axis=1)
    assert tie.sum() <= 3
    np.testing.assert_array_equal(stamps[~tie], rows.timestamps[~tie])
    np.testing.assert_allclose(angles[~tie], ape.error[~tie], atol=1e-6)


@pytest.mark.parametrize("options", [["--format", "table"], ["--format", "json"], ["--format", "jsonl"],
                                     ["--format", "tsv", "--to", "euler"], ["--format", "plain"],
                                     ["--format", "csv", "--header"]], ids=lambda o: " ".join(o))
def test_every_output_format_writes_as_before(monkeypatch, tmp_path, options):
    small_chunks(monkeypatch, rows=4, written=3)
    rng = np.random.default_rng(11)
    path = _write(tmp_path, "truth.csv", poses(rng, stamps_text(np.arange(0, 200, 10))))
    rows = poses(rng, stamps_text(np.arange(2, 260, 7)), extra=True)
    result = both(monkeypatch, "distance", "--against", path, "--match-time", "4ms", *options, input=rows)
    assert result.exit_code == 0, result.stderr


def test_several_input_files_and_tum_rows_pair_as_before(monkeypatch, tmp_path):
    small_chunks(monkeypatch, rows=3, written=5)
    rng = np.random.default_rng(12)
    path = _write(tmp_path, "truth.csv", poses(rng, stamps_text(np.arange(0, 300, 10))))
    first = _write(tmp_path, "a.csv", poses(rng, stamps_text(np.arange(1, 120, 10))))
    second = _write(tmp_path, "b.csv", poses(rng, stamps_text(np.arange(121, 290, 10))))
    result = both(monkeypatch, "distance", "--against", path, "--match-time", "2ms", first, second, input="")
    assert result.exit_code == 0, result.stderr
    assert len(result.stdout.splitlines()) == 1 + 12 + 17  # the header, then every row of both files paired
    tum = "".join(f"{t / 1000:.3f} {' '.join(f'{v:.5f}' for v in rng.normal(size=7))}\n" for t in range(3, 300, 10))
    result = both(monkeypatch, "distance", "--against", path, "--match-time", "4ms", "--in-format", "tum",
                  "--pose-relation", "angle,trans", "--align", input=tum)
    assert result.exit_code == 0, result.stderr


def test_a_full_disk_under_the_spool_is_a_plain_error(monkeypatch, tmp_path):
    """The rows spooled where there is no room: exit 1 naming the folder
    and TMPDIR, no traceback (/dev/full fails every write with ENOSPC)."""
    import os

    import quatcli.engine.paired_rows

    if not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full here")
    monkeypatch.setattr(quatcli.engine.paired_rows.tempfile, "TemporaryFile", lambda: open("/dev/full", "wb+", 0))
    rng = np.random.default_rng(5)
    path = _write(tmp_path, "truth.csv", poses(rng, stamps_text(np.arange(0, 100, 10))))
    rows = poses(rng, stamps_text(np.arange(0, 100, 10)))
    result = run("distance", "--against", path, "--match-time", "4ms", input=rows)
    assert result.exit_code == 1
    assert "temporary file" in result.stderr and "TMPDIR" in result.stderr and "Traceback" not in result.stderr


def keyed(rng, names: list[str]) -> str:
    """A csv of poses keyed by ``names`` (a text column), times 10 ms apart."""
    text = poses(rng, stamps_text(np.arange(len(names)) * 10)).splitlines()
    return "\n".join([text[0] + ",name"] + [f"{row},{name}" for row, name in zip(text[1:], names)]) + "\n"


@pytest.mark.parametrize("options", [[], ["--summary"], ["--align", "--correct-scale"], ["--to", "quat"],
                                     ["--pose-relation", "trans,angle", "--summary"]],
                         ids=lambda o: " ".join(o) or "rows")
def test_keys_of_every_width_pair_as_before(monkeypatch, tmp_path, options):
    """--match-key: the rows' keys read a chunk at a time (each chunk's
    text as wide as its widest key), some FILE lacks, one the rows give
    twice, FILE's in another order."""
    small_chunks(monkeypatch, rows=4, written=3)
    rng = np.random.default_rng(21)
    names = [f"img{'x' * (i % 7)}{i}" for i in range(40)]
    path = _write(tmp_path, "truth.csv", keyed(rng, list(rng.permutation(names[:35]))))
    rows = keyed(rng, names[3:] + [names[10]])
    result = both(monkeypatch, "distance", "--against", path, "--match-key", "name", *options, input=rows)
    assert result.exit_code == 0, result.stderr


@pytest.mark.parametrize("rows_names, status", [([], 0), (["nope", "none"], 1)], ids=["no rows", "no key found"])
def test_keys_with_no_rows_or_no_partner_end_as_before(monkeypatch, tmp_path, rows_names, status):
    small_chunks(monkeypatch, rows=1, written=1)
    rng = np.random.default_rng(22)
    path = _write(tmp_path, "truth.csv", keyed(rng, ["a", "b", "c"]))
    result = both(monkeypatch, "distance", "--against", path, "--match-key", "name", input=keyed(rng, rows_names))
    assert result.exit_code == status, result.stderr
