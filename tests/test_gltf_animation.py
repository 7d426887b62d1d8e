"""glTF 2.0 animations through ``slerp --in-format gltf FILE --fps F`` (SPEC
§18): every channel sampled by its sampler's interpolation, checked against
glTF 2.0 Appendix C's formulas written out here again in numpy (the spec's
slerp with its shortest-path flip, the cubic Hermite with tangents scaled by
the key interval), accessors in float and in normalized integers (glTF 2.0
§3.11, as KHR_mesh_quantization uses them), buffers as data: URIs, files next
to the .gltf and a .glb's BIN chunk (written by pygltflib where installed)."""

import base64
import csv
import json
import struct

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tests.cli_helpers import run


class Builder:
    """A glTF document with its numbers in one buffer, as exporters write it."""

    def __init__(self, nodes):
        self.doc = {"asset": {"version": "2.0", "generator": "quatcli tests"}, "scene": 0,
                    "scenes": [{"nodes": list(range(len(nodes)))}], "nodes": nodes,
                    "accessors": [], "bufferViews": [], "animations": []}
        self.data = b""

    def accessor(self, values, ctype=5126, normalized=False):
        values = np.asarray(values)
        width = 1 if values.ndim == 1 else values.shape[1]
        raw = values.astype({5126: "<f4", 5120: "<i1", 5121: "<u1", 5122: "<i2", 5123: "<u2"}[ctype]).tobytes()
        self.data += b"\0" * (-len(self.data) % 4)
        self.doc["bufferViews"].append({"buffer": 0, "byteOffset": len(self.data), "byteLength": len(raw)})
        self.data += raw
        acc = {"bufferView": len(self.doc["bufferViews"]) - 1, "componentType": ctype, "count": len(values),
               "type": {1: "SCALAR", 3: "VEC3", 4: "VEC4"}[width]}
        if normalized:
            acc["normalized"] = True
        self.doc["accessors"].append(acc)
        return len(self.doc["accessors"]) - 1

    def animation(self, name, channels):
        """channels: (node, path, interpolation, times, values[, ctype, normalized])."""
        anim = {"name": name, "samplers": [], "channels": []}
        for node, path, interp, times, values, *kind in channels:
            anim["samplers"].append({"input": self.accessor(times), "output": self.accessor(values, *kind),
                                     "interpolation": interp})
            anim["channels"].append({"sampler": len(anim["samplers"]) - 1, "target": {"node": node, "path": path}})
        self.doc["animations"].append(anim)

    def gltf(self, uri=None):
        doc = json.loads(json.dumps(self.doc))
        doc["buffers"] = [{"byteLength": len(self.data),
                           "uri": uri or "data:application/octet-stream;base64," + base64.b64encode(self.data).decode()}]
        return json.dumps(doc, indent=2)

    def glb(self):
        doc = json.loads(json.dumps(self.doc))
        doc["buffers"] = [{"byteLength": len(self.data)}]
        text = json.dumps(doc).encode()
        text += b" " * (-len(text) % 4)
        binary = self.data + b"\0" * (-len(self.data) % 4)
        body = struct.pack("<I4s", len(text), b"JSON") + text + struct.pack("<I4s", len(binary), b"BIN\0") + binary
        return struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body


# glTF 2.0 Appendix C, written out again: the sampler at time t.
def appendix_c(times, values, interp, t, rotation):
    times = np.asarray(times, dtype=np.float32).astype(float)  # the file holds float32 key times
    keys = values[1::3] if interp == "CUBICSPLINE" else values
    if t <= times[0]:
        return keys[0]
    if t >= times[-1]:
        return keys[-1]
    k = np.searchsorted(times, t, side="right") - 1
    td = times[k + 1] - times[k]
    u = (t - times[k]) / td
    v0, v1 = keys[k], keys[k + 1]
    if interp == "STEP":
        return v0
    if interp == "LINEAR":
        if not rotation:
            return (1 - u) * v0 + u * v1
        d = np.dot(v0, v1)
        s = np.sign(d) if d != 0 else 1.0
        a = np.arccos(abs(d))
        if a < 1e-12:
            return v0
        return np.sin(a * (1 - u)) / np.sin(a) * v0 + s * np.sin(a * u) / np.sin(a) * v1
    b0, a1 = values[3 * k + 2], values[3 * (k + 1)]
    p = ((2 * u**3 - 3 * u**2 + 1) * v0 + td * (u**3 - 2 * u**2 + u) * b0 + (-2 * u**3 + 3 * u**2) * v1
         + td * (u**3 - u**2) * a1)
    return p / np.linalg.norm(p) if rotation else p


