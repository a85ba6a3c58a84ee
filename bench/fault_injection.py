#!/usr/bin/env python3
"""Fault injection: randomised episodes with e-stops, pose jumps, removals, additions, weight changes,
injected exceptions and stalls at random ticks, each checked against the safety invariants (see
bt_vla/fault_injection.py). Prints episodes, faults injected and applied, and the violations found
(there must be none).

    python bench/fault_injection.py                      # 10,000 episodes on the kitchen scene
    python bench/fault_injection.py --episodes 100000 --seed 7
"""

from __future__ import annotations

import argparse
import random
import sys
import time
from collections import Counter
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from bt_vla.engine import Engine
from bt_vla.fault_injection import random_episode, run_episode


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--episodes", type=int, default=10_000)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--scene", default="kitchen")
    args = parser.parse_args()
    engine = Engine()
    scene = engine.load_scene(Path(__file__).resolve().parent.parent / "scenes" / f"{args.scene}.yaml")
    rng = random.Random(args.seed)
    injected, applied, outcomes, violations = Counter(), Counter(), Counter(), []
    start = time.perf_counter()
    for i in range(args.episodes):
        episode = random_episode(rng, scene)
        result = run_episode(engine, scene, episode)
        for event in episode.events:
            injected[event.fault or event.kind] += 1
        for e in result.record.events:
            if not e["what"].startswith(("not applied", "skipped")):
                applied[e["event"]] += 1
        outcomes[f"{result.record.decision}/{result.record.outcome}"] += 1
        violations += [f"episode {i}: {v}" for v in result.violations]
        if (i + 1) % 10_000 == 0:
            print(f"  ... {i + 1}/{args.episodes}", file=sys.stderr)
    elapsed = time.perf_counter() - start
    print(f"episodes            {args.episodes} ({elapsed:.1f} s, {elapsed / args.episodes * 1e3:.2f} ms each)")
    print(
        f"faults injected     {sum(injected.values())}: " + ", ".join(f"{k} {v}" for k, v in sorted(injected.items()))
    )
    print(f"applied mid-run     {sum(applied.values())}: " + ", ".join(f"{k} {v}" for k, v in sorted(applied.items())))
    print("outcomes            " + ", ".join(f"{k} {v}" for k, v in sorted(outcomes.items())))
    print(f"violations found    {len(violations)}")
    for v in violations[:20]:
        print(f"  {v}")
    return 1 if violations else 0


if __name__ == "__main__":
    sys.exit(main())
