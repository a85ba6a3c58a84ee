"""Scene files (the native format and the seed's ``detected_objects`` dict) -> a validated ``Scene``.

Validation is strict because a perception glitch (NaN pose, negative size, duplicate id) must never
reach the planner: every problem is reported as ``file: path.to.field: what is wrong`` and nothing runs.
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from bt_vla.errors import SceneError
from bt_vla.resources import is_file
from bt_vla.yaml_lines import parse_yaml, read_text

Vec3 = tuple[float, float, float]

_SCENE_KEYS = {"scene", "robot", "user", "estop", "objects"}
_SEED_KEYS = {"scene", "robot", "user", "estop", "detected_objects", "environment_map"}
_OBJECT_KEYS = {
    "id",
    "class",
    "aliases",
    "categories",
    "color",
    "position",
    "size",
    "confidence",
    "weight",
    "attributes",
    "fixed",
}
_ROBOT_KEYS = {"name", "base"}
RESERVED_IDS = {"user": "scene's user point", "robot": "robot itself"}


@dataclass(frozen=True)
class SceneObject:
    """One perceived object. ``position`` is the centre of its axis-aligned box in the scene frame."""

    id: str
    cls: str
    position: Vec3
    size: Vec3
    confidence: float
    aliases: tuple[str, ...] = ()
    categories: tuple[str, ...] = ()
    color: str | None = None
    weight: float | None = None
    attributes: Mapping[str, Any] = field(default_factory=dict)
    fixed: bool = False

    @property
    def nouns(self) -> tuple[str, ...]:
        return (self.cls, *self.aliases)

    @property
    def top(self) -> float:
        return self.position[2] + self.size[2] / 2.0

    @property
    def bottom(self) -> float:
        return self.position[2] - self.size[2] / 2.0

    @property
    def volume(self) -> float:
        return self.size[0] * self.size[1] * self.size[2]

    def label(self) -> str:
        return f"{self.color} {self.cls}" if self.color else self.cls

    def moved_to(self, position: Iterable[float]) -> SceneObject:
        x, y, z = (float(v) for v in position)
        return replace(self, position=(x, y, z))


@dataclass(frozen=True)
class Scene:
    """A perceived scene; immutable so that a run's world state never writes back into it."""

    objects: tuple[SceneObject, ...]
    name: str | None = None
    robot_name: str | None = None
    robot_base: tuple[float, float, float, float, float, float] | None = None  # None: the robot config's default
    user: Vec3 | None = None
    estop: bool = False
    environment: Mapping[str, Any] = field(default_factory=dict)
    source: str = "<scene>"

    def get(self, object_id: str) -> SceneObject:
        for obj in self.objects:
            if obj.id == object_id:
                return obj
        raise KeyError(object_id)

    @property
    def ids(self) -> tuple[str, ...]:
        return tuple(obj.id for obj in self.objects)

    def vocabulary(self) -> set[str]:
        """Every noun, category and colour the scene can be talked about with."""
        words: set[str] = set()
        for obj in self.objects:
            words.update(obj.nouns)
            words.update(obj.categories)
            if obj.color:
                words.add(obj.color)
        return {w.lower() for w in words}


def load_scene(path: str | Path, fixed_classes: Iterable[str] = ()) -> Scene:
    """Read and validate a scene file (YAML or JSON; native or seed format)."""
    path = Path(path)
    if not is_file(path):
        raise SceneError(f"{path}: scene file not found")
    try:
        text = read_text(path)
        data = _json(text, path) if path.suffix.lower() == ".json" else parse_yaml(text, str(path))
    except ValueError as exc:
        raise SceneError(str(exc)) from exc
    return scene_from_dict(data, source=str(path), fixed_classes=fixed_classes)


def _json(text: str, path: Path) -> Any:
    def no_duplicates(pairs: list[tuple[str, Any]]) -> dict:
        keys = [k for k, _ in pairs]
        dup = next((k for k in keys if keys.count(k) > 1), None)
        if dup is not None:
            raise ValueError(f"{path}: duplicate key {dup!r} in one JSON object")
        return dict(pairs)

    try:
        return json.loads(text, object_pairs_hook=no_duplicates)
    except json.JSONDecodeError as exc:
        raise ValueError(f"{path}:{exc.lineno}: not valid JSON: {exc.msg}") from exc
    except RecursionError as exc:
        raise ValueError(f"{path}: nested too deeply to read") from exc
    except ValueError as exc:  # e.g. an integer of thousands of digits
        if str(exc).startswith(str(path)):
            raise
        raise ValueError(f"{path}: not valid JSON: {exc}") from exc


