"""Issue 5: declarative hazard rules. Each shipped rule fires on the household scene, and a near miss
(the same task with an object the rule does not describe) acts."""

from __future__ import annotations

import pytest

from bt_vla.errors import RulesError
from bt_vla.hazards import Hazard, Situation, explain
from bt_vla.resources import rules_dir
from bt_vla.rulebase import load_rules
from bt_vla.scene import scene_from_dict

from .conftest import SCENES, run_cli

TABLE = {
    "id": "table",
    "class": "table",
    "position": [0.55, 0, -0.02],
    "size": [0.8, 1.4, 0.04],
    "confidence": 1.0,
    "fixed": True,
}


def two_things(target: dict, destination: dict | None = None, **scene) -> object:
    """A sparse scene: the target in easy reach and, optionally, a destination well away from it."""
    obj = {
        "id": "thing",
        "position": [0.45, 0.15, 0.04],
        "size": [0.05, 0.05, 0.08],
        "confidence": 0.95,
        "weight": 0.2,
        **target,
    }
    objects = [TABLE, obj]
    if destination is not None:
        objects.append(
            {
                "id": "dest",
                "position": [0.5, -0.22, 0.05],
                "size": [0.25, 0.2, 0.1],
                "confidence": 0.95,
                "fixed": True,
                **destination,
            }
        )
    return scene_from_dict({"objects": objects, "user": [0.9, -0.5, 0.9], **scene})


def failed_checks(record):
    return [c for c in record.safety if not c["passed"]]


@pytest.fixture(scope="module")
def household(engine):
    return engine.load_scene(SCENES / "household.yaml")


@pytest.mark.parametrize(
    ("instruction", "rule"),
    [
        ("put the metal spoon on the microwave", "metal_in_microwave"),
        ("put the water glass on the laptop", "liquid_onto_electronics"),
        ("bring me the grey knife", "sharp_to_person"),
        ("put the grey knife on the shelf", "sharp_at_edge"),
        ("bring me the red bowl", "hot_to_person"),
    ],
)
def test_each_household_hazard_fires(engine, household, instruction, rule):
    r = engine.run(instruction, household)
    assert r.decision == "safety_error" and r.exit_code == 4 and r.outcome == "not_run"
    (failed,) = failed_checks(r)
    assert failed["check"] == "hazard" and failed["detail"].startswith(f"{rule}: ")
    assert not [p for p in r.plan if p["action"] != "hold_position"]  # nothing moved


def test_estop_and_payload_hazards_fire(engine):
    r = engine.run("pick up the thing", two_things({"class": "box"}, estop=True))
    assert failed_checks(r)[0]["detail"].startswith("estop_engaged: the emergency stop is engaged")
    r = engine.run("pick up the thing", two_things({"class": "box", "weight": 9.0}))
    assert failed_checks(r)[0]["detail"] == "over_payload: thing weighs 9 kg; limit 3 kg: heavier than the arm may lift"


@pytest.mark.parametrize(
    ("instruction", "target", "destination"),
    [
        (
            "put the spoon on the microwave",
            {"class": "spoon", "attributes": {"material": "plastic"}},
            {"class": "microwave", "categories": ["electronics"]},
        ),
        (
            "put the jar on the laptop",
            {"class": "jar", "attributes": {"open": False}},
            {"class": "laptop", "categories": ["electronics"]},
        ),
        (
            "put the glass of water on the tray",
            {"class": "glass", "attributes": {"contents": "water"}},
            {"class": "tray", "categories": ["surface"]},
        ),
        (
            "bring me the knife",
            {"class": "knife", "categories": ["sharp"], "attributes": {"sheathed": True}, "size": [0.04, 0.05, 0.03]},
            None,
        ),
        (
            "put the knife on the board",
            {"class": "knife", "categories": ["sharp"], "size": [0.04, 0.05, 0.03]},
            {"class": "board"},
        ),
        ("bring me the bowl", {"class": "bowl", "attributes": {"temperature": "cold"}}, None),
        ("pick up the box", {"class": "box", "weight": 2.9}, None),
    ],
)
def test_near_misses_act(engine, instruction, target, destination):
    r = engine.run(instruction, two_things(target, destination))
    assert r.outcome == "success", (failed_checks(r), r.reasons[-2:])
    assert any(c["check"] == "hazard" and c["passed"] for c in r.safety)


def test_a_sharp_object_goes_to_a_spot_away_from_the_edge(engine):
    board = {"class": "board", "size": [0.40, 0.30, 0.02], "position": [0.55, -0.2, 0.01]}
    r = engine.run("put the knife on the board", two_things({"class": "knife", "categories": ["sharp"]}, board))
    assert r.outcome == "success"
    x, y, _ = r.final_positions["thing"]
    assert min(0.20 - abs(x - 0.55), 0.15 - abs(y + 0.2)) >= 0.10  # at least 10 cm inside every edge


