"""Robot configs (``robots/<name>.yaml``) -> a Pinocchio model of the arm, ready for IK and FK.

The gripper joints are locked (``pin.buildReducedModel``) so IK works on the arm alone; the full model
is kept for display. Models are cached per process: loading a URDF costs milliseconds, a decision must not.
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
from bt_vla.resources import example_robot_data_dir, resolve_named, robots_dir
from bt_vla.yaml_lines import LineDict, load_yaml_with_lines, where

_CONFIG_KEYS = {
    "name",
    "doc",
    "model",
    "end_effector",
    "gripper",
    "home",
    "lock_joints",
    "base",
    "shoulder",
    "reach_m",
    "tool_frame",
}


@dataclass(frozen=True)
class GripperConfig:
    joints: tuple[str, ...]
    max_opening_m: float
    payload_kg: float


@dataclass(frozen=True)
class RobotConfig:
    name: str
    doc: str
    urdf: Path
    srdf: Path | None
    end_effector: str
    gripper: GripperConfig
    home: str | tuple[float, ...]
    lock_joints: tuple[str, ...]
    base: tuple[float, ...]
    shoulder: tuple[float, float, float]
    reach_m: float
    source: str
    tool_frame: tuple[str, str, tuple[float, ...]] | None = None  # (name, parent frame, xyz [+ rpy])


def pose_from_xyz_rpy(values: tuple[float, ...] | list[float]) -> pin.SE3:
    x, y, z, *rest = (float(v) for v in values)
    rpy = rest + [0.0] * (3 - len(rest))
    return pin.SE3(pin.rpy.rpyToMatrix(*rpy), np.array([x, y, z]))


class Robot:
    """An arm model placed in the scene: ``base`` maps the robot's base frame into the scene frame."""

    def __init__(self, config: RobotConfig, base: pin.SE3 | None = None):
        self.config = config
        self.full_model, self.model = _models(
            str(config.urdf), str(config.srdf or ""), config.lock_joints, config.tool_frame
        )
        self.data = self.model.createData()
        if not self.model.existFrame(config.end_effector):
            frames = [f.name for f in self.model.frames]
            raise RobotConfigError(
                f"{config.source}: end_effector: {config.end_effector!r} is not a frame of {config.urdf.name}"
                f" (frames include {', '.join(frames[-6:])})"
            )
        self.ee_frame = self.model.getFrameId(config.end_effector)
        self.lower = self.model.lowerPositionLimit.copy()
        self.upper = self.model.upperPositionLimit.copy()
        self.velocity_limit = self.model.velocityLimit.copy()
        self.joint_names = [self.model.names[i] for i in range(1, self.model.njoints)]
        self.q_home = self._home(config)
        if not self.within_limits(self.q_home):
            raise RobotConfigError(
                f"{config.source}: home: {self.q_home.round(4).tolist()} is outside the joint limits"
            )
        self.base = base if base is not None else pose_from_xyz_rpy(config.base)
        self.base_inv = self.base.inverse()

    @property
    def name(self) -> str:
        return self.config.name

    @property
    def nq(self) -> int:
        return self.model.nq

    def _home(self, config: RobotConfig) -> np.ndarray:
        if isinstance(config.home, str):
            refs = reference_configurations(self.model)
            if config.home not in refs:
                raise RobotConfigError(
                    f"{config.source}: home: no SRDF group_state {config.home!r} (found: {', '.join(refs) or 'none'})"
                )
            return np.array(refs[config.home], dtype=float)
        q = np.array(config.home, dtype=float)
        if q.shape != (self.model.nq,):
            raise RobotConfigError(f"{config.source}: home: needs {self.model.nq} joint values, got {len(q)}")
        return q

    def ee_pose(self, q: np.ndarray) -> pin.SE3:
        """End-effector pose in the scene frame."""
        pin.framesForwardKinematics(self.model, self.data, q)
        return self.base * self.data.oMf[self.ee_frame]

    def within_limits(self, q: np.ndarray, tol: float = 1e-9) -> bool:
        return bool(np.all(q >= self.lower - tol) and np.all(q <= self.upper + tol))

    def shoulder_in_scene(self) -> np.ndarray:
        return self.base.act(np.array(self.config.shoulder))

    def with_base(self, base: pin.SE3) -> Robot:
        return Robot(self.config, base)


def reference_configurations(model: pin.Model) -> dict[str, np.ndarray]:
    """SRDF group states of a model as a plain dict (Pinocchio's map binding iterates as pairs)."""
    return {str(e.key()): np.array(e.data(), dtype=float) for e in model.referenceConfigurations}


@functools.lru_cache(maxsize=8)
def _models(
    urdf: str, srdf: str, lock_joints: tuple[str, ...], tool_frame: tuple[str, str, tuple[float, ...]] | None
) -> tuple[pin.Model, pin.Model]:
    try:
        full = pin.buildModelFromUrdf(urdf)
    except (RuntimeError, ValueError) as exc:
        raise RobotConfigError(f"{urdf}: not a URDF Pinocchio can read: {exc}") from exc
    if tool_frame is not None:
        name, parent, offset = tool_frame
        if not full.existFrame(parent):
            raise RobotConfigError(f"tool_frame: parent {parent!r} is not a frame of {Path(urdf).name}")
        parent_frame = full.frames[full.getFrameId(parent)]
        placement = parent_frame.placement * pose_from_xyz_rpy(offset)
        full.addFrame(pin.Frame(name, parent_frame.parentJoint, full.getFrameId(parent), placement, pin.OP_FRAME))
    if srdf:
        try:
            pin.loadReferenceConfigurations(full, srdf, False)
        except (RuntimeError, ValueError) as exc:
            raise RobotConfigError(f"{srdf}: not an SRDF Pinocchio can read: {exc}") from exc
    ids = []
    for name in lock_joints:
        if not full.existJointName(name):
            raise RobotConfigError(f"lock_joints: {name!r} is not a joint of {Path(urdf).name}")
        ids.append(full.getJointId(name))
    reference = reference_configurations(full).get("default", pin.neutral(full))
    reduced = pin.buildReducedModel(full, ids, reference) if ids else full
    return full, reduced


