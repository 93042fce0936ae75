"""Golden traces: did a later run make the same decisions as a recorded one?

Two traces make the same decisions when, in order:

- the header agrees: task, rules, seed, task parameters, tick rate, the tree's nodes;
- every tree node status change is the same (node name, status, failure reason), at the same
  time within ``time_tol_s``;
- every event other than pose samples and :data:`DIAGNOSTIC_EVENTS` is the same (kind and
  data: integers, text and booleans exactly, angles (``*_rad``) within ``angle_tol_rad``, other
  non-integer numbers, metres nearly everywhere in a trace, within ``pose_tol_m``), at the same
  time within ``time_tol_s``;
- the robot's poses (ground truth if recorded, else its estimate) are within ``pose_tol_m`` of
  each other at every pose sample of the first trace;
- the end agrees: outcome, reason, score, every item's count.

Ignored: the wall-clock fields :data:`WALL_CLOCK_FIELDS` (they differ on every run) and the
file locations :data:`LOCATION_FIELDS` (they differ between machines). ``time_tol_s=None``
compares only the order of decisions, not their times.
"""

from __future__ import annotations

import json
import math
from collections.abc import Collection, Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from executive import events as ev
from executive.trace import TRACE_FILE
from executive.trace_reader import Trace, TraceEvent, describe_event, load_trace

WALL_CLOCK_FIELDS = ("meta.started_at", "end.wall_time_s")
"""Fields that hold wall-clock time: never compared."""
LOCATION_FIELDS = ("meta.scenario", "meta.adapter", "arena.scenario_file")
"""Fields naming files or modules on the machine that ran the trial: never compared."""
POSE_EVENTS = (ev.TRUTH, ev.ROBOT_POSE)
"""Pose samples: compared as a path within ``pose_tol_m``, not one by one."""
DIAGNOSTIC_EVENTS = ("nav_plan", "nav_feedback", "perception")
"""What the robot computed on the way (planner paths and costs, re-plans, world-model
updates), not what it did: skipped unless asked for (``ignore_events=()``); its effect shows in
the decisions and the path."""

_META_FIELDS = ("task", "rules", "seed", "params", "tick_hz")
_STATUS_WORDS = {"R": "RUNNING", "S": "SUCCESS", "F": "FAILURE", "I": "INVALID"}


@dataclass(frozen=True, slots=True)
class Divergence:
    """The first place two traces differ: what (``where``), when [s], and each side."""

    where: str
    t: float | None
    a: str
    b: str

    def __str__(self) -> str:
        when = "" if self.t is None else f" at t={self.t:.3f} s"
        return f"first divergence{when}, {self.where}:\n  A: {self.a}\n  B: {self.b}"


@dataclass(frozen=True, slots=True)
class Tolerances:
    pose_tol_m: float = 0.05
    angle_tol_rad: float = 0.05
    time_tol_s: float | None = 0.5
    ignore_events: tuple[str, ...] = DIAGNOSTIC_EVENTS


def _same_value(key: str, a: Any, b: Any, tol: Tolerances) -> bool:
    if isinstance(a, bool) or isinstance(b, bool) or (type(a) is int and type(b) is int):
        return a == b
    if isinstance(a, int | float) and isinstance(b, int | float):
        if key.endswith("_rad") or key in ("theta", "heading"):
            d = (a - b + math.pi) % (2 * math.pi) - math.pi
            return abs(d) <= tol.angle_tol_rad
        return abs(a - b) <= tol.pose_tol_m
    if isinstance(a, Mapping) and isinstance(b, Mapping):
        return a.keys() == b.keys() and all(_same_value(k, a[k], b[k], tol) for k in a)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(
            _same_value(key, x, y, tol) for x, y in zip(a, b, strict=True)
        )
    return a == b


def _first_field(key: str, a: Any, b: Any, tol: Tolerances) -> tuple[str, Any, Any] | None:
    """The first data field (as ``a.b[2]``) where ``a`` and ``b`` differ, with both values."""
    if isinstance(a, Mapping) and isinstance(b, Mapping):
        for k in list(a) + [k for k in b if k not in a]:
            if k not in a or k not in b:
                return (f"{key}.{k}".lstrip("."), a.get(k, "(missing)"), b.get(k, "(missing)"))
            found = _first_field(f"{key}.{k}".lstrip("."), a[k], b[k], tol)
            if found is not None:
                return found
        return None
    if isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            found = _first_field(f"{key}[{i}]", x, y, tol)
            if found is not None:
                return found
        return None
    leaf = key.rsplit(".", 1)[-1].split("[", 1)[0]
    return None if _same_value(leaf, a, b, tol) else (key or "(value)", a, b)


