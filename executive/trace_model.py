"""What a trial trace holds once read: the records as typed values and the views the report
and the CLI take of them (robot and people tracks, the timeline of the trial's story).

:func:`executive.trace_reader.load_trace` builds a :class:`Trace` from ``trace.jsonl``; the
types are re-exported there.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from executive import events as ev
from executive.scoring import ScoreSheet


class TraceError(ValueError):
    """A trace file is missing or malformed; the message names file and line."""


@dataclass(frozen=True, slots=True)
class TraceEvent:
    """One ``event`` record: ``t`` [s], the event kind and its data."""

    t: float
    kind: str
    data: Mapping[str, Any]


@dataclass(frozen=True, slots=True)
class TreeNode:
    id: int
    name: str
    type: str
    parent: int | None
    depth: int  # 0 for a root


@dataclass(frozen=True, slots=True)
class TreeSnapshot:
    """One ``tree`` record: the tree's structure from time ``t`` [s] on."""

    t: float
    tick: int
    nodes: tuple[TreeNode, ...]

    def names(self) -> dict[int, str]:
        return {n.id: n.name for n in self.nodes}


@dataclass(frozen=True, slots=True)
class StatusChange:
    node_id: int
    name: str  # from the tree in force when the status record was written
    depth: int
    status: str  # "R", "S", "F" or "I"
    reason: str | None  # failures only (may be None)


@dataclass(frozen=True, slots=True)
class StatusRecord:
    """One ``status`` record: the nodes whose status changed at one tick."""

    t: float
    tick: int
    changes: tuple[StatusChange, ...]


@dataclass(frozen=True, slots=True)
class Track:
    """Timed poses: ``t`` (N,) [s] and ``poses`` (N, 3) of x [m], y [m], theta [rad].

    Rows with NaN x, y mark samples where the tracked thing was absent (people
    only); theta is NaN where the trace had no heading.
    """

    t: np.ndarray
    poses: np.ndarray

    def __len__(self) -> int:
        return int(self.t.shape[0])

    def present(self) -> Track:
        """The samples with a position (x, y not NaN)."""
        keep = ~np.isnan(self.poses[:, :2]).any(axis=1)
        return Track(self.t[keep], self.poses[keep])

    def at(self, t: float) -> np.ndarray | None:
        """Pose at time ``t`` [s]: x, y interpolated, theta of the latest earlier sample.

        Clamped to the first/last sample outside the tracked span; None if empty.
        """
        trk = self.present()
        if len(trk) == 0:
            return None
        x = float(np.interp(t, trk.t, trk.poses[:, 0]))
        y = float(np.interp(t, trk.t, trk.poses[:, 1]))
        i = max(int(np.searchsorted(trk.t, t, side="right")) - 1, 0)
        return np.array([x, y, trk.poses[i, 2]])


@dataclass(frozen=True, slots=True)
class TimelineEntry:
    """One line of the trial's story.

    ``kind`` is ``"step"`` (with ``end`` [s], when the next step began or the
    trial ended), an event kind (said, heard, score, collision, nav_goal,
    nav_result) or ``"failure"`` (a tree node failed; ``text`` has the reason).
    ``step`` is the task step in progress at ``t`` [s] (None before the first).
    """

    t: float
    kind: str
    text: str
    step: str | None
    end: float | None = None


TIMELINE_EVENTS = (ev.SAID, ev.HEARD, ev.SCORE, ev.COLLISION, ev.NAV_GOAL, ev.NAV_RESULT)


@dataclass
class Trace:
    """A whole trace, as read by :func:`load_trace` (treat it as read-only)."""

    path: Path
    meta: dict[str, Any]
    score_sheet: ScoreSheet  # validated from meta["score_sheet"]
    arena: dict[str, Any] | None
    trees: list[TreeSnapshot]
    statuses: list[StatusRecord]
    events: list[TraceEvent]
    end: dict[str, Any] | None
    last_t: float  # largest ``t`` of any record [s]
    warnings: list[str] = field(default_factory=list)

    @property
    def complete(self) -> bool:
        return self.end is not None

    def events_of(self, kind: str) -> list[TraceEvent]:
        return [e for e in self.events if e.kind == kind]

    def robot_track(self) -> Track:
        """Robot poses over time: simulator ground truth if any, else the robot's belief."""
        truth = [e for e in self.events if e.kind == ev.TRUTH and e.data.get("robot") is not None]
        if truth:
            return _track([e.t for e in truth], [e.data["robot"] for e in truth])
        poses = self.events_of(ev.ROBOT_POSE)
        return _track(
            [e.t for e in poses],
            [(e.data["x_m"], e.data["y_m"], e.data["theta_rad"]) for e in poses],
        )

    def robot_path(self) -> np.ndarray:
        """(N, 3) robot poses x [m], y [m], theta [rad] in time order."""
        return self.robot_track().poses

    def people_tracks(self) -> dict[str, Track]:
        """Ground-truth track of each person, with NaN rows where the person was absent."""
        truth = [e for e in self.events if e.kind == ev.TRUTH]
        ids: dict[str, None] = {}
        for e in truth:
            for pid in e.data.get("people", {}):
                ids.setdefault(pid, None)
        nan = (math.nan, math.nan, math.nan)
        times = [e.t for e in truth]
        out = {}
        for pid in ids:
            rows = []
            for e in truth:
                p = e.data.get("people", {}).get(pid)
                rows.append(nan if p is None else p)
            out[pid] = _track(times, rows)
        return out

    def people_paths(self) -> dict[str, np.ndarray]:
        """(N, 3) poses of each person while present, in time order."""
        return {pid: trk.present().poses for pid, trk in self.people_tracks().items()}

    def node_names(self) -> dict[int, str]:
        """Node id -> name from the latest tree record."""
        return self.trees[-1].names() if self.trees else {}

    def end_t(self) -> float:
        """When the trial ended [s]: the end record's time, else the last record's."""
        return float(self.end["t"]) if self.end is not None else self.last_t

    def timeline(self) -> list[TimelineEntry]:
        """Task steps, speech, score, collisions, navigation and failures, in time order."""
        raw: list[tuple[float, str, str]] = []
        for e in self.events:
            if e.kind == ev.STEP:
                raw.append((e.t, ev.STEP, str(e.data["step"])))
            elif e.kind in TIMELINE_EVENTS:
                raw.append((e.t, e.kind, describe_event(e)))
        for rec in self.statuses:
            raw.extend((rec.t, "failure", text) for text in _failures(rec))
        raw.sort(key=lambda r: r[0])  # stable: ties keep file order
        raw = _steps_first_actions(raw)

        step_starts = [i for i, r in enumerate(raw) if r[1] == ev.STEP]
        ends: dict[int, float] = {}
        for j, i in enumerate(step_starts):
            nxt = step_starts[j + 1] if j + 1 < len(step_starts) else None
            ends[i] = raw[nxt][0] if nxt is not None else max(self.end_t(), raw[i][0])
        out = []
        step: str | None = None
        for i, (t, kind, text) in enumerate(raw):
            if kind == ev.STEP:
                step = text
            out.append(TimelineEntry(t, kind, text, step, ends.get(i)))
        return out


