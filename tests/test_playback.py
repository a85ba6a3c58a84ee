"""Playback without a browser: the timeline, the robot meshes, the meshcat scene, the HTML file, the
loopback-only live server and the CLI options (run/play --html, --view, --screenshot checks)."""

from __future__ import annotations

import copy
import io
import json
import os
import re
import time
import urllib.request
from pathlib import Path

import numpy as np
import pytest

from bt_vla.errors import BtVlaError, PlaybackError
from bt_vla.playback import playback_page, prepare
from bt_vla.playback.meshes import robot_parts
from bt_vla.playback.server import LiveViewer
from bt_vla.playback.timeline import build_timeline
from bt_vla.progress import Progress
from bt_vla.robot import load_robot
from tests.conftest import SCENES, run_cli


@pytest.fixture(scope="module")
def place(engine, kitchen):
    record = engine.run("put the red cup on the tray", kitchen).to_dict()
    assert record["decision"] == "simple_action"
    return record


@pytest.fixture(scope="module")
def panda(kitchen):
    return load_robot("panda", kitchen.robot_base)


def _hand_pose(robot, q):
    import pinocchio as pin

    data = robot.full_model.createData()
    pin.framesForwardKinematics(robot.full_model, data, q)
    return data.oMf[robot.full_model.getFrameId(robot.primary.arm.end_effector)]


def test_timeline_plays_every_step_at_its_planned_duration(place, panda, kitchen):
    timeline = build_timeline(place, panda, kitchen, fps=30, gripper_s=0.5)
    motion = sum(s.get("duration_s", 0.0) for s in place["plan"])
    fingers = sum(1 for s in place["plan"] if s["action"] in ("open_gripper", "close_gripper", "release"))
    assert timeline.duration_s == pytest.approx(motion + 0.5 * fingers)
    assert [s.action for s in timeline.spans] == [s["action"] for s in place["plan"]]
    assert abs(len(timeline.frames) - timeline.duration_s * 30) <= 2
    times = [f.t for f in timeline.frames]
    assert times == sorted(times) and times[0] == 0.0 and times[-1] == pytest.approx(timeline.duration_s)


def test_timeline_follows_the_planned_joint_path(place, panda, kitchen):
    timeline = build_timeline(place, panda, kitchen)
    index = panda.models.arms[0][1]
    np.testing.assert_allclose(timeline.frames[0].q[index], place["start"]["q"]["arm"], atol=1e-9)
    np.testing.assert_allclose(timeline.frames[-1].q[index], place["plan"][-1]["q"], atol=1e-4)
    lift = next(s for s in timeline.spans if s.action == "lift")
    mid = next(f for f in timeline.frames if f.t >= (lift.start_s + lift.end_s) / 2)
    path = place["plan"][lift.index]["path"]
    lo, hi = np.min(path["q"] + [path["start"]], axis=0), np.max(path["q"] + [path["start"]], axis=0)
    assert np.all(mid.q[index] >= lo - 1e-9) and np.all(mid.q[index] <= hi + 1e-9)


def test_the_grasped_object_rides_with_the_hand_and_stays_where_it_is_placed(place, panda, kitchen):
    timeline = build_timeline(place, panda, kitchen)
    assert timeline.moved == ("red_cup",)
    start = timeline.frames[0].objects["red_cup"].translation
    np.testing.assert_allclose(start, [0.45, 0.10, 0.05])
    lift = next(s for s in timeline.spans if s.action == "lift")
    after_lift = next(f for f in timeline.frames if f.t >= lift.end_s)
    assert after_lift.objects["red_cup"].translation[2] > start[2] + 0.03
    # while carried, the object keeps its pose in the hand frame
    carried = [f for f in timeline.frames if lift.start_s <= f.t <= lift.end_s]
    offsets = [(_hand_pose(panda, f.q).inverse() * f.objects["red_cup"]).translation for f in carried]
    np.testing.assert_allclose(offsets, [offsets[0]] * len(offsets), atol=1e-9)
    end = timeline.frames[-1].objects["red_cup"].translation
    np.testing.assert_allclose(end, place["final_positions"]["red_cup"], atol=0.01)


