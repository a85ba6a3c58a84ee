"""Condition leaves: single-tick checks that bind symbols and prove feasibility before any motion.

Checks that protect people or the robot (graspable, payload, gripper, reach, clearance) are recorded as
safety checks; one that fails makes the decision a ``safety_error``.
"""

from __future__ import annotations

import math

import numpy as np
from py_trees.common import Status

from bt_vla.grasp import resting_centre
from bt_vla.hazards import Situation, explain, first_hazard
from bt_vla.nodes.base import Leaf
from bt_vla.nodes.registry import Param, register
from bt_vla.planning import boxes_gap, plan_grasp, plan_handover, plan_place
from bt_vla.robot import floor_pose

_OBJECT = Param("str", default="target", doc="the symbol naming the object (bound by a ground node)")


@register(
    "ground",
    "condition",
    {
        "ref": Param("str", required=True, doc="object id (usually $target) or 'user'"),
        "as": Param("str", default="target", doc="the symbol to bind"),
    },
    doc="Bind a symbol to a scene object (or the user point); fails if it is not in the world.",
)
class Ground(Leaf):
    def step(self) -> Status:
        ref, symbol = str(self.params["ref"]), self.params.get("as", "target")
        world = self.ctx.world
        if ref == "user":
            if world.scene.user is None:
                return self.fail("the scene has no 'user' point to bring things to")
            self.ctx.bindings[symbol] = "user"
            return self.succeed(f"{symbol} = user at {list(world.scene.user)}")
        if ref not in world.objects:
            return self.fail(f"{ref} is not in the scene any more")
        self.ctx.bindings[symbol] = ref
        return self.succeed(f"{symbol} = {ref} ({world.object(ref).label()})")


@register(
    "confidence",
    "condition",
    {},
    doc="Fail below the low confidence threshold; between low and medium, require confirmation.",
)
class ConfidenceCheck(Leaf):
    def step(self) -> Status:
        conf, t = self.ctx.confidence, self.ctx.rules.thresholds
        if conf is None:
            return self.fail("no confidence was computed for this run")
        if conf.overall < t.low:
            return self.fail(f"confidence {conf.overall:.2f} is below the low threshold {t.low}")
        if conf.overall < t.medium:
            self.ctx.requires_confirmation = True
            return self.succeed(f"confidence {conf.overall:.2f} < {t.medium}: act only after confirmation")
        return self.succeed(f"confidence {conf.overall:.2f} ({conf.level})")


@register("holding", "condition", {"object": _OBJECT}, doc="Succeed if the gripper holds the object.")
class Holding(Leaf):
    def step(self) -> Status:
        held = self.ctx.world.held
        wanted = self.ctx.bound(self.params.get("object", "target"))
        if held is not None and held.object_id == wanted:
            return self.succeed(f"holding {wanted}")
        return self.fail(f"not holding {wanted}")


@register(
    "hand_free",
    "condition",
    {"object": _OBJECT},
    doc="Refuse to pick an object while the gripper holds another one.",
)
class HandFree(Leaf):
    def step(self) -> Status:
        held = self.ctx.world.held
        wanted = self.ctx.bound(self.params.get("object", "target"))
        if held is None or held.object_id == wanted:
            self.ctx.check("hand_free", True, "the gripper is free")
            return self.succeed("the gripper is free")
        detail = f"the gripper already holds {held.object_id}; put it down before picking up {wanted}"
        self.ctx.check("hand_free", False, detail)
        return self.fail(detail)


@register("graspable", "condition", {"object": _OBJECT}, doc="Refuse fixed objects (furniture, surfaces).")
class Graspable(Leaf):
    def step(self) -> Status:
        obj = self.object_for(self.params.get("object", "target"))
        if obj.fixed:
            detail = f"{obj.id} ({obj.cls}) is fixed furniture or a surface and cannot be picked up"
            self.ctx.check("graspable", False, detail)
            return self.fail(detail)
        held = self.ctx.world.held.object_id if self.ctx.world.held else None
        on_top = [o.id for o in self.ctx.world.objects.values() if o.id not in (obj.id, held) and _supports(obj, o)]
        if on_top:  # lifting it would leave them in the air, or drop them
            detail = f"{', '.join(on_top)} rests on {obj.id}; take {'it' if len(on_top) == 1 else 'them'} off first"
            self.ctx.check("graspable", False, detail)
            return self.fail(detail)
        self.ctx.check("graspable", True, f"{obj.id} is movable")
        return self.succeed(f"{obj.id} is movable")


@register("payload_ok", "condition", {"object": _OBJECT}, doc="Refuse objects heavier than the payload limit.")
class PayloadOk(Leaf):
    def step(self) -> Status:
        obj = self.object_for(self.params.get("object", "target"))
        limits = self.ctx.rules.safety
        limit = min(limits.payload_kg, self.ctx.world.arm.gripper.payload_kg)
        weight = obj.weight if obj.weight is not None else limits.unknown_weight_kg
        assumed = "" if obj.weight is not None else " (weight unknown, assumed)"
        passed = weight <= limit
        detail = f"{obj.id} weighs {weight:g} kg{assumed}; limit {limit:g} kg"
        self.ctx.check("payload", passed, detail)
        return self.succeed(detail) if passed else self.fail(detail)


