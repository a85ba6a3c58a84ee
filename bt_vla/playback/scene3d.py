"""The meshcat commands that draw a plan: robot, scene objects, destination marks, camera and animation.

One list of commands feeds both outputs, the live viewer (sent over ZeroMQ) and the HTML export
(embedded), so what a user watches live is what a colleague opens from the file. The tree under
``/bt_vla`` is: ``robot`` (the base pose) with one node per joint (its pose in the base frame) holding
that joint's parts; ``objects/<id>`` with the body (and ``highlight`` on a target); ``destination/<id>``
(a '/' in an id is written ``%2F``).
Only nodes that move get animation tracks, so a long drive does not repeat every static part.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pinocchio as pin

from bt_vla.playback.meshes import Y_TO_Z, Part
from bt_vla.playback.timeline import Timeline
from bt_vla.scene import Scene, SceneObject

ROOT = "bt_vla"
# classes drawn as upright cylinders (the scene format gives boxes; collisions keep the box)
ROUND_CLASSES = frozenset({"cup", "mug", "bottle", "can", "glass", "jar", "bowl", "vase", "tumbler", "flask"})
COLORS = {
    "red": (0.85, 0.12, 0.12), "blue": (0.12, 0.35, 0.85), "green": (0.15, 0.65, 0.25),
    "yellow": (0.95, 0.85, 0.15), "orange": (0.95, 0.55, 0.1), "purple": (0.55, 0.25, 0.7),
    "pink": (0.95, 0.55, 0.7), "white": (0.96, 0.96, 0.96), "black": (0.12, 0.12, 0.12),
    "grey": (0.55, 0.55, 0.58), "gray": (0.55, 0.55, 0.58), "silver": (0.75, 0.75, 0.78),
    "brown": (0.55, 0.36, 0.2), "beige": (0.9, 0.85, 0.7), "gold": (0.85, 0.7, 0.2),
}  # fmt: skip
UNKNOWN_COLOR = (0.7, 0.7, 0.7)
HIGHLIGHT = (1.0, 0.78, 0.0)
DESTINATION = (0.1, 0.8, 0.3)


def scene_commands(
    timeline: Timeline, robot_model: pin.Model, parts: tuple[Part, ...], scene: Scene, targets: tuple[str, ...]
) -> list[Any]:
    """Every command that draws ``timeline`` (its first frame) and animates it, in sending order."""
    import meshcat.commands as mc
    from meshcat.animation import Animation

    cmds: list[Any] = [mc.Delete(_path(ROOT))]
    for name in ("Background", "Grid", "Axes"):  # the page gives the background; a grid would cut tables
        cmds.append(mc.SetProperty("visible", False, _top(name)))
    data = robot_model.createData()
    kinematics = [_joint_placements(robot_model, data, frame.q) for frame in timeline.frames]
    local = [k[1] for k in kinematics]
    joints = _with_ancestors(robot_model, {p.joint for p in parts})
    nodes = {j: _path(ROOT, "robot", *_joint_chain(robot_model, j)) for j in joints}
    first = timeline.frames[0]
    cmds.append(mc.SetTransform(first.base.homogeneous, _path(ROOT, "robot")))
    for j in joints:
        cmds.append(mc.SetTransform(local[0][j], nodes[j]))
    for part in parts:
        path = (nodes[part.joint] if part.joint else _path(ROOT, "robot")).append(part.name)
        cmds.append(mc.SetObject(part.geometry, _material(part.color[:3], part.color[3]), path))
        cmds.append(mc.SetTransform(part.placement, path))
    cmds.extend(_object_commands(scene, targets, first.objects, timeline.gone))
    cmds.extend(_destination_commands(scene, timeline))
    # nodes nest like the kinematic tree, so only a joint whose own angle changes needs keys
    changes = np.max(np.abs(np.asarray(local) - np.asarray(local[0])), axis=(0, 2, 3))
    moving = [j for j in joints if changes[j] > 1e-7]
    # the camera frames what moves (the working arm, not a humanoid's legs), where it drives, and the objects
    moved_set = set(moving)
    focus = [j for j in joints if moved_set & set(_ancestors(robot_model, j))] or joints
    count = len(timeline.frames)
    robot_points = [
        (timeline.frames[k].base.homogeneous @ kinematics[k][0][j])[:3, 3]
        for k in sorted({0, count // 2, count - 1})
        for j in focus
    ] + [f.base.translation for f in timeline.frames]
    cmds.extend(_camera_commands(scene, first.base, robot_points))

    animation = Animation(default_framerate=timeline.fps)
    base_moves = any(not first.base.isApprox(f.base, 1e-9) for f in timeline.frames)
    carried = [
        i for i in first.objects if any(not first.objects[i].isApprox(f.objects[i], 1e-9) for f in timeline.frames)
    ]
    for k, frame in enumerate(timeline.frames):
        at = frame.t * timeline.fps
        if base_moves:
            _key(animation, _path(ROOT, "robot"), at, frame.base.homogeneous)
        for j in moving:
            _key(animation, nodes[j], at, local[k][j])
        for object_id in carried:
            _key(animation, _path(ROOT, "objects", _node(object_id)), at, frame.objects[object_id].homogeneous)
    if animation.clips:
        cmds.append(mc.SetAnimation(animation, play=True, repetitions=1))
    return cmds


def _path(*names: str) -> Any:
    from meshcat.path import Path

    return Path(("meshcat", *names))


def _top(*names: str) -> Any:
    """A path outside the drawing: the viewer's own background, grid, axes and camera."""
    from meshcat.path import Path

    return Path(names)


