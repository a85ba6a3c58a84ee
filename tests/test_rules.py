import pytest

from bt_vla.errors import RulesError
from bt_vla.rulebase import load_rules


def test_defaults(rules):
    t = rules.thresholds
    assert (t.high, t.medium, t.low) == (0.9, 0.7, 0.5)
    assert t.level(0.95) == "high" and t.level(0.8) == "medium" and t.level(0.6) == "low" and t.level(0.2) == "very_low"
    lex = rules.lexicon
    for phrase in ["pick up", "grab", "take", "grasp", "lift"]:
        assert lex.verbs[tuple(phrase.split())] == "pick_up"
    for phrase in ["put", "place", "set"]:
        assert lex.verbs[(phrase,)] == "place"
    for phrase in ["bring", "fetch", "hand me"]:
        assert lex.verbs[tuple(phrase.split())] == "bring"
    assert lex.verbs[("move",)] == "move"
    assert lex.colors["crimson"] == "red"
    assert rules.tasks["pick_up"].tree == "pick_up"
    assert rules.safety.payload_kg == 3.0
    assert rules.safety.collision_clearance_m > 0
    assert rules.safety.workspace_min[2] < 0 < rules.safety.workspace_max[2]


def test_override_dir_extends_and_overrides(tmp_path):
    (tmp_path / "lexicon.yaml").write_text("verbs:\n  pick_up: [snatch]\nnouns:\n  gizmo: [widget]\n")
    (tmp_path / "thresholds.yaml").write_text("confidence:\n  low: 0.6\n")
    (tmp_path / "safety.yaml").write_text("limits:\n  payload_kg: 1.0\n")
    rules = load_rules(tmp_path)
    assert rules.lexicon.verbs[("snatch",)] == "pick_up"
    assert ("grab",) not in rules.lexicon.verbs  # a list under a key replaces the default list
    assert rules.lexicon.verbs[("put",)] == "place"  # other keys stay
    assert rules.lexicon.nouns[("widget",)] == "gizmo"
    assert rules.thresholds.low == 0.6 and rules.thresholds.high == 0.9
    assert rules.safety.payload_kg == 1.0
    assert any(str(tmp_path) in s for s in rules.sources)


@pytest.mark.parametrize(
    ("name", "text", "message"),
    [
        ("thresholds.yaml", "confidence:\n  low: 0.95\n", "need 0 <= low <= medium <= high <= 1"),
        ("thresholds.yaml", "confidence:\n  high: lots\n", "thresholds.yaml:2: high: must be a number"),
        ("safety.yaml", "guards: [estop, moon]\n", "unknown guard 'moon'"),
        (
            "tasks.yaml",
            "tasks:\n  dance: {tree: dance, needs: [music]}\n",
            "'music' is not target/destination",
        ),
        ("lexicon.yaml", "verbs: [oops\n", "lexicon.yaml:2: invalid YAML"),
        ("motion.yaml", "execution:\n  tick_s: 0\n", "tick_s: must be > 0"),
        ("extra.yaml", "a: 1\n", "extra.yaml: not a rule file"),
        # values out of range
        ("thresholds.yaml", "language:\n  unknown_word_penalty: 5\n", "unknown_word_penalty: must be >= 0 and <= 1"),
        (
            "thresholds.yaml",
            "confidence:\n  weights: {perception: 0, language: 0, grounding: 0}\n",
            "at least one weight",
        ),
        ("safety.yaml", "limits:\n  payload_kg: -1\n", "safety.yaml:2: payload_kg: must be > 0, got -1"),
        ("safety.yaml", "limits:\n  workspace: {min: [1, 1, 1], max: [0, 0, 0]}\n", "min must be below max"),
        ("motion.yaml", "grasp:\n  approach_m: -0.1\n", "approach_m: must be > 0"),
        ("motion.yaml", "ik:\n  restarts: -5\n", "restarts: must be >= 0"),
        ("lexicon.yaml", "colors: {red: [5]}\n", "red: every entry must be a non-empty string"),
        ("lexicon.yaml", "sizes: {small: null}\n", "lexicon.yaml:1: sizes.small: must be a mapping"),
        ("tasks.yaml", "tasks: {pick_up: {tree: pick_up, needs: null}}\n", "needs: must be a list"),
        ("tasks.yaml", "clarify: {tree: 5}\n", "tasks.yaml:1: tree: must be str"),
    ],
)
def test_bad_override_is_refused_with_file_and_line(tmp_path, name, text, message):
    (tmp_path / name).write_text(text)
    with pytest.raises(RulesError) as err:
        load_rules(tmp_path)
    assert message in str(err.value)


def test_override_dir_must_exist(tmp_path):
    with pytest.raises(RulesError, match="must be a folder"):
        load_rules(tmp_path / "missing")


@pytest.mark.parametrize(
    ("name", "text", "message"),
    [
        (
            "safety.yaml",
            "limits:\n  payload: 0.1\n",
            "safety.yaml:2: limits.payload: unknown key (did you mean 'payload_kg'?)",
        ),
        ("safety.yaml", "limitz: {}\n", "safety.yaml:1: limitz: unknown key (did you mean 'limits'?)"),
        ("lexicon.yaml", "verbz: {pick_up: [snatch]}\n", "verbz: unknown key (did you mean 'verbs'?)"),
        ("tasks.yaml", "tasks: {pick_up: {tre: pick_up}}\n", "tasks.pick_up.tre: unknown key (did you mean 'tree'?)"),
    ],
)
def test_unknown_rule_keys_are_refused(tmp_path, name, text, message):
    (tmp_path / name).write_text(text)
    with pytest.raises(RulesError) as err:
        load_rules(tmp_path)
    assert message in str(err.value)