def test_the_fingers_open_and_close_on_the_object(place, panda, kitchen):
    timeline = build_timeline(place, panda, kitchen)
    finger = panda.full_model.joints[panda.full_model.getJointId("panda_finger_joint1")].idx_q
    at = {s.action: s for s in timeline.spans}
    opened = next(f for f in timeline.frames if f.t >= at["open_gripper"].end_s).q[finger]
    closed = next(f for f in timeline.frames if f.t >= at["close_gripper"].end_s).q[finger]
    assert opened == pytest.approx(0.04)  # Panda fingers: 4 cm each, fully open
    assert closed == pytest.approx(0.035, abs=1e-6)  # half the 7 cm cup


def test_a_drive_moves_the_base_and_what_it_carries(engine):
    scene = engine.load_scene(SCENES / "tiago_far.yaml")
    record = engine.run("bring me the red cup", scene).to_dict()
    robot = load_robot("tiago", scene.robot_base)
    timeline = build_timeline(record, robot, scene, fps=10)
    drives = [s for s in timeline.spans if s.action == "navigate"]
    assert len(drives) == 2
    first_end = next(f for f in timeline.frames if f.t >= drives[0].end_s)
    goal = record["plan"][drives[0].index]["base"]
    np.testing.assert_allclose(first_end.base.translation[:2], goal[:2], atol=1e-6)
    before, after = (next(f for f in timeline.frames if f.t >= t) for t in (drives[1].start_s, drives[1].end_s))
    moved = np.linalg.norm(after.objects["red_cup"].translation - before.objects["red_cup"].translation)
    assert moved > 0.3  # the cup in the hand went along with the drive


def test_a_decision_without_motion_is_one_still_frame(engine, kitchen, panda):
    record = engine.run("pick up the cup", kitchen).to_dict()
    assert record["decision"] == "request_clarification"
    timeline = build_timeline(record, panda, kitchen)
    assert timeline.duration_s == 0.0 and len(timeline.frames) == 1 and timeline.moved == ()


def test_a_tampered_plan_is_refused_with_the_replay_message(place, panda, kitchen):
    bad = copy.deepcopy(place)
    step = next(s for s in bad["plan"] if s.get("path"))
    step["path"]["q"][0][0] += 1.0
    with pytest.raises(BtVlaError, match=r"plan step 2 \(move_to\)"):
        build_timeline(bad, panda, kitchen)
    with pytest.raises(PlaybackError, match="no 'plan' list"):
        prepare({"decision": "x"}, kitchen)


def test_robot_meshes_come_from_the_urdf_visuals_and_coarse_from_its_collisions(panda):
    visual = robot_parts(panda.config.urdf)
    coarse = robot_parts(panda.config.urdf, coarse=True)
    assert {p.name for p in visual} >= {"panda_link0_0", "panda_hand_0", "panda_leftfinger_0"}
    assert sum(p.triangles for p in visual) > 100_000
    assert 0 < sum(p.triangles for p in coarse) < sum(p.triangles for p in visual) / 20
    assert robot_parts(panda.config.urdf) is visual  # loaded once per process


def test_cylinders_are_turned_from_coal_z_to_meshcat_y():
    import coal
    import pinocchio as pin

    from bt_vla.resources import mesh_package_root

    robot = load_robot("tiago")
    urdf = robot.config.urdf
    parts = {p.name: p for p in robot_parts(urdf, coarse=True)}
    model = pin.buildGeomFromUrdf(robot.full_model, str(urdf), pin.COLLISION, package_dirs=[mesh_package_root(urdf)])
    cylinders = [g for g in model.geometryObjects if isinstance(g.geometry, coal.Cylinder)]
    assert cylinders
    for g in cylinders:
        part = parts[g.name]
        assert part.geometry.height == pytest.approx(2 * g.geometry.halfLength)
        np.testing.assert_allclose(part.placement[:3, 1], g.placement.rotation[:, 2], atol=1e-12)  # axis kept
        np.testing.assert_allclose(part.placement[:3, 3], g.placement.translation, atol=1e-12)


