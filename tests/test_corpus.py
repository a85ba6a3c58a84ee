"""The language corpus must pass in full: every case decides as expected and grounds the expected objects."""

from bt_vla.evaluate import evaluate, report
from bt_vla.suite import Case, load_suite

from .conftest import ROOT

CORPUS = ROOT / "tests" / "corpus"


def test_language_corpus_passes_in_full():
    cases = load_suite(CORPUS)
    assert len(cases) >= 300
    outcomes = evaluate(cases, workers=1)
    failures = [f"{o['id']}: {o.get('why') or o.get('error')}" for o in outcomes if not o["ok"]]
    assert failures == [], "\n".join(failures)
    overall = report(outcomes)["overall"]
    assert overall["over_ask"] == 0.0 and overall["overstep"] == 0.0


def test_the_runner_catches_a_wrong_expectation():
    kitchen = str(ROOT / "scenes" / "kitchen.yaml")
    wrong = [Case("w1", "pick up the red cup", kitchen, "ask", targets=(("blue_cup",),))]
    (outcome,) = evaluate(wrong, workers=1)
    assert not outcome["ok"] and "decided simple_action" in outcome["why"] and "wanted ['blue_cup']" in outcome["why"]
    assert report([outcome])["overall"]["overstep"] == 1.0
