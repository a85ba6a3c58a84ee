"""The table of node types a tree YAML may name, with their parameters.

Each leaf and decorator class registers itself with ``@register``; the loader validates a tree against
these specs before building anything. Third-party nodes register the same way (import your module
before loading trees).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

KINDS = ("condition", "action", "safe_action", "decorator", "composite")


@dataclass(frozen=True)
class Param:
    type: str = "str"  # str | float | int | bool | list
    required: bool = False
    default: Any = None
    doc: str = ""
    choices: tuple[str, ...] = ()  # allowed values (for a list: allowed items)
    positive: bool = False  # numbers: must be > 0
    min_items: int = 0  # lists: at least this many items


@dataclass(frozen=True)
class NodeSpec:
    name: str
    kind: str
    cls: type | None
    params: dict[str, Param] = field(default_factory=dict)
    doc: str = ""
    moves: bool = False  # can it move the robot? Nodes that cannot (hold_position, ask) may always run

    @property
    def is_action(self) -> bool:
        return self.kind in ("action", "safe_action")


REGISTRY: dict[str, NodeSpec] = {}


def register(
    name: str, kind: str, params: dict[str, Param] | None = None, doc: str = "", moves: bool | None = None
) -> Callable[[type], type]:
    """Register a node type. ``moves`` says whether it can move the robot; it defaults to True for
    actions (so a new action is guarded unless it says otherwise) and False for everything else."""
    if kind not in KINDS:
        raise ValueError(f"unknown node kind {kind!r}")
    moving = moves if moves is not None else kind in ("action", "safe_action")

    def decorate(cls: type) -> type:
        REGISTRY[name] = NodeSpec(name, kind, cls, dict(params or {}), doc or (cls.__doc__ or "").strip(), moving)
        cls.node_type = name
        return cls

    return decorate


def register_composite(name: str, params: dict[str, Param], doc: str) -> None:
    REGISTRY[name] = NodeSpec(name, "composite", None, params, doc)


def lookup(name: str) -> NodeSpec | None:
    _ensure_loaded()
    return REGISTRY.get(name)


def all_specs() -> dict[str, NodeSpec]:
    _ensure_loaded()
    return dict(REGISTRY)


def _ensure_loaded() -> None:
    from bt_vla.nodes import actions, composites, conditions, decorators  # noqa: F401  (register on import)
