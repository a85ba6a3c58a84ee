"""Base class of every bt_vla leaf: exceptions become FAILURE of that node, never escape ``tick()``.

py_trees lets an exception in ``update()`` propagate out of ``tick()`` and leaves the tree RUNNING; here
it is caught, recorded with the node's path, and the node fails so the tree's fail-safe fallback runs.
"""

from __future__ import annotations

from typing import Any

import py_trees
from py_trees.common import Status

from bt_vla.context import RunContext


class Leaf(py_trees.behaviour.Behaviour):
    node_type = "leaf"

    def __init__(self, name: str, ctx: RunContext | None, **params: Any):
        super().__init__(name=name)
        self.ctx: RunContext = ctx  # type: ignore[assignment]  (None only when built for display)
        self.params = params
        self.path = name
        self._start_error: BaseException | None = None

    # py_trees hooks -----------------------------------------------------------------------------
    def initialise(self) -> None:
        self._start_error = None
        try:
            self.start()
        except Exception as exc:
            self._start_error = exc

    def update(self) -> Status:
        if self._start_error is not None:
            return self._contain(self._start_error)
        try:
            return self.step()
        except Exception as exc:
            return self._contain(exc)

    # to override --------------------------------------------------------------------------------
    def start(self) -> None:
        """Called when the node starts (or restarts) running."""

    def step(self) -> Status:
        raise NotImplementedError

    # helpers -----------------------------------------------------------------------------------
    def succeed(self, message: str = "") -> Status:
        self.feedback_message = message
        return Status.SUCCESS

    def fail(self, message: str) -> Status:
        self.feedback_message = message
        return Status.FAILURE

    def running(self, message: str = "") -> Status:
        self.feedback_message = message
        return Status.RUNNING

    def _contain(self, exc: BaseException) -> Status:
        text = f"exception in {self.path}: {type(exc).__name__}: {exc}"
        if self.ctx is not None:
            self.ctx.errors.append(text)
            self.ctx.reasons.append(text)
        return self.fail(text)

    def object_for(self, symbol: str):
        return self.ctx.world.object(self.ctx.bound(symbol))
