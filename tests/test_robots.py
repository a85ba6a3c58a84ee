"""Issue 4: IK on every bundled robot, collision-aware plans, warm starts, multi-arm and mobile robots,
and plans that replay within the limits."""

from __future__ import annotations

import json

import numpy as np
import pinocchio as pin
import pytest

from bt_vla.collision import Box, arm_geometry, path_checker
from bt_vla.errors import IKMemoryError, ReplayError, RobotConfigError, RulesError
from bt_vla.grasp import top_down_rotation
from bt_vla.ik_memory import IKMemory, load_memories, save_memories
from bt_vla.kinematics import IKSolver, fk_sample_targets
from bt_vla.replay import replay
from bt_vla.robot import load_arm, load_robot
from bt_vla.rulebase import load_rules
from bt_vla.scene import scene_from_dict

from .conftest import ROOT, SCENES, run_cli

ARMS = [("panda", None), ("ur5", None), ("talos", "left"), ("talos", "right"), ("tiago", None)]


@pytest.fixture(scope="module", params=ARMS, ids=[f"{r}-{a}" if a else r for r, a in ARMS])
def arm(request):
    name, arm_name = request.param
    return load_arm(name, arm_name)


def test_ik_recovers_fk_sampled_poses_within_the_joint_limits(arm):
    solver = IKSolver(arm, restarts=200)
    targets = fk_sample_targets(arm, 40, np.random.default_rng(3))
    solved = 0
    for _, target in targets:
        result = solver.solve(target, (arm.lower + arm.upper) / 2)
        assert arm.within_limits(result.q), result.q  # never outside, solved or not
        if result.success:
            reached = arm.ee_pose(result.q)
            assert np.linalg.norm(reached.translation - target.translation) < 1e-5
            assert np.linalg.norm(pin.log3(reached.rotation.T @ target.rotation)) < 1e-5
            solved += 1
    assert solved >= 39, f"{arm.label}: {solved}/40"


def test_position_only_ik_leaves_the_orientation_free(arm):
    solver = IKSolver(arm)
    for _, target in fk_sample_targets(arm, 20, np.random.default_rng(5)):
        odd = pin.SE3(pin.rpy.rpyToMatrix(1.0, 2.0, 3.0), target.translation)  # an orientation it may not reach
        result = solver.solve(odd, arm.q_home, position_only=True)
        assert result.success and result.position_error < 1e-6 and arm.within_limits(result.q)


def test_unreachable_poses_are_reported_unreachable(arm):
    solver = IKSolver(arm, restarts=5)
    far = pin.SE3(np.eye(3), arm.shoulder_in_scene() + np.array([arm.reach_m + 0.3, 0.0, 0.0]))
    result = solver.solve(far, arm.q_home)
    assert not result.success and result.position_error > 0.25 and arm.within_limits(result.q)


def test_full_turn_joints_wrap_instead_of_stopping():
    ur5 = load_arm("ur5")
    solver = IKSolver(ur5)
    assert solver._wraps.all()  # every UR5 joint spans a full turn in this model
    q_true = ur5.upper - 0.05
    target = ur5.ee_pose(q_true)
    result = solver.solve(target, ur5.lower + 0.05, time_budget_ms=0)  # the far side of every joint
    assert result.success and ur5.within_limits(result.q)


def test_talos_reaches_with_the_nearer_arm(engine):
    scene = engine.load_scene(SCENES / "talos_table.yaml")
    right = engine.run("pick up the red cup", scene)  # the cup stands to the robot's right (y < 0)
    left = engine.run("pick up the green bottle", scene)
    assert right.outcome == left.outcome == "success"
    assert right.grasps[0]["arm"] == "right" and left.grasps[0]["arm"] == "left"
    assert {p["arm"] for p in right.plan if "path" in p} == {"right"}
    robot = engine.robot_for(scene)[0]
    arm = robot.arms["right"]
    assert arm.joint_names[:2] == ["torso_1_joint", "torso_2_joint"] and arm.nq == 9  # torso + one arm
    grasp = next(p for p in right.plan if p["params"].get("pose") == "grasp")
    hand = arm.ee_pose(np.array(grasp["path"]["q"][-1])).translation
    np.testing.assert_allclose(hand[:2], scene.get("red_cup").position[:2], atol=1e-3)


