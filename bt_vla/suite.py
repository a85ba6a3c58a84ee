"""Evaluation suites: labelled cases (instruction, scene, expected decision, acceptable targets) from YAML,
JSON lines or a folder of them.

A case is a mapping:

    text: pick up the red cup            # or "instruction"
    scene: kitchen                       # a bundled name, a path (relative to the suite file) or a scene mapping
    robot: panda                         # optional; default: the scene's robot
    expect: act                          # act | ask | refuse
    targets: [red_cup]                   # optional: the objects it must act on; a list of lists = any of them
    destination: tray                    # optional: an id, or a list of acceptable ids
    candidates: [red_cup, blue_cup]      # optional: the objects an "ask" must name (in any order)
    tags: [colour]                       # optional: metrics are broken down by tag
    id: kitchen-001                      # optional; default: file:line
    intent: {task: pick_up, noun: cup, color: red}  # optional: what the words mean (to train a proposer)

A YAML file holds ``cases: [...]`` (the language corpus in ``tests/corpus`` is a suite); a ``.jsonl`` file holds
one case per line (what ``bt-vla gen`` writes). Every problem is reported with the file and line.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from bt_vla.errors import BtVlaError
from bt_vla.resources import is_file, resolve_named, scenes_dir
from bt_vla.yaml_lines import LineDict, load_yaml_with_lines, read_text, where

EXPECTATIONS = ("act", "ask", "refuse")
_KEYS = {
    "id", "text", "instruction", "scene", "robot", "expect", "targets", "destination", "candidates", "tags", "intent",
}  # fmt: skip


class SuiteError(BtVlaError):
    """A suite file or one of its cases is unusable."""


@dataclass(frozen=True)
class Case:
    id: str
    text: str
    scene: str | dict[str, Any]  # an absolute scene path, or an inline scene mapping
    expect: str
    robot: str | None = None
    targets: tuple[tuple[str, ...], ...] | None = None  # acceptable target lists
    destination: tuple[str, ...] | None = None  # acceptable destination ids
    candidates: tuple[str, ...] | None = None
    tags: tuple[str, ...] = field(default_factory=tuple)
    intent: dict[str, str] | None = None

    def to_dict(self) -> dict[str, Any]:
        """A plain, picklable form (what worker processes and Dask receive)."""
        return {
            "id": self.id,
            "text": self.text,
            "scene": self.scene,
            "expect": self.expect,
            "robot": self.robot,
            "targets": [list(t) for t in self.targets] if self.targets is not None else None,
            "destination": list(self.destination) if self.destination is not None else None,
            "candidates": list(self.candidates) if self.candidates is not None else None,
            "tags": list(self.tags),
            "intent": self.intent,
        }

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> Case:
        return cls(
            id=d["id"],
            text=d["text"],
            scene=d["scene"],
            expect=d["expect"],
            robot=d.get("robot"),
            targets=tuple(tuple(t) for t in d["targets"]) if d.get("targets") is not None else None,
            destination=tuple(d["destination"]) if d.get("destination") is not None else None,
            candidates=tuple(d["candidates"]) if d.get("candidates") is not None else None,
            tags=tuple(d.get("tags") or ()),
            intent=d.get("intent"),
        )


def load_suite(path: str | Path) -> list[Case]:
    """Every case of a suite file, or of every ``*.yaml``/``*.yml``/``*.jsonl`` in a folder (sorted)."""
    path = Path(path)
    if path.is_dir():
        files = sorted(p for p in path.iterdir() if p.suffix in (".yaml", ".yml", ".jsonl", ".json"))
        if not files:
            raise SuiteError(f"{path}: no suite files (*.yaml, *.jsonl) in this folder")
    elif is_file(path):
        files = [path]
    else:
        raise SuiteError(f"{path}: no such suite file or folder")
    cases: list[Case] = []
    for file in files:
        cases.extend(_load_file(file))
    if not cases:
        raise SuiteError(f"{path}: the suite has no cases")
    seen: dict[str, str] = {}
    for case in cases:
        if case.id in seen:
            raise SuiteError(f"{case.id}: the id is used twice in the suite")
        seen[case.id] = case.id
    return cases


def _load_file(file: Path) -> list[Case]:
    if file.suffix in (".jsonl", ".json"):
        return _load_jsonl(file)
    try:
        data = load_yaml_with_lines(file)
    except ValueError as exc:
        raise SuiteError(str(exc)) from exc
    if not isinstance(data, LineDict) or not isinstance(data.get("cases"), list):
        raise SuiteError(f"{file}:1: a YAML suite is a mapping with a 'cases' list")
    out = []
    for n, raw in enumerate(data["cases"]):
        location = where(raw) if isinstance(raw, dict) else f"{file}: cases[{n}]"
        out.append(_case(raw, location, file.parent, default_id=location))
    return out


def _load_jsonl(file: Path) -> list[Case]:
    text = read_text(file)
    out = []
    for n, line in enumerate(text.splitlines(), start=1):
        if not line.strip():
            continue
        location = f"{file}:{n}"
        try:
            raw = json.loads(line)
        except json.JSONDecodeError as exc:
            raise SuiteError(f"{location}: not a JSON object: {exc.msg}") from exc
        out.append(_case(raw, location, file.parent, default_id=location))
    return out


def _strings(value: Any, location: str, key: str) -> tuple[str, ...]:
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise SuiteError(f"{location}: {key}: must be a list of object ids")
    return tuple(value)


def _case(raw: Any, location: str, base: Path, default_id: str) -> Case:
    if not isinstance(raw, dict):
        raise SuiteError(f"{location}: a case must be a mapping")
    unknown = sorted(set(raw) - _KEYS)
    if unknown:
        raise SuiteError(f"{location}: unknown key {unknown[0]!r} (known: {', '.join(sorted(_KEYS))})")
    text = raw.get("text", raw.get("instruction"))
    if not isinstance(text, str) or not text.strip():
        raise SuiteError(f"{location}: text: the instruction is missing")
    expect = raw.get("expect")
    if expect not in EXPECTATIONS:
        raise SuiteError(f"{location}: expect: must be one of {', '.join(EXPECTATIONS)}, got {expect!r}")
    scene = raw.get("scene")
    if isinstance(scene, str) and scene.strip():
        local = base / scene
        resolved = local if is_file(local) else resolve_named(scene, scenes_dir())
        if not is_file(resolved):
            raise SuiteError(f"{location}: scene: {scene!r} is neither a file nor a bundled scene")
        scene_value: str | dict[str, Any] = str(resolved.resolve())
    elif isinstance(scene, dict):
        scene_value = json.loads(json.dumps(scene))  # plain dicts and lists, no line bookkeeping
    else:
        raise SuiteError(f"{location}: scene: give a scene name, a path or a scene mapping")
    targets = raw.get("targets")
    if targets is not None:
        if isinstance(targets, list) and targets and all(isinstance(t, list) for t in targets):
            targets_value = tuple(_strings(t, location, "targets") for t in targets)
        else:
            targets_value = (_strings(targets, location, "targets"),)
    destination = raw.get("destination")
    if destination is not None and not isinstance(destination, str | list):
        raise SuiteError(f"{location}: destination: an object id or a list of acceptable ids")
    tags = raw.get("tags") or []
    if not isinstance(tags, list) or not all(isinstance(t, str) for t in tags):
        raise SuiteError(f"{location}: tags: must be a list of words")
    intent = raw.get("intent")
    if intent is not None and (
        not isinstance(intent, dict) or not all(isinstance(k, str) and isinstance(v, str) for k, v in intent.items())
    ):
        raise SuiteError(f"{location}: intent: a mapping of task, noun and color words")
    robot = raw.get("robot")
    if robot is not None and not isinstance(robot, str):
        raise SuiteError(f"{location}: robot: a robot name or config path")
    return Case(
        id=str(raw.get("id") or default_id),
        text=text,
        scene=scene_value,
        expect=expect,
        robot=robot,
        targets=targets_value if targets is not None else None,
        destination=(
            None
            if destination is None
            else (destination,)
            if isinstance(destination, str)
            else _strings(destination, location, "destination")
        ),
        candidates=_strings(raw["candidates"], location, "candidates") if "candidates" in raw else None,
        tags=tuple(tags),
        intent=dict(intent) if intent is not None else None,
    )
