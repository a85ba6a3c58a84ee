"""Issue 5: faults during a run. Staged events (e-stop, moves, removals, additions, injected exceptions
and stalls) and 1,000 randomised episodes checked against the safety invariants."""

from __future__ import annotations

import json
import random
from pathlib import Path

import pytest

from bt_vla.engine import Engine
from bt_vla.errors import SceneError
from bt_vla.events import Event, parse_events
from bt_vla.fault_injection import random_episode, run_episode

from .conftest import SCENES, run_cli


def staged(engine, kitchen, instruction, *events):
    record = engine.run(instruction, kitchen, events=list(events))
    return record, engine.last_context


def first_tick(record, node_suffix, status=None):
    return min(
        t["tick"] for t in record.trace if t["node"].endswith(node_suffix) and (status is None or t["status"] == status)
    )


def test_estop_mid_action_halts_in_the_same_tick_and_holds(engine, kitchen):
    record, ctx = staged(engine, kitchen, "put the red cup on the tray", Event(8, "estop", estop=True))
    assert record.decision == "safety_error" and record.outcome == "failure" and record.exit_code == 4
    assert ctx.violation == "estop: the emergency stop is engaged" and ctx.violation_tick == 8
    assert all(tick < 8 for tick, *_ in ctx.action_ticks)  # nothing moved from the tick it was pressed
    assert first_tick(record, "hold_position") <= 9
    assert record.events == [{"tick": 8, "event": "estop", "what": "e-stop engaged"}]


def test_releasing_the_estop_does_not_resume_the_plan(engine, kitchen):
    record, ctx = staged(
        engine, kitchen, "pick up the red cup", Event(4, "estop", estop=True), Event(5, "estop", estop=False)
    )
    assert record.outcome == "failure" and not [t for t in ctx.action_ticks if t[0] >= 4]


@pytest.mark.parametrize(
    ("event", "check", "words"),
    [
        (Event(4, "move", object_id="red_cup", position=(0.40, 0.16, 0.05)), "target", "moved"),
        (Event(4, "remove", object_id="red_cup"), "target", "gone from the scene"),
        (Event(18, "update", object_id="red_cup", weight=6.0), "payload", "6 kg"),
        (Event(21, "move", object_id="red_cup", position=(0.45, 0.1, 0.05)), "target", "no longer in the hand"),
    ],
)
def test_the_target_moving_or_growing_heavy_stops_the_plan(engine, kitchen, event, check, words):
    record, ctx = staged(engine, kitchen, "put the red cup on the tray", event)
    assert record.decision == "safety_error" and record.outcome == "failure"
    failed = [c for c in record.safety if not c["passed"]]
    assert failed[0]["check"] == check and words in failed[0]["detail"]
    assert all(tick < ctx.violation_tick for tick, *_ in ctx.action_ticks)


def test_an_obstacle_appearing_in_the_way_stops_the_motion(engine, kitchen):
    from bt_vla.scene import SceneObject

    box = SceneObject(id="box", cls="box", position=(0.55, -0.15, 0.2), size=(0.12, 0.12, 0.12), confidence=0.9)
    record, _ = staged(engine, kitchen, "put the red cup on the tray", Event(13, "add", object_id="box", obj=box))
    failed = [c for c in record.safety if not c["passed"]]
    assert failed[0]["check"] == "obstacles" and "box is in the way" in failed[0]["detail"]
    clear = SceneObject(id="box", cls="box", position=(0.2, 0.5, 0.05), size=(0.05, 0.05, 0.05), confidence=0.9)
    assert (
        engine.run(
            "put the red cup on the tray", kitchen, events=[Event(13, "add", object_id="box", obj=clear)]
        ).outcome
        == "success"
    )


def test_an_injected_exception_and_a_stall_end_in_the_fail_safe(engine, kitchen):
    record, _ = staged(engine, kitchen, "pick up the red cup", Event(3, "fault", fault="exception"))
    assert record.outcome == "failure" and record.exit_code == 5
    assert any("injected fault: the action's driver raised" in t["message"] for t in record.trace)
    assert any(t["node"].endswith("hold_position") for t in record.trace)
    record, _ = staged(engine, kitchen, "pick up the red cup", Event(3, "fault", fault="stall"))
    assert record.outcome == "failure" and record.exit_code == 5
    assert any("timed out after" in r for r in record.reasons)