def test_tiago_drives_to_a_far_object_then_reaches_it(tmp_path):
    r = run_cli("run", "pick up the red cup", "--scene", str(SCENES / "tiago_far.yaml"), "--json")
    record = json.loads(r.stdout)
    assert r.returncode == 0 and record["outcome"] == "success", record["reasons"]
    actions = [p["action"] for p in record["plan"]]
    assert actions.index("navigate") < actions.index("move_to")  # the base moves before the arm
    nav = record["plan"][actions.index("navigate")]
    cup = [2.05, 0.2]
    assert 0.5 < np.hypot(cup[0] - nav["base"][0], cup[1] - nav["base"][1]) < 0.7  # the stand-off
    assert record["final_positions"]["red_cup"][2] > 0.7  # lifted off the 60 cm table
    assert any("planned a base move" in why for why in record["reasons"])
    assert record["grasps"][0]["base"] == nav["base"]
    path = tmp_path / "tiago.json"
    path.write_text(r.stdout)
    replayed = run_cli("replay", str(path), "--scene", str(SCENES / "tiago_far.yaml"))
    assert replayed.returncode == 0 and "navigate" in replayed.stdout


def test_every_tree_runs_on_every_robot(engine):
    """The same trees drive each robot: pick, place and bring on a table each can reach."""
    for robot in ("panda", "ur5", "talos", "tiago"):
        base = {"talos": [0.0, 0.0, 1.01927], "tiago": [-0.2, 0.0, 0.0]}.get(robot, [0.0, 0.0, 0.0])
        height = {"talos": 0.75, "tiago": 0.6}.get(robot, 0.0)
        scene = scene_from_dict(
            {
                "robot": {"name": robot, "base": base},
                "user": [0.5, -0.5, height + 0.3],
                "objects": [
                    {
                        "id": "table",
                        "class": "table",
                        "position": [0.55, 0, height - 0.02],
                        "size": [0.5, 1.0, 0.04],
                        "confidence": 1.0,
                        "fixed": True,
                    },
                    {
                        "id": "cup",
                        "class": "cup",
                        "position": [0.45, 0.12, height + 0.05],
                        "size": [0.05, 0.05, 0.1],
                        "confidence": 0.95,
                    },
                    {
                        "id": "tray",
                        "class": "tray",
                        "position": [0.5, -0.15, height + 0.01],
                        "size": [0.2, 0.16, 0.02],
                        "confidence": 0.95,
                        "fixed": True,
                    },
                ],
            }
        )
        for instruction in ("pick up the cup", "put the cup on the tray", "bring me the cup"):
            r = engine.run(instruction, scene)
            assert r.outcome == "success", (robot, instruction, r.reasons[-2:])


def obstacle_scene(*others):
    cup = {"id": "cup", "class": "cup", "position": [0.45, 0.0, 0.05], "size": [0.05, 0.05, 0.1], "confidence": 0.95}
    table = {
        "id": "table",
        "class": "table",
        "position": [0.55, 0, -0.02],
        "size": [0.8, 1.2, 0.04],
        "confidence": 1.0,
        "fixed": True,
    }
    return scene_from_dict({"objects": [table, cup, *others]})


def test_an_obstacle_in_the_way_gives_another_grasp_or_names_the_obstacle(engine):
    # boxes tight on both sides of the cup (y): the 20 cm wide hand closing along y hits them
    sides = [
        {
            "id": f"box_{s}",
            "class": "box",
            "position": [0.45, 0.07 * k, 0.06],
            "size": [0.04, 0.04, 0.12],
            "confidence": 0.9,
            "fixed": True,
        }
        for s, k in (("left", 1), ("right", -1))
    ]
    r = engine.run("pick up the cup", obstacle_scene(*sides))
    assert r.outcome == "success", r.reasons
    rejected = " ".join(r.grasps[0]["rejected"])
    assert r.grasps[0]["chosen"] == "top_x" and "would hit box_" in rejected and "top_y" in rejected

    # a shelf board 3 cm over the cup and a wall in front of it: no approach from above or the side is clear
    shelf = {
        "id": "shelf",
        "class": "shelf",
        "position": [0.45, 0.0, 0.135],
        "size": [0.5, 0.5, 0.01],
        "confidence": 0.9,
        "fixed": True,
    }
    wall = {
        "id": "wall",
        "class": "wall",
        "position": [0.38, 0.0, 0.06],
        "size": [0.01, 0.5, 0.11],
        "confidence": 0.9,
        "fixed": True,
    }
    r = engine.run("pick up the cup", obstacle_scene(shelf, wall))
    assert r.decision == "safety_error" and r.exit_code == 4
    (failed,) = [c for c in r.safety if not c["passed"]]
    assert failed["check"] == "reachable" and "would hit shelf" in failed["detail"]


