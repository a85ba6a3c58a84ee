"""Action leaves: multi-tick motions of the simulated robot, each adding a step to the plan.

Every action must sit under a ``safety`` decorator (the loader refuses trees where one does not).
Motions interpolate joints linearly at ``velocity_scale`` of the URDF limits, one waypoint per tick.
"""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np
import pinocchio as pin
from py_trees.common import Status

from bt_vla.nodes.base import Leaf
from bt_vla.nodes.registry import Param, register
from bt_vla.robot import MobileBaseConfig, floor_pose


def base_path(start: pin.SE3, goal: pin.SE3, mobile: MobileBaseConfig, scale: float, tick: float) -> list[pin.SE3]:
    """Turn toward the goal, drive straight, turn to the goal heading: one base pose per tick, at
    ``scale`` of the base's speed limits."""
    x0, y0, yaw0 = floor_pose(start)
    x1, y1, yaw1 = floor_pose(goal)
    z = float(start.translation[2])
    distance = math.hypot(x1 - x0, y1 - y0)
    heading = math.atan2(y1 - y0, x1 - x0) if distance > 1e-6 else yaw0
    poses: list[tuple[float, float, float]] = []

    def turn(x: float, y: float, a: float, b: float) -> None:
        delta = math.atan2(math.sin(b - a), math.cos(b - a))
        steps = math.ceil(abs(delta) / (mobile.turn_speed_radps * scale * tick))
        poses.extend((x, y, a + delta * k / steps) for k in range(1, steps + 1))

    turn(x0, y0, yaw0, heading)
    steps = math.ceil(distance / (mobile.speed_mps * scale * tick))
    poses.extend((x0 + (x1 - x0) * k / steps, y0 + (y1 - y0) * k / steps, heading) for k in range(1, steps + 1))
    turn(x1, y1, heading, yaw1)
    return [pin.SE3(pin.rpy.rpyToMatrix(0.0, 0.0, yaw), np.array([x, y, z])) for x, y, yaw in poses] or [goal]


