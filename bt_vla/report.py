"""A one-page HTML report of a decision, to read or to send to a colleague: the decision, the reasons,
the confidence breakdown, the grounding candidates and their scores, the safety-check table, the plan,
the 3D playback of the plan, the trees that ran (drawn with graphviz and coloured by status, when ``dot`` is
installed), the events and a tick-by-tick timeline. One self-contained file: no network, no external
styles; the only script is the playback's, inside a sandboxed frame.
"""

from __future__ import annotations

import html
import shutil
import subprocess
from pathlib import Path
from typing import Any

from bt_vla.errors import BtVlaError
from bt_vla.record import DecisionRecord
from bt_vla.resources import check_output_path
from bt_vla.tree_loader import TreeLibrary

_STYLE = """
body{font-family:system-ui,Helvetica,Arial,sans-serif;margin:2em auto;max-width:70em;color:#222}
h1{font-size:1.5em}h2{font-size:1.15em;margin-top:1.6em;border-bottom:1px solid #ddd}
table{border-collapse:collapse;margin:.4em 0}td,th{border:1px solid #ddd;padding:.25em .6em;text-align:left;
vertical-align:top;font-size:.92em}th{background:#f4f4f4}.pass{color:#1b7a3a}.fail{color:#b3261e;font-weight:600}
.decision{font-size:1.2em;font-weight:600}.tree svg{max-width:100%;height:auto}code{font-size:.92em}
"""


SECTIONS = (
    "Decision",
    "Reasons",
    "Confidence",
    "Grounding",
    "Safety checks",
    "Plan",
    "Playback",
    "Trees",
    "Events",
    "Timeline",
)  # the report's sections, in order


def _e(value: Any) -> str:
    return html.escape(str(value))


def _table(headers: list[str], rows: list[list[str]]) -> str:
    head = "".join(f"<th>{_e(h)}</th>" for h in headers)
    body = "".join("<tr>" + "".join(f"<td>{c}</td>" for c in row) + "</tr>" for row in rows)
    return f"<table><tr>{head}</tr>{body}</table>"


def _tree_svgs(record: dict[str, Any], library: TreeLibrary) -> str:
    """The trees that ran, as inline SVG coloured by the statuses in the trace (or a note without dot)."""
    tasks = record.get("task")
    names = tasks if isinstance(tasks, list) else [tasks] if tasks else []
    if not names:
        return "<p>No tree ran.</p>"
    if shutil.which("dot") is None:
        return "<p>Install graphviz (<code>dot</code>) to include pictures of the trees.</p>"
    from bt_vla.tree_picture import mark_statuses, to_dot

    parts = []
    for name in dict.fromkeys(names):
        spec = library.get(name)
        placeholders = {p: d.get("default", f"<{p}>") for p, d in spec.params.items()}
        root = library.build(name, None, placeholders, check_values=False)
        mark_statuses(root, record.get("trace", []))
        done = subprocess.run(["dot", "-Tsvg"], input=to_dot(root, True).encode(), capture_output=True, timeout=60)
        svg = done.stdout.decode("utf-8", "replace")
        svg = svg[svg.find("<svg") :] if "<svg" in svg else "<p>dot could not draw this tree.</p>"
        parts.append(f"<h3>{_e(name)}</h3><div class='tree'>{svg}</div>")
    return "".join(parts)