def test_collision_checker_finds_a_box_on_the_path_and_respects_skip_and_touch():
    robot = load_robot("panda")
    arm = robot.primary
    q0 = arm.q_home
    hand = arm.ee_pose(q0).translation
    block = Box("block", tuple(hand + np.array([0.0, 0.0, -0.15])), (0.1, 0.1, 0.1))
    checker = path_checker(arm, (block,), robot.base, 0.005)
    q1 = q0.copy()
    q1[3] -= 0.6  # bends the elbow, lowering the hand into the block
    assert checker.clear_at(q0)
    contact = checker.check(q0, q1, 0.05)
    assert contact is not None and contact.scene_body == "block" and 0 < contact.fraction <= 1
    assert contact.robot_body.startswith("panda_")
    assert checker.check(q0, q1, 0.05, skip=[("hand", "block"), ("arm", "block")]) is None
    assert checker.clear_at(q0)  # the pair rules of the last call do not stick


def test_arm_geometry_is_reduced_like_the_kinematic_model():
    for name in ("panda", "ur5", "talos", "tiago"):
        arm = load_robot(name).primary
        geometry = arm_geometry(arm)
        assert geometry.model.nq == arm.nq and geometry.moving and geometry.hand <= set(geometry.moving)


def test_warm_starts_remember_nearby_solutions_and_speed_up(tmp_path):
    arm = load_arm("panda")
    memory = IKMemory("panda", "arm")
    solver = IKSolver(arm, memory=memory, warm_first=True)
    target = pin.SE3(top_down_rotation(np.array([0.0, 1.0, 0.0])), np.array([0.5, 0.1, 0.12]))
    first = solver.solve(target, arm.q_home)
    assert first.success and len(memory) == 1
    nearby = pin.SE3(target.rotation, target.translation + np.array([0.01, -0.01, 0.0]))
    assert len(memory.seeds(nearby)) == 1
    turned = pin.SE3(top_down_rotation(np.array([1.0, 0.0, 0.0])), nearby.translation)
    assert memory.seeds(turned) == []  # another hand orientation: not a useful seed
    warm = solver.solve(nearby, arm.q_home)
    cold = IKSolver(arm).solve(nearby, arm.q_home)
    assert warm.success and warm.seed_used == "warm" and warm.iterations < cold.iterations
    path = tmp_path / "memory.json"
    save_memories(path, {"arm": memory})
    again = {"arm": IKMemory("panda", "arm")}
    load_memories(path, again)
    assert len(again["arm"]) == len(memory) and len(again["arm"].seeds(nearby)) == 1
    with pytest.raises(IKMemoryError, match="saved for robot 'panda', not 'ur5'"):
        load_memories(path, {"arm": IKMemory("ur5", "arm")})
    path.write_text("{not json")
    with pytest.raises(IKMemoryError, match="cannot read the IK memory"):
        load_memories(path, again)


def test_cli_ik_memory_is_saved_and_reused(tmp_path):
    path = tmp_path / "ik.json"
    first = run_cli("run", "pick up the red cup", "--scene", "kitchen", "--ik-memory", str(path))
    assert first.returncode == 0 and "IK solutions kept" in first.stderr
    saved = json.loads(path.read_text())
    assert saved["arms"][0]["robot"] == "panda" and len(saved["arms"][0]["entries"]) >= 3
    wrong = run_cli("run", "pick up the red cup", "--scene", "talos_table", "--ik-memory", str(path))
    assert wrong.returncode == 2 and "saved for robot 'panda', not 'talos'" in wrong.stderr


