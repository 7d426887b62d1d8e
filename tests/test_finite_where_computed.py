"""Issue 33 items 5 and 6: results are checked for finiteness where they are
computed (the row named is the row's own), nothing overflows where the exact
answer is finite, and the keyframe curves are unit-free. Oracles: exact sums
of identity-rotation poses, scipy's RotationSpline, CubicSpline and
CubicHermiteSpline on the same keys."""

from __future__ import annotations

import numpy as np
import pytest

from tests.cli_helpers import named, run

scipy_rot = pytest.importorskip("scipy.spatial.transform")
interp = pytest.importorskip("scipy.interpolate")


def pose_rows(xs) -> str:
    return "tx,ty,tz,qw,qx,qy,qz\n" + "".join(f"{x!r},0,0,1,0,0,0\n" for x in xs)


@pytest.mark.parametrize("n, bad", [(6, 3), (40, 1), (2000, 1002), (2000, 1999)])
def test_a_cumulative_overflow_names_its_own_line_and_keeps_the_rows_before(n, bad):
    """Identity rotations: the world translation is the running sum, exactly."""
    xs = [1.0] * n
    xs[bad - 1] = xs[bad] = 1e308  # the row before is finite (1e308 + k), this one passes 1.8e308
    result = run("compose", "--cumulative", input=pose_rows(xs))
    assert result.exit_code == 1
    with np.errstate(over="ignore"):  # the oracle's own running sum passes float64 there
        sums = np.cumsum(xs)
    first_inf = int(np.argmax(~np.isfinite(sums)))
    assert f"line {first_inf + 2}: the running result overflows" in result.output
    assert first_inf == bad
    got = named(result.stdout, "tx")[:, 0]
    assert got.tolist() == sums[:first_inf].tolist()


def test_a_skipped_overflow_leaves_the_series_without_it():
    xs = [1.0, 1e308, 1e308, -1e308, 2.0]
    result = run("compose", "--cumulative", "--on-error", "skip", input=pose_rows(xs))
    assert result.exit_code == 0
    assert "line 4: the running result overflows" in result.output
    kept = [1.0, 1e308, -1e308, 2.0]  # row 3 skipped: the series goes on from row 2
    assert named(result.stdout, "tx")[:, 0].tolist() == np.cumsum(kept).tolist()


@pytest.mark.parametrize("c", [1e308, -1e308, 1.7976931348623157e308, 3e200])
def test_a_quaternion_whose_norm_passes_float64_is_scaled_before_normalising(c):
    result = run("convert", f"q:{c!r},{c!r},{c!r},{-c!r}")
    assert result.exit_code == 0, result.output
    # ±(1, 1, 1, −1)/2, the sign that makes w positive (canonical)
    assert result.stdout.strip() == "0.5,0.5,0.5,-0.5"


@pytest.mark.parametrize("value", ["nan", "inf", "-inf"])
@pytest.mark.parametrize("command", [["convert", "--to", "pose"], ["compose", "--cumulative"],
                                     ["slerp", "--at", "0.5"]])
def test_a_non_finite_position_is_named_as_such_not_as_an_overflow(value, command):
    rows = "t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n1,0,{},0,1,0,0,0\n2,0,0,0,0,1,0,0\n".format(value)
    result = run(*command, input=rows)
    assert result.exit_code == 1
    what = "a number" if command[0] == "slerp" else "a position"  # slerp interpolates x, y, z as numbers
    assert f"line 3: {what} must be finite, found {float(value)!r} in column 'y'" in result.output
    assert "overflow" not in result.output


KEY_T = np.array([0.0, 1.0, 2.5, 3.0, 4.5])
KEY_V = np.array([1e308, -1e308, 1.2e308, -0.5e308, 1e308])


def keyframes_csv(times, values, quats) -> str:
    rows = ["t,x,qw,qx,qy,qz"] + [f"{t!r},{v!r},{','.join(map(repr, q))}" for t, v, q in
                                  zip(times.tolist(), values.tolist(), quats.tolist())]
    return "\n".join(rows) + "\n"


def test_spline_and_squad_values_near_float64s_edge_follow_the_exact_curves():
    quats = scipy_rot.Rotation.random(len(KEY_T), random_state=3).as_quat()[:, [3, 0, 1, 2]]
    query = np.linspace(0, 4.5, 19)
    at = ",".join(map(repr, query.tolist()))
    scaled = KEY_V * 2.0**-1023  # the curves are linear in the values: scale, solve, scale back
    natural = interp.CubicSpline(KEY_T, scaled, bc_type="natural")(query) * 2.0**1023
    slopes = np.gradient(scaled, KEY_T, edge_order=1)
    slopes[1:-1] = (scaled[2:] - scaled[:-2]) / (KEY_T[2:] - KEY_T[:-2])
    hermite = interp.CubicHermiteSpline(KEY_T, scaled, slopes)(query) * 2.0**1023
    for method, exact in (("spline", natural), ("squad", hermite)):
        result = run("slerp", "--method", method, "--at", at, "--precision", "exact", input=keyframes_csv(KEY_T, KEY_V, quats))
        if not np.isfinite(exact).all():
            assert result.exit_code == 1 and "passes float64's range" in result.output
            continue
        assert result.exit_code == 0, result.output
        got = named(result.stdout, "x")[:, 0]
        np.testing.assert_allclose(got, exact, rtol=1e-12)


@pytest.mark.parametrize("unit", [1.0, 1e9, 1e-3, 1e-300, 1e290])
def test_the_spline_is_unit_free_and_is_scipys_rotation_spline(unit):
    """The same keys in ns, ms, or at 1e-300 are the same curve: scipy's
    RotationSpline on the keys in seconds."""
    from quatcli import Keyframes

    rng = np.random.default_rng(7)
    t = np.concatenate(([0.0], np.cumsum(rng.uniform(0.1, 1.0, 7))))
    r = scipy_rot.Rotation.random(len(t), random_state=8)
    spline = scipy_rot.RotationSpline(t, r)
    query = np.linspace(0, t[-1], 41)
    want = spline(query).as_quat()[:, [3, 0, 1, 2]]
    path = Keyframes(t * unit, r.as_quat()[:, [3, 0, 1, 2]], method="spline")
    got = path.rotations(query * unit)
    assert np.all(np.abs(np.sum(got * want, axis=1)) > 1 - 1e-14)
    np.testing.assert_allclose(path.rates(query * unit) * unit, spline(query, 1), atol=1e-12, rtol=1e-12)
