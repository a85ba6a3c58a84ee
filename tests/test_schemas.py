"""JSON Schemas for editors: every bundled file passes, typical mistakes fail, the committed copies are current."""

from __future__ import annotations

import json

import jsonschema
import pytest
import yaml

from bt_vla.scenario_gen import generate
from bt_vla.schemas import KINDS, schema
from tests.conftest import ROOT, run_cli

FOLDERS = {"tree": "trees", "scene": "scenes", "robot": "robots"}


def _validator(kind: str) -> jsonschema.Draft202012Validator:
    s = schema(kind)
    jsonschema.Draft202012Validator.check_schema(s)
    return jsonschema.Draft202012Validator(s)


@pytest.mark.parametrize("kind", KINDS)
def test_the_committed_schema_files_are_current(kind):
    # a fresh process: other tests register extra node types in this one's registry
    proc = run_cli("schema", kind)
    committed = json.loads((ROOT / "schemas" / f"{kind}.schema.json").read_text())
    assert committed == json.loads(proc.stdout), f"regenerate: bt-vla schema {kind} --out schemas/{kind}.schema.json"


@pytest.mark.parametrize("kind", KINDS)
def test_every_bundled_file_passes_its_schema(kind):
    validator = _validator(kind)
    files = sorted((ROOT / FOLDERS[kind]).glob("*.yaml"))
    assert files
    for path in files:
        errors = [e.message for e in validator.iter_errors(yaml.safe_load(path.read_text()))]
        assert errors == [], (path.name, errors[:3])


def test_generated_scenes_pass_the_scene_schema():
    validator = _validator("scene")
    for case in generate(40, 11):
        assert list(validator.iter_errors(case["scene"])) == []


def _tree(root):
    return {"name": "t", "doc": "a test tree", "root": root}


@pytest.mark.parametrize(
    "document",
    [
        _tree({"sequnce": {"memory": True, "children": [{"hold_position": {}}]}}),  # a typo in the node type
        _tree({"sequence": {"children": [{"hold_position": {}}]}}),  # memory not stated
        _tree({"sequence": {"memory": True, "children": []}}),  # no children
        _tree({"timeout": {"seconds": 3}}),  # a decorator without its child
        _tree({"move_to": {"pose": "pre_grasp", "speed": 3}}),  # a parameter the node does not have
        _tree({"timeout": {"seconds": -1, "child": {"hold_position": {}}}}),  # a duration that is not positive
    ],
)
def test_tree_mistakes_fail_the_schema(document):
    assert list(_validator("tree").iter_errors(document))


def test_tree_parameters_may_be_references():
    document = _tree({"timeout": {"seconds": "$limit", "child": {"hold_position": {}}}})
    assert list(_validator("tree").iter_errors(document)) == []


@pytest.mark.parametrize(
    "document",
    [
        {"objects": [{"id": "cup", "class": "cup", "position": [0, 0, 0], "size": [0.1, 0.1, 0.1]}]},  # confidence
        {"objects": [{"id": "cup", "class": "cup", "position": [0, 0, 0], "size": [0.1, 0, 0.1], "confidence": 1}]},
        {"objects": [{"id": "user", "class": "cup", "position": [0, 0, 0], "size": [1, 1, 1], "confidence": 1}]},
        {"objects": [], "colour": "red"},
        {"robot": {"name": "panda"}},  # no objects at all
    ],
)
def test_scene_mistakes_fail_the_schema(document):
    assert list(_validator("scene").iter_errors(document))


def test_robot_mistakes_fail_the_schema():
    validator = _validator("robot")
    assert list(validator.iter_errors({"name": "r"}))  # no model
    assert list(validator.iter_errors({"name": "r", "model": {"urdf": "x.urdf"}, "gripper": {"payload_kg": 1}}))


def test_schema_command_prints_and_refuses_unknown_kinds():
    proc = run_cli("schema", "tree")
    assert proc.returncode == 0 and json.loads(proc.stdout)["$schema"].endswith("2020-12/schema")
    proc = run_cli("schema", "plan")
    assert proc.returncode == 2 and "invalid choice: 'plan'" in proc.stderr
