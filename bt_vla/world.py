"""The kinematic world a tree acts on: object poses, the arms' joints, the base, the gripper, the clock.

It is a simulation of what the real robot would do: motions move the joints along interpolated paths,
a closed gripper carries its object with the hand, and releasing leaves the object where it was put.
The scene it starts from is never modified.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from bt_vla.clock import Clock, SimClock
from bt_vla.robot import Arm, Robot
from bt_vla.scene import Scene, SceneObject

HELD_JITTER_M = 0.01  # a held object reported this close to where the hand has it is still in the hand


@dataclass
class Held:
    object_id: str
    offset_in_hand: np.ndarray  # object centre in the end-effector frame


@dataclass
class World:
    """``arm`` is the arm in use and ``q`` its joints; the other arms keep theirs in ``q_by_arm``. One
    gripper is simulated: the arm that holds an object stays the arm in use until it lets go."""

    scene: Scene
    robot: Robot
    arm: Arm
    clock: Clock
    q: np.ndarray
    objects: dict[str, SceneObject]
    q_by_arm: dict[str, np.ndarray] = field(default_factory=dict)
    gripper_opening: float = 0.0
    held: Held | None = None
    estop: bool = False
    moved: list[str] = field(default_factory=list)
    given: set[str] = field(default_factory=set)  # handed to the person: no longer an obstacle
    changed: set[str] = field(default_factory=set)  # objects an event added or moved: the guards re-check them
    removed: set[str] = field(default_factory=set)  # objects an event took away
    lost: set[str] = field(default_factory=set)  # objects an event took out of the hand
    fault: str | None = None  # an injected fault waiting for the next action tick ("exception" | "stall")

    @classmethod
    def start(cls, scene: Scene, robot: Robot, clock: Clock | None = None) -> World:
        robot.set_base(robot.home_base)  # a previous run may have driven a mobile base away
        arm = robot.primary
        return cls(
            scene=scene,
            robot=robot,
            arm=arm,
            clock=clock or SimClock(),
            q=arm.q_home.copy(),
            objects={o.id: o for o in scene.objects},
            q_by_arm={name: a.q_home.copy() for name, a in robot.arms.items()},
            estop=scene.estop,
        )

    def q_of(self, arm: Arm) -> np.ndarray:
        return self.q if arm is self.arm else self.q_by_arm[arm.arm_name]

    def use_arm(self, arm: Arm) -> None:
        """Make ``arm`` the arm in use (it keeps the joints it last had)."""
        if arm is self.arm:
            return
        if self.held is not None:
            raise RuntimeError(f"cannot switch to the {arm.arm_name} arm while holding {self.held.object_id}")
        self.q_by_arm[self.arm.arm_name] = self.q.copy()
        self.arm = arm
        self.q = self.q_by_arm[arm.arm_name].copy()

    def apply(self, event) -> str:
        """Apply a world event (bt_vla.events.Event); returns what happened, for the trace."""
        if event.kind == "estop":
            self.estop = bool(event.estop)
            return event.describe()
        if event.kind == "fault":
            self.fault = event.fault
            return event.describe()
        oid = event.object_id
        if event.kind == "add" and oid in self.objects:  # perception re-detected it: a move, not a new object
            event = dataclasses.replace(event, kind="update", position=event.obj.position)
        elif event.kind == "add":
            self.objects[oid] = event.obj
            self.removed.discard(oid)
            self.changed.add(oid)
            return event.describe()
        if oid not in self.objects:
            return f"skipped: {oid} is not in the world"
        if event.kind == "remove":
            if self.held is not None and self.held.object_id == oid:
                self.held = None
                self.lost.add(oid)
            del self.objects[oid]
            self.removed.add(oid)
            self.changed.discard(oid)
            return event.describe()
        obj = self.objects[oid]
        if event.position is not None:
            held = self.held is not None and self.held.object_id == oid
            shift = float(np.linalg.norm(np.array(event.position) - np.array(obj.position)))
            if held and shift <= HELD_JITTER_M:
                pass  # perception noise on what the hand holds: it is still in the hand
            elif held:
                self.held = None  # seen somewhere else: it is no longer in the hand
                self.lost.add(oid)
                self.objects[oid] = obj.moved_to(event.position)
                self.settle(oid)  # and it falls onto whatever is under it
                obj = self.objects[oid]
                self.changed.add(oid)
            else:
                obj = obj.moved_to(event.position)
                self.changed.add(oid)
        if event.weight is not None:
            obj = dataclasses.replace(obj, weight=event.weight)
        self.objects[oid] = obj
        return event.describe()

    def set_base(self, base: pin.SE3) -> None:
        """Move the (mobile) base; a held object moves with the hand."""
        self.robot.set_base(base)
        self.set_joints(self.q)

    def object(self, object_id: str) -> SceneObject:
        return self.objects[object_id]

    def hand_position(self) -> np.ndarray:
        return self.arm.ee_pose(self.q).translation.copy()

    def set_joints(self, q: np.ndarray) -> None:
        self.q = np.asarray(q, dtype=float).copy()
        if self.held is not None:
            hand = self.arm.ee_pose(self.q)
            centre = hand.act(self.held.offset_in_hand)
            self.objects[self.held.object_id] = self.objects[self.held.object_id].moved_to(centre)

    def attach(self, object_id: str) -> None:
        hand = self.arm.ee_pose(self.q)
        centre = np.array(self.objects[object_id].position)
        self.held = Held(object_id, hand.actInv(centre))
        if object_id not in self.moved:
            self.moved.append(object_id)

    def detach(self, settle: bool = True) -> str | None:
        """Let go of the held object; with ``settle`` it comes to rest on whatever is below it."""
        held, self.held = self.held, None
        if held is None:
            return None
        if settle:
            self.settle(held.object_id)
        return held.object_id

    def settle(self, object_id: str) -> None:
        """Drop an object straight down onto the highest surface under its centre (if there is one)."""
        obj = self.objects[object_id]
        x, y = obj.position[0], obj.position[1]
        support: float | None = None
        for other in self.objects.values():
            if other.id == object_id:
                continue
            under = abs(x - other.position[0]) <= other.size[0] / 2 and abs(y - other.position[1]) <= other.size[1] / 2
            if under and other.top <= obj.bottom + 1e-6 and (support is None or other.top > support):
                support = other.top
        if support is not None:
            self.objects[object_id] = obj.moved_to((x, y, support + obj.size[2] / 2))

    def held_object(self) -> SceneObject | None:
        return self.objects[self.held.object_id] if self.held else None

    def final_positions(self) -> dict[str, list[float]]:
        return {
            oid: [round(float(v), 4) for v in self.objects[oid].position] for oid in self.moved if oid in self.objects
        }