def _short(text: str, limit: int = 160) -> str:
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _event_text(e: TraceEvent) -> str:
    if e.kind in (ev.SAID, ev.HEARD, ev.SCORE, ev.COLLISION, ev.NAV_RESULT):
        return describe_event(e)
    return _short(f"{e.kind} {dict(e.data)}")


def _decisions(
    trace: Trace, ignore: tuple[str, ...]
) -> list[tuple[float, str, str, tuple[Any, ...]]]:
    """``(t, stream, text, key)`` in time order: status changes and events (not pose samples,
    not the ``ignore`` kinds)."""
    out: list[tuple[float, int, int, str, str, tuple[Any, ...]]] = []
    for rec in trace.statuses:
        for c in rec.changes:
            text = f"node {c.name!r} -> {_STATUS_WORDS[c.status]}"
            if c.reason:
                text += f" ({c.reason})"
            out.append((rec.t, 0, len(out), "status change", text, (c.name, c.status, c.reason)))
    for e in trace.events:
        if e.kind not in POSE_EVENTS and e.kind not in ignore:
            out.append((e.t, 1, len(out), "event", _event_text(e), (e.kind, e.data)))
    out.sort(key=lambda r: (r[0], r[1], r[2]))
    return [(t, stream, text, key) for t, _, _, stream, text, key in out]


def header_differences(a: Trace, b: Trace) -> list[Divergence]:
    """The run settings (task, rules, seed, parameters, tick rate) that differ."""
    return [
        Divergence(f"meta field {f!r}", 0.0, repr(a.meta.get(f)), repr(b.meta.get(f)))
        for f in _META_FIELDS
        if a.meta.get(f) != b.meta.get(f)
    ]


def _first_diff(a: Trace, b: Trace, tol: Tolerances, header: bool) -> Iterator[Divergence]:
    if header:
        yield from header_differences(a, b)
    tree_a = [(n.name, n.type, n.depth) for n in a.trees[0].nodes] if a.trees else []
    tree_b = [(n.name, n.type, n.depth) for n in b.trees[0].nodes] if b.trees else []
    if tree_a != tree_b:
        i = next(
            (i for i, (x, y) in enumerate(zip(tree_a, tree_b, strict=False)) if x != y),
            min(len(tree_a), len(tree_b)),
        )
        node = lambda t: f"node {i}: {t[i][1]} {t[i][0]!r}" if i < len(t) else "no such node"  # noqa: E731
        yield Divergence("the behaviour tree", 0.0, node(tree_a), node(tree_b))
    da, db = _decisions(a, tol.ignore_events), _decisions(b, tol.ignore_events)
    for i, (x, y) in enumerate(zip(da, db, strict=False)):
        same = x[1] == y[1] and _same_key(x[3], y[3], tol)
        if not same:
            where = f"decision {i + 1} (status changes and events in order)"
            if x[1] == y[1] == "event" and x[3][0] == y[3][0]:
                field = _first_field("", dict(x[3][1]), dict(y[3][1]), tol)
                if field is not None:
                    va, vb = (_short(repr(v), 60) for v in field[1:])
                    where += f", {x[3][0]} field {field[0]}: A {va}, B {vb}"
            yield Divergence(
                where,
                min(x[0], y[0]),
                f"{x[1]}: {x[2]}",
                f"{y[1]}: {y[2]}",
            )
            return
        if tol.time_tol_s is not None and abs(x[0] - y[0]) > tol.time_tol_s:
            yield Divergence(
                f"decision {i + 1} ({x[2]}) happens at another time",
                x[0],
                f"at {x[0]:.3f} s",
                f"at {y[0]:.3f} s (tolerance {tol.time_tol_s:g} s)",
            )
            return
    if len(da) != len(db):
        n = min(len(da), len(db))
        longer, side = (da, "A") if len(da) > len(db) else (db, "B")
        extra = longer[n]
        texts = {side: f"{extra[1]}: {extra[2]}", "AB".replace(side, ""): "(no more decisions)"}
        yield Divergence(f"decision {n + 1}", extra[0], texts["A"], texts["B"])
        return
    yield from _path_diff(a, b, tol)
    yield from _end_diff(a, b)


def _same_key(ka: tuple[Any, ...], kb: tuple[Any, ...], tol: Tolerances) -> bool:
    if len(ka) == 2:  # an event: kind, data
        return ka[0] == kb[0] and _same_value("", dict(ka[1]), dict(kb[1]), tol)
    return ka == kb


