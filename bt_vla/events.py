"""World events during a run: the e-stop pressed or released, objects moved, removed or added, at a
given tick. They stage faults (``bt-vla run ... --events events.yaml`` or ``Engine.run(events=...)``) so
the guards can be seen to work.

An events file::

    events:
      - {tick: 5, estop: true}                               # pressed at tick 5 ...
      - {tick: 12, estop: false}                             # ... and released
      - {tick: 3, move: red_cup, position: [0.5, 0.1, 0.05]} # perception saw it move (a held object drops)
      - {tick: 4, update: red_cup, weight: 6.0}              # it turned out heavier than thought
      - {tick: 4, remove: blue_cup}
      - {tick: 6, add: {id: box, class: box, position: [0.4, 0.0, 0.05], size: [0.1, 0.1, 0.1], confidence: 0.9}}
      - {tick: 8, fault: exception}                         # the running action raises (a driver bug)
      - {tick: 9, fault: stall}                             # the running action stops making progress
      - {tick: 9, fault: slow}                              # one tick of the running action blocks (watchdog)

Ticks count from 1 across all the steps of one instruction, as in the trace. Events are validated like
a scene (the message names the file, the event and the field); an event naming an object the world
does not have when it fires is recorded as skipped, not an error, since perception may be late.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from bt_vla.errors import SceneError
from bt_vla.resources import is_file
from bt_vla.scene import SceneObject, scene_from_dict
from bt_vla.yaml_lines import load_yaml_with_lines, where

KINDS = ("estop", "move", "update", "remove", "add", "fault")
FAULTS = ("exception", "stall", "slow")  # the running action raises, stops making progress, or blocks a tick
_KEYS = {"tick", "estop", "move", "update", "remove", "add", "fault", "position", "weight"}


@dataclass(frozen=True)
class Event:
    tick: int
    kind: str  # estop | move | update | remove | add
    estop: bool | None = None
    object_id: str | None = None
    position: tuple[float, float, float] | None = None
    weight: float | None = None
    obj: SceneObject | None = None
    fault: str | None = None
    source: str = ""

    def describe(self) -> str:
        if self.kind == "fault":
            return f"injected fault: {self.fault}"
        if self.kind == "estop":
            return "e-stop engaged" if self.estop else "e-stop released"
        if self.kind == "add":
            return f"{self.object_id} appeared at {list(self.obj.position) if self.obj else '?'}"
        if self.kind == "remove":
            return f"{self.object_id} was removed"
        parts = []
        if self.position is not None:
            parts.append(f"moved to {list(self.position)}")
        if self.weight is not None:
            parts.append(f"weighs {self.weight:g} kg")
        return f"{self.object_id} " + " and ".join(parts)


def load_events(path: str | Path, fixed_classes: Iterable[str] = ()) -> list[Event]:
    path = Path(path)
    if not is_file(path):
        raise SceneError(f"{path}: events file not found")
    try:
        data = load_yaml_with_lines(path)
    except ValueError as exc:
        raise SceneError(str(exc)) from exc
    return parse_events(data, str(path), fixed_classes)


def parse_events(data: Any, source: str = "<events>", fixed_classes: Iterable[str] = ()) -> list[Event]:
    """Validate events given as data (a mapping with an ``events`` list, or the list itself)."""
    raw = data.get("events") if isinstance(data, dict) else data
    if not isinstance(raw, list):
        raise SceneError(f"{source}: events: must be a list of events")
    out = []
    for i, e in enumerate(raw):
        at = f"{_where(e, source)}: events[{i}]"
        if not isinstance(e, dict):
            raise SceneError(f"{at}: must be a mapping with a tick and one of {', '.join(KINDS)}")
        for key in e:
            if key not in _KEYS:
                raise SceneError(f"{at}: unknown key {key!r} (allowed: {', '.join(sorted(_KEYS))})")
        tick = e.get("tick")
        if isinstance(tick, bool) or not isinstance(tick, int) or tick < 1:
            raise SceneError(f"{at}.tick: must be a whole number from 1")
        kinds = [k for k in KINDS if k in e]
        if len(kinds) != 1:
            raise SceneError(f"{at}: needs exactly one of {', '.join(KINDS)}, got {kinds or 'none'}")
        kind = kinds[0]
        if kind == "estop":
            if not isinstance(e["estop"], bool):
                raise SceneError(f"{at}.estop: must be true or false")
            out.append(Event(tick, kind, estop=e["estop"], source=at))
        elif kind == "fault":
            if e["fault"] not in FAULTS:
                raise SceneError(f"{at}.fault: must be one of {', '.join(FAULTS)}")
            out.append(Event(tick, kind, fault=e["fault"], source=at))
        elif kind == "add":
            scene = scene_from_dict({"objects": [e["add"]]}, source=f"{at}.add", fixed_classes=fixed_classes)
            obj = scene.objects[0]
            out.append(Event(tick, kind, object_id=obj.id, obj=obj, source=at))
        else:
            object_id = e[kind]
            if not isinstance(object_id, str) or not object_id:
                raise SceneError(f"{at}.{kind}: must be an object id")
            position = _vec3(e.get("position"), f"{at}.position") if "position" in e else None
            weight = e.get("weight")
            if weight is not None and (
                isinstance(weight, bool)
                or not isinstance(weight, int | float)
                or not math.isfinite(weight)
                or weight < 0
            ):
                raise SceneError(f"{at}.weight: must be a non-negative number (kg)")
            if kind == "move" and position is None:
                raise SceneError(f"{at}: a move needs a position")
            if kind == "update" and position is None and weight is None:
                raise SceneError(f"{at}: an update needs a position or a weight")
            if kind == "remove" and (position is not None or weight is not None):
                raise SceneError(f"{at}: a remove takes no position or weight")
            out.append(Event(tick, kind, object_id=object_id, position=position, weight=weight, source=at))
    return sorted(out, key=lambda ev: ev.tick)


def _vec3(value: Any, at: str) -> tuple[float, float, float]:
    ok = isinstance(value, list) and len(value) == 3
    ok = ok and all(isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v) for v in value)
    if not ok:
        raise SceneError(f"{at}: must be 3 finite numbers (metres)")
    return (float(value[0]), float(value[1]), float(value[2]))


def _where(node: Any, source: str) -> str:
    w = where(node)
    return w if w and not w.startswith("<") and ":" in w else source
