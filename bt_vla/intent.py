"""What the parser makes of an instruction: ``Intent`` steps holding ``Reference`` noun phrases."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any


@dataclass(frozen=True)
class Relation:
    """A spatial relation on a reference: "the cup *on the tray*" -> Relation("on", <tray>)."""

    kind: str
    reference: Reference
    second: Reference | None = None  # "between A and B"


@dataclass(frozen=True)
class Reference:
    """A noun phrase that should pick out scene objects (or the user, or an earlier object)."""

    text: str
    noun: str | None = None
    noun_word: str | None = None
    colors: tuple[str, ...] = ()
    sizes: tuple[str, ...] = ()
    adjectives: tuple[str, ...] = ()
    definite: bool | None = None
    relation: Relation | None = None
    pronoun: bool = False
    user: bool = False
    robot: bool = False  # "you": the robot itself (an anchor for "closest to you")
    plural: bool = False  # "the cups", "both cups", "all the cups"
    count: int | None = None  # "two cups" -> 2; None with plural = every fitting object
    superlative: str | None = None  # leftmost | rightmost | frontmost | backmost | nearest | farthest
    anchor: Reference | None = None  # what nearest/farthest is measured from (default: the robot)
    ordinal: int | None = None  # "the second cup" -> 2; -1 = the last
    ordinal_from: str | None = None  # left | right | front | back ("the second cup from the right")
    excluded: tuple[Reference, ...] = ()  # "any cup except the blue one", "not the red one"
    other: bool = False  # "the other cup": not the one just used
    purpose: str | None = None  # "something to clean the table with" -> "clean" (see lexicon purposes)
    origin: bool = False  # "put it back": where the object stood before it was moved
    below: bool = False  # "put it down": on whatever is under it now
    object_id: str | None = None  # a scene id a proposer named: grounded by id, nothing else

    @property
    def indefinite(self) -> bool:
        return self.definite is False

    def describe(self, article: bool = True) -> str:
        """A short phrase for questions: "a blue bottle", "the small cup"."""
        if self.user:
            return "you"
        if self.robot:
            return "me"
        if self.pronoun:
            return f"'{self.text}'"
        noun = self.noun_word or self.noun or "object"
        if self.plural and not self.noun_word:
            noun += "s"
        lead = []
        if self.count:
            lead.append(str(self.count))
        if self.other:
            lead.append("other")
        if self.ordinal:
            lead.append({1: "first", 2: "second", 3: "third", -1: "last"}.get(self.ordinal, f"{self.ordinal}th"))
        if self.superlative:
            lead.append(self.superlative)
        words = [*lead, *self.sizes, *self.colors, *self.adjectives, noun]
        phrase = " ".join(words)
        if self.ordinal_from:
            phrase += f" from the {self.ordinal_from}"
        if self.relation is not None:
            phrase += f" {self.relation.kind.replace('_', ' ')} {self.relation.reference.describe()}"
            if self.relation.second is not None:
                phrase += f" and {self.relation.second.describe()}"
        if self.anchor is not None:
            phrase += f" to {self.anchor.describe()}"
        if self.purpose:
            phrase += f" to {self.purpose}"
        for excluded in self.excluded:
            phrase += f" other than {excluded.describe()}"
        if not article:
            return phrase
        if self.definite:
            return f"the {phrase}"
        if phrase.startswith("other "):
            return f"an{phrase}"  # "another apple"
        return f"{'an' if phrase[:1] in 'aeiou' else 'a'} {phrase}"


@dataclass(frozen=True)
class Intent:
    """One task step: what to do, to what, and where."""

    text: str
    task: str | None
    verb: str | None
    target: Reference | None
    destination: Reference | None
    unknown_words: tuple[str, ...] = ()
    placement: str | None = None  # the preposition that introduced the destination ("on", "in", ...)
    negated: bool = False  # "don't pick up ..." - never acted on

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


@dataclass(frozen=True)
class ParsedInstruction:
    """The whole instruction: one or more steps, the words not understood and the language confidence."""

    text: str
    steps: tuple[Intent, ...]
    language_confidence: float
    unknown_words: tuple[str, ...] = field(default=())
    repairs: tuple[tuple[str, str], ...] = field(default=())  # (said, taken as) spelling repairs

    @property
    def is_multi_step(self) -> bool:
        return len(self.steps) > 1

    def to_dict(self) -> dict[str, Any]:
        return {
            "text": self.text,
            "steps": [s.to_dict() for s in self.steps],
            "language_confidence": round(self.language_confidence, 4),
            "unknown_words": list(self.unknown_words),
            "repairs": [{"said": a, "taken_as": b} for a, b in self.repairs],
        }
