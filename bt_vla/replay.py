"""Replay a decision record's plan on the robot model: the check that a plan means what it says.

Every arm step of a plan carries its exact time-parameterised joint path, and the record says where the
plan starts (``start``: the base pose and each arm's joints, which in a conversation is where the last
turn left the robot). Replaying walks the paths in order and checks that each starts where the previous
one ended, that its joint target is its last waypoint, that no waypoint leaves the joint limits and no
joint moves faster than its velocity limit, and that each base drive is no faster than the base's speed
limit. It reports the hand position each step reaches by forward kinematics, so it needs no trust in
the record's numbers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from bt_vla.errors import ReplayError
from bt_vla.robot import Robot, pose_from_xyz_rpy

ARM_MOTIONS = ("move_to", "lift", "place", "retreat")  # actions that move the arm (the rest move fingers only)


@dataclass
class StepReplay:
    action: str
    part: str  # the arm that moved, or "base"
    waypoints: int
    duration_s: float
    peak_speed_ratio: float  # fastest joint (or base) speed / its limit, over the step
    reached: list[float]  # hand position at the end (scene frame); for a drive, the base [x, y, yaw]


@dataclass
class Replay:
    steps: list[StepReplay] = field(default_factory=list)

    @property
    def duration_s(self) -> float:
        return sum(s.duration_s for s in self.steps)

    @property
    def peak_speed_ratio(self) -> float:
        return max((s.peak_speed_ratio for s in self.steps), default=0.0)


def _array(value: Any, where: str, what: str) -> np.ndarray:
    try:
        out = np.array(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ReplayError(f"{where}: {what} must be numbers") from exc
    if not np.all(np.isfinite(out)):
        raise ReplayError(f"{where}: {what} must be finite numbers")
    return out


def replay(record: dict[str, Any], robot: Robot, tolerance: float = 1e-9) -> Replay:
    """Walk the plan of ``record`` (a decision record as a dict) on ``robot``; raises ReplayError at the
    first step that jumps, leaves the joint limits, disagrees with itself or moves faster than allowed."""
    plan = record.get("plan")
    if not isinstance(plan, list):
        raise ReplayError("not a decision record: it has no 'plan' list")
    if record.get("robot") not in (None, robot.name):
        raise ReplayError(f"the record was made on {record['robot']!r}, not {robot.name!r}")
    start = record.get("start") or {}
    current = {name: arm.q_home.copy() for name, arm in robot.arms.items()}
    for name, q in (start.get("q") or {}).items():
        if name not in robot.arms:
            raise ReplayError(f"start: the robot has no arm {name!r}")
        current[name] = _array(q, "start", f"the joints of arm {name!r}")
    if start.get("base") is not None:
        robot.set_base(pose_from_xyz_rpy(list(_array(start["base"], "start", "base"))))
    out = Replay()
    for index, step in enumerate(plan):
        if not isinstance(step, dict):
            raise ReplayError(f"plan step {index + 1}: must be an object")
        action = str(step.get("action"))
        where = f"plan step {index + 1} ({action})"
        if action == "navigate":
            out.steps.append(_drive(step, robot, where))
            continue
        path = step.get("path")
        if not path:
            if action in ARM_MOTIONS:
                raise ReplayError(f"{where}: an arm motion without its 'path'")
            continue
        arm_name = step.get("arm", robot.primary.arm_name)
        if arm_name not in robot.arms:
            raise ReplayError(f"{where}: the robot has no arm {arm_name!r}")
        arm = robot.arms[arm_name]
        if not isinstance(path, dict) or not {"dt_s", "start", "q"} <= set(path):
            raise ReplayError(f"{where}: 'path' needs dt_s, start and q")
        start_q = _array(path["start"], where, "path.start")
        waypoints = _array(path["q"], where, "path.q")
        dt = float(_array(path["dt_s"], where, "path.dt_s"))
        if dt <= 0:
            raise ReplayError(f"{where}: path.dt_s must be positive, got {dt}")
        if start_q.shape != (arm.nq,) or waypoints.ndim != 2 or waypoints.shape[1] != arm.nq or not len(waypoints):
            raise ReplayError(f"{where}: the path does not have {arm.nq} joint values per waypoint")
        jump = float(np.max(np.abs(start_q - current[arm_name])))
        if jump > 1e-6:
            raise ReplayError(f"{where}: starts {jump:.2g} rad away from where the last step ended")
        target = step.get("q")
        if target is not None and float(np.max(np.abs(_array(target, where, "q") - waypoints[-1]))) > 1e-5:
            raise ReplayError(f"{where}: its joint target 'q' is not the last waypoint of its path")
        duration = len(waypoints) * dt
        if "duration_s" in step and abs(float(step["duration_s"]) - duration) > 1e-6:
            raise ReplayError(f"{where}: duration_s {step['duration_s']} but the path takes {duration:.3f} s")
        for q in waypoints:
            if not arm.within_limits(q, tol=tolerance):
                raise ReplayError(f"{where}: a waypoint is outside the joint limits: {np.round(q, 4).tolist()}")
        speed = np.abs(np.diff(np.vstack([start_q, waypoints]), axis=0)) / dt
        ratio = float(np.max(speed / arm.velocity_limit))
        if ratio > 1.0 + 1e-9:
            raise ReplayError(f"{where}: a joint moves at {ratio:.0%} of its velocity limit")
        current[arm_name] = waypoints[-1]
        hand = arm.ee_pose(waypoints[-1]).translation
        out.steps.append(
            StepReplay(action, arm_name, len(waypoints), duration, ratio, [round(float(v), 4) for v in hand])
        )
    return out


def _drive(step: dict[str, Any], robot: Robot, where: str) -> StepReplay:
    mobile = robot.config.mobile_base
    if mobile is None:
        raise ReplayError(f"{where}: {robot.name} has no mobile base")
    goal = _array(step.get("base"), where, "base")
    if goal.shape != (3,):
        raise ReplayError(f"{where}: base must be [x, y, yaw]")
    duration = float(_array(step.get("duration_s", 0.0), where, "duration_s"))
    x0, y0 = float(robot.base.translation[0]), float(robot.base.translation[1])
    distance = math.hypot(goal[0] - x0, goal[1] - y0)
    ratio = distance / (mobile.speed_mps * duration) if duration > 0 else (math.inf if distance > 1e-9 else 0.0)
    if ratio > 1.0 + 1e-9:
        raise ReplayError(f"{where}: drives {distance:.2f} m in {duration:.1f} s, faster than {mobile.speed_mps} m/s")
    z = float(robot.base.translation[2])
    robot.set_base(pose_from_xyz_rpy([float(goal[0]), float(goal[1]), z, 0.0, 0.0, float(goal[2])]))
    return StepReplay("navigate", "base", 0, duration, ratio, [round(float(v), 4) for v in goal])
