"""Tick a built tree on the run's clock until it ends, and keep the trace of every status change.

Anything that escapes a node (a bug, not a modelled failure) is caught here too: the tree is halted,
its fail-safe branch is ticked on its own, and the error is recorded with the tick it happened on.
"""

from __future__ import annotations

import time

import py_trees
from py_trees.common import Status

from bt_vla.clock import WallClock
from bt_vla.context import RunContext


def run_tree(root: py_trees.behaviour.Behaviour, ctx: RunContext, trace: list[dict]) -> Status:
    clock = ctx.world.clock
    last: dict[int, tuple[Status, str]] = {}
    max_ticks = ctx.rules.motion.max_ticks
    watchdog = ctx.rules.motion.watchdog_s
    for _ in range(max_ticks):
        ctx.tick += 1
        _apply_events(ctx, trace)
        started = time.perf_counter()
        try:
            for node in root.tick():
                _note(node, ctx.tick, last, trace)
        except Exception as exc:
            message = f"exception while ticking {root.name}: {type(exc).__name__}: {exc}"
            ctx.errors.append(message)
            ctx.reasons.append(message)
            trace.append(
                {
                    "tick": ctx.tick,
                    "node": getattr(root, "path", root.name),
                    "status": "FAILURE",
                    "message": message,
                }
            )
            return _fail_safe(root, ctx, last, trace)
        spent = time.perf_counter() - started
        if spent > watchdog and root.status == Status.RUNNING:
            detail = (
                f"tick {ctx.tick} took {spent * 1e3:.0f} ms of wall time, over the {watchdog * 1e3:.0f} ms watchdog"
            )
            ctx.check("watchdog", False, detail)
            trace.append(
                {"tick": ctx.tick, "node": getattr(root, "path", root.name), "status": "FAILURE", "message": detail}
            )
            return _fail_safe(root, ctx, last, trace)
        clock.advance()
        if isinstance(clock, WallClock):  # real time: one tick per tick_s of wall time
            time.sleep(max(0.0, ctx.rules.motion.tick_s - (time.perf_counter() - started)))
        if root.status in (Status.SUCCESS, Status.FAILURE):
            return root.status
    ctx.reasons.append(f"halted: {root.name} was still running after {max_ticks} ticks")
    return _fail_safe(root, ctx, last, trace)


def _apply_events(ctx: RunContext, trace: list[dict]) -> None:
    """Events due at this tick happen before the tree is ticked, so the guards see them in this tick."""
    while ctx.pending_events and ctx.pending_events[0].tick <= ctx.tick:
        event = ctx.pending_events.pop(0)
        what = ctx.world.apply(event)
        ctx.events.append({"tick": ctx.tick, "event": event.kind, "what": what})
        trace.append({"tick": ctx.tick, "node": "world", "status": "EVENT", "message": what})


def _fail_safe(root, ctx: RunContext, last, trace) -> Status:
    root.stop(Status.INVALID)
    if root.children:
        ctx.tick += 1
        _apply_events(ctx, trace)
        try:
            for node in root.children[-1].tick():
                _note(node, ctx.tick, last, trace)
        except Exception as exc:
            ctx.errors.append(f"fail-safe raised {type(exc).__name__}: {exc}")
        ctx.world.clock.advance()
    ctx.failsafe = ctx.failsafe or "hold_position"
    return Status.FAILURE


def _note(node, tick: int, last: dict, trace: list[dict]) -> None:
    state = (node.status, node.feedback_message)
    if node.status == Status.INVALID or last.get(id(node)) == state:
        return
    last[id(node)] = state
    trace.append(
        {
            "tick": tick,
            "node": getattr(node, "path", node.name),
            "status": node.status.name,
            "message": node.feedback_message,
        }
    )
