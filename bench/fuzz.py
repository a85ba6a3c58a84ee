#!/usr/bin/env python3
"""Fuzz the inputs: mutated scenes, trees, rule files, robot configs, event files and instructions
(bt_vla/fuzz.py). Every case must load or be refused with a message naming the file, in bounded time.
Prints cases, findings (must be 0) and the time per case.

    python bench/fuzz.py                     # 10,000 cases
    python bench/fuzz.py --cases 50000 --seed 3
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from bt_vla.fuzz import run_fuzz


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--cases", type=int, default=10_000)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    start = time.perf_counter()
    cases, findings, _ = run_fuzz(args.cases, args.seed)
    elapsed = time.perf_counter() - start
    print(f"cases       {cases} ({elapsed:.1f} s, {elapsed / cases * 1e3:.2f} ms each)")
    print(f"findings    {len(findings)}")
    for f in findings[:30]:
        print(f"  {f.kind}: {f.mutation}: {f.problem}")
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