class Action(Leaf):
    """Runs over several ticks along ``self.path_q`` (joint waypoints) or ``self.gripper_path``."""

    def start(self) -> None:
        self.waypoints: list[np.ndarray] = []
        self.gripper_path: list[float] = []
        self.base_path: list[pin.SE3] = []
        self.prepare()
        self.ctx.plan.append(self.plan_entry())

    def prepare(self) -> None:
        """Compute the waypoints; raise or set ``self.cannot`` to refuse."""

    def plan_entry(self) -> dict[str, Any]:
        """The plan step: the joint target ``q`` (rounded for reading) and, for arm motions, the exact
        time-parameterised ``path`` (one waypoint per ``dt_s``, within the velocity limits) to replay."""
        world = self.ctx.world
        q = self.waypoints[-1] if self.waypoints else world.q
        entry: dict[str, Any] = {
            "action": self.node_type,
            "target": self.plan_target(),
            "params": {k: v for k, v in self.params.items() if v is not None},
            "q": [round(float(v), 5) for v in q],
        }
        if len(world.robot.arms) > 1:
            entry["arm"] = world.arm.arm_name
        if self.waypoints:
            tick = self.ctx.rules.motion.tick_s
            entry["path"] = {
                "dt_s": tick,
                "start": [float(v) for v in world.q],
                "q": [[float(v) for v in w] for w in self.waypoints],
            }
            entry["duration_s"] = round(len(self.waypoints) * tick, 6)
        return entry

    def plan_target(self) -> str | None:
        symbol = self.params.get("object")
        if symbol and symbol in self.ctx.bindings:
            return self.ctx.bindings[symbol]
        held = self.ctx.world.held
        return held.object_id if held else self.ctx.bindings.get("target")

    def step(self) -> Status:
        world = self.ctx.world
        self.ctx.action_ticks.append((self.ctx.tick, self.path, world.estop, self.ctx.violation is not None))
        if world.fault == "exception":
            world.fault = None
            raise RuntimeError("injected fault: the action's driver raised")
        if world.fault == "slow":
            world.fault = None
            time.sleep(self.ctx.rules.motion.watchdog_s * 1.5)  # a driver call that blocks
        if world.fault == "stall":
            return self.running("stalled: no progress (injected fault)")  # until its timeout fires
        if self.base_path:  # drive first, arm still; then the arm moves
            world.set_base(self.base_path.pop(0))
            return self.running("driving the base")
        if self.waypoints:
            world.set_joints(self.waypoints.pop(0))
        if self.gripper_path:
            world.gripper_opening = self.gripper_path.pop(0)
        if self.waypoints or self.gripper_path:
            return self.running(self.progress())
        return self.finish()

    def progress(self) -> str:
        return f"{self.node_type} in progress"

    def finish(self) -> Status:
        return self.succeed(f"{self.node_type} done")

    # path helpers ------------------------------------------------------------------------------
    def joint_path(self, q_goal: np.ndarray, start: np.ndarray | None = None) -> list[np.ndarray]:
        """Straight in joint space from ``start`` (default: where the arm is), one waypoint per tick, as
        fast as ``velocity_scale`` of the slowest joint's limit allows."""
        world = self.ctx.world
        q0 = world.q if start is None else start
        speed = world.arm.velocity_limit * self.ctx.rules.safety.velocity_scale
        tick = max(self.ctx.rules.motion.tick_s, 1e-6)
        delta = q_goal - q0
        steps = max(1, math.ceil(float(np.max(np.abs(delta) / np.maximum(speed, 1e-6))) / tick))
        return [q0 + delta * (k / steps) for k in range(1, steps + 1)]

    def drive_to(self, goal: pin.SE3) -> None:
        """Plan the base drive to ``goal`` (turn, go straight, turn; speeds from the robot config) and put a
        ``navigate`` step in the plan ahead of this action's own."""
        ctx = self.ctx
        mobile = ctx.world.robot.config.mobile_base
        if mobile is None:
            raise RuntimeError(f"{ctx.world.robot.name} has no mobile base to drive")
        self.base_path = base_path(
            ctx.world.robot.base, goal, mobile, ctx.rules.safety.velocity_scale, ctx.rules.motion.tick_s
        )
        x, y, yaw = floor_pose(goal)
        ctx.plan.append(
            {
                "action": "navigate",
                "target": self.plan_target(),
                "params": {},
                "base": [round(x, 4), round(y, 4), round(yaw, 4)],
                "duration_s": round(len(self.base_path) * ctx.rules.motion.tick_s, 3),
            }
        )

    def gripper_steps(self, goal: float) -> list[float]:
        world = self.ctx.world
        speed = self.ctx.rules.motion.gripper_speed_mps * self.ctx.rules.motion.tick_s
        steps = max(1, math.ceil(abs(goal - world.gripper_opening) / max(speed, 1e-9)))
        start = world.gripper_opening
        return [start + (goal - start) * (k / steps) for k in range(1, steps + 1)]


_POSE = Param("str", required=True, doc="a pose planned by a reachable node: pre_grasp, grasp, lift, pre_place, ...")


@register(
    "move_to",
    "action",
    {"pose": _POSE, "object": Param("str", doc="symbol, for the record")},
    moves=True,
    doc="Move the hand to a planned pose along an interpolated joint path.",
)
class MoveTo(Action):
    pose_name: str | None = None

    def prepare(self) -> None:
        name = self.pose_name or self.params["pose"]
        if name not in self.ctx.poses:
            raise LookupError(f"pose {name!r} was not planned (a reachable node must run first)")
        solution = self.ctx.poses[name]
        if solution.base is not None and not solution.base.isApprox(self.ctx.world.robot.base, 1e-9):
            self.drive_to(solution.base)
        self.waypoints = []
        for via in solution.via:  # a detour planned around an obstacle
            self.waypoints += self.joint_path(via, start=self.waypoints[-1] if self.waypoints else None)
        self.waypoints += self.joint_path(solution.q, start=self.waypoints[-1] if self.waypoints else None)

    def progress(self) -> str:
        return f"moving to {self.pose_name or self.params['pose']}"

    def finish(self) -> Status:
        name = self.pose_name or self.params["pose"]
        error = float(np.linalg.norm(self.ctx.world.hand_position() - self.ctx.poses[name].pose.translation))
        return self.succeed(f"at {name} (hand within {error * 1000:.2f} mm)")


@register(
    "lift",
    "action",
    {"object": Param("str", default="target")},
    moves=True,
    doc="Raise the grasped object to the planned lift pose.",
)
class Lift(MoveTo):
    pose_name = "lift"


@register(
    "place",
    "action",
    {"object": Param("str", default="target")},
    moves=True,
    doc="Lower the held object to the planned place pose.",
)
class Place(MoveTo):
    pose_name = "place"


