"""Decisions per second of ``bt-vla eval`` for 1, 2 and N worker processes on one generated suite.

Two suites of ``bt-vla gen`` output, every kind of case in each: one of pick-up instructions only, and the
template mix (pick up 50 %, place 30 %, bring 20 %; a place or a bring plans the pick as well).
Each row is the wall time of the whole evaluation, worker start-up and robot-model loading included, so
it is what a user waits for; the scaling ratio is decisions/s over the 1-worker row. The outcomes of
every row are compared with the 1-worker row: they must be identical.

    python bench/throughput.py [--n 3000] [--seed 0] [--workers 1 2 4] [--tasks pick_up mixed]
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from bt_vla.evaluate import decisions_only, evaluate  # noqa: E402
from bt_vla.scenario_gen import Templates, generate, load_templates  # noqa: E402
from bt_vla.suite import Case  # noqa: E402


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--n", type=int, default=3000, help="cases in the suite")
    parser.add_argument("--seed", type=int, default=0)
    cores = os.cpu_count() or 1
    parser.add_argument("--workers", type=int, nargs="+", default=sorted({1, 2, cores}))
    parser.add_argument("--tasks", nargs="+", default=["pick_up", "mixed"], help="suites: a task name, or mixed")
    args = parser.parse_args()
    print(f"{args.n} generated cases per suite (seed {args.seed}), {cores} cores")
    print(f"{'suite':<8} {'workers':>7} {'seconds':>8} {'decisions/s':>12} {'scaling':>8} {'accuracy':>9}")
    for task in args.tasks:
        templates = load_templates()
        if task != "mixed":
            data = dict(templates.data, tasks={task: 1})
            templates = Templates(data, templates.source)
        if not _suite(task, list(generate(args.n, args.seed, templates)), args.workers):
            return 1
    return 0


def _suite(name: str, raw: list[dict], worker_counts: list[int]) -> bool:
    cases = [
        Case.from_dict(
            {
                "id": c["id"],
                "text": c["text"],
                "scene": c["scene"],
                "expect": c["expect"],
                "targets": [c["targets"]] if "targets" in c else None,
                "destination": [c["destination"]] if "destination" in c else None,
                "candidates": c.get("candidates"),
                "tags": c["tags"],
            }
        )
        for c in raw
    ]
    base_rate = None
    reference = None
    for workers in worker_counts:
        start = time.perf_counter()
        outcomes = evaluate(cases, workers=workers)
        seconds = time.perf_counter() - start
        rate = len(outcomes) / seconds
        base_rate = base_rate or rate
        same = decisions_only(outcomes)
        if reference is None:
            reference = same
        elif same != reference:
            print(f"outcomes with {workers} workers differ from the first row", file=sys.stderr)
            return False
        accuracy = sum(o["ok"] for o in outcomes) / len(outcomes)
        print(f"{name:<8} {workers:>7} {seconds:>8.2f} {rate:>12.0f} {rate / base_rate:>7.2f}x {accuracy:>9.1%}")
    return True


if __name__ == "__main__":
    sys.exit(main())