def rows(text):
    return list(csv.DictReader(text.splitlines()))


def f32(a):
    return np.asarray(a, dtype=np.float32).astype(float)


def quat_of(row):
    return np.array([float(row[k]) for k in ("qx", "qy", "qz", "qw")])


def same_rotation(a, b, tol=1e-6):
    return abs(abs(np.dot(a / np.linalg.norm(a), b / np.linalg.norm(b))) - 1) < tol


RNG = np.random.default_rng(30)
TIMES = [0.0, 0.4, 1.1, 1.5, 2.0]
QUATS = Rotation.random(5, random_state=30).as_quat()
QUATS[2] *= -1  # a key in the other hemisphere: Appendix C's slerp takes the short way regardless
TANGENTS = RNG.normal(size=(15, 4))
TANGENTS[1::3] = QUATS
MOVES = RNG.normal(size=(5, 3))
MOVE_SPLINE = RNG.normal(size=(15, 3))
SCALES = 1 + RNG.random((5, 3))


def interpolation_scene():
    b = Builder([{"name": "linear", "translation": [1, 2, 3], "scale": [2, 2, 2]},
                 {"name": "step", "rotation": [0, 0, 0.6, 0.8]},
                 {"name": "spline, cubic"},
                 {"name": "still", "translation": [9, 9, 9]}])
    b.animation("All", [(0, "rotation", "LINEAR", TIMES, QUATS),
                        (1, "translation", "STEP", TIMES, MOVES),
                        (1, "scale", "LINEAR", TIMES[:3], SCALES[:3]),  # ends before the others: then held
                        (2, "rotation", "CUBICSPLINE", TIMES, TANGENTS),
                        (2, "translation", "CUBICSPLINE", TIMES, MOVE_SPLINE)])
    return b


def check_against_appendix_c(got, fps=10):
    grid = np.arange(21) / fps
    assert [float(r["time"]) for r in got] == pytest.approx(np.repeat(grid, 3), abs=1e-12)
    assert [r["node"] for r in got[:3]] == ["linear", "step", "spline, cubic"]  # the animated nodes only
    for i, t in enumerate(grid):
        lin, step, spline = got[3 * i:3 * i + 3]
        assert same_rotation(quat_of(lin), appendix_c(TIMES, f32(QUATS), "LINEAR", t, True))
        # Untargeted properties: the node's own values.
        assert [float(lin[k]) for k in ("tx", "ty", "tz", "sx", "sy", "sz")] == [1, 2, 3, 2, 2, 2]
        np.testing.assert_allclose([float(step[k]) for k in ("tx", "ty", "tz")],
                                   appendix_c(TIMES, f32(MOVES), "STEP", t, False), atol=1e-7)
        np.testing.assert_allclose([float(step[k]) for k in ("sx", "sy", "sz")],
                                   appendix_c(TIMES[:3], f32(SCALES[:3]), "LINEAR", t, False), atol=1e-7)
        assert same_rotation(quat_of(step), np.array([0, 0, 0.6, 0.8]))
        assert same_rotation(quat_of(spline), appendix_c(TIMES, f32(TANGENTS), "CUBICSPLINE", t, True))
        np.testing.assert_allclose([float(spline[k]) for k in ("tx", "ty", "tz")],
                                   appendix_c(TIMES, f32(MOVE_SPLINE), "CUBICSPLINE", t, False), atol=1e-7)


