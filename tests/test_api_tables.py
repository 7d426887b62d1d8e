"""DataFrames and Series in the API (issue 21 item 4, SPEC §13): read by
their names whatever the kind, text columns ignored, and answered with a
table of the input's index and quatcli's names. scipy is the oracle for
the numbers; the names are the contract."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import quatcli
from tests.rotations import assert_same_rotation, random_quats

pd = pytest.importorskip("pandas")

ANGLES = np.array([[30.0, 20.0, 10.0], [90.0, 0.0, 0.0], [-45.0, 60.0, 170.0]])  # yaw, pitch, roll
INDEX = pd.Index(["takeoff", "turn", "climb"], name="event")


def test_a_one_row_series_is_read_by_its_index():
    # scalar last by its names: read by position it would be w = 0, a 180° turn.
    s = pd.Series({"qx": 0.0, "qy": 0.0, "qz": np.sqrt(0.5), "qw": np.sqrt(0.5)})
    assert quatcli.angle(s) == pytest.approx(90.0, abs=1e-12)
    euler = quatcli.euler_from_quat(s)
    assert list(euler.index) == ["Z1", "Y2", "X3"] and euler["Z1"] == pytest.approx(90.0, abs=1e-12)


@pytest.mark.parametrize("order", [["roll", "pitch", "yaw"], ["yaw", "pitch", "roll"], ["pitch", "yaw", "roll"]])
def test_yaw_pitch_roll_columns_are_read_by_name_in_any_order(order):
    table = pd.DataFrame(dict(zip(["yaw", "pitch", "roll"], ANGLES.T)), index=INDEX)[order]
    table.insert(0, "label", ["a", "b", "c"])  # text is ignored, never converted
    q = quatcli.quat_from_euler(table)
    assert list(q.columns) == ["qw", "qx", "qy", "qz"] and q.index.equals(INDEX)
    assert_same_rotation(q.to_numpy(), Rotation.from_euler("ZYX", ANGLES, degrees=True).as_quat(scalar_first=True))
    extrinsic = quatcli.quat_from_euler(table, seq="xyz")  # the same angles, as xyz extrinsic names them
    assert_same_rotation(extrinsic.to_numpy(), q.to_numpy())


def test_numbered_euler_columns_say_their_sequence():
    table = pd.DataFrame(ANGLES[:, ::-1], columns=["x1", "y2", "z3"])
    q = quatcli.quat_from_euler(table, seq="xyz")
    assert_same_rotation(q.to_numpy(), Rotation.from_euler("xyz", ANGLES[:, ::-1], degrees=True)
                         .as_quat(scalar_first=True))
    # No seq given: the names say it (issue 33), as scipy's from_euler("xyz", …) reads them.
    assert_same_rotation(quatcli.quat_from_euler(table).to_numpy(), q.to_numpy())
    with pytest.raises(ValueError, match="naming xyz.*seq='xyz'"):
        quatcli.quat_from_euler(table, seq="ZYX")  # a seq the columns contradict
    with pytest.raises(ValueError, match="columns named by axis"):
        quatcli.quat_from_euler(pd.DataFrame(ANGLES, columns=["a", "b", "c"]))  # never by position


def test_rotation_vector_and_matrix_tables_are_read_by_name():
    rotvec = np.array([[0.0, 0.0, 90.0], [10.0, -20.0, 5.0]])
    table = pd.DataFrame({"rz": rotvec[:, 2], "frame": [1, 2], "rx": rotvec[:, 0], "ry": rotvec[:, 1]})
    q = quatcli.quat_from_rotvec(table)
    assert_same_rotation(q.to_numpy(), Rotation.from_rotvec(rotvec, degrees=True).as_quat(scalar_first=True))
    matrices = quatcli.matrix_from_quat(q)
    assert list(matrices.columns) == [f"r{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3)]
    assert_same_rotation(quatcli.quat_from_matrix(matrices[matrices.columns[::-1]]).to_numpy(), q.to_numpy())


def test_every_answer_keeps_the_index_and_takes_quatclis_names():
    q = pd.DataFrame(random_quats(3, seed=4)[:, [1, 2, 3, 0]], columns=["x", "y", "z", "w"], index=INDEX)
    expected = Rotation.from_quat(q[["x", "y", "z", "w"]].to_numpy())
    answers = {
        "euler": (quatcli.euler_from_quat(q, seq="XYZ"), ["X1", "Y2", "Z3"], expected.as_euler("XYZ", degrees=True)),
        "rotvec": (quatcli.rotvec_from_quat(q), ["rx", "ry", "rz"], expected.as_rotvec(degrees=True)),
        "mrp": (quatcli.mrp_from_quat(q), ["mrp1", "mrp2", "mrp3"], expected.as_mrp()),
        "inverse": (quatcli.inverse(q, scalar_last=True), ["qx", "qy", "qz", "qw"],
                    expected.inv().as_quat(canonical=True)),
    }
    for what, (table, names, oracle) in answers.items():
        assert list(table.columns) == names and table.index.equals(INDEX), what
        np.testing.assert_allclose(table.to_numpy(), oracle, atol=1e-12, err_msg=what)
    angles = quatcli.angle(q)
    assert angles.name == "angle" and angles.index.equals(INDEX)
    np.testing.assert_allclose(angles.to_numpy(), np.degrees(expected.magnitude()), atol=1e-12)
    axis, theta = quatcli.axis_angle_from_quat(q)
    assert list(axis.columns) == ["ax", "ay", "az"] and theta.name == "angle"
    points = pd.DataFrame({"name": ["tip", "base", "top"], "x": [1.0, 0, 0], "y": [0.0, 1, 0], "z": [0.0, 0, 1]},
                          index=INDEX)
    turned = quatcli.rotate_points(q, points)
    assert list(turned.columns) == ["x", "y", "z"] and turned.index.equals(INDEX)
    np.testing.assert_allclose(turned.to_numpy(), expected.apply(np.eye(3)), atol=1e-12)
    halfway = quatcli.slerp(q, q, 0.5)
    assert halfway.index.equals(INDEX) and list(halfway.columns) == ["qw", "qx", "qy", "qz"]


def test_arrays_in_are_arrays_out():
    q = random_quats(3, seed=5)
    for result in (quatcli.euler_from_quat(q), quatcli.matrix_from_quat(q), quatcli.angle(q), quatcli.slerp(q, q, 0.5)):
        assert isinstance(result, np.ndarray)


def test_the_readme_dask_recipe_runs_on_the_local_scheduler(tmp_path, monkeypatch):
    pytest.importorskip("dask.dataframe")
    import re
    from pathlib import Path

    readme = (Path(__file__).resolve().parent.parent / "README.md").read_text(encoding="utf-8")
    recipe = re.search(r"<!-- dask recipe -->\n```python\n(.*?)```", readme, flags=re.S).group(1)
    q = random_quats(50, seed=9)
    (tmp_path / "logs").mkdir()
    for part in range(3):  # three files, as a fleet's logs come
        rows = slice(part * 17, part * 17 + 17)
        pd.DataFrame({"t": np.arange(50.0)[rows], "vehicle": f"uav{part}", "qw": q[rows, 0], "qx": q[rows, 1],
                      "qy": q[rows, 2], "qz": q[rows, 3]}).to_csv(tmp_path / "logs" / f"log{part}.csv", index=False)
    monkeypatch.chdir(tmp_path)
    import dask

    with dask.config.set(scheduler="synchronous"):
        exec(compile(recipe, "README.md (dask recipe)", "exec"), {})
    out = pd.concat(pd.read_csv(p) for p in sorted((tmp_path / "angles").glob("*.csv"))).sort_values("t")
    assert list(out.columns) == ["t", "vehicle", "Z1", "Y2", "X3"] and len(out) == 50
    np.testing.assert_allclose(out[["Z1", "Y2", "X3"]].to_numpy(),
                               Rotation.from_quat(q, scalar_first=True).as_euler("ZYX", degrees=True), atol=1e-9)
