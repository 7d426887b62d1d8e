"""JSON documents as their tools write them (SPEC §18, issue 30 item 2): a
pretty-printed transforms.json is read whole, its nested ``transform_matrix``
is a 4×4 by its shape (never four quaternions), and JSON in is JSON out in
the input's shape. Rotations checked against scipy's Rotation.from_matrix."""

import io
import json

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from quatcli.io.reader import open_reader
from tests.cli_helpers import named, ok, run
from tests.rotations import assert_same_rotation


def poses(n, seed):
    rng = np.random.default_rng(seed)
    R = Rotation.random(n, random_state=seed).as_matrix()
    T = np.tile(np.eye(4), (n, 1, 1))
    T[:, :3, :3], T[:, :3, 3] = R, rng.normal(size=(n, 3))
    return T


def transforms_json(T, indent=2):
    """A NeRF transforms.json as instant-ngp's colmap2nerf.py writes it
    (json.dump with indent 2; the camera's intrinsics beside the frames)."""
    doc = {"camera_angle_x": 0.6911112070083618, "aabb_scale": 16,
           "frames": [{"file_path": f"./images/{i:04d}.jpg", "sharpness": 30.5 + i,
                       "transform_matrix": T[i].tolist()} for i in range(len(T))],
           "w": 800}
    return doc, json.dumps(doc, indent=indent)


@pytest.mark.parametrize("indent", [2, 4, None])
def test_a_transforms_json_is_read_whole_and_its_matrices_are_matrices(indent):
    T = poses(6, seed=5)
    _, text = transforms_json(T, indent)
    out = ok("convert", "--to", "quat", "--precision", "exact", "--format", "csv", input=text).stdout
    assert out.splitlines()[0].startswith("file_path,sharpness,transform_matrix.qw")
    got = named(out, "transform_matrix.qw,transform_matrix.qx,transform_matrix.qy,transform_matrix.qz")
    assert len(got) == 6  # one row a frame, not one row for the document, nor four a matrix
    assert_same_rotation(got, Rotation.from_matrix(T[:, :3, :3]).as_quat(scalar_first=True), atol=1e-12)


def test_a_matrix_on_one_line_is_not_four_quaternions():
    """The issue's case: one line, each row of transform_matrix read as a
    quaternion gave −173.5° where scipy gives 104.3°; by its shape it is a
    pose, and its angle is scipy's."""
    T = poses(1, seed=11)
    line = json.dumps({"file_path": "a.png", "transform_matrix": T[0].tolist()})
    out = ok("convert", "--to", "axis-angle", "--format", "csv", input=line + "\n").stdout
    angle = named(out, "transform_matrix.angle")[0, 0]
    assert angle == pytest.approx(np.degrees(Rotation.from_matrix(T[0, :3, :3]).magnitude()), abs=1e-6)


def test_one_object_is_one_row_and_comes_back_one_object():
    doc = {"name": "head", "orientation": {"x": 0.0, "y": 0.0, "z": 0.6, "w": 0.8}, "meta": {"frame": "map"}}
    out = ok("convert", "--inverse", "--format", "json", input=json.dumps(doc, indent=2)).stdout
    back = json.loads(out)
    assert list(back) == ["name", "orientation", "meta"] and back["meta"] == {"frame": "map"}
    # Its own keys, in its own order (x, y, z, w), the inverse's numbers: the conjugate.
    assert list(back["orientation"]) == ["x", "y", "z", "w"]
    assert [back["orientation"][k] for k in "xyzw"] == pytest.approx([0, 0, -0.6, 0.8])


def test_a_document_comes_back_a_document_with_its_other_keys():
    T = poses(4, seed=6)
    doc, text = transforms_json(T)
    out = ok("convert", "--to", "pose", "--format", "json", "--precision", "exact", input=text).stdout
    back = json.loads(out)
    assert list(back) == list(doc)  # the keys in their places
    assert {k: v for k, v in back.items() if k != "frames"} == {k: v for k, v in doc.items() if k != "frames"}
    assert [f["file_path"] for f in back["frames"]] == [f["file_path"] for f in doc["frames"]]
    got = np.array([f["transform_matrix"] for f in back["frames"]])
    assert got.shape == (4, 4, 4)  # still 4×4, the last row 0, 0, 0, 1
    np.testing.assert_allclose(got, T, atol=1e-15)
    # Read again, it is the same document (its matrices through a quaternion: equal to the last bits).
    again = json.loads(ok("convert", "--to", "pose", "--format", "json", "--precision", "exact", input=out).stdout)
    assert {k: v for k, v in again.items() if k != "frames"} == {k: v for k, v in back.items() if k != "frames"}
    np.testing.assert_allclose(np.array([f["transform_matrix"] for f in again["frames"]]), got, atol=1e-15)


