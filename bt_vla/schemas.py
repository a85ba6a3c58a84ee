"""JSON Schemas (draft 2020-12) for tree, scene and robot files, so YAML editors complete and check them.

The tree schema is built from the node registry, so a node type registered by a plug-in appears in it
as soon as its module is imported; the scene and robot schemas follow the loaders' key sets. They are
the editor's first check: the loaders still validate everything (values such as a tree's safety
invariant or a joint name in the URDF cannot be expressed in a schema) and give ``file:line`` messages.
"""

from __future__ import annotations

from typing import Any

from bt_vla.nodes.registry import Param, all_specs

DRAFT = "https://json-schema.org/draft/2020-12/schema"
KINDS = ("tree", "scene", "robot")
_REF = {"type": "string", "pattern": r"^\$[A-Za-z_][A-Za-z0-9_]*$", "description": "a tree parameter, $name"}
_VEC3 = {"type": "array", "items": {"type": "number"}, "minItems": 3, "maxItems": 3}
_WORDS = {"type": "array", "items": {"type": "string", "minLength": 1}}


def _document(kind: str, title: str, description: str) -> dict[str, Any]:
    return {
        "$schema": DRAFT,
        "$id": f"https://bt-vla.dev/schemas/{kind}.json",
        "title": title,
        "description": description,
        "type": "object",
    }


def schema(kind: str) -> dict[str, Any]:
    builders = {"tree": tree_schema, "scene": scene_schema, "robot": robot_schema}
    if kind not in builders:
        raise ValueError(f"no schema {kind!r} (there are: {', '.join(KINDS)})")
    return builders[kind]()


def _param(p: Param) -> dict[str, Any]:
    base: dict[str, Any] = {
        "str": {"type": "string"},
        "float": {"type": "number"},
        "int": {"type": "integer"},
        "bool": {"type": "boolean"},
        "list": {"type": "array"},
    }.get(p.type, {})
    if p.choices and p.type == "str":
        base = {"enum": list(p.choices)}
    elif p.choices and p.type == "list":
        base = {"type": "array", "items": {"enum": list(p.choices)}}
    if p.positive:
        base = dict(base, exclusiveMinimum=0)
    if p.min_items:
        base = dict(base, minItems=p.min_items)
    # any value may instead be a tree parameter, $name (a plain string parameter takes one already)
    out = base if p.type == "str" and not p.choices else {"anyOf": [base, _REF]}
    if p.doc:
        out = dict(out, description=p.doc)
    return out


def tree_schema() -> dict[str, Any]:
    nodes: dict[str, Any] = {}
    for name, spec in sorted(all_specs().items()):
        properties: dict[str, Any] = {k: _param(p) for k, p in spec.params.items()}
        properties["name"] = {"type": "string", "description": "a label for the trace and pictures"}
        required = [k for k, p in spec.params.items() if p.required]
        if spec.kind == "composite":
            properties["children"] = {"type": "array", "items": {"$ref": "#/$defs/node"}, "minItems": 1}
            required.append("children")
        elif spec.kind == "decorator":
            properties["child"] = {"$ref": "#/$defs/node"}
            required.append("child")
        args: dict[str, Any] = {"type": ["object", "null"], "properties": properties, "additionalProperties": False}
        if required:
            args = {"type": "object", "properties": properties, "additionalProperties": False, "required": required}
        nodes[name] = {
            "type": "object",
            "description": f"{spec.kind}: {spec.doc}",
            "properties": {name: args},
            "required": [name],
            "additionalProperties": False,
        }
    nodes["subtree"] = {
        "type": "object",
        "description": "another tree of the same folder, with its parameters",
        "properties": {
            "subtree": {
                "type": "object",
                "properties": {
                    "tree": {"type": "string", "pattern": r"^[A-Za-z0-9_-]+$"},
                    "params": {"type": "object"},
                    "name": {"type": "string"},
                },
                "required": ["tree"],
                "additionalProperties": False,
            }
        },
        "required": ["subtree"],
        "additionalProperties": False,
    }
    defs = {f"node_{k}": v for k, v in nodes.items()}
    defs["node"] = {"oneOf": [{"$ref": f"#/$defs/node_{k}"} for k in nodes]}
    return _document(
        "tree",
        "bt_vla behaviour tree",
        "One task per file under trees/ (see README 'Behaviour trees in YAML').",
    ) | {
        "properties": {
            "name": {"type": "string"},
            "doc": {"type": "string"},
            "params": {
                "type": "object",
                "additionalProperties": {
                    "type": "object",
                    "properties": {"required": {"type": "boolean"}, "default": {}, "doc": {"type": "string"}},
                    "additionalProperties": False,
                },
            },
            "root": {"$ref": "#/$defs/node"},
        },
        "required": ["name", "doc", "root"],
        "additionalProperties": False,
        "$defs": defs,
    }