def test_each_channel_is_sampled_by_its_own_samplers_interpolation(tmp_path):
    path = tmp_path / "interpolation.gltf"
    path.write_text(interpolation_scene().gltf())
    out = run("slerp", "--in-format", "gltf", str(path), "--fps", "10", "--convention", "gltf", "--precision", "exact")
    assert out.exit_code == 0, out.stderr
    assert out.stdout.splitlines()[0] == "time,node,tx,ty,tz,qx,qy,qz,qw,sx,sy,sz"
    check_against_appendix_c(rows(out.stdout))


def test_cubicspline_is_not_linear_and_step_holds_until_the_next_key(tmp_path):
    # A guard on the oracle itself: the three interpolations differ between keys.
    t = 0.2
    assert not same_rotation(appendix_c(TIMES, QUATS, "LINEAR", t, True),
                             appendix_c(TIMES, TANGENTS, "CUBICSPLINE", t, True), 1e-6)
    np.testing.assert_array_equal(appendix_c(TIMES, MOVES, "STEP", 0.39, False), MOVES[0])


def test_an_external_bin_next_to_the_gltf_and_a_glb_read_the_same(tmp_path):
    b = interpolation_scene()
    (tmp_path / "scene data.bin").write_bytes(b.data)
    (tmp_path / "external.gltf").write_text(b.gltf(uri="scene%20data.bin"))
    (tmp_path / "packed.glb").write_bytes(b.glb())
    for name in ("external.gltf", "packed.glb"):
        out = run("slerp", "--in-format", "gltf", str(tmp_path / name), "--fps", "10", "--convention", "gltf",
                  "--precision", "exact")
        assert out.exit_code == 0, (name, out.stderr)
        check_against_appendix_c(rows(out.stdout))
    # On stdin the file next to it cannot be found: an error naming it.
    out = run("slerp", "--in-format", "gltf", "--fps", "10", input=(tmp_path / "external.gltf").read_bytes())
    assert out.exit_code == 1 and "scene%20data.bin" in out.stderr and "Traceback" not in out.stderr


def test_a_glb_written_by_pygltflib(tmp_path):
    pygltflib = pytest.importorskip("pygltflib")
    (tmp_path / "in.gltf").write_text(interpolation_scene().gltf())
    doc = pygltflib.GLTF2().load(str(tmp_path / "in.gltf"))
    doc.convert_buffers(pygltflib.BufferFormat.BINARYBLOB)
    doc.save_binary(str(tmp_path / "out.glb"))
    assert (tmp_path / "out.glb").read_bytes()[:4] == b"glTF"
    out = run("slerp", "--in-format", "gltf", str(tmp_path / "out.glb"), "--fps", "10", "--convention", "gltf",
              "--precision", "exact")
    assert out.exit_code == 0, out.stderr
    check_against_appendix_c(rows(out.stdout))


@pytest.mark.parametrize("ctype,top", [(5122, 32767), (5120, 127)])
def test_normalized_integer_rotations_decode_per_the_spec(tmp_path, ctype, top):
    """KHR_mesh_quantization-style keys: signed normalized, c/(2ⁿ⁻¹−1), −1 at the bottom."""
    q = Rotation.random(3, random_state=31).as_quat()
    codes = np.round(q * top).astype(int)
    codes[0, np.argmin(codes[0])] = -top - 1  # the one code below −1·top: read as −1
    b = Builder([{"name": "q"}])
    b.animation("quantized", [(0, "rotation", "LINEAR", [0, 1, 2], codes, ctype, True)])
    path = tmp_path / "q.gltf"
    path.write_text(b.gltf())
    out = run("slerp", "--in-format", "gltf", str(path), "--fps", "4", "--convention", "gltf", "--precision", "exact")
    assert out.exit_code == 0, out.stderr
    keys = np.maximum(codes / top, -1.0)
    keys /= np.linalg.norm(keys, axis=1, keepdims=True)  # unit only to within the quantization: made unit
    for r in rows(out.stdout):
        want = appendix_c([0, 1, 2], keys, "LINEAR", float(r["time"]), True)
        assert same_rotation(quat_of(r), want, 1e-12)
    # Component by component at the first key: the bottom code clamped to −1 before the key is made unit.
    first = quat_of(rows(out.stdout)[0])
    np.testing.assert_allclose(first * np.sign(first @ keys[0]), keys[0], atol=1e-12)


