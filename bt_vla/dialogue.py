"""A conversation with the robot (``bt-vla chat``): each line is an instruction or an answer to the
robot's last question, against one scene whose state carries over from turn to turn.

Answers ("the left one", "the red one", "the second", "the one on the tray") are grounded among the
candidates the robot named; "never mind" drops the question. Every turn can be appended to a JSON-lines
history file that ``--resume`` reads back.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from bt_vla.engine import Engine
from bt_vla.errors import BtVlaError
from bt_vla.grounding import describe_candidates, join_or
from bt_vla.memory import Memory
from bt_vla.parser import parse, scene_vocabulary
from bt_vla.record import DecisionRecord
from bt_vla.scene import Scene
from bt_vla.yaml_lines import read_text


@dataclass
class Turn:
    said: str
    reply: str
    record: DecisionRecord | None


class Session:
    def __init__(
        self, engine: Engine, scene: Scene, memory: Memory | None = None, history: Path | None = None, turn: int = 0
    ):
        self.engine = engine
        self.scene = scene
        self.memory = memory or Memory()
        self.history = history
        self.turn = turn

    @classmethod
    def resume(cls, engine: Engine, scene: Scene, path: Path, history: Path | None = None) -> Session:
        """Continue from the last turn recorded in ``path``."""
        if not path.is_file():
            raise BtVlaError(f"{path}: no such history file to resume")
        last: dict[str, Any] | None = None
        try:
            text = read_text(path)
        except ValueError as exc:
            raise BtVlaError(str(exc)) from exc
        for n, line in enumerate(text.splitlines(), start=1):
            if not line.strip():
                continue
            try:
                last = json.loads(line)
            except (json.JSONDecodeError, RecursionError) as exc:
                raise BtVlaError(f"{path}:{n}: not a history line: {exc}") from exc
        if last is None:
            return cls(engine, scene, Memory(), history or path)
        try:
            memory = Memory.from_dict(last["memory"])
        except (KeyError, TypeError, ValueError) as exc:
            raise BtVlaError(f"{path}: the last line has no readable memory: {exc}") from exc
        if memory.scene and scene.name and memory.scene != scene.name:
            raise BtVlaError(f"{path}: this history was recorded on scene '{memory.scene}', not '{scene.name}'")
        return cls(engine, scene, memory, history or path, turn=int(last.get("turn", 0)))

    # -- one turn ------------------------------------------------------------------------------
    def say(self, text: str) -> Turn:
        text = text.strip()
        self.turn += 1
        if not text:
            return self._log(Turn(text, "Say what I should do, for example 'pick up the red cup'.", None))
        lexicon = self.engine.rules.lexicon
        if _words(text) & set(lexicon.cancel_words) and not self._has_verb(text):
            self.memory.pending = None
            return self._log(Turn(text, "OK, never mind.", None))
        if self.memory.pending is not None and not self._has_verb(text):
            return self._log(self._answer(text))
        record = self.engine.run(text, self.scene, self.memory)
        return self._log(Turn(text, reply_for(record), record))

    def _has_verb(self, text: str) -> bool:
        parsed = parse(text, self.engine.rules, scene_vocabulary(self.scene.objects))
        return any(step.task is not None for step in parsed.steps)

    def _answer(self, text: str) -> Turn:
        pending = self.memory.pending
        assert pending is not None
        parsed = parse(text, self.engine.rules, scene_vocabulary(self.scene.objects))
        ref = parsed.steps[0].target if parsed.steps else None
        objects = self.memory.objects_now({o.id: o for o in self.scene.objects})
        options = describe_candidates(pending.candidates, objects)
        if ref is None:
            return Turn(text, f"Sorry, which one: {join_or(options)}?", None)
        generic = ref.noun is None or ref.noun in self.engine.rules.lexicon.generic_nouns
        if generic and pending.noun:
            ref = replace(ref, noun=pending.noun, noun_word=pending.noun)
        if ref.definite is None:
            ref = replace(ref, definite=True)
        grounder = self.engine.resolver.grounder
        if ref.relation is not None:  # "the one on the tray": the tray is not among the candidates
            found = grounder.ground(ref, self.scene, objects)
            ids = [c.object_id for c in found.candidates if c.object_id in pending.candidates]
            chosen = ids[0] if len(ids) == 1 else None
            ambiguous = len(ids) > 1
        else:
            pool = {k: objects[k] for k in pending.candidates if k in objects}
            found = grounder.ground(ref, self.scene, pool)
            chosen = found.chosen if found.status == "unique" else None
            ambiguous = found.status == "ambiguous"
        if chosen is None:
            if ambiguous:
                return Turn(text, f"That still fits more than one: {join_or(options)}?", None)
            return Turn(text, f"That isn't one of them. Which one: {join_or(options)}?", None)
        self.memory.overrides = {pending.reference: chosen}
        self.memory.pending = None
        record = self.engine.run(pending.instruction, self.scene, self.memory)
        return Turn(text, reply_for(record), record)

    def _log(self, turn: Turn) -> Turn:
        if self.history is not None:
            entry: dict[str, Any] = {"turn": self.turn, "said": turn.said, "reply": turn.reply}
            if turn.record is not None:
                r = turn.record
                entry.update(
                    decision=r.decision,
                    task=r.task,
                    targets=r.targets,
                    destination=r.destination,
                    outcome=r.outcome,
                    final_positions=r.final_positions,
                )
            entry["memory"] = self.memory.to_dict()
            try:
                with self.history.open("a", encoding="utf-8") as f:
                    f.write(json.dumps(entry) + "\n")
            except OSError as exc:
                raise BtVlaError(f"{self.history}: cannot write the history: {exc.strerror or exc}") from exc
        return turn


def _words(text: str) -> set[str]:
    return {" ".join(text.lower().replace(",", " ").replace(".", " ").replace("!", " ").split())} | set(
        text.lower().replace(",", " ").replace(".", " ").replace("!", " ").split()
    )


def reply_for(record: DecisionRecord) -> str:
    """What the robot says back."""
    if record.decision == "request_clarification":
        return record.question or "Could you say that again?"
    if record.decision == "safety_error":
        failed = next((c for c in record.safety if not c["passed"]), None)
        why = failed["detail"] if failed else record.reasons[-1] if record.reasons else "a safety rule"
        return f"I won't do that: {why}."
    if record.outcome != "success":
        return f"I couldn't finish ({record.reasons[-1] if record.reasons else 'execution failed'}); I'm holding still."
    tasks = record.task if isinstance(record.task, list) else [record.task]
    done = {"pick_up": "picked up", "place": "put", "bring": "brought"}
    verbs = " and ".join(dict.fromkeys(done.get(str(t), str(t).replace("_", " ")) for t in tasks))
    what = " and ".join(record.targets)
    if record.destination == "user":
        where = " to you"
    elif record.destination:
        where = f" on {record.destination}"
    else:
        where = ""
    return f"Done: {verbs} {what}{where}."
