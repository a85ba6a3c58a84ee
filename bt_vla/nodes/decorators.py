"""Decorators: ``safety`` (guards checked before and during every tick of its child) and ``timeout``
(on the run's injectable clock, not ``time.monotonic``)."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pinocchio as pin
import py_trees
from py_trees.common import Status

from bt_vla.collision import Box, HeldBox, path_checker
from bt_vla.context import RunContext
from bt_vla.nodes.registry import Param, lookup, register
from bt_vla.planning import in_workspace
from bt_vla.rulebase import GUARD_NAMES


@register(
    "safety",
    "decorator",
    {
        "guards": Param(
            "list",
            choices=GUARD_NAMES,
            min_items=1,
            doc="guards to check; default: the rule base's `guards` (estop, workspace, payload, target, obstacles);"
            " the e-stop is checked whatever the list says",
        )
    },
    doc="Check guards before the child starts and on every tick while it runs; on a violation halt the "
    "child in the same tick and fail with the rule that fired.",
)
class Safety(py_trees.decorators.Decorator):
    def __init__(self, name: str, child: py_trees.behaviour.Behaviour, ctx: RunContext | None, **params):
        super().__init__(name=name, child=child)
        self.ctx = ctx
        self.guards = params.get("guards")
        self.path = name
        # a branch that cannot move the robot (hold still, ask a question) is never blocked: stopping
        # and talking stay possible under an e-stop and after a violation
        self.always_allowed = all(
            (spec := lookup(getattr(node, "node_type", ""))) is not None and not spec.moves
            for node in child.iterate()
            if not node.children
        )

    def tick(self) -> Iterator[py_trees.behaviour.Behaviour]:
        violation = None if self.always_allowed else self.violation()
        if violation is None:
            yield from super().tick()
            return
        if self.status != Status.RUNNING:
            self.initialise()
        self.feedback_message = violation
        self.stop(Status.FAILURE)  # halts a running child in this same tick
        yield self

    def update(self) -> Status:
        self.feedback_message = self.decorated.feedback_message
        return self.decorated.status

    def violation(self) -> str | None:
        ctx = self.ctx
        if ctx.violation is not None:
            return f"not started: an earlier safety violation ({ctx.violation})"
        guards = self.guards if self.guards is not None else ctx.rules.safety.guards
        world = ctx.world
        failed: tuple[str, str] | None = None
        if world.estop:  # always: no rule base or tree can switch the e-stop guard off
            failed = ("estop", "the emergency stop is engaged")
        elif "workspace" in guards and not in_workspace(ctx, world.hand_position()):
            failed = (
                "workspace",
                f"the hand at {np.round(world.hand_position(), 3).tolist()} left the workspace",
            )
        elif "payload" in guards and world.held is not None:
            held = world.held_object()
            limit = min(ctx.rules.safety.payload_kg, world.arm.gripper.payload_kg)
            weight = held.weight if held.weight is not None else ctx.rules.safety.unknown_weight_kg
            if weight > limit:
                failed = ("payload", f"holding {held.id} of {weight:g} kg, over the {limit:g} kg limit")
        if failed is None and "target" in guards:
            why = self._target_problem()
            failed = ("target", why) if why else None
        if failed is None and "obstacles" in guards and world.changed:
            why = self._obstacle_problem()
            failed = ("obstacles", why) if why else None
        if failed is None:
            return None
        ctx.check(failed[0], False, failed[1])
        return f"safety guard '{failed[0]}' fired: {failed[1]}"

    def _target_problem(self) -> str | None:
        """The target moved, vanished or left the hand since its grasp was planned (by an event: what
        the robot itself did to it is the plan)."""
        ctx, world = self.ctx, self.ctx.world
        target = ctx.bindings.get("target")
        if target is None or target == "user":
            return None
        if target in world.lost:
            return f"{target} is no longer in the hand"
        if target in world.removed:
            return f"{target} is gone from the scene"
        planned = ctx.grasps.get(target)
        held = world.held is not None and world.held.object_id == target
        if planned is None or held or target in world.moved or target not in world.objects:
            return None
        shift = float(np.linalg.norm(np.array(world.objects[target].position) - np.array(planned[0])))
        if shift > TARGET_TOLERANCE_M:
            return f"{target} moved {shift * 100:.1f} cm since its grasp was planned"
        return None

    def _obstacle_problem(self) -> str | None:
        """An object an event added or moved is in the way of the rest of the running motion."""
        ctx, world = self.ctx, self.ctx.world
        running = [n for n in self.decorated.iterate() if n.status == Status.RUNNING and getattr(n, "waypoints", None)]
        held_id = world.held.object_id if world.held is not None else None
        ids = sorted(
            i for i in world.changed if i in world.objects and i != held_id and i != ctx.bindings.get("target")
        )
        if not running or not ids:
            return None
        boxes = tuple(Box(i, world.objects[i].position, world.objects[i].size) for i in ids)
        held = None
        if world.held is not None:
            hand = world.arm.ee_pose(world.q)
            obj = world.objects[held_id]
            held = HeldBox(held_id, obj.size, pin.SE3(hand.rotation.T, world.held.offset_in_hand))
        checker = path_checker(world.arm, boxes, world.robot.base, ctx.rules.safety.arm_clearance_m, held)
        for q in [world.q, *running[0].waypoints]:
            contact = checker.contact_at(q)
            if contact is not None:
                return f"{contact.scene_body} is in the way: {contact.robot_body} would hit it"
        return None


TARGET_TOLERANCE_M = 0.01  # a target that moved more than this since planning invalidates the plan


@register(
    "timeout",
    "decorator",
    {
        "seconds": Param(
            "float", positive=True, doc="limit in simulated seconds; default: the rule base's timeout for the child"
        )
    },
    doc="Fail (and halt the child) when the child runs longer than the limit on the run's clock.",
)
class Timeout(py_trees.decorators.Decorator):
    def __init__(self, name: str, child: py_trees.behaviour.Behaviour, ctx: RunContext | None, **params):
        super().__init__(name=name, child=child)
        self.ctx = ctx
        self.seconds = params.get("seconds")
        self.path = name
        self.started = 0.0

    def limit(self) -> float:
        if self.seconds is not None:
            return float(self.seconds)
        return self.ctx.rules.safety.timeout_for(getattr(self.decorated, "node_type", "default"))

    def initialise(self) -> None:
        self.started = self.ctx.world.clock.now()

    def update(self) -> Status:
        status = self.decorated.status
        if status in (Status.SUCCESS, Status.FAILURE):
            self.feedback_message = self.decorated.feedback_message
            return status
        elapsed = self.ctx.world.clock.now() - self.started
        if elapsed >= self.limit():
            self.feedback_message = f"timed out after {elapsed:.1f} s (limit {self.limit():g} s)"
            self.ctx.reasons.append(f"{self.path}: {self.feedback_message}")
            return Status.FAILURE
        return status
