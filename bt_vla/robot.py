"""Robot configs (``robots/<name>.yaml``) -> Pinocchio models: one reduced model per arm, ready for IK.

A robot has one or more arms. Each arm is a kinematic chain (for a humanoid: torso plus one arm) with its
own end effector and gripper; every other joint (legs, head, the other arm, finger joints) is locked at
the home posture with ``pin.buildReducedModel``, so IK works on that chain alone. The full model is kept
for collisions and display. Models are cached per process: loading a URDF costs milliseconds, a
decision must not.

A single-arm config gives the arm's keys (``end_effector``, ``gripper``, ``shoulder``, ``reach_m``) at the
top level; a multi-arm config lists them under ``arms``. A ``mobile_base`` section lets the planner move
the base when an object is out of the arms' reach.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin

from bt_vla.errors import RobotConfigError
from bt_vla.resources import example_robot_data_dir, is_file, resolve_named, robots_dir
from bt_vla.yaml_lines import LineDict, load_yaml_with_lines, reading, where

_ARM_KEYS = {"name", "joints", "end_effector", "tool_frame", "gripper", "shoulder", "reach_m"}
_CONFIG_KEYS = {"name", "doc", "model", "home", "lock_joints", "base", "arms", "mobile_base"} | (_ARM_KEYS - {"name"})
_MOBILE_KEYS = {"standoff_m", "footprint_radius_m", "speed_mps", "turn_speed_radps", "max_travel_m", "approaches"}


@dataclass(frozen=True)
class GripperConfig:
    joints: tuple[str, ...]
    max_opening_m: float
    payload_kg: float


@dataclass(frozen=True)
class ToolFrame:
    """A frame added to the model (e.g. a tool centre point the URDF does not have)."""

    name: str
    parent: str
    offset: tuple[float, ...]  # xyz + rpy in the parent frame


@dataclass(frozen=True)
class ArmConfig:
    name: str
    end_effector: str
    joints: tuple[str, ...]  # the joints IK moves; empty = every joint not in ``lock_joints``
    gripper: GripperConfig
    shoulder: tuple[float, float, float]  # centre of the reach sphere, base frame
    reach_m: float  # no end-effector pose is further than this from ``shoulder``
    tool_frame: ToolFrame | None = None


@dataclass(frozen=True)
class MobileBaseConfig:
    """A base that can drive on the floor (x, y, yaw) to bring an object into the arms' reach."""

    standoff_m: float  # distance in the floor plane from the base origin to the object it approaches
    footprint_radius_m: float  # the base must keep this far from furniture standing on the floor
    speed_mps: float
    turn_speed_radps: float
    max_travel_m: float  # never plan a base move longer than this
    approaches: int = 12  # directions tried around the object


@dataclass(frozen=True)
class RobotConfig:
    name: str
    doc: str
    urdf: Path
    srdf: Path | None
    home: str | tuple[float, ...]
    lock_joints: tuple[str, ...]
    base: tuple[float, ...]
    arms: tuple[ArmConfig, ...]
    source: str
    mobile_base: MobileBaseConfig | None = None

    @property
    def gripper(self) -> GripperConfig:  # the first arm's; for single-arm robots, the robot's
        return self.arms[0].gripper

    @property
    def end_effector(self) -> str:
        return self.arms[0].end_effector

    @property
    def reach_m(self) -> float:
        return self.arms[0].reach_m


def pose_from_xyz_rpy(values: tuple[float, ...] | list[float]) -> pin.SE3:
    x, y, z, *rest = (float(v) for v in values)
    rpy = rest + [0.0] * (3 - len(rest))
    return pin.SE3(pin.rpy.rpyToMatrix(*rpy), np.array([x, y, z]))


def floor_pose(base: pin.SE3) -> tuple[float, float, float]:
    """(x, y, yaw) of a base pose: where it stands on the floor."""
    r = base.rotation
    return float(base.translation[0]), float(base.translation[1]), math.atan2(float(r[1, 0]), float(r[0, 0]))


