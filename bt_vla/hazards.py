"""Hazard rules: household dangers written as data in ``safety.yaml``, checked by a small interpreter.

A rule names the tasks it applies to and conditions over the target, the destination and the scene; when
they all hold, the task is refused with the rule's reason. The interpreter knows a fixed set of
condition keys (below) and nothing else: there is no ``eval``, no attribute access by name, and a rule
with an unknown key, a wrong type or an empty list is refused when the rule base loads, with its
``file:line``.

Object conditions (every key given must hold):

- ``classes`` / ``categories`` / ``colors``: the object's class (or an alias), one of its categories, or its
  colour is in the list;
- ``attributes``: ``{key: value}`` where the object's attribute equals the value (or one of a list of
  values); the value ``true`` means the attribute is present and truthy;
- ``weight_over_kg``: the object's weight (or the assumed weight when unknown) is above it;
- ``over_payload: true``: the weight is above the robot's payload (the smaller of the rule and robot limit);
- ``is_user: true``: the destination is the person (``bring``);
- ``near_edge_m``: destination only: the placement spot is closer than this to the destination's edge
  (checked when the spot is chosen, so the robot picks another spot when there is one);
- ``any: [...]``: at least one of the listed conditions holds; ``not: {...}``: the condition does not hold.

Scene conditions: ``estop: true`` (the emergency stop is engaged).

A reason may name ``{target}``, ``{destination}``, ``{weight}`` (kg) and ``{payload}`` (kg); they are filled in
by plain substitution (no format mini-language, so nothing else can be reached from a rule).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Any

from bt_vla.errors import RulesError
from bt_vla.scene import SceneObject
from bt_vla.yaml_lines import where

OBJECT_KEYS = {
    "classes",
    "categories",
    "colors",
    "attributes",
    "weight_over_kg",
    "over_payload",
    "is_user",
    "near_edge_m",
    "any",
    "not",
}
RULE_KEYS = {"name", "tasks", "target", "destination", "scene", "reason", "disabled"}
SCENE_KEYS = {"estop"}
TASKS = ("pick_up", "place", "bring")


@dataclass(frozen=True)
class Hazard:
    name: str
    tasks: tuple[str, ...]  # empty: every task
    target: dict[str, Any] | None
    destination: dict[str, Any] | None
    scene: dict[str, Any] | None
    reason: str
    source: str  # file:line of the rule

    @property
    def needs_spot(self) -> bool:
        return _uses(self.destination, "near_edge_m")


@dataclass(frozen=True)
class Situation:
    """What a rule is judged against: the task, its objects and the scene state."""

    task: str
    target: SceneObject | None
    destination: SceneObject | str | None  # an object, "user", or None
    estop: bool
    payload_kg: float
    unknown_weight_kg: float
    spot: tuple[float, float, float] | None = None  # where the target would be set down


def matches(hazard: Hazard, s: Situation) -> bool:
    """Does the rule fire? A rule about the placement spot does not fire until the spot is known."""
    if hazard.tasks and s.task not in hazard.tasks:
        return False
    if hazard.scene is not None and hazard.scene.get("estop") is not None and bool(hazard.scene["estop"]) != s.estop:
        return False
    if hazard.target is not None and (s.target is None or not _object(hazard.target, s.target, s, False)):
        return False
    dest = hazard.destination
    return dest is None or (s.destination is not None and _object(dest, s.destination, s, True))


def first_hazard(hazards: tuple[Hazard, ...], s: Situation, with_spot: bool = False) -> Hazard | None:
    """The first rule that fires; rules about the placement spot only ``with_spot``."""
    for hazard in hazards:
        if hazard.needs_spot != with_spot:
            continue
        if matches(hazard, s):
            return hazard
    return None


_PLACEHOLDER = re.compile(r"\{(target|destination|weight|payload)\}")


def explain(hazard: Hazard, s: Situation) -> str:
    """The rule's reason with its placeholders filled in for this situation."""
    dest = s.destination if isinstance(s.destination, str) else (s.destination.id if s.destination else "")
    values = {
        "target": s.target.id if s.target else "",
        "destination": "you" if dest == "user" else dest,
        "weight": f"{_weight(s.target, s):g}" if s.target else "",
        "payload": f"{s.payload_kg:g}",
    }
    return _PLACEHOLDER.sub(lambda m: values[m.group(1)], hazard.reason)


