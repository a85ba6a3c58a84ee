"""The YAML rule base (lexicon, tasks, thresholds, safety, motion) -> one typed ``RuleBase``.

Defaults live in ``bt_vla/rules/``; ``--rules DIR`` merges files of the same names over them: mappings
merge key by key (so new verbs, nouns or tasks extend the defaults), anything else replaces.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from bt_vla.errors import RulesError
from bt_vla.hazards import Hazard, merge_hazards, parse_hazards
from bt_vla.resources import rules_dir
from bt_vla.yaml_lines import LineDict, load_yaml_with_lines, reading, where

RULE_FILES = ("lexicon", "tasks", "thresholds", "safety", "motion")


def _words(phrase: str) -> tuple[str, ...]:
    return tuple(phrase.lower().split())


@dataclass(frozen=True)
class Lexicon:
    """Phrase tables, keyed by word tuples so multi-word phrases match token runs."""

    verbs: dict[tuple[str, ...], str]
    particles: frozenset[str]
    nouns: dict[tuple[str, ...], str]
    fixed_classes: frozenset[str]
    colors: dict[str, str]
    sizes: dict[str, tuple[str, str]]
    prepositions: dict[tuple[str, ...], str]
    definite: frozenset[str]
    indefinite: frozenset[str]
    fillers: frozenset[str]
    user_words: frozenset[str]
    pronouns: dict[tuple[str, ...], str]
    conjunctions: tuple[tuple[str, ...], ...]
    negations: tuple[tuple[str, ...], ...] = ()
    indefinite_nouns: frozenset[str] = frozenset()
    quantities: dict[tuple[str, ...], int] = field(default_factory=dict)  # 0 = all
    superlatives: dict[tuple[str, ...], str] = field(default_factory=dict)
    ordinals: dict[tuple[str, ...], int] = field(default_factory=dict)
    ordinal_sides: dict[tuple[str, ...], str] = field(default_factory=dict)
    others: frozenset[str] = frozenset()
    exclusions: dict[tuple[str, ...], str] = field(default_factory=dict)
    robot_words: frozenset[str] = frozenset()
    cancel_words: tuple[str, ...] = ()
    purposes: dict[str, tuple[str, ...]] = field(default_factory=dict)
    return_words: frozenset[str] = frozenset()
    alternatives: frozenset[str] = frozenset()
    corrections: dict[tuple[str, ...], str] = field(default_factory=dict)
    down_words: frozenset[str] = frozenset()
    negative_prefixes: tuple[str, ...] = ()

    @property
    def generic_nouns(self) -> frozenset[str]:
        """Nouns that fit anything ("object", "thing", "something")."""
        return frozenset(w[0] for w, n in self.nouns.items() if n == "object" and len(w) == 1)

    def known_words(self) -> set[str]:
        words: set[str] = set()
        for table in (self.verbs, self.nouns, self.prepositions, self.pronouns):
            for phrase in table:
                words.update(phrase)
        for phrase in (*self.conjunctions, *self.negations):
            words.update(phrase)
        for table in (self.quantities, self.superlatives, self.ordinals, self.ordinal_sides, self.exclusions):
            for phrase in table:
                words.update(phrase)
        words.update(
            self.others, self.robot_words, self.indefinite_nouns, self.purposes, self.return_words, self.alternatives
        )
        words.update(self.colors, self.sizes, self.particles, self.definite, self.indefinite)
        words.update(self.fillers, self.user_words)
        return words


@dataclass(frozen=True)
class TaskRule:
    name: str
    tree: str
    needs: tuple[str, ...]
    kind: str = "simple_action"
    destination_default: str | None = None


@dataclass(frozen=True)
class Thresholds:
    high: float
    medium: float
    low: float
    weights: dict[str, float]
    unknown_word_penalty: float
    repaired_word_penalty: float
    ambiguity_ratio: float
    min_score: float
    noun_scores: dict[str, float]
    # set by bt-vla calibrate: a definite reference acts only when exactly one candidate's score times its
    # detection confidence clears it (split conformal prediction); None: the ambiguity_ratio rule
    conformal_threshold: float | None = None

    def level(self, overall: float) -> str:
        if overall >= self.high:
            return "high"
        if overall >= self.medium:
            return "medium"
        if overall >= self.low:
            return "low"
        return "very_low"


@dataclass(frozen=True)
class SafetyLimits:
    payload_kg: float
    workspace_min: tuple[float, float, float]
    workspace_max: tuple[float, float, float]
    collision_clearance_m: float
    arm_clearance_m: float
    gripper_margin_m: float
    velocity_scale: float
    unknown_weight_kg: float
    guards: tuple[str, ...]
    action_timeouts_s: dict[str, float]
    max_object_size_m: float = math.inf  # longest side of an object the gripper may take
    hazards: tuple[Hazard, ...] = ()

    def timeout_for(self, action: str) -> float:
        return self.action_timeouts_s.get(action, self.action_timeouts_s["default"])


@dataclass(frozen=True)
class Motion:
    approach_m: float
    lift_m: float
    finger_depth_m: float
    place_clearance_m: float
    handover_standoff_m: float
    handover_max_reach_m: float
    grasp_families: tuple[str, ...]
    ik_tolerance: float
    ik_max_iterations: int
    ik_restarts: int
    ik_time_budget_ms: float
    ik_seed: int
    ik_warm_start: str  # off | after_seed | first
    collision_check: bool
    collision_resolution_rad: float
    tick_s: float
    max_ticks: int
    watchdog_s: float
    gripper_speed_mps: float


@dataclass(frozen=True)
class RuleBase:
    lexicon: Lexicon
    tasks: dict[str, TaskRule]
    clarify_tree: str
    thresholds: Thresholds
    safety: SafetyLimits
    motion: Motion
    sources: tuple[str, ...] = field(default=())


GUARD_NAMES = ("estop", "workspace", "payload", "target", "obstacles")


_ANY = None  # a mapping whose keys are the user's own names (verbs, nouns, colours, ...)
_SCHEMA: dict[str, Any] = {
    "lexicon": {
        **{
            k: _ANY
            for k in (
                "verbs",
                "nouns",
                "colors",
                "prepositions",
                "quantities",
                "superlatives",
                "ordinals",
                "ordinal_sides",
                "purposes",
            )
        },
        **{
            k: []
            for k in (
                "particles",
                "fixed_classes",
                "fillers",
                "user_words",
                "pronouns",
                "conjunctions",
                "negations",
                "others",
                "exclusions",
                "robot_words",
                "cancel_words",
                "return_words",
                "alternatives",
                "corrections",
                "down_words",
                "negative_prefixes",
            )
        },
        "sizes": {"*": {"words": [], "end": ""}},
        "articles": {"definite": [], "indefinite": [], "indefinite_nouns": []},
    },
    "tasks": {
        "tasks": {"*": {"tree": "", "needs": [], "kind": "", "destination_default": ""}},
        "clarify": {"tree": ""},
    },
    "thresholds": {
        "confidence": {"high": 0, "medium": 0, "low": 0, "weights": {"perception": 0, "language": 0, "grounding": 0}},
        "language": {"unknown_word_penalty": 0, "repaired_word_penalty": 0},
        "grounding": {
            "ambiguity_ratio": 0,
            "min_score": 0,
            "conformal_threshold": 0,
            "noun_scores": {"class": 0, "alias": 0, "category": 0, "generic": 0},
        },
    },
    "safety": {
        "limits": {
            "payload_kg": 0,
            "workspace": {"min": [], "max": []},
            "collision_clearance_m": 0,
            "arm_clearance_m": 0,
            "gripper_margin_m": 0,
            "velocity_scale": 0,
            "unknown_weight_kg": 0,
            "max_object_size_m": 0,
        },
        "guards": [],
        "action_timeouts_s": _ANY,
        "hazards": _ANY,
    },
    "motion": {
        "grasp": {
            k: 0
            for k in (
                "approach_m",
                "lift_m",
                "finger_depth_m",
                "place_clearance_m",
                "handover_standoff_m",
                "handover_max_reach_m",
                "families",
            )
        },
        "ik": {k: 0 for k in ("tolerance", "max_iterations", "restarts", "time_budget_ms", "seed", "warm_start")},
        "collision": {k: 0 for k in ("check", "path_resolution_rad")},
        "execution": {k: 0 for k in ("tick_s", "max_ticks", "gripper_speed_mps", "watchdog_s")},
    },
}


def _check_keys(node: Any, schema: Any, path: str) -> None:
    """Refuse keys the rule base does not read: a misspelt limit must never be silently ignored."""
    if not isinstance(schema, dict) or not isinstance(node, dict):
        return
    if set(schema) == {"*"}:
        for key, value in node.items():
            _check_keys(value, schema["*"], f"{path}.{key}")
        return
    for key, value in node.items():
        if key not in schema:
            import difflib

            close = difflib.get_close_matches(str(key), list(schema), n=1)
            hint = f" (did you mean '{close[0]}'?)" if close else f" (known: {', '.join(schema)})"
            raise RulesError(f"{where(node, key)}: {path + '.' if path else ''}{key}: unknown key{hint}")
        _check_keys(value, schema[key], f"{path + '.' if path else ''}{key}")


def load_rules(override_dir: str | Path | None = None) -> RuleBase:
    """The default rule base, with ``override_dir``'s files merged over it."""
    raw: dict[str, Any] = {}
    sources: list[str] = []
    for name in RULE_FILES:
        path = rules_dir() / f"{name}.yaml"
        raw[name] = _read(path)
        _check_keys(raw[name], _SCHEMA[name], "")
        sources.append(str(path))
    if override_dir is not None:
        directory = Path(override_dir)
        if not directory.is_dir():
            raise RulesError(f"{directory}: --rules must be a folder holding some of {_file_list()}")
        found = sorted(directory.glob("*.y*ml"))
        for path in found:
            if path.stem not in RULE_FILES:
                raise RulesError(f"{path}: not a rule file; expected one of {_file_list()}")
            override = _read(path)
            with reading(str(path)):
                _check_keys(override, _SCHEMA[path.stem], "")
            shipped = raw[path.stem].get("hazards") if path.stem == "safety" else None
            raw[path.stem] = _merge(raw[path.stem], override)
            if shipped is not None and isinstance(override.get("hazards"), list):
                # hazard rules merge by name: an override adds rules or replaces (or disables) one by its
                # name, and never drops the shipped ones by accident
                raw["safety"]["hazards"] = merge_hazards(shipped, override["hazards"])
            sources.append(str(path))
        if not found:
            raise RulesError(f"{directory}: holds no rule files; expected some of {_file_list()}")
    overrides = sources[len(RULE_FILES) :]
    with reading(", ".join(overrides) if overrides else str(rules_dir())):
        return _rule_base(raw, sources)