class Arm:
    """One arm of a robot placed in the scene: its reduced model, limits, home joints and hand pose.

    ``base`` is shared with the robot (``Robot.set_base``), so moving a mobile base moves every arm.
    """

    def __init__(self, robot: Robot, config: ArmConfig, model: pin.Model, q_home: np.ndarray):
        self.robot = robot
        self.arm = config
        self.model = model
        self.data = model.createData()
        if not model.existFrame(config.end_effector):
            frames = [f.name for f in model.frames]
            raise RobotConfigError(
                f"{robot.config.source}: end_effector: {config.end_effector!r} is not a frame of "
                f"{robot.config.urdf.name} (frames include {', '.join(frames[-6:])})"
            )
        self.ee_frame = model.getFrameId(config.end_effector)
        self.lower = model.lowerPositionLimit.copy()
        self.upper = model.upperPositionLimit.copy()
        self.velocity_limit = model.velocityLimit.copy()
        self.joint_names = [model.names[i] for i in range(1, model.njoints)]
        self.q_home = q_home
        if not self.within_limits(self.q_home):
            raise RobotConfigError(
                f"{robot.config.source}: home: {self.q_home.round(4).tolist()} is outside the joint limits"
                f" of arm {config.name!r}"
            )

    @property
    def name(self) -> str:
        return self.robot.name

    @property
    def arm_name(self) -> str:
        return self.arm.name

    @property
    def config(self) -> RobotConfig:
        return self.robot.config

    @property
    def gripper(self) -> GripperConfig:
        return self.arm.gripper

    @property
    def reach_m(self) -> float:
        return self.arm.reach_m

    @property
    def base(self) -> pin.SE3:
        return self.robot.base

    @property
    def base_inv(self) -> pin.SE3:
        return self.robot.base_inv

    @property
    def nq(self) -> int:
        return self.model.nq

    @property
    def label(self) -> str:
        """'panda' for a single-arm robot, 'talos left arm' for one arm of several."""
        return self.name if len(self.robot.arms) == 1 else f"{self.name} {self.arm_name} arm"

    def ee_pose(self, q: np.ndarray, base: pin.SE3 | None = None) -> pin.SE3:
        """End-effector pose in the scene frame (with the robot's base, or ``base`` if given)."""
        pin.framesForwardKinematics(self.model, self.data, q)
        return (base or self.robot.base) * self.data.oMf[self.ee_frame]

    def within_limits(self, q: np.ndarray, tol: float = 1e-9) -> bool:
        return bool(np.all(q >= self.lower - tol) and np.all(q <= self.upper + tol))

    def shoulder_in_scene(self, base: pin.SE3 | None = None) -> np.ndarray:
        return (base or self.robot.base).act(np.array(self.arm.shoulder))

    def with_base(self, base: pin.SE3) -> Arm:
        return Robot(self.robot.config, base).arms[self.arm_name]


class Robot:
    """A robot placed in the scene: its arms, its full model and where its base stands."""

    def __init__(self, config: RobotConfig, base: pin.SE3 | None = None):
        self.config = config
        try:
            models = _models(
                str(config.urdf),
                str(config.srdf or ""),
                config.lock_joints,
                tuple(a.tool_frame for a in config.arms if a.tool_frame is not None),
                tuple(a.joints for a in config.arms),
            )
        except RobotConfigError as exc:
            raise RobotConfigError(f"{config.source}: {exc}") from exc
        for arm_config in config.arms:
            for joint in arm_config.gripper.joints:
                if not models.full.existJointName(joint):
                    raise RobotConfigError(
                        f"{config.source}: gripper: joints: {joint!r} is not a joint of {config.urdf.name}"
                    )
        self.full_model = models.full
        self.q_home_full = self._home_full(config, models)
        self.home_base = base if base is not None else pose_from_xyz_rpy(config.base)
        self.set_base(self.home_base)
        self.arms: dict[str, Arm] = {}
        self.models = models
        for arm_config, (model, index, _) in zip(config.arms, models.arms, strict=True):
            if isinstance(config.home, tuple):
                q_home = np.array(config.home, dtype=float)
                if q_home.shape != (model.nq,):
                    raise RobotConfigError(
                        f"{config.source}: home: needs {model.nq} joint values, got {len(config.home)}"
                    )
            else:
                q_home = self.q_home_full[index].copy()
            self.arms[arm_config.name] = Arm(self, arm_config, model, q_home)
        self.primary = next(iter(self.arms.values()))

    @property
    def name(self) -> str:
        return self.config.name

    @property
    def mobile(self) -> bool:
        return self.config.mobile_base is not None

    def set_base(self, base: pin.SE3) -> None:
        self.base = base
        self.base_inv = base.inverse()

    def _home_full(self, config: RobotConfig, models: _Models) -> np.ndarray:
        if isinstance(config.home, str):
            refs = reference_configurations(models.full)
            if config.home not in refs:
                raise RobotConfigError(
                    f"{config.source}: home: no SRDF group_state {config.home!r} (found: {', '.join(refs) or 'none'})"
                )
            return refs[config.home]
        return models.reference.copy()


