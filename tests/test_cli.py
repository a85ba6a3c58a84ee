"""End to end through the real CLI (``python cli.py`` and the installed ``bt-vla`` script)."""

import json
import re

import pytest

from .conftest import DATA, ROOT, run_cli, run_json


def test_run_summary_acts_on_the_red_cup():
    proc = run_cli("run", "pick up the red cup", "--scene", "scenes/kitchen.yaml")
    assert proc.returncode == 0, proc.stderr
    assert "simple_action" in proc.stdout and "red_cup" in proc.stdout
    assert "✓ reachable" in proc.stdout and "outcome     success" in proc.stdout
    assert proc.stderr == ""


@pytest.mark.parametrize(
    ("instruction", "scene", "code", "decision"),
    [
        ("pick up the red cup", "kitchen", 0, "simple_action"),
        ("pick up the red cup", "two_red_cups", 3, "request_clarification"),
        ("pick up a red cup", "two_red_cups", 0, "simple_action"),
        ("pick up the anvil", "heavy_object", 4, "safety_error"),
        ("pick up the red cup", "out_of_reach", 4, "safety_error"),
        ("put the red cup on the tray", "kitchen", 0, "simple_action"),
        ("pick up the cup and put it on the tray", "kitchen", 3, "request_clarification"),
        ("put the red cup on the tray", "seed_example", 0, "simple_action"),
    ],
)
def test_json_record_and_exit_codes(instruction, scene, code, decision):
    record, proc = run_json("run", instruction, "--scene", f"scenes/{scene}.yaml")
    assert proc.returncode == code, proc.stderr
    assert record["schema"] == "bt_vla.decision/1" and record["decision"] == decision
    assert set(record) >= {
        "instruction",
        "decision",
        "task",
        "targets",
        "destination",
        "candidates",
        "question",
        "confidence",
        "requires_confirmation",
        "plan",
        "safety",
        "final_positions",
        "outcome",
        "reasons",
        "trace",
        "timing_ms",
    }


def test_json_stdout_is_one_document_and_place_moves_the_cup():
    record, proc = run_json("run", "put the red cup on the tray", "--scene", "kitchen")
    json.loads(proc.stdout)  # the whole of stdout parses
    assert proc.stdout.lstrip().startswith("{") and proc.stdout.rstrip().endswith("}")
    assert record["final_positions"]["red_cup"][:2] == pytest.approx([0.60, -0.35], abs=1e-3)


def test_installed_script_is_the_same_program():
    a, _ = run_json("run", "bring me the blue bottle", "--scene", "scenes/kitchen.yaml")
    proc = run_cli("run", "bring me the blue bottle", "--scene", "scenes/kitchen.yaml", "--json", entry="bt-vla")
    assert proc.returncode == 0, proc.stderr
    b = json.loads(proc.stdout)
    for r in (a, b):
        r.pop("timing_ms")
    assert _no_ms(a) == _no_ms(b)


def _no_ms(record):
    return re.sub(r"\d+(\.\d+)? ms", "<ms>", json.dumps(record))


def test_bad_scene_is_exit_2_with_a_message_not_a_traceback(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(
        "objects:\n  - {id: a, class: cup, position: [0, 0, 0], size: [0.1, 0.1, 0.1], confidence: 0.9}\n"
        "  - {id: b, class: cup, position: [0, 0, 0], size: [0.1, 0.1, 0.1], confidence: 0.9}\n"
        "  - {id: c, class: cup, position: [0, 0, 0], size: [0.1, -1, 0.1], confidence: 0.9}\n"
    )
    proc = run_cli("run", "pick up the cup", "--scene", str(bad))
    assert proc.returncode == 2
    assert proc.stderr.strip() == f"bt-vla: error: {bad}: objects[2].size: must be 3 positive numbers"
    assert "Traceback" not in proc.stderr and proc.stdout == ""


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["run", "pick up the cup", "--scene", "nope.yaml"], "nope.yaml: scene file not found"),
        (["run", "pick up the cup", "--scene", "kitchen", "--robot", "r2d2"], "robot 'r2d2' not found"),
        (["run", "", "--scene", "kitchen"], "the instruction is empty"),
        (["run", "pick up the cup", "--scene", "kitchen", "--rules", "nowhere"], "--rules must be a folder"),
        (["run", "pick up the cup"], "the following arguments are required: --scene"),
        ([], "usage: bt-vla"),
    ],
)
def test_bad_input_exit_2(args, message):
    proc = run_cli(*args)
    assert proc.returncode == 2
    assert message in proc.stderr and "Traceback" not in proc.stderr


def test_rules_override_from_the_cli(tmp_path):
    (tmp_path / "safety.yaml").write_text("limits:\n  payload_kg: 0.1\n")
    record, proc = run_json("run", "pick up the red cup", "--scene", "kitchen", "--rules", str(tmp_path))
    assert proc.returncode == 4 and record["decision"] == "safety_error"
    assert "limit 0.1 kg" in record["safety"][-1]["detail"]


def test_trace_flag_prints_the_ticks():
    proc = run_cli("run", "pick up the red cup", "--scene", "kitchen", "--trace")
    assert "trace" in proc.stdout and "pick_up/move_to[grasp]" in proc.stdout