def test_unsigned_normalized_translation(tmp_path):
    b = Builder([{"name": "n"}])
    b.animation("moves", [(0, "translation", "LINEAR", [0, 1], [[0, 255, 51], [255, 0, 102]], 5121, True)])
    path = tmp_path / "u.gltf"
    path.write_text(b.gltf())
    out = run("slerp", "--in-format", "gltf", str(path), "--fps", "2", "--precision", "exact")
    assert out.exit_code == 0, out.stderr
    got = [[float(r[k]) for k in ("tx", "ty", "tz")] for r in rows(out.stdout)]
    np.testing.assert_allclose(got, [[0, 1, 0.2], [0.5, 0.5, 0.3], [1, 0, 0.4]], atol=1e-15)


def test_several_animations_need_a_name(tmp_path):
    b = Builder([{"name": "a"}, {"name": "b"}])
    b.animation("Walk", [(0, "translation", "LINEAR", [0, 1], [[0, 0, 0], [1, 0, 0]])])
    b.animation("Run", [(1, "translation", "STEP", [0, 2], [[0, 0, 0], [1, 0, 0]])])
    path = tmp_path / "two.gltf"
    path.write_text(b.gltf())
    out = run("slerp", "--in-format", "gltf", str(path), "--fps", "1")
    assert out.exit_code == 1 and "--animation" in out.stderr and "Walk" in out.stderr and "Run" in out.stderr
    for choice in ("Run", "1"):
        out = run("slerp", "--in-format", "gltf", str(path), "--fps", "1", "--animation", choice)
        assert out.exit_code == 0, out.stderr
        got = rows(out.stdout)
        assert [(r["time"], r["node"], r["tx"]) for r in got] == [("0", "b", "0"), ("1", "b", "0"), ("2", "b", "1")]
    out = run("slerp", "--in-format", "gltf", str(path), "--fps", "1", "--animation", "Jump")
    assert out.exit_code == 1 and "Jump" in out.stderr and "Walk" in out.stderr
    out = run("slerp", "--in-format", "gltf", str(path), "--at", "0.5", "--animation", "Run")
    assert out.exit_code == 2 and "--fps" in out.stderr


def test_world_poses_compose_the_parent_chain(tmp_path):
    R = Rotation.random(3, random_state=32)
    nodes = [{"name": "root", "children": [1], "translation": [1, 0, 0], "rotation": R[0].as_quat().tolist(),
              "scale": [2, 2, 2]},
             {"name": "arm", "children": [2], "translation": [0, 1, 0], "rotation": R[1].as_quat().tolist()},
             {"name": "hand", "translation": [0, 0, 1], "rotation": R[2].as_quat().tolist(), "scale": [1, 1, 3]}]
    path = tmp_path / "chain.gltf"
    path.write_text(Builder(nodes).gltf())

    def trs(n):
        M = np.eye(4)
        M[:3, :3] = Rotation.from_quat(n.get("rotation", [0, 0, 0, 1])).as_matrix() @ np.diag(n.get("scale", [1] * 3))
        M[:3, 3] = n.get("translation", [0, 0, 0])
        return M

    want = [trs(nodes[0]), trs(nodes[0]) @ trs(nodes[1]), trs(nodes[0]) @ trs(nodes[1]) @ trs(nodes[2])]
    out = run("convert", "--in-format", "gltf", "--world", str(path), "--to", "quat", "--precision", "exact")
    assert out.exit_code == 0, out.stderr
    for r, W in zip(rows(out.stdout), want):
        M = np.eye(4)
        q = [float(r[k]) for k in ("qx", "qy", "qz", "qw")]
        M[:3, :3] = Rotation.from_quat(q).as_matrix() @ np.diag([float(r[k]) for k in ("sx", "sy", "sz")])
        M[:3, 3] = [float(r[k]) for k in ("tx", "ty", "tz")]
        np.testing.assert_allclose(M, W, atol=1e-12)
    # Without --world, the local values; --world without a glTF is bad usage.
    local = rows(run("convert", "--in-format", "gltf", str(path)).stdout)
    assert [float(local[2][k]) for k in ("tx", "ty", "tz")] == [0, 0, 1]
    assert run("convert", "--world", str(path)).exit_code == 2