def _rule_base(raw: dict[str, Any], sources: list[str]) -> RuleBase:
    return RuleBase(
        lexicon=_lexicon(raw["lexicon"]),
        tasks=_tasks(raw["tasks"]),
        clarify_tree=_get(_get(raw["tasks"], "clarify", dict), "tree", str),
        thresholds=_thresholds(raw["thresholds"]),
        safety=_safety(raw["safety"]),
        motion=_motion(raw["motion"]),
        sources=tuple(sources),
    )


def _file_list() -> str:
    return ", ".join(f"{n}.yaml" for n in RULE_FILES)


def _read(path: Path) -> LineDict:
    try:
        data = load_yaml_with_lines(path)
    except ValueError as exc:
        raise RulesError(str(exc)) from exc
    except OSError as exc:
        raise RulesError(f"{path}: cannot read: {exc}") from exc
    if not isinstance(data, LineDict):
        raise RulesError(f"{path}:1: a rule file must be a mapping")
    return data


def _merge(base: Any, over: Any) -> Any:
    if isinstance(base, dict) and isinstance(over, dict):
        merged = LineDict(base)
        merged.line, merged.source = getattr(over, "line", 0), getattr(over, "source", "")
        merged.key_lines = {**getattr(base, "key_lines", {}), **getattr(over, "key_lines", {})}
        for key, value in over.items():
            merged[key] = _merge(base[key], value) if key in base else value
        return merged
    return over


