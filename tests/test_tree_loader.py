import textwrap

import py_trees
import pytest

from bt_vla.errors import TreeLoadError
from bt_vla.tree_loader import TreeLibrary, load_tree_spec

from .conftest import DATA, TREES

FAILSAFE = """
      - safety:
          child:
            hold_position: {}
"""


def write(tmp_path, name, body):
    path = tmp_path / f"{name}.yaml"
    path.write_text(textwrap.dedent(body))
    return path


def tree(name, children, params="  target: {required: true}\n"):
    return (
        f"name: {name}\ndoc: test tree\nparams:\n{params}root:\n  fallback:\n    memory: true\n    children:\n"
        + textwrap.indent(textwrap.dedent(children), "      ")
        + FAILSAFE
    )


def problems(path):
    with pytest.raises(TreeLoadError) as err:
        TreeLibrary(path.parent).get(path.stem)
    return err.value.problems


@pytest.mark.parametrize("name", ["pick_up", "place", "bring", "clarify"])
def test_bundled_trees_load(name):
    spec = load_tree_spec(TREES / f"{name}.yaml")
    assert spec.name == name and spec.doc


def test_unknown_node_type_with_did_you_mean(tmp_path):
    path = write(tmp_path, "t", tree("t", "- safety:\n    child:\n      move_too: {pose: grasp}\n"))
    (msg,) = problems(path)
    assert msg.startswith(f"{path}:11: ") and "unknown node type 'move_too' (did you mean 'move_to'?)" in msg


def test_unknown_parameter_with_did_you_mean(tmp_path):
    path = write(tmp_path, "t", tree("t", "- ground: {ref: $target, ass: target}\n"))
    (msg,) = problems(path)
    assert f"{path}:9:" in msg and "'ground' has no parameter 'ass' (did you mean 'as'?)" in msg


def test_missing_required_parameter(tmp_path):
    path = write(tmp_path, "t", tree("t", "- safety:\n    child:\n      move_to: {}\n"))
    assert any("'move_to' needs parameter 'pose'" in p for p in problems(path))


def test_wrong_child_counts(tmp_path):
    body = "- safety:\n    children:\n      - hold_position: {}\n      - hold_position: {}\n"
    path = write(tmp_path, "t", tree("t", body))
    assert any("decorator 'safety' takes exactly one 'child', not 'children'" in p for p in problems(path))
    path = write(tmp_path, "u", tree("u", "- sequence:\n    memory: true\n    children: []\n"))
    assert any("'sequence' needs 'children': a list of at least one node" in p for p in problems(path))
    path = write(tmp_path, "v", tree("v", "- ground:\n    ref: $target\n    child: {confidence: {}}\n"))
    assert any("'ground' is a leaf and takes no child" in p for p in problems(path))


def test_composite_must_state_memory(tmp_path):
    path = write(tmp_path, "t", tree("t", "- sequence:\n    children:\n      - confidence: {}\n"))
    assert any("'sequence' needs parameter 'memory'" in p for p in problems(path))


def test_unresolvable_param_reference(tmp_path):
    path = write(tmp_path, "t", tree("t", "- ground: {ref: $targte}\n"))
    (msg,) = problems(path)
    assert "'$targte' does not name a parameter of this tree (did you mean 'target'?)" in msg and ":9:" in msg


def test_action_without_safety_decorator_names_file_and_line():
    path = DATA / "unguarded" / "grab_unguarded.yaml"
    msgs = problems(path)
    assert msgs == [
        f"{path}:14: action 'close_gripper' has no safety decorator above it; wrap it (or its branch) in `safety:`"
    ]


def test_tree_without_failsafe_fallback(tmp_path):
    path = write(
        tmp_path,
        "t",
        """
        name: t
        doc: no fail-safe
        root:
          sequence:
            memory: true
            children:
              - confidence: {}
        """,
    )
    assert any("tree has no fail-safe fallback" in p for p in problems(path))
    # a fallback whose last child is a normal action is not a fail-safe either
    path = write(
        tmp_path,
        "u",
        """
        name: u
        doc: last child not safe
        root:
          fallback:
            memory: true
            children:
              - confidence: {}
              - safety: {child: {open_gripper: {}}}
        """,
    )
    assert any("tree has no fail-safe fallback" in p for p in problems(path))


def test_subtree_cycle(tmp_path):
    write(tmp_path, "a", tree("a", "- subtree: {tree: b, params: {target: $target}}\n"))
    write(tmp_path, "b", tree("b", "- subtree: {tree: a, params: {target: $target}}\n"))
    (msg,) = problems(tmp_path / "a.yaml")
    assert "subtree cycle: a -> b -> a" in msg and "b.yaml:9" in msg


