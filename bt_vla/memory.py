"""Short-term memory of a conversation: what the robot holds and where things are now, what was just
talked about, and the question it is waiting to have answered.

An ``Engine.run`` given a ``Memory`` starts from it (objects where they were left, the arm where it
stopped, the held object still in the hand) and updates it; without one every run starts afresh.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from bt_vla.scene import SceneObject


@dataclass
class Pending:
    """A question the robot asked and is waiting on."""

    instruction: str
    reference: str  # the text of the reference that was unclear
    noun: str | None  # its noun, for answers like "the red one"
    candidates: tuple[str, ...]


@dataclass
class Memory:
    positions: dict[str, tuple[float, float, float]] = field(default_factory=dict)  # moved objects, now
    origins: dict[str, tuple[float, float, float]] = field(default_factory=dict)  # where they first stood
    q: list[float] | None = None  # the joints of the arm in use now (None: home)
    arm: str | None = None  # which arm ``q`` belongs to (None: the first)
    base: list[float] | None = None  # where a mobile base stands now: x, y, z, roll, pitch, yaw (None: home)
    held: str | None = None
    held_offset: list[float] | None = None  # object centre in the hand frame
    recent: tuple[str, ...] = ()  # objects of the last step: "it", "them", "the other one"
    last_noun: str | None = None  # "the red one" after "the cup"
    last_task: str | None = None  # "now the other one" repeats it
    last_destination: str | None = None
    pending: Pending | None = None
    overrides: dict[str, str] = field(default_factory=dict)  # reference text -> id, from answers
    given: tuple[str, ...] = ()  # handed to the person: no longer in the scene
    scene: str | None = None  # the scene this memory belongs to

    def objects_now(self, objects: dict[str, SceneObject]) -> dict[str, SceneObject]:
        return {
            k: (o.moved_to(self.positions[k]) if k in self.positions else o)
            for k, o in objects.items()
            if k not in self.given
        }

    def to_dict(self) -> dict[str, Any]:
        return {
            "positions": {k: list(v) for k, v in self.positions.items()},
            "origins": {k: list(v) for k, v in self.origins.items()},
            "q": self.q,
            "arm": self.arm,
            "base": self.base,
            "held": self.held,
            "held_offset": self.held_offset,
            "recent": list(self.recent),
            "last_noun": self.last_noun,
            "last_task": self.last_task,
            "last_destination": self.last_destination,
            "given": list(self.given),
            "scene": self.scene,
            "pending": None
            if self.pending is None
            else {
                "instruction": self.pending.instruction,
                "reference": self.pending.reference,
                "noun": self.pending.noun,
                "candidates": list(self.pending.candidates),
            },
        }

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> Memory:
        pending = d.get("pending")
        return cls(
            positions={k: tuple(v) for k, v in (d.get("positions") or {}).items()},
            origins={k: tuple(v) for k, v in (d.get("origins") or {}).items()},
            q=d.get("q"),
            arm=d.get("arm"),
            base=d.get("base"),
            held=d.get("held"),
            held_offset=d.get("held_offset"),
            recent=tuple(d.get("recent") or ()),
            last_noun=d.get("last_noun"),
            last_task=d.get("last_task"),
            last_destination=d.get("last_destination"),
            given=tuple(d.get("given") or ()),
            scene=d.get("scene"),
            pending=None
            if not pending
            else Pending(
                pending["instruction"], pending["reference"], pending.get("noun"), tuple(pending["candidates"])
            ),
        )

    def q_array(self) -> np.ndarray | None:
        return None if self.q is None else np.array(self.q, dtype=float)
