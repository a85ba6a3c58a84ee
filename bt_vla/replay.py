"""Replay a decision record's plan on the robot model: the check that a plan means what it says.

Every arm step of a plan carries its exact time-parameterised joint path. Replaying walks those paths
in order and checks that each step starts where the previous one ended, that no waypoint leaves the
joint limits, and that no joint moves faster than its velocity limit between waypoints; it reports the
hand pose reached by each step (forward kinematics, so it needs no trust in the record's numbers).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from bt_vla.errors import ReplayError
from bt_vla.robot import Robot, pose_from_xyz_rpy


@dataclass
class StepReplay:
    action: str
    arm: str
    waypoints: int
    duration_s: float
    peak_speed_ratio: float  # fastest joint speed / its velocity limit, over the step
    hand: list[float]  # hand position at the end of the step (scene frame)


@dataclass
class Replay:
    steps: list[StepReplay] = field(default_factory=list)

    @property
    def duration_s(self) -> float:
        return sum(s.duration_s for s in self.steps)

    @property
    def peak_speed_ratio(self) -> float:
        return max((s.peak_speed_ratio for s in self.steps), default=0.0)


def replay(record: dict[str, Any], robot: Robot, tolerance: float = 1e-9) -> Replay:
    """Walk the plan of ``record`` (a decision record as a dict) on ``robot``; raises ReplayError at the
    first step that jumps, leaves the joint limits or moves a joint faster than its limit."""
    plan = record.get("plan")
    if not isinstance(plan, list):
        raise ReplayError("not a decision record: it has no 'plan' list")
    current = {name: arm.q_home.copy() for name, arm in robot.arms.items()}
    out = Replay()
    for index, step in enumerate(plan):
        where = f"plan step {index + 1} ({step.get('action')})"
        if step.get("action") == "navigate":
            x, y, yaw = step["base"]
            base = robot.base
            robot.set_base(pose_from_xyz_rpy([x, y, float(base.translation[2]), 0.0, 0.0, yaw]))
            out.steps.append(StepReplay("navigate", "base", 0, float(step.get("duration_s", 0.0)), 0.0, [x, y, 0.0]))
            continue
        path = step.get("path")
        if not path:
            continue
        arm_name = step.get("arm", robot.primary.arm_name)
        if arm_name not in robot.arms:
            raise ReplayError(f"{where}: the robot has no arm {arm_name!r}")
        arm = robot.arms[arm_name]
        start = np.array(path["start"], dtype=float)
        waypoints = np.array(path["q"], dtype=float)
        dt = float(path["dt_s"])
        if start.shape != (arm.nq,) or waypoints.ndim != 2 or waypoints.shape[1] != arm.nq:
            raise ReplayError(f"{where}: the path does not have {arm.nq} joint values per waypoint")
        jump = float(np.max(np.abs(start - current[arm_name])))
        if jump > 1e-6:
            raise ReplayError(f"{where}: starts {jump:.2g} rad away from where the last step ended")
        for q in waypoints:
            if not arm.within_limits(q, tol=tolerance):
                raise ReplayError(f"{where}: a waypoint is outside the joint limits: {np.round(q, 4).tolist()}")
        steps = np.diff(np.vstack([start, waypoints]), axis=0)
        speed = np.abs(steps) / dt
        ratio = float(np.max(speed / arm.velocity_limit)) if len(steps) else 0.0
        if ratio > 1.0 + 1e-9:
            raise ReplayError(f"{where}: a joint moves at {ratio:.0%} of its velocity limit")
        current[arm_name] = waypoints[-1]
        hand = arm.ee_pose(waypoints[-1]).translation
        out.steps.append(
            StepReplay(
                str(step.get("action")),
                arm_name,
                len(waypoints),
                len(waypoints) * dt,
                ratio,
                [round(float(v), 4) for v in hand],
            )
        )
    return out