WARM_START_MODES = ("off", "after_seed", "first")


def _choice(node: Any, key: str, choices: tuple[str, ...]) -> str:
    value = _get(node, key, str, "one of " + ", ".join(choices))
    if value not in choices:
        raise RulesError(f"{where(node, key)}: {key}: must be one of {', '.join(choices)}, got {value!r}")
    return str(value)


def _bool(node: Any, key: str) -> bool:
    value = _get(node, key, bool, "true or false")
    return bool(value)


def _get(node: Any, key: str, kind: type | tuple[type, ...], what: str | None = None) -> Any:
    if not isinstance(node, dict) or key not in node:
        raise RulesError(f"{where(node)}: missing '{key}'")
    value = node[key]
    if kind is float:
        if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
            raise RulesError(f"{where(node, key)}: {key}: must be a number")
        return float(value)
    if not isinstance(value, kind) or (kind is int and isinstance(value, bool)):
        raise RulesError(f"{where(node, key)}: {key}: must be {what or getattr(kind, '__name__', kind)}")
    return value


def _phrases(node: dict, key: str) -> list[str]:
    value = _get(node, key, list, "a list of words")
    for item in value:
        if not isinstance(item, str) or not item.strip():
            raise RulesError(f"{where(value, 0)}: {key}: every entry must be a non-empty string")
    return [v.lower() for v in value]


