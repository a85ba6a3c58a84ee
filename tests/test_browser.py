"""The playback in a real headless Chromium: the exported HTML, the report page and the live viewer.

Needs Debian's chromium and playwright (``.ci/run`` installs both). Without them these tests are skipped
on a developer machine, but fail where ``BT_VLA_REQUIRE_BROWSER=1`` (CI sets it), so they cannot go
quietly missing there.
"""

from __future__ import annotations

import io
import os

import numpy as np
import pytest

from bt_vla.errors import PlaybackError
from bt_vla.playback import prepare, write_html
from bt_vla.playback.server import LiveViewer
from tests.conftest import run_cli

BACKGROUND = (0xEE, 0xF1, 0xF5)  # the export page's background behind the transparent 3D canvas


@pytest.fixture(scope="module")
def browser():
    from bt_vla.playback.browser import chromium, find_chromium

    required = os.environ.get("BT_VLA_REQUIRE_BROWSER") == "1"
    try:
        import playwright  # noqa: F401
    except ImportError:
        if required:
            raise
        pytest.skip("playwright is not installed (pip install -e '.[dev]')")
    if find_chromium() is None and not required:
        pytest.skip("Chromium is not installed (apt install chromium)")
    try:
        with chromium() as session:
            yield session
    except PlaybackError as exc:
        if required:
            raise
        pytest.skip(str(exc))


@pytest.fixture(scope="module")
def place(engine, kitchen):
    return engine.run("put the red cup on the tray", kitchen).to_dict()


@pytest.fixture(scope="module")
def exported(tmp_path_factory, place, kitchen):
    path = tmp_path_factory.mktemp("playback") / "plan.html"
    write_html(path, prepare(place, kitchen))  # the full visual meshes
    return path


def _pixels(page, selector="#meshcat-pane") -> np.ndarray:
    from PIL import Image

    png = page.locator(selector).screenshot()
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int)


def _share_differing(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.mean(np.abs(a - b).sum(axis=2) > 30))


def _open(browser, path):
    page = browser.open(path.resolve().as_uri(), width=960, height=640)
    browser.wait_ready(page)
    return page


def test_exported_playback_draws_the_robot_and_plays_the_plan(browser, exported, place):
    page = _open(browser, exported)
    spans = page.evaluate("btPlayback.steps")
    lift = next(s for s in spans if s["action"] == "lift")
    carry = next(s for s in spans if s["index"] == lift["index"] + 1)
    assert carry["action"] == "move_to"

    page.evaluate("document.getElementById('bt-caption').style.display = 'none'")  # count the 3D scene only
    page.evaluate("btPlayback.seek(0)")
    start = _pixels(page)
    cup_start = page.evaluate("btPlayback.objectPosition('red_cup')")
    scene_share = float(np.mean(np.abs(start - np.array(BACKGROUND)).sum(axis=2) > 30))
    assert scene_share > 0.08, f"only {scene_share:.1%} of the pane is drawn"

    page.evaluate("btPlayback.setVisible(['robot'], false)")
    without_robot = _pixels(page)
    page.evaluate("btPlayback.setVisible(['robot'], true)")
    robot_share = _share_differing(start, without_robot)
    assert robot_share > 0.02, f"the robot covers only {robot_share:.1%} of the pane"

    middle = (carry["start"] + carry["end"]) / 2
    page.evaluate(f"btPlayback.seek({middle})")
    mid = _pixels(page)
    assert _share_differing(start, mid) > 0.01, "the mid-plan frame looks like the first"
    cup_mid = page.evaluate("btPlayback.objectPosition('red_cup')")
    assert cup_mid[2] > cup_start[2] + 0.03, f"the cup did not rise after the grasp: {cup_start} -> {cup_mid}"
    np.testing.assert_allclose(cup_start, [0.45, 0.10, 0.05], atol=1e-6)

    page.evaluate(f"btPlayback.seek({page.evaluate('btPlayback.duration')})")
    np.testing.assert_allclose(
        page.evaluate("btPlayback.objectPosition('red_cup')"), place["final_positions"]["red_cup"], atol=0.01
    )
    caption = page.locator("#bt-step").inner_text()
    assert caption.startswith(f"step {len(spans)}/{len(spans)}: retreat")
    assert browser.blocked == [], f"the export fetched from the network: {browser.blocked}"
    assert browser.errors == []
    page.close()


