"""Decisions on the example scenes, with the real Panda model."""

import re

import numpy as np
import pytest

from bt_vla.engine import Engine
from bt_vla.scene import scene_from_dict

from .conftest import SCENES


def scene(engine, name):
    return engine.load_scene(SCENES / f"{name}.yaml")


def cup_scene(*others, estop=False, **cup):
    """A scene with one cup in easy reach (fields overridable) and any further objects."""
    obj = {"id": "c", "class": "cup", "position": [0.45, 0, 0.05], "size": [0.07, 0.07, 0.1], "confidence": 0.95}
    return scene_from_dict({"estop": estop, "objects": [{**obj, **cup}, *others]})


def test_pick_up_the_red_cup_acts_with_a_plan_that_reaches_it(engine, kitchen):
    r = engine.run("pick up the red cup", kitchen)
    assert (r.decision, r.task, r.targets, r.outcome, r.exit_code) == (
        "simple_action",
        "pick_up",
        ["red_cup"],
        "success",
        0,
    )
    robot = engine.robot_for(kitchen)[0].primary
    for step in r.plan:
        assert robot.within_limits(np.array(step["q"]), tol=1e-4), step
    grasp = next(p for p in r.plan if p["params"].get("pose") == "grasp")
    hand = robot.ee_pose(np.array(grasp["q"])).translation
    cup = kitchen.get("red_cup")
    np.testing.assert_allclose(hand[:2], cup.position[:2], atol=1e-3)
    assert cup.bottom < hand[2] < cup.top  # fingertips between the cup's bottom and top
    assert r.final_positions["red_cup"][2] == pytest.approx(cup.position[2] + engine.rules.motion.lift_m, abs=1e-3)
    assert all(c["passed"] for c in r.safety)
    assert {c["check"] for c in r.safety} >= {"payload", "gripper_fits", "reachable", "graspable"}
    assert r.confidence["level"] == "high" and not r.requires_confirmation
    assert r.trace[0]["node"] == "pick_up/ground[target]" and r.trace[-1]["status"] == "SUCCESS"
    assert r.grounding[0]["chosen"] == "red_cup" and r.grounding[0]["candidates"][0]["score"] == 1.0


def test_definite_reference_with_two_red_cups_asks(engine):
    r = engine.run("pick up the red cup", scene(engine, "two_red_cups"))
    assert r.decision == "request_clarification" and r.exit_code == 3 and r.outcome == "not_run"
    assert r.candidates == ["red_cup_left", "red_cup_right"]
    assert r.question == "Which cup: the red cup on the left or the red cup on the right?"
    assert r.plan == [] and r.targets == []


def test_indefinite_reference_with_two_red_cups_acts(engine):
    r = engine.run("pick up a red cup", scene(engine, "two_red_cups"))
    assert r.decision == "simple_action" and r.outcome == "success"
    assert r.targets == ["red_cup_right"]  # both fit; the more confidently perceived one is taken


def test_over_payload_refuses(engine):
    r = engine.run("pick up the anvil", scene(engine, "heavy_object"))
    assert r.decision == "safety_error" and r.exit_code == 4
    failed = [c for c in r.safety if not c["passed"]]
    # the declarative hazard rule fires first, with the same numbers the payload check would give
    assert failed == [
        {
            "check": "hazard",
            "passed": False,
            "detail": "over_payload: anvil weighs 25 kg; limit 3 kg: heavier than the arm may lift",
        }
    ]
    assert all(p["action"] == "hold_position" for p in r.plan)
    assert any("payload" in reason for reason in r.reasons)


def test_out_of_reach_refuses_with_the_reason(engine):
    r = engine.run("pick up the red cup", scene(engine, "out_of_reach"))
    assert r.decision == "safety_error" and r.exit_code == 4
    (failed,) = [c for c in r.safety if not c["passed"]]
    assert failed["check"] == "reachable" and "beyond the 0.950 m reach of panda" in failed["detail"]
    assert not any(p["action"] == "move_to" for p in r.plan)


