"""Read a trial trace (``trace.jsonl``) back into memory.

The runner writes one JSON object per line; ``k`` names the record kind:
``meta`` (first line), ``arena``, ``tree``, ``status``, ``event`` and ``end``
(last line; missing when the run crashed). Every record has ``t``, the sim time
[s] since the start of the trial. The report is rebuilt from this file alone,
so the reader checks every field it relies on and names file and line on error.
A truncated last line (a crash while writing) is tolerated with a warning.
"""

from __future__ import annotations

import json
import math
import os
import stat
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import ValidationError

from executive import events as ev
from executive.scoring import ScoreSheet, first_error
from executive.trace import STATUS_CODES, TRACE_FILE, TRACE_VERSION
from executive.trace_schema import (
    ARENA_LISTS,
    END_FIELDS,
    END_ITEM_FIELDS,
    EVENT_FIELDS,
    Check,
    is_int,
    is_num,
    is_pose,
    is_str,
)

SUPPORTED_VERSIONS = (TRACE_VERSION,)
MAX_NESTING = 64
"""Deepest nesting of JSON arrays and objects a trace line may have (athome writes at most
about 6); deeper lines are refused before anything recurses into them."""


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


class _Builder:
    """Collects records line by line and checks them."""

    def __init__(self, file: Path) -> None:
        self.file = file
        self.meta: dict[str, Any] | None = None
        self.sheet: ScoreSheet | None = None
        self.arena: dict[str, Any] | None = None
        self.trees: list[TreeSnapshot] = []
        self.statuses: list[StatusRecord] = []
        self.events: list[TraceEvent] = []
        self.end: dict[str, Any] | None = None
        self.last_t = 0.0
        self._nodes: dict[int, TreeNode] = {}
        self.line = 0

    def fail(self, msg: str) -> TraceError:
        return TraceError(f"{self.file}:{self.line}: {msg}")

    def check(self, where: str, obj: Mapping[str, Any], checks: list[Check]) -> None:
        for name, required, ok, expected in checks:
            if name not in obj:
                if required:
                    raise self.fail(f"{where}: missing field {name!r}")
                continue
            if not ok(obj[name]):
                raise self.fail(f"{where}: field {name!r} must be {expected}, got {obj[name]!r}")

    def add(self, line: int, rec: Any) -> None:
        self.line = line
        if not isinstance(rec, dict):
            raise self.fail("record is not a JSON object")
        k = rec.get("k")
        t = rec.get("t")
        if not is_str(k):
            raise self.fail("record has no kind 'k'")
        if self.meta is None and k != "meta":
            raise self.fail(f"first record must be 'meta', got {k!r}")
        if self.end is not None:
            raise self.fail(f"{k!r} record after the end record")
        if not is_num(t) or not math.isfinite(t):
            raise self.fail(f"{k} record: field 't' must be a finite number, got {t!r}")
        if t > self.last_t:
            self.last_t = float(t)
        if k == "event":
            self._event(rec)
        elif k == "status":
            self._status(rec)
        elif k == "tree":
            self._tree(rec)
        elif k == "meta":
            self._meta(rec)
        elif k == "arena":
            self._arena(rec)
        elif k == "end":
            self._end(rec)
        else:
            raise self.fail(f"unknown record kind {k!r}")

    def _meta(self, rec: dict[str, Any]) -> None:
        if self.meta is not None:
            raise self.fail("second 'meta' record")
        version = rec.get("version")
        if not is_int(version) or version not in SUPPORTED_VERSIONS:  # not true, not 1.0
            raise self.fail(
                f"meta: unsupported trace version {version!r} (this reader knows "
                f"{', '.join(map(str, SUPPORTED_VERSIONS))})"
            )
        self.check(
            "meta",
            rec,
            [("task", True, is_str, "a string"), ("rules", True, is_str, "a string")],
        )
        if "score_sheet" not in rec:
            raise self.fail("meta: missing field 'score_sheet'")
        try:
            self.sheet = ScoreSheet.model_validate(rec["score_sheet"])
        except ValidationError as exc:
            where, msg = first_error(exc)
            raise self.fail(f"meta: field score_sheet.{where}: {msg}") from exc
        self.meta = rec

    def _arena(self, rec: dict[str, Any]) -> None:
        if self.arena is not None:
            raise self.fail("second 'arena' record")
        bounds = rec.get("bounds_m")
        if bounds is not None and not (
            isinstance(bounds, list)
            and len(bounds) == 4
            and all(map(is_num, bounds))
            and bounds[0] < bounds[2]
            and bounds[1] < bounds[3]
        ):
            raise self.fail(
                f"arena: field 'bounds_m' must be [xmin, ymin, xmax, ymax], got {bounds!r}"
            )
        for key, (ok, expected) in ARENA_LISTS.items():
            items = rec.get(key)
            if items is None:
                continue
            if not isinstance(items, list):
                raise self.fail(f"arena: field {key!r} must be a list")
            for i, item in enumerate(items):
                if not ok(item):
                    raise self.fail(f"arena: {key}[{i}] must be {expected}, got {item!r}")
        self.arena = rec

    def _tree(self, rec: dict[str, Any]) -> None:
        tick = rec.get("tick")
        nodes = rec.get("nodes")
        if not is_int(tick):
            raise self.fail(f"tree: field 'tick' must be an integer, got {tick!r}")
        if not isinstance(nodes, list) or not nodes:
            raise self.fail("tree: field 'nodes' must be a non-empty list")
        parents: dict[int, int | None] = {}
        raw: dict[int, dict[str, Any]] = {}
        for i, n in enumerate(nodes):
            if not (
                isinstance(n, dict)
                and is_int(n.get("id"))
                and is_str(n.get("name"))
                and is_str(n.get("type"))
                and (n.get("parent") is None or is_int(n.get("parent")))
            ):
                raise self.fail(f"tree: nodes[{i}] must be {{id, name, type, parent}}, got {n!r}")
            if n["id"] in raw:
                raise self.fail(f"tree: duplicate node id {n['id']}")
            raw[n["id"]] = n
            parents[n["id"]] = n.get("parent")
        depth: dict[int, int] = {}
        for nid in raw:
            chain = [nid]
            while chain[-1] not in depth and parents[chain[-1]] is not None:
                parent = parents[chain[-1]]
                if parent not in raw:
                    raise self.fail(f"tree: node {chain[-1]} has unknown parent {parent}")
                if parent in chain:
                    raise self.fail(f"tree: node {parent} is its own ancestor")
                chain.append(parent)
            base = depth.get(chain[-1], 0)
            for j, c in enumerate(reversed(chain)):
                depth[c] = base + j
        self._nodes = {
            nid: TreeNode(nid, n["name"], n["type"], n.get("parent"), depth[nid])
            for nid, n in raw.items()
        }
        self.trees.append(TreeSnapshot(float(rec["t"]), tick, tuple(self._nodes.values())))

    def _status(self, rec: dict[str, Any]) -> None:
        tick = rec.get("tick")
        c = rec.get("c")
        if not is_int(tick):
            raise self.fail(f"status: field 'tick' must be an integer, got {tick!r}")
        if not isinstance(c, list):
            raise self.fail("status: field 'c' must be a list")
        changes = []
        for change in c:
            if not (
                isinstance(change, list)
                and len(change) in (2, 3)
                and is_int(change[0])
                and is_str(change[1])
                and change[1] in STATUS_CODES
                and (len(change) == 2 or change[2] is None or is_str(change[2]))
            ):
                raise self.fail(
                    f"status: change {change!r} must be [id, R|S|F|I] or [id, 'F', reason]"
                )
            node = self._nodes.get(change[0])
            if node is None:
                raise self.fail(f"status: node {change[0]} is not in the current tree")
            reason = change[2] if len(change) == 3 else None
            changes.append(StatusChange(node.id, node.name, node.depth, change[1], reason))
        self.statuses.append(StatusRecord(float(rec["t"]), tick, tuple(changes)))

    def _event(self, rec: dict[str, Any]) -> None:
        kind = rec.get("e")
        data = rec.get("d", {})
        if not is_str(kind):
            raise self.fail("event: field 'e' must be a string")
        if not isinstance(data, dict):
            raise self.fail(f"event {kind!r}: field 'd' must be an object")
        checks = EVENT_FIELDS.get(kind)
        if checks is not None:
            self.check(f"event {kind!r}", data, checks)
            if kind == ev.TRUTH:
                for pid, pose in data.get("people", {}).items():
                    if pose is not None and not is_pose(pose):
                        raise self.fail(
                            f"event 'truth': people[{pid!r}] must be [x, y, theta] or null"
                        )
        self.events.append(TraceEvent(float(rec["t"]), kind, data))

    def _end(self, rec: dict[str, Any]) -> None:
        self.check("end", rec, END_FIELDS)
        for i, item in enumerate(rec["items"]):
            if not isinstance(item, dict):
                raise self.fail(f"end: items[{i}] must be an object")
            self.check(f"end: items[{i}]", item, END_ITEM_FIELDS)
        self.end = rec


