"""Perception, language and grounding confidence -> one overall figure and its level."""

from __future__ import annotations

import math
from dataclasses import dataclass

from bt_vla.rulebase import Thresholds


@dataclass(frozen=True)
class Confidence:
    overall: float
    level: str
    perception: float
    language: float
    grounding: float

    def to_dict(self) -> dict[str, float | str]:
        return {
            "overall": round(self.overall, 4),
            "level": self.level,
            "perception": round(self.perception, 4),
            "language": round(self.language, 4),
            "grounding": round(self.grounding, 4),
        }


def combine(perception: float, language: float, grounding: float, thresholds: Thresholds) -> Confidence:
    """Weighted geometric mean: one weak part pulls the whole down more than an average would."""
    parts = {"perception": perception, "language": language, "grounding": grounding}
    total_weight = sum(thresholds.weights.values()) or 1.0
    if any(v <= 0.0 for k, v in parts.items() if thresholds.weights[k] > 0):
        overall = 0.0
    else:
        overall = math.exp(
            sum(thresholds.weights[k] * math.log(v) for k, v in parts.items() if thresholds.weights[k] > 0)
            / total_weight
        )
    return Confidence(overall, thresholds.level(overall), perception, language, grounding)
