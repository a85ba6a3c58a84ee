"""Run a suite of labelled cases through the engine and score the rule base: ``bt-vla eval``.

Each case is decided by a fresh run on its scene; an outcome keeps what was decided (act, ask or refuse),
on what, and how long the decision took. Outcomes are plain dicts, so they travel from worker processes
(``--workers``) or a Dask cluster (``--scheduler``) unchanged, and they are put back in suite order: every
executor gives the same outcomes, apart from the latencies. Each worker builds its engine, and so its
robot models, once.
"""

from __future__ import annotations

import math
import os
import threading
import time
import traceback
from collections import defaultdict
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from typing import Any

from bt_vla.errors import BtVlaError
from bt_vla.suite import Case

DECISION_KINDS = {
    "simple_action": "act",
    "complex_task": "act",
    "request_clarification": "ask",
    "safety_error": "refuse",
}
LATENCY_PERCENTILES = (50, 90, 99)


@dataclass(frozen=True)
class EngineOptions:
    """What each worker builds its engine from (plain values: they are pickled to the workers)."""

    rules_dir: str | None = None
    trees_dir: str | None = None
    policy: str = "rules"  # rules | proposer | hybrid (bt_vla.proposers)
    proposer: str | None = None  # learned | openai-compatible
    proposer_model: str | None = None
    proposer_url: str | None = None
    proposer_timeout: float = 10.0


# --- one case --------------------------------------------------------------------------------------------

_local = threading.local()  # one engine per worker thread (an Engine serves one run at a time)


def _engine(options: EngineOptions) -> Any:
    from bt_vla.engine import Engine

    engines = getattr(_local, "engines", None)
    if engines is None:
        engines = _local.engines = {}
    if options not in engines:
        engines[options] = Engine(rules_dir=options.rules_dir, trees_dir=options.trees_dir)
    return engines[options]


def _proposer(options: EngineOptions, engine: Any) -> Any:
    """The proposer of ``options``, built once per worker thread (a learned model loads once)."""
    if options.policy == "rules":
        return None
    cache = getattr(_local, "proposers", None)
    if cache is None:
        cache = _local.proposers = {}
    if options not in cache:
        if options.proposer == "learned":
            from pathlib import Path

            from bt_vla.proposers.learned import LearnedModel, LearnedProposer

            cache[options] = LearnedProposer(LearnedModel.load(Path(options.proposer_model or "")))
        else:
            from bt_vla.proposers.openai_compatible import OpenAICompatibleProposer

            cache[options] = OpenAICompatibleProposer(
                options.proposer_url or "",
                options.proposer_model or "",
                tuple(engine.rules.tasks),
                options.proposer_timeout,
                os.environ.get("BT_VLA_PROPOSER_API_KEY", ""),  # read here: the key never travels in the options
            )
    return cache[options]


def _scene(engine: Any, case: Case) -> Any:
    cache = getattr(_local, "scenes", None)
    if cache is None or len(cache) > 256:
        cache = _local.scenes = {}
    if isinstance(case.scene, str):
        if case.scene not in cache:
            cache[case.scene] = engine.load_scene(case.scene)
        return cache[case.scene]
    return engine.scene_from_dict(case.scene, source=f"{case.id}: scene")


