"""The order of operations (SPEC §16) against a plain 4×4 reference.

Every command that takes poses builds one plan from its options; here
random combinations of those options run through the real command line
(CliRunner) and each output pose is compared with the same steps done as
4×4 matrix products in numpy, in SPEC §16's order:

    read → inverse → before/after, cumulative/delta (input axes)
         → axes in → out (world and body) → scale (positions) → write

The axes' change matrices are derived here from the letters (F/B, L/R, U/D
as ±x, ±y, ±z of one common frame), independently of quatcli.core.frames.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tests.cli_helpers import numbers, run

COMBINATIONS = 500

#: Axes of both handednesses, some with distinct world and body (ROS's RFU/FLU, COLMAP's RDF).
AXES = ("FLU", "FRD", "RDF", "RFU", "RUB", "RUF", "LUF", "RFU/FLU", "RDF/RUB", "FRD/FLU", "FRU/LUF", "RUF/RUF")

_DIRECTION = {"F": (1, 0, 0), "B": (-1, 0, 0), "L": (0, 1, 0), "R": (0, -1, 0), "U": (0, 0, 1), "D": (0, 0, -1)}


def letters_matrix(letters: str) -> np.ndarray:
    """Columns: where the frame's x, y, z point in the common frame."""
    return np.array([_DIRECTION[c] for c in letters], dtype=float).T


def split(axes: str) -> tuple[str, str]:
    world, _, body = axes.partition("/")
    return world, body or world


def change(source: str, target: str) -> np.ndarray:
    """4×4 homogeneous C with p_target = C·p_source."""
    out = np.eye(4)
    out[:3, :3] = letters_matrix(target).T @ letters_matrix(source)
    return out


def homogeneous(q_wxyz: np.ndarray, t: np.ndarray, s: float = 1.0) -> np.ndarray:
    m = np.eye(4)
    m[:3, :3] = s * Rotation.from_quat(q_wxyz, scalar_first=True).as_matrix()
    m[:3, 3] = t
    return m


def literal(m: np.ndarray) -> str:
    return "m:" + ",".join(repr(float(v)) for v in m.reshape(-1))


def random_poses(rng: np.random.Generator, n: int) -> list[np.ndarray]:
    """Random poses, with the adversarial angles among them: identity, a
    half turn, and one near 180°."""
    q = Rotation.random(n, random_state=rng).as_quat(scalar_first=True)
    q[0] = (1, 0, 0, 0)
    if n > 2:
        q[1] = (0, 0, 1, 0)
        q[2] = Rotation.from_rotvec([0, 0, np.pi - 1e-7]).as_quat(scalar_first=True)
    t = rng.uniform(-5, 5, (n, 3))
    return [homogeneous(q[k], t[k]) for k in range(n)]


def rows_text(poses: list[np.ndarray]) -> str:
    lines = ["tx,ty,tz,qw,qx,qy,qz"]
    for m in poses:
        q = Rotation.from_matrix(m[:3, :3]).as_quat(scalar_first=True)
        lines.append(",".join(repr(float(v)) for v in (*m[:3, 3], *q)))
    return "\n".join(lines) + "\n"


def right_handed(letters: str) -> bool:
    return np.linalg.det(letters_matrix(letters)) > 0


def random_axes(rng: np.random.Generator) -> tuple[str, str] | None:
    """An in/out pair whose sides each keep world and body of one handedness
    (else the change is no rotation), or None (no axes change)."""
    if rng.random() < 0.25:
        return None
    while True:
        source, target = rng.choice(AXES), rng.choice(AXES)
        (sw, sb), (tw, tb) = split(source), split(target)
        if right_handed(sw) == right_handed(sb) and right_handed(tw) == right_handed(tb):
            return str(source), str(target)


def reframe_and_scale(x: np.ndarray, axes: tuple[str, str] | None, scale: float) -> np.ndarray:
    if axes is not None:
        (sw, sb), (tw, tb) = split(axes[0]), split(axes[1])
        x = change(sw, tw) @ x @ change(sb, tb).T
    x = x.copy()
    x[:3, 3] *= scale
    return x


def output_poses(result) -> list[np.ndarray]:
    assert result.exit_code == 0, result.output
    out = []
    for row in numbers(result.stdout.split("\n", 1)[1]):
        m = np.eye(4)
        m[:3, :] = row.reshape(3, 4)
        out.append(m)
    return out


