"""Feasibility on the real model: chains of hand poses solved by IK before any motion starts.

Each chain is solved in order, each pose seeded from the previous solution, so consecutive joint
targets stay close and the interpolated path between them is short. A grasp tries the robot's arms
nearest first and each arm's grasp candidates in order; a robot with a mobile base that cannot reach
from where it stands tries base placements around the object (``base_placement``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from bt_vla.context import PoseSolution, RunContext
from bt_vla.grasp import GraspCandidate, grasp_candidates, handover_point, place_poses
from bt_vla.robot import Arm, floor_pose
from bt_vla.scene import SceneObject


@dataclass(frozen=True)
class ChainResult:
    ok: bool
    solutions: dict[str, PoseSolution]
    detail: str
    time_ms: float
    out_of_reach: bool = False  # failed on the reach sphere (a base move might help), not on IK


@dataclass(frozen=True)
class GraspPlan:
    candidate: GraspCandidate
    arm: Arm
    chain: ChainResult
    base: pin.SE3 | None  # a planned base pose, or None to grasp from where the robot stands
    rejected: tuple[str, ...]  # 'name: why' of every candidate tried before this one


def in_workspace(ctx: RunContext, point: np.ndarray, base: pin.SE3 | None = None) -> bool:
    """Is ``point`` (scene frame) inside the safety workspace box? The box is laid out around where the
    base stands on the floor (its x, y and heading; z stays the scene's), so it moves with a mobile base;
    for a fixed robot at the origin it is the box in the scene frame."""
    lo, hi = ctx.rules.safety.workspace_min, ctx.rules.safety.workspace_max
    x, y, yaw = floor_pose(base or ctx.world.robot.base)
    home_x, home_y, home_yaw = floor_pose(ctx.world.robot.home_base)
    dx, dy = float(point[0]) - (x - home_x), float(point[1]) - (y - home_y)
    turn = yaw - home_yaw
    c, s = math.cos(turn), math.sin(turn)
    local = (home_x + c * (dx - home_x) + s * (dy - home_y), home_y - s * (dx - home_x) + c * (dy - home_y))
    local_point = (local[0], local[1], float(point[2]))
    return all(lo[i] <= local_point[i] <= hi[i] for i in range(3))


def solve_chain(
    ctx: RunContext,
    poses: list[tuple[str, pin.SE3]],
    q_seed: np.ndarray,
    object_id: str | None,
    arm: Arm | None = None,
    base: pin.SE3 | None = None,
) -> ChainResult:
    arm = arm or ctx.world.arm
    solver = ctx.solvers[arm.arm_name]
    shoulder = arm.shoulder_in_scene(base)
    solutions: dict[str, PoseSolution] = {}
    q = q_seed
    total_ms = 0.0
    worst = 0.0
    for name, pose in poses:
        point = pose.translation
        distance = float(np.linalg.norm(point - shoulder))
        if distance > arm.reach_m:
            return ChainResult(
                False,
                solutions,
                f"{name} pose {_fmt(point)} is {distance:.2f} m from the shoulder, beyond the "
                f"{arm.reach_m:.3f} m reach of {arm.label}",
                total_ms,
                out_of_reach=True,
            )
        if not in_workspace(ctx, point, base):
            return ChainResult(False, solutions, f"{name} pose {_fmt(point)} is outside the workspace box", total_ms)
        result = solver.solve(pose, q, base=base)
        total_ms += result.time_ms
        ctx.ik_ms += result.time_ms
        if not result.success:
            return ChainResult(
                False,
                solutions,
                f"no IK solution for {name} pose {_fmt(point)}: residual {result.error:.2g} after "
                f"{result.restarts} restarts ({result.time_ms:.1f} ms)",
                total_ms,
            )
        worst = max(worst, result.error)
        solutions[name] = PoseSolution(pose, result.q, result.error, object_id, arm.arm_name, base)
        q = result.q
    return ChainResult(True, solutions, f"IK {len(poses)} poses in {total_ms:.1f} ms, error {worst:.1g}", total_ms)


def group_failures(failures: list[tuple[str, str]]) -> list[str]:
    """'a: why; b: why' -> 'a, b: why' so one reason shared by several grasps is said once."""
    grouped: dict[str, list[str]] = {}
    for name, why in failures:
        grouped.setdefault(why, []).append(name)
    return [f"{', '.join(names)}: {why}" for why, names in grouped.items()]


def arms_nearest_first(ctx: RunContext, point: np.ndarray, base: pin.SE3 | None = None) -> list[Arm]:
    """The arm holding something must do the job; otherwise the arm whose hand is nearest goes first."""
    world = ctx.world
    if world.held is not None:
        return [world.arm]
    arms = list(world.robot.arms.values())
    return sorted(arms, key=lambda a: float(np.linalg.norm(a.ee_pose(world.q_of(a), base).translation - point)))


def plan_grasp(ctx: RunContext, obj: SceneObject) -> tuple[GraspPlan | None, list[str]]:
    """First grasp (arm x candidate, then base placement) whose pre-grasp, grasp and lift poses all solve.
    Cached per object pose, so a subtree re-proving its caller's grasp costs nothing."""
    cached = ctx.grasps.get(obj.id)
    if cached is not None and cached[0] == obj.position:
        return cached[1], list(cached[1].rejected)
    failures: list[tuple[str, str]] = []
    plan = _grasp_from(ctx, obj, None, failures)
    robot = ctx.world.robot
    if plan is None and robot.mobile and ctx.world.held is None:
        for base, travel in base_placements(ctx, np.array(obj.position)):
            plan = _grasp_from(ctx, obj, base, [])
            if plan is not None:
                x, y, yaw = floor_pose(base)
                ctx.reasons.append(
                    f"{obj.id} is out of reach from where {robot.name} stands; planned a base move of "
                    f"{travel:.2f} m to [{x:.2f}, {y:.2f}] facing {math.degrees(yaw):.0f} deg"
                )
                break
        else:
            failures.append(("base placement", "no base pose around the object is clear and in reach"))
    if plan is None:
        return None, group_failures(failures)
    plan = GraspPlan(plan.candidate, plan.arm, plan.chain, plan.base, tuple(group_failures(failures)))
    ctx.world.use_arm(plan.arm)
    ctx.poses.update(plan.chain.solutions)
    ctx.grasps[obj.id] = (obj.position, plan)
    return plan, list(plan.rejected)


def _grasp_from(
    ctx: RunContext, obj: SceneObject, base: pin.SE3 | None, failures: list[tuple[str, str]]
) -> GraspPlan | None:
    limits = ctx.rules.safety
    arms = arms_nearest_first(ctx, np.array(obj.position), base)
    several = len(ctx.world.robot.arms) > 1
    for arm in arms:
        opening = arm.gripper.max_opening_m
        shoulder = arm.shoulder_in_scene(base)
        for candidate in grasp_candidates(obj, ctx.rules.motion, opening, limits.gripper_margin_m, shoulder):
            label = f"{arm.arm_name} {candidate.name}" if several else candidate.name
            if not candidate.fits:
                failures.append((label, f"{candidate.width:.3f} m does not fit the {opening:.3f} m gripper"))
                continue
            chain = solve_chain(ctx, list(candidate.poses().items()), ctx.world.q_of(arm), obj.id, arm, base)
            if chain.ok:
                return GraspPlan(candidate, arm, chain, base, ())
            failures.append((label, chain.detail))
    return None


def base_placements(ctx: RunContext, point: np.ndarray) -> list[tuple[pin.SE3, float]]:
    """Base poses from which ``point`` is in front of the robot at the configured stand-off, clear of the
    furniture on the floor, within the allowed travel; shortest travel first."""
    robot = ctx.world.robot
    mobile = robot.config.mobile_base
    assert mobile is not None
    x0, y0, _ = floor_pose(robot.base)
    z = float(robot.base.translation[2])
    toward_robot = math.atan2(y0 - float(point[1]), x0 - float(point[0]))
    floor_objects = [o for o in ctx.world.objects.values() if o.bottom < 0.3 and o.fixed]
    out = []
    for k in range(mobile.approaches):
        # alternate around the direction the robot comes from: 0, +a, -a, +2a, ...
        step = (k + 1) // 2 * (1 if k % 2 else -1)
        angle = toward_robot + step * 2.0 * math.pi / mobile.approaches
        bx = float(point[0]) + mobile.standoff_m * math.cos(angle)
        by = float(point[1]) + mobile.standoff_m * math.sin(angle)
        travel = math.hypot(bx - x0, by - y0)
        if travel > mobile.max_travel_m:
            continue
        if any(_circle_hits_box(bx, by, mobile.footprint_radius_m, o) for o in floor_objects):
            continue
        yaw = math.atan2(float(point[1]) - by, float(point[0]) - bx)
        out.append((pin.SE3(pin.rpy.rpyToMatrix(0.0, 0.0, yaw), np.array([bx, by, z])), travel))
    return sorted(out, key=lambda bt: bt[1])


def _circle_hits_box(x: float, y: float, radius: float, obj: SceneObject) -> bool:
    dx = max(abs(x - obj.position[0]) - obj.size[0] / 2, 0.0)
    dy = max(abs(y - obj.position[1]) - obj.size[1] / 2, 0.0)
    return dx * dx + dy * dy < radius * radius


def _carried_from(ctx: RunContext, obj: SceneObject) -> tuple[pin.SE3, np.ndarray, pin.SE3 | None] | None:
    """The hand pose that holds ``obj`` (now, or as planned by the grasp), the joints to seed from, and the
    base the robot will stand at."""
    if ctx.world.held is not None and ctx.world.held.object_id == obj.id:
        return ctx.world.arm.ee_pose(ctx.world.q), ctx.world.q, None
    planned = ctx.grasps.get(obj.id)
    if planned is None or "lift" not in ctx.poses:
        return None
    plan = planned[1]
    return plan.candidate.grasp, ctx.poses["lift"].q, plan.base


def _solve_and_keep(
    ctx: RunContext, poses: list[tuple[str, pin.SE3]], seed: np.ndarray, obj: SceneObject, base: pin.SE3 | None
) -> ChainResult:
    chain = solve_chain(ctx, poses, seed, obj.id, base=base)
    if chain.ok:
        ctx.poses.update(chain.solutions)
    return chain


def _not_carried(obj: SceneObject) -> ChainResult:
    return ChainResult(False, {}, f"{obj.id} is neither held nor has a feasible grasp plan", 0.0)


def plan_place(ctx: RunContext, obj: SceneObject, goal: np.ndarray) -> ChainResult:
    """Hand poses that set the (held or planned) object down with its centre at ``goal``; a mobile robot
    that cannot reach the goal from where it will stand drives closer first."""
    carried = _carried_from(ctx, obj)
    if carried is None:
        return _not_carried(obj)
    hand, seed, base = carried
    poses = list(place_poses(hand, np.array(obj.position), goal, ctx.rules.motion).items())
    chain = _solve_and_keep(ctx, poses, seed, obj, base)
    if chain.ok or not (chain.out_of_reach and ctx.world.robot.mobile):
        return chain
    for new_base, travel in base_placements(ctx, goal):
        moved = _solve_and_keep(ctx, poses, seed, obj, new_base)
        if moved.ok:
            x, y, yaw = floor_pose(new_base)
            ctx.reasons.append(
                f"the place spot is out of reach; planned a base move of {travel:.2f} m to [{x:.2f}, {y:.2f}]"
                f" facing {math.degrees(yaw):.0f} deg before placing"
            )
            return moved
    return chain


def plan_handover(ctx: RunContext, obj: SceneObject, user: np.ndarray) -> ChainResult:
    """Hand poses that offer the object to the person at ``user`` and then back away."""
    carried = _carried_from(ctx, obj)
    if carried is None:
        return _not_carried(obj)
    hand, seed, base = carried
    shoulder = ctx.world.arm.shoulder_in_scene(base)
    point = handover_point(shoulder, user, ctx.rules.motion)
    back = shoulder - point
    back = back / (np.linalg.norm(back) or 1.0) * ctx.rules.motion.approach_m
    poses = [("handover", pin.SE3(hand.rotation, point)), ("retreat", pin.SE3(hand.rotation, point + back))]
    return _solve_and_keep(ctx, poses, seed, obj, base)


def boxes_gap(centre_a: np.ndarray, size_a: np.ndarray, centre_b: np.ndarray, size_b: np.ndarray) -> float:
    """Euclidean gap between two axis-aligned boxes (0 when they touch or overlap)."""
    delta = np.abs(centre_a - centre_b) - (size_a + size_b) / 2.0
    return float(np.linalg.norm(np.maximum(delta, 0.0)))


def _fmt(point: np.ndarray) -> str:
    return "[" + ", ".join(f"{v:.3f}" for v in point) + "]"
