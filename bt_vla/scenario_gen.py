"""Procedural suites: scenes and instructions with their ground truth, from templates (``bt-vla gen``).

Each case is one scene (the template's furniture plus objects drawn from its catalogue, placed apart on
the table) and one instruction about a target, of one *kind* whose label follows from how the scene was
built: the only cup of its colour is acted on; two equal ones make a definite reference ambiguous (ask);
a colour nobody has is asked about; a barely detected target is asked about; an object over the payload
or out of reach is refused. The same seed gives the same suite, case for case.
"""

from __future__ import annotations

import json
import math
import random
from collections.abc import Iterator
from dataclasses import dataclass
from importlib.resources import files
from pathlib import Path
from typing import Any

from bt_vla.errors import BtVlaError
from bt_vla.suite import EXPECTATIONS
from bt_vla.yaml_lines import LineDict, load_yaml_with_lines, where

DEFAULT_TEMPLATES = files("bt_vla") / "templates" / "scenarios.yaml"
_TOP_KEYS = {
    "robot", "user", "fixed", "area", "far_area", "spacing_m", "extra_objects", "clutter_objects", "objects",
    "confidence", "low_confidence", "heavy_weight", "instructions", "tasks", "kinds", "paraphrase",
}  # fmt: skip
_OPTIONAL = {"paraphrase"}
KINDS = ("plain", "distractor", "clutter", "ambiguous", "absent", "low_confidence", "overweight", "unreachable")
TASKS = ("pick_up", "place", "bring")


class TemplateError(BtVlaError):
    """A scenario template file is malformed."""


@dataclass(frozen=True)
class Templates:
    data: dict[str, Any]
    source: str


def load_templates(path: str | Path | None = None) -> Templates:
    source = Path(str(path)) if path is not None else Path(str(DEFAULT_TEMPLATES))
    try:
        data = load_yaml_with_lines(source)
    except ValueError as exc:
        raise TemplateError(str(exc)) from exc
    if not isinstance(data, LineDict):
        raise TemplateError(f"{source}:1: scenario templates must be a mapping")
    unknown = sorted(set(data) - _TOP_KEYS)
    if unknown:
        raise TemplateError(f"{where(data, unknown[0])}: unknown key {unknown[0]!r}")
    missing = sorted(_TOP_KEYS - _OPTIONAL - set(data))
    if missing:
        raise TemplateError(f"{source}:1: missing key {missing[0]!r}")
    for kind in data["kinds"]:
        if kind not in KINDS:
            raise TemplateError(f"{where(data['kinds'], kind)}: kinds: {kind!r} is not one of {', '.join(KINDS)}")
    for task in data["tasks"]:
        if task not in TASKS or task not in data["instructions"]:
            raise TemplateError(f"{where(data['tasks'], task)}: tasks: {task!r} needs phrasings under instructions")
    _check_values(data)
    return Templates(json.loads(json.dumps(data)), str(source))


def _is_number(v: Any) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)


def _pair(node: Any, key: str, integer: bool = False) -> None:
    value = node.get(key) if isinstance(node, dict) else None
    kind = (lambda v: isinstance(v, int) and not isinstance(v, bool) and v >= 0) if integer else _is_number
    if not (isinstance(value, list) and len(value) == 2 and all(kind(v) for v in value) and value[0] <= value[1]):
        what = "whole numbers" if integer else "numbers"
        raise TemplateError(f"{where(node, key)}: {key}: must be [low, high], two {what} with low <= high")


