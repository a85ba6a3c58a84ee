#!/usr/bin/env python3
"""IK solve rate and time, measured the way TRAC-IK's README does: random joint configurations within the
limits -> forward kinematics -> IK back to that pose, from the nominal seed (halfway between the joint
limits) and from a random seed. Success = position error <= 1e-5 m and rotation error <= 1e-5 rad
(position error alone for position-only targets) within the time budget.

    python bench/ik_benchmark.py                          # panda and ur5, 10,000 samples, 5 and 20 ms
    python bench/ik_benchmark.py --samples 2000 --robot ur5 --budgets 5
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

from bt_vla.kinematics import IKSolver, fk_sample_targets
from bt_vla.robot import load_arm

# TRAC-IK's README, same method, 5 ms budget (its own machine): solve rate and mean time
TRAC_IK = {"panda": (0.9988, 0.37), "ur5": (0.9917, 0.37)}


def run(robot_name: str, samples: int, budget_ms: float, seed_kind: str, position_only: bool) -> dict[str, float]:
    robot = load_arm(robot_name)
    solver = IKSolver(robot, tolerance=1e-6, restarts=1_000_000, time_budget_ms=budget_ms, seed=1)
    rng = np.random.default_rng(42)
    targets = fk_sample_targets(robot, samples, rng)
    nominal = (robot.lower + robot.upper) / 2
    times, ok = [], 0
    for i, (_, target) in enumerate(targets):
        seed = nominal if seed_kind == "nominal" else rng.uniform(robot.lower, robot.upper)
        start = time.perf_counter()
        result = solver.solve(target, seed, position_only=position_only)
        elapsed = (time.perf_counter() - start) * 1e3
        reached = robot.ee_pose(result.q)
        pos_err = float(np.linalg.norm(reached.translation - target.translation))
        rot_err = 0.0 if position_only else float(np.linalg.norm(pin.log3(reached.rotation.T @ target.rotation)))
        if not robot.within_limits(result.q):
            raise AssertionError(f"IK returned joints outside the limits: {result.q}")
        if pos_err <= 1e-5 and rot_err <= 1e-5 and elapsed <= budget_ms:
            ok += 1
        times.append(elapsed)
        if samples >= 5000 and (i + 1) % 5000 == 0:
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
    parser.add_argument("--robot", action="append", help="robot config name (repeatable; default panda and ur5)")
    parser.add_argument("--samples", type=int, default=10_000)
    parser.add_argument("--budgets", default="5,20", help="time budgets in ms, comma-separated")
    parser.add_argument("--seeds", default="nominal,random", help="seed kinds, comma-separated")
    parser.add_argument("--targets", default="pose,position", help="target kinds: pose and/or position")
    args = parser.parse_args()
    robots = args.robot or ["panda", "ur5"]
    budgets = [float(b) for b in args.budgets.split(",")]
    header = f"| {'robot':<6} | {'target':<8} | {'seed':<7} | budget | solved  | mean ms | median | p99   | TRAC-IK |"
    print(header)
    print("|" + "|".join("-" * (len(c)) for c in header.split("|")[1:-1]) + "|")
    for robot in robots:
        for kind in args.targets.split(","):
            for budget in budgets:
                for seed_kind in args.seeds.split(","):
                    r = run(robot, args.samples, budget, seed_kind, position_only=kind == "position")
                    trac = TRAC_IK.get(robot) if (kind, seed_kind, budget) == ("pose", "nominal", 5.0) else None
                    ref = f"{trac[0]:.2%} / {trac[1]:.2f} ms" if trac else "-"
                    print(
                        f"| {robot:<6} | {kind:<8} | {seed_kind:<7} | {budget:>4g}ms | {r['rate']:>7.2%} | "
                        f"{r['mean']:>7.3f} | {r['median']:>6.3f} | {r['p99']:>5.2f} | {ref} |",
                        flush=True,
                    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
