"""Issue 5: bad input never crashes. 1,000 fuzzed inputs in-process, and the worst cases through the
real CLI: exit 2, a message naming the file and the field, no traceback, bounded time."""

from __future__ import annotations

import time

import pytest

from bt_vla.errors import InstructionError, SceneError, TreeLoadError
from bt_vla.fuzz import run_fuzz
from bt_vla.scene import load_scene, scene_from_dict

from .conftest import SCENES, run_cli


def test_a_thousand_fuzzed_inputs_load_or_are_refused_cleanly():
    cases, findings, _ = run_fuzz(1000, seed=11)
    assert cases == 1000 and not findings, findings[:5]


BOMB = "\n".join(
    ['a: &a ["x","x","x","x","x","x","x","x","x","x"]']
    + [f"{chr(97 + n)}: &{chr(97 + n)} [{', '.join(['*' + chr(96 + n)] * 10)}]" for n in range(1, 9)]
)


@pytest.mark.parametrize(
    ("content", "message"),
    [
        (BOMB.encode(), "expands to over 1,000,000 values through anchors and aliases"),
        (("objects: " + "[" * 5000 + "]" * 5000).encode(), "invalid YAML"),
        (b"objects:\n  - id: \xff\xfe cup\n", "not UTF-8 text"),
        (b"objects: [unclosed", "invalid YAML"),
    ],
)
def test_hostile_scene_files_exit_2_quickly(tmp_path, content, message):
    path = tmp_path / "scene.yaml"
    path.write_bytes(content)
    start = time.perf_counter()
    out = run_cli("run", "pick up the cup", "--scene", str(path))
    assert out.returncode == 2 and message in out.stderr and str(path) in out.stderr
    assert "Traceback" not in out.stderr and time.perf_counter() - start < 30


def test_huge_scenes_and_instructions_are_refused_within_bounds():
    obj = {"class": "cup", "position": [0.4, 0, 0.05], "size": [0.05, 0.05, 0.1], "confidence": 0.9}
    start = time.perf_counter()
    with pytest.raises(SceneError, match=r"objects: 100,000 objects; a scene may hold at most 5,000"):
        scene_from_dict({"objects": [{**obj, "id": f"c{i}"} for i in range(100_000)]}, source="big.yaml")
    assert time.perf_counter() - start < 5
    from bt_vla.parser import parse
    from bt_vla.rulebase import load_rules

    with pytest.raises(InstructionError, match="characters long; the limit is"):
        parse("pick up the cup " * 700_000, load_rules())  # about 11 MB


def test_a_huge_instruction_through_chat_gets_an_answer_not_a_crash():
    out = run_cli("chat", "--scene", "kitchen", input="pick up the cup " * 70_000 + "\n")
    assert out.returncode == 0 and "limit" in out.stdout and "Traceback" not in out.stderr


def test_nan_duplicates_and_a_path_in_a_subtree_are_refused(tmp_path):
    text = (SCENES / "kitchen.yaml").read_text()
    bad = tmp_path / "nan.yaml"
    bad.write_text(text.replace("position: [0.45, 0.10, 0.05]", "position: [.nan, 0.10, 0.05]", 1))
    with pytest.raises(SceneError, match=r"objects\[1\]\.position: must be 3 finite numbers"):
        load_scene(bad)
    dup = tmp_path / "dup.yaml"
    dup.write_text(text.replace("id: blue_cup", "id: red_cup"))
    with pytest.raises(SceneError, match="duplicate id 'red_cup'"):
        load_scene(dup)
    from bt_vla.tree_loader import load_tree_spec

    tree = tmp_path / "escape.yaml"
    tree.write_text(
        "name: escape\ndoc: d\nparams: {}\nroot:\n  fallback:\n    memory: true\n    children:\n"
        "      - subtree: {tree: ../../etc/passwd}\n      - safety: {child: {hold_position: {}}}\n"
    )
    with pytest.raises(TreeLoadError, match=r"escape\.yaml:8: subtree tree '../../etc/passwd' must be a tree name"):
        load_tree_spec(tree)


def test_a_robot_config_truncated_mid_file_names_itself(tmp_path):
    from bt_vla.errors import RobotConfigError
    from bt_vla.robot import load_robot_config

    from .conftest import ROOT

    path = tmp_path / "cut.yaml"
    path.write_text((ROOT / "robots" / "panda.yaml").read_text()[:199])
    with pytest.raises(RobotConfigError, match=str(path)):
        load_robot_config(path)


def test_log_paths_that_cannot_take_a_record_are_refused_before_the_run(tmp_path):
    for target, message in (("/dev/full", "needs a regular file"), ("", "needs a file in an existing folder")):
        out = run_cli("run", "pick up the red cup", "--scene", "kitchen", "--log", target)
        assert out.returncode == 2 and message in out.stderr


def test_a_tree_symlinked_from_outside_the_tree_folder_is_refused(tmp_path):
    from .conftest import TREES

    outside = tmp_path / "outside"
    outside.mkdir()
    (outside / "pick_up.yaml").write_text((TREES / "pick_up.yaml").read_text())
    trees = tmp_path / "trees"
    trees.mkdir()
    for name in ("place", "bring", "clarify"):
        (trees / f"{name}.yaml").write_text((TREES / f"{name}.yaml").read_text())
    (trees / "pick_up.yaml").symlink_to(outside / "pick_up.yaml")
    out = run_cli("run", "pick up the red cup", "--scene", "kitchen", "--trees", str(trees))
    assert out.returncode == 2 and "links outside the tree folder" in out.stderr


def test_json_scenes_with_duplicate_keys_or_giant_numbers_are_refused(tmp_path):
    dup = tmp_path / "dup.json"
    dup.write_text(
        '{"objects": [{"id": "c", "id": "d", "class": "cup", "position": [0.4, 0, 0.05], '
        '"size": [0.05, 0.05, 0.1], "confidence": 0.9}]}'
    )
    with pytest.raises(SceneError, match=r"dup\.json: duplicate key 'id'"):
        load_scene(dup)
    big = tmp_path / "big.json"
    big.write_text('{"objects": [{"id": "c", "class": "cup", "position": [' + "9" * 5000 + ", 0, 0.05]}]}")
    with pytest.raises(SceneError, match=r"big\.json: not valid JSON"):
        load_scene(big)


def test_fuzzer_findings_stay_fixed(tmp_path):
    """Found by bench/fuzz.py: a model path too long for the file system, and an arm without a name."""
    from bt_vla.errors import RobotConfigError
    from bt_vla.robot import load_robot_config

    from .conftest import ROOT

    long_name = tmp_path / "long.yaml"
    long_name.write_text(
        (ROOT / "robots" / "panda.yaml").read_text().replace("panda_description/urdf/panda.urdf", "x" * 400)
    )
    with pytest.raises(RobotConfigError, match=r"model\.urdf: .* does not exist"):
        load_robot_config(long_name)
    nameless = tmp_path / "nameless.yaml"
    nameless.write_text((ROOT / "robots" / "talos.yaml").read_text().replace("  - name: left\n", "  -\n", 1))
    with pytest.raises(RobotConfigError, match="each arm needs a 'name'"):
        load_robot_config(nameless)
    out = run_cli("run", "pick up the cup", "--scene", "s" * 300)
    assert out.returncode == 2 and "scene file not found" in out.stderr