def test_plan_paths_replay_within_the_velocity_limits(engine, kitchen):
    r = engine.run("put the red cup on the tray", kitchen).to_dict()
    robot = load_robot("panda")
    result = replay(r, robot)
    limit = engine.rules.safety.velocity_scale
    assert len(result.steps) == 6 and 0 < result.peak_speed_ratio <= limit + 1e-9
    grasp_step = result.steps[1]
    np.testing.assert_allclose(grasp_step.reached[:2], kitchen.get("red_cup").position[:2], atol=1e-3)
    for step in r["plan"]:
        if "path" in step:
            assert step["q"] == pytest.approx(step["path"]["q"][-1], abs=1e-5)  # the target ends the path
            assert step["duration_s"] == pytest.approx(len(step["path"]["q"]) * step["path"]["dt_s"])
    hurried = json.loads(json.dumps(r))
    moving = next(s for s in hurried["plan"] if "path" in s and len(s["path"]["q"]) > 2)
    moving["path"]["q"] = moving["path"]["q"][-1:]  # the whole move in one tick
    moving["duration_s"] = moving["path"]["dt_s"]
    with pytest.raises(ReplayError, match="of its velocity limit"):
        replay(hurried, robot)
    jumpy = json.loads(json.dumps(r))
    later = [s for s in jumpy["plan"] if "path" in s][2]
    later["path"]["start"] = [v + 0.1 for v in later["path"]["start"]]
    with pytest.raises(ReplayError, match="away from where the last step ended"):
        replay(jumpy, robot)


def test_cli_replay_reads_a_record_and_refuses_garbage(tmp_path):
    record = run_cli("run", "pick up the red cup", "--scene", "kitchen", "--json").stdout
    (tmp_path / "r.json").write_text(record)
    ok = run_cli("replay", str(tmp_path / "r.json"))
    assert ok.returncode == 0 and "replayed 3 steps of panda" in ok.stdout and "peak speed" in ok.stdout
    (tmp_path / "bad.json").write_text('{"decision": "x"}')
    bad = run_cli("replay", str(tmp_path / "bad.json"))
    assert bad.returncode == 2 and "has no 'plan' list" in bad.stderr


@pytest.mark.parametrize(
    ("robot", "edit", "message"),
    [
        ("talos", ("arm_left_7_joint]", "arm_left_8_joint]"), "'arm_left_8_joint' is not a joint"),
        ("talos", ("parent: gripper_left_base_link", "parent: nowhere"), "parent 'nowhere' is not a frame"),
        ("talos", ("    reach_m: 1.2", "    reach: 1.2"), "arms: unknown key 'reach'"),
        ("tiago", ("  speed_mps: 0.3", "  speed: 0.3"), "mobile_base: unknown key 'speed'"),
        ("tiago", ("  standoff_m: 0.6", "  standoff_m: -1"), "standoff_m: must be a positive number"),
        ("ur5", ("  xyz: [0.0, 0.0, 0.055]", "  xyz: [0.0, 0.055]"), "xyz and rpy must be 3 finite numbers"),
    ],
)
def test_bad_multi_arm_and_mobile_configs_are_refused(tmp_path, robot, edit, message):
    text = (ROOT / "robots" / f"{robot}.yaml").read_text()
    assert edit[0] in text
    path = tmp_path / f"bad_{robot}.yaml"
    path.write_text(text.replace(edit[0], edit[1], 1))
    with pytest.raises(RobotConfigError, match=message):
        load_robot(str(path))


@pytest.mark.parametrize(
    ("file", "edit", "message"),
    [
        ("motion.yaml", ("warm_start: after_seed", "warm_start: sometimes"), "warm_start: must be one of off"),
        ("motion.yaml", ("families: [top, top_rotated, side]", "families: [top, sideways]"), "unknown grasp family"),
        ("motion.yaml", ("path_resolution_rad: 0.05", "path_resolution_rad: 0"), "path_resolution_rad"),
        ("safety.yaml", ("arm_clearance_m: 0.005", "arm_clearance_m: -1"), "arm_clearance_m"),
    ],
)
def test_bad_collision_and_warm_start_rules_are_refused(tmp_path, file, edit, message):
    from bt_vla.resources import rules_dir

    text = (rules_dir() / file).read_text()
    assert edit[0] in text
    (tmp_path / file).write_text(text.replace(edit[0], edit[1]))
    with pytest.raises(RulesError, match=message):
        load_rules(tmp_path)


