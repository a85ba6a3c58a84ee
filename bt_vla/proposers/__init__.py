"""Learned parts propose, the rules and trees decide: the proposer interface and the policy that uses it.

A proposer turns an instruction and a scene into a ``Proposal``: a task, target ids, a destination and
its own confidence. The engine trusts none of it. The proposal becomes an instruction whose references
name scene ids, and it goes through the same resolver, trees, IK and safety rules as a parsed one: an id
the scene does not have is asked about, a task the rule base does not know is asked about, a plan that
breaks a safety rule is refused. The proposer's confidence is the language confidence, so a hesitant
proposal asks. The record says ``source: proposer`` and the proposer's name.

Policies (``--policy``): ``rules`` (the parser only), ``proposer`` (the proposer only) and ``hybrid`` (the
rules first; the proposer only when the rules could not parse the instruction or ground what it names).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Protocol

from bt_vla.errors import BtVlaError

POLICIES = ("rules", "proposer", "hybrid")


class ProposerError(BtVlaError):
    """A proposer failed (timeout, bad answer): the robot asks instead; nothing moves."""


@dataclass(frozen=True)
class Proposal:
    task: str
    targets: tuple[str, ...]
    destination: str | None
    confidence: float
    proposer: str
    note: str = ""

    def to_dict(self) -> dict[str, Any]:
        return {
            "proposer": self.proposer,
            "task": self.task,
            "targets": list(self.targets),
            "destination": self.destination,
            "confidence": self.confidence,
        }


class Proposer(Protocol):
    """What a plug-in implements: a name, and a proposal (or ProposerError) for an instruction in a scene."""

    name: str

    def propose(self, instruction: str, scene: Any) -> Proposal: ...


PROPOSAL_SCHEMA: dict[str, Any] = {
    "type": "object",
    "properties": {
        "task": {"type": "string"},
        "targets": {"type": "array", "items": {"type": "string"}, "maxItems": 8},
        "destination": {"type": ["string", "null"]},
        "confidence": {"type": "number", "minimum": 0, "maximum": 1},
    },
    "required": ["task", "targets", "destination", "confidence"],
    "additionalProperties": False,
}


def proposal_from_json(data: Any, proposer: str) -> Proposal:
    """Check an untrusted JSON answer against ``PROPOSAL_SCHEMA``; ProposerError names what is wrong."""
    if not isinstance(data, dict):
        raise ProposerError(f"{proposer}: the answer is not a JSON object")
    extra = sorted(set(data) - set(PROPOSAL_SCHEMA["properties"]))
    if extra:
        raise ProposerError(f"{proposer}: unexpected field {extra[0]!r} in the proposal")
    task, targets, destination, confidence = (data.get(k) for k in ("task", "targets", "destination", "confidence"))
    if not isinstance(task, str) or not task.strip() or len(task) > 64:
        raise ProposerError(f"{proposer}: 'task' must be a short string")
    if not isinstance(targets, list) or not all(isinstance(t, str) and 0 < len(t) <= 128 for t in targets):
        raise ProposerError(f"{proposer}: 'targets' must be a list of object ids")
    if len(targets) > 8:
        raise ProposerError(f"{proposer}: 'targets' names {len(targets)} objects; at most 8")
    if destination is not None and (not isinstance(destination, str) or len(destination) > 128):
        raise ProposerError(f"{proposer}: 'destination' must be an object id, 'user' or null")
    if isinstance(confidence, bool) or not isinstance(confidence, int | float) or not math.isfinite(confidence):
        raise ProposerError(f"{proposer}: 'confidence' must be a number in [0, 1]")
    if not 0.0 <= float(confidence) <= 1.0:
        raise ProposerError(f"{proposer}: 'confidence' must be in [0, 1], got {confidence}")
    return Proposal(task.strip(), tuple(targets), destination, float(confidence), proposer)


@dataclass
class PolicyOutcome:
    record: Any
    consulted: bool = False  # the proposer was asked
    proposal: Proposal | None = None
    notes: list[str] = field(default_factory=list)


def parsed_from_proposal(instruction: str, proposal: Proposal) -> Any:
    """The proposal as parsed instruction steps: one step per target, references by id only, so the
    resolver grounds exactly the objects named (or asks about ones the scene lacks)."""
    from bt_vla.intent import Intent, ParsedInstruction, Reference

    def reference(object_id: str) -> Reference:
        if object_id == "user":
            return Reference(text="you", user=True, definite=True)
        return Reference(text=object_id, object_id=object_id, definite=True)

    destination = reference(proposal.destination) if proposal.destination else None
    targets = proposal.targets or ("",)  # no target: the resolver asks what to act on
    steps = tuple(
        Intent(
            text=instruction,
            task=proposal.task or None,
            verb=proposal.task.replace("_", " ") or None,
            target=reference(t) if t else None,
            destination=destination,
            placement="on" if destination is not None and proposal.destination != "user" else None,
        )
        for t in targets
    )
    return ParsedInstruction(text=instruction, steps=steps, language_confidence=proposal.confidence)


def rules_could_not(record: Any) -> str | None:
    """Why the rules need help with this record (hybrid policy), or None: they could not parse the
    instruction (no task, words they do not know) or could not ground what it names. An ambiguity or a
    refusal is the rules doing their job, not a failure to understand."""
    if record.decision != "request_clarification":
        return None
    if not record.task:
        return "the rules found no task in it"
    if record.unknown_words:
        return f"the rules did not know {', '.join(repr(w) for w in record.unknown_words[:3])}"
    if any(g.get("status") == "none" for g in record.grounding):
        return "the rules could not ground what it names"
    return None


def decide(
    engine: Any, instruction: str, scene: Any, policy: str = "rules", proposer: Proposer | None = None, **run: Any
) -> PolicyOutcome:
    """One decision under ``policy``; the record's reasons say who decided and why."""
    if policy not in POLICIES:
        raise BtVlaError(f"--policy: one of {', '.join(POLICIES)}, got {policy!r}")
    if policy != "rules" and proposer is None:
        raise BtVlaError(f"--policy {policy} needs a proposer (--proposer learned|openai-compatible)")
    if policy == "rules":
        return PolicyOutcome(engine.run(instruction, scene, **run))
    if policy == "hybrid":
        record = engine.run(instruction, scene, **run)
        why = rules_could_not(record)
        if why is None:
            record.reasons.append("decided by the rules (hybrid policy: the proposer was not needed)")
            return PolicyOutcome(record)
    assert proposer is not None
    try:
        proposal = proposer.propose(instruction, scene)
    except ProposerError as exc:
        if policy == "hybrid":
            record.reasons.append(f"hybrid: {why}; the proposer {proposer.name} failed too: {exc}")
            return PolicyOutcome(record, consulted=True, notes=[str(exc)])
        fallback = Proposal("", (), None, 0.0, proposer.name)  # no task: the resolver asks what to do
        record = engine.run(instruction, scene, proposal=fallback, **run)
        record.reasons.append(f"the proposer {proposer.name} failed: {exc}; nothing was proposed, so it asks")
        return PolicyOutcome(record, consulted=True, notes=[str(exc)])
    record = engine.run(instruction, scene, proposal=proposal, **run)
    if policy == "hybrid":
        record.reasons.append(f"hybrid: {why}, so {proposer.name} was asked; its proposal was checked like any")
    return PolicyOutcome(record, consulted=True, proposal=proposal)
