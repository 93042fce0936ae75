"""The trial report, rebuilt from a trace alone.

:func:`write_report` writes ``report.md``, ``report.html`` (self-contained:
inline CSS, the top view embedded as a base64 PNG) and ``topview.png``.
:func:`report_text` gives the markdown for printing. Matplotlib is used through
its object API on an Agg canvas, so no global backend is set for anyone else.
"""

from __future__ import annotations

import base64
import html
import io
import math
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection, PolyCollection
from matplotlib.colors import to_rgba
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from matplotlib.path import Path as MplPath

from executive import events as ev
from executive.record import REPORT_FILES, write_atomically
from executive.trace_reader import TimelineEntry, Trace, TraceEvent, Track
from world_model.places import point_in_polygon, polygon_centroid

FORMATS = ("md", "html", "png")
FILE_NAMES = dict(zip(FORMATS, REPORT_FILES, strict=True))
FIG_SIZE_IN = (8.0, 6.0)
FIG_DPI = 110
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


def _signed(points: int) -> str:
    return f"{points:+d}" if points else "0"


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
    rows = [(i.id, i.kind, str(i.count), _signed(i.points), i.what) for i in s.items]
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
    item_rows = [((i.id, i.kind, str(i.count), _signed(i.points), i.what), i.kind) for i in s.items]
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


# --- top view -------------------------------------------------------------------------------------

_ROOM_COLOURS = ("#8dd3c7", "#ffffb3", "#bebada", "#fb8072", "#80b1d3", "#fdb462", "#b3de69")
_PEOPLE_COLOURS = ("#e6550d", "#756bb1", "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f")
_WALL = "#2b2b2b"
_FURNITURE, _FURNITURE_EDGE = "#bdbdbd", "#757575"
_DOOR_OPEN, _DOOR_CLOSED = "#2ca02c", "#d62728"
_LOCATION = "#424242"
_GOAL = "#08519c"
_SPEECH = "#1f3b73"
_POINT_AT = "#c51b8a"
_COLLISION = "#d62728"
_SCORE_PLUS, _SCORE_MINUS = "#ffc107", "#9c27b0"
_LABEL = "#333333"


def _speech_marker() -> MplPath:
    """A speech bubble whose tail tip is at the marker's anchor point."""
    verts = [(0.0, 0.0), (0.5, 0.6), (1.6, 0.6), (1.6, 1.6), (-0.4, 1.6), (-0.4, 0.6), (0.1, 0.6)]
    codes = [MplPath.MOVETO] + [MplPath.LINETO] * 6 + [MplPath.CLOSEPOLY]
    return MplPath([*verts, (0.0, 0.0)], codes)


def _proxy(label: str, **style: Any) -> Line2D:
    """A legend entry drawn like ``style`` (Line2D keywords)."""
    style.setdefault("linestyle", "none")
    return Line2D([], [], label=label, **style)


def _door_states(trace: Trace) -> dict[str, bool]:
    """Whether each door is open at the end: the arena's state updated by door events."""
    state = {d["name"]: bool(d["open"]) for d in (trace.arena or {}).get("doors", [])}
    for e in trace.events_of(ev.DOOR):
        state[e.data["door"]] = bool(e.data["open"])
    return state


def _extent(points: Sequence[np.ndarray], bounds: Sequence[float] | None) -> tuple[float, ...]:
    """(xmin, ymin, xmax, ymax) [m] covering the arena bounds and all drawn points, padded."""
    xs: list[float] = []
    ys: list[float] = []
    if bounds is not None:
        xs += [bounds[0], bounds[2]]
        ys += [bounds[1], bounds[3]]
    for p in points:
        p = p[~np.isnan(p[:, :2]).any(axis=1)] if p.size else p
        if p.size:
            xs += [float(p[:, 0].min()), float(p[:, 0].max())]
            ys += [float(p[:, 1].min()), float(p[:, 1].max())]
    if not xs:
        return (-1.0, -1.0, 1.0, 1.0)
    x0, x1, y0, y1 = min(xs), max(xs), min(ys), max(ys)
    pad = 0.04 * max(x1 - x0, y1 - y0, 1.0)
    return (x0 - pad, y0 - pad, x1 + pad, y1 + pad)


