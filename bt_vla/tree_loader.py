"""Behaviour-tree YAML -> validated ``TreeSpec`` -> py_trees tree.

Everything that can be wrong with a tree file is found here, before any tick, and reported as
``file:line: message``: unknown node types or parameters (with a did-you-mean), wrong child counts,
missing required parameters, unresolvable ``$param`` references, subtree cycles, action leaves without a
``safety`` decorator above them, and trees without a fail-safe fallback.
"""

from __future__ import annotations

import difflib
import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import py_trees

from bt_vla.errors import TreeLoadError
from bt_vla.nodes.registry import NodeSpec, Param, all_specs, lookup
from bt_vla.resources import trees_dir
from bt_vla.yaml_lines import LineDict, LineList, load_yaml_with_lines

_TREE_KEYS = ("name", "doc", "params", "root")
_STRUCTURE_KEYS = {"composite": "children", "decorator": "child"}
_SUBTREE = "subtree"
_TREE_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_-]*")
_LABEL_PARAMS = ("pose", "for", "as", "tree", "guards", "seconds")


@dataclass
class NodeDecl:
    type: str
    args: dict[str, Any]
    children: list[NodeDecl]
    line: int
    name: str | None = None


@dataclass
class TreeSpec:
    name: str
    doc: str
    params: dict[str, dict[str, Any]]
    root: NodeDecl
    source: Path
    subtrees: list[tuple[str, int, tuple[str, ...]]] = field(default_factory=list)  # (tree, line, params given)


def _suggest(word: str, options: list[str]) -> str:
    close = difflib.get_close_matches(word, options, n=1, cutoff=0.6)
    return f" (did you mean '{close[0]}'?)" if close else ""