def _lowered(commands):
    return [c.lower() for c in commands]


def test_scene_commands_draw_robot_objects_destination_and_animate_only_what_moves(place, kitchen):
    playback = prepare(place, kitchen, coarse=True)
    lowered = _lowered(playback.commands)
    objects = {c["path"] for c in lowered if c["type"] == "set_object"}
    assert "/meshcat/bt_vla/objects/red_cup/highlight" in objects  # the target is highlighted
    assert "/meshcat/bt_vla/objects/blue_cup/highlight" not in objects
    assert "/meshcat/bt_vla/destination/red_cup" in objects
    assert {f"/meshcat/bt_vla/objects/{o.id}/body" for o in kitchen.objects} <= objects
    chain = "/".join(f"panda_joint{i}" for i in range(1, 8))  # nodes nest like the kinematic tree
    assert f"/meshcat/bt_vla/robot/{chain}/panda_link7_0" in objects
    (animation,) = [c for c in lowered if c["type"] == "set_animation"]
    animated = {a["path"] for a in animation["animations"]}
    assert "/meshcat/bt_vla/objects/red_cup" in animated
    assert "/meshcat/bt_vla/objects/blue_cup" not in animated  # it never moves
    assert "/meshcat/bt_vla/robot" not in animated  # the Panda's base stays put
    joint_nodes = {p.rsplit("/", 1)[-1] for p in animated if p.startswith("/meshcat/bt_vla/robot/")}
    assert joint_nodes == {f"panda_joint{i}" for i in range(1, 8)} | {"panda_finger_joint1", "panda_finger_joint2"}
    table = next(c for c in lowered if c["path"] == "/meshcat/bt_vla/objects/table/body")
    assert table["object"]["materials"][0]["opacity"] < 1.0  # fixed furniture is muted


def test_html_export_is_self_contained_and_reasonably_small(place, kitchen):
    full = playback_page(prepare(place, kitchen))
    coarse = playback_page(prepare(place, kitchen, coarse=True))
    for page in (full, coarse):
        assert "<script src" not in page and "<link" not in page and "fetch(" not in page.split("MeshCat.Viewer")[-1]
        assert "MeshCat.Viewer" in page and "window.btPlayback" in page
        assert "put the red cup on the tray" in page
    assert len(coarse) < 1.5e6 < len(full) < 6e6


def test_caption_text_is_escaped(place, kitchen):
    record = dict(place, instruction="<script>alert(1)</script> put it </script> there")
    page = playback_page(prepare(record, kitchen, coarse=True))
    assert "<script>alert(1)" not in page and "&lt;script&gt;alert(1)" in page


def test_progress_is_drawn_on_a_terminal_and_silent_in_a_pipe():
    class Terminal(io.StringIO):
        def isatty(self):
            return True

    pipe, terminal = io.StringIO(), Terminal()
    for stream in (pipe, terminal):
        progress = Progress(stream)
        for i in range(1, 4):
            progress(i, 3, "robot meshes")
        progress.note("exporting plan.html ...")
    assert pipe.getvalue() == ""
    assert "robot meshes" in terminal.getvalue() and "3/3" in terminal.getvalue()
    assert terminal.getvalue().endswith("exporting plan.html ...\n")


def _listening(port: int) -> list[str]:
    """Local addresses (hex, as /proc has them) of the sockets listening on ``port``."""
    found = []
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        with open(table) as f:
            for line in f.readlines()[1:]:
                local, _remote, state = line.split()[1:4]
                address, hex_port = local.rsplit(":", 1)
                if state == "0A" and int(hex_port, 16) == port:
                    found.append(address)
    return found


