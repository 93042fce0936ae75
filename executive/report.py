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
from executive.trace_reader import TimelineEntry, Trace
from world_model.places import polygon_centroid

FORMATS = ("md", "html", "png")
FILE_NAMES = {"md": "report.md", "html": "report.html", "png": "topview.png"}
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
        outcome_text = outcome + (f" — {end['reason']}" if end.get("reason") else "")
        score_text = f"{end['score']} / {end['max_score']}"
        items = [
            _ItemRow(i["id"], i["kind"], i["count"], i["points"], i["what"]) for i in end["items"]
        ]
        total: int | None = int(end["score"])
    else:
        outcome = "INCOMPLETE"
        outcome_text = INCOMPLETE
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
    failures = sum(1 for e in trace.timeline() if e.kind == "failure")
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
        score_text=score_text,
        items=items,
        total=total,
        timeline=trace.timeline(),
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
    s = _summarise(trace)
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
    s = _summarise(trace)
    facts = " · ".join(f"{_esc(k)}: <b>{_esc(v)}</b>" for k, v in s.facts)
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f"<title>{_esc(s.title)} — {_esc(s.outcome)}</title>",
        f"<style>{_CSS}</style></head><body>",
        f"<h1>{_esc(s.title)}</h1>",
        f'<p class="facts">{facts}</p>',
        f'<p><span class="outcome {_esc(s.outcome)}">{_esc(s.outcome)}</span> '
        f"{_esc(s.outcome_text)}</p>",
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
_DOOR_OPEN, _DOOR_CLOSED = "#2ca02c", "#d62728"
_GOAL = "#08519c"
_POINT_AT = "#c51b8a"


def _speech_marker() -> MplPath:
    """A speech bubble whose tail tip is at the marker's anchor point."""
    verts = [(0.0, 0.0), (0.5, 0.6), (1.6, 0.6), (1.6, 1.6), (-0.4, 1.6), (-0.4, 0.6), (0.1, 0.6)]
    return MplPath(
        [*verts, (0.0, 0.0)], [MplPath.MOVETO] + [MplPath.LINETO] * 6 + [MplPath.CLOSEPOLY]
    )


def _door_states(trace: Trace) -> dict[str, bool]:
    """Whether each door is open at the end: the arena's state updated by door events."""
    state = {d["name"]: bool(d["open"]) for d in (trace.arena or {}).get("doors", [])}
    for e in trace.events_of(ev.DOOR):
        state[e.data["door"]] = bool(e.data["open"])
    return state


def _extent(points: list[np.ndarray], bounds: Sequence[float] | None) -> tuple[float, ...]:
    xs: list[float] = []
    ys: list[float] = []
    if bounds is not None:
        xs += [bounds[0], bounds[2]]
        ys += [bounds[1], bounds[3]]
    for p in points:
        p = p[~np.isnan(p).any(axis=1)] if p.size else p
        if p.size:
            xs += [float(p[:, 0].min()), float(p[:, 0].max())]
            ys += [float(p[:, 1].min()), float(p[:, 1].max())]
    if not xs:
        return (-1.0, -1.0, 1.0, 1.0)
    x0, x1, y0, y1 = min(xs), max(xs), min(ys), max(ys)
    pad = 0.04 * max(x1 - x0, y1 - y0, 1.0)
    return (x0 - pad, y0 - pad, x1 + pad, y1 + pad)