def describe_event(e: TraceEvent) -> str:
    """A short human sentence for a timeline event."""
    d = e.data
    if e.kind == ev.SAID:
        return f"said “{d['text']}”"
    if e.kind == ev.HEARD:
        if d["text"] is None:
            return "heard nothing"
        conf = d.get("confidence")
        return f"heard “{d['text']}”" + ("" if conf is None else f" (confidence {conf:.2f})")
    if e.kind == ev.SCORE:
        note = d.get("note")
        return f"score {d['points']:+d} {d['item']}" + (f": {note}" if note else "")
    if e.kind == ev.COLLISION:
        what = f" with {d['with']}" if d.get("with") else ""
        return f"collision{what} at ({d['x_m']:.2f}, {d['y_m']:.2f})"
    if e.kind == ev.NAV_GOAL:
        kind = d.get("kind") or "navigate"
        theta = d["theta_rad"]
        heading = "any heading" if theta is None else f"{math.degrees(theta):.0f}°"
        return f"{kind} goal ({d['x_m']:.2f}, {d['y_m']:.2f}) m, {heading}"
    if e.kind == ev.NAV_RESULT:
        msg = d.get("message")
        return f"navigation {d['status']}" + (f": {msg}" if msg else "")
    return f"{e.kind} {dict(d)}"


_STEP_ACTIONS = frozenset({ev.SAID, ev.NAV_GOAL})


def _steps_first_actions(raw: list[tuple[float, str, str]]) -> list[tuple[float, str, str]]:
    """Reorder entries sharing the time of a step start: results first, then the step, then
    speech and navigation goals.

    The runner writes a step event after the tick in which the step began, so in file order
    the new step's first actions (said, nav_goal) come before it, next to the results that
    ended the previous step (nav_result, heard, score, failures).
    """
    out: list[tuple[float, str, str]] = []
    i = 0
    while i < len(raw):
        j = i
        while j < len(raw) and raw[j][0] == raw[i][0]:
            j += 1
        group = raw[i:j]
        if any(r[1] == ev.STEP for r in group):
            out += [r for r in group if r[1] != ev.STEP and r[1] not in _STEP_ACTIONS]
            out += [r for r in group if r[1] == ev.STEP]
            out += [r for r in group if r[1] in _STEP_ACTIONS]
        else:
            out += group
        i = j
    return out


def _failures(rec: StatusRecord) -> list[str]:
    """One text per distinct failure reason of a status record, naming the deepest node.

    A failing leaf usually makes its ancestors fail in the same tick, with the same reason
    or none; they are listed after it ("also failed: ...") rather than as separate lines.
    """
    by_reason: dict[str | None, list[StatusChange]] = {}
    for c in rec.changes:
        if c.status == "F":
            by_reason.setdefault(c.reason or None, []).append(c)
    if None in by_reason and len(by_reason) > 1:  # reasonless failures join the deepest group
        silent = by_reason.pop(None)
        deepest = max(by_reason.values(), key=lambda cs: max(c.depth for c in cs))
        deepest.extend(silent)
    texts = []
    for reason, changes in by_reason.items():
        changes = sorted(changes, key=lambda c: -c.depth)  # stable: file order among equals
        text = f"{changes[0].name} failed" + (f": {reason}" if reason else "")
        if len(changes) > 1:
            others = ", ".join(c.name for c in changes[1:4])
            more = f" +{len(changes) - 4}" if len(changes) > 4 else ""
            text += f" (also failed: {others}{more})"
        texts.append(text)
    return texts


def _track(times: list[float], rows: list[Any]) -> Track:
    """Sorted by time (stable); a null theta becomes NaN."""
    t = np.asarray(times, dtype=np.float64).reshape(-1)
    nan = math.nan
    poses = np.asarray(
        [(r[0], r[1], nan if r[2] is None else r[2]) for r in rows], dtype=np.float64
    ).reshape(-1, 3)
    order = np.argsort(t, kind="stable")
    return Track(t[order], poses[order])