def test_cli_events_file_and_its_errors(tmp_path):
    events = tmp_path / "events.yaml"
    events.write_text("events:\n  - {tick: 6, estop: true}\n")
    out = run_cli("run", "pick up the red cup", "--scene", "kitchen", "--events", str(events), "--json")
    record = json.loads(out.stdout)
    assert out.returncode == 4 and record["events"][0]["what"] == "e-stop engaged"
    crash = tmp_path / "crash.yaml"
    crash.write_text("events:\n  - {tick: 3, fault: exception}\n")
    out = run_cli("run", "pick up the red cup", "--scene", "kitchen", "--events", str(crash))
    assert out.returncode == 5 and "Traceback" not in out.stdout + out.stderr
    for text, message in (
        ("events:\n  - {tick: 0, estop: true}\n", "events[0].tick: must be a whole number from 1"),
        ("events:\n  - {tick: 2, estop: true, remove: x}\n", "needs exactly one of"),
        ("events:\n  - {tick: 2, move: red_cup}\n", "a move needs a position"),
        ("events:\n  - {tick: 2, move: red_cup, position: [1, .nan, 0]}\n", "position: must be 3 finite numbers"),
        ("events:\n  - {tick: 2, fault: gremlins}\n", "fault: must be one of exception, stall"),
        ("events:\n  - {tick: 2, add: {id: b, class: box}}\n", "events[0].add: objects[0].position: is required"),
        ("events:\n  - {tick: 2, estop: true, color: red}\n", "unknown key 'color'"),
    ):
        bad = tmp_path / "bad.yaml"
        bad.write_text(text)
        out = run_cli("run", "pick up the red cup", "--scene", "kitchen", "--events", str(bad))
        assert out.returncode == 2 and message in out.stderr and str(bad) in out.stderr, (text, out.stderr)


def test_events_in_the_api_are_validated_too():
    with pytest.raises(SceneError, match="events: must be a list"):
        parse_events({"events": "boom"})
    assert parse_events([{"tick": 3, "estop": True}, {"tick": 1, "remove": "x"}])[0].tick == 1  # sorted


@pytest.mark.parametrize("seed", [1, 2])
def test_randomised_fault_episodes_keep_every_invariant(engine, seed):
    """500 episodes per seed (1,000 in all): e-stops, pose jumps, removals, additions, weight changes,
    exceptions and stalls at random ticks; bench/fault_injection.py runs 100,000 offline."""
    scene = engine.load_scene(SCENES / "kitchen.yaml")
    rng = random.Random(seed)
    applied = 0
    for _ in range(500):
        result = run_episode(engine, scene, random_episode(rng, scene))
        assert not result.violations, (result.episode, result.violations)
        applied += sum(not e["what"].startswith(("not applied", "skipped")) for e in result.record.events)
    assert applied > 400  # the faults really land during runs, not only after them


def test_the_invariant_checks_catch_a_robot_whose_guards_are_broken(monkeypatch, tmp_path):
    """The checks can fail: with the safety decorator's guard check broken (it never finds a violation),
    an e-stop pressed mid-motion lets actions tick on, and the episode reports it."""
    from bt_vla.fault_injection import Episode
    from bt_vla.nodes.decorators import Safety

    monkeypatch.setattr(Safety, "violation", lambda self: None)
    engine = Engine()
    scene = engine.load_scene(SCENES / "kitchen.yaml")
    result = run_episode(engine, scene, Episode("pick up the red cup", [Event(4, "estop", estop=True)]))
    assert any("with the e-stop engaged" in v for v in result.violations)


def test_no_rule_base_or_tree_can_switch_the_estop_guard_off(tmp_path):
    (tmp_path / "safety.yaml").write_text("guards: [payload]\nhazards: [{name: estop_engaged, disabled: true}]\n")
    engine = Engine(rules_dir=tmp_path)
    scene = engine.load_scene(SCENES / "kitchen.yaml")
    record = engine.run("pick up the red cup", scene, events=[Event(10, "estop", estop=True)])
    ctx = engine.last_context
    assert record.outcome == "failure" and not [t for t in ctx.action_ticks if t[0] >= 10]