def reference_configurations(model: pin.Model) -> dict[str, np.ndarray]:
    """SRDF group states of a model as a plain dict (Pinocchio's map binding iterates as pairs)."""
    return {str(e.key()): np.array(e.data(), dtype=float) for e in model.referenceConfigurations}


@dataclass(frozen=True)
class _Models:
    full: pin.Model
    reference: np.ndarray  # full configuration the locked joints are held at
    arms: tuple[tuple[pin.Model, np.ndarray, tuple[int, ...]], ...]  # per arm: model, q indices, locked joints


@functools.lru_cache(maxsize=16)
def _models(
    urdf: str,
    srdf: str,
    lock_joints: tuple[str, ...],
    tool_frames: tuple[ToolFrame, ...],
    arm_joints: tuple[tuple[str, ...], ...],
) -> _Models:
    try:
        full = pin.buildModelFromUrdf(urdf)
    except (RuntimeError, ValueError) as exc:
        raise RobotConfigError(f"{urdf}: not a URDF Pinocchio can read: {exc}") from exc
    for tool in tool_frames:
        if not full.existFrame(tool.parent):
            raise RobotConfigError(f"tool_frame: parent {tool.parent!r} is not a frame of {Path(urdf).name}")
        parent_id = full.getFrameId(tool.parent)
        parent = full.frames[parent_id]
        placement = parent.placement * pose_from_xyz_rpy(tool.offset)
        full.addFrame(pin.Frame(tool.name, parent.parentJoint, parent_id, placement, pin.OP_FRAME))
    if srdf:
        try:
            pin.loadReferenceConfigurations(full, srdf, False)
        except (RuntimeError, ValueError) as exc:
            raise RobotConfigError(f"{srdf}: not an SRDF Pinocchio can read: {exc}") from exc
    refs = reference_configurations(full)
    reference = refs.get("default", refs.get("half_sitting", pin.neutral(full)))
    for name in lock_joints:
        if not full.existJointName(name):
            raise RobotConfigError(f"lock_joints: {name!r} is not a joint of {Path(urdf).name}")
    arms = []
    for joints in arm_joints:
        for name in joints:
            if not full.existJointName(name):
                raise RobotConfigError(f"joints: {name!r} is not a joint of {Path(urdf).name}")
            if full.joints[full.getJointId(name)].nq != 1:
                raise RobotConfigError(f"joints: {name!r} is not a one-axis joint; IK moves those only")
        if joints:
            locked = [j for j in range(1, full.njoints) if full.names[j] not in joints]
        else:
            locked = [full.getJointId(n) for n in lock_joints]
        reduced = pin.buildReducedModel(full, locked, reference) if locked else full
        kept = [reduced.names[j] for j in range(1, reduced.njoints)]
        index = np.array([full.joints[full.getJointId(n)].idx_q for n in kept], dtype=int)
        arms.append((reduced, index, tuple(locked)))
    return _Models(full, reference, tuple(arms))


def load_robot_config(name_or_path: str | Path) -> RobotConfig:
    path = resolve_named(name_or_path, robots_dir())
    if not is_file(path):
        known = ", ".join(sorted(p.stem for p in robots_dir().glob("*.yaml")))
        raise RobotConfigError(f"robot {str(name_or_path)!r} not found (bundled robots: {known}; or give a path)")
    with reading(str(path)):
        return _load_config(path)