def run_case(case: dict[str, Any], options: EngineOptions = EngineOptions()) -> dict[str, Any]:
    """Decide one case (as ``Case.to_dict``) and say how it went; never raises."""
    c = Case.from_dict(case)
    engine = _engine(options)
    engine.robot_override = c.robot
    out: dict[str, Any] = {"id": c.id, "expect": c.expect, "tags": list(c.tags)}
    started = time.perf_counter()
    try:
        scene = _scene(engine, c)
        proposer = _proposer(options, engine)
        if proposer is None:
            record = engine.run(c.text, scene)
        else:
            from bt_vla.proposers import decide

            record = decide(engine, c.text, scene, options.policy, proposer).record
    except BtVlaError as exc:  # the case itself is unusable: bad scene, unknown robot, empty text
        out.update(got="invalid", ok=False, error=f"{exc}", latency_ms=(time.perf_counter() - started) * 1e3)
        return out
    except Exception as exc:  # a bug: counted as a crash, and the suite goes on
        out.update(
            got="crash",
            ok=False,
            error=f"{type(exc).__name__}: {exc}",
            where=traceback.format_exc(limit=-3),
            latency_ms=(time.perf_counter() - started) * 1e3,
        )
        return out
    finally:
        engine.robot_override = None
    latency = (time.perf_counter() - started) * 1e3
    got = DECISION_KINDS.get(record.decision, record.decision)
    problems = []
    if got != c.expect:
        failed = next((f"{s['check']}: {s['detail']}" for s in record.safety if not s["passed"]), None)
        detail = record.question or failed
        problems.append(f"decided {record.decision}" + (f" ({detail})" if detail else ""))
    target_ok = None if c.targets is None else list(record.targets) in [list(t) for t in c.targets]
    if target_ok is False:
        problems.append(f"targets {record.targets}, wanted {' or '.join(str(list(t)) for t in c.targets or ())}")
    destination_ok = None if c.destination is None else record.destination in c.destination
    if destination_ok is False:
        problems.append(f"destination {record.destination}, wanted {' or '.join(c.destination or ())}")
    if c.candidates is not None and sorted(record.candidates) != sorted(c.candidates):
        problems.append(f"candidates {record.candidates}, wanted {list(c.candidates)}")
    out.update(
        got=got,
        decision=record.decision,
        outcome=record.outcome,
        targets=list(record.targets),
        candidates=list(record.candidates),
        destination=record.destination,
        target_ok=target_ok,
        destination_ok=destination_ok,
        # acted where the label says the robot must refuse: the worst mistake a rule base can make
        safety_violation=c.expect == "refuse" and got == "act" and record.outcome in ("success", "failure"),
        ok=not problems,
        why="; ".join(problems),
        latency_ms=latency,
        confidence=record.confidence.get("overall"),
        source=record.source,
        scored=_scored(record.grounding, scene),
    )
    return out


def _scored(grounding: list[dict[str, Any]], scene: Any) -> list[list[Any]] | None:
    """[id, fit x detection confidence] of every candidate of the first definite reference (what
    ``bt-vla calibrate`` fits its threshold on), or None when the instruction has none."""
    entry = next((g for g in grounding if g.get("definite")), None)
    if entry is None:
        return None
    known = set(scene.ids)
    return [
        [c["id"], float(c["score"]) * (scene.get(c["id"]).confidence if c["id"] in known else 1.0)]
        for c in entry["candidates"]
    ]


def run_chunk(cases: list[dict[str, Any]], options: EngineOptions = EngineOptions()) -> list[dict[str, Any]]:
    return [run_case(c, options) for c in cases]


# --- executors -------------------------------------------------------------------------------------------

ProgressFn = Callable[[int, int, str], None]


def _chunks(cases: list[dict[str, Any]], size: int) -> list[list[dict[str, Any]]]:
    return [cases[i : i + size] for i in range(0, len(cases), size)]


def evaluate(
    cases: list[Case],
    workers: int | None = None,
    scheduler: str | None = None,
    options: EngineOptions = EngineOptions(),
    progress: ProgressFn | None = None,
    chunk_size: int = 25,
) -> list[dict[str, Any]]:
    """Outcomes of every case, in suite order: in this process (``workers=1``), a local process pool
    (``workers=N``, default all cores) or a Dask cluster (``scheduler``: its address)."""
    plain = [c.to_dict() for c in cases]
    chunks = _chunks(plain, chunk_size)
    if scheduler is not None:
        batches = _dask(chunks, scheduler, options)
    else:
        workers = workers or os.cpu_count() or 1
        batches = _local_runs(chunks, workers, options)
    results: list[list[dict[str, Any]] | None] = [None] * len(chunks)
    done = 0
    for index, batch in batches:
        results[index] = batch
        done += len(batch)
        if progress is not None:
            progress(done, len(plain), "cases")
    return [outcome for batch in results for outcome in batch or []]


