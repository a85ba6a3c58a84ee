"""Instruction text -> ``ParsedInstruction``: tasks, noun-phrase references, and what was not understood.

A small phrase-table parser driven entirely by the lexicon: the rule base, not this code, says which
words mean what. The scene adds its own nouns (classes, aliases, categories) and adjectives (attribute
values), so "pick up the anvil" parses even though no list names anvils.
"""

from __future__ import annotations

import functools
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field, replace

from bt_vla.errors import InstructionError
from bt_vla.intent import Intent, ParsedInstruction, Reference, Relation
from bt_vla.rulebase import Lexicon, RuleBase
from bt_vla.words import WordNormalizer, singular

_TOKEN = re.compile(r"[^\s,.;:!?\"()\[\]{}]+|,")
_SENTENCE_BREAK = re.compile(r"[.;:!?]+(?=\s|$)")
_MAX_INSTRUCTION_CHARS = 2000


@dataclass(frozen=True)
class Vocabulary:
    """Words a scene adds to the lexicon."""

    nouns: frozenset[str] = field(default_factory=frozenset)
    adjectives: frozenset[str] = field(default_factory=frozenset)


def scene_vocabulary(objects: Iterable) -> Vocabulary:
    """Nouns and attribute adjectives of a scene's objects."""
    nouns: set[str] = set()
    adjectives: set[str] = set()
    for obj in objects:
        nouns.update(n.lower() for n in (*obj.nouns, *obj.categories))
        for key, value in obj.attributes.items():
            if isinstance(value, bool):  # "healthy", and its negations "unhealthy", "non-healthy"
                adjectives.update(f"{prefix}{key}".lower() for prefix in ("", "un", "non-", "non"))
            elif isinstance(value, str):
                adjectives.update(value.lower().split())
    adjectives |= {one for word in adjectives if (one := singular(word))}  # "cookies" -> "cookie box"
    return Vocabulary(frozenset(nouns), frozenset(adjectives))


def tokenize(text: str) -> list[str]:
    """Lower-cased words and commas; any other run of non-space characters is a token too, so words the
    lexicon does not know (in any script) are reported rather than silently dropped."""
    text = _SENTENCE_BREAK.sub(" , ", text.lower().replace("\u2019", "'"))
    return [t.strip("'-") or t for t in _TOKEN.findall(text)]


def _match(tokens: Sequence[str], i: int, table: dict[tuple[str, ...], str]) -> tuple[str, int] | None:
    """Longest phrase of ``table`` starting at ``tokens[i]``: (value, length)."""
    for length in range(min(5, len(tokens) - i), 0, -1):
        value = table.get(tuple(tokens[i : i + length]))
        if value is not None:
            return value, length
    return None


