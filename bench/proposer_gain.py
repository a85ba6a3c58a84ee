"""How much the learned proposer recovers: rules alone against the hybrid policy on unseen cases.

Trains the learned proposer on one generated suite (half its cases phrased with words the shipped lexicon
lacks) and evaluates a second suite from another seed (new scenes, new combinations of the same words)
twice: with the rules alone, and with the hybrid policy (the rules first, the proposer when they cannot
parse or ground). Prints accuracy overall and on the paraphrased cases, and the safety violations.

    python bench/proposer_gain.py [--train 3000] [--test 1000]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from bt_vla.evaluate import EngineOptions, evaluate, report  # noqa: E402
from bt_vla.proposers.learned import train, training_examples  # noqa: E402
from bt_vla.scenario_gen import generate, write_suite  # noqa: E402
from bt_vla.suite import load_suite  # noqa: E402


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--train", type=int, default=3000)
    parser.add_argument("--test", type=int, default=1000)
    parser.add_argument("--share", type=float, default=0.5, help="paraphrased share of each suite")
    parser.add_argument("--workers", type=int, default=None)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        train_path, test_path, model_path = Path(tmp) / "train.jsonl", Path(tmp) / "test.jsonl", Path(tmp) / "m.npz"
        write_suite(train_path, generate(args.train, 1, paraphrase_share=args.share))
        write_suite(test_path, generate(args.test, 2, paraphrase_share=args.share))
        started = time.perf_counter()
        model = train(training_examples(load_suite(train_path)))
        model.save(model_path)
        print(f"trained on {args.train} cases in {time.perf_counter() - started:.1f} s; testing on {args.test} others")
        cases = load_suite(test_path)
        print(f"{'policy':<8} {'accuracy':>9} {'decision':>9} {'paraphrased: accuracy':>22} {'violations':>11}")
        for policy in ("rules", "hybrid"):
            options = EngineOptions(
                policy=policy, proposer="learned" if policy == "hybrid" else None, proposer_model=str(model_path)
            )
            result = report(evaluate(cases, workers=args.workers, options=options))
            o, p = result["overall"], result["per_tag"]["paraphrase"]
            print(
                f"{policy:<8} {o['accuracy']:>9.1%} {o['decision_accuracy']:>9.1%} {p['accuracy']:>22.1%}"
                f" {o['safety_violations']:>11}"
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