def _poly(polygon: list[list[float]]) -> tuple[tuple[float, float], ...]:
    return tuple((float(x), float(y)) for x, y in polygon)


def _centre(polygon: list[list[float]]) -> tuple[float, float]:
    return polygon_centroid(_poly(polygon))


def _room_label_at(
    room: dict[str, Any], rooms: list[dict[str, Any]]
) -> tuple[float, float, str, str]:
    """Where to write a room's name: its centroid, or its top-left corner when the centroid
    lies in another room (an "outside" room around the flat)."""
    cx, cy = _centre(room["polygon"])
    inside_other = any(
        r is not room and point_in_polygon(cx, cy, _poly(r["polygon"])) for r in rooms
    )
    if not inside_other:
        return cx, cy, "center", "center"
    pts = np.asarray(room["polygon"], dtype=float)
    (x0, y0), (x1, y1) = pts.min(axis=0), pts.max(axis=0)
    return x0 + 0.02 * (x1 - x0), y1 - 0.02 * (y1 - y0), "left", "top"


# Labels placed first win; a later name overlapping a placed label is dropped.
_LABEL_PRIORITY = ("label:score", "label:room", "label:door", "label:location", "label:furniture")


def _declutter(fig: Figure, ax: Any, furniture: list[dict[str, Any]]) -> None:
    """Drop name labels that overlap a more important one, and furniture names much wider
    than their piece (measured after layout, in display coordinates)."""
    fig.draw_without_rendering()
    renderer = fig.canvas.get_renderer()  # type: ignore[attr-defined]
    by_gid: dict[str, list[Any]] = {g: [] for g in _LABEL_PRIORITY}
    for text in ax.texts:
        if text.get_gid() in by_gid:
            by_gid[text.get_gid()].append(text)
    piece_width = {
        id(text): float(np.ptp(ax.transData.transform(np.asarray(f["polygon"], float))[:, 0]))
        for text, f in zip(by_gid["label:furniture"], furniture, strict=True)
    }
    kept: list[Any] = []
    for text in by_gid["label:score"]:  # never dropped: stacked upwards when they collide
        box = text.get_window_extent(renderer)
        for _ in range(8):
            if not any(box.overlaps(k) for k in kept):
                break
            dx, dy = text.xyann
            text.xyann = (dx, dy + 10.0)  # [points]
            box = text.get_window_extent(renderer)
        kept.append(box.expanded(1.04, 1.1))
    for gid in _LABEL_PRIORITY[1:]:
        for text in by_gid[gid]:
            box = text.get_window_extent(renderer)
            too_wide = gid == "label:furniture" and box.width > 1.15 * piece_width[id(text)]
            if too_wide or any(box.overlaps(k) for k in kept):
                text.remove()
            else:
                kept.append(box.expanded(1.04, 1.1))


