"""Camera and XR presets (SPEC §18, issue 30 item 5): a camera preset names
the camera's axes only, the world being the other side's; OpenXR's and
WebXR's time columns are ns and ms. Expected numbers come from the
ecosystems' own conversions, written out here."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from quatcli.core.frames import PRESETS, preset
from tests.cli_helpers import named, run


def ok(*args, input=None):
    result = run(*args, "--precision", "exact", input=input)
    assert result.exit_code == 0, result.output
    return result


def poses_csv(quats_wxyz, positions) -> str:
    rows = np.column_stack([quats_wxyz, positions])
    return "qw,qx,qy,qz,tx,ty,tz\n" + "".join(",".join(repr(float(v)) for v in r) + "\n" for r in rows)


def camera_poses(seed, n=200):
    rng = np.random.default_rng(seed)
    r = Rotation.random(n, random_state=seed)
    return r, rng.normal(size=(n, 3))


def test_opencv_camera_to_nerf_flips_the_cameras_y_and_z_only():
    """nerfstudio's colmap dataparser (as instant-ngp's colmap2nerf): "Convert
    from COLMAP's camera coordinate system (OpenCV) to ours (OpenGL)":
    c2w[0:3, 1:3] *= -1. The world and the camera centre stay as they are."""
    r, t = camera_poses(1)
    result = ok("convert", "--in-convention", "opencv", "--out-convention", "nerf", "--to", "pose",
                input=poses_csv(r.as_quat(scalar_first=True), t))
    got = named(result.stdout, "r11,r12,r13,tx,r21,r22,r23,ty,r31,r32,r33,tz")
    c2w = np.concatenate([r.as_matrix(), t[:, :, None]], axis=2)
    c2w[:, 0:3, 1:3] *= -1
    np.testing.assert_allclose(got, c2w.reshape(-1, 12), atol=1e-12)


def test_opencv_camera_to_ros_is_the_optical_frames_static_transform():
    """REP 103: a camera's *_optical frame (z forward, x right, y down) sits
    at rpy(−π/2, 0, −π/2) in its body frame (x forward, y left, z up); under
    ros the world stays ENU, so R_world_body = R_world_optical · R_body_opticalᵀ."""
    r, t = camera_poses(2)
    optical_in_body = Rotation.from_euler("xyz", [-np.pi / 2, 0, -np.pi / 2])
    result = ok("convert", "--in-convention", "opencv", "--out-convention", "ros", "--to", "pose",
                input=poses_csv(r.as_quat(scalar_first=True), t))
    got = named(result.stdout, "r11,r12,r13,tx,r21,r22,r23,ty,r31,r32,r33,tz").reshape(-1, 3, 4)
    np.testing.assert_allclose(got[:, :, :3], (r * optical_in_body.inv()).as_matrix(), atol=1e-12)
    np.testing.assert_allclose(got[:, :, 3], t, atol=1e-12)  # the world is ENU on both sides


def test_pytorch3d_camera_to_opencv_flips_x_and_y():
    """PyTorch3D's camera is +X left, +Y up, +Z in (LUF); OpenCV's RDF:
    pytorch3d's camera_conversions negate the first two axes."""
    r, t = camera_poses(3)
    result = ok("convert", "--in-convention", "pytorch3d", "--out-convention", "opencv", "--to", "pose",
                input=poses_csv(r.as_quat(scalar_first=True), t))
    got = named(result.stdout, "r11,r12,r13,tx,r21,r22,r23,ty,r31,r32,r33,tz").reshape(-1, 3, 4)
    np.testing.assert_allclose(got[:, :, :3], r.as_matrix() @ np.diag([-1.0, -1.0, 1.0]), atol=1e-12)


