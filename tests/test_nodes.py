"""Node semantics on the real Panda model: safety guards halt a running child in the same tick, timeouts
read the run's clock, exceptions become FAILURE with the node's path."""

import textwrap

import numpy as np
import pytest
from py_trees.common import Status

from bt_vla.clock import SimClock
from bt_vla.confidence import combine
from bt_vla.context import RunContext
from bt_vla.executor import run_tree
from bt_vla.nodes.base import Leaf
from bt_vla.nodes.registry import register
from bt_vla.tree_loader import TreeLibrary
from bt_vla.world import World

from .conftest import TREES


@register("explode", "action", {}, doc="test-only action that raises")
class Explode(Leaf):
    def step(self):
        raise RuntimeError("kaboom")


def make_ctx(engine, scene):
    robot, solvers = engine.robot_for(scene)
    world = World.start(scene, robot, SimClock(engine.rules.motion.tick_s))
    ctx = RunContext(
        world=world,
        rules=engine.rules,
        solvers=solvers,
        confidence=combine(0.95, 1.0, 1.0, engine.rules.thresholds),
    )
    return ctx


def tick(root, ctx):
    ctx.tick += 1
    for _ in root.tick():
        pass
    ctx.world.clock.advance()


def pick_up_until_running(engine, kitchen, path):
    """A pick_up tree ticked until the node at ``path`` is running: (ctx, root, nodes by path)."""
    ctx = make_ctx(engine, kitchen)
    root = TreeLibrary(TREES).build("pick_up", ctx, {"target": "red_cup"})
    nodes = {n.path: n for n in root.iterate()}
    for _ in range(100):
        tick(root, ctx)
        if nodes[path].status == Status.RUNNING:
            break
    assert nodes[path].status == Status.RUNNING
    return ctx, root, nodes


def test_estop_mid_motion_halts_the_running_child_in_the_same_tick(engine, kitchen):
    ctx, root, nodes = pick_up_until_running(engine, kitchen, "pick_up/move_to[pre_grasp]")
    move = nodes["pick_up/move_to[pre_grasp]"]
    q_before = ctx.world.q.copy()
    ctx.world.estop = True
    tick(root, ctx)
    assert move.status == Status.INVALID  # halted, not ticked again
    np.testing.assert_array_equal(ctx.world.q, q_before)  # no motion in the violation tick
    assert nodes["pick_up/safety"].status == Status.FAILURE
    assert root.status == Status.FAILURE  # fail-safe ran and reported the task as not done
    assert ctx.failsafe == "hold_position"
    assert ctx.violation.startswith("estop")
    assert {"check": "estop", "passed": False, "detail": "the emergency stop is engaged"} in ctx.safety


def test_payload_guard_fires_after_grasp(engine, kitchen):
    ctx, root, nodes = pick_up_until_running(engine, kitchen, "pick_up/lift")
    lift = nodes["pick_up/lift"]
    held = ctx.world.objects["red_cup"]
    object.__setattr__(held, "weight", 9.0)  # the perception under-estimated: the load cell says 9 kg
    tick(root, ctx)
    assert lift.status == Status.INVALID and root.status == Status.FAILURE
    assert ctx.violation.startswith("payload")


def test_violation_latches_no_later_action_starts(engine, kitchen):
    ctx = make_ctx(engine, kitchen)
    ctx.world.estop = True
    trace = []
    status = run_tree(TreeLibrary(TREES).build("pick_up", ctx, {"target": "red_cup"}), ctx, trace)
    assert status == Status.FAILURE
    assert [p["action"] for p in ctx.plan] == ["hold_position"]


def _tree_dir(tmp_path, body):
    (tmp_path / "t.yaml").write_text(textwrap.dedent(body))
    return TreeLibrary(tmp_path)


def test_timeout_reads_the_injected_clock(engine, kitchen, tmp_path):
    library = _tree_dir(
        tmp_path,
        """
        name: t
        doc: slow gripper under a short timeout
        root:
          fallback:
            memory: true
            children:
              - safety:
                  child:
                    timeout:
                      seconds: 0.3
                      child: {open_gripper: {}}
              - safety: {child: {hold_position: {}}}
        """,
    )
    ctx = make_ctx(engine, kitchen)
    trace = []
    status = run_tree(library.build("t", ctx, {}), ctx, trace)
    assert status == Status.FAILURE and ctx.failsafe == "hold_position"
    assert ctx.world.clock.now() == pytest.approx(0.4)  # 0.3 s limit hit on the 4th tick of 0.1 s
    assert any("timed out after 0.3 s (limit 0.3 s)" in r for r in ctx.reasons)
    assert ctx.world.gripper_opening < 0.08  # the gripper never finished opening


def test_exception_in_a_node_becomes_failure_with_its_path(engine, kitchen, tmp_path):
    library = _tree_dir(
        tmp_path,
        """
        name: t
        doc: a node that raises
        root:
          fallback:
            memory: true
            children:
              - safety: {child: {explode: {}}}
              - safety: {child: {hold_position: {}}}
        """,
    )
    ctx = make_ctx(engine, kitchen)
    trace = []
    status = run_tree(library.build("t", ctx, {}), ctx, trace)
    assert status == Status.FAILURE
    assert ctx.errors == ["exception in t/explode: RuntimeError: kaboom"]
    assert {
        "tick": 1,
        "node": "t/explode",
        "status": "FAILURE",
        "message": "exception in t/explode: RuntimeError: kaboom",
    } in trace
    assert ctx.failsafe == "hold_position"


def test_hold_position_ends_its_branch_in_failure(engine, kitchen, tmp_path):
    library = _tree_dir(
        tmp_path,
        """
        name: t
        doc: only the fail-safe
        root:
          fallback:
            memory: true
            children:
              - confidence: {}
              - safety: {child: {hold_position: {}}}
        """,
    )
    ctx = make_ctx(engine, kitchen)
    ctx.confidence = combine(0.1, 0.1, 0.1, engine.rules.thresholds)
    assert run_tree(library.build("t", ctx, {}), ctx, []) == Status.FAILURE
