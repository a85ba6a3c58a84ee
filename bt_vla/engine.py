"""The whole decision for one instruction: parse -> ground -> confidence -> select tree -> run -> record.

``Engine`` holds what is worth keeping between decisions (rule base, tree library, robot models and IK
solvers); each ``run`` gets a fresh world, clock and context, so decisions never leak into each other.
"""

from __future__ import annotations

import functools
import hashlib
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pinocchio as pin
import py_trees
from py_trees.common import Status

from bt_vla.clock import SimClock, WallClock
from bt_vla.confidence import Confidence, combine
from bt_vla.context import RunContext
from bt_vla.errors import BtVlaError, IKMemoryError, RobotConfigError
from bt_vla.events import Event, load_events
from bt_vla.executor import run_tree
from bt_vla.ik_memory import IKMemory, load_memories, save_memories
from bt_vla.intent import ParsedInstruction
from bt_vla.kinematics import IKSolver
from bt_vla.memory import Memory, Pending
from bt_vla.parser import parse, scene_vocabulary
from bt_vla.planning import GraspPlan
from bt_vla.proposers import Proposal, parsed_from_proposal
from bt_vla.record import DecisionRecord
from bt_vla.resolve import Resolution, Resolver
from bt_vla.resources import check_output_path
from bt_vla.robot import Robot, floor_pose, load_robot, load_robot_config, pose_from_xyz_rpy
from bt_vla.rulebase import RuleBase, load_rules
from bt_vla.scene import Scene, load_scene, scene_from_dict
from bt_vla.tree_loader import TreeLibrary
from bt_vla.world import Held, World

DEFAULT_ROBOT = "panda"
RUNTIME_CHECKS = ("estop", "workspace", "payload", "target", "obstacles", "watchdog")  # guards, not plan checks