def test_live_server_listens_on_loopback_only_and_stops(place, kitchen):
    playback = prepare(place, kitchen, coarse=True)
    with LiveViewer() as viewer:
        assert viewer.web_url.startswith("http://127.0.0.1:")
        port = int(viewer.web_url.split(":")[2].split("/")[0])
        zmq_port = int(viewer.zmq_url.rsplit(":", 1)[1])
        viewer.send(playback.commands)
        with urllib.request.urlopen(viewer.web_url, timeout=10) as page:
            assert page.status == 200 and b"MeshCat" in page.read()
        for p in (port, zmq_port):
            assert _listening(p) == ["0100007F"], f"port {p} must listen on 127.0.0.1 only"
        process = viewer.process
        # a second client reaches the same server by its ZeroMQ address, and leaves it running on close
        with LiveViewer(viewer.zmq_url) as other:
            assert other.web_url == viewer.web_url and other.process is None
        assert process.poll() is None
    assert process.poll() is not None  # stopped (its sockets went with it)


@pytest.mark.parametrize(
    "url", ["http://127.0.0.1:7000", "tcp://192.0.2.1:6000", "tcp://127.0.0.1", "tcp://localhost:abc", "ipc://"]
)
def test_live_viewer_refuses_an_address_off_this_machine_or_malformed(url):
    with pytest.raises(PlaybackError, match="not the ZeroMQ address of a meshcat server on this machine"):
        LiveViewer(url)


def test_a_conversation_turn_starts_with_what_the_last_turn_left(engine, kitchen, panda):
    from bt_vla.dialogue import Session

    session = Session(engine, kitchen)
    session.say("pick up the red cup")
    record = session.say("put it on the tray").record.to_dict()
    assert record["start"]["held"]["object"] == "red_cup"
    timeline = build_timeline(record, panda, kitchen)
    assert timeline.moved == ("red_cup",) and timeline.released_by == {"red_cup": "release"}
    start = timeline.frames[0].objects["red_cup"].translation
    assert start[2] > 0.15  # in the lifted hand, not on the table
    np.testing.assert_allclose(timeline.frames[-1].objects["red_cup"].translation, [0.6, -0.35, 0.075], atol=0.01)
    session.say("bring me the blue cup")
    after = session.say("pick up the water bottle").record.to_dict()
    assert "blue_cup" in after["start"]["gone"]
    assert after["start"]["objects"]["red_cup"] == pytest.approx([0.6, -0.35, 0.07], abs=0.01)
    playback = prepare(after, kitchen, coarse=True)
    drawn = {c.lower()["path"] for c in playback.commands if type(c).__name__ == "SetObject"}
    assert "/meshcat/bt_vla/objects/blue_cup/body" not in drawn  # handed to the person earlier
    red = next(c.lower() for c in playback.commands if c.lower()["path"] == "/meshcat/bt_vla/objects/red_cup")
    assert red["matrix"][12:15] == pytest.approx([0.6, -0.35, 0.07], abs=0.01)  # on the tray, where it was left


def test_a_hand_over_is_marked_around_the_object(engine, kitchen):
    record = engine.run("bring me the blue bottle", kitchen).to_dict()
    playback = prepare(record, kitchen, coarse=True)
    assert playback.timeline.released_by == {"water_bottle": "hand_over"}
    marker = next(
        c.lower()
        for c in playback.commands
        if c.lower()["path"] == "/meshcat/bt_vla/destination/water_bottle" and c.lower()["type"] == "set_object"
    )
    assert marker["object"]["geometries"][0]["type"] == "SphereGeometry"


