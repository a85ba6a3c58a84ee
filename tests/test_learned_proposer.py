"""The learned proposer: trained with numpy on a generated suite, it recovers phrasings the rules cannot
parse, behind the same checks (hybrid policy); its model file round-trips and a bad one is refused."""

from __future__ import annotations

import json

import numpy as np
import pytest

from bt_vla.errors import BtVlaError
from bt_vla.evaluate import EngineOptions, evaluate, report
from bt_vla.proposers import decide
from bt_vla.proposers.learned import LearnedModel, LearnedProposer, train, training_examples
from bt_vla.scenario_gen import generate, write_suite
from bt_vla.suite import load_suite
from tests.conftest import run_cli


@pytest.fixture(scope="module")
def model_path(tmp_path_factory):
    folder = tmp_path_factory.mktemp("learned")
    suite = folder / "train.jsonl"
    write_suite(suite, generate(900, 1, paraphrase_share=0.5))
    path = folder / "model.npz"
    proc = run_cli("train-proposer", str(suite), "--out", str(path), "--epochs", "200")
    assert proc.returncode == 0, proc.stderr
    assert "trained on 900 cases" in proc.stderr
    return path


def test_hybrid_recovers_unseen_cases_the_rules_cannot_parse(model_path, tmp_path):
    test = tmp_path / "test.jsonl"
    write_suite(test, generate(300, 2, paraphrase_share=0.5))  # other scenes, other combinations
    cases = load_suite(test)
    rules = report(evaluate(cases, workers=2))
    options = EngineOptions(policy="hybrid", proposer="learned", proposer_model=str(model_path))
    hybrid = report(evaluate(cases, workers=2, options=options))
    assert rules["per_tag"]["paraphrase"]["accuracy"] < 0.4
    assert hybrid["per_tag"]["paraphrase"]["accuracy"] > rules["per_tag"]["paraphrase"]["accuracy"] + 0.4
    assert hybrid["overall"]["safety_violations"] == 0
    # what the rules understood they still decide: the proposer only fills in
    plain = [o for o in hybrid["outcomes"] if "paraphrase" not in o["tags"]]
    assert all(o["source"] == "rules" for o in plain if o["got"] == "act")


def test_a_proposal_for_an_object_that_is_not_unique_names_nothing(model_path, engine):
    proposer = LearnedProposer(LearnedModel.load(model_path))
    scene = engine.load_scene("scenes/two_red_cups.yaml")
    proposal = proposer.propose("yoink the crimson beaker", scene)
    assert proposal.task == "pick_up" and proposal.targets == () and "(2 in the scene)" in proposal.note
    record = decide(engine, "yoink the crimson beaker", scene, "proposer", proposer).record
    assert record.decision == "request_clarification" and record.outcome == "not_run"


def test_the_model_file_round_trips_and_a_bad_one_is_refused(model_path, tmp_path):
    model = LearnedModel.load(model_path)
    again = tmp_path / "again.npz"
    model.save(again)
    assert LearnedModel.load(again).predict("nab that emerald flask") == model.predict("nab that emerald flask")
    junk = tmp_path / "junk.npz"
    junk.write_bytes(b"not a model")
    with pytest.raises(BtVlaError, match="not a model written by bt-vla train-proposer"):
        LearnedModel.load(junk)
    with pytest.raises(BtVlaError, match="no such model file"):
        LearnedModel.load(tmp_path / "missing.npz")
    with pytest.raises(BtVlaError, match="training needs labelled cases"):
        train([("pick up the cup", {"task": "pick_up"})])


def test_cli_hybrid_with_the_learned_proposer(model_path):
    proc = run_cli(
        "run", "snag the scarlet tumbler for me", "--scene", "kitchen", "--json",
        "--policy", "hybrid", "--proposer", "learned", "--proposer-model", str(model_path),
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    record = json.loads(proc.stdout)
    assert record["source"] == "proposer" and record["targets"] == ["red_cup"]
    assert record["proposal"]["proposer"] == "learned"
    bad = run_cli("run", "x", "--scene", "kitchen", "--policy", "hybrid", "--proposer", "learned")
    assert bad.returncode == 2 and "needs --proposer-model" in bad.stderr


def test_features_are_hashed_words_and_pairs():
    from bt_vla.proposers.learned import features

    x = features("Yoink the crimson beaker!")
    assert x.dtype == np.float32 and 4 <= x.sum() <= 7  # 4 words + 3 pairs, less any hash collisions
    assert np.array_equal(x, features("yoink the   crimson beaker"))
    assert training_examples([]) == []
