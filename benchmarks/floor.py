"""The parse floor (issue 34): seconds per 1e6 rows for each stage of a
stream, in one process, against the compiled readers a user could install.

Rows are w,x,y,z at 17 significant digits ("bare"), and the same with a
time and a position beside them ("records": time,tx,ty,tz,qw,qx,qy,qz, the
TUM layout as CSV). Each figure is the best of ``--rounds`` on one core
unless it says threads:

- quatcli's byte path (io.fastparse) over the reader's 1 MiB blocks, and
  over the same blocks with the compiled reader (io.arrowparse) when
  pyarrow is installed;
- numpy's own C parsers: ``np.fromstring(sep=",")`` (newlines made commas)
  and ``np.loadtxt``;
- pyarrow.csv.read_csv on the whole blob (1 and 2 threads) and per block,
  and ``open_csv``'s streaming reader; polars.read_csv, when installed;
- compute (quat→Euler ZYX, core) and format (io.numbers.format_lines);
- the import time of pyarrow.csv and polars (a fresh interpreter each).

Also a differential of each compiled parser's floats against Python's
``float()`` on long significands and extreme exponents (correct rounding).

    python benchmarks/floor.py [--rounds N] [--rows N]
"""

from __future__ import annotations

import argparse
import io
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from quatcli.core.euler import euler_from_quat  # noqa: E402
from quatcli.io import fastparse  # noqa: E402
from quatcli.io.numbers import format_lines  # noqa: E402
from quatcli.io.rowlayout import Layout  # noqa: E402
from common import best  # noqa: E402  (benchmarks run as scripts from this folder)

BLOCK = 1 << 20


def blobs(n: int) -> tuple[bytes, bytes]:
    rng = np.random.default_rng(0)
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    bare, records = io.BytesIO(), io.BytesIO()
    np.savetxt(bare, q, fmt="%.17g", delimiter=",")
    t = 1305031102.175304 + 0.01 * np.arange(n)
    np.savetxt(records, np.column_stack((t, rng.normal(size=(n, 3)), q)),
               fmt=["%.6f", "%.4f", "%.4f", "%.4f", "%.17g", "%.17g", "%.17g", "%.17g"], delimiter=",")
    return bare.getvalue(), records.getvalue()


def blocks(blob: bytes) -> list[tuple[bytes, int]]:
    """The blob cut as the reader cuts it: ~1 MiB of whole lines, with their count."""
    out, pos = [], 0
    while pos < len(blob):
        end = blob.rfind(b"\n", pos, pos + BLOCK) + 1 or len(blob)
        part = blob[pos:end]
        out.append((part, part.count(b"\n")))
        pos = end
    return out


def layout_of(k: int) -> Layout:
    if k == 4:
        return Layout(",", 4, ["w", "x", "y", "z"], "quat", None, [0, 1, 2, 3])
    return Layout(",", 8, None, "quat", None, [4, 5, 6, 7], passthrough=[0, 1, 2, 3])


def by_blocks(parts, layout, parse) -> None:
    from quatcli.io.rows import RawRows

    start = 1
    for blob, count in parts:
        chunk = parse(RawRows(start, blob=blob, count=count), layout)
        assert len(chunk.lines) == count, "a block left the fast path"
        start += count


