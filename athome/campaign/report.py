"""A campaign's report: ``report.md`` and a self-contained ``report.html`` with the score
histogram (``histogram.png``), per-item success bars (``items.png``) and the worst trials, each
rerun alone with a recorded trace and its own trial report and top view
(:func:`executive.report.write_report`, :mod:`executive.topview`) under ``worst/seed-S/``.
"""

from __future__ import annotations

import base64
import html
import io
import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from executive.record import write_atomically
from executive.report import FIG_DPI, md_escape

FILES = ("report.md", "report.html", "histogram.png", "items.png", "campaign.json")


def _png(fig: Figure) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=FIG_DPI)
    return buf.getvalue()


def histogram_png(shares: Sequence[float], title: str) -> bytes:
    """Histogram of the trials' shares of the attainable points (bins of 0.05)."""
    fig = Figure(figsize=(7, 3.6), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    lo = min(0.0, min(shares, default=0.0))
    bins = [lo + 0.05 * i for i in range(int(round((1.05 - lo) / 0.05)) + 1)]
    ax.hist(list(shares), bins=bins, color="#4878a8", edgecolor="white")
    ax.set_xlabel("share of the attainable points")
    ax.set_ylabel("trials")
    ax.set_title(title)
    return _png(fig)


def items_png(items: Mapping[str, Mapping[str, Any]]) -> bytes:
    """Horizontal bars: each item's success (main, bonus) or incurred (penalty, deus) rate."""
    rows = list(items.items())
    fig = Figure(figsize=(7, 0.32 * len(rows) + 1.0), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    names = [f"{k} ({v['kind']})" for k, v in rows]
    rates = [v.get("incurred_rate", v.get("success_rate", 0.0)) for _, v in rows]
    colours = [
        "#c44e52"
        if v["kind"] in ("penalty", "deus")
        else "#55a868"
        if v["attainable"]
        else "#bbbbbb"
        for _, v in rows
    ]
    ax.barh(range(len(rows)), rates, color=colours)
    ax.set_yticks(range(len(rows)), names, fontsize=8)
    ax.invert_yaxis()
    ax.set_xlim(0, 1)
    ax.set_xlabel("success rate (green), incurred rate (red), not attainable (grey)")
    return _png(fig)


def _figure_rows(summary: Mapping[str, Any]) -> list[tuple[str, str]]:
    keys = (
        "task", "rules", "scenario", "trials", "seed", "backend", "workers", "faults",
        "max_points", "attainable_points", "mean_share", "p5_share", "min_share", "mean_score",
        "success_rate", "crashes", "timeouts", "no_progress_stops", "wall_s",
    )  # fmt: skip
    return [(k, str(summary.get(k))) for k in keys if k in summary]


def write_campaign_report(
    out: Path,
    summary: Mapping[str, Any],
    records: Sequence[Mapping[str, Any]],
    shares: Sequence[float],
    worst: Sequence[Mapping[str, Any]],
) -> list[Path]:
    """Write the report files into ``out``; ``worst``: ``{seed, share, dir, rerun_score}``."""
    out.mkdir(parents=True, exist_ok=True)
    title = f"{summary['task']} {summary['rules']}, {summary['trials']} trials"
    hist = histogram_png(shares, title)
    bars = items_png(summary["items"])
    write_atomically(out / "histogram.png", hist)
    write_atomically(out / "items.png", bars)
    payload = {"summary": summary, "trials": list(records)}
    write_atomically(out / "campaign.json", json.dumps(payload, indent=1).encode())
    write_atomically(out / "report.md", _markdown(summary, records, worst).encode())
    write_atomically(out / "report.html", _html(summary, worst, hist, bars, out).encode())
    return [out / f for f in FILES]


def _item_rows(summary: Mapping[str, Any]) -> list[list[str]]:
    out = []
    for k, v in summary["items"].items():
        rate = v.get("incurred_rate", v.get("success_rate"))
        out.append(
            [k, v["kind"], str(v["points"]), str(v["attempts"]), str(v["count"]), f"{rate:.2f}",
             "yes" if v["attainable"] else summary["unattainable"].get(k, "-")]
        )  # fmt: skip
    return out


def _markdown(
    summary: Mapping[str, Any], records: Sequence[Mapping[str, Any]], worst: Sequence[Any]
) -> str:
    lines = [f"# Campaign: {summary['task']} {summary['rules']}", ""]
    lines += ["| figure | value |", "|---|---|"]
    lines += [f"| {k} | {md_escape(v)} |" for k, v in _figure_rows(summary)]
    lines += ["", "![score histogram](histogram.png)", "", "## Items", ""]
    lines += ["| item | kind | points | attempts | count | rate | attainable |",
              "|---|---|---:|---:|---:|---:|---|"]  # fmt: skip
    lines += ["| " + " | ".join(md_escape(c) for c in row) + " |" for row in _item_rows(summary)]
    lines += ["", "![per-item rates](items.png)", "", "## Worst trials", ""]
    for w in worst:
        same = "same score" if w.get("rerun_score") == w["score"] else "DIFFERENT score"
        lines.append(
            f"- seed {w['seed']}: score {w['score']} (share {w['share']:.2f}), {w['outcome']}"
            f" {md_escape(w.get('reason') or '')}; rerun alone: {same} "
            f"([report]({w['dir']}/report.md), ![top view]({w['dir']}/topview.png))"
        )
        lines.append(f"  `{w['command']}`")
    crashes = [r for r in records if r["outcome"] == "CRASH"]
    if crashes:
        lines += ["", "## Crashes", ""]
        lines += [f"- seed {r['seed']}: {md_escape(r['reason'])}" for r in crashes]
    return "\n".join(lines) + "\n"


def _img(data: bytes, alt: str) -> str:
    return f'<img alt="{alt}" src="data:image/png;base64,{base64.b64encode(data).decode()}">'


def _html(
    summary: Mapping[str, Any], worst: Sequence[Any], hist: bytes, bars: bytes, out: Path
) -> str:
    e = html.escape
    figs = "".join(f"<tr><th>{e(k)}</th><td>{e(v)}</td></tr>" for k, v in _figure_rows(summary))
    items = "".join(
        "<tr>" + "".join(f"<td>{e(c)}</td>" for c in row) + "</tr>" for row in _item_rows(summary)
    )
    parts = [
        f"<!doctype html><html><head><meta charset='utf-8'><title>{e(summary['task'])} "
        f"campaign</title></head><body><h1>Campaign: {e(summary['task'])} "
        f"{e(summary['rules'])}</h1><table>{figs}</table>",
        _img(hist, "score histogram"),
        "<h2>Items</h2><table><tr><th>item</th><th>kind</th><th>points</th><th>attempts</th>"
        f"<th>count</th><th>rate</th><th>attainable</th></tr>{items}</table>",
        _img(bars, "per-item rates"),
        "<h2>Worst trials</h2>",
    ]
    for w in worst:
        parts.append(
            f"<h3>seed {w['seed']}: score {w['score']} (share {w['share']:.2f}), "
            f"{e(w['outcome'])} {e(w.get('reason') or '')}</h3><p><code>{e(w['command'])}</code>"
            f"</p>"
        )
        png = out / w["dir"] / "topview.png"
        if png.is_file():
            parts.append(_img(png.read_bytes(), f"top view of seed {w['seed']}"))
    parts.append("</body></html>")
    return "\n".join(parts)