def test_the_play_button_and_the_seek_bar_drive_the_animation(browser, exported):
    page = _open(browser, exported)
    page.evaluate("btPlayback.seek(0)")
    assert page.locator("#bt-play").inner_text() == "play"
    page.locator("#bt-play").click()
    assert page.locator("#bt-play").inner_text() == "pause"
    # the bar follows the animation as it plays (software rendering: allow a slow machine its time)
    page.wait_for_function("parseFloat(document.getElementById('bt-seek').value) > 0.2", timeout=20_000)
    assert float(page.locator("#bt-seek").input_value()) < page.evaluate("btPlayback.duration")
    page.locator("#bt-play").click()
    assert page.locator("#bt-play").inner_text() == "play"
    page.locator("#bt-seek").fill("2.5")  # an input event, as dragging the bar gives
    assert page.locator("#bt-time").inner_text().startswith("2.5 /")
    page.close()


def test_report_page_has_every_section_and_a_working_playback(browser, tmp_path):
    report = tmp_path / "report.html"
    proc = run_cli("run", "put the red cup on the tray", "--scene", "kitchen", "--report", str(report), "--coarse")
    assert proc.returncode == 0, proc.stderr
    page = browser.open(report.resolve().as_uri(), width=1100, height=900)
    sections = page.evaluate("[...document.querySelectorAll('section h2')].map(h => h.textContent)")
    from bt_vla.report import SECTIONS

    assert sections == list(SECTIONS) and "Playback" in sections
    assert page.locator("#safety-checks tr").count() > 5
    assert page.locator("#grounding td").filter(has_text="red_cup").count() >= 1
    page.locator("#playback-frame").scroll_into_view_if_needed()
    frame = page.frame_locator("#playback-frame")
    frame.locator("#bt-step").wait_for()
    inner = next(f for f in page.frames if f != page.main_frame)
    inner.wait_for_function("window.btReady === true")
    assert inner.evaluate("btPlayback.steps.length") == 9
    assert browser.blocked == []
    page.close()


def test_live_viewer_page_receives_the_plan_over_loopback(browser, place, kitchen):
    playback = prepare(place, kitchen, coarse=True)
    with LiveViewer() as viewer:
        viewer.send(playback.commands)
        page = browser.open(viewer.web_url, width=800, height=600, allow_loopback=True)
        page.wait_for_function(
            "typeof viewer !== 'undefined' && "
            "viewer.scene_tree.find(['meshcat', 'bt_vla', 'robot']).object.children.length > 0",
            timeout=30_000,
        )
        joints = page.evaluate("Object.keys(viewer.scene_tree.find(['meshcat', 'bt_vla', 'robot']).children)")
        assert "panda_joint1" in joints
        assert page.evaluate("viewer.animator.duration") == pytest.approx(playback.timeline.duration_s, abs=0.05)
        page.close()
        process = viewer.process
    assert process.poll() is not None  # the server stopped with the viewer
    assert browser.blocked == []


def test_screenshot_command_writes_a_png_of_the_plan(tmp_path, place, browser):
    import json

    from PIL import Image

    record = tmp_path / "record.json"
    record.write_text(json.dumps(place))
    out = tmp_path / "plan.png"
    proc = run_cli("play", str(record), "--screenshot", str(out), "--at", "3", "--coarse")
    assert proc.returncode == 0, proc.stderr
    assert f"screenshot of the plan at 3.0 s written to {out}" in proc.stderr
    image = Image.open(out)
    assert image.format == "PNG" and image.size == (1280, 800)
