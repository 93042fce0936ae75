"""The trial trace: writer side and the format constants (see docs/trace.md).

A trace is ``trace.jsonl`` in the record dir: one compact JSON object per line, ``k`` the
record kind (``meta``, ``arena``, ``tree``, ``status``, ``event``, ``end``), ``t`` the time
since the start of the trial [s] rounded to 1 ms. Other floats are rounded to 3 decimals;
non-finite floats are written as ``null``. The writer is an
:class:`~executive.events.EventSink`; every ``t_s`` it is given is on the adapter's clock and
is written relative to the origin passed to :meth:`TraceWriter.meta`.
"""

from __future__ import annotations

import json
import math
import os
import time
from collections.abc import Mapping, Sequence
from datetime import UTC, datetime
from pathlib import Path
from typing import Any, NamedTuple

from executive.events import Event
from executive.scoring import ScoreSheet, ScoreSummary

TRACE_VERSION = 1
TRACE_FILE = "trace.jsonl"

# record kinds (the "k" field)
K_META = "meta"
K_ARENA = "arena"
K_TREE = "tree"
K_STATUS = "status"
K_EVENT = "event"
K_END = "end"

# node status codes in status records
RUNNING = "R"
SUCCESS = "S"
FAILURE = "F"
INVALID = "I"
STATUS_CODES = (RUNNING, SUCCESS, FAILURE, INVALID)

OUTCOMES = ("SUCCESS", "FAILURE", "TIMEOUT")

FLUSH_EVERY_S = 1.0
"""Wall time [s] after which buffered lines are written out."""
FLUSH_EVERY_LINES = 200
"""Number of buffered lines after which they are written out."""


class TraceExists(FileExistsError):
    """The record dir already holds a trace and overwriting was not asked for."""


class WriteError(RuntimeError):
    """A file athome writes (trace or report) could not be written; the message names it."""


class TraceNode(NamedTuple):
    """One node of a ``tree`` record: small int id, name, py_trees class, parent id."""

    id: int
    name: str
    type: str
    parent: int | None


StatusChange = tuple[int, str] | tuple[int, str, str]
"""``(id, code)``, or ``(id, "F", reason)`` for a failure."""


def trace_path(record_dir: Path) -> Path:
    """Where the trace of a record dir lives."""
    return Path(record_dir) / TRACE_FILE


def _clean(value: Any, where: str) -> Any:
    """A JSON-ready copy of ``value``: floats rounded to 3 decimals, non-finite ones None.

    Accepts JSON types, tuples, mappings and numpy scalars/arrays; anything else is a
    TypeError naming ``where``.
    """
    t = type(value)
    if t is float:
        return round(value, 3) if math.isfinite(value) else None
    if t is str or t is int or t is bool or value is None:
        return value
    if isinstance(value, Mapping):
        return {str(k): _clean(v, f"{where}.{k}") for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_clean(v, f"{where}[{i}]") for i, v in enumerate(value)]
    if isinstance(value, float):  # numpy float64 and other subclasses
        return _clean(float(value), where)
    if isinstance(value, bool | int):  # IntEnum and the like
        return int(value) if not isinstance(value, bool) else bool(value)
    if isinstance(value, str):  # StrEnum and the like
        return str(value)
    tolist = getattr(value, "tolist", None)  # numpy arrays and scalars
    if callable(tolist):
        return _clean(tolist(), where)
    raise TypeError(f"trace: {where} has type {t.__name__}, which is not JSON data")


def _t(t: float) -> float:
    return round(t, 3)


def write_all(fd: int, data: bytes) -> None:
    """Write every byte of ``data`` to ``fd`` (``os.write`` may write fewer)."""
    view = memoryview(data)
    while view:
        view = view[os.write(fd, view) :]


