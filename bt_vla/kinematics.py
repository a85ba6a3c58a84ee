"""Inverse kinematics on Pinocchio: Newton steps on the SE(3) log error (or the position error alone),
joint limits kept by an active set, stalled descents restarted from random configurations.

Why it is shaped like this (measured in ``bench/ik_benchmark.py``):

- Each iteration is one ``computeJointJacobians`` pass plus a 6x6 Cholesky solve; Python overhead
  dominates, so the loop is kept to the few calls that matter and ``Data`` is reused.
- Clamping a Newton step at a joint limit stalls the descent; instead a joint whose step would leave
  its range is dropped from the Jacobian for that step, so the other joints make up for it.
- Joints whose range spans a full turn (the UR5's) wrap around instead of stopping at the limit.
- A descent that stops improving is abandoned early and restarted from a random configuration; the
  restart RNG is re-seeded per solve, so the same target from the same seed gives the same answer.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass

import eigenpy
import numpy as np
import pinocchio as pin

from bt_vla.ik_memory import IKMemory
from bt_vla.robot import Arm

_TWO_PI = 2.0 * math.pi
_RESTART_TABLE = 1024  # random restart seeds drawn once per solver: drawing them per solve costs more than a step


@dataclass(frozen=True)
class IKResult:
    success: bool
    q: np.ndarray
    error: float  # norm of the residual: 6-D log error (full pose) or metres (position only)
    position_error: float  # metres
    iterations: int
    restarts: int  # random restarts run (warm-start seeds are not counted)
    time_ms: float
    seed_used: str = "seed"  # "seed", "warm" (a remembered solution) or "random"
    rejected: int = 0  # solutions found but refused by ``accept`` (e.g. in collision)


class IKSolver:
    """IK for one arm; targets are given in the scene frame."""

    def __init__(
        self,
        robot: Arm,
        tolerance: float = 1e-6,
        max_iterations: int = 30,
        restarts: int = 30,
        time_budget_ms: float = 0.0,
        seed: int = 7,
        damping: float = 0.1,
        stall_ratio: float = 0.9,
        stall_iterations: int = 2,
        memory: IKMemory | None = None,
        warm_first: bool = False,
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
        self.damping = damping
        self.stall_ratio = stall_ratio
        self.stall_iterations = stall_iterations
        self.memory = memory  # warm starts: remembered solutions near the target
        self.warm_first = warm_first  # try the nearest remembered solution before the seed (fastest)
        self.lower = robot.lower.copy()
        self.upper = robot.upper.copy()
        self._wraps = (self.upper - self.lower) >= _TWO_PI - 1e-6
        self._restart_seeds = restart_seeds(self.lower, self.upper, _RESTART_TABLE, seed)
        if self.model.nq != self.model.nv:
            raise ValueError(f"{robot.name}: IK needs a model whose configuration is a plain joint vector")
        self._warm_up()

    def _warm_up(self) -> None:
        """One short solve so first-call costs (BLAS start-up, binding caches) are not billed to a plan."""
        q = self.robot.q_home.copy()
        pin.framesForwardKinematics(self.model, self.data, q)
        nudged = self.data.oMf[self.frame] * pin.SE3(np.eye(3), np.array([0.0, 0.0, 0.01]))
        self._descend(q, nudged, False)
        self._descend(q, nudged, True)

    def solve(
        self,
        target_in_scene: pin.SE3,
        q_seed: np.ndarray,
        position_only: bool = False,
        warm_seeds: Iterable[np.ndarray] = (),
        time_budget_ms: float | None = None,
        base: pin.SE3 | None = None,
        accept: Callable[[np.ndarray], bool] | None = None,
    ) -> IKResult:
        """Solve for the end-effector pose ``target_in_scene``; with ``position_only`` the hand's
        orientation is free. ``warm_seeds`` are tried after ``q_seed`` and before random restarts; ``base``
        solves for the robot standing somewhere else (a planned base move); ``accept`` can refuse a
        solution (a configuration in collision), and the search goes on from the next seed."""
        start = time.perf_counter()
        budget = self.time_budget_ms if time_budget_ms is None else time_budget_ms
        deadline = start + budget / 1e3 if budget > 0 else math.inf
        target = (base.inverse() if base is not None else self.robot.base_inv) * target_in_scene
        seeds: list[tuple[str, np.ndarray]] = [("seed", np.asarray(q_seed, dtype=float))]
        seeds += [("warm", np.asarray(w, dtype=float)) for w in warm_seeds]
        memory = self.memory if not position_only else None
        if memory is not None and self.warm_first:
            seeds[:0] = [("warm", w) for w in memory.seeds(target, 1)]
        best_err, best_q, best_kind = math.inf, seeds[0][1], "seed"
        iterations = restarts = rejected = 0
        attempt = 0
        while True:
            if attempt == len(seeds) and memory is not None and not self.warm_first:
                seeds += [("warm", w) for w in memory.seeds(target)]  # looked up only once the seed failed
                memory = None
            if attempt < len(seeds):
                kind, q0 = seeds[attempt]
                q0 = q0.clip(self.lower, self.upper)
            else:
                if restarts >= self.restarts:
                    break
                kind, q0 = "random", self._restart_seeds[restarts % _RESTART_TABLE]
                restarts += 1
            attempt += 1
            q, err, used, solved = self._descend(q0, target, position_only, deadline)
            iterations += used
            if solved and accept is not None and not accept(q):
                rejected += 1  # reaches the pose, but e.g. the elbow would be in the table: keep looking
                continue
            if err < best_err:
                best_err, best_q, best_kind = err, q, kind
            if solved or time.perf_counter() > deadline:
                break
        if self.memory is not None and not position_only and best_err <= self.tolerance:
            self.memory.remember(target, best_q)  # in the base frame: still valid after the base moves
            self.memory.hits += best_kind == "warm"
        pin.framesForwardKinematics(self.model, self.data, best_q)
        gap = self.data.oMf[self.frame].translation - target.translation
        position_error = math.sqrt(float(gap.dot(gap)))
        return IKResult(
            success=best_err <= self.tolerance,
            q=best_q,
            error=float(best_err),
            position_error=position_error,
            iterations=iterations,
            restarts=restarts,
            time_ms=(time.perf_counter() - start) * 1e3,
            seed_used=best_kind,
            rejected=rejected,
        )

    def _descend(
        self, q: np.ndarray, target: pin.SE3, position_only: bool, deadline: float = math.inf
    ) -> tuple[np.ndarray, float, int, bool]:
        """One damped Newton descent from ``q``: (q, residual norm, iterations, solved)."""
        model, data, frame = self.model, self.data, self.frame
        lower, upper = self.lower, self.upper
        wraps = self._wraps if self._wraps.any() else None
        tol2 = self.tolerance * self.tolerance
        stall_ratio, stall_limit = self.stall_ratio * self.stall_ratio, self.stall_iterations
        damping = self.damping
        target_p = target.translation
        rows = 3 if position_only else 6
        ref = pin.LOCAL_WORLD_ALIGNED if position_only else pin.LOCAL
        err2 = prev = math.inf
        stalled = 0
        i = self.max_iterations
        clock = time.perf_counter
        for i in range(self.max_iterations):
            pin.computeJointJacobians(model, data, q)
            placement = pin.updateFramePlacement(model, data, frame)
            if position_only:
                err = target_p - placement.translation
            else:
                offset = placement.actInv(target)
                err = pin.log6(offset).vector
            err2 = float(err.dot(err))
            if err2 <= tol2:
                return q, math.sqrt(err2), i, True
            if err2 > stall_ratio * prev:
                stalled += 1
                if stalled > stall_limit:
                    return q, math.sqrt(err2), i + 1, False
            else:
                stalled = 0
            prev = min(prev, err2)
            if clock() > deadline:
                return q, math.sqrt(err2), i + 1, False
            jac = pin.getFrameJacobian(model, data, frame, ref)  # a fresh array: safe to edit below
            if position_only:
                jac = jac[:3]
            elif err2 > 1e-6:  # near the goal Jlog6 is the identity to first order: skip it
                jac = pin.Jlog6(offset) @ jac
            normal = jac @ jac.T
            normal.flat[:: rows + 1] += damping * err2 + 1e-12
            q_next = q + jac.T @ eigenpy.LLT(normal).solve(err)
            clipped = q_next.clip(lower, upper)
            outside = clipped != q_next
            if outside.any():
                if wraps is not None and (outside & wraps).any():  # a full-turn joint goes round
                    wrap = outside & wraps
                    q_next[wrap] = lower[wrap] + np.mod(q_next[wrap] - lower[wrap], _TWO_PI)
                    clipped = q_next.clip(lower, upper)
                    outside = clipped != q_next
                if outside.any():  # active set: joints that would leave their range sit this step out
                    jac[:, outside] = 0.0
                    normal = jac @ jac.T
                    normal.flat[:: rows + 1] += damping * err2 + 1e-12
                    clipped = (q + jac.T @ eigenpy.LLT(normal).solve(err)).clip(lower, upper)
            q_next = clipped
            q = q_next
        return q, math.sqrt(err2), self.max_iterations, False


_PRIMES = (2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53, 59, 61, 67, 71, 73, 79, 83, 89, 97)


def restart_seeds(lower: np.ndarray, upper: np.ndarray, count: int, seed: int) -> np.ndarray:
    """Restart configurations spread evenly over the joint box: a Halton sequence with a random shift.
    The first restarts of a hard target then land in different regions, not in clumps as uniform
    random draws do."""
    n = len(lower)
    if n > len(_PRIMES):
        return np.random.default_rng(seed).uniform(lower, upper, (count, n))
    points = np.empty((count, n))
    for j, base in enumerate(_PRIMES[:n]):
        for i in range(count):
            f, k, x = 1.0, i + 1, 0.0
            while k:
                f /= base
                x += f * (k % base)
                k //= base
            points[i, j] = x
    shift = np.random.default_rng(seed).uniform(0.0, 1.0, n)
    return lower + np.mod(points + shift, 1.0) * (upper - lower)


def fk_sample_targets(robot: Arm, count: int, rng: np.random.Generator) -> Sequence[tuple[np.ndarray, pin.SE3]]:
    """Random joint configurations within the limits and their hand poses (scene frame): the TRAC-IK
    benchmark's targets, also used by the tests."""
    data = robot.model.createData()
    out = []
    for _ in range(count):
        q = rng.uniform(robot.lower, robot.upper)
        pin.framesForwardKinematics(robot.model, data, q)
        out.append((q, robot.base * data.oMf[robot.ee_frame]))
    return out
