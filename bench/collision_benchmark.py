#!/usr/bin/env python3
"""Collision checks per second: each robot's convex collision model against the boxes of a bundled scene,
at random joint configurations within the limits (the same check every planned path point gets).

    python bench/collision_benchmark.py                 # every bundled robot, 20,000 configurations each
    python bench/collision_benchmark.py --robot panda --configs 5000
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from bt_vla.collision import Box, arm_geometry, path_checker
from bt_vla.robot import load_robot
from bt_vla.rulebase import load_rules
from bt_vla.scene import load_scene

SCENES = {"panda": "kitchen", "ur5": "kitchen", "talos": "talos_table", "tiago": "tiago_far"}
ROOT = Path(__file__).resolve().parent.parent


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--robot", action="append", help="robot (repeatable; default: panda, ur5, talos, tiago)")
    parser.add_argument("--configs", type=int, default=20_000)
    args = parser.parse_args()
    clearance = load_rules().safety.arm_clearance_m
    print("| robot | scene       | bodies x boxes = pairs | load ms | us / config | configs / s | in collision |")
    print("|-------|-------------|------------------------|---------|-------------|-------------|--------------|")
    for name in args.robot or list(SCENES):
        scene = load_scene(ROOT / "scenes" / f"{SCENES[name]}.yaml")
        robot = load_robot(name, scene.robot_base)
        arm = robot.primary
        start = time.perf_counter()
        geometry = arm_geometry(arm)
        load_ms = (time.perf_counter() - start) * 1e3
        boxes = tuple(Box(o.id, o.position, o.size) for o in scene.objects)
        checker = path_checker(arm, boxes, robot.base, clearance)
        rng = np.random.default_rng(0)
        configs = rng.uniform(arm.lower, arm.upper, (args.configs, arm.nq))
        checker.clear_at(configs[0])  # first-call costs out of the measurement
        hits = 0
        start = time.perf_counter()
        for q in configs:
            hits += not checker.clear_at(q)
        elapsed = time.perf_counter() - start
        per = elapsed / args.configs * 1e6
        pairs = f"{len(geometry.moving)} x {len(boxes)} = {len(checker.pairs)}"
        print(
            f"| {name:<5} | {SCENES[name]:<11} | {pairs:<22} | {load_ms:>7.0f} | {per:>11.1f} | "
            f"{args.configs / elapsed:>11,.0f} | {hits / args.configs:>12.1%} |",
            flush=True,
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