class _Opening(Action):
    """Opens the gripper fully; subclasses say what happens to the object it held."""

    def prepare(self) -> None:
        self.gripper_path = self.gripper_steps(self.ctx.world.arm.gripper.max_opening_m)


@register("open_gripper", "action", {}, moves=True, doc="Open the gripper fully (dropping anything it holds).")
class OpenGripper(_Opening):
    def finish(self) -> Status:
        dropped = self.ctx.world.detach()
        suffix = f"; dropped {dropped}" if dropped else ""
        return self.succeed(f"gripper open ({self.ctx.world.gripper_opening:.3f} m){suffix}")


@register(
    "close_gripper",
    "action",
    {"object": Param("str", default="target")},
    moves=True,
    doc="Close the gripper on the object and attach it to the hand.",
)
class CloseGripper(Action):
    def prepare(self) -> None:
        ctx = self.ctx
        object_id = ctx.bound(self.params.get("object") or "target")
        plan = ctx.grasps.get(object_id)
        if plan is None or "grasp" not in ctx.poses:
            raise LookupError(f"no grasp was planned for {object_id}")
        grasp = plan[1].candidate
        gap = float(np.linalg.norm(ctx.world.hand_position() - grasp.grasp.translation))
        if gap > 0.01:
            raise RuntimeError(f"{object_id} is not between the fingers (hand {gap * 100:.1f} cm from the grasp pose)")
        self.object_id = object_id
        self.gripper_path = self.gripper_steps(grasp.width)

    def finish(self) -> Status:
        self.ctx.world.attach(self.object_id)
        return self.succeed(f"holding {self.object_id}")


@register("release", "action", {}, moves=True, doc="Open the gripper and let go of the held object.")
class Release(_Opening):
    def finish(self) -> Status:
        released = self.ctx.world.detach()
        return self.succeed(f"released {released}" if released else "released (nothing was held)")


@register("hand_over", "action", {}, moves=True, doc="Open the gripper at the hand-over pose: the person takes it.")
class HandOver(_Opening):
    def finish(self) -> Status:
        given = self.ctx.world.detach(settle=False)  # it stays where the person took it
        if given is None:
            return self.fail("nothing to hand over: the gripper is empty")
        self.ctx.world.given.add(given)
        self.ctx.reasons.append(f"handed {given} to the person at the hand-over point")
        return self.succeed(f"handed over {given}")


@register(
    "retreat",
    "safe_action",
    {
        "pose": Param("str", doc="a planned pose to back off to; default: straight up by the approach distance"),
        "distance": Param("float", positive=True, doc="metres to back off straight up when no pose is given"),
    },
    moves=True,
    doc="Back the hand away (to a planned pose, or straight up). Also a fail-safe action.",
)
class Retreat(Action):
    def prepare(self) -> None:
        ctx = self.ctx
        name = self.params.get("pose")
        if name:
            if name not in ctx.poses:
                raise LookupError(f"pose {name!r} was not planned")
            self.waypoints = self.joint_path(ctx.poses[name].q)
            return
        distance = self.params.get("distance") or ctx.rules.motion.approach_m
        hand = ctx.world.arm.ee_pose(ctx.world.q)
        goal = pin.SE3(hand.rotation, hand.translation + np.array([0.0, 0.0, float(distance)]))
        result = ctx.solver.solve(goal, ctx.world.q)
        ctx.ik_ms += result.time_ms
        if not result.success:
            raise RuntimeError(f"cannot back off {distance} m: no IK solution")
        self.waypoints = self.joint_path(result.q)

    def finish(self) -> Status:
        return self.succeed("backed away")


@register(
    "hold_position",
    "safe_action",
    {},
    moves=False,
    doc="Stop and hold still. Ends its branch in FAILURE, so a fail-safe never hides that the task did not complete.",
)
class HoldPosition(Leaf):
    def step(self) -> Status:
        self.ctx.failsafe = self.ctx.failsafe or "hold_position"
        self.ctx.plan.append(
            {
                "action": "hold_position",
                "target": None,
                "params": {},
                "q": [round(float(v), 5) for v in self.ctx.world.q],
            }
        )
        return self.fail("holding position: the task did not complete")


@register(
    "ask",
    "action",
    {"question": Param("str", required=True, doc="the question for the person")},
    moves=False,
    doc="Ask the person a question instead of acting (allowed even under e-stop: it moves nothing).",
)
class Ask(Leaf):
    def step(self) -> Status:
        self.ctx.question = str(self.params["question"])
        return self.succeed(f"asked: {self.ctx.question}")