def test_check_accepts_bundled_trees_and_rejects_an_unguarded_action():
    ok = run_cli("check", "trees/")
    assert ok.returncode == 0 and "trees/pick_up.yaml: ok" in ok.stdout
    path = DATA / "unguarded" / "grab_unguarded.yaml"
    bad = run_cli("check", str(path))
    assert bad.returncode == 2
    assert f"{path}:14: action 'close_gripper' has no safety decorator above it" in bad.stdout
    assert "1 tree file(s) checked, 1 with problems" in bad.stderr


def test_show_prints_the_tree():
    proc = run_cli("show", "trees/pick_up.yaml")
    assert proc.returncode == 0
    assert proc.stdout.startswith("pick_up: ")
    for node in ("pick_up_or_hold", "reachable[grasp]", "move_to[pre_grasp]", "hold_position"):
        assert node in proc.stdout


def test_parse_prints_the_intent():
    proc = run_cli("parse", "could you please pick up the small cup")
    assert proc.returncode == 0
    intent = json.loads(proc.stdout)
    step = intent["steps"][0]
    assert step["task"] == "pick_up" and step["target"]["sizes"] == ["small"] and step["target"]["noun"] == "cup"
    proc = run_cli("parse", "pick up the florp")
    assert json.loads(proc.stdout)["unknown_words"] == ["florp"]


def test_nodes_lists_the_registry():
    proc = run_cli("nodes")
    assert proc.returncode == 0 and "move_to  [action]" in proc.stdout and "safety  [decorator]" in proc.stdout


def test_cli_runs_from_another_directory(tmp_path):
    proc = run_cli("run", "pick up the red cup", "--scene", str(ROOT / "scenes" / "kitchen.yaml"), cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr


@pytest.mark.parametrize("name", ["pick_up", "place", "bring", "clarify"])
def test_show_every_bundled_tree(name):
    proc = run_cli("show", name)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith(f"{name}: ") and "hold_position" in proc.stdout


def test_show_marks_the_statuses_of_a_recorded_run(tmp_path):
    record = run_cli("run", "put the red cup on the tray", "--scene", "kitchen", "--json").stdout
    path = tmp_path / "r.json"
    path.write_text(record)
    out = run_cli("show", "pick_up", "--record", str(path))  # pick_up ran as place's subtree
    lines = {line.strip().split(" [")[0].split(" ", 1)[-1]: line for line in out.stdout.splitlines()}
    assert out.returncode == 0 and "statuses from" in out.stdout
    assert lines["lift"].endswith("[✓]") and lines["holding"].endswith("[✕]")  # held_or_pick had to pick
    assert lines["hold_position"].endswith("[-]")  # the fail-safe never ran
    path.write_text("{}")
    bad = run_cli("show", "pick_up", "--record", str(path))
    assert bad.returncode == 2 and "not a decision record with a trace" in bad.stderr


def test_show_draws_svg_and_png_with_one_shape_per_node(tmp_path):
    import xml.etree.ElementTree as ET

    from bt_vla.tree_loader import TreeLibrary

    record = tmp_path / "r.json"
    record.write_text(run_cli("run", "pick up the red cup", "--scene", "kitchen", "--json").stdout)
    svg, png = tmp_path / "t.svg", tmp_path / "t.png"
    out = run_cli("show", "pick_up", "--record", str(record), "--svg", str(svg), "--png", str(png))
    assert out.returncode == 0, out.stderr
    library = TreeLibrary()
    nodes = list(library.build("pick_up", None, {"target": "x"}, check_values=False).iterate())
    groups = [g for g in ET.parse(svg).iter("{http://www.w3.org/2000/svg}g") if g.get("class") == "node"]
    assert len(groups) == len(nodes)
    text = svg.read_text()
    assert "#b7e4c7" in text and "#f4a6a6" in text  # succeeded and failed nodes coloured from the run
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_show_without_graphviz_says_what_to_install(tmp_path):
    import os
    import subprocess
    import sys

    from .conftest import ROOT

    env = {**os.environ, "PATH": str(tmp_path)}  # no dot on this PATH
    out = subprocess.run(
        [sys.executable, str(ROOT / "cli.py"), "show", "pick_up", "--svg", str(tmp_path / "t.svg")],
        capture_output=True,
        text=True,
        env=env,
        timeout=60,
    )
    assert out.returncode == 2 and "graphviz's 'dot' is not installed" in out.stderr


def test_report_is_one_self_contained_page_with_every_section(tmp_path):
    import re

    report = tmp_path / "report.html"
    out = run_cli("run", "put the red cup on the tray", "--scene", "kitchen", "--report", str(report))
    assert out.returncode == 0 and "report written" in out.stderr
    page = report.read_text()
    from bt_vla.report import SECTIONS

    assert "Playback" in SECTIONS
    for section in SECTIONS:
        assert f"<h2>{section}</h2>" in page
    assert "red_cup" in page and "<svg" in page and "FAILED" not in page  # trees drawn, every check passed
    assert not re.search(r"""(src|href)=["']https?:""", page)  # nothing fetched from the network
    hostile = tmp_path / "hostile.html"
    run_cli("run", "pick up the <script>alert(1)</script> cup", "--scene", "kitchen", "--report", str(hostile))
    assert "<script>" not in hostile.read_text() and "&lt;script&gt;" in hostile.read_text()
    bad = run_cli("run", "pick up the red cup", "--scene", "kitchen", "--report", str(tmp_path / "no" / "r.html"))
    assert bad.returncode == 2 and "--report needs a file in an existing folder" in bad.stderr