def _check_values(data: Any) -> None:
    """The values, not only the keys: a bad template is refused here with file:line, not mid-generation."""
    for key in ("confidence", "low_confidence", "heavy_weight"):
        _pair(data, key)
    for key in ("extra_objects", "clutter_objects"):
        _pair(data, key, integer=True)
    if not _is_number(data["spacing_m"]) or data["spacing_m"] <= 0:
        raise TemplateError(f"{where(data, 'spacing_m')}: spacing_m: must be a positive number of metres")
    for key in ("area", "far_area"):
        if not isinstance(data[key], dict):
            raise TemplateError(f"{where(data, key)}: {key}: must be a mapping with x and y ranges")
        for axis in ("x", "y"):
            _pair(data[key], axis)
    for kind, spec in data["kinds"].items():
        if not isinstance(spec, dict) or spec.get("expect") not in EXPECTATIONS:
            raise TemplateError(f"{where(data['kinds'], kind)}: kinds: {kind}: expect must be one of act, ask, refuse")
        if not _is_number(spec.get("weight")) or spec["weight"] <= 0:
            raise TemplateError(f"{where(data['kinds'], kind)}: kinds: {kind}: weight must be a positive number")
    for task, weight in data["tasks"].items():
        if not _is_number(weight) or weight <= 0:
            raise TemplateError(f"{where(data['tasks'], task)}: tasks: {task}: must be a positive weight")
    sections = [data["instructions"]] + ([data["paraphrase"]["instructions"]] if data.get("paraphrase") else [])
    for section in sections:
        for task, phrasings in section.items():
            if not isinstance(phrasings, list) or not phrasings:
                raise TemplateError(f"{where(section, task)}: {task}: must be a list of phrasings")
            for phrasing in phrasings:
                try:
                    str(phrasing).format(color="red", noun="cup")
                except (KeyError, IndexError, ValueError) as exc:
                    raise TemplateError(
                        f"{where(section, task)}: {task}: {phrasing!r}: only {{color}} and {{noun}} can be filled in"
                    ) from exc
    for entry in data["objects"]:
        if not isinstance(entry, dict) or not isinstance(entry.get("class"), str):
            raise TemplateError(f"{where(entry)}: objects: each entry needs a class")
        if len(entry.get("colors") or []) < 2:
            raise TemplateError(f"{where(entry)}: objects: each class needs two or more colors (for distractors)")
        size = entry.get("size")
        ok = isinstance(size, list) and len(size) == 2 and all(isinstance(s, list) and len(s) == 3 for s in size)
        if not ok or not all(_is_number(v) and v > 0 for s in size for v in s):
            raise TemplateError(f"{where(entry, 'size')}: size: must be [[min x, y, z], [max x, y, z]] in metres")
        _pair(entry, "weight")


def generate(
    n: int, seed: int, templates: Templates | None = None, paraphrase_share: float = 0.0
) -> Iterator[dict[str, Any]]:
    """``n`` cases (suite mappings with inline scenes); case ``i`` depends only on ``seed`` and ``i``. A
    ``paraphrase_share`` of them are phrased with the templates' ``paraphrase`` words (tag ``paraphrase``)."""
    t = (templates or load_templates()).data
    if paraphrase_share and not t.get("paraphrase"):
        raise TemplateError("--paraphrase-share: the templates have no 'paraphrase' section")
    kinds = list(t["kinds"])
    kind_weights = [float(t["kinds"][k]["weight"]) for k in kinds]
    tasks = list(t["tasks"])
    task_weights = [float(t["tasks"][k]) for k in tasks]
    for i in range(n):
        rng = random.Random(f"{seed}:{i}")
        for _attempt in range(50):  # a scene that cannot be laid out (too crowded) is drawn again
            kind = rng.choices(kinds, kind_weights)[0]
            task = rng.choices(tasks, task_weights)[0]
            case = _case(rng, t, kind, task, paraphrase=rng.random() < paraphrase_share)
            if case is not None:
                case["id"] = f"gen-{seed}-{i:06d}"
                yield case
                break
        else:
            raise TemplateError("the templates leave no room to lay out a scene: widen 'area' or lower 'spacing_m'")


def _uniform(rng: random.Random, bounds: list[float]) -> float:
    return rng.uniform(float(bounds[0]), float(bounds[1]))


def _object(rng: random.Random, t: dict[str, Any], entry: dict[str, Any], color: str, oid: str) -> dict[str, Any]:
    lo, hi = entry["size"]
    size = [round(rng.uniform(a, b), 3) for a, b in zip(lo, hi, strict=True)]
    return {
        "id": oid,
        "class": entry["class"],
        "aliases": list(entry.get("aliases") or []),
        "categories": list(entry.get("categories") or []),
        "color": color,
        "size": size,
        "weight": round(_uniform(rng, entry["weight"]), 3),
        "confidence": round(_uniform(rng, t["confidence"]), 3),
    }