def _weight(obj: SceneObject, s: Situation) -> float:
    return obj.weight if obj.weight is not None else s.unknown_weight_kg


def _object(cond: dict[str, Any], obj: SceneObject | str, s: Situation, is_destination: bool) -> bool:
    if obj == "user":  # the person: only is_user (and any / not over it) can describe them
        for key, value in cond.items():
            if key == "is_user":
                if not value:
                    return False
            elif key == "any":
                if not any(_object(c, obj, s, is_destination) for c in value):
                    return False
            elif key == "not":
                if _object(value, obj, s, is_destination):
                    return False
            else:
                return False
        return True
    assert isinstance(obj, SceneObject)
    for key, value in cond.items():
        if key == "classes" and not ({_norm(c) for c in (obj.cls, *obj.aliases)} & {_norm(v) for v in value}):
            return False
        if key == "categories" and not ({_norm(c) for c in obj.categories} & {_norm(v) for v in value}):
            return False
        if key == "colors" and _norm(obj.color) not in {_norm(v) for v in value}:
            return False
        if key == "attributes" and not all(_attribute(obj, k, v) for k, v in value.items()):
            return False
        if key == "weight_over_kg" and not _weight(obj, s) > float(value):
            return False
        if key == "over_payload" and (_weight(obj, s) > s.payload_kg) != bool(value):
            return False
        if key == "is_user" and bool(value):
            return False
        if key == "near_edge_m" and not (s.spot is not None and _edge_distance(obj, s.spot) < float(value)):
            return False
        if key == "any" and not any(_object(c, obj, s, is_destination) for c in value):
            return False
        if key == "not" and _object(value, obj, s, is_destination):
            return False
    return True


_FALSY_WORDS = {"", "no", "none", "false", "off", "0", "empty", "nothing", "n/a"}


def _norm(value: Any) -> Any:
    return value.strip().lower() if isinstance(value, str) else value


def _attribute(obj: SceneObject, key: str, wanted: Any) -> bool:
    """Perception's words compare without case; ``true`` means present and not a word for nothing."""
    have = _norm(obj.attributes.get(key))
    if wanted is True:
        return have not in _FALSY_WORDS if isinstance(have, str) else bool(have)
    if isinstance(wanted, list):
        return have in [_norm(w) for w in wanted]
    return have == _norm(wanted)


def _nan(value: Any) -> bool:
    return isinstance(value, float) and math.isnan(value)


def _edge_distance(dest: SceneObject, spot: tuple[float, float, float]) -> float:
    """How far the spot is inside the destination's footprint from its nearest edge."""
    dx = dest.size[0] / 2 - abs(spot[0] - dest.position[0])
    dy = dest.size[1] / 2 - abs(spot[1] - dest.position[1])
    return min(dx, dy)


def _uses(cond: dict[str, Any] | None, key: str) -> bool:
    if not cond:
        return False
    return key in cond or any(_uses(c, key) for c in cond.get("any", [])) or _uses(cond.get("not"), key)


# loading ----------------------------------------------------------------------------------------------
def merge_hazards(shipped: Any, override: Any) -> Any:
    """The shipped rules with an override's rules merged in by name (same name: replaced)."""
    if not isinstance(shipped, list) or not isinstance(override, list):
        return override

    def name(rule: Any) -> str | None:
        value = rule.get("name") if isinstance(rule, dict) else None
        return value if isinstance(value, str) else None

    by_name = {name(r): r for r in override if name(r) is not None}
    merged = type(override)(by_name.pop(name(r), r) if name(r) is not None else r for r in shipped)
    merged.extend(r for r in override if name(r) is None or name(r) in by_name)
    for attr in ("line", "source", "item_lines"):
        if hasattr(override, attr):
            setattr(merged, attr, getattr(override, attr))
    return merged