def assert_poses(actual: list[np.ndarray], expected: list[np.ndarray], what: str) -> None:
    assert len(actual) == len(expected), what
    for k, (a, e) in enumerate(zip(actual, expected)):
        np.testing.assert_allclose(a[:3, :3], e[:3, :3], atol=1e-9, err_msg=f"row {k + 1}, rotation: {what}")
        np.testing.assert_allclose(a[:3, 3], e[:3, 3], atol=1e-8 * max(1.0, np.abs(e[:3, 3]).max()),
                                   err_msg=f"row {k + 1}, translation: {what}")


def axes_args(axes, scale) -> list[str]:
    args = [] if axes is None else ["--in-axes", axes[0], "--out-axes", axes[1]]
    return args + ([] if scale == 1.0 else ["--scale", repr(scale)])


def test_convert_plan_against_4x4_reference():
    rng = np.random.default_rng(16)
    for _ in range(COMBINATIONS):
        poses = random_poses(rng, 4)
        inverse = bool(rng.random() < 0.6)
        axes = random_axes(rng)
        scale = 1.0 if rng.random() < 0.4 else float(rng.uniform(0.1, 3))
        args = ["convert", "--to", "pose", "--precision", "exact", *(["--inverse"] if inverse else []),
                *axes_args(axes, scale)]
        expected = [reframe_and_scale(np.linalg.inv(m) if inverse else m, axes, scale) for m in poses]
        assert_poses(output_poses(run(*args, input=rows_text(poses))), expected, " ".join(args))


def compose_reference(poses, before, after, similarity, chain, body):
    if chain is None:
        return [after @ m @ before for m in poses]
    out, previous = [], np.eye(4)
    for k, m in enumerate(poses):
        if chain == "cumulative":
            previous = previous @ m if body else m @ previous
            out.append(previous)
        else:
            before_k = poses[k - 1] if k else np.eye(4)
            out.append(np.linalg.inv(before_k) @ m if body else m @ np.linalg.inv(before_k))
    return out


def test_compose_plan_against_4x4_reference():
    rng = np.random.default_rng(17)
    for _ in range(COMBINATIONS):
        poses = random_poses(rng, 5)
        axes = random_axes(rng)
        scale = 1.0 if rng.random() < 0.4 else float(rng.uniform(0.1, 3))
        args = ["compose", "--to", "pose", "--precision", "exact", *axes_args(axes, scale)]
        chain, body = None, bool(rng.random() < 0.5)
        before = after = np.eye(4)
        s = 1.0
        if rng.random() < 0.3:
            chain = str(rng.choice(["cumulative", "delta"]))
            args += [f"--{chain}", *(["--body"] if body else [])]
        else:
            wrappers = rng.choice(["before", "after", "both"])
            if wrappers in ("before", "both"):
                before = random_poses(rng, 1)[0]
                args += ["--before", literal(before)]
            if wrappers in ("after", "both"):
                after = random_poses(rng, 1)[0]
                if rng.random() < 0.4:  # a similarity: x ↦ s·R·x + t
                    s = float(rng.uniform(0.2, 8))
                    after[:3, :3] *= s
                args += ["--after", literal(after)]
        expected = []
        for x in compose_reference(poses, before, after, s, chain, body):
            x = x.copy()
            x[:3, :3] /= s  # the similarity's scale went into the position alone
            expected.append(reframe_and_scale(x, axes, scale))
        assert_poses(output_poses(run(*args, input=rows_text(poses))), expected, " ".join(args))


@pytest.mark.parametrize("body", [False, True])
def test_compose_arguments_chain_whole_poses(body):
    """compose A B C is C·B·A about world axes, A·B·C with --body: whole
    poses, then the axes change and the scale."""
    rng = np.random.default_rng(18 + body)
    for n, axes in itertools.product((2, 3), (None, ("RDF/RDF", "RFU/RUB"), ("RUF", "FLU"))):
        poses = random_poses(rng, n)
        result = run("compose", *map(literal, poses), "--to", "pose", "--precision", "exact",
                     *(["--body"] if body else []), *axes_args(axes, 2.0))
        product = np.eye(4)
        for m in poses:
            product = product @ m if body else m @ product
        assert_poses(output_poses_headless(result), [reframe_and_scale(product, axes, 2.0)], f"{n} {axes}")


def output_poses_headless(result) -> list[np.ndarray]:
    assert result.exit_code == 0, result.output
    m = np.eye(4)
    m[:3, :] = numbers(result.stdout)[0].reshape(3, 4)
    return [m]


def test_convert_arguments_inverse_before_axes():
    """The issue's COLMAP → nerfstudio case in one command: world-to-camera
    inverted first, then RDF/RDF → RFU/RUB, equal to doing the two as a pipe."""
    rng = np.random.default_rng(19)
    m = random_poses(rng, 1)[0]
    result = run("convert", literal(m), "--inverse", "--in-axes", "RDF/RDF", "--out-axes", "RFU/RUB", "--to", "pose",
                 "--precision", "exact")
    assert_poses(output_poses_headless(result), [reframe_and_scale(np.linalg.inv(m), ("RDF/RDF", "RFU/RUB"), 1.0)],
                 "inverse then axes")


