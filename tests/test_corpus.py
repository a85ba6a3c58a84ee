"""The language corpus must pass in full: every case decides as expected and grounds the expected objects."""

from bt_vla.corpus import load_cases, run_cases, summarize

from .conftest import ROOT

CORPUS = ROOT / "tests" / "corpus"


def test_language_corpus_passes_in_full(engine):
    cases = load_cases(CORPUS)
    assert len(cases) >= 300
    results = run_cases(cases, engine)
    failures = [f"{r.scene}: {r.text!r}: {r.why}" for r in results if not r.ok]
    assert failures == [], "\n".join(failures)
    summary = summarize(results)
    assert summary["over_ask"] == 0.0 and summary["overstep"] == 0.0


def test_the_corpus_runner_catches_a_wrong_expectation(engine):
    wrong = [{"text": "pick up the red cup", "scene": "kitchen", "expect": "ask", "targets": ["blue_cup"]}]
    (result,) = run_cases(wrong, engine)
    assert not result.ok and "decided simple_action" in result.why and "wanted ['blue_cup']" in result.why
    assert summarize([result])["overstep"] == 1.0
