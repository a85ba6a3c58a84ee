"""Confidence that means what it says: split conformal calibration of grounding (``bt-vla calibrate``),
and the reliability of stated confidence (``bt-vla eval --calibration``).

Calibration follows KnowNo (Ren et al., 2023): each candidate of a definite reference gets a score (how
well it fits the words times how sure perception is of it); on a labelled calibration split the
nonconformity of a case is 1 minus the best score among the candidates its label accepts; the threshold is
1 minus the ceil((n + 1)(1 - alpha)) / n quantile of those, with alpha = 1 - target. At run time the
prediction set is every candidate scoring at least the threshold: several members, ask which; one, act on
it; none, the uncalibrated rule decides (its ties ask, its confidence thresholds ask about what is barely
seen). On exchangeable data the set holds an acceptable candidate with probability at least the target:
a higher target gives a lower threshold, larger sets and more questions.
"""

from __future__ import annotations

import base64
import io
import math
import random
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from bt_vla.errors import BtVlaError


@dataclass(frozen=True)
class Point:
    """One labelled case for calibration: candidate scores and the ids its label accepts."""

    id: str
    scores: dict[str, float]
    acceptable: frozenset[str]


@dataclass(frozen=True)
class Calibration:
    target: float
    threshold: float
    calibration_cases: int
    test_cases: int
    coverage: float  # test cases whose prediction set holds an acceptable candidate (what conformal promises)
    help_rate: float  # test cases whose set has several members: the robot asks
    exact_set_rate: float  # test cases whose set is exactly the acceptable candidates
    act_correct_rate: float  # of the test cases it acts on (a one-member set), how many are right
    before: dict[str, float]  # the same rates under the uncalibrated rule base's decisions

    def to_dict(self) -> dict[str, Any]:
        return {k: getattr(self, k) for k in self.__dataclass_fields__}


def points(cases: list[Any], outcomes: list[dict[str, Any]]) -> list[Point]:
    """Calibration points from a suite's cases and their outcomes (``bt_vla.evaluate``): cases with a
    definite reference whose label names the acceptable objects (act: ``targets``; ask: ``candidates``)."""
    out = []
    for case, outcome in zip(cases, outcomes, strict=True):
        scored = outcome.get("scored")
        if scored is None:
            continue
        if case.expect == "act" and case.targets is not None:
            acceptable = frozenset(t[0] for t in case.targets if len(t) == 1)
        elif case.expect == "ask" and case.candidates:
            acceptable = frozenset(case.candidates)
        else:
            continue
        if acceptable:
            out.append(Point(case.id, {str(i): float(s) for i, s in scored}, acceptable))
    return out


def split(items: list[Point], fraction: float, seed: int) -> tuple[list[Point], list[Point]]:
    order = list(items)
    random.Random(seed).shuffle(order)
    cut = round(len(order) * fraction)
    return order[:cut], order[cut:]


def nonconformity(point: Point) -> float:
    return 1.0 - max((point.scores.get(i, 0.0) for i in point.acceptable), default=0.0)


def fit_threshold(calibration: list[Point], target: float) -> float:
    """The score threshold whose prediction sets cover an acceptable candidate at least ``target`` often."""
    if not 0.0 < target < 1.0:
        raise BtVlaError(f"--target-success: must be between 0 and 1, got {target}")
    n = len(calibration)
    if n == 0:
        raise BtVlaError("calibration needs labelled cases with a definite reference (targets or candidates)")
    rank = math.ceil((n + 1) * target)
    if rank > n:
        raise BtVlaError(
            f"{n} calibration cases cannot certify {target:.1%}: it needs at least {math.ceil(target / (1 - target))}"
        )
    q = sorted(nonconformity(p) for p in calibration)[rank - 1]
    return round(1.0 - q, 6)


def prediction_set(point: Point, threshold: float) -> set[str]:
    return {i for i, s in point.scores.items() if s >= threshold - 1e-12}


def _acts_on(point: Point, members: set[str]) -> str | None:
    """What the robot acts on for this set: its one member, the best candidate for an empty set, or
    nothing (it asks) when the set has several members."""
    if len(members) > 1:
        return None
    if members:
        return next(iter(members))
    return max(point.scores, key=lambda i: (point.scores[i], i)) if point.scores else None


def rates(test: list[Point], sets: list[set[str]]) -> dict[str, float]:
    n = max(1, len(test))
    pairs = list(zip(test, sets, strict=True))
    acted = [(p, _acts_on(p, s)) for p, s in pairs if len(s) <= 1 and p.scores]
    return {
        "coverage": sum(bool(s & p.acceptable) for p, s in pairs) / n,
        "help_rate": sum(len(s) > 1 for s in sets) / n,
        "exact_set_rate": sum(s == set(p.acceptable) for p, s in pairs) / n,
        "act_correct_rate": (sum(a in p.acceptable for p, a in acted) / len(acted)) if acted else 0.0,
    }


