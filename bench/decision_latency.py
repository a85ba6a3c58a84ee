#!/usr/bin/env python3
"""In-process time per decision (parse + ground + IK + tree run) on scenes/kitchen.yaml.

The robot model is loaded once (as a long-running process would); every run builds a fresh world, clock
and tree. Prints p50 / p90 / p99 / mean per instruction and writes nothing else.

    python bench/decision_latency.py            # 1,000 runs per instruction
    python bench/decision_latency.py --runs 200
"""

from __future__ import annotations

import argparse
import platform
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from bt_vla.engine import Engine

INSTRUCTIONS = [
    "pick up the red cup",
    "put the red cup on the tray",
    "bring me the blue bottle",
    "pick up the cup",  # ambiguous: the clarify tree
]


def percentile(sorted_values: list[float], q: float) -> float:
    index = min(len(sorted_values) - 1, max(0, round(q / 100 * (len(sorted_values) - 1))))
    return sorted_values[index]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runs", type=int, default=1000, help="decisions per instruction (default 1000)")
    parser.add_argument("--scene", default=str(Path(__file__).resolve().parent.parent / "scenes" / "kitchen.yaml"))
    args = parser.parse_args()

    engine = Engine()
    scene = engine.load_scene(args.scene)
    print(f"python {platform.python_version()} on {platform.machine()}, {args.runs} runs per instruction")
    print(f"{'instruction':<32} {'decision':<22} {'p50 ms':>7} {'p90 ms':>7} {'p99 ms':>7} {'mean ms':>8}")
    for instruction in INSTRUCTIONS:
        record = engine.run(instruction, scene)  # warm-up: first-call costs are not part of a decision
        times = []
        for i in range(args.runs):
            start = time.perf_counter()
            engine.run(instruction, scene)
            times.append((time.perf_counter() - start) * 1e3)
            if args.runs >= 500 and (i + 1) % 500 == 0:
                print(f"  ... {instruction!r}: {i + 1}/{args.runs}", file=sys.stderr)
        times.sort()
        print(
            f"{instruction:<32} {record.decision:<22} {percentile(times, 50):7.2f} {percentile(times, 90):7.2f} "
            f"{percentile(times, 99):7.2f} {statistics.fmean(times):8.2f}"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
