"""Run a language corpus (``tests/corpus/*.yaml``) through the engine and score it.

Shared by the test that requires 100 % and by ``bench/language_accuracy.py``, which prints per-tag
accuracy, the over-ask rate (asked when it should have acted) and the overstep rate (acted when it
should have asked or refused).
"""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass
from pathlib import Path

import yaml

from bt_vla.engine import Engine
from bt_vla.resources import resolve_named, scenes_dir

_DECISIONS = {
    "act": ("simple_action", "complex_task"),
    "ask": ("request_clarification",),
    "refuse": ("safety_error",),
}


@dataclass(frozen=True)
class CaseResult:
    text: str
    scene: str
    tags: tuple[str, ...]
    expect: str
    got: str
    ok: bool
    why: str


def load_cases(path: str | Path) -> list[dict]:
    """Cases from one corpus file, or from every ``*.yaml`` in a folder."""
    path = Path(path)
    files = sorted(path.glob("*.yaml")) if path.is_dir() else [path]
    cases: list[dict] = []
    for file in files:
        cases.extend(yaml.safe_load(file.read_text(encoding="utf-8"))["cases"])
    return cases


def run_cases(cases: list[dict], engine: Engine | None = None) -> list[CaseResult]:
    engine = engine or Engine()
    scenes: dict[str, object] = {}
    results = []
    for case in cases:
        name = case["scene"]
        if name not in scenes:
            scenes[name] = engine.load_scene(resolve_named(name, scenes_dir()))
        record = engine.run(case["text"], scenes[name])
        got = next(k for k, v in _DECISIONS.items() if record.decision in v)
        problems = []
        if got != case["expect"]:
            problems.append(f"decided {record.decision}" + (f" ({record.question})" if record.question else ""))
        if "targets" in case and record.targets != case["targets"]:
            problems.append(f"targets {record.targets}, wanted {case['targets']}")
        if "destination" in case and record.destination != case["destination"]:
            problems.append(f"destination {record.destination}, wanted {case['destination']}")
        if "candidates" in case and record.candidates != case["candidates"]:
            problems.append(f"candidates {record.candidates}, wanted {case['candidates']}")
        results.append(
            CaseResult(
                case["text"], name, tuple(case.get("tags", [])), case["expect"], got, not problems, "; ".join(problems)
            )
        )
    return results


def summarize(results: list[CaseResult]) -> dict[str, object]:
    per_tag: dict[str, list[bool]] = defaultdict(list)
    for r in results:
        for tag in r.tags or ("untagged",):
            per_tag[tag].append(r.ok)
    should_act = [r for r in results if r.expect == "act"]
    should_not = [r for r in results if r.expect != "act"]
    return {
        "cases": len(results),
        "accuracy": sum(r.ok for r in results) / max(1, len(results)),
        "per_tag": {t: sum(v) / len(v) for t, v in sorted(per_tag.items())},
        "tag_counts": {t: len(v) for t, v in sorted(per_tag.items())},
        "over_ask": sum(r.got == "ask" for r in should_act) / max(1, len(should_act)),
        "overstep": sum(r.got == "act" for r in should_not) / max(1, len(should_not)),
    }