def report_html(
    record: DecisionRecord | dict[str, Any],
    library: TreeLibrary | None = None,
    playback_page: str | None = None,
    playback_missing: str | None = None,
) -> str:
    """The page; ``playback_page`` (``bt_vla.playback.playback_page``) is embedded as a sandboxed frame,
    and ``playback_missing`` says why there is none."""
    r = record.to_dict() if isinstance(record, DecisionRecord) else record
    library = library or TreeLibrary()
    conf = r.get("confidence", {})
    decision = f"<p class='decision'>{_e(r.get('decision'))} — outcome {_e(r.get('outcome'))}</p>" + _table(
        ["instruction", "task", "targets", "destination", "question"],
        [
            [
                _e(r.get("instruction")),
                _e(r.get("task")),
                _e(", ".join(r.get("targets", []))),
                _e(r.get("destination")),
                _e(r.get("question") or ""),
            ]
        ],
    )
    reasons = "<ul>" + "".join(f"<li>{_e(x)}</li>" for x in r.get("reasons", [])) + "</ul>"
    confidence = _table(
        ["overall", "level", "perception", "language", "grounding", "needs confirmation"],
        [
            [_e(conf.get(k, "")) for k in ("overall", "level", "perception", "language", "grounding")]
            + [_e(r.get("requires_confirmation"))]
        ],
    )
    grounding_rows = []
    for g in r.get("grounding", []):
        for c in g.get("candidates", []) or [{"id": "(none)", "score": "", "why": ""}]:
            chosen = "✓" if c.get("id") == g.get("chosen") else ""
            grounding_rows.append(
                [
                    _e(g.get("reference")),
                    _e(g.get("status")),
                    _e(c.get("id")),
                    _e(c.get("score")),
                    _e(c.get("why")),
                    chosen,
                ]
            )
    grounding = _table(["reference", "status", "candidate", "score", "why", "chosen"], grounding_rows)
    safety = _table(
        ["check", "result", "detail"],
        [
            [
                _e(c["check"]),
                "<span class='pass'>passed</span>" if c["passed"] else "<span class='fail'>FAILED</span>",
                _e(c["detail"]),
            ]
            for c in r.get("safety", [])
        ],
    )
    plan = _table(
        ["#", "action", "target", "params", "duration (s)"],
        [
            [str(i + 1), _e(p.get("action")), _e(p.get("target")), _e(p.get("params", {})), _e(p.get("duration_s", ""))]
            for i, p in enumerate(r.get("plan", []))
        ],
    )
    events = _table(
        ["tick", "event", "what"], [[_e(e["tick"]), _e(e["event"]), _e(e["what"])] for e in r.get("events", [])]
    )
    timeline = _table(
        ["tick", "node", "status", "message"],
        [
            [_e(t["tick"]), f"<code>{_e(t['node'])}</code>", _e(t["status"]), _e(t.get("message", ""))]
            for t in r.get("trace", [])
        ],
    )
    contents = [
        decision,
        reasons,
        confidence,
        grounding,
        safety,
        plan,
        _playback_frame(playback_page, playback_missing),
        _tree_svgs(r, library),
        events if r.get("events") else "<p>No world events.</p>",
        timeline,
    ]
    sections = list(zip(SECTIONS, contents, strict=True))
    body = "".join(
        f"<section id='{_e(t.lower().replace(' ', '-'))}'><h2>{_e(t)}</h2>{c}</section>" for t, c in sections
    )
    title = f"bt_vla: {r.get('instruction', '')}"
    return (
        f"<!doctype html><html lang='en'><head><meta charset='utf-8'><title>{_e(title)}</title>"
        f"<style>{_STYLE}</style></head><body><h1>{_e(title)}</h1>"
        f"<p>scene {_e(r.get('scene'))}, robot {_e(r.get('robot'))}</p>{body}</body></html>\n"
    )


def _playback_frame(page: str | None, missing: str | None) -> str:
    if page is None:
        return f"<p>No playback{': ' + _e(missing) if missing else ''}.</p>"
    # srcdoc keeps the report one file; the frame may run its script but reaches nothing outside itself
    return (
        f"<iframe id='playback-frame' title='plan playback' sandbox='allow-scripts' "
        f"style='width:100%;height:520px;border:1px solid #ccd' srcdoc=\"{html.escape(page, quote=True)}\"></iframe>"
    )


def write_report(
    path: Path,
    record: DecisionRecord,
    library: TreeLibrary | None = None,
    playback_page: str | None = None,
    playback_missing: str | None = None,
) -> None:
    check_output_path(path, "--report")
    try:
        path.write_text(report_html(record, library, playback_page, playback_missing), encoding="utf-8")
    except OSError as exc:
        raise BtVlaError(f"{path}: cannot write the report: {exc.strerror or exc}") from exc