def test_missing_subtree(tmp_path):
    write(tmp_path, "a", tree("a", "- subtree: {tree: pick_upp}\n"))
    (msg,) = problems(tmp_path / "a.yaml")
    assert "subtree 'pick_upp' not found" in msg


def test_name_must_match_file_and_yaml_errors_have_lines(tmp_path):
    path = write(tmp_path, "t", tree("other", "- confidence: {}\n"))
    assert any("name 'other' differs from the file name 't'" in p for p in problems(path))
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\nroot: [\n")
    assert problems(bad)[0].startswith(f"{bad}:3: invalid YAML")


def test_all_problems_are_reported_at_once(tmp_path):
    body = "- ground: {reff: $target}\n- safety:\n    child:\n      move_too: {}\n"
    assert len(problems(write(tmp_path, "t", tree("t", body)))) >= 3


def test_build_gives_py_trees_with_paths_and_stated_memory():
    library = TreeLibrary(TREES)
    root = library.build("place", None, {"target": "a", "destination": "b"})
    assert isinstance(root, py_trees.composites.Selector) and root.memory is True
    paths = [n.path for n in root.iterate()]
    assert "place/ground[target]" in paths and "place/pick_up/move_to[grasp]" in paths
    assert len(paths) == len(set(paths))
    with pytest.raises(TreeLoadError, match="needs parameter"):
        library.build("place", None, {"target": "a"})


@pytest.mark.parametrize(
    ("body", "message"),
    [
        ("- safety:\n    guards: []\n    child: {open_gripper: {}}\n", "'safety.guards' needs at least 1 item(s)"),
        ("- safety:\n    guards: [estp]\n    child: {open_gripper: {}}\n", "got 'estp' (did you mean 'estop'?)"),
        ("- safety:\n    guards: [$nothing]\n    child: {open_gripper: {}}\n", "'$nothing' does not name a parameter"),
        (
            "- safety:\n    child:\n      timeout: {seconds: -1, child: {open_gripper: {}}}\n",
            "'timeout.seconds' must be positive, got -1",
        ),
        (
            "- safety:\n    child:\n      timeout: {seconds: .nan, child: {open_gripper: {}}}\n",
            "'timeout.seconds' must be a finite number",
        ),
        (
            "- safety:\n    child:\n      parallel:\n        policy: success_on_all\n        children:\n"
            "          - open_gripper: {}\n          - move_to: {pose: grasp}\n",
            "'parallel' would run 2 motions of the robot at once",
        ),
        ("- sequence: {memory: true, name: 7, children: [confidence: {}]}\n", "'name' must be a string"),
        ("- subtree: {tree: clarify, name: 7, params: {question: hi}}\n", "'name' must be a string"),
    ],
)
def test_more_faults_refused_before_any_tick(tmp_path, body, message):
    (tmp_path / "clarify.yaml").write_text((TREES / "clarify.yaml").read_text())
    path = write(tmp_path, "t", tree("t", body))
    assert any(message in p for p in problems(path)), problems(path)


def test_subtree_parameters_are_checked_against_the_called_tree(tmp_path):
    (tmp_path / "clarify.yaml").write_text((TREES / "clarify.yaml").read_text())
    path = write(tmp_path, "t", tree("t", "- subtree: {tree: clarify, params: {questoin: hi}}\n"))
    msgs = problems(path)
    assert f"{path}:9: subtree 'clarify' has no parameter 'questoin' (did you mean 'question'?)" in msgs
    assert f"{path}:9: subtree 'clarify' needs parameter 'question'" in msgs


def test_a_param_reference_of_the_wrong_type_is_refused_at_build(tmp_path):
    path = write(
        tmp_path,
        "t",
        tree("t", "- safety:\n    child:\n      timeout: {seconds: $target, child: {open_gripper: {}}}\n"),
    )
    library = TreeLibrary(path.parent)
    with pytest.raises(TreeLoadError) as err:
        library.build("t", None, {"target": "red_cup"})
    assert err.value.problems == [f"{path}:11: 'timeout.seconds' = $target must be a float, got 'red_cup'"]


def test_failsafe_must_end_in_hold_position(tmp_path):
    retreat_only = tree("t", "- confidence: {}\n").replace("hold_position: {}", "retreat: {distance: 0.05}")
    path = write(tmp_path, "t", retreat_only)
    assert any("the last of them hold_position" in p for p in problems(path))
    both = tree("u", "- confidence: {}\n").replace(
        "hold_position: {}",
        "sequence:\n                memory: true\n                children: [retreat: {}, hold_position: {}]",
    )
    path = write(tmp_path, "u", both)
    assert TreeLibrary(tmp_path).get("u").name == "u"  # back off, then hold: accepted
