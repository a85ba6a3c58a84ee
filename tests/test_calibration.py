"""Calibrated confidence: split conformal thresholds (bt-vla calibrate) and reliability (eval --calibration)."""

from __future__ import annotations

import json

import pytest
import yaml

from bt_vla.calibration import (
    Point,
    calibrate,
    fit_threshold,
    points,
    prediction_set,
    rates,
    reliability,
    reliability_png,
)
from bt_vla.errors import BtVlaError
from bt_vla.evaluate import evaluate
from bt_vla.scenario_gen import generate
from bt_vla.suite import load_suite
from tests.conftest import SCENES, run_cli


@pytest.fixture(scope="module")
def suite(tmp_path_factory):
    path = tmp_path_factory.mktemp("cal") / "suite.jsonl"
    with path.open("w") as f:
        for case in generate(1600, 21):
            f.write(json.dumps(case) + "\n")
    return path


@pytest.fixture(scope="module")
def labelled(suite):
    cases = load_suite(suite)
    outcomes = evaluate(cases, workers=2)
    return points(cases, outcomes), {o["id"]: o for o in outcomes}


def test_the_threshold_is_the_conformal_quantile():
    pts = [Point(str(i), {"a": 1.0 - i / 100}, frozenset({"a"})) for i in range(1, 20)]  # nonconformity i / 100
    # n = 19, target 0.9: rank ceil(20 * 0.9) = 18, the 18th smallest nonconformity is 0.18
    assert fit_threshold(pts, 0.9) == pytest.approx(0.82)
    with pytest.raises(BtVlaError, match=r"cannot certify 99\.0%"):
        fit_threshold(pts, 0.99)
    assert prediction_set(Point("x", {"a": 0.9, "b": 0.85, "c": 0.2}, frozenset({"a"})), 0.82) == {"a", "b"}
    two = Point("z", {"a": 0.9, "b": 0.9}, frozenset({"a", "b"}))
    r = rates(
        [Point("x", {"a": 0.9}, frozenset({"a"})), Point("y", {"a": 0.5, "b": 0.3}, frozenset({"b"})), two],
        [{"a"}, set(), {"a", "b"}],
    )
    # x: acts right; y: empty set, acts on the best (a), wrong; z: two members, asks
    assert r == {"coverage": 2 / 3, "help_rate": 1 / 3, "exact_set_rate": 2 / 3, "act_correct_rate": 0.5}


@pytest.mark.parametrize("target", [0.9, 0.95])
def test_held_out_coverage_is_within_a_few_points_of_the_target(labelled, target):
    pts, by_id = labelled
    assert len(pts) > 900
    for seed in (0, 1, 2):
        result = calibrate(pts, by_id, target, 0.5, seed)
        assert target - 0.04 <= result.coverage <= target + 0.05, (seed, result)
        assert 0.0 < result.help_rate < 0.5 and result.act_correct_rate > 0.9
        assert result.before["coverage"] > 0.9  # what the uncalibrated rule base did, for comparison


def test_the_overlay_changes_decisions_through_rules(tmp_path, suite):
    out = tmp_path / "calibrated"
    proc = run_cli("calibrate", str(suite), "--target-success", "0.95", "--out", str(out), "--workers", "2")
    assert proc.returncode == 0, proc.stderr
    assert "coverage" in proc.stdout and "help rate" in proc.stdout and "exact set" in proc.stdout
    threshold = yaml.safe_load((out / "thresholds.yaml").read_text())["grounding"]["conformal_threshold"]
    assert 0.5 < threshold < 1.0
    # two red cups, one seen clearly and one barely above noise: the uncalibrated rule asks which (they fit
    # the words equally); calibrated, only the clear one is in the prediction set, so it acts on that one
    scene = yaml.safe_load((SCENES / "two_red_cups.yaml").read_text())
    cups = [o for o in scene["objects"] if o.get("class") == "cup"]
    cups[0]["confidence"], cups[1]["confidence"] = 0.97, round(threshold - 0.25, 3)
    path = tmp_path / "unsure.yaml"
    path.write_text(yaml.safe_dump(scene))
    default = json.loads(run_cli("run", "pick up the red cup", "--scene", str(path), "--json").stdout)
    calibrated = json.loads(
        run_cli("run", "pick up the red cup", "--scene", str(path), "--json", "--rules", str(out)).stdout
    )
    assert default["decision"] == "request_clarification"
    assert calibrated["decision"] == "simple_action" and calibrated["targets"] == [cups[0]["id"]]
    # an empty prediction set leaves the decision to the uncalibrated rule: three containers still ask
    containers = json.loads(
        run_cli("run", "pick up the container", "--scene", "kitchen", "--json", "--rules", str(out)).stdout
    )
    assert containers["decision"] == "request_clarification"
    # and two equally good cups still make a question, now because both are in the prediction set
    both = json.loads(run_cli("run", "pick up the cup", "--scene", "kitchen", "--json", "--rules", str(out)).stdout)
    assert both["decision"] == "request_clarification" and sorted(both["candidates"]) == ["blue_cup", "red_cup"]


def test_calibrate_errors_exit_2(tmp_path, suite):
    cases = [
        (["calibrate", str(suite), "--out", str(tmp_path / "c.yaml")], "--out takes a folder"),
        (["calibrate", str(suite), "--out", str(tmp_path / "c"), "--target-success", "1.5"], "between 0 and 1"),
        (["calibrate", str(suite), "--out", str(tmp_path / "no" / "c")], "--out needs a folder in an existing"),
    ]
    for args, message in cases:
        proc = run_cli(*args)
        assert proc.returncode == 2 and message in proc.stderr, (args, proc.stderr)


def test_reliability_bins_and_expected_calibration_error():
    outcomes = [{"confidence": 0.95, "ok": True, "got": "act"}] * 9 + [{"confidence": 0.95, "ok": False, "got": "act"}]
    outcomes += [{"confidence": 0.55, "ok": True, "got": "act"}] * 2 + [{"confidence": 0.0, "ok": True, "got": "ask"}]
    rel = reliability(outcomes)
    assert rel["cases"] == 12  # the question is left out
    assert [b["cases"] for b in rel["bins"]] == [2, 10]
    # |0.9 - 0.95| * 10/12 + |1.0 - 0.55| * 2/12
    assert rel["ece"] == pytest.approx(0.05 * 10 / 12 + 0.45 * 2 / 12)
    assert reliability_png(rel)[:8] == b"\x89PNG\r\n\x1a\n"


def test_eval_calibration_prints_ece_and_writes_the_plot(tmp_path, suite):
    plot, page = tmp_path / "rel.png", tmp_path / "eval.html"
    proc = run_cli("eval", str(suite), "--workers", "2", "--calibration", "--plot", str(plot), "--html", str(page))
    assert proc.returncode == 0, proc.stderr
    assert "calibration of the stated confidence: ECE" in proc.stdout
    assert plot.read_bytes()[:4] == b"\x89PNG"
    text = page.read_text()
    assert "<section id='calibration'>" in text and "data:image/png;base64," in text
