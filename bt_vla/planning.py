"""Feasibility on the real model: chains of hand poses solved by IK before any motion starts.

Each chain is solved in order, each pose seeded from the previous solution, so consecutive joint
targets stay close and the interpolated path between them is short.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from bt_vla.context import PoseSolution, RunContext
from bt_vla.grasp import GraspCandidate, grasp_candidates, handover_point, place_poses
from bt_vla.scene import SceneObject


@dataclass(frozen=True)
class ChainResult:
    ok: bool
    solutions: dict[str, PoseSolution]
    detail: str
    time_ms: float


def in_workspace(ctx: RunContext, point: np.ndarray) -> bool:
    lo, hi = ctx.rules.safety.workspace_min, ctx.rules.safety.workspace_max
    return all(lo[i] <= float(point[i]) <= hi[i] for i in range(3))


def solve_chain(
    ctx: RunContext, poses: list[tuple[str, pin.SE3]], q_seed: np.ndarray, object_id: str | None
) -> ChainResult:
    robot = ctx.world.robot
    shoulder = robot.shoulder_in_scene()
    solutions: dict[str, PoseSolution] = {}
    q = q_seed
    total_ms = 0.0
    worst = 0.0
    for name, pose in poses:
        point = pose.translation
        distance = float(np.linalg.norm(point - shoulder))
        if distance > robot.config.reach_m:
            return ChainResult(
                False,
                solutions,
                f"{name} pose {_fmt(point)} is {distance:.2f} m from the shoulder, beyond the "
                f"{robot.config.reach_m:.3f} m reach of {robot.name}",
                total_ms,
            )
        if not in_workspace(ctx, point):
            return ChainResult(False, solutions, f"{name} pose {_fmt(point)} is outside the workspace box", total_ms)
        result = ctx.solver.solve(pose, q)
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
        solutions[name] = PoseSolution(pose, result.q, result.error, object_id)
        q = result.q
    return ChainResult(True, solutions, f"IK {len(poses)} poses in {total_ms:.1f} ms, error {worst:.1g}", total_ms)


def group_failures(failures: list[tuple[str, str]]) -> list[str]:
    """'a: why; b: why' -> 'a, b: why' so one reason shared by several grasps is said once."""
    grouped: dict[str, list[str]] = {}
    for name, why in failures:
        grouped.setdefault(why, []).append(name)
    return [f"{', '.join(names)}: {why}" for why, names in grouped.items()]


def plan_grasp(ctx: RunContext, obj: SceneObject) -> tuple[GraspCandidate | None, ChainResult | None, list[str]]:
    """First fitting grasp candidate whose pre-grasp, grasp and lift poses all solve (cached per object pose)."""
    cached = ctx.grasps.get(obj.id)
    if cached is not None and cached[0] == obj.position:
        candidate = cached[1]
        names = ("pre_grasp", "grasp", "lift")
        solutions = {n: ctx.poses[n] for n in names if n in ctx.poses}
        if len(solutions) == 3:
            return candidate, ChainResult(True, solutions, cached[2], 0.0), list(cached[3])
    robot = ctx.world.robot
    limits = ctx.rules.safety
    opening = robot.config.gripper.max_opening_m
    failures: list[tuple[str, str]] = []
    for candidate in grasp_candidates(obj, ctx.rules.motion, opening, limits.gripper_margin_m):
        if not candidate.fits:
            failures.append((candidate.name, f"{candidate.width:.3f} m does not fit the {opening:.3f} m gripper"))
            continue
        chain = solve_chain(ctx, list(candidate.poses().items()), ctx.world.q, obj.id)
        if chain.ok:
            ctx.poses.update(chain.solutions)
            ctx.grasps[obj.id] = (obj.position, candidate, chain.detail, tuple(group_failures(failures)))
            return candidate, chain, group_failures(failures)
        failures.append((candidate.name, chain.detail))
    return None, None, group_failures(failures)


def _carried_from(ctx: RunContext, obj: SceneObject) -> tuple[pin.SE3, np.ndarray] | None:
    """The hand pose that holds ``obj`` (now, or as planned by the grasp) and the joints to seed from."""
    if ctx.world.held is not None and ctx.world.held.object_id == obj.id:
        return ctx.world.robot.ee_pose(ctx.world.q), ctx.world.q
    planned = ctx.grasps.get(obj.id)
    if planned is None or "lift" not in ctx.poses:
        return None
    return planned[1].grasp, ctx.poses["lift"].q


def _solve_and_keep(
    ctx: RunContext, poses: list[tuple[str, pin.SE3]], seed: np.ndarray, obj: SceneObject
) -> ChainResult:
    chain = solve_chain(ctx, poses, seed, obj.id)
    if chain.ok:
        ctx.poses.update(chain.solutions)
    return chain


def _not_carried(obj: SceneObject) -> ChainResult:
    return ChainResult(False, {}, f"{obj.id} is neither held nor has a feasible grasp plan", 0.0)


def plan_place(ctx: RunContext, obj: SceneObject, goal: np.ndarray) -> ChainResult:
    """Hand poses that set the (held or planned) object down with its centre at ``goal``."""
    carried = _carried_from(ctx, obj)
    if carried is None:
        return _not_carried(obj)
    hand, seed = carried
    poses = place_poses(hand, np.array(obj.position), goal, ctx.rules.motion)
    return _solve_and_keep(ctx, list(poses.items()), seed, obj)


def plan_handover(ctx: RunContext, obj: SceneObject, user: np.ndarray) -> ChainResult:
    """Hand poses that offer the object to the person at ``user`` and then back away."""
    carried = _carried_from(ctx, obj)
    if carried is None:
        return _not_carried(obj)
    hand, seed = carried
    shoulder = ctx.world.robot.shoulder_in_scene()
    point = handover_point(shoulder, user, ctx.rules.motion)
    back = shoulder - point
    back = back / (np.linalg.norm(back) or 1.0) * ctx.rules.motion.approach_m
    poses = [("handover", pin.SE3(hand.rotation, point)), ("retreat", pin.SE3(hand.rotation, point + back))]
    return _solve_and_keep(ctx, poses, seed, obj)


def boxes_gap(centre_a: np.ndarray, size_a: np.ndarray, centre_b: np.ndarray, size_b: np.ndarray) -> float:
    """Euclidean gap between two axis-aligned boxes (0 when they touch or overlap)."""
    delta = np.abs(centre_a - centre_b) - (size_a + size_b) / 2.0
    return float(np.linalg.norm(np.maximum(delta, 0.0)))


def _fmt(point: np.ndarray) -> str:
    return "[" + ", ".join(f"{v:.3f}" for v in point) + "]"
