"""Trees as BehaviorTree.CPP v4 XML (for Groot2) and back: ``bt-vla convert``.

The mapping keeps structure and parameters, so YAML -> XML -> YAML gives the same tree:

- ``sequence``/``fallback`` with ``memory: true`` are BT.CPP's ``Sequence``/``Fallback`` (a running child
  is resumed), with ``memory: false`` ``ReactiveSequence``/``ReactiveFallback`` (re-checked every tick);
  ``parallel`` is ``Parallel`` with ``success_count`` -1 (all) or 1 (one) and ``failure_count`` 1;
- ``timeout`` is ``Timeout`` with ``msec`` (our seconds x 1000; none = the rule base's default);
- ``subtree`` is ``SubTree ID=...`` with the parameters as port attributes;
- every other node keeps its own type as the element name, declared in a ``TreeNodesModel`` with its
  ports (so Groot2 shows and edits them), and each tree's parameters are its SubTree model's ports;
- ``$name`` references are blackboard entries ``{name}``; lists are ``;``-joined, as BT.CPP writes them.

Importing XML builds the YAML text and loads it with the ordinary tree loader, so a tree edited in
Groot2 still has to keep every motion under a ``safety`` decorator and end in a fail-safe.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

import yaml

from bt_vla.errors import BtVlaError
from bt_vla.nodes.registry import Param, all_specs

FORMAT = "4"
_COMPOSITES = {
    ("sequence", True): "Sequence",
    ("sequence", False): "ReactiveSequence",
    ("fallback", True): "Fallback",
    ("fallback", False): "ReactiveFallback",
}
_FROM_COMPOSITE = {v: k for k, v in _COMPOSITES.items()}
_KIND_ELEMENT = {"condition": "Condition", "action": "Action", "safe_action": "Action", "decorator": "Decorator"}
_REF = re.compile(r"^\$([A-Za-z_][A-Za-z0-9_]*)$")
_BLACKBOARD = re.compile(r"^\{([A-Za-z_][A-Za-z0-9_]*)\}$")


class ConvertError(BtVlaError):
    """A tree cannot be written as, or read from, BehaviorTree.CPP XML."""


# --- YAML -> XML -----------------------------------------------------------------------------------------


def _value_to_xml(value: Any) -> str:
    if isinstance(value, str):
        match = _REF.match(value)
        return "{" + match.group(1) + "}" if match else value
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, list):
        return ";".join(_value_to_xml(v) for v in value)
    if value is None:
        return ""
    return repr(value) if isinstance(value, float) else str(value)


def _node_to_xml(node: dict[str, Any], parent: ET.Element) -> None:
    ((ntype, args),) = node.items()
    args = dict(args or {})
    name = args.pop("name", None)
    children = args.pop("children", None)
    child = args.pop("child", None)
    if ntype in ("sequence", "fallback"):
        element = ET.SubElement(parent, _COMPOSITES[(ntype, bool(args.pop("memory")))])
    elif ntype == "parallel":
        element = ET.SubElement(parent, "Parallel")
        policy = args.pop("policy")
        element.set("success_count", "-1" if policy == "success_on_all" else "1")
        element.set("failure_count", "1")
    elif ntype == "timeout":
        element = ET.SubElement(parent, "Timeout")
        seconds = args.pop("seconds", None)
        if seconds is not None:
            element.set("msec", _value_to_xml(seconds) if isinstance(seconds, str) else str(round(seconds * 1000)))
    elif ntype == "subtree":
        element = ET.SubElement(parent, "SubTree", ID=str(args.pop("tree")))
        for key, value in (args.pop("params", None) or {}).items():
            element.set(str(key), _value_to_xml(value))
    else:
        element = ET.SubElement(parent, ntype)
    if name is not None:
        element.set("name", str(name))
    for key, value in args.items():
        element.set(str(key), _value_to_xml(value))
    for c in children or []:
        _node_to_xml(c, element)
    if child is not None:
        _node_to_xml(child, element)


def _used_types(node: dict[str, Any], found: set[str]) -> None:
    ((ntype, args),) = node.items()
    found.add(ntype)
    args = args or {}
    for c in args.get("children") or []:
        _used_types(c, found)
    if args.get("child") is not None:
        _used_types(args["child"], found)


def to_xml(trees: list[dict[str, Any]], main: str) -> str:
    """BT.CPP v4 XML of ``trees`` (parsed tree YAML mappings), ``main`` the one to execute."""
    root = ET.Element("root", BTCPP_format=FORMAT, main_tree_to_execute=main)
    used: set[str] = set()
    for tree in trees:
        element = ET.SubElement(root, "BehaviorTree", ID=str(tree["name"]))
        if tree.get("doc"):
            element.set("_description", " ".join(str(tree["doc"]).split()))
        _node_to_xml(tree["root"], element)
        _used_types(tree["root"], used)
    model = ET.SubElement(root, "TreeNodesModel")
    specs = all_specs()
    for ntype in sorted(used):
        spec = specs.get(ntype)
        if spec is None or spec.kind == "composite" or ntype == "timeout":
            continue  # BT.CPP's own nodes need no model
        entry = ET.SubElement(model, _KIND_ELEMENT[spec.kind], ID=ntype)
        if spec.doc:
            entry.set("_description", spec.doc)
        for pname, param in spec.params.items():
            port = ET.SubElement(entry, "input_port", name=pname, type=_port_type(param))
            if param.default is not None:
                port.set("default", _value_to_xml(param.default))
            if param.doc:
                port.text = param.doc
    for tree in trees:
        entry = ET.SubElement(model, "SubTree", ID=str(tree["name"]))
        for pname, pdecl in (tree.get("params") or {}).items():
            pdecl = pdecl or {}
            port = ET.SubElement(entry, "input_port", name=str(pname))
            if pdecl.get("required"):
                port.set("_required", "true")
            if "default" in pdecl:
                port.set("default", _value_to_xml(pdecl["default"]))
            if pdecl.get("doc"):
                port.text = str(pdecl["doc"])
    ET.indent(root, space="  ")
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def _port_type(param: Param) -> str:
    return {"str": "std::string", "float": "double", "int": "int", "bool": "bool", "list": "std::string"}.get(
        param.type, "std::string"
    )


# --- XML -> YAML -----------------------------------------------------------------------------------------


def _value_from_xml(text: str, param: Param | None) -> Any:
    match = _BLACKBOARD.match(text)
    if match:
        return "$" + match.group(1)
    kind = param.type if param is not None else "str"
    if kind == "bool":
        if text.lower() not in ("true", "false"):
            raise ConvertError(f"{text!r} is not true or false")
        return text.lower() == "true"
    if kind in ("float", "int"):
        try:
            number = float(text)
        except ValueError as exc:
            raise ConvertError(f"{text!r} is not a number") from exc
        return int(number) if kind == "int" or number.is_integer() else number
    if kind == "list":
        return [_value_from_xml(part, None) for part in text.split(";") if part]
    return text


def _node_from_xml(element: ET.Element, where: str) -> dict[str, Any]:
    tag = element.tag
    attrs = dict(element.attrib)
    name = attrs.pop("name", None)
    kids = list(element)
    specs = all_specs()
    args: dict[str, Any] = {}
    if tag in _FROM_COMPOSITE:
        ntype, memory = _FROM_COMPOSITE[tag]
        args["memory"] = memory
    elif tag == "Parallel":
        ntype = "parallel"
        args["policy"] = "success_on_all" if attrs.pop("success_count", "-1") == "-1" else "success_on_one"
        attrs.pop("failure_count", None)
    elif tag == "Timeout":
        ntype = "timeout"
        if "msec" in attrs:
            msec = attrs.pop("msec")
            match = _BLACKBOARD.match(msec)
            try:
                args["seconds"] = "$" + match.group(1) if match else _value_from_xml(msec, Param("float")) / 1000.0
            except ConvertError as exc:
                raise ConvertError(f"{where}: Timeout msec: {exc}") from exc
    elif tag == "SubTree":
        ntype = "subtree"
        if "ID" not in attrs:
            raise ConvertError(f"{where}: SubTree needs an ID")
        args["tree"] = attrs.pop("ID")
        params = {k: _value_from_xml(v, None) for k, v in attrs.items() if not k.startswith("_")}
        if params:
            args["params"] = params
        attrs = {}
    elif tag in specs and specs[tag].kind != "composite":
        ntype = tag
    else:
        raise ConvertError(f"{where}: unknown node <{tag}> (bt_vla's node types: bt-vla nodes)")
    spec = specs.get(ntype)
    for key, value in attrs.items():
        if key.startswith("_"):
            continue  # Groot2's editor metadata (_description, _uid, ...)
        param = spec.params.get(key) if spec is not None else None
        if spec is not None and param is None:
            raise ConvertError(f"{where}: <{tag}> has no parameter {key!r}")
        try:
            args[key] = _value_from_xml(value, param)
        except ConvertError as exc:
            raise ConvertError(f"{where}: <{tag}> {key}: {exc}") from exc
    if name is not None:
        args = {"name": name, **args}
    child_where = [f"{where}/{c.tag}[{i}]" for i, c in enumerate(kids)]
    if spec is not None and spec.kind == "composite":
        args["children"] = [_node_from_xml(c, w) for c, w in zip(kids, child_where, strict=True)]
    elif spec is not None and spec.kind == "decorator":
        if len(kids) != 1:
            raise ConvertError(f"{where}: <{tag}> needs exactly one child, has {len(kids)}")
        args["child"] = _node_from_xml(kids[0], child_where[0])
    elif kids:
        raise ConvertError(f"{where}: <{tag}> is a leaf and takes no children")
    return {ntype: args}


def from_xml(text: str, source: str = "<xml>") -> list[dict[str, Any]]:
    """Parsed tree mappings (as the YAML files hold them) of every BehaviorTree in a BT.CPP v4 document."""
    if "<!DOCTYPE" in text or "<!ENTITY" in text:
        raise ConvertError(f"{source}: DOCTYPE and entity declarations are not accepted")
    try:
        root = ET.fromstring(text)
    except ET.ParseError as exc:
        raise ConvertError(f"{source}: not well-formed XML: {exc}") from exc
    if root.tag != "root":
        raise ConvertError(f"{source}: the document element must be <root>, got <{root.tag}>")
    if root.get("BTCPP_format") not in (None, FORMAT):
        raise ConvertError(f"{source}: BTCPP_format {root.get('BTCPP_format')!r}; only version 4 is read")
    models = {e.get("ID"): e for e in root.iter("SubTree") if e.get("ID") and _in_model(root, e)}
    trees = []
    for element in root.findall("BehaviorTree"):
        tree_id = element.get("ID")
        if not tree_id:
            raise ConvertError(f"{source}: a <BehaviorTree> without an ID")
        nodes = list(element)
        if len(nodes) != 1:
            raise ConvertError(f"{source}: BehaviorTree {tree_id!r} must hold exactly one root node")
        tree: dict[str, Any] = {"name": tree_id, "doc": element.get("_description", "")}
        params = _tree_params(models.get(tree_id))
        if params:
            tree["params"] = params
        tree["root"] = _node_from_xml(nodes[0], f"{source}: {tree_id}/{nodes[0].tag}")
        trees.append(tree)
    if not trees:
        raise ConvertError(f"{source}: no <BehaviorTree> in the document")
    return trees


def _in_model(root: ET.Element, element: ET.Element) -> bool:
    return any(element in list(model) for model in root.findall("TreeNodesModel"))


def _tree_params(model: ET.Element | None) -> dict[str, Any]:
    params: dict[str, Any] = {}
    for port in model.findall("input_port") if model is not None else []:
        decl: dict[str, Any] = {}
        if port.get("_required") == "true":
            decl["required"] = True
        if port.get("default") is not None:
            decl["default"] = _value_from_xml(port.get("default", ""), None)
        if (port.text or "").strip():
            decl["doc"] = port.text.strip()
        params[port.get("name", "")] = decl
    return params


def import_trees(text: str, source: str, trees_dir: Path) -> dict[str, str]:
    """YAML text per tree of a BT.CPP document, each checked by the tree loader (safety invariant
    included) next to the trees of ``trees_dir``, which may provide the subtrees it calls."""
    import shutil
    import tempfile

    from bt_vla.errors import TreeLoadError
    from bt_vla.tree_loader import TreeLibrary

    converted = {t["name"]: tree_yaml(t) for t in from_xml(text, source)}
    for name in converted:
        if not re.fullmatch(r"[A-Za-z0-9_-]+", name):
            raise ConvertError(f"{source}: BehaviorTree ID {name!r} cannot be a tree file name")
    problems: list[str] = []
    with tempfile.TemporaryDirectory(prefix="bt-vla-convert-") as tmp:
        folder = Path(tmp)
        for existing in trees_dir.glob("*.yaml"):
            shutil.copy(existing, folder / existing.name)
        for name, body in converted.items():
            (folder / f"{name}.yaml").write_text(body, encoding="utf-8")
        library = TreeLibrary(folder)
        for name in converted:
            try:
                library.get(name)
            except TreeLoadError as exc:
                problems.extend(p.replace(str(folder / f"{name}.yaml"), f"{source}: {name}") for p in exc.problems)
    if problems:
        raise ConvertError("\n".join(problems))
    return converted


def tree_yaml(tree: dict[str, Any]) -> str:
    """A tree mapping as YAML in the order authors write it (name, doc, params, root)."""
    return yaml.safe_dump(tree, sort_keys=False, default_flow_style=None, width=110)