def _joint_chain(model: pin.Model, joint: int) -> list[str]:
    """Joint names from the robot's root down to ``joint``: its node's path under ``robot``."""
    chain = []
    while joint > 0:
        chain.append(model.names[joint])
        joint = model.parents[joint]
    return chain[::-1]


def _ancestors(model: pin.Model, joint: int) -> list[int]:
    """``joint`` and the joints above it, up to (not including) the root."""
    out = []
    while joint > 0:
        out.append(joint)
        joint = model.parents[joint]
    return out


def _with_ancestors(model: pin.Model, joints: set[int]) -> list[int]:
    out = set()
    for j in joints:
        while j > 0 and j not in out:
            out.add(j)
            j = model.parents[j]
    return sorted(out)


def _joint_placements(model: pin.Model, data: pin.Data, q: np.ndarray) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """Each joint's pose in the base frame and in its parent joint's frame."""
    pin.forwardKinematics(model, data, q)
    world = [data.oMi[j].homogeneous.copy() for j in range(model.njoints)]
    parent = [data.liMi[j].homogeneous.copy() for j in range(model.njoints)]
    return world, parent


def _key(animation: Any, path: Any, at: float, matrix: np.ndarray) -> None:
    from meshcat.animation import AnimationClip

    clip = animation.clips.get(path)
    if clip is None:
        clip = animation.clips[path] = AnimationClip(fps=animation.default_framerate)
    quaternion = pin.Quaternion(matrix[:3, :3]).coeffs()  # x, y, z, w: three.js's order
    clip.set_property(at, "position", "vector3", [round(float(v), 5) for v in matrix[:3, 3]])
    clip.set_property(at, "quaternion", "quaternion", [round(float(v), 6) for v in quaternion])


def _material(rgb: tuple[float, ...], opacity: float = 1.0) -> Any:
    import meshcat.geometry as mg

    color = int(rgb[0] * 255) << 16 | int(rgb[1] * 255) << 8 | int(rgb[2] * 255)
    return mg.MeshPhongMaterial(color=color, opacity=opacity, transparent=opacity < 1.0)


def _muted(rgb: tuple[float, float, float]) -> tuple[float, float, float]:
    grey = sum(rgb) / 3.0
    return tuple(0.45 * c + 0.55 * (0.5 * grey + 0.5 * 0.85) for c in rgb)  # type: ignore[return-value]


def _body(obj: SceneObject) -> Any:
    import meshcat.geometry as mg

    sx, sy, sz = obj.size
    if obj.cls in ROUND_CLASSES:
        return mg.Cylinder(sz, min(sx, sy) / 2.0)
    return mg.Box([sx, sy, sz])


def _node(object_id: str) -> str:
    """A scene id as one node name: meshcat paths split on '/'."""
    return object_id.replace("%", "%25").replace("/", "%2F")