def draw_arena(ax: Any, arena: dict[str, Any], doors_open: dict[str, bool]) -> list[Any]:
    """Draw rooms, furniture, walls, doors and named locations of an arena description (the
    trace's ``arena`` record) on a matplotlib axis; returns legend handles."""
    handles: list[Any] = []
    rooms = arena.get("rooms", [])
    if rooms:
        colours = [to_rgba(_ROOM_COLOURS[i % len(_ROOM_COLOURS)], 0.35) for i in range(len(rooms))]
        polys = [np.asarray(r["polygon"], dtype=float) for r in rooms]
        ax.add_collection(PolyCollection(polys, facecolors=colours, edgecolors="none", zorder=0))
        for r in rooms:
            x, y, ha, va = _room_label_at(r, rooms)
            ax.text(x, y, r["name"], ha=ha, va=va, fontsize=9, color="#555555", style="italic",
                    zorder=8, alpha=0.85, gid="label:room")  # fmt: skip
    furniture = arena.get("furniture", [])
    if furniture:
        polys = [np.asarray(f["polygon"], dtype=float) for f in furniture]
        ax.add_collection(PolyCollection(polys, facecolors=_FURNITURE, edgecolors=_FURNITURE_EDGE,
                                         linewidths=0.8, zorder=2))  # fmt: skip
        for f in furniture:
            ax.text(*_centre(f["polygon"]), f["name"], ha="center", va="center", fontsize=6,
                    color=_LABEL, zorder=3, gid="label:furniture")  # fmt: skip
        handles.append(Patch(facecolor=_FURNITURE, edgecolor=_FURNITURE_EDGE, label="furniture"))
    walls = arena.get("walls", [])
    if walls:
        segs = [((w[0], w[1]), (w[2], w[3])) for w in walls]
        ax.add_collection(LineCollection(segs, colors=_WALL, linewidths=3.0, capstyle="round",
                                         zorder=4))  # fmt: skip
        handles.append(_proxy("wall", color=_WALL, linewidth=3.0, linestyle="-"))
    doors = arena.get("doors", [])
    if doors:
        is_open = [doors_open[d["name"]] for d in doors]
        segs = [(tuple(d["a"]), tuple(d["b"])) for d in doors]
        colours = [_DOOR_OPEN if o else _DOOR_CLOSED for o in is_open]
        ax.add_collection(LineCollection(segs, colors=colours, linewidths=4.5, capstyle="butt",
                                         zorder=5, gid="doors"))  # fmt: skip
        for d in doors:
            mid = ((d["a"][0] + d["b"][0]) / 2, (d["a"][1] + d["b"][1]) / 2)
            ax.annotate(d["name"], mid, xytext=(4, -9), textcoords="offset points", fontsize=6,
                        color=_LABEL, zorder=6, gid="label:door")  # fmt: skip
        if any(is_open):
            handles.append(_proxy("door (open at end)", color=_DOOR_OPEN, linewidth=4.5,
                                  linestyle="-"))  # fmt: skip
        if not all(is_open):
            handles.append(_proxy("door (closed at end)", color=_DOOR_CLOSED, linewidth=4.5,
                                  linestyle="-"))  # fmt: skip
    locations = arena.get("locations", [])
    if locations:
        style = {"marker": "D", "markersize": 3.5, "color": _LOCATION}
        ax.plot([p["x"] for p in locations], [p["y"] for p in locations], linestyle="none",
                zorder=6, **style)  # fmt: skip
        for p in locations:
            ax.annotate(p["name"], (p["x"], p["y"]), xytext=(3, -8), textcoords="offset points",
                        fontsize=6, color=_LOCATION, zorder=6, gid="label:location")  # fmt: skip
        handles.append(_proxy("named location", **style))
    return handles


def _draw_people(ax: Any, trace: Trace, people: dict[str, Track]) -> list[Any]:
    """One dashed path per person (named from the arena), a dot where last seen."""
    handles: list[Any] = []
    names = {p["id"]: p.get("name") or p["id"] for p in (trace.arena or {}).get("people", [])}
    for i, (pid, trk) in enumerate(sorted(people.items())):
        colour = _PEOPLE_COLOURS[i % len(_PEOPLE_COLOURS)]
        label = f"person: {names.get(pid, pid)}"
        (line,) = ax.plot(trk.poses[:, 0], trk.poses[:, 1], color=colour, linewidth=1.4,
                          linestyle="--", zorder=7, label=label)  # fmt: skip
        handles.append(line)
        here = trk.present()
        if len(here):
            ax.plot(*here.poses[-1, :2], marker="o", markersize=5, color=colour, zorder=8)
    if people:
        handles.append(_proxy("person last seen", marker="o", markersize=5, color="#7f7f7f"))
    return handles


