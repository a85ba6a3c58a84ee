"""A ROS 2 node over the engine: instructions and scenes in, decision records and planned trajectories out.

``DecisionBridge`` is everything the node does except the transport, and needs no ROS: it keeps the
latest scene (a JSON string in the DESIGN.md scene format) and joint state, decides each instruction
with the same engine as the CLI, starting the arm where the joint state says it is, and returns the
record (JSON) and the planned trajectory (``bt_vla.ros_messages``). ``main`` wraps it in an rclpy node:

    subscribes  instruction (std_msgs/String), scene (std_msgs/String, JSON), joint_states (sensor_msgs/JointState)
    publishes   decision (std_msgs/String, the record as JSON), planned_trajectory (trajectory_msgs/JointTrajectory)
    parameters  robot, rules_dir, trees_dir (empty: the bundled ones)

Run it with ``bt-vla ros2`` in a shell where ROS 2 (Humble or newer) is sourced.
"""

from __future__ import annotations

import json
import sys
from dataclasses import dataclass
from typing import Any

import numpy as np

from bt_vla.errors import BtVlaError
from bt_vla.ros_messages import Trajectory, planned_trajectory

NOT_INSTALLED = (
    "bt-vla ros2 needs ROS 2's rclpy, which is not importable here. Source your ROS 2 installation "
    "(Humble or newer), e.g. 'source /opt/ros/jazzy/setup.bash', in this shell, with bt-vla installed in the "
    "same Python, then run it again. Everything else in bt-vla works without ROS (bags: bt-vla export --bag)."
)


@dataclass
class Decision:
    record_json: str | None  # None when the instruction could not be decided at all
    trajectory: Trajectory | None  # None when nothing moves
    error: str | None = None


class DecisionBridge:
    def __init__(self, robot: str | None = None, rules_dir: str | None = None, trees_dir: str | None = None):
        from bt_vla.engine import Engine

        self.engine = Engine(rules_dir=rules_dir or None, trees_dir=trees_dir or None, robot=robot or None)
        self.scene: Any = None
        self.joints: dict[str, float] = {}

    def on_scene(self, text: str) -> str | None:
        """Keep a new scene; returns an error message (and keeps the old scene) if it is unusable."""
        try:
            data = json.loads(text)
        except json.JSONDecodeError as exc:
            return f"scene: not JSON: {exc.msg} at line {exc.lineno}"
        except RecursionError:
            return "scene: nested too deeply to read"
        try:
            self.scene = self.engine.scene_from_dict(data, source="scene topic")
        except BtVlaError as exc:
            return str(exc)
        return None

    def on_joint_state(self, names: list[str], positions: list[float]) -> None:
        self.joints.update({str(n): float(p) for n, p in zip(names, positions, strict=False) if np.isfinite(p)})

    def on_instruction(self, text: str) -> Decision:
        if self.scene is None:
            return Decision(None, None, "no scene received yet: publish one on the scene topic first")
        from bt_vla.playback.timeline import build_timeline

        try:
            robot, _ = self.engine.robot_for(self.scene)
            memory = self._start_memory(robot)
            record = self.engine.run(text, self.scene, memory)
        except BtVlaError as exc:
            return Decision(None, None, str(exc))
        data = record.to_dict()
        trajectory = None
        if any(step.get("path") or step.get("action") == "navigate" for step in data["plan"]):
            trajectory = planned_trajectory(build_timeline(data, robot, self.scene), robot)
        return Decision(record.to_json(indent=None), trajectory)

    def _start_memory(self, robot: Any) -> Any:
        """Start the arm where the latest joint state has it (joints it does not name stay at home)."""
        from bt_vla.memory import Memory

        arm = robot.primary
        if not self.joints or not any(name in self.joints for name in arm.joint_names):
            return None
        q = [self.joints.get(name, float(home)) for name, home in zip(arm.joint_names, arm.q_home, strict=True)]
        q = list(np.clip(q, arm.lower, arm.upper))
        return Memory(q=[float(v) for v in q], arm=arm.arm_name)


def main(argv: list[str] | None = None) -> int:
    try:
        import rclpy
        from rclpy.node import Node
        from sensor_msgs.msg import JointState
        from std_msgs.msg import String
        from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint
    except ImportError:
        print(f"bt-vla: error: {NOT_INSTALLED}", file=sys.stderr)
        return 2
    from builtin_interfaces.msg import Duration

    from bt_vla.ros_messages import split_seconds

    rclpy.init(args=argv)

    class DecisionNode(Node):
        def __init__(self) -> None:
            super().__init__("bt_vla")
            robot = self.declare_parameter("robot", "").value
            rules = self.declare_parameter("rules_dir", "").value
            trees = self.declare_parameter("trees_dir", "").value
            self.bridge = DecisionBridge(robot, rules, trees)
            self.decisions = self.create_publisher(String, "decision", 10)
            self.trajectories = self.create_publisher(JointTrajectory, "planned_trajectory", 10)
            self.create_subscription(String, "scene", self.scene, 10)
            self.create_subscription(JointState, "joint_states", self.joint_state, 10)
            self.create_subscription(String, "instruction", self.instruction, 10)
            self.get_logger().info("bt_vla ready: waiting for a scene and instructions")

        def scene(self, msg: Any) -> None:
            error = self.bridge.on_scene(msg.data)
            if error:
                self.get_logger().error(error)

        def joint_state(self, msg: Any) -> None:
            self.bridge.on_joint_state(list(msg.name), list(msg.position))

        def instruction(self, msg: Any) -> None:
            decision = self.bridge.on_instruction(msg.data)
            if decision.error:
                self.get_logger().error(decision.error)
                self.decisions.publish(String(data=json.dumps({"instruction": msg.data, "error": decision.error})))
                return
            self.decisions.publish(String(data=decision.record_json))
            if decision.trajectory is not None:
                out = JointTrajectory(joint_names=list(decision.trajectory.joint_names))
                out.header.stamp = self.get_clock().now().to_msg()
                for p in decision.trajectory.points:
                    sec, nanosec = split_seconds(p.time_from_start_s)
                    out.points.append(
                        JointTrajectoryPoint(
                            positions=list(p.positions), time_from_start=Duration(sec=sec, nanosec=nanosec)
                        )
                    )
                self.trajectories.publish(out)

    node = DecisionNode()
    try:
        rclpy.spin(node)
    except KeyboardInterrupt:
        pass
    finally:
        node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()
    return 0
