"""py_trees behaviours bt_vla trees are made of, registered by their YAML names."""

from bt_vla.nodes.registry import REGISTRY, NodeSpec, Param, all_specs, lookup, register

__all__ = ["REGISTRY", "NodeSpec", "Param", "all_specs", "lookup", "register"]