def calibrate(
    all_points: list[Point], outcomes_by_id: dict[str, dict[str, Any]], target: float, fraction: float, seed: int
) -> Calibration:
    calibration, test = split(all_points, fraction, seed)
    if not test:
        raise BtVlaError("the test split is empty: use more cases or a smaller --calibration-fraction")
    threshold = fit_threshold(calibration, target)
    before_sets = []
    for p in test:  # what the uncalibrated rule base did: acted on its target, or asked among candidates
        o = outcomes_by_id[p.id]
        acted = o.get("got") == "act" and o.get("targets")
        before_sets.append(set(o["targets"][:1]) if acted else set(o.get("candidates") or []) or {"?", "??"})
    # an empty prediction set leaves the decision to the uncalibrated rule, as the grounder does
    raw_sets = [prediction_set(p, threshold) for p in test]
    after_sets = [raw or before for raw, before in zip(raw_sets, before_sets, strict=True)]
    after = rates(test, after_sets)
    after["coverage"] = rates(test, raw_sets)["coverage"]  # the conformal guarantee is about the raw sets
    return Calibration(target, threshold, len(calibration), len(test), before=rates(test, before_sets), **after)


def check_overlay_folder(folder: Path) -> None:
    """Refuse, before any work, an --out that cannot hold a rule-base overlay."""
    if folder.suffix in (".yaml", ".yml"):
        raise BtVlaError(
            f"{folder}: --out takes a folder: the overlay is FOLDER/thresholds.yaml, used as --rules FOLDER"
        )
    if not folder.parent.is_dir() or (folder.exists() and not folder.is_dir()):
        raise BtVlaError(f"{folder}: --out needs a folder in an existing folder")


def write_overlay(folder: Path, result: Calibration, suite: str) -> Path:
    """A rule-base overlay (``--rules FOLDER``) holding the calibrated threshold."""
    check_overlay_folder(folder)
    folder.mkdir(exist_ok=True)
    path = folder / "thresholds.yaml"
    path.write_text(
        f"# Calibrated by bt-vla calibrate on {suite} (split conformal, target {result.target:.0%}):\n"
        f"# {result.calibration_cases} calibration cases; on {result.test_cases} held-out cases coverage "
        f"{result.coverage:.1%}, help rate {result.help_rate:.1%}, exact sets {result.exact_set_rate:.1%}.\n"
        f"# Use it with --rules {folder}.\n"
        f"grounding:\n  conformal_threshold: {result.threshold}\n",
        encoding="utf-8",
    )
    return path


# --- reliability of stated confidence ----------------------------------------------------------------------


def reliability(outcomes: list[dict[str, Any]], bins: int = 10) -> dict[str, Any]:
    """Expected calibration error of the overall confidence of the decisions that acted, against their
    being right (as labelled), per confidence bin. Questions and refusals state how sure the robot was it
    could act, not how sure it is of asking, so they are left out."""
    rows = [(o["confidence"], bool(o["ok"])) for o in outcomes if o.get("confidence") is not None and o["got"] == "act"]
    table = []
    ece = 0.0
    for b in range(bins):
        lo, hi = b / bins, (b + 1) / bins
        inside = [(c, ok) for c, ok in rows if lo <= c < hi or (b == bins - 1 and c == 1.0)]
        if not inside:
            continue
        mean_conf = sum(c for c, _ in inside) / len(inside)
        accuracy = sum(ok for _, ok in inside) / len(inside)
        ece += len(inside) / len(rows) * abs(accuracy - mean_conf)
        table.append({"bin": [lo, hi], "cases": len(inside), "confidence": mean_conf, "accuracy": accuracy})
    return {"ece": ece if rows else None, "cases": len(rows), "bins": table}


def reliability_png(result: dict[str, Any], size: int = 360) -> bytes:
    """The reliability diagram: accuracy per confidence bin against the diagonal (Pillow, no plotting stack)."""
    from PIL import Image, ImageDraw

    margin = 40
    image = Image.new("RGB", (size, size), "white")
    draw = ImageDraw.Draw(image)
    plot = size - 2 * margin

    def xy(x: float, y: float) -> tuple[float, float]:
        return margin + x * plot, size - margin - y * plot

    draw.rectangle([xy(0, 1), xy(1, 0)], outline="black")
    draw.line([xy(0, 0), xy(1, 1)], fill=(150, 150, 150), width=1)
    for row in result["bins"]:
        lo, hi = row["bin"]
        draw.rectangle([xy(lo, row["accuracy"]), xy(hi, 0)], fill=(70, 120, 200), outline="white")
        cx, cy = xy(row["confidence"], row["accuracy"])
        draw.ellipse([cx - 3, cy - 3, cx + 3, cy + 3], fill=(200, 60, 40))
    draw.text((margin, 8), f"reliability: ECE {result['ece'] or 0:.3f} over {result['cases']} cases", fill="black")
    draw.text((margin, size - margin + 8), "stated confidence", fill="black")
    draw.text((4, margin - 14), "accuracy", fill="black")
    buffer = io.BytesIO()
    image.save(buffer, format="PNG")
    return buffer.getvalue()


def png_data_uri(png: bytes) -> str:
    return "data:image/png;base64," + base64.b64encode(png).decode("ascii")
