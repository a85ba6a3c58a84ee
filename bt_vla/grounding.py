"""Reference -> scene objects: every object is scored against the noun phrase, and the scores decide
whether the reference picks out one object, several (ambiguous), or none.

Scores are in [0, 1] and multiply: the noun sets the base (class > alias > category > generic word),
colour and spatial relations must hold, size words favour the extreme object of its class, and attribute
adjectives favour objects that have them. Perception confidence is kept apart (it is its own part of the
overall confidence) but breaks ties when any fitting object will do.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from bt_vla.intent import Reference, Relation
from bt_vla.rulebase import Lexicon, Thresholds
from bt_vla.scene import Scene, SceneObject
from bt_vla.words import singular

_NEAR_M = 0.25
_ON_TOLERANCE_M = 0.03
_TIE_M = 0.02  # superlatives closer than this cannot be told apart


@dataclass(frozen=True)
class Candidate:
    object_id: str
    score: float
    why: str

    def to_dict(self) -> dict[str, object]:
        return {"id": self.object_id, "score": round(self.score, 4), "why": self.why}


@dataclass(frozen=True)
class Grounding:
    """How a reference fits the scene. ``status`` is unique | ambiguous | none."""

    reference: Reference
    status: str
    chosen: str | None
    candidates: tuple[Candidate, ...]  # every fitting object, best first
    tied: tuple[str, ...]  # the ones the robot cannot choose between (ambiguous only)
    confidence: float
    chosen_all: tuple[str, ...] = ()  # status "multiple": every object the plural reference means
    note: str | None = None  # why nothing fits when it is not the plain "I can't see it"

    @property
    def ids(self) -> tuple[str, ...]:
        return self.chosen_all or ((self.chosen,) if self.chosen else ())

    @property
    def definite(self) -> bool:
        """A definite reference to one object ("the red cup"): what calibrated grounding decides."""
        r = self.reference
        return not (r.indefinite or r.plural or r.ordinal or r.superlative)

    def to_dict(self) -> dict[str, object]:
        return {
            "reference": self.reference.text,
            "definite": self.definite,
            "status": self.status,
            "chosen": list(self.chosen_all) if self.chosen_all else self.chosen,
            "candidates": [c.to_dict() for c in self.candidates],
        }


def conformal_score(candidate: Candidate, objects: dict[str, SceneObject]) -> float:
    """What calibration ranks: how well a candidate fits the words, times how sure perception is of it."""
    obj = objects.get(candidate.object_id)
    return candidate.score * (obj.confidence if obj is not None else 1.0)


class Grounder:
    def __init__(self, lexicon: Lexicon, thresholds: Thresholds):
        self.lex = lexicon
        self.t = thresholds

    def ground(
        self,
        ref: Reference,
        scene: Scene,
        objects: dict[str, SceneObject] | None = None,
        prefer_movable: bool = False,
        recent: tuple[str, ...] = (),
    ) -> Grounding:
        """``prefer_movable`` halves the score of fixed objects, so "pick up something" means an object
        that can be picked, while "pick up the table" still grounds (and is then refused). ``recent`` are
        the objects just talked about: "the other cup" means one of the rest."""
        objects = objects if objects is not None else {o.id: o for o in scene.objects}
        if ref.object_id is not None:  # named by a proposer: trusted only if the world has it
            if ref.object_id in objects:
                named = Candidate(ref.object_id, 1.0, "named by the proposer")
                return Grounding(ref, "unique", ref.object_id, (named,), (), 1.0)
            note = f"I can't see anything called {ref.object_id!r} here."
            return Grounding(ref, "none", None, (), (), 0.0, note=note)
        pool = list(objects.values())
        scored = self.score_all(ref, pool)
        if prefer_movable:
            scored = [
                Candidate(c.object_id, c.score * 0.5, c.why + ", fixed") if objects[c.object_id].fixed else c
                for c in scored
            ]
        for excluded in ref.excluded:
            generic = excluded.noun is None or excluded.noun in self.lex.generic_nouns
            what = replace(excluded, noun=ref.noun, noun_word=ref.noun_word) if generic else excluded
            out = {c.object_id for c in self.score_all(what, pool) if c.score >= self.t.min_score}
            scored = [Candidate(c.object_id, 0.0, f"{c.why}, excluded") if c.object_id in out else c for c in scored]
        if ref.other and recent:
            scored = [
                Candidate(c.object_id, 0.0, f"{c.why}, just used") if c.object_id in recent else c for c in scored
            ]
        fitting = sorted(
            (c for c in scored if c.score >= self.t.min_score),
            key=lambda c: (-c.score, -objects[c.object_id].confidence, c.object_id),
        )
        if not fitting:
            return Grounding(ref, "none", None, tuple(), (), 0.0)
        if ref.superlative:
            return self._extreme(ref, fitting, objects, scene)
        if ref.ordinal:
            return self._nth(ref, fitting, objects)
        if ref.plural:
            return self._many(ref, fitting, objects)
        best = fitting[0]
        runner_up = fitting[1].score if len(fitting) > 1 else 0.0
        if ref.indefinite:
            # any fitting object will do: prefer the best fit, then the most confidently perceived
            return Grounding(ref, "unique", best.object_id, tuple(fitting), (), best.score)
        if self.t.conformal_threshold is not None:
            calibrated = self._conformal(ref, fitting, objects, self.t.conformal_threshold)
            if calibrated is not None:
                return calibrated
        tied = tuple(
            sorted(
                (c.object_id for c in fitting if c.score >= self.t.ambiguity_ratio * best.score),
                key=lambda i: (
                    -objects[i].position[1],
                    objects[i].position[0],
                    i,
                ),  # left to right, front first
            )
        )
        if len(tied) > 1:
            return Grounding(
                ref, "ambiguous", None, tuple(fitting), tied, best.score * (1 - runner_up / best.score / 2)
            )
        margin = 1.0 - 0.5 * (runner_up / best.score) ** 2
        return Grounding(ref, "unique", best.object_id, tuple(fitting), (), best.score * margin)

    def _conformal(
        self, ref: Reference, fitting: list[Candidate], objects: dict[str, SceneObject], threshold: float
    ) -> Grounding | None:
        """The calibrated rule: the prediction set is every candidate whose fit times detection confidence
        clears the threshold. Several members: ask which. One: act on it. None: the calibration cannot
        tell, so the uncalibrated rule decides (None), with its ties and confidence thresholds."""
        members = sorted(
            (c for c in fitting if conformal_score(c, objects) >= threshold),
            key=lambda c: (-objects[c.object_id].position[1], objects[c.object_id].position[0], c.object_id),
        )
        if len(members) > 1:
            return Grounding(ref, "ambiguous", None, tuple(fitting), tuple(c.object_id for c in members), 0.5)
        if not members:
            return None
        return Grounding(ref, "unique", members[0].object_id, tuple(fitting), (), conformal_score(members[0], objects))

    # -- which of several ----------------------------------------------------------------------
    def _extreme(self, ref: Reference, fitting: list[Candidate], objects: dict[str, SceneObject], scene: Scene):
        """The leftmost / rightmost / frontmost / backmost / nearest / farthest of the fitting objects."""
        anchor = self._anchor_point(ref, scene, objects)
        if anchor is None:
            return Grounding(ref, "none", None, tuple(fitting), (), 0.0, note=self._anchor_note(ref))

        def key(c: Candidate) -> float:
            p = np.array(objects[c.object_id].position)
            return {
                "leftmost": -p[1],
                "rightmost": p[1],
                "frontmost": p[0],
                "backmost": -p[0],
                "nearest": float(np.linalg.norm(p - anchor)),
                "farthest": -float(np.linalg.norm(p - anchor)),
            }[ref.superlative or "nearest"]

        if ref.anchor is not None and not (ref.anchor.user or ref.anchor.robot):
            anchor_ids = {
                c.object_id for c in self.score_all(ref.anchor, list(objects.values())) if c.score >= self.t.min_score
            }
            fitting = [c for c in fitting if c.object_id not in anchor_ids] or fitting  # not the sponge itself
        ranked = sorted(fitting, key=key)
        if len(ranked) > 1 and abs(key(ranked[1]) - key(ranked[0])) < _TIE_M:
            tied = tuple(c.object_id for c in ranked if abs(key(c) - key(ranked[0])) < _TIE_M)
            return Grounding(ref, "ambiguous", None, tuple(ranked), tied, ranked[0].score * 0.5)
        margin = min(1.0, abs(key(ranked[1]) - key(ranked[0])) / 0.05) if len(ranked) > 1 else 1.0
        confidence = ranked[0].score * (0.8 + 0.2 * margin)
        return Grounding(ref, "unique", ranked[0].object_id, tuple(ranked), (), confidence)

    def _anchor_point(self, ref: Reference, scene: Scene, objects: dict[str, SceneObject]) -> np.ndarray | None:
        if ref.anchor is None or ref.anchor.robot:
            return np.array(scene.robot_base[:3]) if scene.robot_base else np.zeros(3)
        if ref.anchor.user:
            return np.array(scene.user) if scene.user is not None else None
        found = self.ground(ref.anchor, scene, objects)
        return np.array(objects[found.candidates[0].object_id].position) if found.candidates else None

    def _anchor_note(self, ref: Reference) -> str:
        if ref.anchor is not None and ref.anchor.user:
            return "I don't know where you are: the scene has no user point."
        return f"I can't see {ref.anchor.describe() if ref.anchor else 'what to measure from'}."

    def _nth(self, ref: Reference, fitting: list[Candidate], objects: dict[str, SceneObject]) -> Grounding:
        """ "the second cup (from the left)": count along one side; the last with ordinal -1."""
        side = ref.ordinal_from or "left"
        axis, sign = {"left": (1, -1.0), "right": (1, 1.0), "front": (0, 1.0), "back": (0, -1.0)}[side]
        ranked = sorted(fitting, key=lambda c: (sign * objects[c.object_id].position[axis], c.object_id))
        n = ref.ordinal or 1
        if n > len(ranked):
            noun = ref.noun_word or ref.noun or "object"
            note = f"I can see only {len(ranked)} {noun}{'s' if len(ranked) != 1 else ''}."
            return Grounding(ref, "none", None, tuple(ranked), (), 0.0, note=note)
        chosen = ranked[n - 1] if n > 0 else ranked[-1]
        return Grounding(ref, "unique", chosen.object_id, tuple(ranked), (), chosen.score)

    def _many(self, ref: Reference, fitting: list[Candidate], objects: dict[str, SceneObject]) -> Grounding:
        """Plural references: all that fit, or exactly ``count`` of them."""
        left_to_right = tuple(
            sorted((c.object_id for c in fitting), key=lambda i: (-objects[i].position[1], objects[i].position[0], i))
        )
        noun = ref.noun_word or ref.noun or "object"
        if ref.count is not None and len(fitting) < ref.count:
            note = f"I can see only {len(fitting)} {noun}{'s' if len(fitting) != 1 else ''}, not {ref.count}."
            return Grounding(ref, "none", None, tuple(fitting), (), 0.0, note=note)
        if ref.count is not None and len(fitting) > ref.count:
            if ref.definite:  # "the two cups" / "both cups" with three in view: which two?
                return Grounding(ref, "ambiguous", None, tuple(fitting), left_to_right, fitting[0].score * 0.5)
            best = tuple(c.object_id for c in fitting[: ref.count])
            chosen = tuple(i for i in left_to_right if i in best)
            return Grounding(
                ref, "multiple", None, tuple(fitting), (), min(c.score for c in fitting[: ref.count]), chosen_all=chosen
            )
        return Grounding(
            ref, "multiple", None, tuple(fitting), (), min(c.score for c in fitting), chosen_all=left_to_right
        )

    # -- scoring -------------------------------------------------------------------------------
    def score_all(self, ref: Reference, objects: list[SceneObject]) -> list[Candidate]:
        base = [(obj, *self.noun_score(ref, obj)) for obj in objects]
        candidates: list[Candidate] = []
        for obj, score, why in base:
            if score <= 0:
                continue
            parts = [why]
            for color in ref.colors:
                if obj.color is None:
                    score *= 0.5
                    parts.append(f"colour unknown (wanted {color})")
                elif self.lex.colors.get(obj.color, obj.color) != color:
                    score = 0.0
                    parts.append(f"{obj.color} is not {color}")
                else:
                    parts.append(color)
            for adjective in ref.adjectives:
                if self._has_attribute(obj, adjective):
                    parts.append(adjective)
                else:
                    score *= 0.4
                    parts.append(f"not known to be {adjective}")
            if ref.relation is not None and score > 0:
                holds, detail = self.relation_holds(obj, ref.relation, objects)
                parts.append(detail)
                if not holds:
                    score = 0.0
                elif ref.relation.kind == "near":
                    score *= self._nearness(obj, ref.relation, objects)
            candidates.append(Candidate(obj.id, score, ", ".join(parts)))
        if ref.sizes:
            candidates = self._apply_sizes(ref, candidates, {o.id: o for o in objects})
        return candidates

    def noun_score(self, ref: Reference, obj: SceneObject) -> tuple[float, str]:
        scores = self.t.noun_scores
        if ref.purpose and (ref.noun is None or ref.noun in self.lex.generic_nouns or ref.noun == "object"):
            serves = self.lex.purposes.get(ref.purpose, ())
            words = (obj.cls, *obj.aliases, *obj.categories)
            for rank, word in enumerate(serves):
                if word in words:
                    return scores["category"] * (1.0 - 0.1 * rank), f"serves to {ref.purpose} ({word})"
            return 0.0, f"not for {ref.purpose}ing"
        if ref.noun is None or ref.noun in self.lex.generic_nouns or ref.noun == "object":
            return scores["generic"], "any object"
        word = ref.noun_word or ref.noun
        said = {ref.noun, word}
        canon = lambda w: self.lex.nouns.get((w,), w)  # noqa: E731
        if obj.cls == word:
            return scores["class"], f"is a {obj.cls}"
        if word in obj.aliases:
            return scores["alias"], f"also called {word}"
        if obj.cls in said or canon(obj.cls) in said:
            # a synonym from the lexicon ("mug" for a cup): fits, but less than an object called that
            exact = word == ref.noun
            return (scores["class"] if exact else scores["category"]), f"is a {obj.cls}"
        for alias in obj.aliases:
            if alias in said or canon(alias) in said:
                return scores["category"], f"also called {alias}"
        for category in obj.categories:
            if category in said or canon(category) in said:
                return scores["category"], f"is a kind of {category}"
        return 0.0, "different noun"

    def _has_attribute(self, obj: SceneObject, word: str) -> bool:
        if word in obj.categories or word in obj.nouns:
            return True
        for prefix in self.lex.negative_prefixes:  # "unhealthy": healthy is false
            if word.startswith(prefix) and obj.attributes.get(word[len(prefix) :]) is False:
                return True
        for key, value in obj.attributes.items():
            if str(key).lower() == word and value is True:
                return True
            if isinstance(value, str):
                said = value.lower().split()
                if word in said or word in {singular(w) for w in said}:
                    return True
        return False

    def _apply_sizes(
        self, ref: Reference, candidates: list[Candidate], objects: dict[str, SceneObject]
    ) -> list[Candidate]:
        alive = [c for c in candidates if c.score > 0]
        if len(alive) < 2:
            return candidates
        volumes = {c.object_id: objects[c.object_id].volume for c in alive}
        out = []
        for c in candidates:
            if c.score <= 0:
                out.append(c)
                continue
            score, parts = c.score, [c.why]
            for size in ref.sizes:
                end = next((e for w, (s, e) in self.lex.sizes.items() if s == size), "smallest")
                extreme = min(volumes.values()) if end == "smallest" else max(volumes.values())
                mine = volumes[c.object_id]
                ratio = min(mine, extreme) / max(mine, extreme, 1e-300)
                if ratio > 0.95:  # within 5 % in volume: the same size to the eye
                    parts.append(f"{end} of its kind here")
                else:
                    score *= 0.4 + 0.4 * ratio
                    parts.append(f"not the {end}")
            out.append(Candidate(c.object_id, score, ", ".join(parts)))
        return out

    # -- relations -----------------------------------------------------------------------------
    def _nearness(self, obj: SceneObject, relation: Relation, objects: list[SceneObject]) -> float:
        """1 when touching the anchor, falling to 0 at the 'near' distance: the closest fits best."""
        anchors = [
            c
            for c in self.score_all(relation.reference, [o for o in objects if o.id != obj.id])
            if c.score >= self.t.min_score
        ]
        by_id = {o.id: o for o in objects}
        gaps = [_gap(obj, by_id[a.object_id]) for a in anchors]
        return max(0.05, 1.0 - 0.5 * min(gaps, default=_NEAR_M) / _NEAR_M)

    def relation_holds(self, obj: SceneObject, relation: Relation, objects: list[SceneObject]) -> tuple[bool, str]:
        others = [o for o in objects if o.id != obj.id]
        anchors = [c for c in self.score_all(relation.reference, others) if c.score >= self.t.min_score]
        by_id = {o.id: o for o in others}
        if relation.kind == "between":
            if relation.second is None:
                return False, "between needs two objects"
            seconds = [c for c in self.score_all(relation.second, others) if c.score >= self.t.min_score]
            for a in anchors:
                for b in seconds:
                    if a.object_id != b.object_id and _between(obj, by_id[a.object_id], by_id[b.object_id]):
                        return True, f"between {a.object_id} and {b.object_id}"
            return False, f"not between {relation.reference.describe()} and {relation.second.describe()}"
        support = _support_of(obj, {o.id: o for o in objects}) if relation.kind == "on" else None
        for anchor in sorted(anchors, key=lambda c: -c.score):
            if relation.kind == "on":  # on what directly carries it, not on the table under the tray
                if support is not None and support.id == anchor.object_id:
                    return True, f"on {anchor.object_id}"
                continue
            if _relation(obj, by_id[anchor.object_id], relation.kind):
                return True, f"{relation.kind.replace('_', ' ')} {anchor.object_id}"
        return False, f"not {relation.kind.replace('_', ' ')} {relation.reference.describe()}"


def _relation(a: SceneObject, b: SceneObject, kind: str) -> bool:
    pa, pb = np.array(a.position), np.array(b.position)
    sa, sb = np.array(a.size), np.array(b.size)
    overlap_xy = bool(np.all(np.abs(pa[:2] - pb[:2]) <= (sa[:2] + sb[:2]) / 2))
    if kind == "on":
        return overlap_xy and abs(a.bottom - b.top) <= _ON_TOLERANCE_M
    if kind == "in":
        return bool(np.all(np.abs(pa - pb) <= sb / 2))
    if kind == "under":
        return overlap_xy and a.top <= b.bottom + _ON_TOLERANCE_M
    if kind == "near":
        return _gap(a, b) <= _NEAR_M
    if kind == "left_of":
        return pa[1] > pb[1]
    if kind == "right_of":
        return pa[1] < pb[1]
    if kind == "in_front_of":
        return pa[0] < pb[0]
    if kind == "behind":
        return pa[0] > pb[0]
    return False


def _gap(a: SceneObject, b: SceneObject) -> float:
    """Distance between two boxes (0 when they touch)."""
    delta = np.abs(np.array(a.position) - np.array(b.position)) - (np.array(a.size) + np.array(b.size)) / 2
    return float(np.linalg.norm(np.maximum(delta, 0.0)))


def _between(obj: SceneObject, a: SceneObject, b: SceneObject) -> bool:
    """Is ``obj`` on the way from ``a`` to ``b`` (in the table plane), near the line joining them?"""
    p, pa, pb = (np.array(o.position[:2]) for o in (obj, a, b))
    ab = pb - pa
    length = float(np.linalg.norm(ab))
    if length < 1e-9:
        return False
    t = float(np.dot(p - pa, ab) / length**2)
    off = float(np.linalg.norm(p - (pa + t * ab)))
    return 0.0 < t < 1.0 and off <= max(0.1, 0.25 * length)


def describe_candidates(ids: tuple[str, ...], objects: dict[str, SceneObject]) -> list[str]:
    """Phrases that tell the candidates apart, naming the attribute that differs: colour (by label), then
    size, then what they stand on, then side; coordinates only when nothing else does."""
    objs = [objects[i] for i in ids]
    labels = [o.label() for o in objs]
    if len(set(labels)) == len(labels):
        return [f"the {label}" for label in labels]
    for describe in (_by_attribute, _by_size, _by_support, _by_side):
        phrases = describe(objs, labels, objects)
        if phrases is not None and len(set(phrases)) == len(phrases):
            return phrases
    return [f"the {o.label()} at ({o.position[0]:.2f}, {o.position[1]:.2f})" for o in objs]


def _by_attribute(objs: list[SceneObject], labels: list[str], objects: dict[str, SceneObject]) -> list[str] | None:
    """ "the glass cup or the ceramic cup": a word-valued attribute (material, contents) that differs."""
    keys = sorted({k for o in objs for k, v in o.attributes.items() if isinstance(v, str)})
    for key in keys:
        values = [o.attributes.get(key) for o in objs]
        if all(isinstance(v, str) for v in values) and len(set(values)) == len(values):
            return [f"the {o.color + ' ' if o.color else ''}{v} {o.cls}" for v, o in zip(values, objs, strict=True)]
    return None


def _by_size(objs: list[SceneObject], labels: list[str], objects: dict[str, SceneObject]) -> list[str] | None:
    volumes = [o.volume for o in objs]
    if len(objs) != 2 or min(volumes) > 0.8 * max(volumes):
        return None
    return [
        f"the {'small' if o.volume == min(volumes) else 'big'} {label}" for o, label in zip(objs, labels, strict=True)
    ]


def _by_support(objs: list[SceneObject], labels: list[str], objects: dict[str, SceneObject]) -> list[str] | None:
    supports = [_support_of(o, objects) for o in objs]
    if any(s is None for s in supports):
        return None
    return [f"the {label} on the {s.label() if s else ''}" for label, s in zip(labels, supports, strict=True)]


def surface_under(
    x: float, y: float, below_z: float, objects: dict[str, SceneObject], exclude: str | None = None
) -> SceneObject | None:
    """The highest object whose footprint holds (x, y) and whose top is at or below ``below_z``."""
    under = [
        o
        for o in objects.values()
        if o.id != exclude
        and abs(x - o.position[0]) <= o.size[0] / 2
        and abs(y - o.position[1]) <= o.size[1] / 2
        and o.top <= below_z
    ]
    return max(under, key=lambda o: o.top) if under else None


def _support_of(obj: SceneObject, objects: dict[str, SceneObject]) -> SceneObject | None:
    """What directly carries ``obj`` (its bottom on that object's top), if anything."""
    found = surface_under(obj.position[0], obj.position[1], obj.bottom + _ON_TOLERANCE_M, objects, exclude=obj.id)
    return found if found is not None and obj.bottom - found.top <= _ON_TOLERANCE_M else None


def _by_side(objs: list[SceneObject], labels: list[str], objects: dict[str, SceneObject]) -> list[str] | None:
    ys = [o.position[1] for o in objs]
    xs = [o.position[0] for o in objs]
    spread_y, spread_x = max(ys) - min(ys), max(xs) - min(xs)
    # the axis they spread along; y grows to the robot's left, x away from it
    axis, low, high = (1, "on the right", "on the left") if spread_y >= spread_x else (0, "at the front", "at the back")
    values = [o.position[axis] for o in objs]

    def where(v: float) -> str:
        return high if v == max(values) else low if v == min(values) else "in the middle"

    return [f"the {label} {where(v)}" for label, v in zip(labels, values, strict=True)]


def join_or(phrases: list[str]) -> str:
    if len(phrases) <= 1:
        return "".join(phrases)
    return ", ".join(phrases[:-1]) + " or " + phrases[-1]