def test_a_glb_of_nodes_converts(tmp_path):
    b = Builder([{"name": "n", "translation": [1, 2, 3]}])
    (tmp_path / "n.glb").write_bytes(b.glb())
    out = run("convert", "--in-format", "gltf", str(tmp_path / "n.glb"))
    assert out.exit_code == 0, out.stderr
    assert [(r["node"], r["tx"], r["ty"], r["tz"]) for r in rows(out.stdout)] == [("n", "1.0", "2.0", "3.0")]
    out = run("convert", str(tmp_path / "n.glb"))  # found by its magic
    assert out.exit_code == 0 and out.stdout.startswith("node,"), out.stderr


# Khronos glTF-Sample-Models 2.0/BoxAnimated/glTF-Embedded/BoxAnimated.gltf (© Cesium, CC BY 4.0,
# written by COLLADA2GLTF): its two animations' accessors and buffer views as the file has them, and
# the bytes they read from its base64 buffer (bytes 0–80 and 7760–7784); the mesh bytes left out.
BOX_KEYS = "AAAAgAAAAIAAAACAAACAvwAAgD8AAAAAAAAAABJ1RS4AAAAAAAAAAAAAAAAAAAAArkchQAAAAAAAAAAArkchQAAAAAAAAAAAAAAAAAAAAAAAAAAA"
BOX_TIMES = "AACgPwAAIEAAAAAAAACgPwAAIEBHVW1A"


