"""Watch a plan before it runs: the live meshcat viewer and the self-contained HTML export.

``prepare`` turns a decision record and its scene into a :class:`Playback` (timeline + meshcat commands);
``write_html`` saves it as one file; ``bt_vla.playback.server`` shows it live on a loopback server.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from bt_vla.errors import PlaybackError
from bt_vla.playback.meshes import ProgressFn, robot_parts
from bt_vla.playback.timeline import Timeline, build_timeline
from bt_vla.robot import Robot, load_robot
from bt_vla.scene import Scene


@dataclass
class Playback:
    timeline: Timeline
    commands: list[Any]
    caption: dict[str, str]
    triangles: int  # robot mesh triangles drawn


def prepare(
    record: dict[str, Any],
    scene: Scene,
    robot: Robot | None = None,
    coarse: bool = False,
    progress: ProgressFn | None = None,
) -> Playback:
    """Everything the viewer needs for ``record`` (a decision record as a dict) in ``scene``."""
    from bt_vla.playback.scene3d import scene_commands

    if not isinstance(record, dict) or not isinstance(record.get("plan"), list):
        raise PlaybackError("not a decision record: it has no 'plan' list")
    if robot is None:
        robot = load_robot(str(record.get("robot") or scene.robot_name or "panda"), scene.robot_base)
    timeline = build_timeline(record, robot, scene)
    parts = robot_parts(robot.config.urdf, coarse=coarse, progress=progress)
    targets = tuple(str(t) for t in record.get("targets") or [])
    commands = scene_commands(timeline, robot.full_model, parts, scene, targets)
    caption = {"instruction": str(record.get("instruction", ""))}
    decision = str(record.get("decision", ""))
    outcome = record.get("outcome")
    caption["decision"] = f"{decision}" + (f" · {outcome}" if outcome else "")
    where = f"{robot.name} in {scene.name or Path(scene.source).name}"
    caption["where"] = f"{where} · {timeline.duration_s:.1f} s of motion"
    return Playback(timeline, commands, caption, sum(p.triangles for p in parts))


def playback_page(playback: Playback) -> str:
    from bt_vla.playback.html import playback_html

    return playback_html(playback.commands, playback.timeline, playback.caption)


def write_html(path: Path, playback: Playback) -> int:
    """Write the page to ``path``; returns its size in bytes."""
    text = playback_page(playback)
    try:
        path.write_text(text, encoding="utf-8")
    except OSError as exc:
        raise PlaybackError(f"{path}: cannot write the playback: {exc.strerror or exc}") from exc
    return len(text.encode("utf-8"))
