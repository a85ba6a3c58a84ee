"""The ROS 2 node minus its transport (bt_vla.ros2.DecisionBridge), and bt-vla ros2 where ROS 2 is absent."""

from __future__ import annotations

import importlib.util
import json

import numpy as np
import pytest
import yaml

from bt_vla.ros2 import NOT_INSTALLED, DecisionBridge
from tests.conftest import SCENES, run_cli


@pytest.fixture(scope="module")
def bridge():
    b = DecisionBridge()
    scene = yaml.safe_load((SCENES / "kitchen.yaml").read_text())
    assert b.on_scene(json.dumps(scene)) is None
    return b


def test_an_instruction_gives_the_record_and_the_planned_trajectory(bridge):
    decision = bridge.on_instruction("put the red cup on the tray")
    assert decision.error is None
    record = json.loads(decision.record_json)
    assert record["decision"] == "simple_action" and record["outcome"] == "success"
    trajectory = decision.trajectory
    assert trajectory.joint_names[:7] == tuple(f"panda_joint{i}" for i in range(1, 8))
    assert trajectory.points[0].time_from_start_s == 0.0
    assert trajectory.points[-1].time_from_start_s == pytest.approx(4.2)
    np.testing.assert_allclose(trajectory.points[-1].positions[:7], record["plan"][-1]["q"], atol=1e-4)


def test_the_plan_starts_where_the_joint_state_says_the_arm_is(bridge):
    q = [0.1, -0.6, 0.05, -2.2, 0.0, 1.7, 0.6]
    bridge.on_joint_state([f"panda_joint{i}" for i in range(1, 8)] + ["panda_finger_joint1"], [*q, 0.02])
    decision = bridge.on_instruction("pick up the red cup")
    record = json.loads(decision.record_json)
    np.testing.assert_allclose(record["start"]["q"]["arm"], q)
    np.testing.assert_allclose(decision.trajectory.points[0].positions[:7], q)
    bridge.joints.clear()


def test_a_question_publishes_a_record_and_no_trajectory(bridge):
    decision = bridge.on_instruction("pick up the cup")
    assert json.loads(decision.record_json)["decision"] == "request_clarification"
    assert decision.trajectory is None


def test_bad_input_is_answered_not_raised():
    b = DecisionBridge()
    assert b.on_instruction("pick up the cup").error.startswith("no scene received yet")
    assert b.on_scene("{not json").startswith("scene: not JSON")
    assert "objects[0]" in b.on_scene(json.dumps({"objects": [{"id": "cup"}]}))
    assert b.scene is None  # nothing usable was kept
    scene = yaml.safe_load((SCENES / "kitchen.yaml").read_text())
    b.on_scene(json.dumps(scene))
    assert "empty" in b.on_instruction("   ").error.lower()


@pytest.mark.skipif(importlib.util.find_spec("rclpy") is not None, reason="ROS 2 is installed here")
def test_ros2_command_explains_what_is_missing():
    proc = run_cli("ros2")
    assert proc.returncode == 2 and NOT_INSTALLED in proc.stderr