def test_a_rotation_written_into_a_document_is_nested_under_its_matrix_name():
    T = poses(2, seed=8)
    _, text = transforms_json(T)
    back = json.loads(ok("convert", "--to", "quat", "--format", "json", "--precision", "exact", input=text).stdout)
    # quatcli's own key (SPEC §5) beside the pose's position, under the matrix's name.
    q = np.array([f["transform_matrix"]["quat"] for f in back["frames"]])
    assert_same_rotation(q, Rotation.from_matrix(T[:, :3, :3]).as_quat(scalar_first=True), atol=1e-12)
    np.testing.assert_array_equal([[f["transform_matrix"][k] for k in ("tx", "ty", "tz")] for f in back["frames"]],
                                  T[:, :3, 3])


def test_json_lines_stay_lines_with_their_nested_objects():
    q = Rotation.random(3, random_state=3).as_quat()  # x, y, z, w
    lines = [json.dumps({"header": {"stamp": {"sec": i, "nanosec": 7}, "frame_id": "odom"},
                         "pose": {"orientation": dict(zip("xyzw", q[i].tolist()))}}) for i in range(3)]
    out = ok("convert", "--inverse", "--format", "jsonl", "--precision", "exact", input="\n".join(lines) + "\n").stdout
    back = [json.loads(line) for line in out.splitlines()]
    assert len(back) == 3 and all(b["header"] == {"stamp": {"sec": i, "nanosec": 7}, "frame_id": "odom"}
                                  for i, b in enumerate(back))
    got = np.array([[b["pose"]["orientation"][k] for k in "wxyz"] for b in back])
    want = Rotation.from_quat(q).inv().as_quat(scalar_first=True)
    assert_same_rotation(got, want, atol=1e-14)


def test_an_array_stays_an_array_and_text_that_looks_like_a_number_stays_text():
    text = '[\n  {"id": "007", "quat": [1, 0, 0, 0]},\n  {"id": "12", "quat": [0, 0, 0, 1]}\n]\n'
    back = json.loads(ok("convert", "--to", "quat", "--format", "json", input=text).stdout)
    assert back == [{"id": "007", "quat": [1, 0, 0, 0]}, {"id": "12", "quat": [0, 0, 0, 1]}]


def test_a_four_by_four_that_is_no_pose_is_a_bad_row():
    doc = {"frames": [{"file_path": "a", "transform_matrix": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [1, 2, 3, 1]]}]}
    fail = run("convert", "--to", "quat", input=json.dumps(doc, indent=2))
    assert fail.exit_code == 1 and "last row must be 0, 0, 0, 1, found 1, 2, 3, 1" in fail.stderr
    assert "Traceback" not in fail.stderr


def test_records_key_names_the_list_of_records():
    doc = {"version": 3, "poses": [{"t": 0.5, "quat": [1, 0, 0, 0]}, {"t": 1.0, "quat": [0, 1, 0, 0]}]}
    reader = open_reader(io.BytesIO(json.dumps(doc, indent=2).encode()), records="poses")
    assert reader.start() == ["0.5", "1", "0", "0", "0"] and reader.header == ["t", "qw", "qx", "qy", "qz"]
    assert reader.shape.kind == "document" and reader.shape.skeleton["version"] == 3
    with pytest.raises(ValueError, match="--records frames: the document has no list of objects under that key "
                                         r"\(its keys: version, poses\)"):
        open_reader(io.BytesIO(json.dumps(doc, indent=2).encode()), records="frames").start()


def test_json_lines_that_each_hold_a_list_of_frames_stay_lines():
    lines = [json.dumps({"id": i, "frames": [{"k": 1}], "quat": [1, 0, 0, 0]}) for i in range(3)]
    out = ok("convert", "--to", "rotvec", "--format", "csv", input="\n".join(lines) + "\n").stdout.splitlines()
    assert len(out) == 4 and out[0].startswith("id,frames[0].k,rx,ry,rz")
    one = ok("convert", "--to", "rotvec", "--format", "csv", input=json.dumps({"frames": [{"quat": [1, 0, 0, 0]}, {"quat": [0, 0, 0, 1]}]}))
    assert one.stdout == "rx,ry,rz\n0,0,0\n0,0,180\n"  # one line, one document: its frames are the rows
