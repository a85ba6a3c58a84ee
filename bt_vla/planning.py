"""Feasibility on the real model: chains of hand poses solved by IK before any motion starts.

Each chain is solved in order, each pose seeded from the previous solution, so consecutive joint
targets stay close and the interpolated path between them is short. A grasp tries the robot's arms
nearest first and each arm's grasp candidates in order; a robot with a mobile base that cannot reach
from where it stands tries base placements around the object (``base_placement``).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from bt_vla.collision import Box, HeldBox, PathChecker, path_checker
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
    rules: dict[str, tuple] | None = None,
) -> ChainResult:
    """Solve the poses in order, each seeded from the last. With ``rules`` (pose name -> path checker,
    skip, touch), a solution whose configuration is in collision is refused and IK searches on."""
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
                f"{name} pose {_fmt(point)} is {distance:.{3 if round(distance, 3) > arm.reach_m else 5}f} m from "
                "the shoulder, beyond the "
                f"{arm.reach_m:.3f} m reach of {arm.label}",
                total_ms,
                out_of_reach=True,
            )
        if not in_workspace(ctx, point, base):
            return ChainResult(False, solutions, f"{name} pose {_fmt(point)} is outside the workspace box", total_ms)
        accept = None
        contacts: list = []
        if rules and name in rules and ctx.rules.motion.collision_check:
            checker, skip, touch = rules[name]

            def accept(q_try: np.ndarray, checker=checker, skip=skip, touch=touch, contacts=contacts) -> bool:
                contact = checker.contact_at(q_try, skip, touch)
                if contact is not None:
                    contacts.append(contact)
                return contact is None

        result = solver.solve(pose, q, base=base, accept=accept)
        total_ms += result.time_ms
        ctx.ik_ms += result.time_ms
        if not result.success:
            if contacts:
                hit = contacts[0]
                detail = (
                    f"no collision-free IK solution for {name} pose {_fmt(point)}: all {result.rejected} found "
                    f"collide, e.g. {hit.robot_body} would hit {hit.scene_body} ({result.time_ms:.1f} ms)"
                )
            else:
                detail = (
                    f"no IK solution for {name} pose {_fmt(point)}: residual {result.error:.2g} after "
                    f"{result.restarts} restarts ({result.time_ms:.1f} ms)"
                )
            return ChainResult(False, solutions, detail, total_ms)
        worst = max(worst, result.error)
        solutions[name] = PoseSolution(pose, result.q, result.error, object_id, arm.arm_name, base, name=name)
        q = result.q
    return ChainResult(True, solutions, f"IK {len(poses)} poses in {total_ms:.1f} ms, error {worst:.1g}", total_ms)


def group_failures(failures: list[tuple[str, str]]) -> list[str]:
    """'a: why; b: why' -> 'a, b: why' so one reason shared by several grasps is said once."""
    grouped: dict[str, list[str]] = {}
    for name, why in failures:
        grouped.setdefault(why, []).append(name)
    return [f"{', '.join(names)}: {why}" for why, names in grouped.items()]


def arms_nearest_first(ctx: RunContext, point: np.ndarray, base: pin.SE3 | None = None) -> list[Arm]:
    """The arm holding something must do the job; otherwise the nearer arm goes first: the one whose hand,
    in its home posture, is nearer (so an object on the robot's right is the right arm's, wherever the
    arms happen to be)."""
    world = ctx.world
    if world.held is not None:
        return [world.arm]
    arms = list(world.robot.arms.values())
    return sorted(arms, key=lambda a: float(np.linalg.norm(a.ee_pose(a.q_home, base).translation - point)))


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
        placements = base_placements(ctx, np.array(obj.position))
        nearest: list[tuple[str, str]] = []
        for base, travel in placements:
            plan = _grasp_from(ctx, obj, base, [] if nearest else nearest)
            if plan is not None:
                x, y, yaw = floor_pose(base)
                ctx.reasons.append(
                    f"{obj.id} is out of reach from where {robot.name} stands; planned a base move of "
                    f"{travel:.2f} m to [{x:.2f}, {y:.2f}] facing {math.degrees(yaw):.0f} deg"
                )
                break
        else:
            if not placements:
                failures.append(("base placement", "no base pose around the object is clear of furniture"))
            else:
                x, y, yaw = floor_pose(placements[0][0])
                why = "; ".join(group_failures(nearest))
                failures.append((f"from the nearest base placement [{x:.2f}, {y:.2f}]", why or "nothing fits"))
    if plan is None:
        return None, group_failures(failures)
    plan = GraspPlan(plan.candidate, plan.arm, plan.chain, plan.base, tuple(group_failures(failures)))
    ctx.world.use_arm(plan.arm)
    ctx.poses.update(plan.chain.solutions)
    ctx.grasps[obj.id] = (obj.position, plan)
    return plan, list(plan.rejected)


def _grasps_from(
    ctx: RunContext, obj: SceneObject, base: pin.SE3 | None, failures: list[tuple[str, str]]
) -> Iterator[GraspPlan]:
    """Every grasp (arm x candidate, in order) whose poses solve and whose paths are clear, lazily;
    the ones that fail are added to ``failures`` as they are tried."""
    limits = ctx.rules.safety
    arms = arms_nearest_first(ctx, np.array(obj.position), base)
    several = len(ctx.world.robot.arms) > 1
    for arm in arms:
        opening = arm.gripper.max_opening_m
        shoulder = arm.shoulder_in_scene(base)
        for candidate in grasp_candidates(obj, ctx.rules.motion, opening, limits.gripper_margin_m, shoulder):
            label = f"{arm.arm_name} {candidate.name}" if several else candidate.name
            if not candidate.fits:
                failures.append(
                    (
                        label,
                        f"{candidate.width:.3f} m (+{limits.gripper_margin_m:.3f} m margin) does not fit the "
                        f"{opening:.3f} m gripper",
                    )
                )
                continue
            start = ctx.world.q_of(arm)
            ctx.pending_grasp = candidate.grasp
            rules = grasp_rules(ctx, arm, base, obj) if ctx.rules.motion.collision_check else None
            chain = solve_chain(ctx, list(candidate.poses().items()), start, obj.id, arm, base, rules)
            if chain.ok:
                contact = check_grasp_paths(ctx, arm, base, start, chain, obj, candidate)
                if contact is None:
                    yield GraspPlan(candidate, arm, chain, base, tuple(group_failures(failures)))
                    continue
                chain = ChainResult(False, chain.solutions, contact, chain.time_ms)
            failures.append((label, chain.detail))


def _grasp_from(
    ctx: RunContext, obj: SceneObject, base: pin.SE3 | None, failures: list[tuple[str, str]]
) -> GraspPlan | None:
    return next(_grasps_from(ctx, obj, base, failures), None)


def supports(lower: SceneObject, upper: SceneObject) -> bool:
    """Does ``lower`` carry ``upper`` (upper's bottom on lower's top, footprints overlapping)?"""
    if lower.id == upper.id or abs(upper.bottom - lower.top) > 0.01:
        return False
    return all(abs(upper.position[i] - lower.position[i]) <= (upper.size[i] + lower.size[i]) / 2 for i in (0, 1))


# collision checks of the planned paths ------------------------------------------------------------
def _checker(
    ctx: RunContext, arm: Arm, base: pin.SE3 | None, without: tuple[str, ...], extra: tuple[Box, ...], held: str | None
) -> PathChecker:
    """A path checker for this arm and base among the world's objects (less ``without``, plus ``extra``),
    with ``held`` fixed to the hand; cached per run, as the same set serves several segments."""
    world = ctx.world
    key = (arm.arm_name, None if base is None else id(base), without, extra, held)
    checker = ctx.collision_checkers.get(key)
    if checker is None:
        boxes = tuple(
            Box(o.id, o.position, o.size)
            for o in world.objects.values()
            if o.id not in without and o.id not in world.given
        )
        held_box = None
        if held is not None:
            obj = world.objects[held]
            held_box = HeldBox(held, obj.size, _held_in_hand(ctx, arm, held))
        checker = path_checker(
            arm, (*boxes, *extra), base or world.robot.base, ctx.rules.safety.arm_clearance_m, held_box
        )
        ctx.collision_checkers[key] = checker
    return checker


def _held_in_hand(ctx: RunContext, arm: Arm, object_id: str) -> pin.SE3:
    """Where the object's box sits in the end-effector frame: as held now, or as the planned grasp will
    hold it (boxes stay level in the world, so the rotation is the hand's at the grasp, inverted)."""
    world = ctx.world
    if world.held is not None and world.held.object_id == object_id:
        hand = arm.ee_pose(world.q)
        return pin.SE3(hand.rotation.T, world.held.offset_in_hand)
    plan = ctx.grasps[object_id][1] if object_id in ctx.grasps else None
    grasp = plan.candidate.grasp if plan is not None else ctx.pending_grasp
    centre = np.array(world.objects[object_id].position)
    return pin.SE3(grasp.rotation.T, grasp.actInv(centre))


def _check_segments(
    ctx: RunContext,
    arm: Arm,
    base: pin.SE3 | None,
    segments: list[tuple],
) -> str | None:
    """The first collision along the segments, described, or None when every path is clear."""
    if not ctx.rules.motion.collision_check:
        return None
    resolution = ctx.rules.motion.collision_resolution_rad
    for name, q_from, q_to, checker, skip, *touch in segments:
        ctx.collision_configs += checker.configurations_checked(q_from, q_to, resolution)
        contact = checker.check(q_from, q_to, resolution, skip, touch[0] if touch else ())
        if contact is not None:
            return (
                f"collision on the path to {name}: {contact.describe()}, closer than the "
                f"{checker.clearance * 100:.1f} cm arm clearance"
            )
    return None


def check_grasp_paths(
    ctx: RunContext,
    arm: Arm,
    base: pin.SE3 | None,
    start: np.ndarray,
    chain: ChainResult,
    obj: SceneObject,
    candidate: GraspCandidate,
) -> str | None:
    """Start -> pre-grasp among everything; pre-grasp -> grasp with the hand allowed to touch the target;
    grasp -> lift carrying the target, which may leave the surface it stood on."""
    if not ctx.rules.motion.collision_check:
        return None
    s = chain.solutions
    ctx.pending_grasp = candidate.grasp
    rules = grasp_rules(ctx, arm, base, obj)
    already = rules["pre_grasp"][0].contact_at(start)
    if already is not None:
        return (
            f"the {arm.label} is already in collision where it starts: {already.robot_body} is within "
            f"{ctx.rules.safety.arm_clearance_m * 100:.1f} cm of {already.scene_body} "
            "(is the scene's robot.base right?)"
        )
    contact = _check_segments(
        ctx,
        arm,
        base,
        [
            ("grasp", s["pre_grasp"].q, s["grasp"].q, *rules["grasp"]),
            ("lift", s["grasp"].q, s["lift"].q, *rules["lift"]),
        ],
    )
    return contact or _approach(ctx, arm, base, start, s["pre_grasp"], rules["pre_grasp"][0])


def grasp_rules(ctx: RunContext, arm: Arm, base: pin.SE3 | None, obj: SceneObject) -> dict[str, tuple]:
    """Per grasp pose (and the path into it): the checker, the pairs skipped and the pairs that may touch.
    The hand may touch the target on the way to the grasp and close its fingertips just above the surface
    under it; the lift carries the target, which starts it resting on that surface."""
    under = [o.id for o in ctx.world.objects.values() if supports(o, obj)]
    hand_near = tuple(("hand", oid) for oid in under)
    lifted_off = tuple(("held", oid) for oid in under)
    free = _checker(ctx, arm, base, (), (), None)
    carrying = _checker(ctx, arm, base, (obj.id,), (), obj.id)
    return {
        "pre_grasp": (free, (), ()),
        "grasp": (free, (("hand", obj.id),), hand_near),
        "lift": (carrying, lifted_off, hand_near),
    }


VIA_RAISE_M = 0.12  # a detour lifts the hand this far above the pre-grasp or above where it starts


def _approach(
    ctx: RunContext, arm: Arm, base: pin.SE3 | None, start: np.ndarray, goal: PoseSolution, checker: PathChecker
) -> str | None:
    """The path from where the arm is to the first pose: straight in joint space if that is clear, else
    through a via pose with the hand raised (above the goal, then above the start), kept on ``goal.via``."""
    contact = _check_segments(ctx, arm, base, [(goal_name(goal), start, goal.q, checker, ())])
    if contact is None or not ctx.rules.motion.collision_check:
        return contact
    up = np.array([0.0, 0.0, VIA_RAISE_M])
    here = arm.ee_pose(start, base)
    above_goal = pin.SE3(goal.pose.rotation, goal.pose.translation + up)
    above_here = pin.SE3(here.rotation, here.translation + up)
    solver = ctx.solvers[arm.arm_name]
    # each via is seeded from the joints it must stay close to: above the goal from the goal's, above the
    # start from the start's, so the short legs stay short and only the high leg reconfigures the arm
    for detour in ([above_goal], [above_here], [above_here, above_goal]):
        if not all(in_workspace(ctx, p.translation, base) for p in detour):
            continue
        vias: list[np.ndarray] = []
        for pose in detour:
            seed = goal.q if pose is above_goal else start
            result = solver.solve(pose, seed, base=base)
            ctx.ik_ms += result.time_ms
            if not result.success:
                break
            vias.append(result.q)
        else:
            points = [start, *vias, goal.q]
            segments = [("via", a, b, checker, ()) for a, b in itertools.pairwise(points[:-1])]
            segments.append((goal_name(goal), points[-2], goal.q, checker, ()))
            if _check_segments(ctx, arm, base, segments) is None:
                goal.via = vias
                return None
    return contact


def goal_name(solution: PoseSolution) -> str:
    return solution.name or "the first pose"


def base_placements(ctx: RunContext, point: np.ndarray, start: pin.SE3 | None = None) -> list[tuple[pin.SE3, float]]:
    """Base poses from which ``point`` is in front of the robot at the configured stand-off, clear of the
    furniture on the floor, within the allowed travel from ``start`` (default: where the base is now);
    shortest travel first."""
    robot = ctx.world.robot
    mobile = robot.config.mobile_base
    assert mobile is not None
    x0, y0, _ = floor_pose(start or robot.base)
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


def _place_chain(
    ctx: RunContext,
    poses: list[tuple[str, pin.SE3]],
    seed: np.ndarray,
    obj: SceneObject,
    base: pin.SE3 | None,
    goal: np.ndarray,
) -> ChainResult:
    """Solve the place poses, then check the paths: carrying the object to above the spot, lowering it
    (it may touch what it is set on), and backing off with the object left at the spot."""
    chain = solve_chain(ctx, poses, seed, obj.id, base=base)
    if chain.ok:
        s = chain.solutions
        arm = ctx.world.arm
        placed = obj.moved_to(tuple(float(v) for v in goal))
        # what it is set on, and the container it is set in (whose box it overlaps), may touch it and the hand
        under = tuple(("held", o.id) for o in ctx.world.objects.values() if o.id != obj.id and supports(o, placed))
        within = [o.id for o in ctx.world.objects.values() if o.id != obj.id and _overlap(placed, o)]
        under += tuple((part, oid) for oid in within for part in ("held", "hand"))
        carrying = _checker(ctx, arm, base, (obj.id,), (), obj.id)
        left = _checker(ctx, arm, base, (obj.id,), (Box(obj.id, placed.position, placed.size),), None)
        contact = _check_segments(
            ctx,
            arm,
            base,
            [
                ("pre_place", seed, s["pre_place"].q, carrying, ()),
                ("place", s["pre_place"].q, s["place"].q, carrying, under),
                ("retreat", s["place"].q, s["retreat"].q, left, (("hand", obj.id), *under)),
            ],
        )
        if contact is not None:
            return ChainResult(False, {}, contact, chain.time_ms)
        ctx.poses.update(chain.solutions)
    return chain


def _not_carried(obj: SceneObject) -> ChainResult:
    return ChainResult(False, {}, f"{obj.id} is neither held nor has a feasible grasp plan", 0.0)


_MAX_PLACE_SPOTS = 8


def plan_place(ctx: RunContext, obj: SceneObject, spots: list[np.ndarray]) -> ChainResult:
    """``place_at_spots``, and when no spot works with the planned grasp (the hand would hit something at
    every spot), the next grasps of a not-yet-held object, each with its own hand orientation."""
    chain = place_at_spots(ctx, obj, spots)
    planned = ctx.grasps.get(obj.id)
    if chain.ok or planned is None or (ctx.world.held is not None and ctx.world.held.object_id == obj.id):
        return chain
    first = planned[1]
    if first.base is not None:
        return chain
    tried = iter(_grasps_from(ctx, obj, None, []))
    for alternative in tried:
        if alternative.candidate.name == first.candidate.name and alternative.arm is first.arm:
            continue
        ctx.grasps[obj.id] = (obj.position, alternative)
        ctx.poses.update(alternative.chain.solutions)
        retry = place_at_spots(ctx, obj, spots)
        if retry.ok:
            ctx.world.use_arm(alternative.arm)
            ctx.reasons.append(
                f"grasping {obj.id} {alternative.candidate.name} instead of {first.candidate.name}, "
                f"so that it can be set down: {chain.detail}"
            )
            return retry
    ctx.grasps[obj.id] = (obj.position, first)
    ctx.poses.update(first.chain.solutions)
    ctx.world.use_arm(first.arm)
    return chain


def place_at_spots(ctx: RunContext, obj: SceneObject, spots: list[np.ndarray]) -> ChainResult:
    """Hand poses that set the (held or planned) object down at the first of ``spots`` (clear spots, best
    first) whose poses solve and whose paths are collision-free; a mobile robot that cannot reach the
    best spot from where it will stand drives closer first."""
    carried = _carried_from(ctx, obj)
    if carried is None:
        return _not_carried(obj)
    hand, seed, base = carried
    first: ChainResult | None = None
    for goal in spots[:_MAX_PLACE_SPOTS]:
        poses = list(place_poses(hand, np.array(obj.position), goal, ctx.rules.motion).items())
        chain = _place_chain(ctx, poses, seed, obj, base, goal)
        if chain.ok:
            if first is not None:
                ctx.reasons.append(f"set {obj.id} down at {_fmt(goal)}: the better spot failed ({first.detail})")
            return chain
        first = first or chain
    assert first is not None
    chain = first
    goal = spots[0]
    poses = list(place_poses(hand, np.array(obj.position), goal, ctx.rules.motion).items())
    if not (chain.out_of_reach and ctx.world.robot.mobile):
        return chain
    placements = base_placements(ctx, goal, start=base)
    nearest: ChainResult | None = None
    for new_base, travel in placements:
        moved = _place_chain(ctx, poses, seed, obj, new_base, goal)
        if moved.ok:
            x, y, yaw = floor_pose(new_base)
            ctx.reasons.append(
                f"the place spot is out of reach; planned a base move of {travel:.2f} m to [{x:.2f}, {y:.2f}]"
                f" facing {math.degrees(yaw):.0f} deg before placing"
            )
            return moved
        nearest = nearest or moved
    return _with_base_attempt(chain, placements, nearest)


def _with_base_attempt(
    chain: ChainResult, placements: list[tuple[pin.SE3, float]], nearest: ChainResult | None
) -> ChainResult:
    """The failure from where the robot stands, plus what the nearest base placement ran into."""
    if not placements or nearest is None:
        return ChainResult(False, {}, f"{chain.detail}; no base pose near it is clear of furniture", chain.time_ms)
    x, y, _ = floor_pose(placements[0][0])
    detail = f"{chain.detail}; from the nearest base placement [{x:.2f}, {y:.2f}]: {nearest.detail}"
    return ChainResult(False, {}, detail, chain.time_ms)


def plan_handover(ctx: RunContext, obj: SceneObject, user: np.ndarray) -> ChainResult:
    """Hand poses that offer the object to the person at ``user`` and then back away; a mobile robot
    that cannot offer it from where it will stand drives to face the person first."""
    carried = _carried_from(ctx, obj)
    if carried is None:
        return _not_carried(obj)
    hand, seed, base = carried
    chain = _handover_chain(ctx, obj, user, hand, seed, base)
    if chain.ok or not ctx.world.robot.mobile:
        return chain
    placements = base_placements(ctx, user, start=base)
    nearest: ChainResult | None = None
    for new_base, travel in placements:
        moved = _handover_chain(ctx, obj, user, hand, seed, new_base)
        nearest = nearest or moved
        if moved.ok:
            x, y, yaw = floor_pose(new_base)
            ctx.reasons.append(
                f"the person is out of reach; planned a base move of {travel:.2f} m to [{x:.2f}, {y:.2f}] facing "
                f"{math.degrees(yaw):.0f} deg before handing over"
            )
            return moved
    return _with_base_attempt(chain, placements, nearest)


def _handover_chain(
    ctx: RunContext, obj: SceneObject, user: np.ndarray, hand: pin.SE3, seed: np.ndarray, base: pin.SE3 | None
) -> ChainResult:
    shoulder = ctx.world.arm.shoulder_in_scene(base)
    point = handover_point(shoulder, user, ctx.rules.motion)
    back = shoulder - point
    back = back / (np.linalg.norm(back) or 1.0) * ctx.rules.motion.approach_m
    poses = [("handover", pin.SE3(hand.rotation, point)), ("retreat", pin.SE3(hand.rotation, point + back))]
    chain = solve_chain(ctx, poses, seed, obj.id, base=base)
    if chain.ok:
        s = chain.solutions
        arm = ctx.world.arm
        contact = _check_segments(
            ctx,
            arm,
            base,
            [
                ("handover", seed, s["handover"].q, _checker(ctx, arm, base, (obj.id,), (), obj.id), ()),
                ("retreat", s["handover"].q, s["retreat"].q, _checker(ctx, arm, base, (obj.id,), (), None), ()),
            ],
        )
        if contact is not None:
            return ChainResult(False, {}, contact, chain.time_ms)
        ctx.poses.update(chain.solutions)
    return chain


def _overlap(a: SceneObject, b: SceneObject) -> bool:
    return all(abs(a.position[i] - b.position[i]) < (a.size[i] + b.size[i]) / 2 for i in range(3))


def boxes_gap(centre_a: np.ndarray, size_a: np.ndarray, centre_b: np.ndarray, size_b: np.ndarray) -> float:
    """Euclidean gap between two axis-aligned boxes (0 when they touch or overlap)."""
    delta = np.abs(centre_a - centre_b) - (size_a + size_b) / 2.0
    return float(np.linalg.norm(np.maximum(delta, 0.0)))


def _fmt(point: np.ndarray) -> str:
    return "[" + ", ".join(f"{v:.3f}" for v in point) + "]"