def _table(node: dict, key: str) -> dict[tuple[str, ...], str]:
    table: dict[tuple[str, ...], str] = {}
    mapping = _get(node, key, dict, "a mapping of name -> list of phrases")
    for canonical, phrases in mapping.items():
        if not isinstance(phrases, list) or not all(isinstance(p, str) for p in phrases):
            raise RulesError(f"{where(mapping, canonical)}: {key}.{canonical}: must be a list of phrases")
        for phrase in phrases:
            table[_words(phrase)] = str(canonical)
    return table


def _lexicon(d: dict) -> Lexicon:
    nouns = _table(d, "nouns")
    for noun in _get(d, "nouns", dict):
        nouns.setdefault(_words(str(noun)), str(noun))
    colors: dict[str, str] = {}
    color_table = _get(d, "colors", dict)
    for canonical in color_table:
        for word in _phrases(color_table, canonical) if color_table[canonical] is not None else []:
            colors[word] = str(canonical)
        colors.setdefault(str(canonical), str(canonical))
    sizes: dict[str, tuple[str, str]] = {}
    size_table = _get(d, "sizes", dict)
    for canonical, spec in size_table.items():
        if not isinstance(spec, dict):
            raise RulesError(f"{where(size_table, canonical)}: sizes.{canonical}: must be a mapping with words and end")
        end = _get(spec, "end", str)
        if end not in ("smallest", "largest"):
            raise RulesError(f"{where(spec, 'end')}: sizes.{canonical}.end: must be smallest or largest")
        for word in _phrases(spec, "words"):
            sizes[word] = (str(canonical), end)
    articles = _get(d, "articles", dict)
    pronouns = {_words(p): "it" for p in _phrases(d, "pronouns")}
    return Lexicon(
        verbs=_table(d, "verbs"),
        particles=frozenset(_phrases(d, "particles")),
        nouns=nouns,
        fixed_classes=frozenset(_phrases(d, "fixed_classes")),
        colors=colors,
        sizes=sizes,
        prepositions=_table(d, "prepositions"),
        definite=frozenset(_phrases(articles, "definite")),
        indefinite=frozenset(_phrases(articles, "indefinite")),
        fillers=frozenset(_phrases(d, "fillers")),
        user_words=frozenset(_phrases(d, "user_words")),
        pronouns=pronouns,
        conjunctions=tuple(sorted((_words(c) for c in _phrases(d, "conjunctions")), key=len, reverse=True)),
        negations=tuple(_words(n) for n in _phrases(d, "negations")) if "negations" in d else (),
        quantities={
            k: (0 if v == "all" else _int_key(d, "quantities", v)) for k, v in _optional_table(d, "quantities").items()
        },
        superlatives=_optional_table(d, "superlatives", allowed=SUPERLATIVES),
        ordinals={k: _int_key(d, "ordinals", v) for k, v in _optional_table(d, "ordinals").items()},
        ordinal_sides=_optional_table(d, "ordinal_sides", allowed=("left", "right", "front", "back")),
        others=frozenset(_phrases(d, "others")) if "others" in d else frozenset(),
        exclusions={_words(p): "not" for p in _phrases(d, "exclusions")} if "exclusions" in d else {},
        robot_words=frozenset(_phrases(d, "robot_words")) if "robot_words" in d else frozenset(),
        cancel_words=tuple(_phrases(d, "cancel_words")) if "cancel_words" in d else (),
        purposes={str(k): tuple(_phrases(d["purposes"], k)) for k in d["purposes"]} if "purposes" in d else {},
        return_words=frozenset(_phrases(d, "return_words")) if "return_words" in d else frozenset(),
        alternatives=frozenset(_phrases(d, "alternatives")) if "alternatives" in d else frozenset(),
        corrections={_words(p): "instead" for p in _phrases(d, "corrections")} if "corrections" in d else {},
        down_words=frozenset(_phrases(d, "down_words")) if "down_words" in d else frozenset(),
        negative_prefixes=tuple(_phrases(d, "negative_prefixes")) if "negative_prefixes" in d else (),
        indefinite_nouns=frozenset(_phrases(articles, "indefinite_nouns"))
        if "indefinite_nouns" in articles
        else frozenset(),
    )