MAX_OBJECTS = 5000  # a scene with more objects than this is refused (perception sends dozens)


def scene_from_dict(data: Any, source: str = "<scene>", fixed_classes: Iterable[str] = ()) -> Scene:
    """Validate an already-parsed scene mapping (used by the API and by tests)."""
    v = _Validator(source)
    if not isinstance(data, Mapping):
        v.fail("", "must be a mapping with an 'objects' list (or the seed's 'detected_objects' dict)")
    fixed_set = {c.lower() for c in fixed_classes}
    if "detected_objects" in data:
        v.keys(data, _SEED_KEYS, "")
        raw = data["detected_objects"]
        if not isinstance(raw, Mapping) or not raw:
            v.fail("detected_objects", "must be a non-empty mapping of id -> object")
        if len(raw) > MAX_OBJECTS:
            v.fail("detected_objects", f"{len(raw):,} objects; a scene may hold at most {MAX_OBJECTS:,}")
        objects = []
        for oid, o in raw.items():
            if not isinstance(o, Mapping):
                v.fail(f"detected_objects.{oid}", "must be a mapping with class, position, size and confidence")
            objects.append(_object(v, {"id": str(oid), **o}, f"detected_objects.{oid}", fixed_set))
        environment = data.get("environment_map") or {}
        if not isinstance(environment, Mapping):
            v.fail("environment_map", "must be a mapping")
    else:
        v.keys(data, _SCENE_KEYS, "")
        raw = data.get("objects")
        if not isinstance(raw, list) or not raw:
            v.fail("objects", "must be a non-empty list of objects")
        if len(raw) > MAX_OBJECTS:
            v.fail("objects", f"{len(raw):,} objects; a scene may hold at most {MAX_OBJECTS:,}")
        objects = [_object(v, o, f"objects[{i}]", fixed_set) for i, o in enumerate(raw)]
        environment = {}
    seen: dict[str, str] = {}
    for obj, where in zip(objects, _object_paths(data), strict=True):
        if obj.id in seen:
            v.fail(f"{where}.id", f"duplicate id {obj.id!r} (first used by {seen[obj.id]})")
        seen[obj.id] = where

    name = data.get("scene")
    if name is not None and not isinstance(name, str):
        v.fail("scene", "must be a string")
    robot_name, base = None, None
    if "robot" in data and data["robot"] is not None:
        robot = data["robot"]
        if not isinstance(robot, Mapping):
            v.fail("robot", "must be a mapping like {name: panda, base: [0, 0, 0]}")
        v.keys(robot, _ROBOT_KEYS, "robot")
        if "name" in robot:
            if not isinstance(robot["name"], str) or not robot["name"]:
                v.fail("robot.name", "must be a non-empty string")
            robot_name = robot["name"]
        if "base" in robot:
            b = robot["base"]
            if not isinstance(b, list) or len(b) not in (3, 6) or not all(_finite(x) for x in b):
                v.fail("robot.base", "must be 3 numbers (xyz, metres) or 6 (xyz + rpy, radians)")
            base = tuple(float(x) for x in b) + (0.0,) * (6 - len(b))
    user = None
    if data.get("user") is not None:
        user = v.vec3(data["user"], "user", positive=False)
    estop = data.get("estop", False)
    if not isinstance(estop, bool):
        v.fail("estop", "must be true or false")
    return Scene(
        objects=tuple(objects),
        name=name,
        robot_name=robot_name,
        robot_base=base,  # type: ignore[arg-type]
        user=user,
        estop=estop,
        environment=dict(environment),
        source=source,
    )


def _object_paths(data: Mapping[str, Any]) -> list[str]:
    if "detected_objects" in data:
        return [f"detected_objects.{k}" for k in data["detected_objects"]]
    return [f"objects[{i}]" for i in range(len(data["objects"]))]