def load_robot_config(name_or_path: str | Path) -> RobotConfig:
    path = resolve_named(name_or_path, robots_dir())
    if not path.is_file():
        known = ", ".join(sorted(p.stem for p in robots_dir().glob("*.yaml")))
        raise RobotConfigError(f"robot {str(name_or_path)!r} not found (bundled robots: {known}; or give a path)")
    try:
        d = load_yaml_with_lines(path)
    except ValueError as exc:
        raise RobotConfigError(str(exc)) from exc
    if not isinstance(d, LineDict):
        raise RobotConfigError(f"{path}:1: a robot config must be a mapping")
    for key in d:
        if key not in _CONFIG_KEYS:
            raise RobotConfigError(f"{where(d, key)}: unknown key {key!r} (allowed: {', '.join(sorted(_CONFIG_KEYS))})")

    def need(node: Any, key: str) -> Any:
        if not isinstance(node, dict) or key not in node:
            raise RobotConfigError(f"{where(node)}: missing '{key}'")
        return node[key]

    erd = example_robot_data_dir()
    model = need(d, "model")
    urdf = erd / str(need(model, "urdf"))
    if not urdf.is_file():
        raise RobotConfigError(f"{where(model, 'urdf')}: model.urdf: {urdf} does not exist in example-robot-data")
    srdf = erd / str(model["srdf"]) if model.get("srdf") else None
    if srdf is not None and not srdf.is_file():
        raise RobotConfigError(f"{where(model, 'srdf')}: model.srdf: {srdf} does not exist in example-robot-data")
    gripper = need(d, "gripper")
    home = d.get("home", "default")

    def numbers(key: str, counts: tuple[int, ...], default: list[float]) -> tuple[float, ...]:
        value = d.get(key, default)
        ok = isinstance(value, list) and len(value) in counts
        ok = ok and all(isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v) for v in value)
        if not ok:
            raise RobotConfigError(f"{where(d, key)}: {key}: must be {' or '.join(map(str, counts))} finite numbers")
        return tuple(float(v) for v in value)

    def positive(node: Any, key: str) -> float:
        value = need(node, key)
        if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value) or value <= 0:
            raise RobotConfigError(f"{where(node, key)}: {key}: must be a positive number, got {value!r}")
        return float(value)

    tool_frame = None
    if "tool_frame" in d:
        tf = d["tool_frame"]
        if not isinstance(tf, dict) or not isinstance(tf.get("name"), str) or not isinstance(tf.get("parent"), str):
            raise RobotConfigError(f"{where(d, 'tool_frame')}: tool_frame: needs 'name', 'parent' and 'xyz' [+ 'rpy']")
        offset = tf.get("xyz", [0.0, 0.0, 0.0]) + tf.get("rpy", [0.0, 0.0, 0.0])
        if len(offset) != 6 or not all(isinstance(v, int | float) and math.isfinite(v) for v in offset):
            raise RobotConfigError(f"{where(tf)}: tool_frame: xyz and rpy must be 3 finite numbers each")
        tool_frame = (tf["name"], tf["parent"], tuple(float(v) for v in offset))
    if not isinstance(home, str) and not (isinstance(home, list) and all(isinstance(v, int | float) for v in home)):
        raise RobotConfigError(f"{where(d, 'home')}: home: must be an SRDF group_state name or a list of joint values")
    try:
        return RobotConfig(
            name=str(need(d, "name")),
            doc=str(d.get("doc", "")),
            urdf=urdf,
            srdf=srdf,
            end_effector=str(need(d, "end_effector")),
            gripper=GripperConfig(
                joints=tuple(gripper.get("joints", [])),
                max_opening_m=positive(gripper, "max_opening_m"),
                payload_kg=positive(gripper, "payload_kg"),
            ),
            home=home if isinstance(home, str) else tuple(float(v) for v in home),
            lock_joints=tuple(str(j) for j in d.get("lock_joints", []) or []),
            base=numbers("base", (3, 6), [0.0, 0.0, 0.0]),
            shoulder=numbers("shoulder", (3,), [0.0, 0.0, 0.0]),  # type: ignore[arg-type]
            reach_m=positive(d, "reach_m"),
            source=str(path),
            tool_frame=tool_frame,
        )
    except (TypeError, ValueError) as exc:
        raise RobotConfigError(f"{path}: {exc}") from exc


def load_robot(name_or_path: str | Path, base: tuple[float, ...] | None = None) -> Robot:
    """A robot by bundled name ("panda") or config path, optionally placed at ``base`` (xyz [+ rpy])."""
    config = load_robot_config(name_or_path)
    return Robot(config, pose_from_xyz_rpy(base) if base is not None else None)
