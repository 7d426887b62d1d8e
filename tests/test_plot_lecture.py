"""plot as SPEC §19 has it: rows without time against the row number,
several inputs as labelled series of their own, piecewise-constant rates
as steps, |ω| and the path of a vector's tip, every group with --group
all, the commands' warnings, and a missing folder as a plain error. The
drawn data are read back from matplotlib's own objects."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import quatcli.cli.plot as plot_module
from tests.cli_helpers import run

pytest.importorskip("matplotlib")


@pytest.fixture
def drawn(monkeypatch):
    figures = []
    monkeypatch.setattr(plot_module, "save", lambda figure, path: figures.append(figure))
    return figures


def rows_text(q: Rotation, t=None, header="qw,qx,qy,qz") -> str:
    wxyz = q.as_quat(scalar_first=True)
    lines = [("time," if t is not None else "") + header]
    for i, row in enumerate(wxyz):
        lines.append(",".join(([repr(float(t[i]))] if t is not None else []) + [repr(float(v)) for v in row]))
    return "\n".join(lines) + "\n"


def test_rows_without_time_are_drawn_against_the_row_number(drawn):
    result = run("plot", "-o", "x.png", input="qw,qx,qy,qz\n1,0,0,0\n1,0,0,0\n")
    assert result.exit_code == 0, result.output
    ax = drawn[0].axes[0]
    assert ax.get_xlabel() == "row"
    for line in ax.lines:
        x, y = line.get_data()
        assert list(x) == [1, 2] and list(y) == [0, 0]


def test_rates_without_time_are_per_row(drawn):
    q = Rotation.from_euler("z", [[0], [10], [30]], degrees=True)
    assert run("plot", "--to", "rates", "-o", "x.png", input=rows_text(q)).exit_code == 0
    ax = drawn[0].axes[0]
    wz = ax.lines[2].get_data()[1]
    assert np.isnan(wz[0]) and np.allclose(wz[1:], [10, 20]) and "deg/row" in ax.get_ylabel()


def test_several_files_are_several_labelled_series(drawn, tmp_path):
    a, b = tmp_path / "slerp.csv", tmp_path / "euler.csv"
    qa = Rotation.from_euler("ZYX", [[0, 0, 0], [40, 10, 0], [80, 20, 0]], degrees=True)
    qb = Rotation.from_euler("ZYX", [[0, 0, 0], [30, 0, 5]], degrees=True)
    a.write_text(rows_text(qa, [0.0, 0.5, 1.0]))
    b.write_text(rows_text(qb, [0.0, 1.0]))
    result = run("plot", "-o", "x.png", str(a), str(b))
    assert result.exit_code == 0, result.output
    ax = drawn[0].axes[0]
    labels = [line.get_label() for line in ax.lines]
    assert labels == [f"{f}: {c}" for f in ("slerp.csv", "euler.csv") for c in ("Z1", "Y2", "X3")]
    # Each series is its own line: no point of b's is on a's, no line back in time.
    xa, za = ax.lines[0].get_data()
    xb, zb = ax.lines[3].get_data()
    assert list(xa) == [0, 0.5, 1] and list(xb) == [0, 1]
    assert np.allclose(za, [0, 40, 80]) and np.allclose(zb, [0, 30])
    assert ax.lines[0].get_linestyle() != ax.lines[3].get_linestyle()
    assert ax.lines[0].get_color() == ax.lines[3].get_color()   # Z1 in one colour, each file its own dash
    labelled = run("plot", "--label", "slerp,euler", "-o", "x.png", str(a), str(b))
    assert labelled.exit_code == 0
    assert drawn[1].axes[0].lines[3].get_label() == "euler: Z1"
    wrong = run("plot", "--label", "one", "-o", "x.png", str(a), str(b))
    assert wrong.exit_code == 2 and "one label for each of the 2 inputs" in wrong.stderr


def test_rates_are_steps_that_hold_over_each_segment(drawn):
    # Two slerp segments at 45°/s then −10°/s about y: the rate is constant on each.
    t = np.array([0.0, 2.0, 4.0])
    q = Rotation.from_euler("ZYX", [[0, 0, 0], [90, 0, 0], [90, -20, 0]], degrees=True)
    assert run("plot", "--to", "rates", "-o", "x.png", input=rows_text(q, t)).exit_code == 0
    ax = drawn[0].axes[0]
    for line in ax.lines:
        assert line.get_drawstyle() == "steps-pre"
    # What matplotlib draws (its step path, in data coordinates): 45°/s held over (0, 2], 0 over (2, 4].
    wz = ax.lines[2]
    vertices = wz.get_path().vertices
    np.testing.assert_allclose(vertices[1:], [[0, 45], [2, 45], [2, 0], [4, 0]], atol=1e-9)
    x, y = wz.get_data()
    assert np.allclose(y[1:], [45, 0])
    wy = ax.lines[1].get_data()[1]
    assert np.allclose(wy[1:], [0, -10])    # body axes: after the yaw, pitch is about the body's y


def test_speed_is_the_norm_of_the_rate(drawn):
    rng = np.random.default_rng(3)
    q = Rotation.from_rotvec(np.cumsum(rng.normal(scale=0.1, size=(30, 3)), axis=0))
    t = np.cumsum(rng.uniform(0.05, 0.2, size=30))
    assert run("plot", "--to", "speed", "-o", "x.png", input=rows_text(q, t)).exit_code == 0
    ax = drawn[0].axes[0]
    (line,) = ax.lines
    assert line.get_label() == "|ω|" and line.get_drawstyle() == "steps-pre"
    want = (q[:-1].inv() * q[1:]).magnitude() / np.diff(t) * 180 / np.pi
    np.testing.assert_allclose(line.get_data()[1][1:], want, rtol=1e-9)


def test_path_is_the_tip_of_a_vector_on_the_sphere(drawn):
    q = Rotation.random(25, random_state=4)
    assert run("plot", "--to", "path", "-o", "x.png", input=rows_text(q)).exit_code == 0
    ax = drawn[0].axes[0]
    (line,) = ax.lines
    x, y, z = line.get_data_3d()
    np.testing.assert_allclose(np.column_stack((x, y, z)), q.apply([1, 0, 0]), atol=1e-12)
    assert run("plot", "--to", "path", "--vector", "0,0,2", "-o", "x.png", input=rows_text(q)).exit_code == 0
    tips = np.column_stack(drawn[1].axes[0].lines[0].get_data_3d())
    np.testing.assert_allclose(tips, q.apply([0, 0, 1]), atol=1e-12)
    bad = run("plot", "--to", "path", "--vector", "0,0,0", "-o", "x.png", input=rows_text(q))
    assert bad.exit_code == 2 and "--vector" in bad.stderr


def test_group_all_draws_every_group(drawn):
    a = Rotation.from_euler("z", [[0], [10]], degrees=True).as_quat(scalar_first=True)
    b = Rotation.from_euler("z", [[50], [70]], degrees=True).as_quat(scalar_first=True)
    text = "t,a.qw,a.qx,a.qy,a.qz,b.qw,b.qx,b.qy,b.qz\n" + "".join(
        ",".join(repr(float(v)) for v in [i, *a[i], *b[i]]) + "\n" for i in range(2))
    result = run("plot", "--group", "all", "-o", "x.png", input=text)
    assert result.exit_code == 0, result.output
    ax = drawn[0].axes[0]
    labels = [line.get_label() for line in ax.lines]
    assert labels == ["a.Z1", "a.Y2", "a.X3", "b.Z1", "b.Y2", "b.X3"]
    assert np.allclose(ax.lines[0].get_data()[1], [0, 10]) and np.allclose(ax.lines[3].get_data()[1], [50, 70])


def test_plot_through_gimbal_lock_warns_and_strict_fails(drawn):
    text = "t,Z1,Y2,X3\n0,0,0,0\n1,10,90,20\n"
    result = run("plot", "-o", "x.png", input=text)
    assert result.exit_code == 0 and "line 3: near gimbal lock" in result.stderr and "Z1 − X3" in result.stderr
    strict = run("plot", "--strict", "-o", "x.png", input=text)
    assert strict.exit_code == 1 and "gimbal lock" in strict.stderr


def test_a_missing_folder_is_a_plain_error(tmp_path):
    result = run("plot", "-o", str(tmp_path / "missing" / "x.png"), input="qw,qx,qy,qz\n1,0,0,0\n")
    assert result.exit_code == 1
    assert "does not exist" in result.stderr and "internal error" not in result.stderr


def test_several_files_draw_to_an_svg_with_each_label(tmp_path):
    a, b = tmp_path / "a.csv", tmp_path / "b.csv"
    for f, deg in ((a, 30), (b, 60)):
        f.write_text(rows_text(Rotation.from_euler("z", [[0], [deg]], degrees=True), [0.0, 1.0]))
    out = tmp_path / "two.svg"
    assert run("plot", "-o", str(out), str(a), str(b)).exit_code == 0
    svg = out.read_text()
    assert "a.csv: Z1" in svg and "b.csv: Z1" in svg


def test_the_lectures_slerp_speed_is_constant_on_each_key_segment(drawn, tmp_path):
    """examples/lecture/keys.csv sampled by slerp at 30 fps: |ω| on each key
    segment is the angle between the two keys (scipy) per second."""
    from pathlib import Path

    keys_file = Path(__file__).resolve().parent.parent / "examples" / "lecture" / "keys.csv"
    samples = run("slerp", "--fps", "30", "--quiet", input=keys_file.read_text())
    assert samples.exit_code == 0
    path = tmp_path / "slerp.csv"
    path.write_text(samples.stdout)
    assert run("plot", "--to", "speed", "-o", "x.png", str(path)).exit_code == 0
    x, y = drawn[0].axes[0].lines[0].get_data()
    angles = np.loadtxt(keys_file, delimiter=",", skiprows=2)[:, 1:]
    keys = Rotation.from_euler("ZYX", angles, degrees=True)
    between = np.degrees((keys[:-1].inv() * keys[1:]).magnitude())       # 1 s apart
    segment = np.minimum(np.ceil(x[1:] - 1e-9).astype(int) - 1, 2)        # sample interval (x−1/30, x]
    np.testing.assert_allclose(y[1:], between[segment], rtol=1e-6)