def _path_diff(a: Trace, b: Trace, tol: Tolerances) -> Iterator[Divergence]:
    """Robot poses: at the same times (or, comparing order only, against the nearest point
    of the other path), both ways."""
    pa, pb = a.robot_track().present(), b.robot_track().present()
    if len(pa) == 0 or len(pb) == 0:
        if len(pa) != len(pb):
            yield Divergence("robot poses", None, f"{len(pa)} samples", f"{len(pb)} samples")
        return
    for first, second, flip in ((pa, pb, False), (pb, pa, True)):
        for t, pose in zip(first.t, first.poses, strict=True):
            if tol.time_tol_s is None:
                other = _nearest_on_path(second.poses[:, :2], pose[:2])
            else:
                other = second.at(float(t))
                assert other is not None
            d = math.hypot(float(pose[0] - other[0]), float(pose[1] - other[1]))
            if d > tol.pose_tol_m:
                here, there = f"({pose[0]:.3f}, {pose[1]:.3f})", f"({other[0]:.3f}, {other[1]:.3f})"
                yield Divergence(
                    f"robot pose ({d:.3f} m apart, tolerance {tol.pose_tol_m:g} m)",
                    float(t),
                    there if flip else here,
                    here if flip else there,
                )
                return


def _nearest_on_path(path: np.ndarray, p: np.ndarray) -> np.ndarray:
    """The point of polyline ``path`` (N, 2) nearest to ``p`` [m]."""
    if len(path) == 1:
        return path[0]
    a, b = path[:-1], path[1:]
    ab = b - a
    denom = np.maximum((ab**2).sum(axis=1), 1e-12)
    f = np.clip(((p - a) * ab).sum(axis=1) / denom, 0.0, 1.0)
    q = a + f[:, None] * ab
    return q[int(np.argmin(((q - p) ** 2).sum(axis=1)))]


def _end_diff(a: Trace, b: Trace) -> Iterator[Divergence]:
    ea, eb = a.end or {}, b.end or {}
    if (a.end is None) != (b.end is None):
        yield Divergence("the end record", None, "present" if a.end else "missing (crashed)",
                         "present" if b.end else "missing (crashed)")  # fmt: skip
        return
    for f in ("outcome", "reason", "score"):
        if ea.get(f) != eb.get(f):
            yield Divergence(f"end field {f!r}", ea.get("t"), repr(ea.get(f)), repr(eb.get(f)))
            return
    ca = {it["id"]: it["count"] for it in ea.get("items", [])}
    cb = {it["id"]: it["count"] for it in eb.get("items", [])}
    if ca != cb:
        yield Divergence("score items", ea.get("t"), repr(ca), repr(cb))


def first_divergence(
    a: Trace | Path,
    b: Trace | Path,
    *,
    pose_tol_m: float = 0.05,
    angle_tol_rad: float = 0.05,
    time_tol_s: float | None = 0.5,
    header: bool = True,
    ignore_events: Collection[str] = DIAGNOSTIC_EVENTS,
) -> Divergence | None:
    """Where ``b`` first makes another decision than ``a`` (see the module docstring), or
    None if they make the same decisions. Traces or their record dirs / files.

    ``header=False`` skips the run settings (to see where two seeds part ways);
    ``ignore_events``: event kinds not compared (default :data:`DIAGNOSTIC_EVENTS`)."""
    ta = a if isinstance(a, Trace) else load_trace(a)
    tb = b if isinstance(b, Trace) else load_trace(b)
    tol = Tolerances(pose_tol_m, angle_tol_rad, time_tol_s, tuple(ignore_events))
    return next(_first_diff(ta, tb, tol, header), None)


def save_golden(trace_file: Path, golden: Path) -> Path:
    """Copy a trial's trace to ``golden`` (a ``.jsonl`` file), the arena's scenario file
    reduced to its name (it is a path on this machine); returns ``golden``."""
    src = Path(trace_file)
    src = src / TRACE_FILE if src.is_dir() else src
    golden = Path(golden)
    golden.parent.mkdir(parents=True, exist_ok=True)
    lines = src.read_text(encoding="utf-8").splitlines(keepends=True)
    for i, line in enumerate(lines[:3]):
        if line.startswith('{"k":"arena"'):
            rec = json.loads(line)
            if isinstance(rec.get("scenario_file"), str):
                rec["scenario_file"] = Path(rec["scenario_file"]).name
                lines[i] = json.dumps(rec, separators=(",", ":")) + "\n"
    golden.write_text("".join(lines), encoding="utf-8")
    return golden
