"""Column-major matrices (SPEC §18, issue 30 item 3): glTF's node.matrix,
three.js's Matrix4.elements and WebXR's XRRigidTransform.matrix store a 4×4
down its columns. Expected numbers are plain numpy 4×4 algebra and scipy."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tests.cli_helpers import named, numbers, run
from tests.rotations import assert_same_rotation


def ok(*args, input=None):
    result = run(*args, "--precision", "exact", input=input)
    assert result.exit_code == 0, result.output
    return result


def homogeneous(r: Rotation, t) -> np.ndarray:
    m = np.zeros((len(r), 4, 4))
    m[:, :3, :3] = r.as_matrix()
    m[:, :3, 3] = t
    m[:, 3, 3] = 1.0
    return m


def column_major(m: np.ndarray) -> np.ndarray:
    """What glTF's node.matrix / three.js's elements hold: m[0][0], m[1][0], m[2][0], m[3][0], m[0][1], …"""
    return np.swapaxes(m, -1, -2).reshape(len(m), -1)


def rows(values) -> str:
    return "".join(",".join(repr(float(v)) for v in row) + "\n" for row in values)


@pytest.mark.parametrize("flags", [["--convention", "gltf"], ["--convention", "threejs"], ["--convention", "webxr"],
                                   ["--matrix-order", "column"]])
def test_a_column_major_4x4_is_read_as_its_tool_wrote_it(flags):
    r = Rotation.random(300, random_state=5)
    t = np.random.default_rng(5).normal(size=(300, 3))
    elements = column_major(homogeneous(r, t))
    out = ok("convert", *flags, "--to", "quat", "--scalar-last", "--header", input=rows(elements))
    assert_same_rotation(np.roll(named(out.stdout, "qx,qy,qz,qw"), 1, axis=1), r.as_quat(scalar_first=True))
    np.testing.assert_allclose(named(out.stdout, "tx,ty,tz"), t, atol=1e-12)
    # And written back as the whole 4×4, column-major: the same 16 numbers.
    back = ok("convert", *flags, "--to", "pose", input=rows(elements))
    np.testing.assert_allclose(numbers(back.stdout), elements, atol=1e-12)


def test_a_column_major_3x3_is_read_and_written_column_major():
    r = Rotation.random(100, random_state=6)
    elements = column_major(r.as_matrix())  # three.js Matrix3.elements
    out = ok("convert", "--convention", "threejs", "--to", "quat", "--scalar-first", input=rows(elements))
    assert_same_rotation(numbers(out.stdout), r.as_quat(scalar_first=True))
    # Read by rows it is the inverse rotation (the silent error): different almost everywhere.
    wrong = ok("convert", "--matrix-order", "row", "--to", "quat", input=rows(elements))
    assert np.mean(np.abs(np.abs(np.sum(numbers(wrong.stdout) * r.as_quat(scalar_first=True), axis=1)) - 1) >
                   1e-6) > 0.9
    written = ok("convert", "--matrix-order", "column", "--from", "quat", "--to", "matrix", "--header",
                 "--no-header", input=rows(r.as_quat(scalar_first=True)))
    assert written.stdout.splitlines()[0] == "r11,r21,r31,r12,r22,r32,r13,r23,r33"
    np.testing.assert_allclose(numbers("\n".join(written.stdout.splitlines()[1:])), elements, atol=1e-12)
    # Named columns say each element for sure, in either order of the flag.
    for order in ("row", "column"):
        again = ok("convert", "--matrix-order", order, "--to", "quat", "--scalar-first", input=written.stdout)
        assert_same_rotation(named(again.stdout, "qw,qx,qy,qz"), r.as_quat(scalar_first=True))


def test_a_transposed_4x4_gets_an_error_naming_matrix_order():
    m = homogeneous(Rotation.from_euler("xyz", [[10, 20, 30]], degrees=True), [[-2.0, 2.0, 2.0]])
    result = run("convert", "--to", "quat", input=rows(column_major(m)))
    assert result.exit_code == 1
    assert "-2,2,2,1" in result.output and "transposed" in result.output and "--matrix-order column" in result.output
    assert "Traceback" not in result.output
    # The other way round too: a row-major matrix under a column-major preset.
    result = run("convert", "--convention", "gltf", "--to", "quat", input=rows(m.reshape(1, -1)))
    assert result.exit_code == 1 and "--matrix-order row" in result.output


def literal(values) -> str:
    return "m:" + ",".join(repr(float(v)) for v in values)


@pytest.mark.parametrize("flags", [["--convention", "gltf"], ["--convention", "threejs"], ["--convention", "webxr"],
                                   ["--matrix-order", "column"]])
def test_a_column_major_16_number_argument_is_a_pose_as_its_tool_wrote_it(flags):
    # Arguments as rows: glTF's node.matrix pasted on the command line (SPEC §18).
    r = Rotation.from_euler("zyx", [[35.0, -20, 110]], degrees=True)
    t = np.array([[0.5, -2.0, 7.25]])
    m = homogeneous(r, t)
    arg = literal(column_major(m)[0])
    pose = ok("convert", *flags, "--to", "pose", arg)
    np.testing.assert_allclose(numbers(pose.stdout)[0], column_major(m)[0], atol=1e-12)  # written back column-major
    # rotate: p ↦ R·p + t by numpy's 4×4 algebra
    p = np.array([1.0, 2.0, -3.0])
    moved = ok("rotate", *flags, arg, "1,2,-3")
    np.testing.assert_allclose(numbers(moved.stdout)[0], (m[0] @ np.append(p, 1.0))[:3], atol=1e-12)
    # compose A B applies A first, then B (world axes): B·A, written as the 4×4 column-major
    b = homogeneous(Rotation.from_euler("x", [[90.0]], degrees=True), [[1.0, 0, 0]])
    both = ok("compose", *flags, "--to", "pose", arg, literal(column_major(b)[0]))
    np.testing.assert_allclose(numbers(both.stdout)[0], column_major(b @ m)[0], atol=1e-12)


def test_a_transposed_16_number_argument_gets_the_looks_transposed_error():
    m = homogeneous(Rotation.from_euler("xyz", [[10, 20, 30]], degrees=True), [[-2.0, 2.0, 2.0]])
    result = run("convert", literal(column_major(m)[0]))
    assert result.exit_code == 1 and "argument 1" in result.output
    assert "-2,2,2,1" in result.output and "transposed" in result.output and "--matrix-order column" in result.output
    result = run("rotate", "--convention", "threejs", literal(m.reshape(-1)), "1,0,0")
    assert result.exit_code == 1 and "transposed" in result.output and "--matrix-order row" in result.output
    assert "Traceback" not in result.output
    # --matrix-order row under the preset reads the row-major numbers right (and writes [R|t] by rows).
    fixed = ok("convert", "--convention", "gltf", "--matrix-order", "row", "--to", "pose", literal(m.reshape(-1)))
    np.testing.assert_allclose(numbers(fixed.stdout)[0], m[0, :3].reshape(-1), atol=1e-12)