class TraceWriter:
    """Writes a trace file, buffering lines (flushed every ~1 s of wall time, every 200
    lines, and at :meth:`close`) so a crash loses little.

    Refuses (:class:`TraceExists`) to replace an existing file unless ``overwrite``, and
    never writes through a symbolic link. Creates the parent directory if needed.

    A failed write (a full disk) does not raise: recording stops, :attr:`error` says why
    and names the file, and later records are dropped. The file then holds every line
    before the failure and at most one partial last line, which the reader drops with a
    warning, so the trace up to the failure stays readable.
    """

    def __init__(self, path: Path, *, overwrite: bool = False) -> None:
        self.path = Path(path)
        flags = os.O_WRONLY | os.O_CREAT | os.O_NOFOLLOW | os.O_CLOEXEC
        flags |= os.O_TRUNC if overwrite else os.O_EXCL
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:  # FileExistsError here: the directory's path is a file
            raise WriteError(f"{self.path}: cannot create it ({exc.strerror or exc})") from exc
        try:
            self._fd: int | None = os.open(self.path, flags, 0o666)
        except FileExistsError:
            raise TraceExists(
                f"{self.path}: a trace already exists; use another record dir (or overwrite=True)"
            ) from None
        except OSError as exc:
            raise WriteError(f"{self.path}: cannot create it ({exc.strerror or exc})") from exc
        self.error: str | None = None
        """Why recording stopped early (None while every write succeeded)."""
        self._buf: list[str] = []
        self._last_flush = time.monotonic()
        self._t0 = 0.0
        self._dumps = json.JSONEncoder(separators=(",", ":"), allow_nan=False).encode

    @property
    def closed(self) -> bool:
        return self._fd is None

    def _write(self, record: dict[str, Any]) -> None:
        if self._fd is None:
            if self.error is not None:
                return  # recording stopped at a write error; the trial goes on
            raise ValueError(f"{self.path}: trace writer is closed")
        self._buf.append(self._dumps(record))
        if (
            len(self._buf) >= FLUSH_EVERY_LINES
            or time.monotonic() - self._last_flush >= FLUSH_EVERY_S
        ):
            self.flush()

    def flush(self) -> None:
        """Write buffered lines to the file (on a write error: see the class docstring)."""
        if self._fd is None or not self._buf:
            return
        data = ("\n".join(self._buf) + "\n").encode("utf-8")
        self._buf.clear()
        self._last_flush = time.monotonic()
        try:
            write_all(self._fd, data)
        except OSError as exc:
            self.error = (
                f"{self.path}: {exc.strerror or exc}; recording stopped there, the trace "
                "before it is readable"
            )
            self._close_fd()

    def _close_fd(self) -> None:
        fd, self._fd = self._fd, None
        if fd is not None:
            try:
                os.close(fd)
            except OSError as exc:  # e.g. a delayed write error reported at close
                self.error = self.error or f"{self.path}: {exc.strerror or exc}"

    # ------------------------------------------------------------------ records
    def meta(
        self,
        *,
        t0_s: float,
        task: str,
        rules: str,
        seed: int,
        scenario: str,
        adapter: str,
        tick_hz: float,
        time_limit_s: float,
        no_progress_s: float,
        score_sheet: ScoreSheet,
        started_at: datetime | None = None,
        params: Mapping[str, Any] | None = None,
    ) -> None:
        """The first record. ``t0_s`` is the trial's start on the adapter's clock: every
        later time is written relative to it. ``params``: the task's parameters (written
        only when given)."""
        self._t0 = t0_s
        when = started_at or datetime.now(UTC)
        extra = {} if params is None else {"params": _clean(params, "meta.params")}
        self._write(
            {
                "k": K_META,
                "t": 0.0,
                "version": TRACE_VERSION,
                "task": task,
                "rules": rules,
                "seed": seed,
                "scenario": scenario,
                "adapter": adapter,
                "tick_hz": _clean(float(tick_hz), "meta.tick_hz"),
                "time_limit_s": _clean(float(time_limit_s), "meta.time_limit_s"),
                "no_progress_s": _clean(float(no_progress_s), "meta.no_progress_s"),
                "score_sheet": _clean(score_sheet.model_dump(mode="json"), "meta.score_sheet"),
                "started_at": when.isoformat(timespec="seconds"),
                **extra,
            }
        )

    def arena(self, description: Mapping[str, Any]) -> None:
        """The adapter's arena description (``AdapterSession.describe()``)."""
        clash = {"k", "t"} & set(description)
        if clash:
            raise ValueError(f"trace: arena description must not use the keys {sorted(clash)}")
        self._write({"k": K_ARENA, "t": 0.0, **_clean(description, "arena")})

    def tree(self, tick: int, t_s: float, nodes: Sequence[TraceNode]) -> None:
        """The tree's structure from ``tick`` on."""
        self._write(
            {
                "k": K_TREE,
                "t": _t(t_s - self._t0),
                "tick": tick,
                "nodes": [
                    {"id": n.id, "name": n.name, "type": n.type, "parent": n.parent} for n in nodes
                ],
            }
        )

    def status(self, tick: int, t_s: float, changes: Sequence[StatusChange]) -> None:
        """The nodes whose status changed at ``tick`` (nothing is written for no changes)."""
        if changes:
            self._write(
                {
                    "k": K_STATUS,
                    "t": _t(t_s - self._t0),
                    "tick": tick,
                    "c": [list(c) for c in changes],
                }
            )

    def emit(self, event: Event) -> None:
        """EventSink: one ``event`` record; dropped after :meth:`close` (the trial is over,
        and nothing may follow the end record)."""
        if self._fd is None:
            return
        self._write(
            {
                "k": K_EVENT,
                "t": _t(event.t_s - self._t0),
                "e": event.kind,
                "d": _clean(event.data, f"event {event.kind!r} data"),
            }
        )

    def end(
        self,
        *,
        t_s: float,
        outcome: str,
        reason: str | None,
        summary: ScoreSummary,
        sim_time_s: float,
        wall_time_s: float,
        ticks: int,
    ) -> None:
        """The last record: how the trial ended and its final score."""
        if outcome not in OUTCOMES:
            raise ValueError(f"trace: outcome must be one of {OUTCOMES}, got {outcome!r}")
        self._write(
            {
                "k": K_END,
                "t": _t(t_s - self._t0),
                "outcome": outcome,
                "reason": reason,
                "score": summary.score,
                "max_score": summary.max_score,
                "items": summary.as_json(),
                "sim_time_s": _t(sim_time_s),
                "wall_time_s": _t(wall_time_s),
                "ticks": ticks,
            }
        )

    def close(self) -> None:
        """Flush and close (idempotent)."""
        if self._fd is None:
            return
        try:
            self.flush()
        finally:
            self._close_fd()

    def __enter__(self) -> TraceWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
