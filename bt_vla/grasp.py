"""Where the hand goes: grasp candidates for an object box, and place / hand-over poses for a held one.

All poses are for the end-effector frame in the scene frame. A top grasp points the tool z axis down
(-z of the scene) and closes the fingers along the tool y axis, which is laid along one of the object's
horizontal box axes: the narrower one first, so the widest range of objects fits the gripper.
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


def grasp_candidates(obj: SceneObject, motion: Motion, max_opening: float, margin: float) -> list[GraspCandidate]:
    """Top grasps closing along y and along x (both finger orientations each), narrower extent first."""
    centre = np.array(obj.position)
    depth = min(motion.finger_depth_m, obj.size[2] / 2.0)
    grasp_point = np.array([centre[0], centre[1], obj.top - depth])
    axes = [
        ("y", np.array([0.0, -1.0, 0.0]), obj.size[1]),
        ("x", np.array([1.0, 0.0, 0.0]), obj.size[0]),
    ]
    axes.sort(key=lambda a: a[2])
    candidates = []
    for axis_name, axis, width in axes:
        for flip, sign in (("", 1.0), ("_flipped", -1.0)):
            rotation = top_down_rotation(sign * axis)
            grasp = pin.SE3(rotation, grasp_point)
            up = np.array([0.0, 0.0, 1.0])
            candidates.append(
                GraspCandidate(
                    name=f"top_{axis_name}{flip}",
                    width=width,
                    fits=width + margin <= max_opening,
                    pre_grasp=pin.SE3(rotation, grasp_point + motion.approach_m * up),
                    grasp=grasp,
                    lift=pin.SE3(rotation, grasp_point + motion.lift_m * up),
                )
            )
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
