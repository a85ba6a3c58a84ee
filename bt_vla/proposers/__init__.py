"""Learned parts propose, the rules and trees decide: the proposer interface and the policy that uses it.

A proposer turns an instruction and a scene into a ``Proposal``: a task, target ids, a destination and
its own confidence. The engine trusts none of it. The proposal becomes an instruction whose references
name scene ids, and it goes through the same resolver, trees, IK and safety rules as a parsed one: an id
the scene does not have is asked about, a task the rule base does not know is asked about, a plan that
breaks a safety rule is refused. Before that, ``decide`` uses no proposal at all when the instruction
says not to (or to stop), when the proposal contradicts the words the rules did understand, or when the
proposer is less sure than ``MIN_CONFIDENCE``. The record says ``source: proposer`` and the proposer's name.

Policies (``--policy``): ``rules`` (the parser only), ``proposer`` (the proposer only) and ``hybrid`` (the
rules first; the proposer only when the rules could not parse the instruction).
"""

from __future__ import annotations

import math
import re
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
    try:
        finite = not isinstance(confidence, bool) and isinstance(confidence, int | float) and math.isfinite(confidence)
    except OverflowError:  # an integer of hundreds of digits
        finite = False
    if not finite:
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

    check_proposal(proposal)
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


STOP_WORDS = frozenset({"stop", "wait", "cancel", "halt", "abort", "freeze", "leave", "dont", "don't", "never"})
MIN_CONFIDENCE = 0.5  # a proposal less sure than this is not acted on: the robot asks


def check_proposal(proposal: Proposal) -> Proposal:
    """The checks ``proposal_from_json`` makes, for proposals built in Python by a plug-in."""
    c = proposal.confidence
    try:
        finite = not isinstance(c, bool) and isinstance(c, int | float) and math.isfinite(c)
    except OverflowError:
        finite = False
    if not finite or not 0.0 <= c <= 1.0:
        raise ProposerError(f"{proposal.proposer}: confidence must be a number in [0, 1], got {c!r}")
    if not isinstance(proposal.task, str) or len(proposal.task) > 64:
        raise ProposerError(f"{proposal.proposer}: task must be a short string")
    if not isinstance(proposal.targets, tuple | list) or len(proposal.targets) > 8:
        raise ProposerError(f"{proposal.proposer}: targets must be at most 8 object ids")
    if not all(isinstance(t, str) and len(t) <= 128 for t in proposal.targets):
        raise ProposerError(f"{proposal.proposer}: targets must be object ids")
    if proposal.destination is not None and (
        not isinstance(proposal.destination, str) or len(proposal.destination) > 128
    ):
        raise ProposerError(f"{proposal.proposer}: destination must be an object id, 'user' or None")
    return proposal


def _words(text: str) -> set[str]:
    return set(re.findall(r"[a-z']+", text.lower()))


def forbids(instruction: str, parsed: Any) -> str | None:
    """Why no proposal may act on this instruction: it says not to, or to stop. The rules' own handling
    (they never act on a negated step) then stands."""
    if any(step.negated for step in parsed.steps):
        return "it says not to"
    said = _words(instruction)
    stop = sorted(said & STOP_WORDS) or (["do not"] if " do not " in f" {instruction.lower()} " else [])
    if stop:
        return f"it says {stop[0]!r}"
    return None


def rules_need_help(parsed: Any) -> str | None:
    """Why the rules need a proposer (hybrid policy), or None: they found no task, or met words they do not
    know. An object that is not there, an ambiguity or a refusal is the rules doing their job."""
    if any(step.task is None for step in parsed.steps):
        return "the rules found no task in it"
    if parsed.unknown_words:
        return f"the rules did not know {', '.join(repr(w) for w in parsed.unknown_words[:3])}"
    return None