def box_animated():
    data = bytearray(9308)
    data[0:80] = base64.b64decode(BOX_KEYS)[:80]
    data[7760:7784] = base64.b64decode(BOX_TIMES)
    acc = [{"bufferView": 2, "byteOffset": 0, "componentType": 5126, "count": 2, "type": "SCALAR"},
           {"bufferView": 3, "byteOffset": 0, "componentType": 5126, "count": 2, "type": "VEC4"},
           {"bufferView": 2, "byteOffset": 8, "componentType": 5126, "count": 4, "type": "SCALAR"},
           {"bufferView": 4, "byteOffset": 0, "componentType": 5126, "count": 4, "type": "VEC3"}]
    return {"asset": {"generator": "COLLADA2GLTF", "version": "2.0"}, "scene": 0, "scenes": [{"nodes": [3, 0]}],
            "nodes": [{"children": [1], "rotation": [-0.0, -0.0, -0.0, -1.0]}, {"children": [2]},
                      {"mesh": 0, "rotation": [-0.0, -0.0, -0.0, -1.0]}, {"mesh": 1}],
            "animations": [{"channels": [{"sampler": 0, "target": {"node": 2, "path": "rotation"}}],
                            "samplers": [{"input": 0, "interpolation": "LINEAR", "output": 1}]},
                           {"channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}}],
                            "samplers": [{"input": 2, "interpolation": "LINEAR", "output": 3}]}],
            "accessors": acc,
            "bufferViews": [{"buffer": 0, "byteOffset": 7784, "byteLength": 1524},
                            {"buffer": 0, "byteOffset": 80, "byteLength": 7680, "byteStride": 12},
                            {"buffer": 0, "byteOffset": 7760, "byteLength": 24},
                            {"buffer": 0, "byteOffset": 0, "byteLength": 32},
                            {"buffer": 0, "byteOffset": 32, "byteLength": 48}],
            "buffers": [{"byteLength": 9308,
                         "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(data)).decode()}]}


def test_box_animated_as_khronos_ships_it(tmp_path):
    path = tmp_path / "BoxAnimated.gltf"
    path.write_text(json.dumps(box_animated(), indent=4))
    # Animation 0: the inner box (node 2, unnamed: its index) turns from −identity to 180° about x
    # between 1.25 s and 2.5 s, held at its first key before; the keys' dot is −4.5e-11, so
    # Appendix C's shortest path flips the second: +90° about x halfway, at 1.875 s.
    out = run("slerp", "--in-format", "gltf", str(path), "--fps", "8", "--animation", "0", "--to", "axis-angle",
              "--precision", "exact")
    assert out.exit_code == 0, out.stderr
    got = {float(r["time"]): r for r in rows(out.stdout)}
    assert sorted(got) == [k / 8 for k in range(21)] and {r["node"] for r in got.values()} == {"2"}
    for t in (0, 0.5, 1.25):
        assert float(got[t]["angle"]) == pytest.approx(0, abs=1e-6)
    half = got[1.875]
    assert [float(half[k]) for k in ("ax", "ay", "az", "angle")] == pytest.approx([1, 0, 0, 90], abs=1e-6)
    assert float(got[2.5]["angle"]) == pytest.approx(180, abs=1e-6)
    # Animation 1: the outer node 0 rises to 2.52 at 1.25 s, stays, and is back at 0 at 3.708 s (the
    # grid's last sample, 3.625 s, is before the last key: the grid stops at the animation's end).
    out = run("slerp", "--in-format", "gltf", str(path), "--fps", "8", "--animation", "1", "--precision", "exact")
    assert out.exit_code == 0, out.stderr
    got = {float(r["time"]): float(r["ty"]) for r in rows(out.stdout)}
    assert max(got) == 3.625
    t1, t2, t3 = 1.25, 2.5, float(np.float32(3.708329916000366))
    lift = np.float32(2.52).item()
    for t, y in got.items():
        want = lift * t / t1 if t < t1 else lift if t <= t2 else lift * (t3 - t) / (t3 - t2)
        assert y == pytest.approx(want, abs=1e-6), t


def test_a_gltf_is_found_without_in_format(tmp_path):
    b = interpolation_scene()
    (tmp_path / "scene.gltf").write_text(b.gltf())
    (tmp_path / "scene.glb").write_bytes(b.glb())
    for path in ("scene.gltf", "scene.glb"):
        out = run("slerp", str(tmp_path / path), "--fps", "10", "--convention", "gltf", "--precision", "exact")
        assert out.exit_code == 0, (path, out.stderr)
        check_against_appendix_c(rows(out.stdout))


@pytest.mark.parametrize("doc,command,says", [
    ({"nodes": [{"translation": [1, 2]}]}, "convert", "translation is 3 numbers"),
    ({"nodes": [5]}, "convert", "does not hold what it names"),
    ({"nodes": [{}]}, "slerp", "no animations"),
    ({"nodes": [{}], "animations": [{"samplers": [{"input": 0, "output": 1}],
                                     "channels": [{"sampler": 0, "target": {"node": 0, "path": "rotation"}}]}]},
     "slerp", "accessor 0"),
    ({"nodes": [{}], "accessors": [{"bufferView": 0, "componentType": 5126, "count": 9, "type": "SCALAR"}],
      "bufferViews": [{"buffer": 0, "byteLength": 8}], "buffers": [{"byteLength": 8, "uri": "data:,AAAAAAAAAAA="}],
      "animations": [{"samplers": [{"input": 0, "output": 0}],
                      "channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}}]}]},
     "slerp", "past its buffer view"),
])
def test_a_document_that_does_not_hold_what_it_names_is_an_error(tmp_path, doc, command, says):
    path = tmp_path / "bad.gltf"
    path.write_text(json.dumps({"asset": {"version": "2.0"}, **doc}))
    args = ["slerp", "--in-format", "gltf", str(path), "--fps", "1"] if command == "slerp" else \
        ["convert", "--in-format", "gltf", str(path)]
    out = run(*args)
    assert out.exit_code == 1 and says in out.stderr and "Traceback" not in out.stderr, out.stderr


def test_an_axes_change_is_not_silently_skipped(tmp_path):
    (tmp_path / "scene.gltf").write_text(interpolation_scene().gltf())
    out = run("slerp", str(tmp_path / "scene.gltf"), "--fps", "10", "--in-convention", "gltf",
              "--out-convention", "unity")
    assert out.exit_code == 2 and "quatcli convert" in out.stderr