class _Parser:
    def __init__(self, rules: RuleBase, vocabulary: Vocabulary | None):
        self.lex: Lexicon = rules.lexicon
        self.rules = rules
        self.nouns: dict[tuple[str, ...], str] = dict(self.lex.nouns)
        vocab = vocabulary or Vocabulary()
        for noun in vocab.nouns:
            key = tuple(noun.split())
            self.nouns.setdefault(key, noun)
        self.adjectives = vocab.adjectives
        self.conjunctions = {c: "and" for c in self.lex.conjunctions}
        self.pronoun_table = self.lex.pronouns
        self.user_table = {(w,): "user" for w in self.lex.user_words}
        self.negations = {phrase: "not" for phrase in self.lex.negations}
        self.spatial = {k: v for k, v in self.lex.prepositions.items() if v != "to"}

    @functools.cached_property
    def normalizer(self) -> WordNormalizer:
        noun_words = {w for phrase in self.nouns for w in phrase}
        known = self.lex.known_words() | noun_words | set(self.adjectives) | {"to", "from", "of", "with"}
        return WordNormalizer(known, {" ".join(p) for p in self.nouns if len(p) == 1})

    # -- steps ---------------------------------------------------------------------------------
    def split_steps(self, tokens: list[str]) -> list[list[str]]:
        """Split at commas and conjunctions that are followed by a verb."""
        steps: list[list[str]] = []
        current: list[str] = []
        i = 0
        while i < len(tokens):
            joint = 1 if tokens[i] == "," else (m[1] if (m := _match(tokens, i, self.conjunctions)) else 0)
            if joint:
                j = i + joint
                while j < len(tokens) and (
                    tokens[j] == "," or tokens[j] in self.lex.fillers or _match(tokens, j, self.conjunctions)
                ):
                    j += (
                        1
                        if tokens[j] == "," or tokens[j] in self.lex.fillers
                        else _match(tokens, j, self.conjunctions)[1]
                    )
                has_verb = any(_match(current, k, self.lex.verbs) for k in range(len(current)))
                k = j
                while k < len(tokens) and (negation := _match(tokens, k, self.negations)):
                    k += negation[1]  # ", don't pick up the banana" is a clause of its own
                if k < len(tokens) and _match(tokens, k, self.lex.verbs) and has_verb:
                    steps.append(current)
                    current = []
                    i = j
                    continue
                if tokens[i] == ",":
                    i += 1
                    continue
            current.append(tokens[i])
            i += 1
        if current:
            steps.append(current)
        return steps

    # -- one step ------------------------------------------------------------------------------
    def step(self, tokens: list[str]) -> list[Intent]:
        """One clause -> its Intent, or one Intent per object when the clause joins several
        ("put the red cup and the blue cup on the tray")."""
        unknown: list[str] = []
        text = " ".join(tokens)
        i = 0
        verb_match = None
        negated = False
        while i < len(tokens):
            verb_match = _match(tokens, i, self.lex.verbs)
            if verb_match:
                break
            negation = _match(tokens, i, self.negations)
            if negation:
                negated = True
                i += negation[1]
                continue
            if not self._is_filler(tokens[i]) and tokens[i] != "to":
                unknown.append(tokens[i])
            i += 1
        if verb_match is None:
            target, np_unknown = self.noun_phrase(tokens, allow_relation=True)
            return [Intent(text, None, None, target, None, tuple(np_unknown), negated=negated)]
        task, length = verb_match
        verb = " ".join(tokens[i : i + length])
        destination: Reference | None = None
        if any(t in self.lex.user_words for t in tokens[i : i + length]):
            destination = Reference(text="me", user=True, definite=True)
        rest = tokens[i + length :]
        if rest and rest[0] in self.lex.user_words:
            destination = Reference(text=rest[0], user=True, definite=True)
            rest = rest[1:]
        for k in range(len(rest) - 1, -1, -1):  # "the red cup, no, the blue cup": the last one counts
            correction = _match(rest, k, self.lex.corrections)
            if correction and k + correction[1] < len(rest):
                said = [t for t in rest[:k] if (t,) in self.nouns and self.nouns[(t,)] != "object"]
                rest = rest[k + correction[1] :]
                if said and "one" in rest:  # "the red cup, I mean the blue one": one = cup
                    rest = [said[-1] if t == "one" else t for t in rest]
                break
        tail = [t for t in rest if t not in self.lex.particles and not self._is_filler(t)]
        bare = [t for t in rest if not self._is_filler(t)]
        if task in ("place", "move") and bare and bare[-1] in self.lex.down_words and destination is None:
            destination = Reference(text="down", below=True, definite=True)  # "put it down"
        if task in ("place", "move") and tail and tail[-1] in self.lex.return_words:
            destination = Reference(text="back", origin=True, definite=True)  # "put it back", not "the back cup"
            rest = rest[: len(rest) - 1 - rest[::-1].index(tail[-1])] + rest[len(rest) - rest[::-1].index(tail[-1]) :]
        rest = [t for t in rest if t not in self.lex.particles]
        keep = self.lex.user_words | self.lex.robot_words
        while rest and self._is_filler(rest[-1]) and rest[-1] not in keep and (rest[-1],) not in self.nouns:
            rest.pop()  # "... please" goes, "the can" stays
        rule = self.rules.tasks.get(task)
        takes_destination = rule is not None and ("destination" in rule.needs or rule.destination_default is not None)
        target_tokens, dest_tokens, placement = rest, None, None
        if takes_destination and not (
            destination is not None and (destination.user or destination.origin or destination.below)
        ):
            for k in range(len(rest)):
                prep = _match(rest, k, self.lex.prepositions)
                sup = _match(rest, k, self.lex.superlatives) or _match(rest, k, self.lex.ordinal_sides)
                if prep and not (sup and sup[1] > prep[1]):
                    target_tokens, dest_tokens, placement = rest[:k], rest[k + prep[1] :], prep[0]
                    break
        more_targets: list[list[str]] = []
        if dest_tokens is not None:
            # "put the red cup on the tray and then the blue cup": objects named after the destination
            dest_tokens, *more_targets = self._split_objects(dest_tokens)
            dest, d_unknown = self.noun_phrase(dest_tokens, allow_relation=True)
            unknown += d_unknown
            if dest is not None:
                destination = dest
        intents = []
        for part in self._split_objects(target_tokens):
            target, t_unknown = self.noun_phrase(part, allow_relation=not takes_destination)
            intents.append(
                Intent(
                    text=text,
                    task=task,
                    verb=verb,
                    target=target,
                    destination=destination,
                    unknown_words=tuple(unknown + t_unknown),
                    placement=placement if destination is not None and not destination.user else None,
                    negated=negated,
                )
            )
            unknown = []  # each word is reported once
        for part in more_targets:
            # "put the apple on the tray and the banana on the bowl": each further object is a clause of
            # its own with the same verb, and the same destination unless it names one
            for sub in self.step(tokens[i : i + length] + part):
                if sub.destination is None:
                    sub = replace(sub, destination=destination, placement=intents[0].placement)
                intents.append(sub)
        return intents

    def _split_objects(self, tokens: list[str], inside_between: bool = True) -> list[list[str]]:
        """'the red cup and the blue cup' -> two noun phrases; a lone noun phrase stays whole, and so does
        'the cup between the bottle and the tray'."""
        if inside_between and "between" in tokens:
            return [tokens]
        if any(_match(tokens, k, self.lex.exclusions) for k in range(1, len(tokens))):
            return [tokens]  # "any cup except the blue one and the red one" is one object
        parts: list[list[str]] = [[]]
        i = 0
        while i < len(tokens):
            joint = 1 if tokens[i] == "," else (m[1] if (m := _match(tokens, i, self.conjunctions)) else 0)
            prep = _match(tokens, i, self.lex.prepositions)
            if joint and prep and prep[1] > joint:
                joint = 0  # "next to" is a relation, not "next" joining two objects
            if joint and parts[-1]:
                parts.append([])
                i += joint
                continue
            parts[-1].append(tokens[i])
            i += 1
        return [p for p in parts if p] or [[]]

    def _is_filler(self, token: str) -> bool:
        return token in self.lex.fillers or token == ","

    # -- noun phrases --------------------------------------------------------------------------
    def noun_phrase(self, tokens: list[str], allow_relation: bool) -> tuple[Reference | None, list[str]]:
        """Tokens of one noun phrase -> Reference. Handles, in this order: exclusions ("except the blue
        one"), relations ("on the tray", "between A and B", "closest to me"), superlatives and sides
        ("the leftmost cup", "the cup on the left"), then the simple phrase (article, quantity, ordinal,
        colours, sizes, adjectives, noun)."""
        tokens = [t for t in tokens if t != ","]
        if not tokens:
            return None, []
        for k in range(len(tokens)):
            exclusion = _match(tokens, k, self.lex.exclusions)
            if exclusion and not (k == 0 and exclusion[1] == len(tokens)):
                head, head_unknown = self.noun_phrase(tokens[:k], allow_relation) if k else (None, [])
                tail = tokens[k + exclusion[1] :]
                parts: list[list[str]] = [[]]
                for tok in tail:  # "an apple or a banana", "the blue one and the red one"
                    if tok in self.lex.alternatives or tok in ("and", ","):
                        parts.append([])
                    else:
                        parts[-1].append(tok)
                if head is None:  # "not the red one": the thing meant is not named at all
                    head = Reference(text=" ".join(tokens), definite=True)
                ex_unknown: list[str] = []
                for part in (p for p in parts if p):
                    excluded, unknown_part = self.noun_phrase(part, allow_relation=True)
                    ex_unknown += unknown_part
                    if excluded is not None:  # "not the blue one, not the white one": both are excluded
                        flat = (replace(excluded, excluded=()), *excluded.excluded)
                        head = replace(head, excluded=(*head.excluded, *flat), text=" ".join(tokens))
                return head, head_unknown + ex_unknown
        superlative: str | None = None
        side: str | None = None
        rest: list[str] = []
        j = 0
        while j < len(tokens):
            sup = _match(tokens, j, self.lex.superlatives)
            side_match = _match(tokens, j, self.lex.ordinal_sides)
            prep = _match(tokens, j, self.spatial) if allow_relation and rest else None
            lengths = {
                "sup": sup[1] if sup else 0,
                "side": side_match[1] if side_match else 0,
                "prep": prep[1] if prep else 0,
            }
            best = max(lengths, key=lambda key: lengths[key])
            if lengths[best] == 0:
                rest.append(tokens[j])
                j += 1
                continue
            if best == "prep":
                head, unknown = self._relation(rest, tokens[j + prep[1] :], prep[0], " ".join(tokens))
                if head is not None and (superlative or side):
                    head = replace(head, superlative=head.superlative or superlative, ordinal_from=side)
                return head, unknown
            if best == "sup":
                superlative = sup[0]
                j += sup[1]
            else:
                side = side_match[0]
                j += side_match[1]
        ref, unknown = self._simple(rest, " ".join(tokens))
        if ref is None and (superlative or side):
            ref = Reference(text=" ".join(tokens), definite=True)  # "the left one" with "one" dropped
        if ref is not None and (superlative or side):
            ref = replace(ref, superlative=superlative, ordinal_from=side)
            if ref.definite is None:
                ref = replace(ref, definite=True)
        return ref, unknown

    def _relation(self, head_tokens: list[str], tail: list[str], kind: str, text: str):
        head, unknown = self._simple(head_tokens, text)
        if head is None:
            return None, unknown
        if kind == "between":
            parts = self._split_objects(tail, inside_between=False)
            first, u1 = self.noun_phrase(parts[0], allow_relation=False)
            second, u2 = self.noun_phrase(parts[1], allow_relation=False) if len(parts) > 1 else (None, [])
            if first is None:
                return head, unknown + u1 + u2
            return replace(head, relation=Relation("between", first, second), text=text), unknown + u1 + u2
        other, other_unknown = self.noun_phrase(tail, allow_relation=True)
        if other is None:
            return head, unknown + other_unknown
        if kind in ("closest_to", "farthest_from"):
            sup = "nearest" if kind == "closest_to" else "farthest"
            return replace(head, superlative=sup, anchor=other, text=text), unknown + other_unknown
        return replace(head, relation=Relation(kind, other), text=text), unknown + other_unknown

    def _simple(self, tokens: list[str], text: str) -> tuple[Reference | None, list[str]]:
        content = [t for t in tokens if not (t in self.lex.fillers and t not in self.lex.user_words)]
        bare = [t for t in tokens if t not in self.lex.definite and t not in self.lex.indefinite]
        if content and tuple(content) in self.pronoun_table:
            return Reference(text=text, pronoun=True, definite=True, plural=content == ["them"]), []
        if len(bare) == 1 and bare[0] in self.lex.robot_words:
            return Reference(text=text, robot=True, definite=True), []
        if len(content) == 1 and content[0] in self.lex.user_words:
            return Reference(text=text, user=True, definite=True), []
        definite: bool | None = None
        colors: list[str] = []
        sizes: list[str] = []
        adjectives: list[str] = []
        nouns: list[tuple[str, str]] = []
        unknown: list[str] = []
        plural = False
        count: int | None = None
        ordinal: int | None = None
        other = False
        one_of = False
        purpose: str | None = None
        j = 0
        while j < len(tokens):
            tok = tokens[j]
            noun = _match(tokens, j, self.nouns)
            quantity = _match(tokens, j, self.lex.quantities) if not nouns else None
            nth = _match(tokens, j, self.lex.ordinals) if not nouns else None
            if quantity and (not noun or quantity[1] >= noun[1]) and quantity[0] == 1:
                one_of = True  # "one of the cups": any single one of them
                j += quantity[1]
                continue
            if quantity and (not noun or quantity[1] >= noun[1]):
                plural, count = True, (quantity[0] if quantity[0] > 0 else None)  # 0 = all
                if any(t in self.lex.definite for t in tokens[j : j + quantity[1]]):
                    definite = True  # "both" names a known pair
                j += quantity[1]
                continue
            if nth and (not noun or nth[1] >= noun[1]):
                ordinal = nth[0]
                definite = True if definite is None else definite
                j += nth[1]
                continue
            if tok.isdigit() and not nouns and 0 < int(tok) < 100:
                plural, count = True, int(tok)
            elif tok in self.lex.others and not nouns:
                other = True
            elif tok in self.lex.definite and not nouns and definite is None:
                definite = True
            elif tok in self.lex.indefinite and not nouns and definite is None:
                definite = False
                if tok == "another":
                    other = True
            elif noun:
                if tok in self.lex.indefinite_nouns and definite is None:
                    definite = False  # "something", "anything": any fitting object will do
                if isinstance(tokens[j + noun[1] - 1], PluralWord):
                    plural = True
                nouns.append((noun[0], " ".join(tokens[j : j + noun[1]])))
                j += noun[1]
                continue
            elif tok in self.lex.colors:
                colors.append(self.lex.colors[tok])
            elif tok in self.lex.sizes:
                sizes.append(self.lex.sizes[tok][0])
            elif tok in self.adjectives:
                adjectives.append(tok)
            elif tok == "to" and j + 1 < len(tokens) and tokens[j + 1] in self.lex.purposes:
                purpose = tokens[j + 1]  # "something to clean the table with": the rest says what for
                break
            elif tok in self.lex.fillers or (tok == "to" and nouns):  # "something to drink"
                pass
            else:
                unknown.append(tok)
            j += 1
        if not (nouns or colors or sizes or adjectives or unknown or count or ordinal or other or plural or purpose):
            return None, []
        if nouns:
            noun, noun_word = nouns[-1]
            generic = self.lex.generic_nouns
            adjectives.extend(word for canonical, word in nouns[:-1] if canonical != "object" and word not in generic)
        elif unknown:
            noun = noun_word = unknown[-1]
        else:
            noun, noun_word = None, None
        if one_of:
            plural, count, definite = False, None, False
        return (
            Reference(
                text=text,
                noun=noun,
                noun_word=noun_word,
                colors=tuple(colors),
                sizes=tuple(sizes),
                adjectives=tuple(adjectives),
                definite=definite,
                plural=plural,
                count=count,
                ordinal=ordinal,
                other=other,
                purpose=purpose,
            ),
            unknown,
        )