def test_a_stop_mid_way_through_several_steps_reports_what_really_happened(engine, kitchen):
    record, _ = staged(engine, kitchen, "pick up the red cup and put it on the tray", Event(25, "estop", estop=True))
    assert record.decision == "safety_error" and record.outcome == "failure"
    assert record.plan and record.final_positions["red_cup"][2] > 0.1  # picked, then stopped holding it
    assert not any("nothing moves" in r for r in record.reasons)


def test_re_adding_an_existing_id_is_a_move_and_jitter_keeps_the_hold(engine, kitchen):
    from bt_vla.scene import SceneObject

    again = SceneObject(id="red_cup", cls="cup", position=(0.2, -0.3, 0.05), size=(0.07, 0.07, 0.1), confidence=0.9)
    record, _ = staged(engine, kitchen, "put the red cup on the tray", Event(21, "add", object_id="red_cup", obj=again))
    assert next(c for c in record.safety if not c["passed"])["check"] == "target"
    assert record.final_positions["red_cup"][2] == pytest.approx(0.05)  # it fell to the table, not left floating

    from bt_vla.world import World

    world = World.start(kitchen, engine.robot_for(kitchen)[0])
    world.set_joints(world.q)
    world.attach("red_cup")
    here = world.objects["red_cup"].position
    world.apply(Event(1, "update", object_id="red_cup", position=(here[0], here[1], here[2] + 0.0005)))
    assert world.held is not None  # 0.5 mm of perception noise: still in the hand
    world.apply(Event(2, "update", object_id="red_cup", position=(here[0] + 0.1, here[1], here[2])))
    assert world.held is None and "red_cup" in world.lost


def test_a_tick_that_blocks_trips_the_watchdog(engine, kitchen):
    record, _ = staged(engine, kitchen, "pick up the red cup", Event(3, "fault", fault="slow"))
    assert record.outcome == "failure"
    failed = [c for c in record.safety if not c["passed"]]
    assert failed[0]["check"] == "watchdog" and "over the 500 ms watchdog" in failed[0]["detail"]
    assert any(t["node"].endswith("hold_position") for t in record.trace)


def test_realtime_runs_on_the_wall_clock(tmp_path):
    (tmp_path / "motion.yaml").write_text("execution: {tick_s: 0.02}\n")
    import time as wall

    start = wall.perf_counter()
    record = Engine(rules_dir=tmp_path, realtime=True).run(
        "pick up the red cup", Engine().load_scene(SCENES / "kitchen.yaml")
    )
    elapsed = wall.perf_counter() - start
    ticks = record.trace[-1]["tick"]
    assert record.outcome == "success" and elapsed >= ticks * 0.02 * 0.9  # paced, not as fast as it can


def test_audit_log_appends_records_with_the_hashes_of_what_decided(tmp_path):
    import hashlib

    log = tmp_path / "audit.jsonl"
    for instruction in ("put the red cup on the tray", "pick up the cup"):
        assert run_cli("run", instruction, "--scene", "kitchen", "--log", str(log)).returncode in (0, 3)
    lines = [json.loads(line) for line in log.read_text().splitlines()]
    assert [r["decision"] for r in lines] == ["simple_action", "request_clarification"]
    provenance = lines[0]["provenance"]
    from .conftest import ROOT

    safety = str(ROOT / "bt_vla" / "rules" / "safety.yaml")
    assert provenance["rules"][safety] == hashlib.sha256(Path(safety).read_bytes()).hexdigest()
    assert {p.rsplit("/", 1)[-1] for p in provenance["trees"]} == {"place.yaml", "pick_up.yaml"}  # and its subtree
    assert next(iter(provenance["robot"])).endswith("panda.yaml")
    assert next(iter(lines[1]["provenance"]["trees"])).endswith("clarify.yaml")
    bad = run_cli("run", "pick up the red cup", "--scene", "kitchen", "--log", str(tmp_path / "no" / "log.jsonl"))
    assert bad.returncode == 2 and "--log needs a file in an existing folder" in bad.stderr