_TOO_DEEP = object()


def _too_deep(value: Any) -> bool:
    """Whether ``value`` nests lists and dicts deeper than :data:`MAX_NESTING` (no recursion)."""
    stack = [(value, 1)]
    while stack:
        v, depth = stack.pop()
        children = v.values() if isinstance(v, dict) else v if isinstance(v, list) else None
        if children is None:
            continue
        if depth > MAX_NESTING:
            return True
        stack.extend((c, depth + 1) for c in children if isinstance(c, list | dict))
    return False


def load_trace(path: Path) -> Trace:
    """Read ``trace.jsonl`` (``path`` is the record dir or the file itself).

    Raises :class:`TraceError` naming the file (and line) if the file is missing,
    has no valid ``meta`` first record, or has a malformed line other than the
    last; a broken last line is dropped and reported in ``Trace.warnings``.
    """
    path = Path(path)
    file = path / TRACE_FILE if path.is_dir() else path
    try:  # non-blocking, so a FIFO in its place cannot hang the reader
        fd = os.open(file, os.O_RDONLY | os.O_NONBLOCK | os.O_CLOEXEC)
    except OSError as exc:
        raise TraceError(f"{file}: cannot read trace: {exc.strerror or exc}") from exc
    if not stat.S_ISREG(os.fstat(fd).st_mode):  # a FIFO or /dev/zero would never end
        os.close(fd)
        raise TraceError(f"{file}: cannot read trace: not a regular file")
    fh = os.fdopen(fd, "rb")
    b = _Builder(file)
    bad: tuple[int, str] | None = None  # a broken line is only allowed as the last one
    decode = json.JSONDecoder().decode
    with fh:
        for lineno, raw in enumerate(fh, start=1):
            if not raw.strip():
                continue
            if bad is not None:
                raise TraceError(f"{file}:{bad[0]}: not valid JSON ({bad[1]})")
            try:
                rec = decode(raw.decode("utf-8"))
            except ValueError as exc:  # JSONDecodeError, UnicodeDecodeError
                bad = (lineno, str(exc))
                continue
            except RecursionError:  # far deeper than MAX_NESTING: never a truncated record
                rec = _TOO_DEEP
            if rec is _TOO_DEEP or (
                raw.count(b"[") + raw.count(b"{") > MAX_NESTING and _too_deep(rec)
            ):
                raise TraceError(
                    f"{file}:{lineno}: JSON nested deeper than {MAX_NESTING} levels "
                    "(not a trace athome wrote)"
                )
            b.add(lineno, rec)
    warnings = []
    if bad is not None:
        warnings.append(f"{file}:{bad[0]}: truncated last line ignored ({bad[1]})")
    if b.meta is None or b.sheet is None:
        if b.line == 0 and bad is None:
            raise TraceError(
                f"{file}: empty trace (the run was killed before it recorded anything); "
                "nothing to replay"
            )
        raise TraceError(f"{file}: no 'meta' record (empty or truncated trace)")
    return Trace(
        path=file,
        meta=b.meta,
        score_sheet=b.sheet,
        arena=b.arena,
        trees=b.trees,
        statuses=b.statuses,
        events=b.events,
        end=b.end,
        last_t=b.last_t,
        warnings=warnings,
    )