class PluralWord(str):
    """A noun token that was said in the plural ("cups" -> "cup"); equal to its singular everywhere."""

    __slots__ = ()


_PARSERS: dict[tuple[int, Vocabulary], _Parser] = {}


def _parser_for(rules: RuleBase, vocabulary: Vocabulary) -> _Parser:
    """The phrase tables depend only on the rule base and the scene's words: build them once per pair."""
    key = (id(rules), vocabulary)
    parser = _PARSERS.get(key)
    if parser is None or parser.rules is not rules:  # an id can be reused after a rule base is freed
        if len(_PARSERS) >= 32:
            _PARSERS.pop(next(iter(_PARSERS)))
        parser = _PARSERS[key] = _Parser(rules, vocabulary)
    return parser


def parse(text: str, rules: RuleBase, vocabulary: Vocabulary | None = None) -> ParsedInstruction:
    """Parse an instruction into steps; never guesses a verb it does not know."""
    if not isinstance(text, str) or not text.strip():
        raise InstructionError("the instruction is empty; say what the robot should do, e.g. 'pick up the red cup'")
    if len(text) > _MAX_INSTRUCTION_CHARS:
        raise InstructionError(f"the instruction is {len(text)} characters long; the limit is {_MAX_INSTRUCTION_CHARS}")
    parser = _parser_for(rules, vocabulary or Vocabulary())
    tokens, plurals, repairs = parser.normalizer.normalize(tokenize(text))
    tokens = [PluralWord(t) if i in plurals else t for i, t in enumerate(tokens)]
    steps = [intent for seg in parser.split_steps(tokens) for intent in parser.step(seg)]
    steps = steps or [Intent(text, None, None, None, None)]
    unknown = tuple(w for s in steps for w in s.unknown_words)
    t = rules.thresholds
    confidence = (1.0 - t.unknown_word_penalty) ** len(unknown) * (1.0 - t.repaired_word_penalty) ** len(repairs)
    if any(s.task is None for s in steps):
        confidence *= 0.5
    return ParsedInstruction(
        text=text,
        steps=tuple(steps),
        language_confidence=confidence,
        unknown_words=unknown,
        repairs=tuple((r.said, r.meant) for r in repairs),
    )