def _object_commands(
    scene: Scene, targets: tuple[str, ...], moved: dict[str, pin.SE3], gone: tuple[str, ...]
) -> list[Any]:
    import meshcat.commands as mc
    import meshcat.geometry as mg

    cmds = []
    for obj in scene.objects:
        if obj.id in gone:
            continue
        node = _path(ROOT, "objects", _node(obj.id))
        pose = moved[obj.id].homogeneous if obj.id in moved else _translation(obj.position)
        cmds.append(mc.SetTransform(pose, node))
        rgb = COLORS.get((obj.color or "").lower(), UNKNOWN_COLOR)
        local = Y_TO_Z if obj.cls in ROUND_CLASSES else np.eye(4)
        material = _material(_muted(rgb), 0.8) if obj.fixed else _material(rgb)
        cmds.append(mc.SetObject(_body(obj), material, node.append("body")))
        cmds.append(mc.SetTransform(local, node.append("body")))
        if obj.id in targets:
            halo = mg.Box([s + 0.025 for s in obj.size])
            cmds.append(mc.SetObject(halo, _material(HIGHLIGHT, 0.35), node.append("highlight")))
    if scene.user is not None:
        cmds.append(mc.SetObject(mg.Sphere(0.035), _material((0.95, 0.75, 0.6), 0.7), _path(ROOT, "user")))
        cmds.append(mc.SetTransform(_translation(scene.user), _path(ROOT, "user")))
    return cmds


def _destination_commands(scene: Scene, timeline: Timeline) -> list[Any]:
    """Where each object the plan lets go of ends up: a flat green pad under it on a surface, a green
    sphere around it where it was handed to the person."""
    import meshcat.commands as mc
    import meshcat.geometry as mg

    cmds = []
    by_id = {o.id: o for o in scene.objects}
    last = timeline.frames[-1]
    for object_id, action in timeline.released_by.items():
        obj = by_id[object_id]
        final = last.objects[object_id].translation
        node = _path(ROOT, "destination", _node(object_id))
        if action == "hand_over":
            marker, at = mg.Sphere(0.5 * float(np.linalg.norm(obj.size)) + 0.02), final
        else:
            marker = mg.Box([obj.size[0] + 0.03, obj.size[1] + 0.03, 0.004])
            at = [final[0], final[1], final[2] - obj.size[2] / 2.0 + 0.002]
        cmds.append(mc.SetObject(marker, _material(DESTINATION, 0.4 if action == "hand_over" else 0.55), node))
        cmds.append(mc.SetTransform(_translation(at), node))
    return cmds


def _camera_commands(scene: Scene, base: pin.SE3, robot_points: list[np.ndarray]) -> list[Any]:
    """Look at the middle of the robot (where it starts, ends and drives) and the movable objects from one
    front corner, above: the corner away from the person, who would otherwise stand in the way."""
    import meshcat.commands as mc

    points = np.vstack(
        [np.asarray(p) for p in robot_points] + [np.array(o.position) for o in scene.objects if not o.fixed]
    )
    centre = (points.min(axis=0) + points.max(axis=0)) / 2.0
    extent = float(np.max(points.max(axis=0) - points.min(axis=0)))
    distance = max(1.1, 0.8 * extent + 0.5)
    yaw = math.atan2(float(base.rotation[1, 0]), float(base.rotation[0, 0]))
    # the front corners first, then the back ones; keep the one with the most room around the camera
    candidates = [yaw + a for a in (-0.9, 0.9, -2.2, 2.2)]
    offsets = [distance * _unit(np.array([math.cos(a), math.sin(a), 0.6])) for a in candidates]
    obstacles = [(np.array(o.position), 0.5 * float(np.linalg.norm(o.size))) for o in scene.objects if o.fixed]
    if scene.user is not None:
        obstacles.append((np.array(scene.user), 0.3))

    def room(offset: np.ndarray) -> float:
        eye = centre + offset
        return min((float(np.linalg.norm(eye - c)) - r for c, r in obstacles), default=math.inf)

    # the first corner with a clear view (no furniture or person within 40 cm of the camera), else the roomiest
    clear = [k for k in range(len(offsets)) if room(offsets[k]) > 0.4]
    offset = offsets[clear[0] if clear else max(range(len(offsets)), key=lambda k: room(offsets[k]))]
    cmds = [mc.SetTransform(_translation(centre), _top("Cameras", "default"))]
    # the camera node is y-up (three.js): scene z is its y and scene -y its z
    position = [float(offset[0]), float(offset[2]), float(-offset[1])]
    cmds.append(mc.SetProperty("position", position, _top("Cameras", "default", "rotated", "<object>")))
    return cmds


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def _translation(xyz: Any) -> np.ndarray:
    m = np.eye(4)
    m[:3, 3] = [float(v) for v in xyz]
    return m