def _load_config(path: Path) -> RobotConfig:
    try:
        d = load_yaml_with_lines(path)
    except ValueError as exc:
        raise RobotConfigError(str(exc)) from exc
    if not isinstance(d, LineDict):
        raise RobotConfigError(f"{path}:1: a robot config must be a mapping")
    _known_keys(d, _CONFIG_KEYS, "")

    erd = example_robot_data_dir()
    model = _need(d, "model")
    urdf = erd / str(_need(model, "urdf"))
    if not is_file(urdf):
        raise RobotConfigError(f"{where(model, 'urdf')}: model.urdf: {urdf} does not exist in example-robot-data")
    srdf = erd / str(model["srdf"]) if model.get("srdf") else None
    if srdf is not None and not is_file(srdf):
        raise RobotConfigError(f"{where(model, 'srdf')}: model.srdf: {srdf} does not exist in example-robot-data")
    home = d.get("home", "default")
    if not isinstance(home, str) and not (isinstance(home, list) and all(_is_number(v) for v in home)):
        raise RobotConfigError(f"{where(d, 'home')}: home: must be an SRDF group_state name or a list of joint values")

    if "arms" in d:
        arms_node = d["arms"]
        stray = [k for k in _ARM_KEYS - {"name", "joints"} if k in d]
        if stray:
            raise RobotConfigError(f"{where(d, stray[0])}: {stray[0]}: give it per arm under 'arms'")
        if not isinstance(arms_node, list) or not arms_node:
            raise RobotConfigError(f"{where(d, 'arms')}: arms: must be a non-empty list")
        arms = tuple(_arm(a, None) for a in arms_node)
        names = [a.name for a in arms]
        if len(set(names)) != len(names):
            raise RobotConfigError(f"{where(d, 'arms')}: arms: names must be unique, got {names}")
        if isinstance(home, list):
            raise RobotConfigError(f"{where(d, 'home')}: home: a robot with several arms needs an SRDF group_state")
    else:
        arms = (_arm(d, "arm"),)
    try:
        return RobotConfig(
            name=str(_need(d, "name")),
            doc=str(d.get("doc", "")),
            urdf=urdf,
            srdf=srdf,
            home=home if isinstance(home, str) else tuple(float(v) for v in home),
            lock_joints=tuple(str(j) for j in d.get("lock_joints", []) or []),
            base=_numbers(d, "base", (3, 6), [0.0, 0.0, 0.0]),
            arms=arms,
            source=str(path),
            mobile_base=_mobile(d["mobile_base"]) if d.get("mobile_base") is not None else None,
        )
    except (TypeError, ValueError) as exc:
        raise RobotConfigError(f"{path}: {exc}") from exc


def _arm(node: Any, default_name: str | None) -> ArmConfig:
    if not isinstance(node, dict):
        raise RobotConfigError(f"{where(node)}: an arm must be a mapping")
    if default_name is None:
        _known_keys(node, _ARM_KEYS, "arms: ")
        if not isinstance(node.get("name"), str) or not node["name"].strip():
            raise RobotConfigError(f"{where(node)}: arms: each arm needs a 'name' (left, right, ...)")
    gripper = _need(node, "gripper")
    if not isinstance(gripper, dict):
        raise RobotConfigError(
            f"{where(node, 'gripper')}: gripper: must be a mapping with max_opening_m and payload_kg"
        )
    finger_joints = gripper.get("joints", []) or []
    if not isinstance(finger_joints, list) or not all(isinstance(j, str) for j in finger_joints):
        raise RobotConfigError(f"{where(gripper, 'joints')}: gripper: joints: must be a list of joint names")
    joints = node.get("joints", []) or []
    if not isinstance(joints, list) or not all(isinstance(j, str) for j in joints):
        raise RobotConfigError(f"{where(node, 'joints')}: joints: must be a list of joint names")
    return ArmConfig(
        name=str(node["name"]) if default_name is None else default_name,
        end_effector=str(_need(node, "end_effector")),
        joints=tuple(joints),
        gripper=GripperConfig(
            joints=tuple(finger_joints),
            max_opening_m=_positive(gripper, "max_opening_m"),
            payload_kg=_positive(gripper, "payload_kg"),
        ),
        shoulder=_numbers(node, "shoulder", (3,), [0.0, 0.0, 0.0]),  # type: ignore[arg-type]
        reach_m=_positive(node, "reach_m"),
        tool_frame=_tool_frame(node["tool_frame"]) if "tool_frame" in node else None,
    )