SUPERLATIVES = ("leftmost", "rightmost", "frontmost", "backmost", "nearest", "farthest")


def _optional_table(d: dict, key: str, allowed: tuple[str, ...] = ()) -> dict[tuple[str, ...], str]:
    if key not in d:
        return {}
    table = _table(d, key)
    for canonical in d[key]:
        if allowed and str(canonical) not in allowed:
            raise RulesError(f"{where(d[key], canonical)}: {key}.{canonical}: must be one of {', '.join(allowed)}")
    return table


def _int_key(d: dict, key: str, value: str) -> int:
    try:
        return int(value)
    except ValueError:
        raise RulesError(f"{where(d[key])}: {key}: {value!r} must be a whole number") from None


def _tasks(d: dict) -> dict[str, TaskRule]:
    tasks: dict[str, TaskRule] = {}
    for name, spec in _get(d, "tasks", dict).items():
        if not isinstance(spec, dict):
            raise RulesError(f"{where(d['tasks'], name)}: tasks.{name}: must be a mapping with 'tree'")
        unknown = set(spec) - {"tree", "needs", "kind", "destination_default"}
        if unknown:
            key = sorted(unknown)[0]
            raise RulesError(f"{where(spec, key)}: tasks.{name}.{key}: unknown key")
        needs_raw = spec.get("needs", ["target"])
        if not isinstance(needs_raw, list):
            raise RulesError(
                f"{where(spec, 'needs')}: tasks.{name}.needs: must be a list such as [target, destination]"
            )
        needs = tuple(needs_raw)
        for need in needs:
            if need not in ("target", "destination"):
                raise RulesError(f"{where(spec, 'needs')}: tasks.{name}.needs: {need!r} is not target/destination")
        kind = spec.get("kind", "simple_action")
        if kind not in ("simple_action", "complex_task"):
            raise RulesError(f"{where(spec, 'kind')}: tasks.{name}.kind: must be simple_action or complex_task")
        tasks[str(name)] = TaskRule(
            name=str(name),
            tree=_get(spec, "tree", str),
            needs=needs,
            kind=kind,
            destination_default=spec.get("destination_default"),
        )
    return tasks


def _num(
    node: Any, key: str, lo: float | None = None, hi: float | None = None, *, above: bool = False, integer: bool = False
) -> float:
    """A number in [lo, hi] (or (lo, hi] with ``above``), refused with file:line otherwise."""
    value = _get(node, key, int if integer else float)
    if (lo is not None and (value <= lo if above else value < lo)) or (hi is not None and value > hi):
        low = "" if lo is None else f"{'>' if above else '>='} {lo:g}"
        high = "" if hi is None else f"<= {hi:g}"
        raise RulesError(f"{where(node, key)}: {key}: must be {' and '.join(x for x in (low, high) if x)}, got {value}")
    return value


def _thresholds(d: dict) -> Thresholds:
    conf = _get(d, "confidence", dict)
    high, medium, low = (_num(conf, k, 0.0, 1.0) for k in ("high", "medium", "low"))
    if not low <= medium <= high:
        raise RulesError(f"{where(conf)}: confidence: need 0 <= low <= medium <= high <= 1")
    weights_node = _get(conf, "weights", dict)
    weights = {k: _num(weights_node, k, 0.0) for k in ("perception", "language", "grounding")}
    if sum(weights.values()) <= 0:
        raise RulesError(f"{where(weights_node)}: weights: at least one weight must be positive")
    lang = _get(d, "language", dict)
    grounding = _get(d, "grounding", dict)
    noun_scores = _get(grounding, "noun_scores", dict)
    return Thresholds(
        high=high,
        medium=medium,
        low=low,
        weights=weights,
        unknown_word_penalty=_num(lang, "unknown_word_penalty", 0.0, 1.0),
        repaired_word_penalty=_num(lang, "repaired_word_penalty", 0.0, 1.0),
        ambiguity_ratio=_num(grounding, "ambiguity_ratio", 0.0, 1.0, above=True),
        min_score=_num(grounding, "min_score", 0.0, 1.0),
        noun_scores={k: _num(noun_scores, k, 0.0, 1.0) for k in ("class", "alias", "category", "generic")},
        conformal_threshold=(
            _num(grounding, "conformal_threshold", 0.0, 1.0)
            if grounding.get("conformal_threshold") is not None
            else None
        ),
    )


