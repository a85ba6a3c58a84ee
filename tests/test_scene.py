import json
import math

import pytest

from bt_vla.errors import SceneError
from bt_vla.scene import load_scene, scene_from_dict

from .conftest import SCENES


def _obj(**over):
    base = {
        "id": "cup",
        "class": "cup",
        "position": [0.4, 0.0, 0.05],
        "size": [0.07, 0.07, 0.1],
        "confidence": 0.9,
    }
    base.update(over)
    return base


def test_kitchen_scene_loads_every_field():
    scene = load_scene(SCENES / "kitchen.yaml")
    cup = scene.get("red_cup")
    assert scene.name == "kitchen"
    assert scene.robot_name == "panda"
    assert scene.user == (0.9, -0.5, 0.9)
    assert cup.cls == "cup" and cup.color == "red" and cup.aliases == ("mug",)
    assert cup.categories == ("container", "dishware")
    assert cup.attributes["caffeinated"] is True
    assert cup.weight == 0.25 and not cup.fixed
    assert scene.get("table").fixed
    assert math.isclose(cup.top, 0.10)


def test_seed_detected_objects_dict_is_accepted_as_is():
    scene = load_scene(SCENES / "seed_example.yaml", fixed_classes=["tray", "table"])
    assert scene.ids == ("obj_1", "obj_2", "obj_3", "obj_4")
    assert scene.get("obj_1").color == "red"
    assert scene.get("obj_4").fixed  # trays are fixed by the rule base's fixed_classes
    assert not scene.get("obj_1").fixed
    assert scene.environment["table_height"] == 0.0


def test_json_scene(tmp_path):
    path = tmp_path / "s.json"
    path.write_text(json.dumps({"objects": [_obj()]}))
    assert load_scene(path).get("cup").size == (0.07, 0.07, 0.1)


@pytest.mark.parametrize(
    ("objects", "message"),
    [
        (
            [_obj(), _obj(id="b"), _obj(id="c", size=[0.1, -0.1, 0.1])],
            "s.yaml: objects[2].size: must be 3 positive numbers",
        ),
        ([_obj(size=[0.1, 0.1])], "objects[0].size: must be 3 positive numbers"),
        ([_obj(position=[0.1, float("nan"), 0.0])], "objects[0].position: must be 3 finite numbers"),
        ([_obj(position=[0.1, float("inf"), 0.0])], "objects[0].position: must be 3 finite numbers"),
        ([_obj(confidence=1.5)], "objects[0].confidence: must be a number in [0, 1]"),
        ([_obj(confidence=-0.1)], "objects[0].confidence: must be a number in [0, 1]"),
        ([_obj(), _obj()], "objects[1].id: duplicate id 'cup' (first used by objects[0])"),
        ([_obj(colour="red")], "objects[0].colour: unknown key (did you mean 'color'?)"),
        (
            [{"id": "x", "class": "cup", "size": [1, 1, 1], "confidence": 1}],
            "objects[0].position: is required",
        ),
        ([_obj(weight=-2)], "objects[0].weight: must be a non-negative number (kg)"),
        ([_obj(fixed="yes")], "objects[0].fixed: must be true or false"),
        ([_obj(confidence=True)], "objects[0].confidence: must be a number in [0, 1]"),
    ],
)
def test_invalid_objects_name_file_object_and_field(tmp_path, objects, message):
    path = tmp_path / "s.yaml"
    path.write_text(json.dumps({"objects": objects}).replace("NaN", ".nan").replace("Infinity", ".inf"))
    with pytest.raises(SceneError) as err:
        load_scene(path)
    assert message in str(err.value)
    assert str(err.value).startswith(str(path))


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({"objects": []}, "objects: must be a non-empty list"),
        ({"objetcs": [_obj()]}, "objetcs: unknown key (did you mean 'objects'?)"),
        ({"objects": [_obj()], "estop": "no"}, "estop: must be true or false"),
        ({"objects": [_obj()], "user": [1, 2]}, "user: must be 3 finite numbers"),
        ({"objects": [_obj()], "robot": {"name": "panda", "base": [0, 0]}}, "robot.base: must be 3 numbers"),
        (
            {
                "detected_objects": {
                    "obj_1": {"class": "cup", "size": [1, 1, 1], "confidence": 2, "position": [0, 0, 0]}
                }
            },
            "detected_objects.obj_1.confidence: must be a number in [0, 1]",
        ),
        ([1, 2], "must be a mapping"),
    ],
)
def test_invalid_scene_structure(data, message):
    with pytest.raises(SceneError) as err:
        scene_from_dict(data, source="x.yaml")
    assert message in str(err.value)


def test_missing_and_malformed_files(tmp_path):
    with pytest.raises(SceneError, match="scene file not found"):
        load_scene(tmp_path / "nope.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("objects: [unclosed")
    with pytest.raises(SceneError, match=r"bad\.yaml:\d+: invalid YAML"):
        load_scene(bad)


def test_nested_nan_and_absurd_numbers_are_refused():
    with pytest.raises(SceneError, match=r"objects\[0\]\.attributes\.temps\[1\]: must be a finite number"):
        scene_from_dict({"objects": [_obj(attributes={"temps": [1.0, float("nan")]})]})
    with pytest.raises(SceneError, match=r"objects\[0\]\.position: must be 3 finite numbers"):
        scene_from_dict({"objects": [_obj(position=[10**400, 0, 0])]})


def test_reserved_ids_are_refused():
    with pytest.raises(SceneError, match=r"objects\[0\]\.id: 'user' is reserved"):
        scene_from_dict({"objects": [_obj(id="user")]})


def test_engine_scene_from_dict_uses_the_rule_base_for_fixed_classes(engine):
    scene = engine.scene_from_dict({"objects": [_obj(id="t", **{"class": "tray"})]})
    assert scene.get("t").fixed
    assert engine.run("pick up the tray", scene).decision == "safety_error"