def _draw_arena(ax: Any, arena: dict[str, Any], doors_open: dict[str, bool]) -> list[Any]:
    handles: list[Any] = []
    rooms = arena.get("rooms", [])
    if rooms:
        polys = [np.asarray(r["polygon"], dtype=float) for r in rooms]
        colours = [to_rgba(_ROOM_COLOURS[i % len(_ROOM_COLOURS)], 0.35) for i in range(len(rooms))]
        ax.add_collection(PolyCollection(polys, facecolors=colours, edgecolors="none", zorder=0))
        for r in rooms:
            cx, cy = polygon_centroid(tuple(map(tuple, r["polygon"])))
            ax.text(
                cx,
                cy,
                r["name"],
                ha="center",
                va="center",
                fontsize=9,
                color="#555555",
                style="italic",
                alpha=0.9,
                zorder=1,
            )
    furniture = arena.get("furniture", [])
    if furniture:
        polys = [np.asarray(f["polygon"], dtype=float) for f in furniture]
        ax.add_collection(
            PolyCollection(
                polys, facecolors="#bdbdbd", edgecolors="#757575", linewidths=0.8, zorder=2
            )
        )
        for f in furniture:
            cx, cy = polygon_centroid(tuple(map(tuple, f["polygon"])))
            ax.text(
                cx, cy, f["name"], ha="center", va="center", fontsize=6, color="#333333", zorder=3
            )
        handles.append(_patch_handle("#bdbdbd", "#757575", "furniture"))
    walls = arena.get("walls", [])
    if walls:
        segs = [((w[0], w[1]), (w[2], w[3])) for w in walls]
        ax.add_collection(
            LineCollection(segs, colors=_WALL, linewidths=3.0, capstyle="round", zorder=4)
        )
        handles.append(Line2D([], [], color=_WALL, linewidth=3.0, label="wall"))
    doors = arena.get("doors", [])
    if doors:
        segs = [(tuple(d["a"]), tuple(d["b"])) for d in doors]
        colours = [
            _DOOR_OPEN if doors_open.get(d["name"], d["open"]) else _DOOR_CLOSED for d in doors
        ]
        ax.add_collection(
            LineCollection(segs, colors=colours, linewidths=4.0, capstyle="butt", zorder=5)
        )
        for d in doors:
            mx, my = (d["a"][0] + d["b"][0]) / 2, (d["a"][1] + d["b"][1]) / 2
            ax.annotate(
                d["name"],
                (mx, my),
                xytext=(4, 4),
                textcoords="offset points",
                fontsize=6,
                color="#333333",
                zorder=6,
            )
        if any(doors_open.get(d["name"], d["open"]) for d in doors):
            handles.append(Line2D([], [], color=_DOOR_OPEN, linewidth=4.0, label="door (open)"))
        if not all(doors_open.get(d["name"], d["open"]) for d in doors):
            handles.append(Line2D([], [], color=_DOOR_CLOSED, linewidth=4.0, label="door (closed)"))
    locations = arena.get("locations", [])
    if locations:
        ax.plot(
            [p["x"] for p in locations],
            [p["y"] for p in locations],
            linestyle="none",
            marker="D",
            markersize=3.5,
            color="#424242",
            zorder=6,
        )
        for p in locations:
            ax.annotate(
                p["name"],
                (p["x"], p["y"]),
                xytext=(3, -8),
                textcoords="offset points",
                fontsize=6,
                color="#424242",
                zorder=6,
            )
        handles.append(
            Line2D(
                [],
                [],
                linestyle="none",
                marker="D",
                markersize=3.5,
                color="#424242",
                label="named location",
            )
        )
    return handles


def _patch_handle(face: str, edge: str, label: str) -> Patch:
    return Patch(facecolor=face, edgecolor=edge, label=label)


