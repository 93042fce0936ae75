"""The top view of a trial (``topview.png``, also embedded in ``report.html``), drawn from
a trace alone: the arena, the robot's path coloured by time, people's paths, navigation
goals, speech, pointing, collisions and score events. Matplotlib is used through its object
API on an Agg canvas, so no global backend is set for anyone else.
"""

from __future__ import annotations

import functools
import io
import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from matplotlib import font_manager
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection, PolyCollection
from matplotlib.colors import to_rgba
from matplotlib.figure import Figure
from matplotlib.ft2font import FT2Font
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from matplotlib.path import Path as MplPath

from executive import events as ev
from executive.trace_reader import Trace, TraceEvent, Track
from world_model.places import point_in_polygon, polygon_centroid

FIG_SIZE_IN = (8.0, 6.0)
FIG_DPI = 110


def signed_points(points: int) -> str:
    """Points with their sign (``+100``, ``-30``, ``0``)."""
    return f"{points:+d}" if points else "0"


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


@functools.cache
def _font_codepoints() -> frozenset[int]:
    """The code points the top view's font (matplotlib's default sans-serif) can draw."""
    path = font_manager.findfont(font_manager.FontProperties())
    return frozenset(FT2Font(path).get_charmap())


def plain_label(text: object) -> str:
    """``text`` as matplotlib draws it literally: characters the font lacks (emoji in a
    person's name) become "?" instead of a box and a multi-line warning on stderr, and
    ``$`` is escaped so a name is never parsed as mathtext (which can fail to parse)."""
    have = _font_codepoints()
    s = "".join(c if ord(c) in have or c == "\n" else "?" for c in str(text))
    return s.replace("$", r"\$")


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
            ax.text(x, y, plain_label(r["name"]), ha=ha, va=va, fontsize=9, color="#555555",
                    style="italic", zorder=8, alpha=0.85, gid="label:room")  # fmt: skip
    furniture = arena.get("furniture", [])
    if furniture:
        polys = [np.asarray(f["polygon"], dtype=float) for f in furniture]
        ax.add_collection(PolyCollection(polys, facecolors=_FURNITURE, edgecolors=_FURNITURE_EDGE,
                                         linewidths=0.8, zorder=2))  # fmt: skip
        for f in furniture:
            ax.text(*_centre(f["polygon"]), plain_label(f["name"]), ha="center", va="center",
                    fontsize=6, color=_LABEL, zorder=3, gid="label:furniture")  # fmt: skip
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
            ax.annotate(plain_label(d["name"]), mid, xytext=(4, -9), textcoords="offset points",
                        fontsize=6, color=_LABEL, zorder=6, gid="label:door")  # fmt: skip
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
            ax.annotate(plain_label(p["name"]), (p["x"], p["y"]), xytext=(3, -8),
                        textcoords="offset points", fontsize=6, color=_LOCATION, zorder=6,
                        gid="label:location")  # fmt: skip
        handles.append(_proxy("named location", **style))
    return handles


def _draw_people(ax: Any, trace: Trace, people: dict[str, Track]) -> list[Any]:
    """One dashed path per person (named from the arena), a dot where last seen."""
    handles: list[Any] = []
    names = {p["id"]: p.get("name") or p["id"] for p in (trace.arena or {}).get("people", [])}
    for i, (pid, trk) in enumerate(sorted(people.items())):
        colour = _PEOPLE_COLOURS[i % len(_PEOPLE_COLOURS)]
        label = plain_label(f"person: {names.get(pid, pid)}")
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


def _draw_plans(ax: Any, plans: list[TraceEvent]) -> list[Any]:
    """Planned paths (``nav_plan`` events): thin dashed lines, replans included."""
    drawn = False
    for e in plans:
        path = np.asarray(e.data.get("path") or [], dtype=np.float64).reshape(-1, 2)
        if len(path) >= 2:
            ax.plot(path[:, 0], path[:, 1], linestyle=(0, (3, 2)), linewidth=0.9, color=_GOAL,
                    alpha=0.8, zorder=9)  # fmt: skip
            drawn = True
    return [_proxy("planned path", linestyle=(0, (3, 2)), color=_GOAL)] if drawn else []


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
        ax.annotate(signed_points(pts), (p[0], p[1]), xytext=(-7, 4), textcoords="offset points",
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
    handles += _draw_plans(ax, trace.events_of(ev.NAV_PLAN))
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
    title = f"{meta['task']} ({meta['rules']}){where}"
    fig.suptitle(f"{plain_label(title)}\n{plain_label(verdict)}", fontsize=10)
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