class _Checker:
    def __init__(self, path: Path):
        self.path = path
        self.problems: list[str] = []
        self.params: dict[str, dict[str, Any]] = {}
        self.subtrees: list[tuple[str, int, tuple[str, ...]]] = []

    def err(self, line: int, message: str) -> None:
        self.problems.append(f"{self.path}:{line}: {message}")

    # -- file ----------------------------------------------------------------------------------
    def tree(self, data: Any) -> TreeSpec | None:
        if not isinstance(data, LineDict):
            self.err(1, "a tree file is a mapping with name, doc, params and root")
            return None
        for key in data:
            if key not in _TREE_KEYS:
                self.err(data.line_of(key), f"unknown key '{key}'{_suggest(str(key), list(_TREE_KEYS))}")
        name = data.get("name")
        if not isinstance(name, str) or not name:
            self.err(data.line_of("name"), "missing 'name' (the tree's name, the same as the file name)")
        elif name != self.path.stem:
            self.err(data.line_of("name"), f"name '{name}' differs from the file name '{self.path.stem}'")
        if not isinstance(data.get("doc"), str) or not data.get("doc", "").strip():
            self.err(data.line_of("doc"), "missing 'doc' (one line saying what the tree does)")
        params = data.get("params") or {}
        if not isinstance(params, dict):
            self.err(data.line_of("params"), "'params' must map each parameter name to {required, doc}")
            params = {}
        for pname, pdecl in params.items():
            pdecl = pdecl or {}
            if not isinstance(pdecl, dict) or set(pdecl) - {"required", "doc", "default"}:
                self.err(params.line_of(pname), f"parameter '{pname}' takes only required, doc and default")
                pdecl = {}
            self.params[str(pname)] = dict(pdecl)
        if "root" not in data:
            self.err(data.line, "missing 'root' (the tree's top node)")
            return None
        root = self.node(data["root"], data.line_of("root"))
        if root is None:
            return None
        self.guarded(root, guarded=False)
        self.failsafe(root)
        if self.problems:
            return None
        return TreeSpec(str(name), str(data["doc"]).strip(), self.params, root, self.path, self.subtrees)

    # -- nodes ---------------------------------------------------------------------------------
    def node(self, raw: Any, line: int) -> NodeDecl | None:
        if not isinstance(raw, LineDict) or len(raw) != 1:
            self.err(
                getattr(raw, "line", line),
                "a node is a mapping with one key, its type (e.g. `ground: {ref: $target}`)",
            )
            return None
        ((ntype, args),) = raw.items()
        line = raw.line_of(ntype)
        if args is None:
            args = LineDict()
            args.line, args.key_lines = line, {}
        if not isinstance(args, LineDict):
            self.err(line, f"'{ntype}' takes a mapping of parameters, got {type(args).__name__}")
            return None
        if ntype == _SUBTREE:
            return self.subtree(args, line)
        spec = lookup(str(ntype))
        if spec is None:
            self.err(line, f"unknown node type '{ntype}'{_suggest(str(ntype), [*all_specs(), _SUBTREE])}")
            return None
        structural = _STRUCTURE_KEYS.get(spec.kind)
        children: list[NodeDecl] = []
        if spec.kind == "composite":
            raw_children = args.get("children")
            if "child" in args:
                self.err(args.line_of("child"), f"'{ntype}' takes 'children' (a list), not 'child'")
            if not isinstance(raw_children, LineList) or not raw_children:
                self.err(args.line_of("children"), f"'{ntype}' needs 'children': a list of at least one node")
            else:
                for i, child in enumerate(raw_children):
                    decl = self.node(child, raw_children.line_of(i))
                    if decl is not None:
                        children.append(decl)
        elif spec.kind == "decorator":
            if "children" in args:
                self.err(args.line_of("children"), f"decorator '{ntype}' takes exactly one 'child', not 'children'")
            elif "child" not in args:
                self.err(line, f"decorator '{ntype}' needs exactly one 'child'")
            elif isinstance(args["child"], LineList):
                self.err(
                    args.line_of("child"),
                    f"decorator '{ntype}' takes exactly one child, got a list of {len(args['child'])}",
                )
            else:
                decl = self.node(args["child"], args.line_of("child"))
                if decl is not None:
                    children.append(decl)
        else:
            for key in ("child", "children"):
                if key in args:
                    self.err(args.line_of(key), f"'{ntype}' is a leaf and takes no {key}")
        if ntype == "parallel":
            moving = [c for c in children if any((sp := lookup(n.type)) and sp.moves for n in _leaves(c))]
            if len(moving) > 1:
                self.err(
                    line, f"'parallel' would run {len(moving)} motions of the robot at once; run them in a sequence"
                )
        values = {k: v for k, v in args.items() if k not in (structural, "name", "child", "children")}
        self.check_params(str(ntype), spec, values, args)
        name = args.get("name")
        if name is not None and not isinstance(name, str):
            self.err(args.line_of("name"), "'name' must be a string")
        return NodeDecl(str(ntype), dict(values), children, line, name)

    def subtree(self, args: LineDict, line: int) -> NodeDecl | None:
        tree = args.get("tree")
        if not isinstance(tree, str) or not tree:
            self.err(line, "subtree needs 'tree': the name of another tree file")
            return None
        if not _TREE_NAME.fullmatch(tree):
            # a name, never a path: a tree cannot include files from outside its tree folder
            self.err(
                args.line_of("tree"),
                f"subtree tree {tree!r} must be a tree name (letters, digits, _ and -), not a path",
            )
            return None
        for key in args:
            if key not in ("tree", "params", "name"):
                self.err(
                    args.line_of(key),
                    f"subtree takes tree, params and name, not '{key}'{_suggest(str(key), ['tree', 'params', 'name'])}",
                )
        params = args.get("params") or {}
        if not isinstance(params, dict):
            self.err(args.line_of("params"), "subtree 'params' must be a mapping")
            params = {}
        for key, value in params.items():
            self.check_ref(value, params.line_of(key) if isinstance(params, LineDict) else line)
        name = args.get("name")
        if name is not None and not isinstance(name, str):
            self.err(args.line_of("name"), "'name' must be a string")
        self.subtrees.append((tree, line, tuple(str(k) for k in params)))
        return NodeDecl(_SUBTREE, {"tree": tree, "params": dict(params)}, [], line, name)

    def check_params(self, ntype: str, spec: NodeSpec, values: dict[str, Any], args: LineDict) -> None:
        for key, value in values.items():
            if key not in spec.params:
                known = list(spec.params)
                hint = _suggest(str(key), known) or (
                    f" (it takes: {', '.join(known)})" if known else " (it takes none)"
                )
                self.err(args.line_of(key), f"'{ntype}' has no parameter '{key}'{hint}")
                continue
            self.check_value(ntype, key, spec.params[key], value, args.line_of(key))
        for key, param in spec.params.items():
            if param.required and key not in values:
                self.err(args.line, f"'{ntype}' needs parameter '{key}' ({param.doc})")

    def check_value(self, ntype: str, key: str, param: Param, value: Any, line: int) -> None:
        if self.check_ref(value, line):
            return
        problem = value_problem(param, value)
        if problem is not None:
            self.err(line, f"'{ntype}.{key}' {problem}")
        elif param.type == "list":
            for item in value:
                self.check_ref(item, line)

    def check_ref(self, value: Any, line: int) -> bool:
        if isinstance(value, str) and value.startswith("$"):
            if value[1:] not in self.params:
                self.err(
                    line,
                    f"'{value}' does not name a parameter of this tree"
                    f"{_suggest(value[1:], list(self.params))} (declared: {', '.join(self.params) or 'none'})",
                )
            return True
        return False

    # -- whole-tree rules ----------------------------------------------------------------------
    def guarded(self, node: NodeDecl, guarded: bool) -> None:
        spec = lookup(node.type)
        if spec is not None and spec.is_action and not guarded:
            self.err(
                node.line,
                f"action '{node.type}' has no safety decorator above it; wrap it (or its branch) in `safety:`",
            )
        for child in node.children:
            self.guarded(child, guarded or node.type == "safety")

    def failsafe(self, root: NodeDecl) -> None:
        message = (
            "tree has no fail-safe fallback: its root must be a `fallback` whose last child is a `safety` "
            "decorator over safe actions only (hold_position, retreat), the last of them hold_position"
        )
        if root.type != "fallback" or not root.children:
            self.err(root.line, message)
            return
        last = root.children[-1]
        leaves = list(_leaves(last))
        safe = all((s := lookup(leaf.type)) is not None and s.kind == "safe_action" for leaf in leaves)
        # hold_position ends the branch in FAILURE, so the fail-safe never reports the task as done
        if last.type != "safety" or not leaves or not safe or leaves[-1].type != "hold_position":
            self.err(last.line, message)