def _draw_topview(fig: Figure, trace: Trace) -> None:
    ax = fig.add_subplot()
    arena = trace.arena or {}
    handles = _draw_arena(ax, arena, _door_states(trace)) if arena else []

    robot = trace.robot_track()
    people = trace.people_tracks()
    goals = trace.events_of(ev.NAV_GOAL)
    extent = _extent(
        [robot.poses, *(p.poses for p in people.values())]
        + [np.array([[g.data["x_m"], g.data["y_m"]] for g in goals]).reshape(-1, 2)],
        arena.get("bounds_m"),
    )
    span = max(extent[2] - extent[0], extent[3] - extent[1])

    names = {p["id"]: p.get("name") or p["id"] for p in arena.get("people", [])}
    for i, (pid, trk) in enumerate(sorted(people.items())):
        colour = _PEOPLE_COLOURS[i % len(_PEOPLE_COLOURS)]
        (line,) = ax.plot(
            trk.poses[:, 0],
            trk.poses[:, 1],
            color=colour,
            linewidth=1.4,
            linestyle="--",
            alpha=0.9,
            zorder=7,
            label=f"person: {names.get(pid, pid)}",
        )
        handles.append(line)
        here = trk.present()
        if len(here):
            ax.plot(*here.poses[-1, :2], marker="o", markersize=5, color=colour, zorder=8)
    if people:
        handles.append(
            Line2D(
                [],
                [],
                linestyle="none",
                marker="o",
                markersize=5,
                color="#7f7f7f",
                label="person last seen",
            )
        )

    if len(robot) >= 2:
        pts = robot.poses[:, :2]
        segs = np.stack([pts[:-1], pts[1:]], axis=1)
        lc = LineCollection(segs, cmap="viridis", linewidths=2.2, zorder=9, capstyle="round")
        lc.set_array(robot.t[:-1])
        ax.add_collection(lc)
        cbar = fig.colorbar(lc, ax=ax, shrink=0.7, pad=0.01, aspect=30)
        cbar.set_label("robot path: time [s]", fontsize=8)
        cbar.ax.tick_params(labelsize=7)
    if len(robot) >= 1:
        ax.plot(
            *robot.poses[0, :2],
            marker="o",
            markersize=8,
            color="#2ca02c",
            markeredgecolor="black",
            zorder=11,
        )
        ax.plot(
            *robot.poses[-1, :2],
            marker="s",
            markersize=8,
            color="#d62728",
            markeredgecolor="black",
            zorder=11,
        )
        handles += [
            Line2D([], [], color="#21918c", linewidth=2.2, label="robot path"),
            Line2D(
                [],
                [],
                linestyle="none",
                marker="o",
                markersize=7,
                color="#2ca02c",
                markeredgecolor="black",
                label="robot start",
            ),
            Line2D(
                [],
                [],
                linestyle="none",
                marker="s",
                markersize=7,
                color="#d62728",
                markeredgecolor="black",
                label="robot end",
            ),
        ]

    if goals:
        g = np.array([[e.data["x_m"], e.data["y_m"], e.data["theta_rad"]] for e in goals])
        length = 0.05 * span
        ax.quiver(
            g[:, 0],
            g[:, 1],
            np.cos(g[:, 2]) * length,
            np.sin(g[:, 2]) * length,
            angles="xy",
            scale_units="xy",
            scale=1.0,
            color=_GOAL,
            edgecolor="white",
            linewidth=0.6,
            width=0.006,
            headwidth=3.5,
            headlength=4,
            headaxislength=3.5,
            zorder=10,
        )
        handles.append(
            Line2D(
                [],
                [],
                linestyle="none",
                marker=r"$\rightarrow$",
                markersize=11,
                color=_GOAL,
                label="navigation goal",
            )
        )

    def at(t: float) -> np.ndarray | None:
        return robot.at(t)

    said = [p for p in (at(e.t) for e in trace.events_of(ev.SAID)) if p is not None]
    if said:
        s = np.array(said)
        ax.plot(
            s[:, 0],
            s[:, 1],
            linestyle="none",
            marker=_speech_marker(),
            markersize=13,
            markerfacecolor="white",
            markeredgecolor="#1f3b73",
            markeredgewidth=1.0,
            zorder=12,
        )
        handles.append(
            Line2D(
                [],
                [],
                linestyle="none",
                marker=_speech_marker(),
                markersize=11,
                markerfacecolor="white",
                markeredgecolor="#1f3b73",
                label="said",
            )
        )

    pointing = trace.events_of(ev.POINT_AT)
    drawn_point = False
    for e in pointing:
        p = at(e.t)
        if p is None:
            continue
        ax.plot(
            [p[0], e.data["x_m"]],
            [p[1], e.data["y_m"]],
            color=_POINT_AT,
            linewidth=1.2,
            linestyle=":",
            zorder=12,
        )
        ax.plot(e.data["x_m"], e.data["y_m"], marker="o", markersize=4, color=_POINT_AT, zorder=12)
        drawn_point = True
    if drawn_point:
        handles.append(
            Line2D(
                [], [], color=_POINT_AT, linestyle=":", marker="o", markersize=4, label="pointed at"
            )
        )

    collisions = trace.events_of(ev.COLLISION)
    if collisions:
        c = np.array([[e.data["x_m"], e.data["y_m"]] for e in collisions])
        ax.plot(
            c[:, 0],
            c[:, 1],
            linestyle="none",
            marker="x",
            markersize=9,
            markeredgewidth=2.2,
            color="#d62728",
            zorder=13,
        )
        handles.append(
            Line2D(
                [],
                [],
                linestyle="none",
                marker="x",
                markersize=8,
                markeredgewidth=2.2,
                color="#d62728",
                label="collision",
            )
        )

    scores = [(at(e.t), int(e.data["points"])) for e in trace.events_of(ev.SCORE)]
    scores = [(p, pts) for p, pts in scores if p is not None]
    for p, pts in scores:
        colour = "#ffc107" if pts >= 0 else "#9c27b0"
        ax.plot(
            p[0],
            p[1],
            marker="*",
            markersize=15,
            color=colour,
            markeredgecolor="black",
            markeredgewidth=0.7,
            zorder=14,
        )
        ax.annotate(
            f"{pts:+d}",
            (p[0], p[1]),
            xytext=(7, 5),
            textcoords="offset points",
            fontsize=8,
            fontweight="bold",
            color="black",
            zorder=15,
            bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.75},
        )
    if scores:
        handles.append(
            Line2D(
                [],
                [],
                linestyle="none",
                marker="*",
                markersize=12,
                color="#ffc107",
                markeredgecolor="black",
                label="score (points)",
            )
        )

    if len(robot) == 0:
        ax.text(
            0.5,
            0.02,
            "no robot poses in the trace",
            transform=ax.transAxes,
            ha="center",
            fontsize=8,
            color="#8a6d00",
        )

    ax.set_xlim(extent[0], extent[2])
    ax.set_ylim(extent[1], extent[3])
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x [m]", fontsize=8)
    ax.set_ylabel("y [m]", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.grid(True, color="#e0e0e0", linewidth=0.5, zorder=-1)
    ax.set_axisbelow(True)
    if trace.end is not None:
        verdict = f"{trace.end['outcome']} — score {trace.end['score']} / {trace.end['max_score']}"
    else:
        verdict = f"INCOMPLETE (no end record) — max score {trace.score_sheet.max_score}"
    scenario = trace.meta.get("scenario")
    where = f" · {arena['name']}" if arena.get("name") else ""
    fig.suptitle(
        f"{trace.meta['task']} ({trace.meta['rules']}){where}"
        + (f" · {scenario}" if scenario else "")
        + f"\n{verdict}",
        fontsize=10,
    )
    if handles:  # below a wide arena, beside a tall one
        wide = (extent[2] - extent[0]) >= 1.15 * (extent[3] - extent[1])
        fig.legend(
            handles=handles,
            loc="outside lower center" if wide else "outside right upper",
            ncols=min(len(handles), 5) if wide else 1,
            fontsize=7,
            frameon=False,
        )


def topview_png(trace: Trace) -> bytes:
    """The top view of the trial as PNG bytes (about 880 x 660 px)."""
    fig = Figure(figsize=FIG_SIZE_IN, dpi=FIG_DPI, layout="constrained")
    FigureCanvasAgg(fig)
    _draw_topview(fig, trace)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=FIG_DPI)
    return buf.getvalue()


def write_report(trace: Trace, out_dir: Path, *, formats: Sequence[str] = FORMATS) -> list[Path]:
    """Write the report files chosen by ``formats`` into ``out_dir``; returns their paths.

    The HTML page embeds the top view as a base64 PNG, so it stands alone.
    """
    unknown = [f for f in formats if f not in FORMATS]
    if unknown:
        raise ValueError(f"unknown report format(s) {unknown}; choose from {list(FORMATS)}")
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    png = topview_png(trace) if ("png" in formats or "html" in formats) else None
    written = []
    if "md" in formats:
        path = out_dir / FILE_NAMES["md"]
        image = FILE_NAMES["png"] if "png" in formats else None
        path.write_text(report_text(trace, image=image), encoding="utf-8")
        written.append(path)
    if "html" in formats:
        path = out_dir / FILE_NAMES["html"]
        path.write_text(report_html(trace, png=png), encoding="utf-8")
        written.append(path)
    if "png" in formats and png is not None:
        path = out_dir / FILE_NAMES["png"]
        path.write_bytes(png)
        written.append(path)
    return written
