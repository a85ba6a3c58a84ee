#!/usr/bin/env python3
"""Language accuracy on the corpus (tests/corpus/language.yaml): per-tag accuracy, the over-ask rate
(asked when it should have acted) and the overstep rate (acted when it should have asked or refused).

    python bench/language_accuracy.py [--corpus FILE] [--failures]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from bt_vla.evaluate import evaluate, report  # noqa: E402
from bt_vla.suite import load_suite  # noqa: E402


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--corpus", default=str(ROOT / "tests" / "corpus"))
    parser.add_argument("--failures", action="store_true", help="list every case that failed")
    args = parser.parse_args()
    cases = load_suite(args.corpus)
    start = time.perf_counter()
    outcomes = evaluate(cases, workers=1)
    seconds = time.perf_counter() - start
    result = report(outcomes)
    overall = result["overall"]
    print(
        f"{overall['cases']} cases in {seconds:.1f} s: accuracy {overall['accuracy']:.1%}, "
        f"over-ask {overall['over_ask']:.1%}, overstep {overall['overstep']:.1%}"
    )
    print(f"{'tag':<16} {'cases':>5} {'accuracy':>9}")
    for tag, scores in result["per_tag"].items():
        print(f"{tag:<16} {scores['cases']:>5} {scores['accuracy']:>9.1%}")
    if args.failures:
        for o in outcomes:
            if not o["ok"]:
                print(f"FAIL {o['id']}: {o.get('why') or o.get('error')}")
    return 0 if overall["accuracy"] == 1.0 else 1


if __name__ == "__main__":
    sys.exit(main())
