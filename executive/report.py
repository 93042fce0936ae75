"""The trial report, rebuilt from a trace alone.

:func:`write_report` writes ``report.md``, ``report.html`` (self-contained:
inline CSS, the top view embedded as a base64 PNG) and ``topview.png`` (drawn by
:mod:`executive.topview`). :func:`report_text` gives the markdown for printing.
"""

from __future__ import annotations

import base64
import html
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from executive import events as ev
from executive.record import REPORT_FILES, write_atomically
from executive.topview import (
    FIG_DPI,
    FIG_SIZE_IN,
    draw_arena,
    plain_label,
    signed_points,
    topview_figure,
    topview_png,
)
from executive.trace_reader import TimelineEntry, Trace

__all__ = ["FIG_DPI", "FIG_SIZE_IN", "FILE_NAMES", "FORMATS", "clock", "draw_arena",
           "md_escape", "plain_label", "report_html", "report_text", "topview_figure",
           "topview_png", "write_report"]  # fmt: skip

FORMATS = ("md", "html", "png")
FILE_NAMES = dict(zip(FORMATS, REPORT_FILES, strict=True))
INCOMPLETE = "incomplete trace (no end record)"


# --- what the report says (shared by markdown and HTML) ------------------------------------------


@dataclass(frozen=True, slots=True)
class _ItemRow:
    id: str
    kind: str
    count: int
    points: int
    what: str


@dataclass(frozen=True, slots=True)
class _Summary:
    title: str
    facts: list[tuple[str, str]]  # task, rules, scenario, seed, adapter, started
    outcome: str  # SUCCESS | FAILURE | TIMEOUT | INCOMPLETE
    outcome_text: str  # the outcome with its reason
    reason: str  # the reason alone ("" if none)
    score_text: str
    items: list[_ItemRow]
    total: int | None
    timeline: list[TimelineEntry]
    counts: list[tuple[str, str]]
    timing: list[tuple[str, str]]
    warnings: list[str]


def _opt(v: Any) -> str:
    return "—" if v is None else str(v)


def _seconds(v: float) -> str:
    return f"{v:.1f} s"


def clock(t_s: float) -> str:
    """``m:ss.s`` for a time [s] since the start of the trial."""
    m, s = divmod(max(t_s, 0.0), 60.0)
    return f"{int(m)}:{s:04.1f}"


def _summarise(trace: Trace) -> _Summary:
    meta, end = trace.meta, trace.end
    title = (
        f"{meta['task']} ({meta['rules']}) — scenario {_opt(meta.get('scenario'))}, "
        f"seed {_opt(meta.get('seed'))}"
    )
    facts = [
        ("Task", str(meta["task"])),
        ("Rules", str(meta["rules"])),
        ("Scenario", _opt(meta.get("scenario"))),
        ("Seed", _opt(meta.get("seed"))),
        ("Adapter", _opt(meta.get("adapter"))),
        ("Started at", _opt(meta.get("started_at"))),
    ]
    scored = sum(int(e.data["points"]) for e in trace.events_of(ev.SCORE))
    if end is not None:
        outcome = str(end["outcome"])
        reason = str(end["reason"] or "")
        outcome_text = outcome + (f" — {reason}" if reason else "")
        score_text = f"{end['score']} / {end['max_score']}"
        items = [
            _ItemRow(i["id"], i["kind"], i["count"], i["points"], i["what"]) for i in end["items"]
        ]
        total: int | None = int(end["score"])
    else:
        outcome = "INCOMPLETE"
        outcome_text = reason = INCOMPLETE
        score_text = (
            f"unknown / {trace.score_sheet.max_score} ({INCOMPLETE}; score events in the trace "
            f"add up to {scored:+d})"
        )
        items = [_ItemRow(i.id, i.kind, 0, 0, i.what) for i in trace.score_sheet.items]
        total = None

    heard = trace.events_of(ev.HEARD)
    nothing = sum(1 for e in heard if e.data["text"] is None)
    nav_results: dict[str, int] = {}
    for e in trace.events_of(ev.NAV_RESULT):
        nav_results[e.data["status"]] = nav_results.get(e.data["status"], 0) + 1
    timeline = trace.timeline()
    failures = sum(1 for e in timeline if e.kind == "failure")
    counts = [
        ("Said", str(len(trace.events_of(ev.SAID)))),
        ("Heard", f"{len(heard)} ({nothing} with nothing heard)"),
        ("Collisions", str(len(trace.events_of(ev.COLLISION)))),
        ("Navigation goals", str(len(trace.events_of(ev.NAV_GOAL)))),
        (
            "Navigation results",
            ", ".join(f"{n} {s}" for s, n in sorted(nav_results.items())) or "0",
        ),
        ("Score events", f"{len(trace.events_of(ev.SCORE))} (sum {scored:+d})"),
        ("Task steps", str(len(trace.events_of(ev.STEP)))),
        ("Node failures", str(failures)),
    ]

    if end is not None:
        sim, wall = float(end["sim_time_s"]), float(end["wall_time_s"])
        rtf = f"{sim / wall:.2f}×" if wall > 0 else "—"
        timing = [
            ("Sim time", _seconds(sim)),
            ("Wall time", _seconds(wall)),
            ("Real-time factor", rtf),
            ("Ticks", str(end["ticks"])),
        ]
    else:
        timing = [
            ("Sim time", f"at least {_seconds(trace.last_t)} (last record)"),
            ("Wall time", f"— ({INCOMPLETE})"),
            ("Real-time factor", "—"),
        ]
    for key, label, unit in (
        ("tick_hz", "Tick rate", " Hz"),
        ("time_limit_s", "Time limit", " s"),
        ("no_progress_s", "No-progress limit", " s"),
    ):
        if meta.get(key) is not None:
            timing.append((label, f"{meta[key]}{unit}"))

    return _Summary(
        title=title,
        facts=facts,
        outcome=outcome,
        outcome_text=outcome_text,
        reason=reason,
        score_text=score_text,
        items=items,
        total=total,
        timeline=timeline,
        counts=counts,
        timing=timing,
        warnings=list(trace.warnings),
    )