def stages(name: str, blob: bytes, k: int, rounds: int, scale: float) -> None:
    parts = blocks(blob)
    layout = layout_of(k)
    cols = layout.value_columns
    rows = []
    os.environ["QUATCLI_READER"] = "numpy"
    rows.append(("quatcli byte path (numpy), 1 MiB blocks", best(lambda: by_blocks(parts, layout, fastparse.parse), rounds)))
    try:
        import pyarrow.csv as pacsv
    except ImportError:
        pacsv = None
    if pacsv is not None:
        os.environ["QUATCLI_READER"] = "arrow"
        try:
            from quatcli.io import arrowparse  # noqa: F401
            rows.append(("quatcli byte path (arrow), 1 MiB blocks",
                         best(lambda: by_blocks(parts, layout, fastparse.parse), rounds)))
        except ImportError:
            pass
    os.environ.pop("QUATCLI_READER", None)
    flat = blob.replace(b"\n", b",")
    rows.append(("np.fromstring(sep=',')", best(lambda: np.fromstring(flat, sep=","), rounds)))
    rows.append(("np.loadtxt (C parser), value columns", best(
        lambda: np.loadtxt(io.BytesIO(blob), delimiter=",", usecols=cols, comments=None, quotechar=None,
                           dtype=np.float64), max(1, rounds // 2))))
    if pacsv is not None:
        names = [f"c{i}" for i in range(k)]
        for threads in (False, True):
            opts = pacsv.ReadOptions(column_names=names, use_threads=threads)
            rows.append((f"pyarrow read_csv whole, {'2 threads' if threads else '1 thread'}",
                         best(lambda: pacsv.read_csv(io.BytesIO(blob), read_options=opts), rounds)))
        one = pacsv.ReadOptions(column_names=names, use_threads=False)
        rows.append(("pyarrow read_csv per 1 MiB block, 1 thread", best(
            lambda: [pacsv.read_csv(io.BytesIO(p), read_options=one) for p, _ in parts], rounds)))
        stream = pacsv.ReadOptions(column_names=names, block_size=BLOCK)
        rows.append(("pyarrow open_csv streaming", best(
            lambda: [b for b in pacsv.open_csv(io.BytesIO(blob), read_options=stream)], rounds)))
    try:
        import polars as pl
    except ImportError:
        pl = None
    if pl is not None:
        rows.append(("polars read_csv (its threads)", best(
            lambda: pl.read_csv(io.BytesIO(blob), has_header=False), rounds)))
    print(f"\n{name}: {k} columns, {len(blob) / 2**20:.0f} MiB, s per 1e6 rows (best of {rounds})\n")
    print("| stage | s / 1e6 rows |")
    print("|---|---:|")
    for label, seconds in rows:
        print(f"| parse: {label} | {seconds * scale:.3f} |")


def compute_format(n: int, rounds: int, scale: float) -> None:
    rng = np.random.default_rng(1)
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    e = euler_from_quat(q, seq="ZYX")
    print("| compute: quat→euler ZYX (core) | %.3f |" % (best(lambda: euler_from_quat(q, seq="ZYX"), rounds) * scale))
    print("| format: 3 angles, 10 significant (numbers.format_lines) | %.3f |"
          % (best(lambda: format_lines(e, 10, ","), rounds) * scale))


def import_time(module: str) -> float | None:
    code = f"import time; s = time.perf_counter(); import {module}; print(time.perf_counter() - s)"
    times = []
    for _ in range(3):
        done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
        if done.returncode:
            return None
        times.append(float(done.stdout))
    return min(times)


def rounding() -> None:
    """Each parser's floats against float() on text where a parser that does
    not round correctly goes wrong: 17-25 digit significands, halfway cases,
    exponents near the subnormal and overflow edges."""
    rng = np.random.default_rng(5)
    texts = [f"{rng.integers(1, 10)}.{''.join(map(str, rng.integers(0, 10, size=rng.integers(16, 30))))}"
             f"e{rng.integers(-320, 308)}" for _ in range(100_000)]
    texts += ["9007199254740993", "2.2250738585072011e-308", "4.9406564584124654e-324", "1.7976931348623157e308",
              "0.1000000000000000055511151231257827", "1e23", "8.98846567431158e307", "2.4703282292062328e-324"]
    truth = np.array([float(t) for t in texts])
    blob = ("\n".join(texts) + "\n").encode()
    print("\n| parser | values ≠ float(text), of %d |" % len(texts))
    print("|---|---:|")
    from quatcli.io import floats
    codes = np.frombuffer(blob, dtype=np.uint8)
    ends = np.flatnonzero(codes == 10)
    starts = np.concatenate(([0], ends[:-1] + 1))
    ours = floats.parse_fields(codes, starts, ends)
    if ours is not None:
        print(f"| quatcli io.floats | {int(np.sum(ours.view(np.int64) != truth.view(np.int64)))} |")
    else:
        print("| quatcli io.floats | (hands the block to numpy: long significands) |")
    got = np.loadtxt(io.BytesIO(blob), dtype=np.float64)
    print(f"| np.loadtxt | {int(np.sum(got.view(np.int64) != truth.view(np.int64)))} |")
    try:
        import pyarrow.csv as pacsv
        table = pacsv.read_csv(io.BytesIO(blob), read_options=pacsv.ReadOptions(column_names=["v"]))
        got = table.column(0).to_numpy()
        print(f"| pyarrow.csv | {int(np.sum(got.view(np.int64) != truth.view(np.int64)))} |")
    except ImportError:
        pass
    try:
        import polars as pl
        got = pl.read_csv(io.BytesIO(blob), has_header=False, schema={"v": pl.Float64})["v"].to_numpy()
        print(f"| polars | {int(np.sum(got.view(np.int64) != truth.view(np.int64)))} |")
    except ImportError:
        pass


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--rows", type=int, default=1_000_000)
    args = parser.parse_args()
    scale = 1e6 / args.rows
    print(f"load average at start: {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    bare, records = blobs(args.rows)
    stages("bare w,x,y,z", bare, 4, args.rounds, scale)
    stages("records time,tx,ty,tz,qw,qx,qy,qz", records, 8, args.rounds, scale)
    compute_format(args.rows, args.rounds, scale)
    print("\n| import | s |")
    print("|---|---:|")
    for module in ("numpy", "pyarrow.csv", "polars"):
        t = import_time(module)
        print(f"| {module} | {'not installed' if t is None else f'{t:.3f}'} |")
    rounding()
    print(f"\nload average at end: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
