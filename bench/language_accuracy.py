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

from bt_vla.corpus import load_cases, run_cases, summarize  # noqa: E402


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--corpus", default=str(ROOT / "tests" / "corpus"))
    parser.add_argument("--failures", action="store_true", help="list every case that failed")
    args = parser.parse_args()
    cases = load_cases(args.corpus)
    start = time.perf_counter()
    results = run_cases(cases)
    seconds = time.perf_counter() - start
    summary = summarize(results)
    print(
        f"{summary['cases']} cases in {seconds:.1f} s: accuracy {summary['accuracy']:.1%}, "
        f"over-ask {summary['over_ask']:.1%}, overstep {summary['overstep']:.1%}"
    )
    print(f"{'tag':<16} {'cases':>5} {'accuracy':>9}")
    for tag, accuracy in summary["per_tag"].items():
        print(f"{tag:<16} {summary['tag_counts'][tag]:>5} {accuracy:>9.1%}")
    if args.failures:
        for r in results:
            if not r.ok:
                print(f"FAIL {r.scene}: {r.text!r}: {r.why}")
    return 0 if summary["accuracy"] == 1.0 else 1


if __name__ == "__main__":
    sys.exit(main())
