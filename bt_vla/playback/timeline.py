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

MAX_MOTION_S = 3600.0  # an hour of motion at 30 frames a second is ~100k frames: beyond that, refuse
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
    gone: tuple[str, ...] = ()  # handed over in an earlier turn: not drawn
    released_by: dict[str, str] = field(default_factory=dict)  # object -> the step that let go of it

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
    disagrees with itself is refused here with the replay's message rather than drawn wrongly. A record
    from a conversation starts where the last turn left things (its ``start`` says which objects stand
    elsewhere, which were handed over, and what is already in the hand).
    """
    if fps <= 0 or gripper_s < 0:
        raise PlaybackError(f"fps must be positive and gripper_s not negative (got {fps}, {gripper_s})")
    state, gone = _initial_state(record, robot, scene)
    start_base = robot.base
    try:
        replay(record, robot)
    finally:
        robot.set_base(start_base)
    model = robot.full_model
    data = model.createData()
    by_id = {o.id: o for o in scene.objects}
    segments: list[tuple[Span, _Apply]] = []
    t = 0.0
    moved = [object_id for object_id, _ in state.held.values()]
    holding = {arm: object_id for arm, (object_id, _) in state.held.items()}
    released_by: dict[str, str] = {}
    for index, step in enumerate(record.get("plan") or []):
        action = str(step.get("action"))
        where = f"plan step {index + 1} ({action})"
        arm_name = str(step.get("arm") or robot.primary.arm_name)
        if arm_name not in robot.arms:
            raise PlaybackError(f"{where}: {robot.name} has no arm {arm_name!r} (arms: {', '.join(robot.arms)})")
        target = step.get("target")
        if action == "navigate":
            duration, apply = float(step.get("duration_s") or 0.0), _drive(step)
            if duration < 0:
                raise PlaybackError(f"{where}: duration_s must not be negative, got {duration}")
        elif step.get("path"):
            duration, apply = _arm_motion(step, robot, arm_name)
        elif action in GRASPING:
            if target not in by_id or target in gone:
                raise PlaybackError(f"{where}: the scene has no object {target!r}")
            if target not in moved:
                moved.append(str(target))
            holding[arm_name] = str(target)
            width = min(by_id[target].size[0], by_id[target].size[1])
            duration, apply = gripper_s, _fingers(robot, data, arm_name, width, grasp=str(target))
        elif action in OPENING:
            if arm_name in holding:
                released_by[holding.pop(arm_name)] = action
            duration, apply = gripper_s, _fingers(robot, data, arm_name, robot.arms[arm_name].gripper.max_opening_m)
        else:  # a step that moves nothing (hold_position, ...) still shows in the caption, for an instant
            duration, apply = 0.0, lambda s, _f: s
        span = Span(index, action, str(target) if target is not None else None, t, t + duration)
        segments.append((span, apply))
        t += duration
        if not math.isfinite(t) or t > MAX_MOTION_S:
            raise PlaybackError(f"{where}: the plan runs past {MAX_MOTION_S:.0f} s of motion; not drawn")
    for object_id in moved:
        if object_id not in state.objects:
            state.objects[object_id] = pin.SE3(np.eye(3), np.array(by_id[object_id].position, dtype=float))
    frames = _sample(segments, state, fps, model, data, robot)
    return Timeline(frames, [span for span, _ in segments], fps, tuple(moved), gone, released_by)


def _numbers(value: Any, lengths: tuple[int, ...], what: str) -> np.ndarray:
    try:
        out = np.array(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise PlaybackError(f"start: {what} must be numbers") from exc
    if out.ndim != 1 or len(out) not in lengths or not np.all(np.isfinite(out)):
        raise PlaybackError(f"start: {what} must be {' or '.join(map(str, lengths))} finite numbers")
    return out


def _initial_state(record: dict[str, Any], robot: Robot, scene: Scene) -> tuple[_State, tuple[str, ...]]:
    start = record.get("start") or {}
    if not isinstance(start, dict):
        raise PlaybackError("start: must be an object")
    q = robot.q_home_full.copy()
    arm_q = start.get("q") or {}
    if not isinstance(arm_q, dict):
        raise PlaybackError("start: q must map arm names to joint values")
    for name in arm_q:
        if name not in robot.arms:
            raise PlaybackError(f"start: q: {robot.name} has no arm {name!r} (arms: {', '.join(robot.arms)})")
    for index, (name, arm) in enumerate(robot.arms.items()):
        values = _numbers(arm_q[name], (arm.nq,), f"q of arm {name!r}") if name in arm_q else arm.q_home
        q[robot.models.arms[index][1]] = values
    base = pose_from_xyz_rpy(list(_numbers(start["base"], (3, 6), "base"))) if start.get("base") else robot.base
    opening = {name: _opening_of(robot, a.gripper.joints, a.gripper.max_opening_m, q) for name, a in robot.arms.items()}
    state = _State(q, base, opening)
    ids = {o.id for o in scene.objects}
    for object_id, position in (start.get("objects") or {}).items():
        if object_id not in ids:
            raise PlaybackError(f"start: objects: the scene has no object {object_id!r}")
        state.objects[object_id] = pin.SE3(np.eye(3), _numbers(position, (3,), f"objects.{object_id}"))
    gone = tuple(str(g) for g in start.get("gone") or [])
    held = start.get("held")
    if held:
        object_id, arm_name = held.get("object"), held.get("arm") or robot.primary.arm_name
        if object_id not in ids or arm_name not in robot.arms:
            raise PlaybackError(f"start: held: no object {object_id!r} in the scene or no arm {arm_name!r}")
        offset = _numbers(held.get("offset"), (3,), "held.offset")
        state.held[arm_name] = (object_id, pin.SE3(np.eye(3), offset))
        state.opening[arm_name] = min(scene.get(object_id).size[:2])
        _set_fingers(robot, arm_name, state.opening[arm_name], state.q)
    return state, gone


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