@register("gripper_fits", "condition", {"object": _OBJECT}, doc="Refuse objects wider than the gripper opens.")
class GripperFits(Leaf):
    def step(self) -> Status:
        obj = self.object_for(self.params.get("object", "target"))
        opening = self.ctx.world.arm.gripper.max_opening_m
        margin = self.ctx.rules.safety.gripper_margin_m
        narrowest = min(obj.size[0], obj.size[1])
        longest = max(obj.size)
        most = self.ctx.rules.safety.max_object_size_m
        passed = narrowest + margin <= opening and longest <= most
        detail = (
            f"{obj.id} is {narrowest:.3f} m at its narrowest; the gripper opens {opening:.3f} m (margin {margin} m)"
        )
        if longest > most:
            detail = f"{obj.id} is {longest:.3f} m long, over the {most:g} m largest object the gripper may take"
        self.ctx.check("gripper_fits", passed, detail)
        return self.succeed(detail) if passed else self.fail(detail)


@register(
    "hazard_free",
    "condition",
    {
        "object": _OBJECT,
        "destination": Param("str", default="", doc="symbol of the destination ('destination', 'user'), if any"),
    },
    doc="Refuse the task when a hazard rule of the rule base holds (metal into a microwave, a knife to a person...).",
)
class HazardFree(Leaf):
    def step(self) -> Status:
        ctx = self.ctx
        hazards = ctx.rules.safety.hazards
        situation = situation_for(ctx, self.object_for(self.params.get("object") or "target"), self._destination())
        hazard = first_hazard(hazards, situation)
        if hazard is not None:
            detail = f"{hazard.name}: {explain(hazard, situation)}"
            ctx.check("hazard", False, detail)
            return self.fail(detail)
        detail = f"no hazard rule applies to {ctx.task or 'this task'} ({len(hazards)} rules)"
        ctx.check("hazard", True, detail)
        return self.succeed(detail)

    def _destination(self):
        symbol = self.params.get("destination")
        if not symbol:
            return None
        bound = self.ctx.bound(symbol)
        return "user" if bound == "user" else self.ctx.world.object(bound)


def situation_for(ctx, target, destination, spot=None) -> Situation:
    return Situation(
        task=ctx.task or "",
        target=target,
        destination=destination,
        estop=ctx.world.estop,
        payload_kg=min(ctx.rules.safety.payload_kg, ctx.world.arm.gripper.payload_kg),
        unknown_weight_kg=ctx.rules.safety.unknown_weight_kg,
        spot=spot,
    )


@register(
    "placement_clear",
    "condition",
    {
        "object": _OBJECT,
        "destination": Param("str", default="destination", doc="symbol of the surface or container"),
        "placement": Param("str", default="on", choices=("on", "in"), doc="set it on or in the destination"),
        "at": Param("str", default="", doc="'x,y' to try first (e.g. where the object stood before)"),
    },
    doc="Compute where the object will rest and refuse if it would overlap or crowd another object.",
)
class PlacementClear(Leaf):
    def step(self) -> Status:
        ctx = self.ctx
        obj = self.object_for(self.params.get("object", "target"))
        dest = self.object_for(self.params.get("destination", "destination"))
        placement = self.params.get("placement") or "on"
        if dest.id == obj.id:
            detail = f"cannot put {obj.id} {placement} itself"
            ctx.check("clearance", False, detail)
            return self.fail(detail)
        clearance = ctx.rules.safety.collision_clearance_m
        if placement == "in" and any(obj.size[i] + clearance > dest.size[i] for i in (0, 1)):
            detail = (
                f"{obj.id} ({obj.size[0]:.3f} x {obj.size[1]:.3f} m) does not fit in {dest.id} "
                f"({dest.size[0]:.3f} x {dest.size[1]:.3f} m) with {clearance * 100:.1f} cm clearance"
            )
            ctx.check("clearance", False, detail)
            return self.fail(detail)
        centre = resting_centre(obj, dest, placement, ctx.rules.motion.place_clearance_m)
        preferred = _parse_spot(self.params.get("at") or "", centre)
        size = np.array(obj.size)
        supports = {o.id for o in ctx.world.objects.values() if _supports(o, dest)}
        skip = {obj.id, dest.id, *supports, *ctx.world.given}
        others = [o for o in ctx.world.objects.values() if o.id not in skip]
        clear_spots, blocker, spot_hazard = [], None, None
        for spot in [*preferred, *_spots(centre, obj, dest, clearance)]:
            at_spot = situation_for(ctx, obj, dest, tuple(spot))
            hazard = first_hazard(ctx.rules.safety.hazards, at_spot, True)
            if hazard is not None:
                if preferred and spot is preferred[0]:  # the spot the person asked for: refuse, do not move it
                    detail = f"{hazard.name}: {explain(hazard, at_spot)}"
                    ctx.check("hazard", False, detail)
                    return self.fail(detail)
                spot_hazard = spot_hazard or hazard
                continue
            gaps = [(boxes_gap(spot, size, np.array(o.position), np.array(o.size)), o.id) for o in others]
            closest = min(gaps, default=(np.inf, None))
            if closest[0] >= clearance:
                clear_spots.append(spot)
            elif blocker is None:
                blocker = closest  # what is in the way at the preferred (central) spot
        goal = clear_spots[0] if clear_spots else None
        if goal is None and spot_hazard is not None and blocker is None:
            detail = f"{spot_hazard.name}: {spot_hazard.reason} (every spot on {dest.id} is too close to its edge)"
            ctx.check("hazard", False, detail)
            return self.fail(detail)
        if goal is None:
            gap, other_id = blocker if blocker is not None else (0.0, "?")
            detail = (
                f"{obj.id} set {placement} {dest.id} would be {gap * 100:.1f} cm from {other_id}; "
                f"clearance {clearance * 100:.1f} cm, and no other spot {placement} {dest.id} is clear"
            )
            ctx.check("clearance", False, detail)
            return self.fail(detail)
        ctx.place_goals[obj.id] = clear_spots  # best first; reachable(place) takes the first the hand can use
        detail = f"{obj.id} fits {placement} {dest.id} at [{', '.join(f'{v:.3f}' for v in goal)}]"
        ctx.check("clearance", True, detail)
        return self.succeed(detail)


