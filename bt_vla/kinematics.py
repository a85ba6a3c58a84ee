"""Inverse kinematics on Pinocchio: damped least squares on the SE(3) log error, joint limits enforced,
seeded first and then restarted from random configurations within a time budget.

One ``Data`` per solver, reused across solves. The restart RNG is re-seeded per solve, so the same target
from the same seed always gives the same answer (runs are reproducible).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from bt_vla.robot import Robot


@dataclass(frozen=True)
class IKResult:
    success: bool
    q: np.ndarray
    error: float  # norm of the 6-D log error at the end (m / rad mixed, as Pinocchio's log6)
    position_error: float  # metres
    iterations: int
    restarts: int
    time_ms: float


class IKSolver:
    def __init__(
        self,
        robot: Robot,
        tolerance: float = 1e-6,
        max_iterations: int = 80,
        restarts: int = 8,
        time_budget_ms: float = 20.0,
        seed: int = 7,
    ):
        self.robot = robot
        self.model = robot.model
        self.data = self.model.createData()
        self.frame = robot.ee_frame
        self.tolerance = tolerance
        self.max_iterations = max_iterations
        self.restarts = restarts
        self.time_budget_ms = time_budget_ms
        self.seed = seed
        self._eye6 = np.eye(6)
        self._warm_up()

    def _warm_up(self) -> None:
        """One short descent so first-call costs (BLAS start-up, binding caches) are not billed to a plan."""
        pin.framesForwardKinematics(self.model, self.data, self.robot.q_home)
        nudged = self.data.oMf[self.frame] * pin.SE3(np.eye(3), np.array([0.0, 0.0, 0.01]))
        self._descend(self.robot.q_home.copy(), nudged)
        np.random.default_rng(0).uniform(self.robot.lower, self.robot.upper)

    def solve(self, target_in_scene: pin.SE3, q_seed: np.ndarray) -> IKResult:
        """Solve for the end-effector pose ``target_in_scene`` (scene frame)."""
        start = time.perf_counter()
        target = self.robot.base_inv * target_in_scene
        rng = np.random.default_rng(self.seed)
        best: tuple[float, np.ndarray, int] | None = None
        total_iterations = 0
        attempt = 0
        q0 = np.clip(np.asarray(q_seed, dtype=float), self.robot.lower, self.robot.upper)
        while True:
            q, err, iters = self._descend(q0, target)
            total_iterations += iters
            if best is None or err < best[0]:
                best = (err, q, attempt)
            if err <= self.tolerance:
                break
            attempt += 1
            elapsed = (time.perf_counter() - start) * 1e3
            if attempt > self.restarts or 0 < self.time_budget_ms < elapsed:
                break
            q0 = rng.uniform(self.robot.lower, self.robot.upper)
        err, q, used = best
        pin.framesForwardKinematics(self.model, self.data, q)
        position_error = float(np.linalg.norm(self.data.oMf[self.frame].translation - target.translation))
        return IKResult(
            success=err <= self.tolerance,
            q=q,
            error=float(err),
            position_error=position_error,
            iterations=total_iterations,
            restarts=attempt - 1 if err > self.tolerance else used,  # restarts actually run
            time_ms=(time.perf_counter() - start) * 1e3,
        )

    def _descend(self, q: np.ndarray, target: pin.SE3) -> tuple[np.ndarray, float, int]:
        model, data, frame = self.model, self.data, self.frame
        lower, upper = self.robot.lower, self.robot.upper
        err_norm = np.inf
        for i in range(self.max_iterations):
            pin.framesForwardKinematics(model, data, q)
            current_to_target = data.oMf[frame].actInv(target)
            err = pin.log6(current_to_target).vector
            err_norm = float(np.linalg.norm(err))
            if err_norm <= self.tolerance:
                return q, err_norm, i
            jac = pin.computeFrameJacobian(model, data, q, frame, pin.LOCAL)
            jac = pin.Jlog6(current_to_target.inverse()) @ jac
            damping = 1e-8 + 1e-3 * err_norm * err_norm
            dq = jac.T @ np.linalg.solve(jac @ jac.T + damping * self._eye6, err)
            q = np.clip(pin.integrate(model, q, dq), lower, upper)
        return q, err_norm, self.max_iterations