def test_explain_prints_the_steps_in_order():
    result = run("compose", "--after", "m:1,0,0,1,0,1,0,2,0,0,1,3,0,0,0,1", "--in-axes", "RDF", "--out-axes", "FLU",
                 "--scale", "2", "--explain", input="tx,ty,tz,qw,qx,qy,qz\n0,0,0,1,0,0,0\n")
    assert result.exit_code == 0
    assert "steps: read → after m:1,0,0,1,0,1,0,2,0,0,1,3,0,0,0,1 → axes RDF→FLU → scale 2 → write quat" in \
        result.stderr
    args = run("convert", "aa:0,0,1,90", "--inverse", "--in-axes", "RDF/RDF", "--out-axes", "RFU/RUB", "--explain")
    assert args.exit_code == 0 and args.stdout == ""
    assert "steps: read → inverse → axes RDF→RFU/RUB → write quat" in args.stderr


def test_rotate_follows_the_same_order():
    """rotate POSE POINT…: the point moved by the pose (or its inverse, or
    its rotation alone) about the pivot, in the input's axes; then the
    result re-expressed in the output's world axes and scaled."""
    rng = np.random.default_rng(20)
    for _ in range(COMBINATIONS):
        m = random_poses(rng, 3)[int(rng.integers(3))]
        points = rng.uniform(-4, 4, (3, 3))
        inverse, rotation_only = bool(rng.random() < 0.5), bool(rng.random() < 0.3)
        pivot = rng.uniform(-2, 2, 3) if rng.random() < 0.3 else np.zeros(3)
        axes = random_axes(rng)
        scale = 1.0 if rng.random() < 0.4 else float(rng.uniform(0.1, 3))
        args = ["rotate", literal(m), *(",".join(repr(float(v)) for v in p) for p in points), "--precision", "exact",
                *(["--inverse"] if inverse else []), *(["--rotation-only"] if rotation_only else []),
                *(["--about", ",".join(repr(float(v)) for v in pivot)] if pivot.any() else []),
                *axes_args(axes, scale)]
        x = m.copy()
        if rotation_only:
            x[:3, 3] = 0
        if inverse:
            x = np.linalg.inv(x)
        moved = (x[:3, :3] @ (points - pivot).T).T + x[:3, 3] + pivot
        if axes is not None:
            moved = moved @ change(split(axes[0])[0], split(axes[1])[0])[:3, :3].T
        result = run(*args)
        assert result.exit_code == 0, result.output
        np.testing.assert_allclose(numbers(result.stdout), moved * scale, atol=1e-9, err_msg=" ".join(args))


def test_compose_files_inside_the_fixed_poses_against_4x4():
    """--before-file/--after-file (SPEC §17), row by row: T = A·A_FILE·P·B_FILE·B,
    then the axes change and the scale, as for fixed poses."""
    rng = np.random.default_rng(19)
    for trial in range(60):
        n = 4
        poses = random_poses(rng, n)
        before_file, after_file = random_poses(rng, n), random_poses(rng, n)
        axes = random_axes(rng)
        scale = 1.0 if rng.random() < 0.4 else float(rng.uniform(0.1, 3))
        sides = rng.choice(["before", "after", "both"])
        before = after = np.eye(4)
        args = ["compose", "--to", "pose", "--precision", "exact", *axes_args(axes, scale)]
        files = {}
        if sides in ("before", "both"):
            files["before"] = before_file
        if sides in ("after", "both"):
            files["after"] = after_file
        if rng.random() < 0.5:
            before = random_poses(rng, 1)[0]
            args += ["--before", literal(before)]
        if rng.random() < 0.5:
            after = random_poses(rng, 1)[0]
            args += ["--after", literal(after)]
        import tempfile
        with tempfile.TemporaryDirectory() as tmp:
            for side, file_poses in files.items():
                path = f"{tmp}/{side}.csv"
                with open(path, "w") as f:
                    f.write(rows_text(file_poses))
                args += [f"--{side}-file", path]
            result = run(*args, input=rows_text(poses))
        expected = []
        for k, m in enumerate(poses):
            a_file = files["after"][k] if "after" in files else np.eye(4)
            b_file = files["before"][k] if "before" in files else np.eye(4)
            expected.append(reframe_and_scale(after @ a_file @ m @ b_file @ before, axes, scale))
        assert_poses(output_poses(result), expected, " ".join(args))
