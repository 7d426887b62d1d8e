"""quatcli plot (SPEC §15): what is drawn is what the rows say. The figure
is taken where the command saves it; its lines' points are checked against
series computed here with scipy, reduced by the core's min/max bins; the
SVG's text holds the labels; without matplotlib the command says which
extra to install."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import quatcli.cli.plot as plot_module
from quatcli.core.series import MinMaxBins
from tests.cli_helpers import run

ROOT = Path(__file__).resolve().parent.parent
pytest.importorskip("matplotlib")


@pytest.fixture
def drawn(monkeypatch):
    """The figures the command would save, instead of files."""
    figures = []
    monkeypatch.setattr(plot_module, "save", lambda figure, path: figures.append(figure))
    return figures


def series_file(n, seed=1, dt=0.01):
    rng = np.random.default_rng(seed)
    rotvec = np.cumsum(rng.normal(scale=0.05, size=(n, 3)), axis=0)       # a wandering attitude
    q = Rotation.from_rotvec(rotvec)
    t = 100.0 + dt * np.arange(n)
    text = "time,qw,qx,qy,qz\n" + "".join(
        ",".join(repr(float(v)) for v in [t[i], *q[i].as_quat(scalar_first=True)]) + "\n" for i in range(n))
    return text, t, q


def test_euler_angles_are_drawn_unwrapped_against_seconds(drawn):
    text, t, q = series_file(300)
    result = run("plot", "-o", "x.png", input=text)
    assert result.exit_code == 0, result.output
    ax = drawn[0].axes[0]
    assert [line.get_label() for line in ax.lines] == ["Z1", "Y2", "X3"]
    assert ax.get_xlabel() == "time [s]" and "deg" in ax.get_ylabel() and ax.get_title() == "stdin"
    want = np.unwrap(q.as_euler("ZYX", degrees=True), period=360, axis=0)
    for j, line in enumerate(ax.lines):
        x, y = line.get_data()
        np.testing.assert_allclose(x, t - t[0], atol=1e-9)
        np.testing.assert_allclose(y, want[:, j], atol=1e-9)


def test_a_long_series_is_each_pixel_columns_min_and_max(drawn):
    text, t, q = series_file(20_000, seed=2)
    result = run("plot", "--to", "angle", "--width", "400", "-o", "x.svg", input=text)
    assert result.exit_code == 0, result.output
    x, y = drawn[0].axes[0].lines[0].get_data()
    bins = MinMaxBins(0.0, t[-1] - t[0], width=400, series=1)
    bins.add(t - t[0], q.magnitude()[:, None] * 180 / np.pi)
    want_x, want_y = bins.polyline()
    assert len(x) == 800                                       # two points a pixel column, not 20,000
    np.testing.assert_allclose(x, want_x, atol=1e-9)
    np.testing.assert_allclose(y, want_y[:, 0], atol=1e-9)


def test_rates_are_per_second_between_rows(drawn):
    text, t, q = series_file(50, seed=3)
    assert run("plot", "--to", "rates", "-o", "x.png", input=text).exit_code == 0
    lines = drawn[0].axes[0].lines
    got = np.column_stack([line.get_data()[1] for line in lines])
    want = (q[:-1].inv() * q[1:]).as_rotvec(degrees=True) / np.diff(t)[:, None]
    np.testing.assert_allclose(got[1:], want, atol=1e-6)
    assert np.isnan(got[0]).all() and "deg/s" in drawn[0].axes[0].get_ylabel()


def test_the_error_against_a_reference_file(drawn, tmp_path):
    text, t, q = series_file(40, seed=4)
    other = Rotation.from_rotvec(np.random.default_rng(5).normal(scale=0.02, size=(40, 3))) * q
    truth = tmp_path / "truth.csv"
    truth.write_text("time,qw,qx,qy,qz\n" + "".join(
        ",".join(repr(float(v)) for v in [t[i], *other[i].as_quat(scalar_first=True)]) + "\n" for i in range(40)))
    assert run("plot", "--against", str(truth), "-o", "x.png", input=text).exit_code == 0
    got = drawn[0].axes[0].lines[0].get_data()[1]
    np.testing.assert_allclose(got, (other * q.inv()).magnitude() * 180 / np.pi, atol=1e-9)


def test_triads_are_each_poses_axes_at_its_position(drawn):
    q = Rotation.random(6, random_state=6)
    p = np.random.default_rng(6).normal(size=(6, 3))
    text = "t,x,y,z,qw,qx,qy,qz\n" + "".join(
        ",".join(repr(float(v)) for v in [i, *p[i], *q[i].as_quat(scalar_first=True)]) + "\n" for i in range(6))
    assert run("plot", "--triads", "--every", "2", "-o", "x.png", input=text).exit_code == 0
    ax = drawn[0].axes[0]
    red, green, blue = ax.collections[:3]
    for k, triad in enumerate((red, green, blue)):
        segments = np.array(triad._segments3d)
        assert len(segments) == 3                              # rows 0, 2, 4
        np.testing.assert_allclose(segments[:, 0], p[::2], atol=1e-12)
        direction = segments[:, 1] - segments[:, 0]
        direction /= np.linalg.norm(direction, axis=1)[:, None]
        np.testing.assert_allclose(direction, q[::2].as_matrix()[:, :, k], atol=1e-9)
    no_position = run("plot", "--triads", "-o", "x.png", input="qw,qx,qy,qz\n1,0,0,0\n")
    assert no_position.exit_code == 2 and "position" in no_position.stderr


def test_png_and_svg_files_with_their_labels(tmp_path):
    svg, png = tmp_path / "angles.svg", tmp_path / "angles.png"
    for path in (svg, png):
        result = run("plot", "-o", str(path), str(ROOT / "examples" / "camera_path.csv"))
        assert result.exit_code == 0, result.output
    text = svg.read_text()
    for label in ("time [s]", "Z1", "Y2", "X3", "camera_path.csv", "Euler angle [deg]"):
        assert label in text
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    bad = run("plot", "-o", str(tmp_path / "x.gif"), str(ROOT / "examples" / "camera_path.csv"))
    assert bad.exit_code == 2 and ".png, .svg or .pdf" in bad.stderr


def test_without_matplotlib_it_names_the_extra():
    code = ("import sys; sys.modules['matplotlib'] = None\n"
            "from quatcli.cli import main; main(sys.argv[1:])")
    done = subprocess.run([sys.executable, "-c", code, "plot", "-o", "x.png"], input=b"qw,qx,qy,qz\n1,0,0,0\n",
                          capture_output=True, timeout=60)
    assert done.returncode == 1 and b"pip install 'quatcli[plot]'" in done.stderr
    assert b"Traceback" not in done.stderr


def test_other_commands_never_import_matplotlib():
    code = ("import sys\nfrom quatcli.cli import main\n"
            "try:\n    main(['convert', 'aa:0,0,1,90', '--to', 'euler'])\n"
            "finally:\n    assert 'matplotlib' not in sys.modules\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, timeout=60)
    assert done.returncode == 0, done.stderr


def test_a_million_rows_plot_to_a_small_svg(tmp_path):
    n = 1_000_000
    rng = np.random.default_rng(7)
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    big = tmp_path / "big.csv"
    with open(big, "w") as f:
        f.write("time,qw,qx,qy,qz\n")
        np.savetxt(f, np.column_stack((np.arange(n) * 0.001, q)), fmt="%.9g", delimiter=",")
    out = tmp_path / "big.svg"
    done = subprocess.run([sys.executable, "-m", "quatcli", "plot", "--quiet", "-o", str(out), str(big)],
                          capture_output=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert out.stat().st_size < 400_000                       # 1,200 pixel columns, not a million points