def test_unknown_robot_names_the_bundled_ones():
    with pytest.raises(RobotConfigError, match="bundled robots: panda, talos, tiago, ur5"):
        load_robot("r2d2")


def test_an_arm_that_starts_in_collision_says_so(engine):
    # a box around the Panda's home hand: nothing can start from there
    block = {
        "id": "crate",
        "class": "crate",
        "position": [0.31, 0.0, 0.49],
        "size": [0.2, 0.2, 0.2],
        "confidence": 0.9,
        "fixed": True,
    }
    r = engine.run("pick up the cup", obstacle_scene(block))
    assert r.decision == "safety_error"
    assert "already in collision where it starts" in r.safety[-1]["detail"] and "crate" in r.safety[-1]["detail"]


def test_open_fingers_are_checked_against_neighbours(engine):
    """The hand goes in open: neighbours 6 mm beside the cup along the closing axis are hit by the open
    fingers (closed, they would clear), so no grasp is collision-free."""
    near = [
        {
            "id": f"can_{k}",
            "class": "can",
            "position": [0.45, 0.061 * k, 0.05],
            "size": [0.06, 0.06, 0.1],
            "confidence": 0.9,
        }
        for k in (1, -1)
    ]
    r = engine.run("pick up the cup", obstacle_scene(*near))
    assert r.decision == "safety_error"
    detail = r.safety[-1]["detail"]
    assert "finger would hit can_" in detail and "no collision-free IK solution for grasp" in detail
    (entry,) = r.grasps
    assert entry["object"] == "cup" and entry["chosen"] is None and entry["rejected"]


def test_ik_memory_paths_are_checked_first_and_a_failed_save_keeps_the_record(tmp_path):
    missing = run_cli(
        "run", "pick up the red cup", "--scene", "kitchen", "--ik-memory", str(tmp_path / "no" / "m.json")
    )
    assert missing.returncode == 2 and "--ik-memory needs a file in an existing folder" in missing.stderr
    folder = run_cli("run", "pick up the red cup", "--scene", "kitchen", "--ik-memory", str(tmp_path))
    assert folder.returncode == 2
    unsaveable = run_cli("run", "pick up the red cup", "--scene", "kitchen", "--json", "--ik-memory", "/proc/m.json")
    assert unsaveable.returncode == 0 and json.loads(unsaveable.stdout)["outcome"] == "success"
    assert "warning: /proc/m.json: cannot save the IK memory" in unsaveable.stderr


def test_ik_memory_keeps_one_copy_and_refuses_bad_entries(tmp_path):
    path = tmp_path / "m.json"
    for _ in range(3):
        assert run_cli("run", "pick up the red cup", "--scene", "kitchen", "--ik-memory", str(path)).returncode == 0
    saved = json.loads(path.read_text())
    assert len(saved["arms"][0]["entries"]) == 3  # the same three poses, not nine
    arm = load_arm("panda")
    for bad, message in (
        ({"q": [1.0, 2.0]}, "'q' has 2 joint values, the arm has 7"),
        ({"q": [100.0] * 7}, "outside the arm's joint limits"),
        ({"p": [0.1, "x", 0.2]}, r"entries\[0\]: needs 'p'"),
    ):
        data = json.loads(path.read_text())
        data["arms"][0]["entries"][0].update(bad)
        path.write_text(json.dumps(data))
        with pytest.raises(IKMemoryError, match=message):
            load_memories(path, {"arm": IKMemory("panda", "arm", limits=(arm.lower, arm.upper))})
    data["arms"][0]["entries"] = None
    path.write_text(json.dumps(data))
    with pytest.raises(IKMemoryError, match="'entries' must be a list"):
        load_memories(path, {"arm": IKMemory("panda", "arm")})