def _draw_robot(fig: Figure, ax: Any, robot: Track) -> list[Any]:
    """The robot's path coloured by time (with a colour bar), start and end markers."""
    if len(robot) == 0:
        ax.text(0.5, 0.02, "no robot poses in the trace", transform=ax.transAxes, ha="center",
                fontsize=8, color="#8a6d00")  # fmt: skip
        return []
    handles: list[Any] = []
    if len(robot) >= 2:
        pts = robot.poses[:, :2]
        lc = LineCollection(np.stack([pts[:-1], pts[1:]], axis=1), cmap="viridis",
                            linewidths=2.2, capstyle="round", zorder=9)  # fmt: skip
        lc.set_array(robot.t[:-1])
        ax.add_collection(lc)
        cbar = fig.colorbar(lc, ax=ax, shrink=0.7, pad=0.01, aspect=30)
        cbar.set_label("robot path: time [s]", fontsize=8)
        cbar.ax.tick_params(labelsize=7)
        handles.append(_proxy("robot path", color="#21918c", linewidth=2.2, linestyle="-"))
    start = {"marker": "o", "markersize": 8, "color": "#2ca02c", "markeredgecolor": "black"}
    end = {"marker": "s", "markersize": 8, "color": "#d62728", "markeredgecolor": "black"}
    ax.plot(*robot.poses[0, :2], zorder=11, **start)
    ax.plot(*robot.poses[-1, :2], zorder=11, **end)
    handles += [_proxy("robot start", **start), _proxy("robot end", **end)]
    return handles


def _draw_goals(ax: Any, goals: list[TraceEvent], arrow_m: float) -> list[Any]:
    """Navigation goals: a dot, and an arrow ``arrow_m`` long showing theta when given."""
    if not goals:
        return []
    g = np.array(
        [
            [
                e.data["x_m"],
                e.data["y_m"],
                math.nan if e.data["theta_rad"] is None else e.data["theta_rad"],
            ]
            for e in goals
        ]
    )
    ax.plot(g[:, 0], g[:, 1], linestyle="none", marker="o", markersize=3, color=_GOAL, zorder=10)
    h = g[~np.isnan(g[:, 2])]
    if len(h):
        ax.quiver(h[:, 0], h[:, 1], np.cos(h[:, 2]) * arrow_m, np.sin(h[:, 2]) * arrow_m,
                  angles="xy", scale_units="xy", scale=1.0, color=_GOAL, edgecolor="white",
                  linewidth=0.6, width=0.006, headwidth=3.5, headlength=4, headaxislength=3.5,
                  zorder=10)  # fmt: skip
    return [_proxy("navigation goal", marker=r"$\rightarrow$", markersize=11, color=_GOAL)]


def _draw_events(ax: Any, trace: Trace, robot: Track) -> list[Any]:
    """Said, point_at and score at the robot's position at the time; collisions where they were."""
    handles: list[Any] = []

    said = [p for p in (robot.at(e.t) for e in trace.events_of(ev.SAID)) if p is not None]
    if said:
        style = {"marker": _speech_marker(), "markerfacecolor": "white",
                 "markeredgecolor": _SPEECH, "markeredgewidth": 1.0}  # fmt: skip
        s = np.array(said)
        ax.plot(s[:, 0], s[:, 1], linestyle="none", markersize=20, zorder=14.5, **style)
        handles.append(_proxy("said", markersize=14, **style))

    pointed = False
    for e in trace.events_of(ev.POINT_AT):
        p = robot.at(e.t)
        if p is None:
            continue
        x, y = e.data["x_m"], e.data["y_m"]
        ax.plot([p[0], x], [p[1], y], color=_POINT_AT, linewidth=1.2, linestyle=":", zorder=12)
        ax.plot(x, y, marker="o", markersize=4, color=_POINT_AT, zorder=12)
        pointed = True
    if pointed:
        handles.append(_proxy("pointed at", color=_POINT_AT, linestyle=":", marker="o",
                              markersize=4))  # fmt: skip

    collisions = trace.events_of(ev.COLLISION)
    if collisions:
        style = {"marker": "x", "markersize": 9, "markeredgewidth": 2.2, "color": _COLLISION}
        c = np.array([[e.data["x_m"], e.data["y_m"]] for e in collisions])
        ax.plot(c[:, 0], c[:, 1], linestyle="none", zorder=17, **style)
        handles.append(_proxy("collision", **style))

    scored = False
    for e in trace.events_of(ev.SCORE):
        p = robot.at(e.t)
        if p is None:
            continue
        pts = int(e.data["points"])
        ax.plot(p[0], p[1], marker="*", markersize=15, markeredgecolor="black",
                markeredgewidth=0.7, color=_SCORE_PLUS if pts >= 0 else _SCORE_MINUS,
                zorder=14)  # fmt: skip
        ax.annotate(_signed(pts), (p[0], p[1]), xytext=(-7, 4), textcoords="offset points",
                    ha="right", fontsize=8, fontweight="bold", zorder=16, gid="label:score",
                    bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none",
                          "alpha": 0.75})  # fmt: skip
        scored = True
    if scored:
        handles.append(_proxy("score (points)", marker="*", markersize=12, color=_SCORE_PLUS,
                              markeredgecolor="black"))  # fmt: skip
    return handles


