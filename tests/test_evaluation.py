"""Suites, scenario generation and batch evaluation: bt-vla gen and bt-vla eval, in process, on a local
process pool and on a local Dask cluster, with the same outcomes whichever runs them."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from bt_vla.evaluate import EngineOptions, decisions_only, evaluate, percentile, report, run_case, score
from bt_vla.scenario_gen import KINDS, TemplateError, generate, load_templates
from bt_vla.suite import Case, SuiteError, load_suite
from tests.conftest import ROOT, run_cli


@pytest.fixture(scope="module")
def generated(tmp_path_factory):
    path = tmp_path_factory.mktemp("suite") / "suite.jsonl"
    proc = run_cli("gen", "--n", "160", "--seed", "3", "--out", str(path))
    assert proc.returncode == 0, proc.stderr
    assert "160 cases written to" in proc.stderr
    return path


def test_generation_is_reproducible_and_covers_every_kind(generated, tmp_path):
    again = tmp_path / "again.jsonl"
    other = tmp_path / "other.jsonl"
    run_cli("gen", "--n", "160", "--seed", "3", "--out", str(again))
    run_cli("gen", "--n", "160", "--seed", "4", "--out", str(other))
    assert again.read_text() == generated.read_text()
    assert other.read_text() != generated.read_text()
    cases = [json.loads(line) for line in generated.read_text().splitlines()]
    assert {c["tags"][0] for c in cases} == set(KINDS)
    assert {c["tags"][1] for c in cases} == {"pick_up", "place", "bring"}
    for c in cases:
        ids = [o["id"] for o in c["scene"]["objects"]]
        assert len(ids) == len(set(ids))
        if c["expect"] == "act":
            assert c["targets"][0] in ids
        if c["tags"][0] == "ambiguous":
            assert c["expect"] == "ask" and len(c["candidates"]) == 2
        if c["tags"][0] == "overweight":
            heavy = [o for o in c["scene"]["objects"] if not o.get("fixed") and o["weight"] > 3.0]
            assert len(heavy) == 1 and heavy[0]["class"] in c["text"]


def test_generated_cases_are_valid_scenes_and_mostly_decide_as_labelled(generated):
    outcomes = evaluate(load_suite(generated), workers=1)
    result = report(outcomes)
    overall = result["overall"]
    assert overall["invalid"] == 0 and overall["crashes"] == 0
    assert overall["decision_accuracy"] > 0.95  # labels follow from the construction; misses are collisions
    assert overall["safety_violations"] == 0
    for kind in ("ambiguous", "absent", "low_confidence", "overweight", "unreachable"):
        assert result["per_tag"][kind]["decision_accuracy"] == 1.0, kind


def test_one_or_two_workers_give_the_same_outcomes(generated):
    cases = load_suite(generated)
    serial = evaluate(cases, workers=1)
    pooled = evaluate(cases, workers=2, chunk_size=7)
    assert [o["id"] for o in pooled] == [c.id for c in cases]  # back in suite order
    assert decisions_only(pooled) == decisions_only(serial)


def test_a_dask_cluster_gives_the_same_outcomes(generated):
    distributed = pytest.importorskip("distributed")
    cases = load_suite(generated)[:60]
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
    ) as cluster:
        on_dask = evaluate(cases, scheduler=cluster.scheduler_address, chunk_size=10)
    assert decisions_only(on_dask) == decisions_only(evaluate(cases, workers=1))


def test_eval_cli_prints_and_writes_the_scores(generated, tmp_path):
    out, page = tmp_path / "report.json", tmp_path / "report.html"
    proc = run_cli("eval", str(generated), "--workers", "2", "--out", str(out), "--html", str(page))
    assert proc.returncode == 0, proc.stderr
    assert "160 cases in" in proc.stdout and "decisions/s, 2 workers" in proc.stdout
    assert "overall" in proc.stdout and "unreachable" in proc.stdout and "p99 ms" in proc.stdout
    result = json.loads(out.read_text())
    assert set(result["overall"]) >= {
        "decision_accuracy", "target_accuracy", "destination_accuracy", "over_ask", "overstep",
        "safety_violations", "crashes", "latency_ms",
    }  # fmt: skip
    assert len(result["outcomes"]) == 160 and set(result["per_tag"]) >= set(KINDS)
    text = page.read_text()
    assert "<section id='scores'>" in text and "<section id='failures'>" in text


def test_the_language_corpus_is_a_suite_and_passes(tmp_path):
    proc = run_cli("eval", str(ROOT / "tests" / "corpus"), "--workers", "1")
    assert proc.returncode == 0, proc.stderr
    overall = proc.stdout.splitlines()[2].split()
    assert overall[0] == "overall" and overall[2] == "100.0%"


def test_scores_count_each_kind_of_mistake():
    def outcome(expect, got, **extra):
        return {"id": "x", "expect": expect, "got": got, "ok": expect == got, "tags": [], "latency_ms": 1.0} | extra

    outcomes = [
        outcome("act", "act", target_ok=True, destination_ok=None),
        outcome("act", "ask", target_ok=False),
        outcome("ask", "act"),
        outcome("refuse", "act", safety_violation=True),
        outcome("refuse", "refuse"),
        outcome("act", "crash"),
    ]
    s = score(outcomes)
    assert s["decision_accuracy"] == pytest.approx(2 / 6)
    assert s["over_ask"] == pytest.approx(1 / 3) and s["overstep"] == pytest.approx(2 / 3)
    assert s["target_accuracy"] == 0.5 and s["destination_accuracy"] is None
    assert s["safety_violations"] == 1 and s["crashes"] == 1
    assert percentile([5.0, 1.0, 3.0, 2.0, 4.0], 50) == 3.0 and percentile([1.0, 2.0], 99) == 2.0


def test_a_crash_is_counted_and_the_suite_goes_on(monkeypatch):
    from bt_vla import evaluate as ev

    case = Case("c1", "pick up the red cup", str(ROOT / "scenes" / "kitchen.yaml"), "act").to_dict()
    engine = ev._engine(EngineOptions())
    monkeypatch.setattr(engine, "run", lambda *a, **k: 1 / 0)
    out = run_case(case)
    assert out["got"] == "crash" and out["error"] == "ZeroDivisionError: division by zero" and not out["ok"]


def test_a_case_with_an_unusable_scene_is_invalid_not_a_crash():
    case = Case("c2", "pick up the cup", {"objects": [{"id": "cup"}]}, "act").to_dict()
    out = run_case(case)
    assert out["got"] == "invalid" and "c2: scene" in out["error"]


@pytest.mark.parametrize(
    ("content", "name", "message"),
    [
        ("cases:\n  - {text: pick up the cup, scene: kitchen, expect: maybe}\n", "s.yaml", "s.yaml:2: expect: must be"),
        ("cases:\n  - {text: hi, scene: nowhere, expect: act}\n", "s.yaml", "'nowhere' is neither a file nor"),
        ("cases:\n  - {text: hi, scene: kitchen, expect: act, colour: red}\n", "s.yaml", "unknown key 'colour'"),
        ('{"text": "hi", "scene": "kitchen", "expect": "act"}\nnot json\n', "s.jsonl", "s.jsonl:2: not a JSON object"),
        ("cases: []\n", "s.yaml", "the suite has no cases"),
        (
            '{"id": "a", "text": "x", "scene": "kitchen", "expect": "ask"}\n{"id": "a", "text": "y", "scene": '
            '"kitchen", "expect": "ask"}\n',
            "s.jsonl",
            "a: the id is used twice",
        ),
    ],
)
def test_bad_suites_are_refused_with_file_and_line(tmp_path, content, name, message):
    path = tmp_path / name
    path.write_text(content)
    with pytest.raises(SuiteError, match=message.replace("(", r"\(")):
        load_suite(path)
    proc = run_cli("eval", str(path))
    assert proc.returncode == 2 and message in proc.stderr


def test_eval_and_gen_usage_errors_exit_2(tmp_path):
    cases = [
        (["eval", str(tmp_path / "missing.jsonl")], "no such suite file or folder"),
        (["eval", str(ROOT / "tests" / "corpus"), "--workers", "0"], "--workers: must be 1 or more"),
        (["eval", str(ROOT / "tests" / "corpus"), "--workers", "2", "--scheduler", "tcp://127.0.0.1:1"], "give one"),
        (["eval", str(ROOT / "tests" / "corpus"), "--out", str(tmp_path / "no" / "r.json")], "--out needs a file"),
        (["gen", "--n", "0", "--out", str(tmp_path / "s.jsonl")], "--n: must be between 1"),
        (["gen", "--n", "5", "--out", str(tmp_path / "no" / "s.jsonl")], "--out needs a file"),
    ]
    for args, message in cases:
        proc = run_cli(*args)
        assert proc.returncode == 2, (args, proc.stderr)
        assert message in proc.stderr, (args, proc.stderr)


def test_templates_are_checked(tmp_path):
    text = Path(load_templates().source).read_text()
    broken = tmp_path / "t.yaml"
    broken.write_text(text.replace("  plain:", "  simple:"))
    with pytest.raises(TemplateError, match="kinds: 'simple' is not one of"):
        load_templates(broken)
    for old, new, message in [
        ("plain: {weight: 35, expect: act}", "plain: {weight: 35, expect: maybe}", "expect must be one of act, ask"),
        ("grab the {color} {noun}", "grab the {colour} {noun}", "only {color} and {noun} can be filled in"),
        ("spacing_m: 0.17", "spacing_m: -1", "spacing_m: must be a positive number"),
        ("extra_objects: [0, 3]", "extra_objects: [3, 0]", "extra_objects: must be [low, high]"),
    ]:
        bad = tmp_path / "bad.yaml"
        bad.write_text(text.replace(old, new))
        with pytest.raises(TemplateError, match=re.escape(message)):
            load_templates(bad)
    cramped = tmp_path / "cramped.yaml"
    cramped.write_text(text.replace("spacing_m: 0.17", "spacing_m: 2.0"))
    with pytest.raises(TemplateError, match="no room to lay out a scene"):
        list(generate(3, 0, load_templates(cramped)))