class Engine:
    def __init__(
        self,
        rules: RuleBase | None = None,
        rules_dir: str | Path | None = None,
        trees_dir: str | Path | None = None,
        robot: str | None = None,
        ik_memory: str | Path | None = None,
        realtime: bool = False,
    ):
        self.rules = rules or load_rules(rules_dir)
        self.library = TreeLibrary(trees_dir)
        self.robot_override = robot
        self.resolver = Resolver(self.rules)
        self._robots: dict[tuple, tuple[Robot, dict[str, IKSolver]]] = {}
        self.realtime = realtime  # wall clock, one tick per tick_s (for hardware); else simulated time
        self.ik_memory_path = Path(ik_memory) if ik_memory is not None else None
        if self.ik_memory_path is not None:
            try:
                check_output_path(self.ik_memory_path, "--ik-memory")
            except BtVlaError as exc:
                raise IKMemoryError(str(exc)) from exc
        self._memories: dict[str, dict[str, IKMemory]] = {}  # robot name -> arm -> warm starts

    def load_scene(self, path: str | Path) -> Scene:
        return load_scene(path, fixed_classes=self.rules.lexicon.fixed_classes)

    def scene_from_dict(self, data: dict, source: str = "<scene>") -> Scene:
        """Validate a scene you already hold (e.g. straight from perception), with this engine's rule base
        deciding which classes are fixed when an object does not say."""
        return scene_from_dict(data, source=source, fixed_classes=self.rules.lexicon.fixed_classes)

    def robot_for(self, scene: Scene) -> tuple[Robot, dict[str, IKSolver]]:
        """The robot the scene names (or ``--robot``), placed at the scene's base, with one IK solver per arm."""
        name = self.robot_override or scene.robot_name or DEFAULT_ROBOT
        base = scene.robot_base
        if base is not None and scene.robot_name and name != scene.robot_name:
            # the scene placed another robot: stand where it stood (x, y, heading) at this robot's own height
            own = self._config(name, scene).base
            base = (base[0], base[1], own[2], 0.0, 0.0, base[5])
        key = (name, base)
        if key not in self._robots:
            try:
                robot = load_robot(name, base)
            except RobotConfigError as exc:
                if self.robot_override:
                    raise
                raise RobotConfigError(f"{scene.source}: robot: {exc}") from exc
            m = self.rules.motion
            memories = self._memories_for(robot) if m.ik_warm_start != "off" else {}
            solvers = {
                arm_name: IKSolver(
                    arm,
                    m.ik_tolerance,
                    m.ik_max_iterations,
                    m.ik_restarts,
                    m.ik_time_budget_ms,
                    m.ik_seed,
                    memory=memories.get(arm_name),
                    warm_first=m.ik_warm_start == "first",
                )
                for arm_name, arm in robot.arms.items()
            }
            self._robots[key] = (robot, solvers)
        return self._robots[key]

    def _config(self, name: str, scene: Scene):
        try:
            return load_robot_config(name)
        except RobotConfigError as exc:
            raise RobotConfigError(f"{scene.source}: robot: {exc}") from exc

    def _provenance(self, run: _Run) -> dict:
        """Which files decided: a sha256 of each rule file, each tree that ran (and its subtrees) and the
        robot config, so an audit can tell a record made under other rules from this one."""
        trees = {}
        pending = [*run.tasks] + ([self.rules.clarify_tree] if run.question is not None else [])
        while pending:
            name = pending.pop()
            if name in trees or not self.library.path_of(name).is_file():
                continue
            trees[name] = _sha256(self.library.path_of(name))
            pending += [sub for sub, _, _ in self.library.get(name).subtrees]
        return {
            "rules": {path: _sha256(Path(path)) for path in self.rules.sources},
            "trees": {str(self.library.path_of(n)): h for n, h in sorted(trees.items())},
            "robot": {run.robot.config.source: _sha256(Path(run.robot.config.source))},
        }

    def _memories_for(self, robot: Robot) -> dict[str, IKMemory]:
        """One warm-start memory per arm, shared by every placement of the robot (solutions are kept in
        the base frame), filled from ``ik_memory`` when that file exists."""
        if robot.name not in self._memories:
            memories = {name: IKMemory(robot.name, name, limits=(a.lower, a.upper)) for name, a in robot.arms.items()}
            if self.ik_memory_path is not None:
                load_memories(self.ik_memory_path, memories)
            self._memories[robot.name] = memories
        return self._memories[robot.name]

    def save_ik_memory(self) -> int:
        """Write the warm-start memory to ``ik_memory`` (one robot per file); returns the solutions kept."""
        if self.ik_memory_path is None or not self._memories:
            return 0
        if len(self._memories) > 1:
            raise IKMemoryError(f"{self.ik_memory_path}: one IK memory file holds one robot, this engine used several")
        memories = next(iter(self._memories.values()))
        try:
            save_memories(self.ik_memory_path, memories)
        except OSError as exc:
            raise IKMemoryError(f"{self.ik_memory_path}: cannot save the IK memory: {exc}") from exc
        return sum(len(m) for m in memories.values())

    def load_events(self, path: str | Path) -> list[Event]:
        return load_events(path, fixed_classes=self.rules.lexicon.fixed_classes)

    def run(
        self,
        instruction: str,
        scene: Scene,
        memory: Memory | None = None,
        events: list[Event] | None = None,
        proposal: Proposal | None = None,
    ) -> DecisionRecord:
        """Decide and run one instruction. With ``memory`` (a conversation), start from the state it
        remembers and update it; without, start from the scene as perceived. ``events`` happen to the
        world at their ticks while the trees run (faults to stage: an e-stop, an object moving)."""
        py_trees.blackboard.Blackboard.clear()  # nothing of ours lives there; clear anyone else's too
        timing: dict[str, float] = {}
        t_model = time.perf_counter()
        robot, solvers = self.robot_for(scene)
        t0 = time.perf_counter()
        if t0 - t_model > 1e-3:
            timing["model_load"] = (t0 - t_model) * 1e3
        if proposal is None:
            parsed = parse(instruction, self.rules, scene_vocabulary(scene.objects))
        else:  # untrusted: its ids become references the resolver grounds, its task one the rules must know
            parsed = parsed_from_proposal(instruction, proposal)
        t1 = time.perf_counter()
        timing["parse"] = (t1 - t0) * 1e3

        clock = WallClock() if self.realtime else SimClock(self.rules.motion.tick_s)
        world = World.start(scene, robot, clock)
        if memory is not None:
            _restore(world, memory)
        resolution = self.resolver.resolve(parsed, scene, world.objects, memory)
        t2 = time.perf_counter()
        timing["ground"] = (t2 - t1) * 1e3

        confidence = self._confidence(parsed.language_confidence, resolution, world)
        ctx = RunContext(world=world, rules=self.rules, solvers=solvers, confidence=confidence)
        ctx.pending_events = sorted(events or [], key=lambda e: e.tick)
        self.last_context = ctx  # for inspection (the fault-injection checks read it)
        base = world.robot.base
        start = {
            "base": [*map(float, base.translation), *map(float, pin.rpy.matrixToRpy(base.rotation))],
            "q": {name: [float(v) for v in world.q_of(arm)] for name, arm in world.robot.arms.items()},
        }
        start.update(_start_state(world, scene))
        ctx.reasons.extend(resolution.reasons)
        if scene.robot_name and robot.name != scene.robot_name:
            ctx.reasons.append(
                f"the scene was made for {scene.robot_name}; {robot.name} stands where it stood, at its own height"
            )
        run = _Run(instruction, scene, robot, parsed, resolution, confidence, ctx, resolution.question, start)
        if proposal is not None:
            ctx.reasons.insert(
                0,
                f"proposed by {proposal.proposer}: {proposal.task} {list(proposal.targets)}"
                + (f" -> {proposal.destination}" if proposal.destination else "")
                + f" (its confidence {proposal.confidence:.2f}); checked like any instruction",
            )
        if run.question is None and confidence.overall < self.rules.thresholds.low:
            run.question = _low_confidence_question(instruction, confidence, resolution, world)
            ctx.reasons.append(
                f"confidence {confidence.overall:.2f} is below the low threshold {self.rules.thresholds.low}"
            )

        if run.question is not None:
            root = self.library.instance(self.rules.clarify_tree, ctx, {"question": run.question})
            run.statuses.append(run_tree(root, ctx, run.trace))
        else:
            for step in resolution.steps:
                run.tasks.append(step.tree)  # the record names the tree that ran ("move" runs place)
                ctx.task = step.tree
                root = self.library.instance(step.tree, ctx, step.params)
                status = run_tree(root, ctx, run.trace)
                run.statuses.append(status)
                if status != Status.SUCCESS:
                    break
        t3 = time.perf_counter()
        timing["ik"] = ctx.ik_ms
        timing["tree"] = (t3 - t2) * 1e3
        timing["total"] = (t3 - t0) * 1e3
        record = self._record(run, timing)
        if proposal is not None:
            record.source = "proposer"
            record.proposal = proposal.to_dict()
        if memory is not None:
            _remember(memory, run, record)
        return record

    def _confidence(self, language: float, resolution: Resolution, world: World) -> Confidence:
        ids = [i for s in resolution.steps for i in (s.target, s.destination) if i and i != "user"]
        perception = min((world.objects[i].confidence for i in ids), default=None)
        groundings = [g.confidence for g in resolution.groundings if g.status == "unique"]
        if perception is None:
            perception = max(
                (world.objects[c.object_id].confidence for g in resolution.groundings for c in g.candidates),
                default=1.0,
            )
        if groundings:
            grounding = min(groundings)
        elif resolution.groundings:
            grounding = max(g.confidence for g in resolution.groundings)
        else:
            grounding = 1.0
        return combine(perception, language, grounding, self.rules.thresholds)

    def _record(self, run: _Run, timing: dict[str, float]) -> DecisionRecord:
        ctx, tasks, statuses = run.ctx, run.tasks, run.statuses
        plan, final_positions = ctx.plan, ctx.world.final_positions()
        task: str | list[str] | None
        if run.question is not None:
            decision = "safety_error" if ctx.violation else "request_clarification"
            outcome = "not_run"
            task = self.rules.clarify_tree
            if not ctx.violation:
                ctx.reasons.append(f"asked: {run.question}")
        else:
            ok = len(statuses) == len(run.resolution.steps) and all(s == Status.SUCCESS for s in statuses)
            task = tasks if len(tasks) > 1 else tasks[0]
            if ctx.violation:
                decision = "safety_error"
                moved = any(p["action"] != "hold_position" for p in plan)
                # a check that refused a later step before it moved means the whole instruction is refused
                # (it was all simulated first); a guard that fired mid-motion, or a fault staged by an
                # event, stopped a run that really moved, and the record says so
                runtime = ctx.violation.split(":")[0] in RUNTIME_CHECKS or bool(ctx.events)
                if len(statuses) > 1 and not runtime:
                    # every step is simulated before anything is sent to the robot: a later step's
                    # violation refuses the whole instruction, so the earlier steps never run either
                    ctx.reasons.append(
                        f"step {len(statuses)} of {len(run.resolution.steps)} ({tasks[-1]}) would break a safety "
                        "rule, so the whole instruction is refused and nothing moves"
                    )
                    plan, final_positions, moved = [], {}, False
                outcome = "failure" if moved else "not_run"
            else:
                decision = "complex_task" if len(tasks) > 1 else self.rules.tasks[run.resolution.steps[0].task].kind
                outcome = "success" if ok else "failure"
                if ok:
                    ctx.reasons.append(f"{' then '.join(tasks)} completed in {ctx.world.clock.now():.1f} s (simulated)")
                else:
                    ctx.reasons.append("execution failed; the fail-safe held the robot still")
        asked = run.question is not None
        targets: list[str] = []
        for step in run.resolution.steps[: len(tasks)]:
            if step.target not in targets:
                targets.append(step.target)
        destination = next((s.destination for s in reversed(run.resolution.steps) if s.destination), None)
        return DecisionRecord(
            instruction=run.instruction,
            decision=decision,
            task=task,
            targets=[] if asked else targets,
            destination=None if asked else destination,
            candidates=list(run.resolution.candidates) if asked else [],
            question=run.question if decision == "request_clarification" else None,
            confidence=run.confidence.to_dict(),
            requires_confirmation=ctx.requires_confirmation,
            plan=plan,
            safety=ctx.safety,
            final_positions=final_positions,
            outcome=outcome,
            reasons=ctx.reasons,
            trace=run.trace,
            timing_ms={k: round(v, 3) for k, v in timing.items()},
            scene=run.scene.name,
            robot=run.robot.name,
            unknown_words=list(run.parsed.unknown_words),
            grounding=[g.to_dict() for g in run.resolution.groundings],
            grasps=[_grasp_entry(oid, plan) for oid, (_, plan) in ctx.grasps.items()]
            + [{"object": oid, "chosen": None, "rejected": why} for oid, why in ctx.grasp_failures.items()],
            start=run.start,
            provenance=self._provenance(run),
            events=ctx.events
            + [
                {"tick": e.tick, "event": e.kind, "what": f"not applied: the run ended at tick {ctx.tick}"}
                for e in ctx.pending_events
            ],
        )


