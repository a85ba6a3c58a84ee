import pytest

from bt_vla.errors import InstructionError
from bt_vla.parser import Vocabulary, parse


def one(text, rules, **kw):
    parsed = parse(text, rules, **kw)
    assert len(parsed.steps) == 1, parsed
    return parsed, parsed.steps[0]


def test_pick_up_the_red_cup(rules):
    parsed, step = one("pick up the red cup", rules)
    assert step.task == "pick_up" and step.verb == "pick up"
    assert step.target.noun == "cup" and step.target.colors == ("red",) and step.target.definite is True
    assert step.destination is None
    assert parsed.language_confidence == 1.0 and parsed.unknown_words == ()


def test_synonym_noun_keeps_the_word_said(rules):
    _, step = one("grab the mug", rules)
    assert step.task == "pick_up" and step.target.noun == "cup" and step.target.noun_word == "mug"


def test_put_on_destination(rules):
    _, step = one("put the red cup on the tray", rules)
    assert step.task == "place" and step.target.noun == "cup" and step.target.colors == ("red",)
    assert step.destination.noun == "tray" and step.placement == "on"


def test_bring_me(rules):
    _, step = one("bring me the blue bottle", rules)
    assert step.task == "bring" and step.destination.user and step.target.colors == ("blue",)
    _, step = one("bring the bottle to me", rules)
    assert step.destination.user and step.target.noun == "bottle"


def test_polite_fillers_and_sizes(rules):
    parsed, step = one("could you please pick up the small cup", rules)
    assert step.task == "pick_up" and step.target.sizes == ("small",) and parsed.unknown_words == ()


def test_indefinite_article(rules):
    _, step = one("pick up a red cup", rules)
    assert step.target.definite is False


def test_particle_after_object(rules):
    _, step = one("pick the cup up", rules)
    assert step.task == "pick_up" and step.target.noun == "cup"


def test_relation_on_target(rules):
    _, step = one("pick up the cup on the tray", rules)
    assert step.target.relation.kind == "on" and step.target.relation.reference.noun == "tray"


def test_unknown_words_are_reported_and_lower_confidence(rules):
    parsed, step = one("pick up the red zorblax", rules)
    assert parsed.unknown_words == ("zorblax",)
    assert parsed.language_confidence == pytest.approx(1 - rules.thresholds.unknown_word_penalty)
    assert step.target.noun == "zorblax"


def test_unknown_verb_is_not_guessed(rules):
    parsed, step = one("xyzzy the cup", rules)
    assert step.task is None and "xyzzy" in parsed.unknown_words
    assert parsed.language_confidence < 0.5


def test_scene_vocabulary_makes_nouns_known(rules):
    parsed, step = one("pick up the red gizmo", rules, vocabulary=Vocabulary(frozenset({"gizmo"})))
    assert parsed.unknown_words == () and step.target.noun == "gizmo"


def test_multi_step_with_pronoun(rules):
    parsed = parse("pick up the cup and put it on the tray", rules)
    assert [s.task for s in parsed.steps] == ["pick_up", "place"]
    assert parsed.steps[1].target.pronoun and parsed.steps[1].destination.noun == "tray"
    parsed = parse("grab the bottle, then bring it to me", rules)
    assert [s.task for s in parsed.steps] == ["pick_up", "bring"]


def test_empty_instruction_is_an_error(rules):
    with pytest.raises(InstructionError, match="empty"):
        parse("   ", rules)


def test_negation_before_the_verb(rules):
    _, step = one("please don't pick up the red cup", rules)
    assert step.negated and step.task == "pick_up"


def test_joined_objects_share_verb_and_destination(rules):
    parsed = parse("put the red cup and the blue cup on the tray", rules)
    assert [(s.task, s.target.colors, s.destination.noun) for s in parsed.steps] == [
        ("place", ("red",), "tray"),
        ("place", ("blue",), "tray"),
    ]


def test_words_in_any_script_are_reported_not_dropped(rules):
    parsed = parse("pick up the réd cup 🙂 ピック", rules)
    assert parsed.unknown_words == ("🙂", "ピック")
    assert parsed.repairs == (("réd", "red"),)


def test_something_is_indefinite(rules):
    _, step = one("grab something", rules)
    assert step.target.definite is False and step.target.noun == "object"