def _place(rng: random.Random, t: dict[str, Any], objects: list[dict[str, Any]], far: set[str]) -> bool:
    """Positions for every object (the ``far`` ones on the far table), spaced apart; False if crowded."""
    taken: list[tuple[float, float]] = []
    fixed = [f for f in t["fixed"] if f["class"] != "table"]
    spacing = float(t["spacing_m"])
    for obj in objects:
        area = t["far_area"] if obj["id"] in far else t["area"]
        for _ in range(200):
            x, y = _uniform(rng, area["x"]), _uniform(rng, area["y"])
            clear = all((x - a) ** 2 + (y - b) ** 2 >= spacing**2 for a, b in taken)
            clear = clear and all(
                abs(x - f["position"][0]) > f["size"][0] / 2 + spacing / 2
                or abs(y - f["position"][1]) > f["size"][1] / 2 + spacing / 2
                for f in fixed
            )
            if clear:
                taken.append((x, y))
                obj["position"] = [round(x, 3), round(y, 3), round(obj["size"][2] / 2, 4)]
                break
        else:
            return False
    return True


def _case(
    rng: random.Random, t: dict[str, Any], kind: str, task: str, paraphrase: bool = False
) -> dict[str, Any] | None:
    catalogue = t["objects"]
    entry = rng.choice(catalogue)
    colors = list(entry["colors"])
    color = rng.choice(colors)
    counter = {"n": 0}

    def new_id(cls: str) -> str:
        counter["n"] += 1
        return f"{cls}_{counter['n']}"

    target = _object(rng, t, entry, color, new_id(entry["class"]))
    objects = [target]
    said_color = color
    if kind == "distractor":
        objects.append(_object(rng, t, entry, rng.choice([c for c in colors if c != color]), new_id(entry["class"])))
    elif kind == "ambiguous":
        objects.append(_object(rng, t, entry, color, new_id(entry["class"])))
    elif kind == "absent":
        said_color = rng.choice([c for c in colors if c != color])
    elif kind == "low_confidence":
        target["confidence"] = round(_uniform(rng, t["low_confidence"]), 3)
    elif kind == "overweight":
        target["weight"] = round(_uniform(rng, t["heavy_weight"]), 2)
    # other objects: of other classes, so the instruction still means one object (or none, or two)
    others = [e for e in catalogue if e["class"] != entry["class"]]
    count_range = t["clutter_objects"] if kind == "clutter" else t["extra_objects"]
    for _ in range(rng.randint(int(count_range[0]), int(count_range[1]))):
        other = rng.choice(others)
        objects.append(_object(rng, t, other, rng.choice(other["colors"]), new_id(other["class"])))
    rng.shuffle(objects)
    if not _place(rng, t, objects, far={target["id"]} if kind == "unreachable" else set()):
        return None
    if paraphrase:
        words = t["paraphrase"]
        phrasing = rng.choice(words["instructions"][task])
        color_word = rng.choice(words["colors"].get(said_color, [said_color]))
        noun_word = rng.choice(words["nouns"].get(entry["class"], [entry["class"]]))
    else:
        phrasing = rng.choice(t["instructions"][task])
        color_word, noun_word = said_color, entry["class"]
    text = phrasing.format(color=color_word, noun=noun_word)
    expect = t["kinds"][kind]["expect"]
    case: dict[str, Any] = {
        "text": text,
        "scene": {
            "scene": f"generated-{kind}",
            "robot": t["robot"],
            "user": t["user"],
            "objects": [dict(f, confidence=0.99, fixed=True) for f in t["fixed"]] + objects,
        },
        "expect": expect,
        "tags": [kind, task] + (["paraphrase"] if paraphrase else []),
        "intent": {"task": task, "noun": entry["class"], "color": said_color},
    }
    if expect == "act":
        case["targets"] = [target["id"]]
        if task == "place":
            case["destination"] = "tray"
        elif task == "bring":
            case["destination"] = "user"
    elif kind == "ambiguous":
        case["candidates"] = sorted(o["id"] for o in objects if o["class"] == entry["class"])
    return case


def write_suite(path: Path, cases: Iterator[dict[str, Any]]) -> int:
    """Write ``cases`` as JSON lines; returns how many."""
    count = 0
    try:
        with path.open("w", encoding="utf-8") as out:
            for case in cases:
                out.write(json.dumps(case, separators=(",", ":")) + "\n")
                count += 1
    except OSError as exc:
        raise BtVlaError(f"{path}: --out: cannot write it: {exc.strerror or exc}") from exc
    return count