def _tool_frame(tf: Any) -> ToolFrame:
    if not isinstance(tf, dict) or not isinstance(tf.get("name"), str) or not isinstance(tf.get("parent"), str):
        raise RobotConfigError(f"{where(tf)}: tool_frame: needs 'name', 'parent' and 'xyz' [+ 'rpy']")
    xyz, rpy = tf.get("xyz", [0.0, 0.0, 0.0]), tf.get("rpy", [0.0, 0.0, 0.0])
    offset = (xyz if isinstance(xyz, list) else []) + (rpy if isinstance(rpy, list) else [])
    if len(offset) != 6 or not all(_is_number(v) for v in offset):
        raise RobotConfigError(f"{where(tf)}: tool_frame: xyz and rpy must be 3 finite numbers each")
    return ToolFrame(tf["name"], tf["parent"], tuple(float(v) for v in offset))


def _mobile(node: Any) -> MobileBaseConfig:
    if not isinstance(node, dict):
        raise RobotConfigError(f"{where(node)}: mobile_base: must be a mapping")
    _known_keys(node, _MOBILE_KEYS, "mobile_base: ")
    approaches = node.get("approaches", 12)
    if not isinstance(approaches, int) or isinstance(approaches, bool) or approaches < 1:
        raise RobotConfigError(f"{where(node, 'approaches')}: approaches: must be a positive whole number")
    return MobileBaseConfig(
        standoff_m=_positive(node, "standoff_m"),
        footprint_radius_m=_positive(node, "footprint_radius_m"),
        speed_mps=_positive(node, "speed_mps"),
        turn_speed_radps=_positive(node, "turn_speed_radps"),
        max_travel_m=_positive(node, "max_travel_m"),
        approaches=approaches,
    )


def _known_keys(node: dict, allowed: set[str], prefix: str) -> None:
    for key in node:
        if key not in allowed:
            raise RobotConfigError(
                f"{where(node, key)}: {prefix}unknown key {key!r} (allowed: {', '.join(sorted(allowed))})"
            )


def _need(node: Any, key: str) -> Any:
    if not isinstance(node, dict) or key not in node:
        raise RobotConfigError(f"{where(node)}: missing '{key}'")
    return node[key]


def _is_number(v: Any) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)


def _numbers(node: dict, key: str, counts: tuple[int, ...], default: list[float]) -> tuple[float, ...]:
    value = node.get(key, default)
    if not (isinstance(value, list) and len(value) in counts and all(_is_number(v) for v in value)):
        raise RobotConfigError(f"{where(node, key)}: {key}: must be {' or '.join(map(str, counts))} finite numbers")
    return tuple(float(v) for v in value)


def _positive(node: Any, key: str) -> float:
    value = _need(node, key)
    if not _is_number(value) or value <= 0:
        raise RobotConfigError(f"{where(node, key)}: {key}: must be a positive number, got {value!r}")
    return float(value)


def load_robot(name_or_path: str | Path, base: tuple[float, ...] | None = None) -> Robot:
    """A robot by bundled name ("panda") or config path, optionally placed at ``base`` (xyz [+ rpy])."""
    config = load_robot_config(name_or_path)
    return Robot(config, pose_from_xyz_rpy(base) if base is not None else None)


def load_arm(name_or_path: str | Path, arm: str | None = None, base: tuple[float, ...] | None = None) -> Arm:
    """One arm of a robot (the first by default): what IK, benchmarks and tests work on."""
    robot = load_robot(name_or_path, base)
    if arm is None:
        return robot.primary
    if arm not in robot.arms:
        raise RobotConfigError(f"{robot.name} has no arm {arm!r} (arms: {', '.join(robot.arms)})")
    return robot.arms[arm]
