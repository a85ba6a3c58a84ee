"""Tree pictures: a behaviour tree as graphviz DOT, rendered to SVG or PNG by graphviz's ``dot``.

One graph node per behaviour, shaped by kind (composites as boxes with their symbol, decorators as
hexagons, conditions as ellipses, actions as rounded boxes) and, with a decision record, filled with the
status it ended with in that run (green success, red failure, amber running, grey did not run).
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import py_trees
from py_trees.common import Status

from bt_vla.errors import BtVlaError
from bt_vla.nodes.registry import lookup
from bt_vla.resources import check_output_path

FILL = {Status.SUCCESS: "#b7e4c7", Status.FAILURE: "#f4a6a6", Status.RUNNING: "#ffe08a", Status.INVALID: "#e9ecef"}


def mark_statuses(root: py_trees.behaviour.Behaviour, trace: list[dict]) -> dict:
    """Set each node's status to the last one the trace gives it; returns node id -> status (the form
    py_trees' display takes). A tree that ran as a subtree is matched by the end of its nodes' paths
    ("place/pick_up/lift" marks pick_up's "pick_up/lift")."""
    last = {t["node"]: t["status"] for t in trace if t.get("status") in Status.__members__}
    visited = {}
    for node in root.iterate():
        own = getattr(node, "path", node.name)
        hit = last.get(own) or next((v for k, v in last.items() if k.endswith("/" + own)), None)
        if hit is not None:
            node.status = Status[hit]
            visited[node.id] = node.status
    return visited


def _quote(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _shape(node: py_trees.behaviour.Behaviour) -> tuple[str, str]:
    if isinstance(node, py_trees.composites.Sequence):
        return "box", "→ "
    if isinstance(node, py_trees.composites.Selector):
        return "box", "? "
    if isinstance(node, py_trees.composites.Parallel):
        return "box", "⇉ "
    if isinstance(node, py_trees.decorators.Decorator):
        return "hexagon", ""
    spec = lookup(getattr(node, "node_type", ""))
    if spec is not None and spec.kind == "condition":
        return "ellipse", ""
    return "box", ""


def to_dot(root: py_trees.behaviour.Behaviour, with_status: bool = False) -> str:
    lines = [
        "digraph tree {",
        '  graph [rankdir=TB, nodesep=0.25, ranksep=0.35, fontname="Helvetica"];',
        '  node [fontname="Helvetica", fontsize=11, style="filled", fillcolor="#ffffff"];',
    ]
    ids: dict[int, str] = {}
    for i, node in enumerate(root.iterate()):
        ids[id(node)] = f"n{i}"
    for node in root.iterate():
        shape, prefix = _shape(node)
        style = "filled,rounded" if shape == "box" and not node.children else "filled"
        fill = FILL.get(node.status, "#ffffff") if with_status else "#ffffff"
        label = prefix + node.name
        attrs = f"label={_quote(label)}, shape={shape}, style={_quote(style)}, fillcolor={_quote(fill)}"
        lines.append(f"  {ids[id(node)]} [{attrs}];")
        for child in node.children:
            lines.append(f"  {ids[id(node)]} -> {ids[id(child)]};")
    lines.append("}")
    return "\n".join(lines) + "\n"


def render(dot_source: str, path: Path, fmt: str) -> None:
    """Write ``path`` in ``fmt`` (svg or png) with graphviz's ``dot``."""
    dot = shutil.which("dot")
    if dot is None:
        raise BtVlaError("graphviz's 'dot' is not installed (Debian: apt install graphviz); needed for --svg/--png")
    check_output_path(path, f"--{fmt}")
    done = subprocess.run(
        [dot, f"-T{fmt}", "-o", str(path)], input=dot_source.encode("utf-8"), capture_output=True, timeout=60
    )
    if done.returncode != 0:
        raise BtVlaError(f"{path}: dot failed: {done.stderr.decode('utf-8', 'replace').strip()[:300]}")