def _timeline_what(e: TimelineEntry) -> str:
    if e.kind == ev.STEP:
        end = e.end if e.end is not None else e.t
        return f"step “{e.text}” begins (until {clock(end)}, {end - e.t:.1f} s)"
    return e.text


# --- markdown -------------------------------------------------------------------------------------

# "_" only where it could start or end emphasis: identifiers like enter_arena stay readable.
_MD_SPECIAL = re.compile(r"([\\`*\[\]<>|#]|(?<![0-9A-Za-z])_|_(?![0-9A-Za-z]))")


def md_escape(text: str) -> str:
    """Text safe inside a markdown table cell (no HTML, no table breaks, one line)."""
    one_line = " ".join(str(text).split())
    return _MD_SPECIAL.sub(r"\\\1", one_line)


def _md_table(header: Sequence[str], rows: Iterable[Sequence[str]], align: str) -> list[str]:
    seps = {"l": "---", "r": "---:", "c": ":---:"}
    out = ["| " + " | ".join(header) + " |", "|" + "|".join(seps[a] for a in align) + "|"]
    out.extend("| " + " | ".join(md_escape(c) for c in row) + " |" for row in rows)
    return out


def report_text(trace: Trace, *, image: str | None = None) -> str:
    """The report as markdown; ``image`` is a relative path of the top view to link."""
    return _markdown(_summarise(trace), image)


def _markdown(s: _Summary, image: str | None) -> str:
    lines = [f"# {md_escape(s.title)}", ""]
    lines += [f"- **{k}:** {md_escape(v)}" for k, v in s.facts]
    lines += [
        "",
        f"**Outcome:** {md_escape(s.outcome_text)}",
        "",
        f"**Score:** {md_escape(s.score_text)}",
        "",
    ]
    if s.warnings:
        lines += ["## Warnings", ""] + [f"- {md_escape(w)}" for w in s.warnings] + [""]
    lines += ["## Score", ""]
    rows = [(i.id, i.kind, str(i.count), signed_points(i.points), i.what) for i in s.items]
    rows.append(("total", "", "", "—" if s.total is None else str(s.total), ""))
    lines += _md_table(("Item", "Kind", "Count", "Points", "Description"), rows, "llrrl")
    lines += ["", "## Timeline", ""]
    if s.timeline:
        rows = [(clock(e.t), e.step or "—", _timeline_what(e)) for e in s.timeline]
        lines += _md_table(("Time", "Step", "What happened"), rows, "rll")
    else:
        lines.append("Nothing happened (no steps, speech, score, navigation or failures).")
    lines += ["", "## Counts", ""]
    lines += _md_table(("What", "Count"), s.counts, "lr")
    lines += ["", "## Timing", ""]
    lines += _md_table(("What", "Value"), s.timing, "lr")
    if image is not None:
        lines += ["", "## Top view", "", f"![top view]({image})"]
    return "\n".join(lines) + "\n"


# --- HTML -----------------------------------------------------------------------------------------

_CSS = """
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 60em; color: #222;
       padding: 0 1em; }
h1 { margin-bottom: 0.2em; }
.facts { color: #555; margin-top: 0; }
.outcome { display: inline-block; padding: 0.2em 0.7em; border-radius: 0.3em; color: white;
           font-weight: bold; }
.SUCCESS { background: #2e7d32; } .FAILURE { background: #c62828; }
.TIMEOUT { background: #ef6c00; } .INCOMPLETE { background: #616161; }
table { border-collapse: collapse; margin: 0.5em 0 1.5em 0; }
th, td { border: 1px solid #ddd; padding: 0.25em 0.6em; text-align: left; vertical-align: top; }
th { background: #f3f3f3; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
tr.step td { background: #eef4fb; font-weight: 600; }
tr.failure td, tr.collision td { color: #b71c1c; }
tr.score td { color: #1b5e20; }
tr.penalty td, tr.deus td { color: #b71c1c; }
tr.total td { font-weight: 600; border-top: 2px solid #999; }
.warn { color: #8a6d00; }
img { max-width: 100%; border: 1px solid #ddd; }
"""