def _vec3(node: dict, key: str) -> tuple[float, float, float]:
    value = _get(node, key, list, "3 numbers")
    if len(value) != 3 or not all(
        isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v) for v in value
    ):
        raise RulesError(f"{where(node, key)}: {key}: must be 3 finite numbers")
    return (float(value[0]), float(value[1]), float(value[2]))


def _safety(d: dict) -> SafetyLimits:
    limits = _get(d, "limits", dict)
    workspace = _get(limits, "workspace", dict)
    ws_min, ws_max = _vec3(workspace, "min"), _vec3(workspace, "max")
    if not all(a < b for a, b in zip(ws_min, ws_max, strict=True)):
        raise RulesError(f"{where(workspace)}: workspace: min must be below max on every axis")
    guards = tuple(_phrases(d, "guards"))
    for guard in guards:
        if guard not in GUARD_NAMES:
            raise RulesError(f"{where(d, 'guards')}: guards: unknown guard {guard!r} (known: {', '.join(GUARD_NAMES)})")
    timeouts_node = _get(d, "action_timeouts_s", dict)
    timeouts = {str(k): _num(timeouts_node, k, 0.0, above=True) for k in timeouts_node}
    if "default" not in timeouts:
        raise RulesError(f"{where(timeouts_node)}: action_timeouts_s: needs a 'default'")
    return SafetyLimits(
        payload_kg=_num(limits, "payload_kg", 0.0, above=True),
        workspace_min=ws_min,
        workspace_max=ws_max,
        collision_clearance_m=_num(limits, "collision_clearance_m", 0.0),
        arm_clearance_m=_num(limits, "arm_clearance_m", 0.0),
        gripper_margin_m=_num(limits, "gripper_margin_m", 0.0),
        velocity_scale=_num(limits, "velocity_scale", 0.0, 1.0, above=True),
        unknown_weight_kg=_num(limits, "unknown_weight_kg", 0.0),
        guards=guards,
        action_timeouts_s=timeouts,
        max_object_size_m=_num(limits, "max_object_size_m", 0.0, above=True)
        if "max_object_size_m" in limits
        else math.inf,
        hazards=parse_hazards(d.get("hazards")),
    )


GRASP_FAMILIES = ("top", "top_rotated", "side")


def _motion(d: dict) -> Motion:
    grasp, ik, execution, collision = (_get(d, k, dict) for k in ("grasp", "ik", "execution", "collision"))
    families = tuple(_phrases(grasp, "families"))
    for family in families:
        if family not in GRASP_FAMILIES:
            raise RulesError(
                f"{where(grasp, 'families')}: families: unknown grasp family {family!r} "
                f"(known: {', '.join(GRASP_FAMILIES)})"
            )
    return Motion(
        approach_m=_num(grasp, "approach_m", 0.0, above=True),
        lift_m=_num(grasp, "lift_m", 0.0, above=True),
        finger_depth_m=_num(grasp, "finger_depth_m", 0.0),
        place_clearance_m=_num(grasp, "place_clearance_m", 0.0),
        handover_standoff_m=_num(grasp, "handover_standoff_m", 0.0),
        handover_max_reach_m=_num(grasp, "handover_max_reach_m", 0.0, above=True),
        grasp_families=families,
        ik_tolerance=_num(ik, "tolerance", 0.0, above=True),
        ik_max_iterations=int(_num(ik, "max_iterations", 1, integer=True)),
        ik_restarts=int(_num(ik, "restarts", 0, integer=True)),
        ik_time_budget_ms=_num(ik, "time_budget_ms", 0.0),
        ik_seed=int(_num(ik, "seed", 0, integer=True)),
        ik_warm_start=_choice(ik, "warm_start", WARM_START_MODES),
        collision_check=_bool(collision, "check"),
        collision_resolution_rad=_num(collision, "path_resolution_rad", 0.0, above=True),
        tick_s=_num(execution, "tick_s", 0.0, above=True),
        max_ticks=int(_num(execution, "max_ticks", 1, integer=True)),
        watchdog_s=_num(execution, "watchdog_s", 0.0, above=True),
        gripper_speed_mps=_num(execution, "gripper_speed_mps", 0.0, above=True),
    )
