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

STYLE = """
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


def esc(value: Any) -> str:
    return html.escape(str(value))


def html_table(headers: list[str], rows: list[list[str]]) -> str:
    head = "".join(f"<th>{esc(h)}</th>" for h in headers)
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
        parts.append(f"<h3>{esc(name)}</h3><div class='tree'>{svg}</div>")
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
    decision = f"<p class='decision'>{esc(r.get('decision'))} — outcome {esc(r.get('outcome'))}</p>" + html_table(
        ["instruction", "task", "targets", "destination", "question"],
        [
            [
                esc(r.get("instruction")),
                esc(r.get("task")),
                esc(", ".join(r.get("targets", []))),
                esc(r.get("destination")),
                esc(r.get("question") or ""),
            ]
        ],
    )
    reasons = "<ul>" + "".join(f"<li>{esc(x)}</li>" for x in r.get("reasons", [])) + "</ul>"
    confidence = html_table(
        ["overall", "level", "perception", "language", "grounding", "needs confirmation"],
        [
            [esc(conf.get(k, "")) for k in ("overall", "level", "perception", "language", "grounding")]
            + [esc(r.get("requires_confirmation"))]
        ],
    )
    grounding_rows = []
    for g in r.get("grounding", []):
        for c in g.get("candidates", []) or [{"id": "(none)", "score": "", "why": ""}]:
            chosen = "✓" if c.get("id") == g.get("chosen") else ""
            grounding_rows.append(
                [
                    esc(g.get("reference")),
                    esc(g.get("status")),
                    esc(c.get("id")),
                    esc(c.get("score")),
                    esc(c.get("why")),
                    chosen,
                ]
            )
    grounding = html_table(["reference", "status", "candidate", "score", "why", "chosen"], grounding_rows)
    safety = html_table(
        ["check", "result", "detail"],
        [
            [
                esc(c["check"]),
                "<span class='pass'>passed</span>" if c["passed"] else "<span class='fail'>FAILED</span>",
                esc(c["detail"]),
            ]
            for c in r.get("safety", [])
        ],
    )
    plan = html_table(
        ["#", "action", "target", "params", "duration (s)"],
        [
            [
                str(i + 1),
                esc(p.get("action")),
                esc(p.get("target")),
                esc(p.get("params", {})),
                esc(p.get("duration_s", "")),
            ]
            for i, p in enumerate(r.get("plan", []))
        ],
    )
    events = html_table(
        ["tick", "event", "what"], [[esc(e["tick"]), esc(e["event"]), esc(e["what"])] for e in r.get("events", [])]
    )
    timeline = html_table(
        ["tick", "node", "status", "message"],
        [
            [esc(t["tick"]), f"<code>{esc(t['node'])}</code>", esc(t["status"]), esc(t.get("message", ""))]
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
        f"<section id='{esc(t.lower().replace(' ', '-'))}'><h2>{esc(t)}</h2>{c}</section>" for t, c in sections
    )
    title = f"bt_vla: {r.get('instruction', '')}"
    return (
        f"<!doctype html><html lang='en'><head><meta charset='utf-8'><title>{esc(title)}</title>"
        f"<style>{STYLE}</style></head><body><h1>{esc(title)}</h1>"
        f"<p>scene {esc(r.get('scene'))}, robot {esc(r.get('robot'))}</p>{body}</body></html>\n"
    )


def _playback_frame(page: str | None, missing: str | None) -> str:
    if page is None:
        return f"<p>No playback{': ' + esc(missing) if missing else ''}.</p>"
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