def _esc(text: object) -> str:
    return html.escape(str(text), quote=True)


def _html_table(
    header: Sequence[str], rows: Iterable[tuple[Sequence[str], str]], numeric: set[int]
) -> str:
    """``rows`` are (cells, css class of the row)."""
    out = ["<table>", "<tr>" + "".join(f"<th>{_esc(h)}</th>" for h in header) + "</tr>"]
    for cells, css in rows:
        tds = "".join(
            f'<td class="num">{_esc(c)}</td>' if i in numeric else f"<td>{_esc(c)}</td>"
            for i, c in enumerate(cells)
        )
        out.append(f'<tr class="{_esc(css)}">{tds}</tr>' if css else f"<tr>{tds}</tr>")
    out.append("</table>")
    return "\n".join(out)


def report_html(trace: Trace, *, png: bytes | None = None) -> str:
    """The report as one self-contained HTML page (``png`` embedded as base64)."""
    return _html(_summarise(trace), png)


def _html(s: _Summary, png: bytes | None) -> str:
    facts = " · ".join(f"{_esc(k)}: <b>{_esc(v)}</b>" for k, v in s.facts)
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f"<title>{_esc(s.title)} — {_esc(s.outcome)}</title>",
        f"<style>{_CSS}</style></head><body>",
        f"<h1>{_esc(s.title)}</h1>",
        f'<p class="facts">{facts}</p>',
        f'<p><span class="outcome {_esc(s.outcome)}">{_esc(s.outcome)}</span> {_esc(s.reason)}</p>',
        f"<p><b>Score:</b> {_esc(s.score_text)}</p>",
    ]
    if s.warnings:
        parts.append("<h2>Warnings</h2><ul>")
        parts += [f'<li class="warn">{_esc(w)}</li>' for w in s.warnings]
        parts.append("</ul>")
    item_rows = [
        ((i.id, i.kind, str(i.count), signed_points(i.points), i.what), i.kind) for i in s.items
    ]
    item_rows.append((("total", "", "", "—" if s.total is None else str(s.total), ""), "total"))
    parts += [
        "<h2>Score</h2>",
        _html_table(("Item", "Kind", "Count", "Points", "Description"), item_rows, {2, 3}),
    ]
    if png is not None:
        data = base64.b64encode(png).decode("ascii")
        parts += [
            "<h2>Top view</h2>",
            f'<img alt="top view of the arena" src="data:image/png;base64,{data}">',
        ]
    parts.append("<h2>Timeline</h2>")
    if s.timeline:
        tl_rows = [((clock(e.t), e.step or "—", _timeline_what(e)), e.kind) for e in s.timeline]
        parts.append(_html_table(("Time", "Step", "What happened"), tl_rows, {0}))
    else:
        parts.append("<p>Nothing happened (no steps, speech, score, navigation or failures).</p>")
    parts += [
        "<h2>Counts</h2>",
        _html_table(("What", "Count"), [(r, "") for r in s.counts], {1}),
        "<h2>Timing</h2>",
        _html_table(("What", "Value"), [(r, "") for r in s.timing], {1}),
        "</body></html>",
    ]
    return "\n".join(parts) + "\n"


def write_report(trace: Trace, out_dir: Path, *, formats: Sequence[str] = FORMATS) -> list[Path]:
    """Write the report files chosen by ``formats`` into ``out_dir``; returns their paths.

    The HTML page embeds the top view as a base64 PNG, so it stands alone. Each file is
    written to a temporary name and renamed into place, so it is either the old file or the
    whole new one; a write error (a full disk) raises :class:`~executive.record.WriteError`
    naming the file, after the files before it were written.
    """
    unknown = [f for f in formats if f not in FORMATS]
    if unknown:
        raise ValueError(f"unknown report format(s) {unknown}; choose from {list(FORMATS)}")
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    png = topview_png(trace) if ("png" in formats or "html" in formats) else None
    summary = _summarise(trace)  # once for both text formats
    contents: list[tuple[str, bytes]] = []
    if "md" in formats:
        image = FILE_NAMES["png"] if "png" in formats else None
        contents.append(("md", _markdown(summary, image).encode("utf-8")))
    if "html" in formats:
        contents.append(("html", _html(summary, png).encode("utf-8")))
    if "png" in formats and png is not None:
        contents.append(("png", png))
    written = []
    for fmt, data in contents:
        path = out_dir / FILE_NAMES[fmt]
        write_atomically(path, data)
        written.append(path)
    return written