def value_problem(param: Param, value: Any) -> str | None:
    """Why ``value`` does not fit ``param`` (None when it does); shared by load and build."""
    kinds = {"str": (str,), "float": (int, float), "int": (int,), "bool": (bool,), "list": (list,)}
    numeric = param.type in ("float", "int")
    if not isinstance(value, kinds.get(param.type, (object,))) or (numeric and isinstance(value, bool)):
        return f"must be a {param.type}, got {value!r}"
    if numeric and not math.isfinite(value):
        return f"must be a finite number, got {value!r}"
    if numeric and param.positive and value <= 0:
        return f"must be positive, got {value!r}"
    if param.type == "list":
        if len(value) < param.min_items:
            return f"needs at least {param.min_items} item(s), got {value!r}"
        for item in value:
            if isinstance(item, str) and item.startswith("$"):
                continue
            if param.choices and item not in param.choices:
                return (
                    f"items must be among {', '.join(param.choices)}, got {item!r}"
                    f"{_suggest(str(item), list(param.choices))}"
                )
        return None
    if param.choices and value not in param.choices:
        return f"must be one of {', '.join(param.choices)}, got {value!r}{_suggest(str(value), list(param.choices))}"
    return None


def _leaves(node: NodeDecl):
    if not node.children:
        yield node
    for child in node.children:
        yield from _leaves(child)