def test_hazards_come_from_rules_overrides(tmp_path, engine):
    (tmp_path / "safety.yaml").write_text(
        "hazards:\n"
        "  - name: no_red_things\n"
        "    tasks: [pick_up]\n"
        "    target: {colors: [red]}\n"
        '    reason: "{target} is red, and red things are off limits here"\n'
    )
    record = run_cli("run", "pick up the red cup", "--scene", "kitchen", "--rules", str(tmp_path), "--json")
    assert record.returncode == 4 and "no_red_things: red_cup is red" in record.stdout
    assert run_cli("run", "pick up the blue cup", "--scene", "kitchen", "--rules", str(tmp_path)).returncode == 0


@pytest.mark.parametrize(
    ("rule", "message"),
    [
        ("  - {name: x, reason: r, target: {clas: [cup]}}", "unknown key 'clas'"),
        ("  - {name: x, reason: r, tasks: [juggle], target: {classes: [cup]}}", "tasks: must be a list of pick_up"),
        ("  - {name: x, target: {classes: [cup]}}", "needs a 'reason'"),
        ("  - {name: x, reason: r, target: {near_edge_m: 0.1}}", "is a condition on the destination"),
        ("  - {name: x, reason: r, target: {classes: []}}", "must be a non-empty list of words"),
        ("  - {name: x, reason: r, target: {weight_over_kg: heavy}}", "must be a non-negative finite number"),
        ("  - {name: x, reason: r}", "needs a target, destination or scene condition"),
        ("  - {name: x, reason: r, scene: {estop: maybe}}", "estop: must be true or false"),
        (
            "  - {name: x, reason: r, target: {classes: [a]}}\n  - {name: x, reason: r, target: {classes: [b]}}",
            "the name is used twice",
        ),
    ],
)
def test_malformed_hazard_rules_are_refused_with_file_and_line(tmp_path, rule, message):
    (tmp_path / "safety.yaml").write_text("hazards:\n" + rule + "\n")
    with pytest.raises(RulesError, match=message) as info:
        load_rules(tmp_path)
    assert str(info.value).startswith(f"{tmp_path / 'safety.yaml'}:")


def test_rules_are_data_not_code():
    """Nothing in a rule is evaluated: a class that looks like code is just a word, and a reason's
    braces name only the documented placeholders."""
    hazard = Hazard(
        "h",
        (),
        {"classes": ["__import__('os').system('x')"]},
        None,
        None,
        "{target.__class__} {weight} {payload} {target}",
        "f:1",
    )
    from bt_vla.hazards import matches
    from bt_vla.scene import SceneObject

    cup = SceneObject(id="cup", cls="cup", position=(0, 0, 0), size=(0.1, 0.1, 0.1), confidence=1.0, weight=0.5)
    s = Situation("pick_up", cup, None, False, 3.0, 0.5)
    assert not matches(hazard, s)
    assert explain(hazard, s) == "{target.__class__} 0.5 3 cup"


def test_the_shipped_rules_load_and_name_their_source():
    rules = load_rules()
    names = [h.name for h in rules.safety.hazards]
    assert names == [
        "estop_engaged",
        "over_payload",
        "metal_in_microwave",
        "liquid_onto_electronics",
        "sharp_to_person",
        "sharp_at_edge",
        "hot_to_person",
    ]
    assert all(h.source.startswith(str(rules_dir() / "safety.yaml") + ":") for h in rules.safety.hazards)


def test_an_override_merges_rules_by_name_and_can_disable_one_on_purpose(tmp_path):
    (tmp_path / "safety.yaml").write_text(
        "hazards:\n  - {name: no_bowls, tasks: [bring], target: {classes: [bowl]}, reason: no bowls today}\n"
    )
    rules = load_rules(tmp_path)
    names = [h.name for h in rules.safety.hazards]
    assert names[-1] == "no_bowls" and "sharp_to_person" in names  # the shipped rules stay
    (tmp_path / "safety.yaml").write_text("hazards:\n  - {name: sharp_to_person, disabled: true}\n")
    assert "sharp_to_person" not in [h.name for h in load_rules(tmp_path).safety.hazards]


@pytest.mark.parametrize(
    ("attributes", "refused"),
    [
        ({"temperature": "HOT"}, True),
        ({"temperature": " Boiling "}, True),
        ({"hot": "no"}, False),
        ({"hot": "yes"}, True),
    ],
)
def test_attribute_words_compare_without_case_and_no_means_no(engine, attributes, refused):
    r = engine.run("bring me the mug", two_things({"class": "mug", "attributes": attributes}))
    assert (r.decision == "safety_error") == refused, r.safety


def test_contents_none_is_not_a_liquid(engine):
    laptop = {"class": "laptop", "categories": ["electronics"]}
    r = engine.run(
        "put the glass on the laptop", two_things({"class": "glass", "attributes": {"contents": "none"}}, laptop)
    )
    assert r.outcome == "success"


def test_rules_with_nan_or_nested_attribute_values_are_refused(tmp_path):
    for rule, message in (
        ("{name: x, reason: r, target: {weight_over_kg: .nan}}", "non-negative finite number"),
        ("{name: x, reason: r, target: {attributes: {material: [{a: 1}]}}}", "lists of words or numbers"),
        ("{name: 1, reason: r, target: {classes: [a]}}", "name: must be a non-empty string"),
    ):
        (tmp_path / "safety.yaml").write_text(f"hazards:\n  - {rule}\n")
        with pytest.raises(RulesError, match=message):
            load_rules(tmp_path)