@dataclass
class _Run:
    """What one run gathers on its way to the record."""

    instruction: str
    scene: Scene
    robot: Robot
    parsed: ParsedInstruction
    resolution: Resolution
    confidence: Confidence
    ctx: RunContext
    question: str | None
    start: dict
    tasks: list[str] = field(default_factory=list)
    statuses: list[Status] = field(default_factory=list)
    trace: list[dict] = field(default_factory=list)


@functools.lru_cache(maxsize=256)
def _sha256_cached(path: str, mtime_ns: int, size: int) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def _sha256(path: Path) -> str:
    stat = path.stat()
    return _sha256_cached(str(path), stat.st_mtime_ns, stat.st_size)


def _grasp_entry(object_id: str, plan: GraspPlan) -> dict:
    entry = {
        "object": object_id,
        "arm": plan.arm.arm_name,
        "chosen": plan.candidate.name,
        "rejected": list(plan.rejected),
    }
    if plan.base is not None:
        x, y, yaw = floor_pose(plan.base)
        entry["base"] = [round(x, 4), round(y, 4), round(yaw, 4)]
    return entry


def _start_state(world: World, scene: Scene) -> dict:
    """What a conversation changed before this run, for a viewer that only has the scene file: objects
    standing elsewhere, objects handed over (``gone``), and the object already in the hand."""
    out: dict = {}
    moved = {
        oid: [float(v) for v in obj.position]
        for oid, obj in world.objects.items()
        if oid not in scene.ids or tuple(obj.position) != tuple(scene.get(oid).position)
    }
    if moved:
        out["objects"] = moved
    gone = sorted(set(scene.ids) - set(world.objects))
    if gone:
        out["gone"] = gone
    if world.held is not None:
        out["held"] = {
            "object": world.held.object_id,
            "arm": world.arm.arm_name,
            "offset": [float(v) for v in world.held.offset_in_hand],
        }
    return out