def test_chat_turns_replay_from_where_the_last_turn_left_the_robot(tmp_path):
    said = "pick up the red cup\nput it on the tray\npick up the bottle\nput it on the tray\n"
    chat = run_cli("chat", "--scene", "talos_table", "--json", input=said)
    turns = [json.loads(line) for line in chat.stdout.splitlines()]
    assert [t["record"]["outcome"] for t in turns] == ["success"] * 4
    assert turns[2]["record"]["grasps"][0]["arm"] == "left"  # the bottle on the left, even after the right arm moved
    for i, turn in enumerate(turns):
        path = tmp_path / f"turn{i}.json"
        path.write_text(json.dumps(turn["record"]))
        replayed = run_cli("replay", str(path))
        assert replayed.returncode == 0 and "replayed 3 steps of talos" in replayed.stdout, replayed.stderr


def test_replay_refuses_records_that_disagree_with_themselves(engine, kitchen, tmp_path):
    good = engine.run("pick up the red cup", kitchen).to_dict()

    def broken(change) -> str:
        record = json.loads(json.dumps(good))
        change(record)
        path = tmp_path / "r.json"
        path.write_text(json.dumps(record))
        out = run_cli("replay", str(path))
        assert out.returncode == 2, out.stdout
        assert out.stderr.startswith(f"bt-vla: error: {path}: ")
        return out.stderr

    moves = [i for i, s in enumerate(good["plan"]) if "path" in s]
    assert "path.dt_s must be positive" in broken(lambda r: r["plan"][moves[0]]["path"].update(dt_s=-0.1))
    assert "is not the last waypoint" in broken(lambda r: r["plan"][moves[0]].update(q=[0.0] * 7))
    assert "but the path takes" in broken(lambda r: r["plan"][moves[0]].update(duration_s=100))
    assert "an arm motion without its 'path'" in broken(lambda r: r["plan"][moves[0]].pop("path"))
    assert "must be numbers" in broken(lambda r: r["plan"][moves[0]]["path"]["q"][0].__setitem__(0, "x"))
    wrong = run_cli("replay", "-", "--robot", "ur5", input=json.dumps(good))
    assert wrong.returncode == 2 and "the record was made on 'panda', not 'ur5'" in wrong.stderr
    asked = engine.run("pick up the cup", kitchen).to_dict()
    nothing = run_cli("replay", "-", input=json.dumps(asked))
    assert nothing.returncode == 0 and "nothing to replay" in nothing.stdout


def test_replay_checks_base_drives_against_the_speed_limit(tmp_path):
    record = json.loads(run_cli("run", "pick up the red cup", "--scene", "tiago_far", "--json").stdout)
    nav = next(s for s in record["plan"] if s["action"] == "navigate")
    assert "base at" in run_cli("replay", "-", input=json.dumps(record)).stdout
    nav["duration_s"] = 1.0  # 1.46 m in a second
    fast = run_cli("replay", "-", input=json.dumps(record))
    assert fast.returncode == 2 and "faster than 0.3 m/s" in fast.stderr


def test_a_place_out_of_reach_says_what_the_base_move_ran_into(engine):
    scene = engine.load_scene(SCENES / "tiago_far.yaml")
    r = engine.run("put the red cup on the cabinet", scene)
    assert r.decision == "safety_error"
    assert "from the nearest base placement" in r.safety[-1]["detail"]


def test_robot_option_and_scene_robot_errors_name_the_source(tmp_path):
    empty = run_cli("run", "pick up the red cup", "--scene", "kitchen", "--robot", "")
    assert empty.returncode == 2 and "--robot: needs a robot name" in empty.stderr
    scene = tmp_path / "s.yaml"
    scene.write_text((SCENES / "kitchen.yaml").read_text().replace("name: panda", "name: robby"))
    unknown = run_cli("run", "pick up the red cup", "--scene", str(scene))
    assert unknown.returncode == 2 and f"{scene}: robot: robot 'robby' not found" in unknown.stderr
    other = run_cli("run", "pick up the red cup", "--scene", "kitchen", "--robot", "tiago", "--json")
    assert "the scene was made for panda; tiago stands where it stood" in " ".join(json.loads(other.stdout)["reasons"])
