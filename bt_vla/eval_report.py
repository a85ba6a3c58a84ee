"""How a suite went, for a terminal (``format_scores``) and as one HTML page (``eval_html``)."""

from __future__ import annotations

from typing import Any

from bt_vla.report import STYLE, esc, html_table

COLUMNS = [
    ("cases", "cases"),
    ("accuracy", "accuracy"),
    ("decision_accuracy", "decision"),
    ("target_accuracy", "target"),
    ("destination_accuracy", "destination"),
    ("over_ask", "over-ask"),
    ("overstep", "overstep"),
    ("safety_violations", "violations"),
    ("crashes", "crashes"),
    ("invalid", "invalid"),
]


def _cell(key: str, value: Any) -> str:
    if value is None:
        return "-"
    if isinstance(value, float):
        return f"{value:.1%}"
    return str(value)


def _row(name: str, scores: dict[str, Any]) -> list[str]:
    latency = scores["latency_ms"]
    ms = [f"{latency[k]:.1f}" if latency[k] is not None else "-" for k in ("p50", "p90", "p99")]
    return [name] + [_cell(k, scores[k]) for k, _ in COLUMNS] + ms


def _align(column: int, cell: Any, width: int) -> str:
    return str(cell).rjust(width) if column else str(cell).ljust(width)


HEADERS = ["", *(h for _, h in COLUMNS), "p50 ms", "p90 ms", "p99 ms"]


def format_scores(result: dict[str, Any], failures: int = 10) -> str:
    rows = [_row("overall", result["overall"])] + [_row(f"  {t}", s) for t, s in result["per_tag"].items()]
    widths = [max(len(str(r[i])) for r in [HEADERS, *rows]) for i in range(len(HEADERS))]
    lines = [
        "  ".join(_align(i, c, w) for i, (c, w) in enumerate(zip(r, widths, strict=True))) for r in [HEADERS, *rows]
    ]
    wrong = [o for o in result["outcomes"] if not o["ok"]]
    if wrong and failures:
        lines.append("")
        lines.append(
            f"{len(wrong)} cases did not go as labelled"
            + (f"; the first {failures}:" if len(wrong) > failures else ":")
        )
        for o in wrong[:failures]:
            lines.append(f"  {o['id']}: expected {o['expect']}, {o.get('why') or o.get('error') or o['got']}")
    return "\n".join(lines)


def eval_html(result: dict[str, Any], title: str) -> str:
    rows = [[esc(c) for c in _row("overall", result["overall"])]] + [
        [esc(c) for c in _row(t, s)] for t, s in result["per_tag"].items()
    ]
    wrong = [o for o in result["outcomes"] if not o["ok"]]
    failures = html_table(
        ["case", "expected", "got", "why"],
        [
            [esc(o["id"]), esc(o["expect"]), esc(o["got"]), esc(o.get("why") or o.get("error") or "")]
            for o in wrong[:500]
        ],
    )
    more = f"<p>and {len(wrong) - 500} more (all in --out).</p>" if len(wrong) > 500 else ""
    calibration = ""
    if result.get("calibration"):
        from bt_vla.calibration import png_data_uri, reliability_png

        rel = result["calibration"]
        rows_cal = [
            [f"{r['bin'][0]:.1f}-{r['bin'][1]:.1f}", str(r["cases"]), f"{r['confidence']:.3f}", f"{r['accuracy']:.1%}"]
            for r in rel["bins"]
        ]
        ece = "-" if rel["ece"] is None else f"{rel['ece']:.3f}"
        calibration = (
            f"<section id='calibration'><h2>Calibration (ECE {ece})</h2>"
            f"<img alt='reliability diagram' src='{png_data_uri(reliability_png(rel))}'>"
            f"{html_table(['stated confidence', 'cases', 'mean stated', 'accuracy'], rows_cal)}</section>"
        )
    speed = ""
    if result.get("seconds") is not None:
        rate = result["decisions_per_second"] or 0.0
        speed = f"<p>{result['overall']['cases']} cases in {result['seconds']:.1f} s ({rate:.0f} decisions/s)</p>"
    return (
        f"<!doctype html><html lang='en'><head><meta charset='utf-8'><title>{esc(title)}</title>"
        f"<style>{STYLE}</style></head><body><h1>{esc(title)}</h1>{speed}"
        f"<section id='scores'><h2>Scores</h2>{html_table(HEADERS, rows)}</section>"
        f"{calibration}"
        f"<section id='failures'><h2>Cases that did not go as labelled ({len(wrong)})</h2>{failures}{more}</section>"
        "</body></html>\n"
    )