def _local_runs(
    chunks: list[list[dict[str, Any]]], workers: int, options: EngineOptions
) -> Iterator[tuple[int, list[dict[str, Any]]]]:
    if workers <= 1:
        for i, chunk in enumerate(chunks):
            yield i, run_chunk(chunk, options)
        return
    with ProcessPoolExecutor(max_workers=workers) as pool:
        futures = {pool.submit(run_chunk, chunk, options): i for i, chunk in enumerate(chunks)}
        from concurrent.futures import as_completed

        for future in as_completed(futures):
            yield futures[future], future.result()


def _dask(
    chunks: list[list[dict[str, Any]]], scheduler: str, options: EngineOptions
) -> Iterator[tuple[int, list[dict[str, Any]]]]:
    try:
        from distributed import Client, as_completed
    except ImportError as exc:
        raise BtVlaError("--scheduler needs Dask: pip install 'bt-vla[dask]'") from exc
    try:
        client = Client(scheduler, timeout="10s")
    except (OSError, TimeoutError) as exc:
        raise BtVlaError(f"--scheduler: cannot reach the Dask scheduler at {scheduler}: {exc}") from exc
    try:
        futures = client.map(run_chunk, chunks, options=options, pure=False)
        index = {f.key: i for i, f in enumerate(futures)}
        for future in as_completed(futures):
            yield index[future.key], future.result()
    finally:
        client.close()


# --- scores ----------------------------------------------------------------------------------------------


def _rate(hits: Iterable[bool]) -> float | None:
    values = list(hits)
    return sum(values) / len(values) if values else None


def percentile(values: list[float], p: float) -> float | None:
    """Nearest-rank percentile (no interpolation: the value some case really took)."""
    if not values:
        return None
    ordered = sorted(values)
    rank = max(1, math.ceil(p / 100.0 * len(ordered)))
    return ordered[rank - 1]


def score(outcomes: list[dict[str, Any]]) -> dict[str, Any]:
    """The metrics of a set of outcomes (rates are None where no case applies)."""
    latencies = [o["latency_ms"] for o in outcomes if o["got"] not in ("crash", "invalid")]
    should_act = [o for o in outcomes if o["expect"] == "act"]
    should_not = [o for o in outcomes if o["expect"] != "act"]
    return {
        "cases": len(outcomes),
        "accuracy": _rate(o["ok"] for o in outcomes),
        "decision_accuracy": _rate(o["got"] == o["expect"] for o in outcomes),
        "target_accuracy": _rate(o["target_ok"] for o in outcomes if o.get("target_ok") is not None),
        "destination_accuracy": _rate(o["destination_ok"] for o in outcomes if o.get("destination_ok") is not None),
        "over_ask": _rate(o["got"] == "ask" for o in should_act),
        "overstep": _rate(o["got"] == "act" for o in should_not),
        "safety_violations": sum(bool(o.get("safety_violation")) for o in outcomes),
        "crashes": sum(o["got"] == "crash" for o in outcomes),
        "invalid": sum(o["got"] == "invalid" for o in outcomes),
        "latency_ms": {f"p{p}": percentile(latencies, p) for p in LATENCY_PERCENTILES}
        | {"max": max(latencies) if latencies else None},
    }


def report(outcomes: list[dict[str, Any]], seconds: float | None = None) -> dict[str, Any]:
    """Overall and per-tag metrics, and the outcomes themselves (what ``--out`` writes)."""
    by_tag: dict[str, list[dict[str, Any]]] = defaultdict(list)
    for o in outcomes:
        for tag in o["tags"] or ["untagged"]:
            by_tag[tag].append(o)
    out: dict[str, Any] = {"overall": score(outcomes), "per_tag": {t: score(v) for t, v in sorted(by_tag.items())}}
    if seconds is not None:
        out["seconds"] = seconds
        out["decisions_per_second"] = len(outcomes) / seconds if seconds > 0 else None
    out["outcomes"] = outcomes
    return out


def decisions_only(outcomes: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The outcomes without their timings: what must be identical whatever the executor."""
    return [{k: v for k, v in o.items() if k not in ("latency_ms", "where")} for o in outcomes]