def scene_schema() -> dict[str, Any]:
    obj = {
        "type": "object",
        "properties": {
            "id": {"type": "string", "minLength": 1, "not": {"enum": ["user", "robot"]}},
            "class": {"type": "string", "minLength": 1},
            "aliases": _WORDS,
            "categories": _WORDS,
            "color": {"type": "string", "minLength": 1},
            "position": _VEC3 | {"description": "centre, metres, scene frame"},
            "size": {"type": "array", "items": {"type": "number", "exclusiveMinimum": 0}, "minItems": 3, "maxItems": 3},
            "confidence": {"type": "number", "minimum": 0, "maximum": 1},
            "weight": {"type": "number", "minimum": 0, "description": "kg"},
            "attributes": {"type": "object"},
            "fixed": {"type": "boolean"},
        },
        "required": ["id", "class", "position", "size", "confidence"],
        "additionalProperties": False,
    }
    return _document(
        "scene",
        "bt_vla scene",
        "What perception saw (DESIGN.md scene format).",
    ) | {
        "properties": {
            "scene": {"type": "string"},
            "robot": {
                "type": "object",
                "properties": {
                    "name": {"type": "string", "minLength": 1},
                    "base": {"type": "array", "items": {"type": "number"}, "minItems": 3, "maxItems": 6},
                },
                "additionalProperties": False,
            },
            "user": _VEC3,
            "estop": {"type": "boolean"},
            "objects": {"type": "array", "items": obj},
            "detected_objects": {"type": "object", "description": "the seed format: id -> object"},
            "environment_map": {},
        },
        "oneOf": [{"required": ["objects"]}, {"required": ["detected_objects"]}],
        "additionalProperties": False,
    }


def robot_schema() -> dict[str, Any]:
    gripper = {
        "type": "object",
        "properties": {
            "joints": {"type": "array", "items": {"type": "string"}},
            "max_opening_m": {"type": "number", "exclusiveMinimum": 0},
            "payload_kg": {"type": "number", "exclusiveMinimum": 0},
        },
        "required": ["max_opening_m", "payload_kg"],
        "additionalProperties": False,
    }
    tool = {
        "type": "object",
        "properties": {
            "name": {"type": "string"},
            "parent": {"type": "string"},
            "xyz": _VEC3,
            "rpy": _VEC3,
        },
        "required": ["name", "parent"],
        "additionalProperties": False,
    }
    arm_props = {
        "joints": {"type": "array", "items": {"type": "string"}},
        "end_effector": {"type": "string"},
        "tool_frame": tool,
        "gripper": gripper,
        "shoulder": _VEC3,
        "reach_m": {"type": "number", "exclusiveMinimum": 0},
    }
    arm = {
        "type": "object",
        "properties": {"name": {"type": "string", "minLength": 1}} | arm_props,
        "required": ["name", "end_effector", "gripper"],
        "additionalProperties": False,
    }
    mobile = {
        "type": "object",
        "properties": {
            k: {"type": "number", "exclusiveMinimum": 0}
            for k in ("standoff_m", "footprint_radius_m", "speed_mps", "turn_speed_radps", "max_travel_m")
        }
        | {"approaches": {"type": "integer", "minimum": 1}},
        "additionalProperties": False,
    }
    return _document(
        "robot",
        "bt_vla robot config",
        "robots/<name>.yaml: which example-robot-data model, its arms, grippers and base.",
    ) | {
        "properties": {
            "name": {"type": "string"},
            "doc": {"type": "string"},
            "model": {
                "type": "object",
                "properties": {"urdf": {"type": "string"}, "srdf": {"type": "string"}},
                "required": ["urdf"],
                "additionalProperties": False,
            },
            "home": {"anyOf": [{"type": "string"}, {"type": "array", "items": {"type": "number"}}]},
            "lock_joints": {"type": "array", "items": {"type": "string"}},
            "base": {"type": "array", "items": {"type": "number"}, "minItems": 3, "maxItems": 6},
            "arms": {"type": "array", "items": arm, "minItems": 1},
            "mobile_base": mobile,
        }
        | arm_props,
        "required": ["name", "model"],
        "additionalProperties": False,
    }
