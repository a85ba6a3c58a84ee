"""The short human summary ``bt-vla run`` prints when ``--json`` is not given."""

from __future__ import annotations

import sys

from bt_vla.record import DecisionRecord


def _marks() -> tuple[str, str, str]:
    encoding = (getattr(sys.stdout, "encoding", None) or "").lower()
    return ("✓", "✗", "→") if "utf" in encoding else ("ok", "FAIL", "->")


def format_summary(record: DecisionRecord, show_trace: bool = False) -> str:
    ok, bad, arrow = _marks()
    r = record
    lines: list[str] = []

    def row(label: str, text: str) -> None:
        lines.append(f"{label:<12}{text}" if len(label) < 12 else f"{label}  {text}")

    task = " + ".join(r.task) if isinstance(r.task, list) else (r.task or "-")
    row("decision", f"{r.decision}  ({task})")
    if r.question:
        row("question", r.question)
    if r.candidates:
        row("candidates", ", ".join(r.candidates))
    if r.targets:
        row("target", ", ".join(r.targets) + (f"  {arrow} {r.destination}" if r.destination else ""))
    c = r.confidence
    row(
        "confidence",
        f"{c['overall']:.2f} {c['level']}  (perception {c['perception']:.2f}, language {c['language']:.2f}, "
        f"grounding {c['grounding']:.2f})" + ("  - confirm before acting" if r.requires_confirmation else ""),
    )
    if r.unknown_words:
        row("not understood", ", ".join(r.unknown_words))
    for i, check in enumerate(r.safety):
        mark = ok if check["passed"] else bad
        row("safety" if i == 0 else "", f"{mark} {check['check']}: {check['detail']}")
    if r.plan:
        steps = []
        for p in r.plan:
            detail = p["params"].get("pose")
            steps.append(f"{p['action']}({detail})" if detail else p["action"])
        row("plan", f" {arrow} ".join(steps))
    outcome = r.outcome
    if r.final_positions:
        outcome += "; " + ", ".join(
            f"{k} now at [{', '.join(f'{v:.3f}' for v in pos)}]" for k, pos in r.final_positions.items()
        )
    row("outcome", outcome)
    for i, reason in enumerate(r.reasons):
        row("why" if i == 0 else "", f"- {reason}")
    row("time", f"{r.timing_ms.get('total', 0.0):.1f} ms  (IK {r.timing_ms.get('ik', 0.0):.1f} ms)")
    if show_trace:
        lines.append("trace")
        for t in r.trace:
            lines.append(f"  {t['tick']:>4}  {t['status']:<8} {t['node']}  {t['message']}")
    return "\n".join(lines)