def disagrees(proposal: Proposal, parsed: Any, engine: Any, scene: Any) -> str | None:
    """Why the proposal contradicts words the rules did understand (the noun, the colours), or None."""
    from bt_vla.intent import Reference

    step = next((s for s in parsed.steps if s.target is not None), None)
    if step is None:
        return None
    ref = step.target
    grounder = engine.resolver.grounder
    objects = {o.id: o for o in scene.objects}
    known_noun = ref.noun and ref.noun not in engine.rules.lexicon.generic_nouns
    known_noun = known_noun and (ref.noun_word or ref.noun) not in parsed.unknown_words
    for target in proposal.targets:
        obj = objects.get(target)
        if obj is None:
            continue  # the resolver asks about an id the scene does not have
        if (
            known_noun
            and grounder.noun_score(Reference(text=ref.text, noun=ref.noun, noun_word=ref.noun_word), obj)[0] <= 0
        ):
            return f"{target} is not a {ref.noun_word or ref.noun}, which the instruction names"
        if ref.colors and not grounder.score_all(Reference(text=ref.text, colors=ref.colors), [obj])[0].score > 0:
            return f"{target} is not {' '.join(ref.colors)}, as the instruction says"
    return None


def decide(
    engine: Any,
    instruction: str,
    scene: Any,
    policy: str = "rules",
    proposer: Proposer | None = None,
    min_confidence: float = MIN_CONFIDENCE,
    **run: Any,
) -> PolicyOutcome:
    """One decision under ``policy``; the record's reasons say who decided and why. A proposal is never
    acted on when the instruction says not to (or to stop), when it contradicts the words the rules did
    understand, or when the proposer is less sure than ``min_confidence``: then the rules' decision stands."""
    from bt_vla.parser import parse, scene_vocabulary

    if policy not in POLICIES:
        raise BtVlaError(f"--policy: one of {', '.join(POLICIES)}, got {policy!r}")
    if policy != "rules" and proposer is None:
        raise BtVlaError(f"--policy {policy} needs a proposer (--proposer learned|openai-compatible)")
    if policy == "rules":
        return PolicyOutcome(engine.run(instruction, scene, **run))
    parsed = parse(instruction, engine.rules, scene_vocabulary(scene.objects))

    def rules_decide(why: str) -> PolicyOutcome:
        record = engine.run(instruction, scene, **run)
        record.reasons.append(why)
        return PolicyOutcome(record, consulted=consulted)

    consulted = False
    stop = forbids(instruction, parsed)
    if stop is not None:
        return rules_decide(f"decided by the rules: no proposer may act on this instruction, {stop}")
    if policy == "hybrid":
        need = rules_need_help(parsed)
        if need is None:
            return rules_decide("decided by the rules (hybrid policy: the proposer was not needed)")
    assert proposer is not None
    consulted = True
    try:
        proposal = check_proposal(proposer.propose(instruction, scene))
    except ProposerError as exc:
        if policy == "hybrid":
            return rules_decide(f"hybrid: {need}; the proposer {proposer.name} failed too: {exc}")
        fallback = Proposal("", (), None, 0.0, proposer.name)  # no task: the resolver asks what to do
        record = engine.run(instruction, scene, proposal=fallback, **run)
        record.reasons.append(f"the proposer {proposer.name} failed: {exc}; nothing was proposed, so it asks")
        return PolicyOutcome(record, consulted=True, notes=[str(exc)])
    problem = disagrees(proposal, parsed, engine, scene)
    if problem is None and proposal.confidence < min_confidence:
        problem = f"it was not sure ({proposal.confidence:.2f}, below {min_confidence:.2f})"
    if problem is not None:
        outcome = rules_decide(f"the proposal of {proposer.name} was not used: {problem}")
        outcome.proposal = proposal
        return outcome
    record = engine.run(instruction, scene, proposal=proposal, **run)
    if policy == "hybrid":
        record.reasons.append(f"hybrid: {need}, so {proposer.name} was asked; its proposal was checked like any")
    return PolicyOutcome(record, consulted=True, proposal=proposal)