def _draw_topview(fig: Figure, trace: Trace) -> None:
    ax = fig.add_subplot()
    arena = trace.arena or {}
    robot = trace.robot_track().present()
    people = trace.people_tracks()
    goals = trace.events_of(ev.NAV_GOAL)
    targets = goals + trace.events_of(ev.POINT_AT) + trace.events_of(ev.COLLISION)
    target_xy = np.array([[e.data["x_m"], e.data["y_m"]] for e in targets]).reshape(-1, 2)
    extent = _extent([robot.poses, target_xy, *(p.poses for p in people.values())],
                     arena.get("bounds_m"))  # fmt: skip
    span_m = max(extent[2] - extent[0], extent[3] - extent[1])

    handles = draw_arena(ax, arena, _door_states(trace))
    handles += _draw_people(ax, trace, people)
    handles += _draw_robot(fig, ax, robot)
    handles += _draw_goals(ax, goals, 0.05 * span_m)
    handles += _draw_events(ax, trace, robot)

    ax.set_xlim(extent[0], extent[2])
    ax.set_ylim(extent[1], extent[3])
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x [m]", fontsize=8)
    ax.set_ylabel("y [m]", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.grid(True, color="#e0e0e0", linewidth=0.5)
    ax.set_axisbelow(True)

    meta, end = trace.meta, trace.end
    if end is not None:
        verdict = f"{end['outcome']} — score {end['score']} / {end['max_score']}"
    else:
        verdict = f"INCOMPLETE (no end record) — max score {trace.score_sheet.max_score}"
    names = dict.fromkeys(str(v) for v in (arena.get("name"), meta.get("scenario")) if v)
    where = "".join(f" · {v}" for v in names)
    fig.suptitle(f"{meta['task']} ({meta['rules']}){where}\n{verdict}", fontsize=10)
    if handles:  # below a wide arena, beside a tall one
        wide = (extent[2] - extent[0]) >= 1.15 * (extent[3] - extent[1])
        loc = "outside lower center" if wide else "outside right upper"
        ncols = min(len(handles), 5) if wide else 1
        fig.legend(handles=handles, loc=loc, ncols=ncols, fontsize=7, frameon=False)
    _declutter(fig, ax, arena.get("furniture", []))


def topview_figure(trace: Trace) -> Figure:
    """The top view of the trial on its own Agg canvas (8 x 6 in at 110 dpi)."""
    fig = Figure(figsize=FIG_SIZE_IN, dpi=FIG_DPI, layout="constrained")
    FigureCanvasAgg(fig)
    _draw_topview(fig, trace)
    return fig


def topview_png(trace: Trace) -> bytes:
    """The top view of the trial as PNG bytes (about 880 x 660 px)."""
    fig = topview_figure(trace)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=FIG_DPI)
    return buf.getvalue()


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