def test_object_ids_with_a_slash_stay_one_node(engine, tmp_path):
    text = (SCENES / "kitchen.yaml").read_text().replace("id: blue_cup", "id: blue/cup")
    (tmp_path / "slash.yaml").write_text(text)
    scene = engine.load_scene(tmp_path / "slash.yaml")
    record = engine.run("put the blue cup on the tray", scene).to_dict()
    assert record["targets"] == ["blue/cup"]
    paths = {c.lower()["path"] for c in prepare(record, scene, coarse=True).commands if hasattr(c, "path")}
    assert "/meshcat/bt_vla/objects/blue%2Fcup" in paths and "/meshcat/bt_vla/objects/blue" not in paths


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (lambda r: r["start"]["q"].update(arm=[0.0, 0.1]), "start: q of arm 'arm' must be 7 finite numbers"),
        (lambda r: r["start"].update(base=[0.0]), "start: base must be 3 or 6 finite numbers"),
        (lambda r: r["plan"][0].update(arm="left"), "plan step 1 (open_gripper): panda has no arm 'left'"),
        (lambda r: r["start"].update(objects={"ghost": [0, 0, 0]}), "the scene has no object 'ghost'"),
    ],
)
def test_a_record_that_does_not_fit_the_robot_or_scene_is_refused(place, panda, kitchen, change, message):
    bad = copy.deepcopy(place)
    change(bad)
    with pytest.raises(PlaybackError, match=re.escape(message)):
        build_timeline(bad, panda, kitchen)


def test_an_endless_drive_is_refused_before_sampling(engine):
    scene = engine.load_scene(SCENES / "tiago_far.yaml")
    record = engine.run("pick up the red cup", scene).to_dict()
    drive = next(s for s in record["plan"] if s["action"] == "navigate")
    drive["duration_s"] = 1e9
    with pytest.raises(PlaybackError, match="runs past 3600 s of motion"):
        build_timeline(record, load_robot("tiago", scene.robot_base), scene)


# --- the real CLI ------------------------------------------------------------------------------------------


def test_run_writes_the_html_playback_and_keeps_stdout_for_the_record(tmp_path):
    out = tmp_path / "plan.html"
    proc = run_cli("run", "put the red cup on the tray", "--scene", "kitchen", "--html", str(out), "--json")
    assert proc.returncode == 0, proc.stderr
    record = json.loads(proc.stdout)  # nothing but the record on stdout
    assert record["decision"] == "simple_action"
    assert f"playback written to {out}" in proc.stderr and "s of motion, 9 steps" in proc.stderr
    assert "robot meshes" not in proc.stderr  # no progress bar in a pipe
    assert "MeshCat.Viewer" in out.read_text()


def test_play_exports_a_saved_record(tmp_path, place):
    record = tmp_path / "record.json"
    record.write_text(json.dumps(place))
    out = tmp_path / "plan.html"
    proc = run_cli("play", str(record), "--html", str(out), "--coarse")
    assert proc.returncode == 0, proc.stderr
    assert out.stat().st_size < 1.5e6 and "put the red cup on the tray" in out.read_text()


def test_play_errors_follow_the_exit_code_contract(tmp_path, place):
    record = tmp_path / "record.json"
    record.write_text(json.dumps(dict(place, scene="my_lab")))
    cases = [
        (["play", str(record)], "nothing to do; give --html FILE"),
        (["play", str(record), "--html", str(tmp_path / "p.html")], "names scene 'my_lab', which is not a bundled"),
        (["play", str(tmp_path / "missing.json"), "--html", "x.html"], "missing.json"),
        (["play", str(record), "--scene", "kitchen", "--html", str(tmp_path / "no" / "p.html")], "--html needs a file"),
        (["play", str(record), "--scene", "kitchen", "--html", "p.html", "--view-seconds", "2"], "only with --view"),
        (["play", str(record), "--scene", "kitchen", "--meshcat-url", "localhost:6000"], "not the ZeroMQ address"),
        (["play", str(record), "--scene", "kitchen", "--meshcat-url", "tcp://192.0.2.1:6000"], "on this machine"),
        (["play", str(record), "--scene", "kitchen", "--html", "p.html", "--at", "1"], "--at: only with --screenshot"),
        (["play", str(record), "--scene", "kitchen", "--screenshot", "p.png", "--at", "nan"], "--at: must be a time"),
        (["play", str(record), "--scene", "kitchen", "--view", "--view-seconds", "1e12"], "--view-seconds: must be"),
        (
            ["play", str(record), "--scene", "kitchen", "--robot", "mybot", "--html", "p.html"],
            "robot 'mybot' not found",
        ),
    ]
    for args, message in cases:
        proc = run_cli(*args)
        assert proc.returncode == 2, (args, proc.stderr)
        assert message in proc.stderr, (args, proc.stderr)
    lines = tmp_path / "log.jsonl"
    lines.write_text(json.dumps(place) + "\n" + json.dumps(place) + "\n")
    proc = run_cli("play", str(lines), "--html", str(tmp_path / "p.html"))
    assert proc.returncode == 2 and "holds 2 JSON lines (an audit log or chat history?)" in proc.stderr
    unnamed = tmp_path / "unnamed.json"
    unnamed.write_text(json.dumps(dict(place, scene=None)))
    proc = run_cli("play", str(unnamed), "--html", str(tmp_path / "p.html"))
    assert proc.returncode == 2 and "the record names no scene; give the scene it was made in" in proc.stderr
    tampered = copy.deepcopy(place)
    tampered["plan"][1]["path"]["q"][0][0] += 1.0
    record.write_text(json.dumps(tampered))
    proc = run_cli("play", str(record), "--html", str(tmp_path / "p.html"))
    assert proc.returncode == 2 and "record.json: plan step 2 (move_to)" in proc.stderr


