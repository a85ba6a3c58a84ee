#!/usr/bin/env python3
"""Speed-up of learned IK warm starts on a realistic sequence of nearby targets.

Targets are top-down grasps on a table, each a few centimetres from the last (a random walk over
x 0.3-0.7 m, y -0.4-0.4 m, z 0.02-0.3 m, three hand headings), solved from the home posture as the
engine does. The memory is first filled by solving a different walk over the same table (earlier runs),
then it keeps learning during the measured walk. Three ways are timed on the same targets in one run:
no memory, remembered solutions tried after the seed (the engine's default, reproducible), and the
nearest remembered solution tried first.

    python bench/ik_warm_start.py                  # panda, 2,000 training and 2,000 measured targets
    python bench/ik_warm_start.py --robot ur5 --targets 5000
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np
import pinocchio as pin

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from bt_vla.grasp import top_down_rotation
from bt_vla.ik_memory import IKMemory
from bt_vla.kinematics import IKSolver
from bt_vla.robot import Arm, load_arm

HEADINGS = (0.0, np.pi / 4, np.pi / 2)


def table_walk(count: int, rng: np.random.Generator) -> list[pin.SE3]:
    p = np.array([0.5, 0.0, 0.15])
    out = []
    for _ in range(count):
        p = np.clip(p + rng.normal(0.0, 0.03, 3), [0.3, -0.4, 0.02], [0.7, 0.4, 0.3])
        yaw = HEADINGS[rng.integers(len(HEADINGS))]
        out.append(pin.SE3(top_down_rotation(np.array([np.cos(yaw), np.sin(yaw), 0.0])), p.copy()))
    return out


def trained_memory(arm: Arm, walk: list[pin.SE3]) -> IKMemory:
    memory = IKMemory(arm.name, arm.arm_name)
    solver = IKSolver(arm, memory=memory)
    for target in walk:
        solver.solve(target, arm.q_home)
    return memory


def measure(arm: Arm, walk: list[pin.SE3], memory: IKMemory | None, warm_first: bool) -> dict[str, float]:
    solver = IKSolver(arm, memory=memory, warm_first=warm_first)
    times, iterations, solved = [], [], 0
    for target in walk:
        start = time.perf_counter()
        result = solver.solve(target, arm.q_home)
        times.append((time.perf_counter() - start) * 1e3)
        iterations.append(result.iterations)
        solved += result.success
    t = np.array(times)
    return {
        "solved": solved / len(walk),
        "mean": float(t.mean()),
        "p50": float(np.median(t)),
        "p99": float(np.percentile(t, 99)),
        "iterations": float(np.mean(iterations)),
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--robot", default="panda")
    parser.add_argument("--targets", type=int, default=2000, help="targets in the training and the measured walk")
    args = parser.parse_args()
    arm = load_arm(args.robot)
    train = table_walk(args.targets, np.random.default_rng(1))
    walk = table_walk(args.targets, np.random.default_rng(2))
    print(f"{arm.label}: {args.targets} nearby top-down targets, seeded from home", file=sys.stderr)
    rows = [
        ("no memory", measure(arm, walk, None, False)),
        ("memory, after the seed", measure(arm, walk, trained_memory(arm, train), False)),
        ("memory, nearest first", measure(arm, walk, trained_memory(arm, train), True)),
    ]
    base = rows[0][1]
    print("| mode                   | solved  | mean ms | p50 ms | p99 ms | iterations | speed-up (mean / p50) |")
    print("|------------------------|---------|---------|--------|--------|------------|-----------------------|")
    for name, r in rows:
        print(
            f"| {name:<22} | {r['solved']:>7.2%} | {r['mean']:>7.3f} | {r['p50']:>6.3f} | {r['p99']:>6.3f} | "
            f"{r['iterations']:>10.1f} | {base['mean'] / r['mean']:>5.2f}x / {base['p50'] / r['p50']:.2f}x |"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
