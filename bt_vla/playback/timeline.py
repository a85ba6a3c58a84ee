"""A decision record's plan as motion over time: joints, base, fingers and the objects the robot carries.

Each arm motion in a record is an exact time-parameterised joint path and each drive is a base goal
with its duration, so the timeline plays them at real speed. Finger motions (open, close, release,
hand-over) have no duration in the plan; they are shown over ``gripper_s``. An object the hand closes on
rides with the end-effector frame until the hand opens again. Sampling at a fixed frame rate gives the
keyframes a viewer animates; between a path's waypoints the joints move linearly, as the plan does.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pinocchio as pin

from bt_vla.errors import PlaybackError
from bt_vla.replay import replay
from bt_vla.robot import Robot, pose_from_xyz_rpy
from bt_vla.scene import Scene

GRASPING = ("close_gripper",)
OPENING = ("open_gripper", "release", "hand_over")


@dataclass(frozen=True)
class Span:
    """When one plan step plays: the viewer's caption and the tests' "mid-plan" come from these."""

    index: int
    action: str
    target: str | None
    start_s: float
    end_s: float


@dataclass(frozen=True)
class Frame:
    t: float
    base: pin.SE3  # the robot base in the scene frame
    q: np.ndarray  # configuration of the robot's full model (every joint, fingers included)
    objects: dict[str, pin.SE3]  # scene pose of every object the plan moves
    step: int  # index of the plan step playing (-1 before the first)


@dataclass
class Timeline:
    frames: list[Frame]
    spans: list[Span]
    fps: int
    moved: tuple[str, ...]  # objects the plan carries, in the order it grasps them

    @property
    def duration_s(self) -> float:
        return self.spans[-1].end_s if self.spans else 0.0

    def span_at(self, t: float) -> Span | None:
        return next((s for s in self.spans if s.start_s <= t < s.end_s), None)


@dataclass
class _State:
    q: np.ndarray
    base: pin.SE3
    opening: dict[str, float]  # per arm, metres between the fingers
    held: dict[str, tuple[str, pin.SE3]] = field(default_factory=dict)  # arm -> (object, pose in hand frame)
    objects: dict[str, pin.SE3] = field(default_factory=dict)

    def copy(self) -> _State:
        return _State(self.q.copy(), self.base, dict(self.opening), dict(self.held), dict(self.objects))


_Apply = Callable[[_State, float], _State]  # (state before the step, fraction done) -> state at that point


def build_timeline(
    record: dict[str, Any], robot: Robot, scene: Scene, fps: int = 30, gripper_s: float = 0.5
) -> Timeline:
    """The plan of ``record`` on ``robot`` in ``scene``, sampled at ``fps``.

    The record is first replayed (``bt_vla.replay``), so a plan that jumps, leaves the joint limits or
    disagrees with itself is refused here with the replay's message rather than drawn wrongly.
    """
    if fps <= 0 or gripper_s < 0:
        raise PlaybackError(f"fps must be positive and gripper_s not negative (got {fps}, {gripper_s})")
    start_base = robot.base
    try:
        replay(record, robot)
    finally:
        robot.set_base(start_base)
    model = robot.full_model
    data = model.createData()
    by_id = {o.id: o for o in scene.objects}
    state = _initial_state(record, robot)
    steps = record.get("plan") or []
    segments: list[tuple[Span, _Apply]] = []
    t = 0.0
    moved: list[str] = []
    for index, step in enumerate(steps):
        action = str(step.get("action"))
        arm_name = str(step.get("arm") or robot.primary.arm_name)
        target = step.get("target")
        if action == "navigate":
            duration, apply = float(step.get("duration_s") or 0.0), _drive(step)
        elif step.get("path"):
            duration, apply = _arm_motion(step, robot, arm_name)
        elif action in GRASPING:
            if target not in by_id:
                raise PlaybackError(f"plan step {index + 1} ({action}): the scene has no object {target!r}")
            if target not in moved:
                moved.append(str(target))
            width = min(by_id[target].size[0], by_id[target].size[1])
            duration, apply = gripper_s, _fingers(robot, data, arm_name, width, grasp=str(target))
        elif action in OPENING:
            duration, apply = gripper_s, _fingers(robot, data, arm_name, robot.arms[arm_name].gripper.max_opening_m)
        else:  # a step that moves nothing (hold_position, ...) still shows in the caption, for an instant
            duration, apply = 0.0, lambda s, _f: s
        span = Span(index, action, str(target) if target is not None else None, t, t + duration)
        segments.append((span, apply))
        t += duration
    for object_id in moved:
        state.objects[object_id] = pin.SE3(np.eye(3), np.array(by_id[object_id].position, dtype=float))
    frames = _sample(segments, state, fps, model, data, robot)
    return Timeline(frames, [span for span, _ in segments], fps, tuple(moved))


def _initial_state(record: dict[str, Any], robot: Robot) -> _State:
    q = robot.q_home_full.copy()
    start = record.get("start") or {}
    for index, (name, arm) in enumerate(robot.arms.items()):
        arm_q = np.array((start.get("q") or {}).get(name, arm.q_home), dtype=float)
        q[robot.models.arms[index][1]] = arm_q
    base = pose_from_xyz_rpy(start["base"]) if start.get("base") is not None else robot.base
    opening = {}
    for name, arm in robot.arms.items():
        opening[name] = _opening_of(robot, arm.gripper.joints, arm.gripper.max_opening_m, q)
    return _State(q, base, opening)


def _opening_of(robot: Robot, joints: tuple[str, ...], max_opening: float, q: np.ndarray) -> float:
    if not joints:
        return max_opening
    model = robot.full_model
    fractions = []
    for name in joints:
        i = model.joints[model.getJointId(name)].idx_q
        lo, hi = model.lowerPositionLimit[i], model.upperPositionLimit[i]
        fractions.append(0.0 if hi <= lo else (q[i] - lo) / (hi - lo))
    return float(np.clip(np.mean(fractions), 0.0, 1.0) * max_opening)


def _set_fingers(robot: Robot, arm_name: str, opening: float, q: np.ndarray) -> None:
    gripper = robot.arms[arm_name].gripper
    model = robot.full_model
    fraction = float(np.clip(opening / gripper.max_opening_m, 0.0, 1.0))
    for name in gripper.joints:  # open = the upper limit, as the collision model has it
        i = model.joints[model.getJointId(name)].idx_q
        q[i] = model.lowerPositionLimit[i] + fraction * (model.upperPositionLimit[i] - model.lowerPositionLimit[i])


def _arm_motion(step: dict[str, Any], robot: Robot, arm_name: str) -> tuple[float, _Apply]:
    path = step["path"]
    dt = float(path["dt_s"])
    waypoints = np.vstack([np.array(path["start"], dtype=float), np.array(path["q"], dtype=float)])
    index = robot.models.arms[list(robot.arms).index(arm_name)][1]
    duration = dt * (len(waypoints) - 1)

    def apply(state: _State, fraction: float) -> _State:
        x = fraction * (len(waypoints) - 1)
        k = min(int(x), len(waypoints) - 2)
        arm_q = waypoints[k] + (x - k) * (waypoints[k + 1] - waypoints[k])
        out = state.copy()
        out.q[index] = arm_q
        return out

    return duration, apply


def _drive(step: dict[str, Any]) -> _Apply:
    goal = [float(v) for v in step["base"]]

    def apply(state: _State, fraction: float) -> _State:
        r = state.base.rotation
        x0, y0, z = (float(v) for v in state.base.translation)
        yaw0 = math.atan2(r[1, 0], r[0, 0])
        turn = math.remainder(goal[2] - yaw0, math.tau)
        out = state.copy()
        out.base = pose_from_xyz_rpy(
            [x0 + fraction * (goal[0] - x0), y0 + fraction * (goal[1] - y0), z, 0.0, 0.0, yaw0 + fraction * turn]
        )
        return out

    return apply


def _fingers(robot: Robot, data: pin.Data, arm_name: str, goal: float, grasp: str | None = None) -> _Apply:
    model = robot.full_model
    frame = model.getFrameId(robot.arms[arm_name].arm.end_effector)

    def apply(state: _State, fraction: float) -> _State:
        out = state.copy()
        start = state.opening[arm_name]
        out.opening[arm_name] = start + fraction * (goal - start)
        _set_fingers(robot, arm_name, out.opening[arm_name], out.q)
        if fraction >= 1.0:
            if grasp is None:
                out.held.pop(arm_name, None)  # the object stays where the hand let go of it
            else:
                hand = _hand_pose(model, data, frame, out)
                out.held[arm_name] = (grasp, hand.inverse() * out.objects[grasp])
        return out

    return apply


def _hand_pose(model: pin.Model, data: pin.Data, frame: int, state: _State) -> pin.SE3:
    pin.framesForwardKinematics(model, data, state.q)
    return state.base * data.oMf[frame]


def _sample(
    segments: list[tuple[Span, _Apply]], state: _State, fps: int, model: pin.Model, data: pin.Data, robot: Robot
) -> list[Frame]:
    frames: list[Frame] = []
    frames_of = {name: model.getFrameId(arm.arm.end_effector) for name, arm in robot.arms.items()}

    def snapshot(t: float, s: _State, step: int) -> Frame:
        objects = dict(s.objects)
        for arm_name, (object_id, in_hand) in s.held.items():
            objects[object_id] = _hand_pose(model, data, frames_of[arm_name], s) * in_hand
        return Frame(t, s.base, s.q.copy(), objects, step)

    k = 0
    for span, apply in segments:
        while span.end_s > span.start_s and k / fps < span.end_s - 1e-9:
            fraction = (k / fps - span.start_s) / (span.end_s - span.start_s)
            frames.append(snapshot(k / fps, apply(state, max(0.0, fraction)), span.index))
            k += 1
        state = apply(state, 1.0)
        # carried objects are committed at their place so an open hand leaves them there
        for arm_name, (object_id, in_hand) in list(state.held.items()):
            state.objects[object_id] = _hand_pose(model, data, frames_of[arm_name], state) * in_hand
    end = segments[-1][0].end_s if segments else 0.0
    frames.append(snapshot(end, state, len(segments) - 1))
    return frames
