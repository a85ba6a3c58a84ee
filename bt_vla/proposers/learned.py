"""A small learned proposer: instruction words -> task, noun, colour and destination, trained with numpy.

For the instructions the rule base cannot parse (words its lexicon lacks: "yoink the crimson beaker"),
the hybrid policy asks this model. Features are the instruction's words and word pairs, hashed into a
fixed number of dimensions; four softmax heads (task, the class of the object, its colour, the
destination) are trained jointly by gradient descent on a labelled suite whose cases carry ``intent``
(``bt-vla gen`` writes it). The proposal names the one scene object of the predicted class and colour; with
none or several it names nothing, and the robot asks. Its confidence is the product of the heads'
probabilities.
"""

from __future__ import annotations

import itertools
import re
import zlib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from bt_vla.errors import BtVlaError
from bt_vla.proposers import Proposal, ProposerError

HEADS = ("task", "noun", "color", "destination")
DIM = 2048
_WORD = re.compile(r"[a-z]+")


def features(text: str, dim: int = DIM) -> np.ndarray:
    words = _WORD.findall(text.lower())
    grams = words + [f"{a} {b}" for a, b in itertools.pairwise(words)]
    x = np.zeros(dim, dtype=np.float32)
    for g in grams:
        x[zlib.crc32(g.encode()) % dim] = 1.0
    return x


@dataclass
class LearnedModel:
    weights: dict[str, np.ndarray]  # head -> (dim, classes)
    biases: dict[str, np.ndarray]
    labels: dict[str, list[str]]
    dim: int = DIM

    def predict(self, text: str) -> dict[str, tuple[str, float]]:
        x = features(text, self.dim)
        out = {}
        for head in HEADS:
            p = _softmax(x @ self.weights[head] + self.biases[head])
            k = int(np.argmax(p))
            out[head] = (self.labels[head][k], float(p[k]))
        return out

    def save(self, path: Path) -> None:
        arrays: dict[str, Any] = {"dim": np.array(self.dim)}
        for head in HEADS:
            arrays[f"{head}_w"] = self.weights[head]
            arrays[f"{head}_b"] = self.biases[head]
            arrays[f"{head}_labels"] = np.array(self.labels[head])
        try:
            with path.open("wb") as f:
                np.savez(f, **arrays)
        except OSError as exc:
            raise BtVlaError(f"{path}: --out: cannot write the model: {exc.strerror or exc}") from exc

    @classmethod
    def load(cls, path: Path) -> LearnedModel:
        try:
            with np.load(path, allow_pickle=False) as data:
                dim = int(data["dim"])
                weights = {h: data[f"{h}_w"].astype(np.float32) for h in HEADS}
                biases = {h: data[f"{h}_b"].astype(np.float32) for h in HEADS}
                labels = {h: [str(v) for v in data[f"{h}_labels"]] for h in HEADS}
        except FileNotFoundError as exc:
            raise BtVlaError(f"{path}: --proposer-model: no such model file") from exc
        except (OSError, KeyError, ValueError) as exc:
            raise BtVlaError(f"{path}: not a model written by bt-vla train-proposer ({exc})") from exc
        for h in HEADS:
            if weights[h].shape != (dim, len(labels[h])) or biases[h].shape != (len(labels[h]),):
                raise BtVlaError(f"{path}: the {h} head does not fit its labels")
        return cls(weights, biases, labels, dim)


def _softmax(z: np.ndarray) -> np.ndarray:
    z = z - z.max(axis=-1, keepdims=True)
    e = np.exp(z)
    return e / e.sum(axis=-1, keepdims=True)


def train(
    examples: list[tuple[str, dict[str, str]]], epochs: int = 300, rate: float = 0.5, l2: float = 1e-4, seed: int = 0
) -> LearnedModel:
    """Fit the four heads on (instruction, {task, noun, color, destination}) pairs."""
    if len(examples) < 10:
        raise BtVlaError(f"training needs labelled cases with an 'intent'; the suite has {len(examples)}")
    x = np.stack([features(text) for text, _ in examples])
    rng = np.random.default_rng(seed)
    weights, biases, labels = {}, {}, {}
    for head in HEADS:
        names = sorted({intent.get(head, "none") for _, intent in examples})
        index = {n: i for i, n in enumerate(names)}
        y = np.zeros((len(examples), len(names)), dtype=np.float32)
        for row, (_, intent) in enumerate(examples):
            y[row, index[intent.get(head, "none")]] = 1.0
        w = rng.normal(0.0, 0.01, (x.shape[1], len(names))).astype(np.float32)
        b = np.zeros(len(names), dtype=np.float32)
        for _ in range(epochs):
            p = _softmax(x @ w + b)
            grad = (p - y) / len(examples)
            w -= rate * (x.T @ grad + l2 * w)
            b -= rate * grad.sum(axis=0)
        weights[head], biases[head], labels[head] = w, b, names
    return LearnedModel(weights, biases, labels)


def training_examples(cases: list[Any]) -> list[tuple[str, dict[str, str]]]:
    out = []
    for case in cases:
        if not case.intent:
            continue
        intent = dict(case.intent)
        intent["destination"] = case.destination[0] if case.destination else _default_destination(intent)
        out.append((case.text, intent))
    return out


def _default_destination(intent: dict[str, str]) -> str:
    return {"place": "tray", "bring": "user"}.get(intent.get("task", ""), "none")


class LearnedProposer:
    name = "learned"

    def __init__(self, model: LearnedModel):
        self.model = model

    def propose(self, instruction: str, scene: Any) -> Proposal:
        if not instruction.strip():
            raise ProposerError("learned: the instruction is empty")
        guess = self.model.predict(instruction)
        task, noun, color, destination = (guess[h][0] for h in HEADS)
        confidence = float(np.prod([guess[h][1] for h in HEADS]))
        matches = [
            o.id for o in scene.objects if not o.fixed and o.cls == noun and (color == "none" or o.color == color)
        ]
        note = f"{task} the {color} {noun}" + ("" if len(matches) == 1 else f" ({len(matches)} in the scene)")
        return Proposal(
            task=task,
            targets=tuple(matches) if len(matches) == 1 else (),  # none or several: name nothing, so it asks
            destination=None if destination == "none" else destination,
            confidence=round(confidence, 4),
            proposer=self.name,
            note=note,
        )