def _parse_spot(text: str, centre: np.ndarray) -> list[np.ndarray]:
    if not text:
        return []
    try:
        x, y = (float(v) for v in text.split(","))
    except ValueError as exc:
        raise ValueError(f"placement spot {text!r} is not 'x,y'") from exc
    return [np.array([x, y, centre[2]])]


def _spots(centre: np.ndarray, obj, dest, clearance: float) -> list[np.ndarray]:
    """Where on (or in) ``dest`` the object may go: its centre first, then a 5 x 5 grid of spots that keep
    the object's footprint on the destination, nearest to the centre first."""
    reach = [max(0.0, (dest.size[i] - obj.size[i]) / 2 - clearance) for i in (0, 1)]
    spots = [
        centre + np.array([fx * reach[0], fy * reach[1], 0.0])
        for fx in (-1.0, -0.5, 0.0, 0.5, 1.0)
        for fy in (-1.0, -0.5, 0.0, 0.5, 1.0)
    ]
    return sorted(spots, key=lambda p: (float(np.linalg.norm(p[:2] - centre[:2])), p[0], p[1]))


def _supports(lower, upper) -> bool:
    """Does ``lower`` carry ``upper`` (upper's bottom on lower's top, footprints overlapping)?"""
    if lower.id == upper.id or abs(upper.bottom - lower.top) > 0.01:
        return False
    return all(abs(upper.position[i] - lower.position[i]) <= (upper.size[i] + lower.size[i]) / 2 for i in (0, 1))


@register(
    "reachable",
    "condition",
    {
        "object": _OBJECT,
        "for": Param("str", default="grasp", choices=("grasp", "place", "handover"), doc="which motion to prove"),
    },
    doc="Solve IK for every pose of the motion on the real robot model; refuse if any is unreachable.",
)
class Reachable(Leaf):
    def step(self) -> Status:
        ctx = self.ctx
        obj = self.object_for(self.params.get("object", "target"))
        purpose = self.params.get("for") or "grasp"
        if purpose == "grasp":
            plan, failures = plan_grasp(ctx, obj)
            if plan is None:
                ctx.grasp_failures[obj.id] = failures
                detail = f"{obj.id} cannot be grasped: " + "; ".join(failures)
                ctx.check("reachable", False, detail)
                return self.fail(detail)
            arm = f" with the {plan.arm.arm_name} arm" if len(ctx.world.robot.arms) > 1 else ""
            detail = f"{obj.id} grasp {plan.candidate.name}{arm}: {plan.chain.detail}{_clear(ctx)}"
            if plan.base is not None:
                x, y, yaw = floor_pose(plan.base)
                detail += f" after driving to [{x:.2f}, {y:.2f}, {math.degrees(yaw):.0f} deg]"
            if failures:
                detail += f" (rejected: {'; '.join(failures)})"
            ctx.check("reachable", True, detail)
            return self.succeed(detail)
        elif purpose == "place":
            goal = ctx.place_goals.get(obj.id)
            if not goal:
                return self.fail(f"no placement computed for {obj.id} (add placement_clear before reachable)")
            chain = plan_place(ctx, obj, goal)
            detail = f"placing {obj.id}: {chain.detail}"
        else:
            user = ctx.world.scene.user
            if user is None:
                return self.fail("the scene has no 'user' point")
            chain = plan_handover(ctx, obj, np.array(user))
            detail = f"handing {obj.id} over: {chain.detail}"
        if chain.ok:
            detail += _clear(ctx)
        ctx.check("reachable", chain.ok, detail)
        return self.succeed(detail) if chain.ok else self.fail(detail)


def _clear(ctx) -> str:
    return ", paths collision-free" if ctx.rules.motion.collision_check else ""
