"""The whole decision for one instruction: parse -> ground -> confidence -> select tree -> run -> record.

``Engine`` holds what is worth keeping between decisions (rule base, tree library, robot models and IK
solvers); each ``run`` gets a fresh world, clock and context, so decisions never leak into each other.
"""

from __future__ import annotations

import time
from pathlib import Path

import py_trees
from py_trees.common import Status

from bt_vla.clock import SimClock
from bt_vla.confidence import Confidence, combine
from bt_vla.context import RunContext
from bt_vla.executor import run_tree
from bt_vla.kinematics import IKSolver
from bt_vla.parser import parse, scene_vocabulary
from bt_vla.record import DecisionRecord
from bt_vla.resolve import Resolution, Resolver
from bt_vla.robot import Robot, load_robot
from bt_vla.rulebase import RuleBase, load_rules
from bt_vla.scene import Scene, load_scene
from bt_vla.tree_loader import TreeLibrary
from bt_vla.world import World

DEFAULT_ROBOT = "panda"


class Engine:
    def __init__(
        self,
        rules: RuleBase | None = None,
        rules_dir: str | Path | None = None,
        trees_dir: str | Path | None = None,
        robot: str | None = None,
    ):
        self.rules = rules or load_rules(rules_dir)
        self.library = TreeLibrary(trees_dir)
        self.robot_override = robot
        self.resolver = Resolver(self.rules)
        self._robots: dict[tuple, tuple[Robot, IKSolver]] = {}

    def load_scene(self, path: str | Path) -> Scene:
        return load_scene(path, fixed_classes=self.rules.lexicon.fixed_classes)

    def robot_for(self, scene: Scene) -> tuple[Robot, IKSolver]:
        name = self.robot_override or scene.robot_name or DEFAULT_ROBOT
        key = (name, scene.robot_base)
        if key not in self._robots:
            robot = load_robot(name, scene.robot_base if scene.robot_name or any(scene.robot_base) else None)
            m = self.rules.motion
            solver = IKSolver(robot, m.ik_tolerance, m.ik_max_iterations, m.ik_restarts, m.ik_time_budget_ms, m.ik_seed)
            self._robots[key] = (robot, solver)
        return self._robots[key]

    def run(self, instruction: str, scene: Scene) -> DecisionRecord:
        py_trees.blackboard.Blackboard.clear()  # nothing of ours lives there; clear anyone else's too
        timing: dict[str, float] = {}
        t_model = time.perf_counter()
        robot, solver = self.robot_for(scene)
        t0 = time.perf_counter()
        if t0 - t_model > 1e-3:
            timing["model_load"] = (t0 - t_model) * 1e3
        parsed = parse(instruction, self.rules, scene_vocabulary(scene.objects))
        t1 = time.perf_counter()
        timing["parse"] = (t1 - t0) * 1e3

        world = World.start(scene, robot, SimClock(self.rules.motion.tick_s))
        resolution = self.resolver.resolve(parsed, scene, world.objects)
        t2 = time.perf_counter()
        timing["ground"] = (t2 - t1) * 1e3

        confidence = self._confidence(parsed.language_confidence, resolution, world)
        ctx = RunContext(world=world, rules=self.rules, solver=solver, confidence=confidence)
        ctx.reasons.extend(resolution.reasons)
        trace: list[dict] = []
        question, candidates = resolution.question, resolution.candidates
        if question is None and confidence.overall < self.rules.thresholds.low:
            question = (
                f"I'm not sure I understood '{instruction}' (confidence {confidence.overall:.2f}). "
                "Could you say it another way?"
            )
            ctx.reasons.append(
                f"confidence {confidence.overall:.2f} is below the low threshold {self.rules.thresholds.low}"
            )

        statuses: list[Status] = []
        tasks: list[str] = []
        if question is not None:
            root = self.library.build(self.rules.clarify_tree, ctx, {"question": question})
            statuses.append(run_tree(root, ctx, trace))
        else:
            for step in resolution.steps:
                tasks.append(step.task)
                root = self.library.build(step.tree, ctx, step.params)
                status = run_tree(root, ctx, trace)
                statuses.append(status)
                if status != Status.SUCCESS:
                    break
        t3 = time.perf_counter()
        timing["ik"] = ctx.ik_ms
        timing["tree"] = (t3 - t2) * 1e3
        timing["total"] = (t3 - t0) * 1e3
        return self._record(
            instruction,
            scene,
            robot,
            parsed,
            resolution,
            confidence,
            ctx,
            trace,
            question,
            candidates,
            tasks,
            statuses,
            timing,
        )

    def _confidence(self, language: float, resolution: Resolution, world: World) -> Confidence:
        ids = [i for s in resolution.steps for i in (s.target, s.destination) if i and i != "user"]
        perception = min((world.objects[i].confidence for i in ids), default=None)
        groundings = [g.confidence for g in resolution.groundings if g.status == "unique"]
        if perception is None:
            perception = max(
                (world.objects[c.object_id].confidence for g in resolution.groundings for c in g.candidates),
                default=1.0,
            )
        grounding = (
            min(groundings)
            if groundings
            else (max((g.confidence for g in resolution.groundings), default=0.0) if resolution.groundings else 1.0)
        )
        return combine(perception, language, grounding, self.rules.thresholds)

    def _record(
        self,
        instruction,
        scene,
        robot,
        parsed,
        resolution,
        confidence,
        ctx,
        trace,
        question,
        candidates,
        tasks,
        statuses,
        timing,
    ) -> DecisionRecord:
        if question is not None:
            decision = "safety_error" if ctx.violation else "request_clarification"
            outcome = "not_run"
            task: str | list[str] | None = self.rules.clarify_tree
            if not ctx.violation:
                ctx.reasons.append(f"asked: {question}")
        else:
            ok = bool(statuses) and all(s == Status.SUCCESS for s in statuses) and len(statuses) == len(tasks)
            if ctx.violation:
                decision = "safety_error"
            else:
                decision = "complex_task" if len(tasks) > 1 else self.rules.tasks[tasks[0]].kind
            moved = any(p["action"] != "hold_position" for p in ctx.plan)
            outcome = "success" if ok else ("failure" if moved or not ctx.violation else "not_run")
            task = tasks if len(tasks) > 1 else tasks[0]
            if ok:
                ctx.reasons.append(f"{' then '.join(tasks)} completed in {ctx.world.clock.now():.1f} s (simulated)")
            elif not ctx.violation:
                ctx.reasons.append("execution failed; the fail-safe held the robot still")
        targets = []
        for step in resolution.steps[: len(tasks) or len(resolution.steps)]:
            if step.target not in targets:
                targets.append(step.target)
        destination = next((s.destination for s in reversed(resolution.steps) if s.destination), None)
        return DecisionRecord(
            instruction=instruction,
            decision=decision,
            task=task,
            targets=targets if question is None else [],
            destination=destination if question is None else None,
            candidates=list(candidates) if question is not None else [],
            question=question if decision == "request_clarification" else None,
            confidence=confidence.to_dict(),
            requires_confirmation=ctx.requires_confirmation,
            plan=ctx.plan,
            safety=ctx.safety,
            final_positions=ctx.world.final_positions(),
            outcome=outcome,
            reasons=ctx.reasons,
            trace=trace,
            timing_ms={k: round(v, 3) for k, v in timing.items()},
            scene=scene.name,
            robot=robot.name,
            unknown_words=list(parsed.unknown_words),
            grounding=[g.to_dict() for g in resolution.groundings],
        )


def decide(
    instruction: str, scene: Scene | str | Path, robot: str | None = None, rules_dir: str | Path | None = None
) -> DecisionRecord:
    """One-shot convenience: build an engine, load the scene if given a path, decide."""
    engine = Engine(rules_dir=rules_dir, robot=robot)
    if not isinstance(scene, Scene):
        scene = engine.load_scene(scene)
    return engine.run(instruction, scene)