def load_tree_spec(path: str | Path) -> TreeSpec:
    path = Path(path)
    if not path.is_file():
        raise TreeLoadError([f"{path}: tree file not found"])
    try:
        data = load_yaml_with_lines(path)
    except ValueError as exc:
        raise TreeLoadError([str(exc)]) from exc
    checker = _Checker(path)
    spec = checker.tree(data)
    if spec is None:
        raise TreeLoadError(checker.problems)
    return spec


class TreeLibrary:
    """The trees of one folder, loaded on first use and checked for subtree references and cycles."""

    def __init__(self, directory: str | Path | None = None):
        self.directory = Path(directory) if directory is not None else trees_dir()
        self._specs: dict[str, TreeSpec] = {}
        self._instances: dict[tuple, py_trees.behaviour.Behaviour] = {}

    def path_of(self, name: str) -> Path:
        return self.directory / f"{name}.yaml"

    def _inside(self, path: Path) -> bool:
        """A tree file (or what its symlink points at) must stay inside the tree folder."""
        try:
            return path.resolve().is_relative_to(self.directory.resolve())
        except OSError:
            return False

    def get(self, name: str) -> TreeSpec:
        if name not in self._specs:
            if self.path_of(name).exists() and not self._inside(self.path_of(name)):
                raise TreeLoadError([f"{self.path_of(name)}: links outside the tree folder {self.directory}; refused"])
            spec = load_tree_spec(self.path_of(name))
            self._specs[name] = spec
            try:
                self._check_references(spec, [name])
            except TreeLoadError:
                del self._specs[name]
                raise
        return self._specs[name]

    def _check_references(self, spec: TreeSpec, stack: list[str]) -> None:
        for sub, line, given in spec.subtrees:
            if sub in stack:
                cycle = " -> ".join([*stack[stack.index(sub) :], sub])
                raise TreeLoadError([f"{spec.source}:{line}: subtree cycle: {cycle}"])
            if not self.path_of(sub).is_file():
                known = sorted(p.stem for p in self.directory.glob("*.yaml"))
                raise TreeLoadError(
                    [f"{spec.source}:{line}: subtree '{sub}' not found in {self.directory}{_suggest(sub, known)}"]
                )
            if not self._inside(self.path_of(sub)):
                raise TreeLoadError([f"{spec.source}:{line}: subtree '{sub}' links outside the tree folder; refused"])
            sub_spec = self._specs.get(sub) or load_tree_spec(self.path_of(sub))
            self._specs.setdefault(sub, sub_spec)
            problems = [
                f"{spec.source}:{line}: subtree '{sub}' has no parameter '{p}'{_suggest(p, list(sub_spec.params))}"
                for p in given
                if p not in sub_spec.params
            ] + [
                f"{spec.source}:{line}: subtree '{sub}' needs parameter '{p}'"
                for p, decl in sub_spec.params.items()
                if decl.get("required") and p not in given
            ]
            if problems:
                raise TreeLoadError(problems)
            self._check_references(sub_spec, [*stack, sub])

    def check_all(self) -> dict[str, list[str]]:
        """Every tree file in the folder -> its problems ([] when it loads)."""
        results: dict[str, list[str]] = {}
        for path in sorted(self.directory.glob("*.yaml")):
            try:
                self.get(path.stem)
                results[str(path)] = []
            except TreeLoadError as exc:
                results[str(path)] = exc.problems
        return results

    def build(
        self, name: str, ctx: Any, params: dict[str, Any], check_values: bool = True
    ) -> py_trees.behaviour.Behaviour:
        """A fresh py_trees tree. ``check_values=False`` skips checking resolved ``$param`` values, for
        display with placeholder parameters."""
        spec = self.get(name)
        missing = [p for p, d in spec.params.items() if d.get("required") and p not in params]
        if missing:
            raise TreeLoadError([f"{spec.source}: tree '{name}' needs parameter(s) {', '.join(missing)}"])
        values = {p: params.get(p, d.get("default")) for p, d in spec.params.items()}
        root = self._build(spec, spec.root, ctx, values, prefix=name, names=set(), check=check_values)
        root.name = name if spec.root.name is None else spec.root.name
        return root

    def instance(self, name: str, ctx: Any, params: dict[str, Any]) -> py_trees.behaviour.Behaviour:
        """Like ``build``, but reuses a tree built earlier for the same parameters: it is reset (every
        node INVALID, no feedback) and re-bound to ``ctx``, which saves the construction cost per decision.
        Not for concurrent runs: one library serves one run at a time."""
        key = (name, tuple(sorted((k, repr(v)) for k, v in params.items())))
        root = self._instances.pop(key, None)
        if root is None:
            root = self.build(name, ctx, params)
        else:
            root.stop(py_trees.common.Status.INVALID)
            for node in root.iterate():
                node.feedback_message = ""
                if hasattr(node, "ctx"):
                    node.ctx = ctx
        self._instances[key] = root  # most recently used last
        while len(self._instances) > 64:
            self._instances.pop(next(iter(self._instances)))
        return root

    def _build(
        self,
        spec: TreeSpec,
        decl: NodeDecl,
        ctx: Any,
        values: dict[str, Any],
        prefix: str,
        names: set[str],
        check: bool = True,
    ) -> py_trees.behaviour.Behaviour:
        def resolve(v: Any) -> Any:
            return values.get(v[1:]) if isinstance(v, str) and v.startswith("$") else v

        args = {k: resolve(v) for k, v in decl.args.items()}
        spec_ = lookup(decl.type)
        if spec_ is not None and check:
            for key, raw in decl.args.items():
                param = spec_.params.get(key)
                if param is None or not (isinstance(raw, str) and raw.startswith("$")) or args[key] is None:
                    continue
                problem = value_problem(param, args[key])
                if problem is not None:
                    raise TreeLoadError([f"{spec.source}:{decl.line}: '{decl.type}.{key}' = {raw} {problem}"])
        if decl.type == _SUBTREE:
            sub = self.get(args["tree"])
            sub_values = {k: resolve(v) for k, v in decl.args["params"].items()}
            sub_values = {p: sub_values.get(p, d.get("default")) for p, d in sub.params.items()}
            node = self._build(sub, sub.root, ctx, sub_values, prefix=f"{prefix}/{sub.name}", names=set(), check=check)
            node.name = decl.name or sub.name
            return node
        name = decl.name or _label(decl.type, args)
        unique, n = name, 2
        while unique in names:
            unique, n = f"{name}#{n}", n + 1
        names.add(unique)
        assert spec_ is not None
        children = [self._build(spec, c, ctx, values, prefix, names, check) for c in decl.children]
        if spec_.kind == "composite":
            node = _composite(decl.type, unique, args, children)
        elif spec_.kind == "decorator":
            node = spec_.cls(unique, children[0], ctx, **args)
        else:
            node = spec_.cls(unique, ctx, **args)
        node.path = f"{prefix}/{unique}"
        return node


def _label(ntype: str, args: dict[str, Any]) -> str:
    for key in _LABEL_PARAMS:
        if args.get(key) is not None and not isinstance(args[key], list):
            return f"{ntype}[{args[key]}]"
    return ntype


def _composite(ntype: str, name: str, args: dict[str, Any], children: list) -> py_trees.behaviour.Behaviour:
    if ntype == "sequence":
        return py_trees.composites.Sequence(name=name, memory=bool(args["memory"]), children=children)
    if ntype == "fallback":
        return py_trees.composites.Selector(name=name, memory=bool(args["memory"]), children=children)
    policy = (
        py_trees.common.ParallelPolicy.SuccessOnAll(synchronise=True)
        if args["policy"] == "success_on_all"
        else py_trees.common.ParallelPolicy.SuccessOnOne()
    )
    return py_trees.composites.Parallel(name=name, policy=policy, children=children)
