"""The ROS 2 node for real (opt-in: ``make test-ros2``): bt-vla ros2 in a child process, and a test node
that publishes a scene, a joint state and an instruction and receives the decision and the trajectory.

Skipped unless rclpy imports, which it does only in ``make test-ros2`` (unofficial ROS wheels in their own
venv, run inside a private network namespace with loopback only).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

rclpy = pytest.importorskip("rclpy")

ROOT = Path(__file__).resolve().parents[2]


def test_the_node_decides_an_instruction_and_publishes_the_trajectory():
    from sensor_msgs.msg import JointState
    from std_msgs.msg import String
    from trajectory_msgs.msg import JointTrajectory

    # the child finds the ROS wheels the way this process did (make test-ros2 names their site folder)
    start = (
        "import os, site, sys; site.addsitedir(os.environ.get('BT_VLA_ROS2_SITE', '')); "
        f"sys.argv = ['bt-vla', 'ros2']; sys.path.insert(0, {str(ROOT)!r}); "
        "from bt_vla.cli import main; sys.exit(main())"
    )
    node_process = subprocess.Popen(
        [sys.executable, "-c", start], env=dict(os.environ), stderr=subprocess.PIPE, text=True
    )
    rclpy.init()
    probe = rclpy.create_node("bt_vla_probe")
    got: dict[str, object] = {}
    probe.create_subscription(String, "decision", lambda m: got.setdefault("decision", m.data), 10)
    probe.create_subscription(JointTrajectory, "planned_trajectory", lambda m: got.setdefault("trajectory", m), 10)
    scene_pub = probe.create_publisher(String, "scene", 10)
    joints_pub = probe.create_publisher(JointState, "joint_states", 10)
    instruction_pub = probe.create_publisher(String, "instruction", 10)
    scene = json.dumps(yaml.safe_load((ROOT / "scenes" / "kitchen.yaml").read_text()))
    q = [0.1, -0.6, 0.05, -2.2, 0.0, 1.7, 0.6]
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and "decision" not in got:
            if node_process.poll() is not None:
                pytest.fail(f"bt-vla ros2 exited: {node_process.stderr.read()}")
            scene_pub.publish(String(data=scene))
            joints_pub.publish(JointState(name=[f"panda_joint{i}" for i in range(1, 8)], position=q))
            time.sleep(0.3)
            instruction_pub.publish(String(data="pick up the red cup"))
            for _ in range(10):
                rclpy.spin_once(probe, timeout_sec=0.1)
        for _ in range(20):
            if "trajectory" in got:
                break
            rclpy.spin_once(probe, timeout_sec=0.1)
    finally:
        probe.destroy_node()
        rclpy.shutdown()
        node_process.terminate()
        node_process.wait(timeout=10)
    record = json.loads(got["decision"])
    assert record["decision"] == "simple_action" and record["targets"] == ["red_cup"]
    assert record["start"]["q"]["arm"] == pytest.approx(q)
    trajectory = got["trajectory"]
    assert list(trajectory.joint_names)[:7] == [f"panda_joint{i}" for i in range(1, 8)]
    assert list(trajectory.points[0].positions)[:7] == pytest.approx(q)