@pytest.mark.parametrize("camera", ["nerf", "opengl-camera", "blender-camera"])
def test_the_rub_cameras_are_one_camera(camera):
    r, t = camera_poses(4, 20)
    text = poses_csv(r.as_quat(scalar_first=True), t)
    a = ok("convert", "--in-convention", "opencv", "--out-convention", camera, "--to", "pose", input=text)
    b = ok("convert", "--in-convention", "opencv", "--out-convention", "nerf", "--to", "pose", input=text)
    assert a.stdout == b.stdout


def shown(*args):
    result = run(*args)
    assert result.exit_code == 0, result.output
    return result


def test_each_new_preset_is_listed_with_its_sources():
    listing = shown("conventions").stdout.splitlines()
    names = [line.split(",")[0] for line in listing[1:]]
    for name in ("openxr", "webxr", "opencv", "opengl-camera", "nerf", "blender-camera", "pytorch3d"):
        assert name in names
        text = shown("conventions", name).stdout
        assert "sources:" in text and preset(name).axes in text
    assert "the camera's" in shown("conventions", "pytorch3d").stdout
    assert "XrTime" in shown("conventions", "openxr").stdout and "in ns" in shown("conventions", "openxr").stdout
    assert all(p.sources for p in PRESETS)


def xr_log(start, step, n, unit_scale):
    """A head pose log: time, x,y,z,w turning about +Y at 30°/s (OpenXR's up)."""
    t = start + np.arange(n) * step
    seconds = (t - start) * unit_scale
    q = Rotation.from_rotvec(np.radians(30) * seconds[:, None] * [0, 1, 0]).as_quat()
    return t, q


def test_openxr_time_is_xrtime_nanoseconds():
    # 12 s at 60 Hz on a runtime clock 10 days after boot: ns stamps whose size alone says µs.
    start, step = 864_000_000_000_000, 16_666_667
    t, q = xr_log(start, step, 721, 1e-9)
    text = "time,x,y,z,w\n" + "".join(f"{ti}," + ",".join(repr(float(v)) for v in qi) + "\n" for ti, qi in zip(t, q))
    out = ok("slerp", "--convention", "openxr", "--fps", "10", input=text)
    rows = out.stdout.strip().splitlines()[1:]
    span_s = (t[-1] - t[0]) * 1e-9
    assert len(rows) == int(np.floor(span_s * 10 + 1e-9)) + 1  # 121 samples, not 120,001
    stamps = np.array([int(r.split(",")[0]) for r in rows])
    np.testing.assert_array_equal(np.diff(stamps), 100_000_000)  # 0.1 s in ns, exact integers
    # Without the preset the size would say µs (1997 as a Unix time): refused, asking for --time-unit.
    refused = run("slerp", "--fps", "10", input=text)
    assert refused.exit_code == 2 and "--time-unit" in refused.output and "1997" in refused.output
    said = ok("slerp", "--fps", "10", "--time-unit", "ns", "--scalar-last", input=text)
    assert len(said.stdout.strip().splitlines()) - 1 == len(rows)


def test_webxr_time_is_milliseconds():
    # requestAnimationFrame's DOMHighResTimeStamp: ms since the page loaded, with decimals.
    t = 1523.25 + np.arange(121) * (1000 / 60)
    q = Rotation.from_rotvec(np.radians(30) * ((t - t[0]) / 1000)[:, None] * [0, 1, 0]).as_quat()
    text = "time,x,y,z,w\n" + "".join(f"{float(ti)!r}," + ",".join(repr(float(v)) for v in qi) + "\n" for ti, qi in zip(t, q))
    out = ok("slerp", "--convention", "webxr", "--fps", "10", input=text)
    rows = out.stdout.strip().splitlines()[1:]
    assert len(rows) == 21  # 2 s at 10 Hz
    got = np.array([[float(v) for v in r.split(",")] for r in rows])
    angle = np.degrees(Rotation.from_quat(got[:, 1:5]).magnitude())
    np.testing.assert_allclose(angle, 30 * (got[:, 0] - t[0]) / 1000, atol=1e-9)
