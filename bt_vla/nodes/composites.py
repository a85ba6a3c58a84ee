"""Composites come from py_trees; this module only declares their YAML parameters."""

from bt_vla.nodes.registry import Param, register_composite

register_composite(
    "sequence",
    {"memory": Param("bool", required=True, doc="resume at the running child (true) or restart each tick")},
    "Run children in order until one fails (py_trees Sequence).",
)
register_composite(
    "fallback",
    {"memory": Param("bool", required=True, doc="resume at the running child (true) or re-check earlier ones")},
    "Try children in order until one succeeds (py_trees Selector). A tree's root fallback whose last child is "
    "a safety-guarded safe action is its fail-safe.",
)
register_composite(
    "parallel",
    {
        "policy": Param(
            "str",
            required=True,
            choices=("success_on_all", "success_on_one"),
            doc="when the parallel succeeds",
        )
    },
    "Tick all children every tick (py_trees Parallel).",
)
