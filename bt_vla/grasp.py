"""Where the hand goes: grasp candidates for an object box, and place / hand-over poses for a held one.

All poses are for the end-effector frame in the scene frame: the tool z axis is the approach direction
and the fingers close along the tool y axis. Candidate families, in the rule base's order:

- ``top``: z points down, fingers along one of the box's horizontal axes (narrower first, so the widest
  range of objects fits), each in both finger orientations;
- ``top_rotated``: the same, rotated 45 degrees about the vertical (between the box axes);
- ``side``: the hand level, coming at the object from the shoulder's side (straight, and 45 degrees to
  either side), fingers closing horizontally at the object's middle height.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from bt_vla.rulebase import Motion
from bt_vla.scene import SceneObject


def top_down_rotation(closing_axis: np.ndarray) -> np.ndarray:
    """Rotation whose z axis points down and whose y axis (finger closing direction) is the horizontal
    ``closing_axis``. Then x = y × (0, 0, -1) = (-y_y, y_x, 0), written out because np.cross is slow."""
    ax, ay = float(closing_axis[0]), float(closing_axis[1])
    norm = (ax * ax + ay * ay) ** 0.5
    yx, yy = ax / norm, ay / norm
    return np.array([[-yy, yx, 0.0], [yx, yy, 0.0], [0.0, 0.0, -1.0]])


@dataclass(frozen=True)
class GraspCandidate:
    name: str  # "top_y", "top_x", ... (closing along that object axis)
    width: float  # object extent between the fingers
    fits: bool
    pre_grasp: pin.SE3
    grasp: pin.SE3
    lift: pin.SE3

    def poses(self) -> dict[str, pin.SE3]:
        return {"pre_grasp": self.pre_grasp, "grasp": self.grasp, "lift": self.lift}


def side_rotation(approach: np.ndarray) -> np.ndarray:
    """Rotation whose z axis is the horizontal ``approach`` and whose y axis is horizontal too (fingers
    close sideways); x = y × z then points straight down."""
    dx, dy = float(approach[0]), float(approach[1])
    norm = (dx * dx + dy * dy) ** 0.5
    dx, dy = dx / norm, dy / norm
    return np.array([[0.0, -dy, dx], [0.0, dx, dy], [-1.0, 0.0, 0.0]])


def _extent(obj: SceneObject, axis: np.ndarray) -> float:
    """The box's width along a horizontal direction (the gap the fingers must open to)."""
    return abs(float(axis[0])) * obj.size[0] + abs(float(axis[1])) * obj.size[1]


def grasp_candidates(
    obj: SceneObject,
    motion: Motion,
    max_opening: float,
    margin: float,
    shoulder: np.ndarray | None = None,
) -> list[GraspCandidate]:
    """Every candidate of the rule base's families, in order (side grasps need the ``shoulder``)."""
    centre = np.array(obj.position)
    up = np.array([0.0, 0.0, 1.0])
    candidates = []

    def add(name: str, rotation: np.ndarray, point: np.ndarray, approach: np.ndarray, width: float) -> None:
        candidates.append(
            GraspCandidate(
                name=name,
                width=width,
                fits=width + margin <= max_opening,
                pre_grasp=pin.SE3(rotation, point - motion.approach_m * approach),
                grasp=pin.SE3(rotation, point),
                lift=pin.SE3(rotation, point + motion.lift_m * up),
            )
        )

    depth = min(motion.finger_depth_m, obj.size[2] / 2.0)
    top_point = np.array([centre[0], centre[1], obj.top - depth])
    down = -up
    for family in motion.grasp_families:
        if family == "top":
            axes = [("y", np.array([0.0, -1.0, 0.0])), ("x", np.array([1.0, 0.0, 0.0]))]
            axes.sort(key=lambda a: _extent(obj, a[1]))
        elif family == "top_rotated":
            r = 0.5**0.5
            axes = [("r45", np.array([r, r, 0.0])), ("r135", np.array([-r, r, 0.0]))]
            axes.sort(key=lambda a: _extent(obj, a[1]))
        else:
            axes = []
        for axis_name, axis in axes:
            for flip, sign in (("", 1.0), ("_flipped", -1.0)):
                add(f"top_{axis_name}{flip}", top_down_rotation(sign * axis), top_point, down, _extent(obj, axis))
        if family == "side" and shoulder is not None:
            toward = centre[:2] - np.asarray(shoulder)[:2]
            if float(np.hypot(*toward)) < 1e-6:
                continue
            base_angle = float(np.arctan2(toward[1], toward[0]))
            side_point = np.array([centre[0], centre[1], centre[2]])
            for name, turn in (("side", 0.0), ("side_left", np.pi / 4), ("side_right", -np.pi / 4)):
                a = base_angle + turn
                approach = np.array([np.cos(a), np.sin(a), 0.0])
                closing = np.array([-approach[1], approach[0], 0.0])
                add(name, side_rotation(approach), side_point, approach, _extent(obj, closing))
    return candidates


def resting_centre(held: SceneObject, destination: SceneObject, placement: str, clearance: float) -> np.ndarray:
    """Where ``held``'s box centre ends when set on (or in) ``destination``."""
    x, y = destination.position[0], destination.position[1]
    half_height = held.size[2] / 2.0
    if placement == "in":
        floor = destination.bottom + min(0.01, destination.size[2] * 0.1)
        return np.array([x, y, floor + half_height + clearance])
    return np.array([x, y, destination.top + half_height + clearance])


def place_poses(
    hand_at_grasp: pin.SE3, object_at_grasp: np.ndarray, object_goal: np.ndarray, motion: Motion
) -> dict[str, pin.SE3]:
    """Hand poses that carry the object from its grasp offset to ``object_goal`` and back off."""
    offset = hand_at_grasp.translation - object_at_grasp
    place = pin.SE3(hand_at_grasp.rotation, object_goal + offset)
    up = np.array([0.0, 0.0, motion.approach_m])
    return {
        "pre_place": pin.SE3(place.rotation, place.translation + up),
        "place": place,
        "retreat": pin.SE3(place.rotation, place.translation + up),
    }


def handover_point(shoulder: np.ndarray, user: np.ndarray, motion: Motion) -> np.ndarray:
    """A point on the way from the shoulder to the person, within a comfortable reach."""
    direction = user - shoulder
    distance = float(np.linalg.norm(direction))
    if distance < 1e-9:
        return shoulder.copy()
    reach = max(0.0, min(motion.handover_max_reach_m, distance - motion.handover_standoff_m))
    return shoulder + direction / distance * reach