def test_run_refuses_a_bad_html_path_before_running(tmp_path):
    proc = run_cli("run", "pick up the red cup", "--scene", "kitchen", "--html", str(tmp_path / "nowhere" / "p.html"))
    assert proc.returncode == 2 and "--html needs a file in an existing folder" in proc.stderr
    assert "decision" not in proc.stdout


def test_run_view_starts_a_loopback_viewer_prints_its_url_and_stops_it():
    started = time.monotonic()
    proc = run_cli("run", "pick up the red cup", "--scene", "kitchen", "--view", "--view-seconds", "0.5", "--coarse")
    assert proc.returncode == 0, proc.stderr
    assert "watch the plan at http://127.0.0.1:" in proc.stderr
    assert proc.stderr.rstrip().endswith("viewer stopped")
    pid = int(proc.stderr.split("meshcat server pid ")[1].split(")")[0])
    assert not os.path.exists(f"/proc/{pid}"), "the meshcat server outlived bt-vla"
    assert time.monotonic() - started < 60


def test_report_embeds_the_playback(tmp_path):
    report = tmp_path / "report.html"
    proc = run_cli("run", "put the red cup on the tray", "--scene", "kitchen", "--report", str(report), "--coarse")
    assert proc.returncode == 0, proc.stderr
    text = report.read_text()
    assert "<section id='playback'>" in text and "id='playback-frame'" in text and "sandbox='allow-scripts'" in text
    assert "MeshCat.Viewer" in text


def test_play_takes_a_chat_json_line(tmp_path):
    proc = run_cli("chat", "--scene", "kitchen", "--json", input="pick up the red cup\nput it on the tray\n")
    assert proc.returncode == 0, proc.stderr
    turn = tmp_path / "turn.json"
    turn.write_text(proc.stdout.splitlines()[1])
    out = tmp_path / "turn.html"
    proc = run_cli("play", str(turn), "--html", str(out), "--coarse")
    assert proc.returncode == 0, proc.stderr
    assert "put it on the tray" in out.read_text()


def test_a_report_says_why_it_has_no_playback(tmp_path):
    from bt_vla.report import report_html

    page = report_html({"instruction": "x", "plan": []}, playback_missing="plan step 2 (move_to): jumps")
    assert "<p>No playback: plan step 2 (move_to): jumps.</p>" in page


def test_scene_file_paths_work_for_play(tmp_path, place):
    record = tmp_path / "record.json"
    record.write_text(json.dumps(place))
    proc = run_cli("play", str(record), "--scene", str(SCENES / "kitchen.yaml"), "--html", str(tmp_path / "p.html"))
    assert proc.returncode == 0, proc.stderr
    assert Path(tmp_path / "p.html").is_file()
