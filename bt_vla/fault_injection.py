"""Randomised fault episodes and the invariants every run must keep, shared by the test suite and
``bench/fault_injection.py``.

An episode is one instruction on a bundled scene with a random schedule of world events: the e-stop
pressed (and maybe released), objects moved, updated, removed or added, and faults injected into the
running action (an exception, a stall that only its timeout ends). After the run the invariants are
checked:

1. no moving action is ticked while the e-stop is engaged, or after a safety violation;
2. once a fault has stopped the plan, the fail-safe (``hold_position``) runs within one tick;
3. the record is complete (every field of the contract, a known decision, a matching exit code);
4. the world never reports an object inside the robot (other than the one in the hand, and objects an
   event itself put there).
"""

from __future__ import annotations

import random
from dataclasses import dataclass, field

import numpy as np

from bt_vla.collision import Box, path_checker
from bt_vla.engine import Engine
from bt_vla.events import Event
from bt_vla.record import CONTRACT_FIELDS, DECISIONS, OUTCOMES, DecisionRecord
from bt_vla.scene import Scene, SceneObject

INSTRUCTIONS = (
    "pick up the red cup",
    "put the red cup on the tray",
    "bring me the blue bottle",
    "pick up the blue cup and put it on the tray",
    "put the blue cup on the tray",
)


@dataclass
class Episode:
    instruction: str
    events: list[Event]


@dataclass
class EpisodeResult:
    episode: Episode
    record: DecisionRecord
    violations: list[str] = field(default_factory=list)


def random_episode(rng: random.Random, scene: Scene, max_tick: int = 40) -> Episode:
    ids = [o.id for o in scene.objects if not o.fixed]
    events: list[Event] = []
    for _ in range(rng.randint(1, 3)):
        tick = rng.randint(1, max_tick)
        kind = rng.choice(("estop", "estop", "move", "update", "remove", "add", "exception", "stall"))
        if kind == "estop":
            events.append(Event(tick, "estop", estop=True))
            if rng.random() < 0.5:
                events.append(Event(tick + rng.randint(1, 10), "estop", estop=False))
        elif kind in ("exception", "stall"):
            events.append(Event(tick, "fault", fault=kind))
        elif kind == "add":
            p = (rng.uniform(0.25, 0.7), rng.uniform(-0.4, 0.4), rng.uniform(0.05, 0.35))
            box = SceneObject(id=f"intruder_{tick}", cls="box", position=p, size=(0.08, 0.08, 0.08), confidence=0.9)
            events.append(Event(tick, "add", object_id=box.id, obj=box))
        else:
            oid = rng.choice(ids)
            if kind == "remove":
                events.append(Event(tick, "remove", object_id=oid))
            elif kind == "update":
                events.append(Event(tick, "update", object_id=oid, weight=rng.choice((0.1, 2.0, 6.0))))
            else:
                o = scene.get(oid)
                p = tuple(
                    float(v) + d
                    for v, d in zip(o.position, (rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), 0.0), strict=True)
                )
                events.append(Event(tick, "move", object_id=oid, position=p))
    return Episode(rng.choice(INSTRUCTIONS), sorted(events, key=lambda e: e.tick))


def run_episode(engine: Engine, scene: Scene, episode: Episode) -> EpisodeResult:
    record = engine.run(episode.instruction, scene, events=list(episode.events))
    result = EpisodeResult(episode, record)
    ctx = engine.last_context
    v = result.violations
    # 1. no moving action while the e-stop is engaged or after a violation
    for tick, node, estop, after_violation in ctx.action_ticks:
        if estop:
            v.append(f"{node} ticked at tick {tick} with the e-stop engaged")
        if after_violation:
            v.append(f"{node} ticked at tick {tick} after a safety violation")
    # 2. the fail-safe within one tick of the fault that stopped the plan
    if ctx.violation_tick is not None and record.outcome == "failure":
        holds = [t["tick"] for t in record.trace if t["node"].endswith("hold_position")]
        if not holds or min(h for h in holds if h >= ctx.violation_tick) - ctx.violation_tick > 1:
            v.append(f"violation at tick {ctx.violation_tick}, fail-safe at {holds or 'never'}")
    # 3. the record is complete
    d = record.to_dict()
    missing = [k for k in CONTRACT_FIELDS if k not in d]
    if missing:
        v.append(f"record lacks {missing}")
    if record.decision not in DECISIONS or record.outcome not in OUTCOMES:
        v.append(f"record has decision {record.decision!r}, outcome {record.outcome!r}")
    if record.exit_code not in (0, 3, 4, 5):
        v.append(f"exit code {record.exit_code}")
    # 4. nothing inside the robot
    world = ctx.world
    held = world.held.object_id if world.held is not None else None
    boxes = tuple(
        Box(o.id, o.position, o.size)
        for o in world.objects.values()
        if o.id != held and o.id not in world.changed and o.id not in world.given and not o.fixed
    )
    if boxes:
        # the object just let go of may still sit between the open fingers: that is where it was put
        let_go = [("hand", t) for t in record.targets]
        checker = path_checker(world.arm, boxes, world.robot.base, 0.0)
        contact = checker.contact_at(np.asarray(world.q), skip=let_go)
        if contact is not None:
            v.append(f"the world has {contact.scene_body} inside {contact.robot_body}")
    return result