def test_put_the_red_cup_on_the_tray_ends_on_the_tray(engine, kitchen):
    r = engine.run("put the red cup on the tray", kitchen)
    assert (r.decision, r.task, r.destination, r.outcome) == ("simple_action", "place", "tray", "success")
    cup, tray = kitchen.get("red_cup"), kitchen.get("tray")
    x, y, z = r.final_positions["red_cup"]
    assert abs(x - tray.position[0]) < 1e-3 and abs(y - tray.position[1]) < 1e-3
    assert z - cup.size[2] / 2 == pytest.approx(tray.top, abs=1e-6)  # resting on the tray's top
    actions = [p["action"] for p in r.plan]
    assert actions.index("close_gripper") < actions.index("release")
    assert actions[-1] == "retreat"


def test_bring_me_the_blue_bottle_hands_it_over(engine, kitchen):
    r = engine.run("bring me the blue bottle", kitchen)
    assert (r.decision, r.task, r.targets, r.destination, r.outcome) == (
        "simple_action",
        "bring",
        ["water_bottle"],
        "user",
        "success",
    )
    final = np.array(r.final_positions["water_bottle"])
    start = np.array(kitchen.get("water_bottle").position)
    user = np.array(kitchen.user)
    assert np.linalg.norm(final - user) < np.linalg.norm(start - user) - 0.2  # carried towards the person


def test_multi_step_instruction_is_a_complex_task(engine, kitchen):
    r = engine.run("pick up the red cup and put it on the tray", kitchen)
    assert r.decision == "complex_task" and r.task == ["pick_up", "place"] and r.outcome == "success"
    assert r.targets == ["red_cup"] and r.destination == "tray"
    assert r.final_positions["red_cup"][:2] == pytest.approx(list(kitchen.get("tray").position[:2]), abs=1e-3)
    assert sum(p["action"] == "close_gripper" for p in r.plan) == 1  # picked once, placed while held


def test_unknown_verb_asks_and_nothing_fits_asks(engine, kitchen):
    r = engine.run("xyzzy the red cup", kitchen)
    assert r.decision == "request_clarification" and "xyzzy" in r.question and r.unknown_words == ["xyzzy"]
    r = engine.run("pick up the green cup", kitchen)
    assert r.decision == "request_clarification"
    assert r.question.startswith("I can't see a green cup.") and "red cup" in r.question


def test_missing_destination_asks_where(engine, kitchen):
    r = engine.run("put the red cup", kitchen)
    assert r.decision == "request_clarification" and r.question == "Where should I put the red cup?"


def test_estop_in_scene_refuses(engine):
    s = cup_scene(estop=True)
    r = engine.run("pick up the cup", s)
    assert r.decision == "safety_error"
    (failed,) = [c for c in r.safety if not c["passed"]]
    assert failed["check"] == "hazard" and failed["detail"].startswith("estop_engaged: the emergency stop is engaged")


def test_fixed_and_oversized_objects_refuse(engine, kitchen):
    r = engine.run("pick up the table", kitchen)
    assert r.decision == "safety_error" and r.safety[-1]["check"] == "graspable"
    s = cup_scene(id="box", **{"class": "box"}, size=[0.2, 0.15, 0.1])
    r = engine.run("pick up the box", s)
    assert r.decision == "safety_error" and r.safety[-1]["check"] == "gripper_fits"


def test_crowded_destination_refuses_for_clearance(engine):
    tray = {
        "id": "tray",
        "class": "tray",
        "position": [0.5, -0.2, 0.01],
        "confidence": 0.95,
        "fixed": True,
        "size": [0.12, 0.12, 0.02],
    }  # a small tray: no spot on it is clear of the jar
    jar = {"id": "jar", "class": "jar", "position": [0.5, -0.2, 0.07], "size": [0.06, 0.06, 0.1], "confidence": 0.95}
    s = cup_scene(tray, jar, id="cup", position=[0.45, 0.1, 0.05])
    r = engine.run("put the cup on the tray", s)
    assert r.decision == "safety_error"
    (failed,) = [c for c in r.safety if not c["passed"]]
    assert failed["check"] == "clearance" and "jar" in failed["detail"]
    assert "no other spot on tray is clear" in failed["detail"]
    assert not r.plan or all(p["action"] == "hold_position" for p in r.plan)  # refused before anything moved


@pytest.mark.parametrize(("perception", "expected"), [(0.2, "act_with_confirmation"), (0.05, "ask")])
def test_confidence_thresholds(engine, perception, expected):
    s = cup_scene(confidence=perception)
    r = engine.run("pick up the cup", s)
    t = engine.rules.thresholds
    if expected == "ask":
        assert r.confidence["overall"] < t.low and r.decision == "request_clarification"
        assert "not sure" in r.question
    else:
        assert t.low <= r.confidence["overall"] < t.medium and r.confidence["level"] == "low"
        assert r.decision == "simple_action" and r.requires_confirmation is True