def _object(v: _Validator, o: Any, where: str, fixed_classes: set[str]) -> SceneObject:
    if not isinstance(o, Mapping):
        v.fail(where, "must be a mapping with id, class, position, size and confidence")
    v.keys(o, _OBJECT_KEYS, where)
    for key in ("id", "class", "position", "size", "confidence"):
        if key not in o:
            v.fail(f"{where}.{key}", "is required")
    oid = o["id"]
    if not isinstance(oid, str) or not oid.strip():
        v.fail(f"{where}.id", "must be a non-empty string")
    if oid.strip() in RESERVED_IDS:
        v.fail(f"{where}.id", f"{oid.strip()!r} is reserved (it names the {RESERVED_IDS[oid.strip()]})")
    cls = o["class"]
    if not isinstance(cls, str) or not cls.strip():
        v.fail(f"{where}.class", "must be a non-empty string")
    position = v.vec3(o["position"], f"{where}.position", positive=False)
    size = v.vec3(o["size"], f"{where}.size", positive=True)
    confidence = o["confidence"]
    if not _finite(confidence) or not 0.0 <= float(confidence) <= 1.0:
        v.fail(f"{where}.confidence", "must be a number in [0, 1]")
    weight = o.get("weight")
    if weight is not None and (not _finite(weight) or float(weight) < 0):
        v.fail(f"{where}.weight", "must be a non-negative number (kg)")
    color = o.get("color")
    if color is not None and (not isinstance(color, str) or not color.strip()):
        v.fail(f"{where}.color", "must be a non-empty string")
    aliases = v.words(o.get("aliases", []), f"{where}.aliases")
    categories = v.words(o.get("categories", []), f"{where}.categories")
    attributes = o.get("attributes", {}) or {}
    if not isinstance(attributes, Mapping):
        v.fail(f"{where}.attributes", "must be a mapping of name -> value")
    bad = _bad_number(attributes, f"{where}.attributes")
    if bad:
        v.fail(bad, "must be a finite number")
    fixed = o.get("fixed")
    if fixed is None:
        fixed = cls.strip().lower() in fixed_classes
    elif not isinstance(fixed, bool):
        v.fail(f"{where}.fixed", "must be true or false")
    return SceneObject(
        id=oid.strip(),
        cls=cls.strip().lower(),
        position=position,
        size=size,
        confidence=float(confidence),
        aliases=tuple(a.lower() for a in aliases),
        categories=tuple(c.lower() for c in categories),
        color=color.strip().lower() if color else None,
        weight=float(weight) if weight is not None else None,
        attributes=dict(attributes),
        fixed=fixed,
    )


def _finite(x: Any) -> bool:
    if not isinstance(x, int | float) or isinstance(x, bool):
        return False
    try:
        return math.isfinite(float(x)) and abs(float(x)) < 1e9  # a kilometre-scale scene is a units bug
    except OverflowError:
        return False


def _bad_number(value: Any, where: str) -> str | None:
    """Path of the first NaN/inf (or absurd) number nested anywhere in a free-form value."""
    if isinstance(value, Mapping):
        for key, item in value.items():
            found = _bad_number(item, f"{where}.{key}")
            if found:
                return found
    elif isinstance(value, list | tuple):
        for i, item in enumerate(value):
            found = _bad_number(item, f"{where}[{i}]")
            if found:
                return found
    elif isinstance(value, int | float) and not isinstance(value, bool) and not _finite(value):
        return where
    return None


class _Validator:
    def __init__(self, source: str):
        self.source = source

    def fail(self, where: str, message: str) -> None:
        prefix = f"{self.source}: {where}: " if where else f"{self.source}: "
        raise SceneError(prefix + message)

    def keys(self, mapping: Mapping[str, Any], allowed: set[str], where: str) -> None:
        for key in mapping:
            if key not in allowed:
                import difflib

                close = difflib.get_close_matches(str(key), sorted(allowed), n=1)
                hint = f" (did you mean {close[0]!r}?)" if close else f" (allowed: {', '.join(sorted(allowed))})"
                self.fail(f"{where}.{key}" if where else str(key), f"unknown key{hint}")

    def vec3(self, value: Any, where: str, positive: bool) -> Vec3:
        what = "3 positive numbers" if positive else "3 finite numbers"
        if not isinstance(value, list | tuple) or len(value) != 3 or not all(_finite(x) for x in value):
            self.fail(where, f"must be {what}")
        if positive and not all(float(x) > 0 for x in value):
            self.fail(where, f"must be {what}")
        x, y, z = (float(c) for c in value)
        return (x, y, z)

    def words(self, value: Any, where: str) -> list[str]:
        if not isinstance(value, list) or not all(isinstance(w, str) and w.strip() for w in value):
            self.fail(where, "must be a list of non-empty strings")
        return [w.strip() for w in value]
