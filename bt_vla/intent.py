"""What the parser makes of an instruction: ``Intent`` steps holding ``Reference`` noun phrases."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any


@dataclass(frozen=True)
class Relation:
    """A spatial relation on a reference: "the cup *on the tray*" -> Relation("on", <tray>)."""

    kind: str
    reference: Reference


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

    @property
    def indefinite(self) -> bool:
        return self.definite is False

    def describe(self, article: bool = True) -> str:
        """A short phrase for questions: "a blue bottle", "the small cup"."""
        if self.user:
            return "you"
        if self.pronoun:
            return f"'{self.text}'"
        words = [*self.sizes, *self.colors, *self.adjectives, self.noun_word or self.noun or "object"]
        phrase = " ".join(words)
        if self.relation is not None:
            phrase += f" {self.relation.kind.replace('_', ' ')} {self.relation.reference.describe()}"
        if not article:
            return phrase
        if self.definite:
            return f"the {phrase}"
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

    @property
    def is_multi_step(self) -> bool:
        return len(self.steps) > 1

    def to_dict(self) -> dict[str, Any]:
        return {
            "text": self.text,
            "steps": [s.to_dict() for s in self.steps],
            "language_confidence": round(self.language_confidence, 4),
            "unknown_words": list(self.unknown_words),
        }
