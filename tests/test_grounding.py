import pytest

from bt_vla.grounding import Grounder, describe_candidates
from bt_vla.intent import Reference, Relation
from bt_vla.scene import scene_from_dict


def _scene(*objects):
    return scene_from_dict({"objects": list(objects)})


def _o(oid, cls, pos, size=(0.07, 0.07, 0.1), **kw):
    return {"id": oid, "class": cls, "position": list(pos), "size": list(size), "confidence": 0.9, **kw}


@pytest.fixture()
def grounder(rules):
    return Grounder(rules.lexicon, rules.thresholds)


def test_colour_picks_one_and_keeps_scored_candidates(grounder, kitchen):
    g = grounder.ground(Reference("the red cup", noun="cup", colors=("red",), definite=True), kitchen)
    assert g.status == "unique" and g.chosen == "red_cup"
    assert [c.object_id for c in g.candidates] == ["red_cup"]
    assert g.candidates[0].score == 1.0 and g.confidence == 1.0


def test_definite_reference_two_fit_is_ambiguous(grounder, kitchen):
    g = grounder.ground(Reference("the cup", noun="cup", definite=True), kitchen)
    assert g.status == "ambiguous" and g.chosen is None
    assert set(g.tied) == {"red_cup", "blue_cup"}


def test_indefinite_reference_takes_best(grounder, kitchen):
    g = grounder.ground(Reference("a cup", noun="cup", definite=False), kitchen)
    assert g.status == "unique" and g.chosen == "red_cup"  # equal fit: higher perception confidence wins


def test_nothing_fits(grounder, kitchen):
    g = grounder.ground(Reference("the green cup", noun="cup", colors=("green",), definite=True), kitchen)
    assert g.status == "none" and g.candidates == ()


def test_alias_and_category_nouns(grounder, kitchen):
    assert (
        grounder.ground(
            Reference("the red mug", noun="cup", noun_word="mug", colors=("red",), definite=True), kitchen
        ).chosen
        == "red_cup"
    )
    g = grounder.ground(Reference("a drink", noun="drink", definite=False), kitchen)
    assert g.chosen == "water_bottle"
    assert g.candidates[0].score == pytest.approx(0.8)


def test_attribute_adjective(grounder, kitchen):
    g = grounder.ground(Reference("the ceramic cup", noun="cup", adjectives=("ceramic",), definite=True), kitchen)
    assert g.status == "unique" and g.chosen == "red_cup"


def test_size_words_compare_within_class(grounder):
    scene = _scene(_o("big", "cup", (0.4, 0.1, 0.06), size=(0.09, 0.09, 0.12)), _o("small", "cup", (0.4, -0.1, 0.04)))
    assert (
        grounder.ground(Reference("the small cup", noun="cup", sizes=("small",), definite=True), scene).chosen
        == "small"
    )
    assert grounder.ground(Reference("the big cup", noun="cup", sizes=("large",), definite=True), scene).chosen == "big"


def test_relation_on(grounder):
    scene = _scene(
        _o("tray", "tray", (0.5, 0.0, 0.01), size=(0.3, 0.2, 0.02)),
        _o("cup_on_tray", "cup", (0.5, 0.0, 0.07)),
        _o("cup_on_table", "cup", (0.3, 0.3, 0.05)),
    )
    ref = Reference(
        "the cup on the tray",
        noun="cup",
        definite=True,
        relation=Relation("on", Reference("the tray", noun="tray", definite=True)),
    )
    assert grounder.ground(ref, scene).chosen == "cup_on_tray"


def test_candidates_described_by_position_when_labels_match(kitchen):
    scene = _scene(_o("a", "cup", (0.4, 0.2, 0.05), color="red"), _o("b", "cup", (0.4, -0.2, 0.05), color="red"))
    objects = {o.id: o for o in scene.objects}
    assert describe_candidates(("a", "b"), objects) == ["the red cup on the left", "the red cup on the right"]
    kitchen_objects = {o.id: o for o in kitchen.objects}
    assert describe_candidates(("red_cup", "blue_cup"), kitchen_objects) == ["the red cup", "the blue cup"]


def test_candidates_described_by_the_attribute_that_differs():
    scene = _scene(
        _o("a", "cup", (0.4, 0.0, 0.05), color="white", attributes={"material": "glass"}),
        _o("b", "cup", (0.4, 0.02, 0.05), color="white", attributes={"material": "ceramic"}),
    )
    objects = {o.id: o for o in scene.objects}
    assert describe_candidates(("b", "a"), objects) == ["the white ceramic cup", "the white glass cup"]


def test_candidates_described_by_size_and_support():
    scene = _scene(
        _o("tray", "tray", (0.5, 0.3, 0.01), size=(0.3, 0.2, 0.02), color="grey"),
        _o("big", "cup", (0.4, 0.0, 0.06), size=(0.09, 0.09, 0.12), color="red"),
        _o("small", "cup", (0.4, -0.2, 0.04), color="red"),
        _o("on_tray", "cup", (0.5, 0.3, 0.07), color="blue"),
        _o("on_table", "cup", (0.4, -0.3, 0.05), color="blue"),
        _o("table", "table", (0.5, 0.0, -0.02), size=(1.0, 1.2, 0.04), color="brown"),
    )
    objects = {o.id: o for o in scene.objects}
    assert describe_candidates(("big", "small"), objects) == ["the big red cup", "the small red cup"]
    assert describe_candidates(("on_tray", "on_table"), objects) == [
        "the blue cup on the grey tray",
        "the blue cup on the brown table",
    ]


def test_relation_under_and_between(grounder, rules):
    from bt_vla.parser import parse, scene_vocabulary

    scene = _scene(
        _o("shelf", "shelf", (0.5, 0.2, 0.30), size=(0.3, 0.2, 0.02)),
        _o("cup_under", "cup", (0.5, 0.2, 0.05)),
        _o("cup_free", "cup", (0.5, -0.25, 0.05)),
        _o("apple", "apple", (0.3, -0.1, 0.04)),
        _o("bottle", "bottle", (0.7, -0.1, 0.1)),
        _o("cup_between", "cup", (0.5, -0.1, 0.05)),
    )
    vocab = scene_vocabulary(scene.objects)
    for text, expected in [
        ("pick up the cup under the shelf", "cup_under"),
        ("pick up the cup beneath the shelf", "cup_under"),
        ("pick up the cup between the apple and the bottle", "cup_between"),
    ]:
        ref = parse(text, rules, vocab).steps[0].target
        assert grounder.ground(ref, scene).chosen == expected, text
