"""The decision record (DESIGN.md): what was decided, why, the plan, the checks and the trace."""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field
from typing import Any

SCHEMA = "bt_vla.decision/1"

DECISIONS = ("simple_action", "complex_task", "request_clarification", "safety_error")
OUTCOMES = ("success", "failure", "not_run")

# the fields DESIGN.md fixes (the record may carry more)
CONTRACT_FIELDS = (
    "schema", "instruction", "decision", "task", "targets", "destination", "candidates", "question",
    "confidence", "requires_confirmation", "plan", "safety", "final_positions", "outcome", "reasons",
    "trace", "timing_ms",
)  # fmt: skip

EXIT_ACTED = 0
EXIT_INTERNAL = 1
EXIT_BAD_INPUT = 2
EXIT_CLARIFY = 3
EXIT_SAFETY = 4
EXIT_FAILED = 5


@dataclass
class DecisionRecord:
    instruction: str
    decision: str
    task: str | list[str] | None
    targets: list[str]
    destination: str | None
    candidates: list[str]
    question: str | None
    confidence: dict[str, Any]
    requires_confirmation: bool
    plan: list[dict[str, Any]]
    safety: list[dict[str, Any]]
    final_positions: dict[str, list[float]]
    outcome: str
    reasons: list[str]
    trace: list[dict[str, Any]]
    timing_ms: dict[str, float]
    # additions beyond DESIGN.md's example: what was parsed and how each reference was grounded
    scene: str | None = None
    robot: str | None = None
    unknown_words: list[str] = field(default_factory=list)
    grounding: list[dict[str, Any]] = field(default_factory=list)
    grasps: list[dict[str, Any]] = field(default_factory=list)  # per object: the grasp chosen, and why not others
    start: dict[str, Any] = field(default_factory=dict)  # where the plan starts: base pose and each arm's joints
    events: list[dict[str, Any]] = field(default_factory=list)  # world events during the run (--events)
    provenance: dict[str, Any] = field(default_factory=dict)  # sha256 of the rule, tree and robot files used
    source: str = "rules"  # who proposed what to do: the rule-base parser, or a proposer (bt_vla.proposers)
    proposal: dict[str, Any] | None = None  # the proposer's name and its proposal, as it came
    schema: str = SCHEMA

    def to_dict(self) -> dict[str, Any]:
        d = asdict(self)
        ordered = {"schema": d.pop("schema")}
        ordered.update(d)
        return ordered

    def to_json(self, indent: int | None = 2) -> str:
        return json.dumps(self.to_dict(), indent=indent)

    @property
    def exit_code(self) -> int:
        if self.decision == "request_clarification":
            return EXIT_CLARIFY
        if self.decision == "safety_error":
            return EXIT_SAFETY
        if self.outcome == "success":
            return EXIT_ACTED
        return EXIT_FAILED
