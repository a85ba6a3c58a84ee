"""Parsed steps + scene -> grounded task steps, or the one question the robot must ask first.

This is where DESIGN.md's decision semantics live: a definite reference that several objects fit is
ambiguous (ask, naming them); an indefinite one takes the best fit; nothing fitting is a question too;
a task without a needed slot asks for it; an unknown verb is a question, never a guess.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from bt_vla.grounding import Grounder, Grounding, describe_candidates, join_or, surface_under
from bt_vla.intent import Intent, ParsedInstruction, Reference
from bt_vla.memory import Memory
from bt_vla.rulebase import RuleBase
from bt_vla.scene import Scene, SceneObject


@dataclass
class GroundedStep:
    task: str
    tree: str
    params: dict[str, str]
    target: str
    destination: str | None


@dataclass
class Resolution:
    steps: list[GroundedStep] = field(default_factory=list)
    question: str | None = None
    candidates: list[str] = field(default_factory=list)
    groundings: list[Grounding] = field(default_factory=list)
    reasons: list[str] = field(default_factory=list)
    noun: str | None = None  # the noun the last step was about, as said ("fruit"), for "the red one"


_A_BEFORE_VOWEL = ("use", "uni", "one", "eu", "uk")  # "a user", "a unicorn", "a one-litre jug"
_AN_BEFORE_CONSONANT = ("hour", "honest", "heir")


def _article(phrase: str) -> str:
    low = phrase.lower()
    vowel = low[:1] in "aeiou" and not low.startswith(_A_BEFORE_VOWEL)
    return f"{'an' if vowel or low.startswith(_AN_BEFORE_CONSONANT) else 'a'} {phrase}"


def _what_i_see(objects: dict[str, SceneObject]) -> str:
    labels = [_article(o.label()) for o in objects.values() if not o.fixed] or [
        _article(o.label()) for o in objects.values()
    ]
    if len(labels) > 1:
        return f"I can see {', '.join(labels[:-1])} and {labels[-1]}."
    return f"I can see {labels[0]}." if labels else "I can't see anything."


def _verbs(rules: RuleBase) -> str:
    names = [t.replace("_", " ") for t in rules.tasks]
    return ", ".join(names[:-1]) + " or " + names[-1] if len(names) > 1 else "".join(names)


class Resolver:
    def __init__(self, rules: RuleBase):
        self.rules = rules
        self.grounder = Grounder(rules.lexicon, rules.thresholds)

    def resolve(
        self,
        parsed: ParsedInstruction,
        scene: Scene,
        objects: dict[str, SceneObject],
        memory: Memory | None = None,
    ) -> Resolution:
        res = Resolution()
        self.memory = memory or Memory()
        previous: tuple[str, ...] = self.memory.recent  # the objects just talked about ("it", "the other")
        self._noun = self.memory.last_noun  # the noun "one" stands for ("the red one")
        self.mentioned: list[str] = list(self.memory.recent)  # in the order they were named
        self._unknown: list[str] = []
        for intent in parsed.steps:
            if intent.task is None and intent.target is not None and self.memory.last_task and not intent.unknown_words:
                # "now the other one": the same task again, for another object
                last = self.rules.tasks.get(self.memory.last_task)
                verb = self.memory.last_task.replace("_", " ")
                destination = None
                if last is not None and self.memory.last_destination and "destination" in last.needs:
                    destination = Reference(text="there", definite=True)
                intent = replace(intent, task=self.memory.last_task, verb=verb, destination=destination)
                res.reasons.append(f"no verb: doing '{verb}' again, as last time")
            if intent.negated and res.steps and intent.target is not None:
                # "pick up the apple, don't pick up the banana": a constraint, not a step
                forbidden = self._ground(intent.target, scene, objects, previous, res, "target", None)
                if forbidden is None:
                    return res
                if set(forbidden) & {s.target for s in res.steps}:
                    self._ask(
                        res,
                        "You asked me both to do that and not to. Which is it?",
                        f"'{intent.text}' contradicts an earlier step",
                        tuple(forbidden),
                    )
                    return res
                res.reasons.append(f"not doing '{intent.text}', as you asked")
                continue
            self._unknown = list(dict.fromkeys(intent.unknown_words))
            steps = self._step(intent, scene, objects, previous, res)
            if steps is None:
                return res
            res.steps.extend(steps)
            previous = tuple(s.target for s in steps)
            self.mentioned.extend(p for p in previous if p not in self.mentioned)
            said = intent.target.noun if intent.target is not None else None
            generic = said is None or said in self.rules.lexicon.generic_nouns or said == "object"
            self._noun = objects[previous[-1]].cls if generic else said  # "the fruit ... the red one"
            res.noun = self._noun
        return res

    def _ask(self, res: Resolution, question: str, reason: str, candidates: tuple[str, ...] = ()) -> None:
        res.question = question
        res.candidates = list(candidates)
        res.reasons.append(reason)

    def _step(
        self,
        intent: Intent,
        scene: Scene,
        objects: dict[str, SceneObject],
        previous: tuple[str, ...],
        res: Resolution,
    ) -> list[GroundedStep] | None:
        rules = self.rules
        if intent.task is None:
            if intent.unknown_words:
                word = intent.unknown_words[0]
                self._ask(
                    res,
                    f"I don't know how to '{word}'. I can {_verbs(rules)} things: what should I do?",
                    f"no known verb in '{intent.text}' (unknown: {', '.join(intent.unknown_words)})",
                )
            else:
                self._ask(res, f"What should I do? I can {_verbs(rules)} things.", f"no verb in '{intent.text}'")
            return None
        task = intent.task
        verb = intent.verb or task.replace("_", " ")
        if intent.negated:
            what = f" {intent.target.describe()}" if intent.target is not None else ""
            self._ask(
                res,
                f"You asked me not to {verb}{what}, so I won't. What should I do instead?",
                f"'{intent.text}' is negated: a negated instruction is never acted on",
            )
            return None
        destination_ref = intent.destination
        # "bring the cup to the tray" is a place; "put the cup to me" is a bring
        if task == "bring" and destination_ref is not None and not destination_ref.user:
            task = "place" if "place" in rules.tasks else task
        elif destination_ref is not None and destination_ref.user and "bring" in rules.tasks:
            task = "bring"
        rule = rules.tasks.get(task)
        if rule is None:
            self._ask(
                res,
                f"I know the word '{verb}' but have no behaviour for it yet. I can {_verbs(rules)} things.",
                f"task '{task}' has no entry in tasks.yaml",
            )
            return None
        if intent.target is None:
            self._ask(res, f"What should I {verb}?", f"'{intent.text}' names no object")
            return None
        targets = self._ground(intent.target, scene, objects, previous, res, role="target", exclude=None)
        if targets is None:
            return None
        target = targets[0]
        params = {"target": target}
        destination: str | None = None
        if "destination" in rule.needs or rule.destination_default is not None:
            if destination_ref is None and rule.destination_default == "user":
                destination_ref = Reference(text="me", user=True, definite=True)
            if destination_ref is None:
                label = objects[target].label()
                self._ask(res, f"Where should I put the {label}?", f"'{intent.text}' names no destination")
                return None
            if destination_ref.below:
                here = objects[target].position
                support = surface_under(here[0], here[1], objects[target].bottom + 1e-6, objects, exclude=target)
                if support is None:
                    self._ask(
                        res, f"Where should I put the {objects[target].label()}?", "nothing under it to put it down on"
                    )
                    return None
                destination = support.id
                params.update(destination=support.id, placement="on", spot=f"{here[0]:.4f},{here[1]:.4f}")
                res.reasons.append(f"'down' -> on {support.id}, under where {target} is")
            elif destination_ref.origin:
                origin = self.memory.origins.get(target)
                if origin is None and target in {s.target for s in res.steps}:
                    origin = objects[target].position  # moved by an earlier step of this same instruction
                if origin is None:
                    self._ask(
                        res,
                        f"The {objects[target].label()} is where it was: where should I put it?",
                        f"{target} has not been moved in this conversation",
                    )
                    return None
                bottom = origin[2] - objects[target].size[2] / 2
                support = surface_under(origin[0], origin[1], bottom + 0.03, objects, exclude=target)
                if support is None:
                    self._ask(
                        res,
                        f"I don't know what the {objects[target].label()} stood on. Where should I put it?",
                        f"nothing under {target}'s first position",
                    )
                    return None
                destination = support.id
                params.update(destination=support.id, placement="on", spot=f"{origin[0]:.4f},{origin[1]:.4f}")
                res.reasons.append(
                    f"'back' -> on {support.id} at {origin[0]:.3f}, {origin[1]:.3f}, where {target} stood"
                )
            elif destination_ref.user:
                if scene.user is None:
                    self._ask(
                        res,
                        "Where are you? The scene has no user point to bring things to.",
                        "the scene has no 'user' point",
                    )
                    return None
                destination = "user"
            else:
                placement = intent.placement or "on"
                if placement not in ("on", "in", "to"):
                    self._ask(
                        res,
                        f"I can put things on or in something, not {placement.replace('_', ' ')} it. "
                        f"Where should I put the {objects[target].label()}?",
                        f"placement '{placement}' is not supported",
                    )
                    return None
                found = self._ground(destination_ref, scene, objects, previous, res, "destination", target)
                if found is None:
                    return None
                if len(found) > 1:
                    phrases = describe_candidates(found, objects)
                    self._ask(
                        res, f"Where exactly: {join_or(phrases)}?", "the destination names several objects", found
                    )
                    return None
                destination = found[0]
                if "destination" in rule.needs:
                    params["destination"] = destination
                    params["placement"] = "in" if placement == "in" else "on"
        steps = []
        for one in targets:
            if one == destination:
                self._ask(
                    res,
                    f"I can't put the {objects[one].label()} on itself. Where should it go?",
                    f"{one} is both the object and its destination",
                )
                return None
            steps.append(GroundedStep(task, rule.tree, {**params, "target": one}, one, destination))
        return steps

    def _ground(
        self,
        ref: Reference,
        scene: Scene,
        objects: dict[str, SceneObject],
        previous: tuple[str, ...],
        res: Resolution,
        role: str,
        exclude: str | None,
    ) -> tuple[str, ...] | None:
        """The object ids ``ref`` means (one, or several for a plural), or None after asking."""
        if ref.text in self.memory.overrides:  # the person answered which one they meant
            chosen = self.memory.overrides[ref.text]
            res.reasons.append(f"'{ref.text}' -> {chosen} (your answer)")
            return (chosen,)
        if ref.text == "there" and role == "destination" and self.memory.last_destination:
            return (self.memory.last_destination,)
        generic = ref.noun is None or ref.noun in self.rules.lexicon.generic_nouns
        named = ref.pronoun or ref.user or ref.robot
        if generic and ref.ordinal and not named and ref.noun_word in (None, "one") and role == "target":
            # "the first one" counts what was named, not positions on the table
            n = ref.ordinal
            if self.mentioned and (1 <= n <= len(self.mentioned) or n == -1):
                chosen = self.mentioned[n - 1] if n > 0 else self.mentioned[-1]
                res.reasons.append(f"'{ref.text}' -> {chosen} (named {'last' if n == -1 else f'#{n}'})")
                return (chosen,)
            self._ask(
                res,
                f"The {replace(ref, definite=False).describe(article=False)} of what?",
                f"'{ref.text}' has nothing to count",
                (),
            )
            return None
        if generic and not named and ref.noun_word in (None, "one") and self._noun:
            ref = replace(ref, noun=self._noun, noun_word=self._noun)  # "the red one"
        if ref.pronoun:
            if not previous:
                self._ask(res, f"What do you mean by '{ref.text}'?", f"'{ref.text}' refers to nothing said before")
                return None
            meant = previous if ref.plural else previous[-1:]
            gone = [i for i in meant if i not in objects]
            if gone:
                self._ask(
                    res,
                    f"I gave you {' and '.join(gone)}: please put it where I can see it first.",
                    f"{', '.join(gone)} was handed over and is not in the scene any more",
                )
                return None
            return meant
        if ref.user:
            self._ask(res, "I can't do that to you. Which object do you mean?", "the target refers to the user")
            return None
        pool = {k: v for k, v in objects.items() if k != exclude}
        grounding = self.grounder.ground(ref, scene, pool, prefer_movable=role == "target", recent=previous)
        res.groundings.append(grounding)
        if grounding.status == "none" and exclude is not None and role == "destination":
            alone = self.grounder.ground(ref, scene, {exclude: objects[exclude]})
            if alone.status == "unique":  # "put the red cup on the red cup"
                self._ask(
                    res,
                    f"I can't put the {objects[exclude].label()} on itself. Where should it go?",
                    f"the destination '{ref.text}' is the object itself",
                )
                return None
        if grounding.status == "none":
            wanted = replace(ref, definite=False).describe()
            question = grounding.note or f"I can't see {wanted}."
            self._ask(res, f"{question} {_what_i_see(objects)}", f"nothing in the scene fits '{ref.text}' ({role})")
            return None
        if grounding.status == "ambiguous":
            noun = ref.noun_word if ref.noun_word and ref.noun not in self.rules.lexicon.generic_nouns else "one"
            if ref.plural and ref.count:
                noun = f"{ref.count} {noun}s"
            phrases = describe_candidates(grounding.tied, objects)
            self._ask(
                res,
                f"Which {noun}: {join_or(phrases)}?",
                f"'{ref.text}' fits {len(grounding.tied)} objects equally well: {', '.join(grounding.tied)}",
                grounding.tied,
            )
            return None
        ids = grounding.ids
        not_understood = [w for w in self._unknown if w in ref.text.split()]
        if not_understood:  # "an unhealthy snack": a word that may change which object is meant
            options = describe_candidates(ids, objects)
            words = ", ".join(f"'{w}'" for w in not_understood)
            self._ask(
                res,
                f"I don't know the {'words' if len(not_understood) > 1 else 'word'} {words}. "
                f"Do you mean {join_or(options)}?",
                f"{words} in '{ref.text}' is not in the rule base",
                tuple(ids),
            )
            return None
        how = "best of several fitting" if ref.indefinite and len(grounding.candidates) > 1 else "the one fitting"
        if ref.superlative or ref.ordinal:
            how = f"the {replace(ref, definite=False).describe(article=False)}"
        if len(ids) > 1:
            how = f"all {len(ids)} fitting" if ref.count is None else f"{len(ids)} of the fitting"
        res.reasons.append(f"'{ref.text}' -> {', '.join(ids)} ({how}, score {grounding.candidates[0].score:.2f})")
        return ids