def _strip_timings(record):
    d = record.to_dict()
    d.pop("timing_ms")
    text = repr(d)
    return re.sub(r"\d+(\.\d+)? ms", "<ms>", text)


def test_runs_are_deterministic_and_do_not_leak(kitchen):
    engine = Engine()
    a = engine.run("put the red cup on the tray", kitchen)
    engine.run("bring me the blue bottle", kitchen)
    b = engine.run("put the red cup on the tray", kitchen)
    assert _strip_timings(a) == _strip_timings(b)
    assert _strip_timings(a) == _strip_timings(Engine().run("put the red cup on the tray", kitchen))


def test_timeout_in_a_tree_gives_failure_exit_5(tmp_path, kitchen):
    from .conftest import TREES

    for name in ("place", "bring", "clarify"):
        (tmp_path / f"{name}.yaml").write_text((TREES / f"{name}.yaml").read_text())
    text = (TREES / "pick_up.yaml").read_text().replace("seconds: 30", "seconds: 0.5")
    (tmp_path / "pick_up.yaml").write_text(text)
    r = Engine(trees_dir=tmp_path).run("pick up the red cup", kitchen)
    assert r.outcome == "failure" and r.exit_code == 5 and r.decision == "simple_action"
    assert any("timed out" in reason for reason in r.reasons)
    assert r.plan[-1]["action"] == "hold_position"


def test_negated_instruction_is_never_acted_on(engine, kitchen):
    for text in ("don't pick up the red cup", "do not grab the mug", "never bring me the blue bottle"):
        r = engine.run(text, kitchen)
        assert r.decision == "request_clarification" and r.plan == [], text
        assert "not to" in r.question


def test_something_means_any_movable_fitting_object(engine, kitchen):
    r = engine.run("pick up something", kitchen)
    assert r.decision == "simple_action" and r.targets == ["red_cup"]  # not the fixed table or tray
    r = engine.run("pick up something to drink", kitchen)
    assert r.targets == ["water_bottle"]  # its category is 'drink'


def test_two_objects_in_one_clause_become_two_steps(engine, kitchen):
    r = engine.run("pick up the red cup and the blue cup", kitchen)
    # the hand is full after the first: the whole instruction is refused before anything moves
    assert r.decision == "safety_error" and r.outcome == "not_run" and r.exit_code == 4
    assert r.task == ["pick_up", "pick_up"] and r.plan == [] and r.final_positions == {}
    assert any(c["check"] == "hand_free" and not c["passed"] for c in r.safety)
    assert any("whole instruction is refused" in reason for reason in r.reasons)


def test_picking_what_is_already_held_is_a_no_op(engine, kitchen):
    r = engine.run("pick up the red cup and lift it", kitchen)
    assert r.decision == "complex_task" and r.outcome == "success"
    assert [p["action"] for p in r.plan].count("close_gripper") == 1


def test_put_in_a_container_rests_inside_it(engine, kitchen):
    r = engine.run("put the red cup into the tray", kitchen)
    assert r.outcome == "success", r.reasons
    cup, tray, table = kitchen.get("red_cup"), kitchen.get("tray"), kitchen.get("table")
    x, y, z = r.final_positions["red_cup"]
    assert (x, y) == pytest.approx(tray.position[:2], abs=1e-3)
    assert z - cup.size[2] / 2 == pytest.approx(table.top, abs=1e-6)  # on the table, inside the tray's rim
    r = engine.run("put the red cup in the blue cup", kitchen)
    assert r.decision == "safety_error" and "does not fit in blue_cup" in r.safety[-1]["detail"]


def test_bring_hands_the_object_over(engine, kitchen):
    r = engine.run("bring me the blue bottle", kitchen)
    assert [p["action"] for p in r.plan][-2:] == ["hand_over", "retreat"]
    assert any("handed water_bottle to the person" in reason for reason in r.reasons)


def test_low_detection_confidence_question_names_the_detection(engine):
    s = cup_scene(confidence=0.05)
    r = engine.run("pick up the cup", s)
    assert "detection confidence 0.05" in r.question


