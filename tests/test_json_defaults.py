"""JSON in is JSON out (SPEC §18): without --format, a JSON input is
written back as JSON in its own shape; --records KEY names a document's
list of records; a flat number list is never taken for a matrix."""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tests.cli_helpers import process, run

S = np.sqrt(0.5)


def test_a_json_document_comes_back_as_json_without_format():
    doc = [{"t": 0, "orientation": {"x": 0, "y": 0, "z": S, "w": S}}]
    result = process("convert", "--inverse", input=json.dumps(doc, indent=2))
    assert result.returncode == 0, result.stderr
    out = json.loads(result.stdout)  # the whole of stdout is one JSON document: no CSV header in it
    assert [sorted(r) for r in out] == [["orientation", "t"]]
    q = out[0]["orientation"]
    assert sorted(q) == ["w", "x", "y", "z"]
    np.testing.assert_allclose([q["x"], q["y"], q["z"], q["w"]], [0, 0, -S, S], atol=1e-9)


def test_format_csv_still_wins_over_the_inputs_shape():
    doc = [{"q": [S, 0, 0, S]}]
    result = process("convert", "--to", "euler", "--format", "csv", input=json.dumps(doc))
    assert result.returncode == 0
    assert result.stdout.decode().splitlines() == ["Z1,Y2,X3", "90,0,0"]


@pytest.mark.parametrize("indent", [None, 2])
def test_records_names_the_documents_list(indent):
    q = Rotation.random(3, random_state=1).as_quat(scalar_first=True)
    doc = {"poses": [{"q": list(map(float, r))} for r in q], "other": 1}
    result = process("convert", "--records", "poses", "--to", "euler", input=json.dumps(doc, indent=indent))
    assert result.returncode == 0, result.stderr
    out = json.loads(result.stdout)
    assert out["other"] == 1 and len(out["poses"]) == 3
    angles = np.array([p["euler"]["angles"] for p in out["poses"]])
    np.testing.assert_allclose(angles, Rotation.from_quat(q, scalar_first=True).as_euler("ZYX", degrees=True),
                               atol=1e-6)


def test_records_naming_no_list_is_an_error_naming_the_keys():
    result = process("convert", "--records", "frames", input=json.dumps({"poses": [{"q": [1, 0, 0, 0]}]}))
    assert result.returncode == 1 and b"--records frames" in result.stderr and b"poses" in result.stderr
    assert b"Traceback" not in result.stderr


@pytest.mark.parametrize("name", ["gltf", "colmap-bin", "tf2_echo"])
def test_the_new_formats_can_be_named(name):
    result = run("convert", "--in-format", name, "--explain", input="")
    assert "invalid choice" not in result.output
