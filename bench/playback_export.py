"""Size and time of the HTML playback export, per robot, with the visual and the coarse (collision) meshes.

For each robot it runs one bundled instruction, then builds the playback the way ``bt-vla run --html``
does and reports the mesh loading time (first load in the process), the time to build and write the page
with the meshes cached, the page size and the triangles drawn. Usage: ``python bench/playback_export.py``.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from bt_vla.engine import Engine
from bt_vla.playback import meshes as mesh_module
from bt_vla.playback import prepare, write_html
from bt_vla.resources import scenes_dir

CASES = [
    ("panda", "kitchen", "put the red cup on the tray"),
    ("ur5", "household", "put the plastic spoon on the cutting board"),
    ("talos", "talos_table", "pick up the red cup"),
    ("tiago", "tiago_far", "bring me the red cup"),
]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3, help="builds per row for the cached time (median)")
    args = parser.parse_args()
    engine = Engine()
    print(
        f"{'robot':<7} {'meshes':<8} {'load (s)':>9} {'build+write (s)':>16} {'size (MB)':>10} {'triangles':>10}"
        f" {'motion (s)':>11}"
    )
    with tempfile.TemporaryDirectory() as tmp:
        for robot_name, scene_name, instruction in CASES:
            scene = engine.load_scene(scenes_dir() / f"{scene_name}.yaml")
            engine.robot_override = robot_name
            record = engine.run(instruction, scene).to_dict()
            robot, _ = engine.robot_for(scene)
            for coarse in (False, True):
                mesh_module._CACHE.pop((str(robot.config.urdf), coarse), None)
                t0 = time.perf_counter()
                mesh_module.robot_parts(robot.config.urdf, coarse=coarse)
                load = time.perf_counter() - t0
                times = []
                out = Path(tmp) / "plan.html"
                for _ in range(args.repeat):
                    t0 = time.perf_counter()
                    playback = prepare(record, scene, robot, coarse=coarse)
                    size = write_html(out, playback)
                    times.append(time.perf_counter() - t0)
                times.sort()
                kind = "coarse" if coarse else "visual"
                print(
                    f"{robot_name:<7} {kind:<8} {load:>9.2f} {times[len(times) // 2]:>16.2f} {size / 1e6:>10.2f}"
                    f" {playback.triangles:>10,} {playback.timeline.duration_s:>11.1f}"
                )
    engine.robot_override = None


if __name__ == "__main__":
    main()