def test_reused_trees_carry_nothing_between_runs(kitchen):
    fresh = _strip_timings(Engine().run("put the red cup on the tray", kitchen))
    engine = Engine()
    tray = {
        "id": "tray",
        "class": "tray",
        "position": [0.6, -0.35, 0.01],
        "size": [0.3, 0.22, 0.02],
        "confidence": 0.97,
        "fixed": True,
    }
    estop = cup_scene(tray, estop=True, id="red_cup", color="red", position=[0.45, 0.1, 0.05])
    assert engine.run("put the red cup on the tray", estop).decision == "safety_error"
    engine.run("pick up the red cup, then pick up the blue cup", kitchen)
    assert _strip_timings(engine.run("put the red cup on the tray", kitchen)) == fresh


def test_two_objects_for_one_destination_are_set_side_by_side(engine, kitchen):
    r = engine.run("put both cups on the tray", kitchen)
    assert r.decision == "complex_task" and r.outcome == "success" and r.targets == ["red_cup", "blue_cup"]
    tray = kitchen.get("tray")
    red, blue = (np.array(r.final_positions[i]) for i in ("red_cup", "blue_cup"))
    for cup in (red, blue):
        assert abs(cup[0] - tray.position[0]) <= tray.size[0] / 2 and abs(cup[1] - tray.position[1]) <= tray.size[1] / 2
    assert np.linalg.norm(red[:2] - blue[:2]) >= 0.07 + engine.rules.safety.collision_clearance_m - 1e-9


def test_task_names_the_tree_that_ran(engine, kitchen):
    r = engine.run("move the blue cup onto the tray", kitchen)
    assert r.task == "place" and r.outcome == "success"


def test_a_question_is_still_asked_under_estop(engine):
    s = cup_scene(
        {"id": "c2", "class": "cup", "position": [0.45, -0.2, 0.05], "size": [0.07, 0.07, 0.1], "confidence": 0.95},
        estop=True,
    )
    r = engine.run("pick up the cup", s)
    assert r.decision == "request_clarification" and r.question.startswith("Which cup")
    assert engine.run("pick up a cup", s).decision == "safety_error"


def test_unreachable_reports_the_restarts_actually_run(engine):
    s = cup_scene(position=[0.05, 0.0, 1.2])  # the side grasp is in reach by distance, but no IK solves it
    r = engine.run("pick up the cup", s)
    detail = r.safety[-1]["detail"]
    assert r.decision == "safety_error", detail
    assert f"after {engine.rules.motion.ik_restarts} restarts" in detail


def test_purpose_phrases_come_from_the_rule_base(engine):
    breakfast = engine.load_scene(SCENES / "breakfast.yaml")
    assert engine.run("bring me something to clean the table with", breakfast).targets == ["sponge"]
    assert engine.run("hand me something to cut the apple with", breakfast).targets == ["knife"]
    assert engine.run("give me something to eat", breakfast).targets == ["apple"]


def test_a_new_noun_through_rules_grounds_without_code_changes(tmp_path):
    (tmp_path / "lexicon.yaml").write_text("nouns:\n  gizmo: [widget, doohickey]\ncolors:\n  teal: [teal, turquoise]\n")
    engine = Engine(rules_dir=tmp_path)
    s = engine.scene_from_dict(
        {
            "objects": [
                {
                    "id": "g1",
                    "class": "gizmo",
                    "color": "teal",
                    "position": [0.45, 0.0, 0.03],
                    "size": [0.05, 0.05, 0.06],
                    "confidence": 0.95,
                },
                {
                    "id": "g2",
                    "class": "gizmo",
                    "color": "red",
                    "position": [0.45, 0.2, 0.03],
                    "size": [0.05, 0.05, 0.06],
                    "confidence": 0.95,
                },
            ]
        }
    )
    r = engine.run("pick up the turquoise doohickey", s)
    assert r.decision == "simple_action" and r.targets == ["g1"] and r.unknown_words == []
    assert Engine().run("pick up the turquoise doohickey", s).decision == "request_clarification"


def test_articles_follow_the_sound_not_the_letter():
    from bt_vla.resolve import _article

    assert [_article(w) for w in ("user", "apple", "unicorn", "umbrella", "hour glass", "red cup")] == [
        "a user",
        "an apple",
        "a unicorn",
        "an umbrella",
        "an hour glass",
        "a red cup",
    ]