def _restore(world: World, memory: Memory) -> None:
    """Put the world where the conversation left it."""
    world.objects = memory.objects_now(world.objects)
    if memory.base is not None and len(memory.base) == 6:
        world.robot.set_base(pose_from_xyz_rpy(memory.base))
    if memory.arm in world.robot.arms:
        world.use_arm(world.robot.arms[memory.arm])
    q = memory.q_array()
    if q is not None and q.shape == world.q.shape:
        world.q = q
    if memory.held and memory.held in world.objects and memory.held_offset is not None:
        world.held = Held(memory.held, np.array(memory.held_offset, dtype=float))
        world.moved.append(memory.held)  # it moves with the hand in this run


def _remember(memory: Memory, run: _Run, record: DecisionRecord) -> None:
    """What the next turn needs: the new state if the robot moved, the referents, the open question."""
    world = run.ctx.world
    memory.overrides = {}
    memory.scene = run.scene.name
    if record.outcome in ("success", "failure"):
        for oid in world.moved:
            memory.origins.setdefault(
                oid, run.scene.get(oid).position if oid in run.scene.ids else world.objects[oid].position
            )
            memory.positions[oid] = tuple(float(v) for v in world.objects[oid].position)
        memory.q = [float(v) for v in world.q]
        memory.arm = world.arm.arm_name
        base = world.robot.base
        memory.base = [*map(float, base.translation), *map(float, pin.rpy.matrixToRpy(base.rotation))]
        handed = [s.target for s in run.resolution.steps[: len(run.tasks)] if s.destination == "user"]
        if record.outcome == "success" and handed:
            memory.given = tuple(dict.fromkeys((*memory.given, *handed)))
        memory.held = world.held.object_id if world.held else None
        memory.held_offset = [float(v) for v in world.held.offset_in_hand] if world.held else None
    if record.targets:
        memory.recent = tuple(record.targets)
        memory.last_noun = run.resolution.noun or memory.last_noun
        memory.last_task = run.resolution.steps[len(run.tasks) - 1].task if run.tasks else memory.last_task
        memory.last_destination = record.destination if record.destination != "user" else None
    ambiguous = [g for g in run.resolution.groundings if g.status == "ambiguous"]
    if record.decision == "request_clarification" and ambiguous:
        ref = ambiguous[-1].reference
        memory.pending = Pending(run.instruction, ref.text, ref.noun, tuple(record.candidates))
    else:
        memory.pending = None


def _low_confidence_question(instruction: str, confidence: Confidence, resolution: Resolution, world: World) -> str:
    """Say which part of the confidence is weak, so the person knows what to fix."""
    weakest = min(("perception", "language", "grounding"), key=lambda k: getattr(confidence, k))
    overall = f"(confidence {confidence.overall:.2f})"
    if weakest == "perception" and resolution.steps:
        obj = world.objects[resolution.steps[0].target]
        return (
            f"I'm not sure I see the {obj.label()} correctly (detection confidence {obj.confidence:.2f}) {overall}. "
            "Can you confirm it is there, or point me to it?"
        )
    if weakest == "grounding":
        return f"I'm not sure which object you mean {overall}. Could you describe it more precisely?"
    return f"I'm not sure I understood '{instruction}' {overall}. Could you say it another way?"


def decide(
    instruction: str, scene: Scene | str | Path, robot: str | None = None, rules_dir: str | Path | None = None
) -> DecisionRecord:
    """One-shot convenience: build an engine, load the scene if given a path, decide."""
    engine = Engine(rules_dir=rules_dir, robot=robot)
    if not isinstance(scene, Scene):
        scene = engine.load_scene(scene)
    return engine.run(instruction, scene)
