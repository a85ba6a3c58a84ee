"""Collision checks of planned joint paths with coal (through Pinocchio's geometry models).

The arm's collision model is the robot's URDF collision geometry, reduced exactly like the arm's
kinematic model (locked joints become fixed), with every mesh replaced by its convex form: the
example-robot-data meshes are convex hulls already, so this is exact and about twice as fast, and it
makes an object wholly inside a link a collision (a hollow mesh would miss it). Scene objects are
boxes; a grasped object is a box fixed to the hand. Robot parts that cannot move (a humanoid's legs, a
Panda's base link on its table) are not checked against the scene: they do not move along a path.

A pair counts as colliding when the two bodies come closer than the clearance (coal's security margin),
so a path that only grazes an object is refused too. Paths are checked at configurations no more than
``resolution`` radians apart on every joint.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Iterable
from dataclasses import dataclass

import coal
import numpy as np
import pinocchio as pin

from bt_vla.resources import mesh_package_root
from bt_vla.robot import Arm

HELD = "__held__"


@dataclass(frozen=True)
class Box:
    """A scene object for collision purposes: id, centre and full size in the scene frame."""

    id: str
    centre: tuple[float, float, float]
    size: tuple[float, float, float]


@dataclass(frozen=True)
class HeldBox:
    """The grasped object: its box and where it sits in the end-effector frame."""

    id: str
    size: tuple[float, float, float]
    in_hand: pin.SE3


@dataclass(frozen=True)
class Contact:
    robot_body: str
    scene_body: str
    fraction: float  # where along the path (0 = start, 1 = end)
    q: np.ndarray

    def describe(self) -> str:
        return f"{self.robot_body} would hit {self.scene_body} ({self.fraction:.0%} of the way)"


class ArmGeometry:
    """The collision bodies of one arm, loaded once per arm (mesh loading costs tens of milliseconds)."""

    def __init__(self, arm: Arm):
        robot = arm.robot
        index = list(robot.arms).index(arm.arm_name)
        _, _, locked = robot.models.arms[index]
        share = mesh_package_root(robot.config.urdf)
        full_geometry = pin.buildGeomFromUrdf(
            robot.full_model, str(robot.config.urdf), pin.COLLISION, package_dirs=[share]
        )
        # the fingers are checked open: the hand goes in open and only closes on the object, so open is
        # the widest they ever are near anything else
        reference = robot.models.reference.copy()
        full = robot.full_model
        for name in arm.gripper.joints:
            joint = full.joints[full.getJointId(name)]
            reference[joint.idx_q] = full.upperPositionLimit[joint.idx_q]
        if locked:
            model, geometry = pin.buildReducedModel(full, full_geometry, list(locked), reference)
        else:
            model, geometry = robot.full_model, full_geometry
        if model.nq != arm.model.nq or [model.names[i] for i in range(1, model.njoints)] != arm.joint_names:
            raise RuntimeError(f"{arm.label}: collision model does not match the arm's kinematic model")
        for obj in geometry.geometryObjects:
            if isinstance(obj.geometry, coal.BVHModelBase):
                obj.geometry.buildConvexRepresentation(False)
                obj.geometry = obj.geometry.convex
        self.arm = arm
        self.model = model
        self.data = model.createData()
        self.geometry = geometry
        ee_joint = arm.model.frames[arm.ee_frame].parentJoint
        self.ee_joint = ee_joint
        self.ee_placement = arm.model.frames[arm.ee_frame].placement  # end effector in its joint's frame
        self.moving = [i for i, g in enumerate(geometry.geometryObjects) if g.parentJoint != 0]
        self.hand = {i for i in self.moving if geometry.geometryObjects[i].parentJoint == ee_joint}
        self.body_names = [_body_name(model, g) for g in geometry.geometryObjects]


def _body_name(model: pin.Model, obj: pin.GeometryObject) -> str:
    return model.frames[obj.parentFrame].name if obj.parentFrame < len(model.frames) else obj.name


@functools.lru_cache(maxsize=16)
def arm_geometry(arm: Arm) -> ArmGeometry:
    return ArmGeometry(arm)


_CHECKERS: dict[tuple, PathChecker] = {}
_MAX_CHECKERS = 64


def path_checker(
    arm: Arm, boxes: tuple[Box, ...], base: pin.SE3, clearance: float, held: HeldBox | None = None
) -> PathChecker:
    """A checker for this arm among these boxes, reused while the same scene is decided again (building
    one costs about a millisecond; checking a path about half of that)."""
    key = (
        id(arm),
        boxes,
        tuple(np.round(base.homogeneous, 9).ravel()),
        clearance,
        None if held is None else (held.id, held.size, tuple(np.round(held.in_hand.homogeneous, 9).ravel())),
    )
    checker = _CHECKERS.get(key)
    if checker is None:
        if len(_CHECKERS) >= _MAX_CHECKERS:
            _CHECKERS.pop(next(iter(_CHECKERS)))
        checker = _CHECKERS[key] = PathChecker(arm_geometry(arm), boxes, base, clearance, held)
    return checker


class PathChecker:
    """One arm among one set of scene boxes (plus, optionally, a held box), with the robot at ``base``."""

    def __init__(
        self,
        geometry: ArmGeometry,
        boxes: Iterable[Box],
        base: pin.SE3,
        clearance: float,
        held: HeldBox | None = None,
    ):
        self.g = geometry
        gm = geometry.geometry.clone()
        gm.removeAllCollisionPairs()
        base_inv = base.inverse()
        self.box_index: dict[str, int] = {}
        for box in boxes:
            placement = base_inv * pin.SE3(np.eye(3), np.array(box.centre, dtype=float))
            obj = pin.GeometryObject(box.id, 0, 0, placement, coal.Box(*box.size))
            self.box_index[box.id] = gm.addGeometryObject(obj)
        robot_bodies = list(geometry.moving)
        self.held_index: int | None = None
        if held is not None:
            placement = geometry.ee_placement * held.in_hand
            obj = pin.GeometryObject(HELD, geometry.ee_joint, geometry.arm.ee_frame, placement, coal.Box(*held.size))
            self.held_index = gm.addGeometryObject(obj)
            robot_bodies.append(self.held_index)
        self.names = {**dict(enumerate(geometry.body_names)), **{i: b for b, i in self.box_index.items()}}
        if held is not None:
            self.names[self.held_index] = f"{held.id} (held)"
        # one call for every (robot body, box) pair: a Python loop of addCollisionPair costs more than the rest
        wanted = np.zeros((gm.ngeoms, gm.ngeoms), dtype=bool)
        box_ids = sorted(self.box_index.values())
        wanted[np.ix_(robot_bodies, box_ids)] = True
        wanted |= wanted.T
        gm.setCollisionPairs(wanted, True)
        robot_set = set(robot_bodies)  # the held box comes after the scene boxes: put the robot side first
        self.pairs = [(p.first, p.second) if p.first in robot_set else (p.second, p.first) for p in gm.collisionPairs]
        self.gm = gm
        self.gd = gm.createData()
        for request in self.gd.collisionRequests:
            request.security_margin = clearance
        self.clearance = clearance
        self._labels = [
            ("held" if r == self.held_index else ("hand" if r in geometry.hand else "arm"), self.names[b])
            for r, b in self.pairs
        ]
        self._state = [(True, clearance)] * len(self.pairs)
        self._settings: tuple = ((), ())

    def check(
        self,
        q_from: np.ndarray,
        q_to: np.ndarray,
        resolution: float,
        skip: Iterable[tuple[str, str]] = (),
        touch: Iterable[tuple[str, str]] = (),
    ) -> Contact | None:
        """The first contact along the straight joint-space path ``q_from`` -> ``q_to``, or None.
        Pairs are (robot part, scene id) with the part 'hand' (the end-effector link and everything fixed
        to it), 'held' or 'arm' (the rest): ``skip`` pairs are not checked (contact is the point), ``touch``
        pairs may touch but not overlap (no clearance: fingertips closing just above a table)."""
        self._activate(set(skip), set(touch))
        steps = max(1, math.ceil(float(np.max(np.abs(q_to - q_from))) / resolution))
        model, data, gm, gd = self.g.model, self.g.data, self.gm, self.gd
        for k in range(steps + 1):
            t = k / steps
            q = q_from + (q_to - q_from) * t
            if pin.computeCollisions(model, data, gm, gd, q, True):
                for index, (robot_body, scene_body) in enumerate(self.pairs):
                    if gd.collisionResults[index].isCollision():
                        return Contact(self.names[robot_body], self.names[scene_body], t, q)
        return None

    def clear_at(
        self, q: np.ndarray, skip: Iterable[tuple[str, str]] = (), touch: Iterable[tuple[str, str]] = ()
    ) -> bool:
        """Is the configuration ``q`` itself free (same pair rules as ``check``)?"""
        self._activate(set(skip), set(touch))
        return not pin.computeCollisions(self.g.model, self.g.data, self.gm, self.gd, q, True)

    def contact_at(
        self, q: np.ndarray, skip: Iterable[tuple[str, str]] = (), touch: Iterable[tuple[str, str]] = ()
    ) -> Contact | None:
        """The contact at configuration ``q``, or None when it is free."""
        if self.clear_at(q, skip, touch):
            return None
        for index, (robot_body, scene_body) in enumerate(self.pairs):
            if self.gd.collisionResults[index].isCollision():
                return Contact(self.names[robot_body], self.names[scene_body], 1.0, q)
        return None

    def configurations_checked(self, q_from: np.ndarray, q_to: np.ndarray, resolution: float) -> int:
        return max(1, math.ceil(float(np.max(np.abs(q_to - q_from))) / resolution)) + 1

    def _activate(self, skip: set[tuple[str, str]], touch: set[tuple[str, str]]) -> None:
        settings = (tuple(sorted(skip)), tuple(sorted(touch)))
        if settings == self._settings:
            return
        self._settings = settings
        for index, label in enumerate(self._labels):
            wanted = (label not in skip, 0.0 if label in touch else self.clearance)
            if wanted == self._state[index]:
                continue
            self._state[index] = wanted
            if wanted[0]:
                self.gd.activateCollisionPair(index)
            else:
                self.gd.deactivateCollisionPair(index)
            self.gd.collisionRequests[index].security_margin = wanted[1]
