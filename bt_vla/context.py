"""Per-run state shared by the nodes of one run: the world, the rules, and what the record collects.

This replaces the process-global py_trees blackboard: every run gets a fresh ``RunContext``, so runs
never leak into each other.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pinocchio as pin

from bt_vla.confidence import Confidence
from bt_vla.kinematics import IKSolver
from bt_vla.rulebase import RuleBase
from bt_vla.world import World


@dataclass
class PoseSolution:
    pose: pin.SE3
    q: np.ndarray
    error: float
    object_id: str | None = None
    arm: str | None = None  # which arm's joints ``q`` are
    base: pin.SE3 | None = None  # where the base must stand for ``q`` to reach ``pose`` (None: where it is)
    name: str | None = None
    via: list[np.ndarray] = field(default_factory=list)  # joint waypoints to pass on the way to ``q``


@dataclass
class RunContext:
    world: World
    rules: RuleBase
    solvers: dict[str, IKSolver]  # per arm name
    confidence: Confidence | None = None
    task: str | None = None  # the tree of the step being run (hazard rules name tasks)
    bindings: dict[str, str] = field(default_factory=dict)
    poses: dict[str, PoseSolution] = field(default_factory=dict)
    grasps: dict[str, tuple[tuple[float, ...], Any]] = field(default_factory=dict)  # id -> (position, GraspPlan)
    place_goals: dict[str, list[np.ndarray]] = field(default_factory=dict)  # clear spots, best first
    plan: list[dict[str, Any]] = field(default_factory=list)
    safety: list[dict[str, Any]] = field(default_factory=list)
    reasons: list[str] = field(default_factory=list)
    violation: str | None = None
    failsafe: str | None = None
    errors: list[str] = field(default_factory=list)
    question: str | None = None
    requires_confirmation: bool = False
    ik_ms: float = 0.0
    tick: int = 0

    collision_checkers: dict[tuple, Any] = field(default_factory=dict)  # PathChecker per arm, base, box set
    collision_configs: int = 0  # configurations checked for collisions in this run
    pending_grasp: pin.SE3 | None = None  # the grasp whose paths are being checked
    grasp_failures: dict[str, list[str]] = field(default_factory=dict)  # object -> why no grasp works
    pending_events: list[Any] = field(default_factory=list)  # world events not yet due (sorted by tick)
    events: list[dict[str, Any]] = field(default_factory=list)  # the events that happened, for the record
    action_ticks: list[tuple[int, str, bool, bool]] = field(
        default_factory=list
    )  # (tick, node, estop, after violation)
    violation_tick: int | None = None

    @property
    def solver(self) -> IKSolver:
        """The IK solver of the arm in use."""
        return self.solvers[self.world.arm.arm_name]

    def bound(self, symbol: str) -> str:
        if symbol not in self.bindings:
            raise KeyError(f"symbol {symbol!r} is not grounded yet (add a ground node before this one)")
        return self.bindings[symbol]

    def check(self, name: str, passed: bool, detail: str) -> None:
        """Record a safety check; a failed one is a violation that makes the decision a refusal."""
        entry = {"check": name, "passed": passed, "detail": detail}
        if entry not in self.safety:  # a subtree re-proving what its caller proved adds nothing
            self.safety.append(entry)
        if not passed and self.violation is None:
            self.violation = f"{name}: {detail}"
            self.violation_tick = self.tick
            self.reasons.append(f"refused by safety rule '{name}': {detail}")
