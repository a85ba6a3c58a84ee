#!/usr/bin/env python3
"""IK solve rate and time, measured the way TRAC-IK's README does: random joint configurations within the
limits -> forward kinematics -> IK back to that pose, from the nominal seed (halfway between the joint
limits) and from a random seed. Success = position error <= 1e-5 m and rotation error <= 1e-5 rad
within the time budget.

    python bench/ik_benchmark.py                     # panda, 10,000 samples, 5 ms and 20 ms budgets
    python bench/ik_benchmark.py --samples 2000 --robot panda
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np
import pinocchio as pin

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from bt_vla.kinematics import IKSolver
from bt_vla.robot import load_robot


def run(robot_name: str, samples: int, budget_ms: float, seed_kind: str, rng_seed: int) -> dict[str, float]:
    robot = load_robot(robot_name)
    solver = IKSolver(robot, tolerance=1e-6, max_iterations=100, restarts=1000, time_budget_ms=budget_ms, seed=1)
    rng = np.random.default_rng(rng_seed)
    nominal = (robot.lower + robot.upper) / 2
    data = robot.model.createData()
    times, ok = [], 0
    for i in range(samples):
        q_true = rng.uniform(robot.lower, robot.upper)
        pin.framesForwardKinematics(robot.model, data, q_true)
        target = robot.base * data.oMf[robot.ee_frame]
        seed = nominal if seed_kind == "nominal" else rng.uniform(robot.lower, robot.upper)
        start = time.perf_counter()
        result = solver.solve(target, seed)
        elapsed = (time.perf_counter() - start) * 1e3
        reached = robot.ee_pose(result.q)
        pos_err = float(np.linalg.norm(reached.translation - target.translation))
        rot_err = float(np.linalg.norm(pin.log3(reached.rotation.T @ target.rotation)))
        if pos_err <= 1e-5 and rot_err <= 1e-5 and elapsed <= budget_ms:
            ok += 1
        times.append(elapsed)
        if samples >= 2000 and (i + 1) % 2000 == 0:
            print(f"  ... {robot_name} {seed_kind} {budget_ms:g} ms: {i + 1}/{samples}", file=sys.stderr)
    times.sort()
    return {
        "rate": ok / samples,
        "mean": statistics.fmean(times),
        "median": times[len(times) // 2],
        "p99": times[min(len(times) - 1, int(0.99 * len(times)))],
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--robot", action="append", help="robot config name (repeatable; default panda)")
    parser.add_argument("--samples", type=int, default=10_000)
    parser.add_argument("--budgets", default="5,20", help="time budgets in ms, comma-separated")
    args = parser.parse_args()
    robots = args.robot or ["panda"]
    budgets = [float(b) for b in args.budgets.split(",")]
    print(f"{'robot':<8} {'seed':<8} {'budget':>6} {'solved':>8} {'mean ms':>8} {'median':>7} {'p99':>7}")
    for robot in robots:
        for budget in budgets:
            for seed_kind in ("nominal", "random"):
                r = run(robot, args.samples, budget, seed_kind, rng_seed=42)
                print(
                    f"{robot:<8} {seed_kind:<8} {budget:>4g}ms {r['rate']:>8.2%} {r['mean']:>8.3f} "
                    f"{r['median']:>7.3f} {r['p99']:>7.3f}",
                    flush=True,
                )
    return 0


if __name__ == "__main__":
    sys.exit(main())
