"""One self-contained HTML file that plays a plan: meshcat's viewer script, the scene and the animation.

Nothing is fetched when the file opens: the viewer's JavaScript (shipped inside the meshcat package) is
inlined, and every drawing command is embedded as base64 msgpack, exactly the bytes the live viewer
receives. A caption shows the instruction, the decision and the step playing; a bar under the scene plays,
pauses and seeks. ``window.btPlayback`` exposes the same controls to scripts (the browser tests use it).
"""

from __future__ import annotations

import base64
import html
import json
from importlib.resources import files
from typing import Any

from bt_vla.playback.timeline import Timeline


def viewer_script() -> str:
    """meshcat's bundled viewer (three.js and its loaders), as shipped with the installed meshcat."""
    return (files("meshcat") / "viewer" / "dist" / "main.min.js").read_text(encoding="utf-8")


def pack(commands: list[Any]) -> list[bytes]:
    import umsgpack

    # single-precision floats: transforms and keyframes need no more, and the file shrinks by a third
    return [umsgpack.packb(c.lower(), force_float_precision="single") for c in commands]


def playback_html(commands: list[Any], timeline: Timeline, caption: dict[str, str]) -> str:
    """The page; ``caption`` gives the title lines (instruction, decision, robot, scene)."""
    blobs = [base64.b64encode(b).decode("ascii") for b in pack(commands)]
    steps = [
        {"index": s.index, "action": s.action, "target": s.target, "start": s.start_s, "end": s.end_s}
        for s in timeline.spans
    ]
    meta = {"duration": timeline.duration_s, "steps": steps, "moved": list(timeline.moved)}
    title = html.escape(caption.get("instruction", "plan"))
    lines = "".join(
        f'<div class="{html.escape(k)}">{html.escape(v)}</div>' for k, v in caption.items() if k != "instruction"
    )
    script = viewer_script().replace("</script", "<\\/script")
    return _PAGE.format(
        title=title,
        lines=lines,
        viewer=script,
        blobs=_json_for_script(blobs),
        meta=_json_for_script(meta),
    )


def _json_for_script(value: Any) -> str:
    """JSON that is safe inside a <script> element (no '</' can close it early)."""
    return json.dumps(value).replace("</", "<\\/")


_PAGE = """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>bt_vla plan: {title}</title>
<style>
  html, body {{ margin: 0; height: 100%; background: #eef1f5; font: 14px system-ui, sans-serif; color: #1d2330; }}
  #meshcat-pane {{ position: absolute; inset: 0 0 44px 0; overflow: hidden; }}
  #bt-caption {{ position: absolute; top: 10px; left: 12px; max-width: 55%; background: rgba(255,255,255,.82);
                 border-radius: 6px; padding: 8px 12px; pointer-events: none; }}
  #bt-caption .instruction {{ font-weight: 600; font-size: 16px; }}
  #bt-caption .step {{ margin-top: 4px; font-family: ui-monospace, monospace; }}
  #bt-bar {{ position: absolute; left: 0; right: 0; bottom: 0; height: 44px; display: flex; gap: 10px;
             align-items: center; padding: 0 12px; background: #dde3ea; box-sizing: border-box; }}
  #bt-bar input {{ flex: 1; }}
  #bt-bar button {{ width: 72px; }}
  #bt-time {{ font-family: ui-monospace, monospace; min-width: 110px; text-align: right; }}
</style>
</head>
<body>
<div id="meshcat-pane"></div>
<div id="bt-caption"><div class="instruction">{title}</div>{lines}<div class="step" id="bt-step"></div></div>
<div id="bt-bar">
  <button id="bt-play" type="button">pause</button>
  <input id="bt-seek" type="range" min="0" step="0.01" value="0" aria-label="time">
  <span id="bt-time"></span>
</div>
<script>{viewer}</script>
<script>
(function () {{
  const blobs = {blobs};
  const meta = {meta};
  const viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
  window.viewer = viewer;
  for (const b of blobs) {{
    const s = atob(b);
    const bytes = new Uint8Array(s.length);
    for (let i = 0; i < s.length; i++) bytes[i] = s.charCodeAt(i);
    viewer.handle_command_bytearray(bytes);
  }}
  const animator = viewer.animator;
  const seekBar = document.getElementById("bt-seek");
  const playButton = document.getElementById("bt-play");
  seekBar.max = meta.duration;
  function stepAt(t) {{
    const last = meta.steps[meta.steps.length - 1];
    return meta.steps.find((s) => s.start <= t && t < s.end) || (last && t >= last.end ? last : null);
  }}
  function show(t) {{
    const s = stepAt(t);
    document.getElementById("bt-step").textContent = s
      ? `step ${{s.index + 1}}/${{meta.steps.length}}: ${{s.action}}${{s.target ? " " + s.target : ""}}`
      : (meta.steps.length ? "" : "no motion: nothing to play");
    document.getElementById("bt-time").textContent = `${{t.toFixed(1)}} / ${{meta.duration.toFixed(1)}} s`;
    seekBar.value = t;
  }}
  function now() {{
    return animator.actions.reduce((acc, a) => Math.max(acc, a.time), 0);
  }}
  const api = {{
    duration: meta.duration,
    steps: meta.steps,
    moved: meta.moved,
    play() {{ if (animator.actions.length) {{ animator.play(); playButton.textContent = "pause"; }} }},
    pause() {{ animator.pause(); playButton.textContent = "play"; }},
    seek(t) {{
      api.pause();
      animator.seek(t);
      animator.display_progress(t);
      viewer.render();
      show(t);
    }},
    objectPosition(id) {{
      const name = id.replaceAll("%", "%25").replaceAll("/", "%2F");  // as scene3d names the node
      const node = viewer.scene_tree.find(["meshcat", "bt_vla", "objects", name]).object;
      const v = new MeshCat.THREE.Vector3();
      node.getWorldPosition(v);
      viewer.scene_tree.find(["meshcat"]).object.worldToLocal(v);
      return [v.x, v.y, v.z];
    }},
    setVisible(path, visible) {{
      viewer.scene_tree.find(["meshcat", "bt_vla"].concat(path)).object.visible = visible;
      viewer.render();
    }},
  }};
  window.btPlayback = api;
  playButton.addEventListener("click", () => (animator.playing ? api.pause() : api.play()));
  seekBar.addEventListener("input", () => api.seek(parseFloat(seekBar.value)));
  function tick() {{
    if (animator.playing) show(now());
    else if (playButton.textContent === "pause") playButton.textContent = "play";
    requestAnimationFrame(tick);
  }}
  show(0);
  tick();
  window.btReady = true;
}})();
</script>
</body>
</html>
"""
