"""A plan as the plain data of ROS 2 messages (JointState samples, a JointTrajectory), with no ROS import.

Both the bag export (``bt-vla export --bag``, through rosbags) and the ROS 2 node (``bt_vla.ros2``,
through rclpy) build their messages from these, so everything but the transport is tested without ROS.
Joint names and values are the robot's full model (every one-axis joint, fingers included), sampled from
the playback timeline: the record's planned joint paths at real speed.
"""

from __future__ import annotations

from dataclasses import dataclass

from bt_vla.playback.timeline import Timeline
from bt_vla.robot import Robot

TOPICS = {
    "instruction": ("/bt_vla/instruction", "std_msgs/msg/String"),
    "decision": ("/bt_vla/decision", "std_msgs/msg/String"),
    "joint_states": ("/joint_states", "sensor_msgs/msg/JointState"),
    "trajectory": ("/bt_vla/planned_trajectory", "trajectory_msgs/msg/JointTrajectory"),
}


@dataclass(frozen=True)
class TrajectoryPoint:
    time_from_start_s: float
    positions: tuple[float, ...]


@dataclass(frozen=True)
class Trajectory:
    joint_names: tuple[str, ...]
    points: tuple[TrajectoryPoint, ...]


def joint_names(robot: Robot) -> tuple[str, ...]:
    model = robot.full_model
    return tuple(model.names[j] for j in range(1, model.njoints) if model.joints[j].nq == 1)


def planned_trajectory(timeline: Timeline, robot: Robot) -> Trajectory:
    """Every frame of the timeline as a point (the first at 0 s: where the plan starts)."""
    model = robot.full_model
    index = [model.joints[j].idx_q for j in range(1, model.njoints) if model.joints[j].nq == 1]
    points = tuple(
        TrajectoryPoint(float(frame.t), tuple(float(frame.q[i]) for i in index)) for frame in timeline.frames
    )
    return Trajectory(joint_names(robot), points)


def split_seconds(t: float) -> tuple[int, int]:
    """(sec, nanosec) of a time in seconds, as builtin_interfaces wants it."""
    total = round(t * 1e9)
    return total // 1_000_000_000, total % 1_000_000_000
