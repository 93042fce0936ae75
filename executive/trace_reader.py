"""Read a trial trace (``trace.jsonl``) back into memory.

The runner writes one JSON object per line; ``k`` names the record kind:
``meta`` (first line), ``arena``, ``tree``, ``status``, ``event`` and ``end``
(last line; missing when the run crashed). Every record has ``t``, the sim time
[s] since the start of the trial. The report is rebuilt from this file alone,
so the reader checks every field it relies on and names file and line on error.
A truncated last line (a crash while writing) is tolerated with a warning.

The types of what is read (:class:`Trace`, :class:`Track`, :class:`TimelineEntry`, ...) are
in :mod:`executive.trace_model` and re-exported here.
"""

from __future__ import annotations

import json
import math
import os
import stat
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from executive import events as ev
from executive.scoring import ScoreSheet, first_error
from executive.trace import STATUS_CODES, TRACE_FILE, TRACE_VERSION
from executive.trace_model import (
    TIMELINE_EVENTS,
    StatusChange,
    StatusRecord,
    TimelineEntry,
    Trace,
    TraceError,
    TraceEvent,
    Track,
    TreeNode,
    TreeSnapshot,
    describe_event,
)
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

__all__ = [
    "MAX_NESTING",
    "SUPPORTED_VERSIONS",
    "TIMELINE_EVENTS",
    "StatusChange",
    "StatusRecord",
    "TimelineEntry",
    "Trace",
    "TraceError",
    "TraceEvent",
    "Track",
    "TreeNode",
    "TreeSnapshot",
    "describe_event",
    "load_trace",
]

SUPPORTED_VERSIONS = (TRACE_VERSION,)
MAX_NESTING = 64
"""Deepest nesting of JSON arrays and objects a trace line may have (athome writes at most
about 6); deeper lines are refused before anything recurses into them."""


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