def parse_hazards(node: Any) -> tuple[Hazard, ...]:
    if node is None:
        return ()
    if not isinstance(node, list):
        raise RulesError(f"{where(node)}: hazards: must be a list of rules")
    out, names = [], set()
    for rule in node:
        if not isinstance(rule, dict):
            raise RulesError(f"{where(rule)}: hazards: each rule must be a mapping")
        _keys(rule, RULE_KEYS, "hazard rule")
        name = rule.get("name")
        if name is None:
            raise RulesError(f"{where(rule)}: hazard rule: needs a 'name'")
        if not isinstance(name, str) or not name.strip():
            raise RulesError(f"{where(rule, 'name')}: hazard rule: name: must be a non-empty string, got {name!r}")
        if name in names:
            raise RulesError(f"{where(rule, 'name')}: hazard rule {name!r}: the name is used twice")
        names.add(name)
        disabled = rule.get("disabled", False)
        if not isinstance(disabled, bool):
            raise RulesError(f"{where(rule, 'disabled')}: hazard rule {name!r}: disabled: must be true or false")
        if disabled:  # {name: X, disabled: true} in an override switches a shipped rule off, on purpose
            continue
        reason = rule.get("reason")
        if not isinstance(reason, str) or not reason.strip():
            raise RulesError(f"{where(rule)}: hazard rule {name!r}: needs a 'reason' to give the person")
        tasks = rule.get("tasks", [])
        if not isinstance(tasks, list) or not all(t in TASKS for t in tasks):
            raise RulesError(
                f"{where(rule, 'tasks')}: hazard rule {name!r}: tasks: must be a list of {', '.join(TASKS)}"
            )
        scene = rule.get("scene")
        if scene is not None:
            if not isinstance(scene, dict):
                raise RulesError(f"{where(rule, 'scene')}: hazard rule {name!r}: scene: must be a mapping")
            _keys(scene, SCENE_KEYS, f"hazard rule {name!r}: scene")
            if not isinstance(scene.get("estop", False), bool):
                raise RulesError(f"{where(scene, 'estop')}: hazard rule {name!r}: estop: must be true or false")
        target, destination = rule.get("target"), rule.get("destination")
        for part, cond in (("target", target), ("destination", destination)):
            if cond is not None:
                _condition(cond, f"hazard rule {name!r}: {part}", part == "destination")
        if target is None and destination is None and scene is None:
            raise RulesError(f"{where(rule)}: hazard rule {name!r}: needs a target, destination or scene condition")

        out.append(
            Hazard(
                name=name,
                tasks=tuple(tasks),
                target=_plain(target),
                destination=_plain(destination),
                scene=_plain(scene),
                reason=reason.strip(),
                source=where(rule),
            )
        )
    return tuple(out)


def _keys(node: dict, allowed: set[str], what: str) -> None:
    for key in node:
        if key not in allowed:
            raise RulesError(f"{where(node, key)}: {what}: unknown key {key!r} (allowed: {', '.join(sorted(allowed))})")


def _condition(cond: Any, what: str, is_destination: bool) -> None:
    if not isinstance(cond, dict) or not cond:
        raise RulesError(f"{where(cond)}: {what}: must be a non-empty mapping of conditions")
    _keys(cond, OBJECT_KEYS, what)
    for key, value in cond.items():
        at = f"{where(cond, key)}: {what}: {key}"
        if key in ("classes", "categories", "colors"):
            if not isinstance(value, list) or not value or not all(isinstance(v, str) for v in value):
                raise RulesError(f"{at}: must be a non-empty list of words")
        elif key == "attributes":
            if not isinstance(value, dict) or not value:
                raise RulesError(f"{at}: must be a mapping of attribute -> value")
            for v in value.values():
                items = v if isinstance(v, list) else [v]
                scalar = all(isinstance(i, str | int | float | bool) and not _nan(i) for i in items)
                if not items or not scalar:
                    raise RulesError(f"{at}: values must be words, numbers, true, or lists of words or numbers")
        elif key in ("weight_over_kg", "near_edge_m"):
            if (
                isinstance(value, bool)
                or not isinstance(value, int | float)
                or _nan(value)
                or not 0 <= value < math.inf
            ):
                raise RulesError(f"{at}: must be a non-negative finite number")
            if key == "near_edge_m" and not is_destination:
                raise RulesError(f"{at}: is a condition on the destination")
        elif key in ("over_payload", "is_user"):
            if not isinstance(value, bool):
                raise RulesError(f"{at}: must be true or false")
        elif key == "any":
            if not isinstance(value, list) or not value:
                raise RulesError(f"{at}: must be a non-empty list of conditions")
            for c in value:
                _condition(c, f"{what}: any", is_destination)
        elif key == "not":
            _condition(value, f"{what}: not", is_destination)


def _plain(node: Any) -> Any:
    """Line-tracking YAML nodes -> plain dicts and lists (the interpreter needs nothing else)."""
    if isinstance(node, dict):
        return {str(k): _plain(v) for k, v in node.items()}
    if isinstance(node, list):
        return [_plain(v) for v in node]
    return node
