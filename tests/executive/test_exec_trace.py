"""The trace writer: record format, rounding, buffering, refusing to overwrite."""

from __future__ import annotations

import json
import math
from datetime import UTC, datetime
from pathlib import Path

import numpy as np
import pytest

from executive.events import SAID, TRUTH, Event
from executive.scoring import summarise
from executive.trace import (
    FLUSH_EVERY_LINES,
    TRACE_FILE,
    TRACE_VERSION,
    TraceExists,
    TraceNode,
    TraceWriter,
    WriteError,
    trace_path,
)
from tests.executive.fakes import sheet


def lines(path: Path) -> list[dict]:  # type: ignore[type-arg]
    return [json.loads(x) for x in path.read_text(encoding="utf-8").splitlines()]


def write_meta(w: TraceWriter, t0_s: float = 100.0) -> None:
    w.meta(
        t0_s=t0_s, task="fake", rules="2026", seed=3, scenario="s1", adapter="fake",
        tick_hz=10.0, time_limit_s=60.0, no_progress_s=30.0, score_sheet=sheet(),
        started_at=datetime(2026, 1, 2, 3, 4, 5, tzinfo=UTC),
    )  # fmt: skip


def test_records_are_compact_relative_and_rounded(tmp_path: Path) -> None:
    path = trace_path(tmp_path / "run")
    assert path.name == TRACE_FILE
    with TraceWriter(path) as w:
        write_meta(w)
        w.arena({"name": "flat", "bounds_m": [0.0, 0.0, 5.12345, 4.0]})
        w.tree(0, 100.0, [TraceNode(0, "Root", "Sequence", None), TraceNode(1, "A", "Idle", 0)])
        w.status(1, 100.0004, [(0, "R"), (1, "R")])
        w.status(2, 100.1, [])  # nothing changed: no record
        w.status(3, 100.2, [(1, "F", "it broke")])
        w.emit(Event(SAID, 100.25, {"text": "hi", "x": 1.23456789, "n": [1.00049, 2]}))
        w.end(
            t_s=101.0, outcome="FAILURE", reason="it broke", summary=summarise(sheet(), {}),
            sim_time_s=1.0, wall_time_s=0.01234, ticks=11,
        )  # fmt: skip
    text = path.read_text(encoding="utf-8")
    assert ", " not in text and '": ' not in text  # compact separators
    recs = lines(path)
    assert [r["k"] for r in recs] == ["meta", "arena", "tree", "status", "status", "event", "end"]
    meta = recs[0]
    assert meta["t"] == 0.0 and meta["version"] == TRACE_VERSION and meta["seed"] == 3
    assert meta["score_sheet"]["items"][0]["id"] == "arrive"
    assert meta["started_at"] == "2026-01-02T03:04:05+00:00"
    assert recs[1]["bounds_m"][2] == 5.123
    assert recs[2]["nodes"][1] == {"id": 1, "name": "A", "type": "Idle", "parent": 0}
    assert recs[3] == {"k": "status", "t": 0.0, "tick": 1, "c": [[0, "R"], [1, "R"]]}
    assert recs[4]["c"] == [[1, "F", "it broke"]] and recs[4]["t"] == 0.2
    assert recs[5] == {
        "k": "event", "t": 0.25, "e": "said", "d": {"text": "hi", "x": 1.235, "n": [1.0, 2]},
    }  # fmt: skip
    end = recs[6]
    assert end["outcome"] == "FAILURE" and end["t"] == 1.0 and end["ticks"] == 11
    assert end["score"] == 0 and end["max_score"] == 100 and len(end["items"]) == 2
    assert end["wall_time_s"] == 0.012


def test_numpy_and_non_finite_values(tmp_path: Path) -> None:
    with TraceWriter(tmp_path / TRACE_FILE) as w:
        write_meta(w, 0.0)
        w.emit(
            Event(
                TRUTH,
                1.0,
                {
                    "robot": np.array([1.23456, 2.0, np.float32(0.5)]),
                    "people": {"p1": (np.float64(3.14159), 1, 0)},
                    "far": math.inf,
                    "n": np.int64(4),
                    "ok": np.bool_(True),
                },
            )
        )
    d = lines(tmp_path / TRACE_FILE)[1]["d"]
    assert d == {"robot": [1.235, 2.0, 0.5], "people": {"p1": [3.142, 1, 0]}, "far": None,
                 "n": 4, "ok": True}  # fmt: skip


def test_non_json_data_is_an_error_naming_the_field(tmp_path: Path) -> None:
    with TraceWriter(tmp_path / TRACE_FILE) as w:
        write_meta(w, 0.0)
        with pytest.raises(TypeError, match=r"event 'said' data\.who has type object"):
            w.emit(Event(SAID, 1.0, {"text": "x", "who": object()}))
        with pytest.raises(ValueError, match="must not use the keys"):
            w.arena({"k": "oops"})
        with pytest.raises(ValueError, match="outcome must be one of"):
            w.end(
                t_s=1.0, outcome="MAYBE", reason=None, summary=summarise(sheet(), {}),
                sim_time_s=1.0, wall_time_s=1.0, ticks=1,
            )  # fmt: skip


def test_refuses_to_overwrite(tmp_path: Path) -> None:
    path = tmp_path / TRACE_FILE
    path.write_text("old trace\n", encoding="utf-8")
    with pytest.raises(TraceExists, match="a trace already exists"):
        TraceWriter(path)
    assert path.read_text(encoding="utf-8") == "old trace\n"
    with TraceWriter(path, overwrite=True) as w:
        write_meta(w, 0.0)
    assert lines(path)[0]["k"] == "meta"


def test_buffers_then_flushes_by_line_count(tmp_path: Path) -> None:
    path = tmp_path / TRACE_FILE
    w = TraceWriter(path)
    write_meta(w, 0.0)
    for i in range(FLUSH_EVERY_LINES - 2):
        w.emit(Event(SAID, i * 0.001, {"text": str(i)}))
    assert path.read_text(encoding="utf-8") == ""  # still buffered
    w.emit(Event(SAID, 1.0, {"text": "one more"}))
    assert len(path.read_text(encoding="utf-8").splitlines()) == FLUSH_EVERY_LINES
    w.emit(Event(SAID, 2.0, {"text": "after the flush"}))
    w.close()
    w.close()  # idempotent
    assert len(lines(path)) == FLUSH_EVERY_LINES + 1
    assert w.closed
    w.emit(Event(SAID, 3.0, {"text": "too late"}))  # events after the end are dropped
    assert len(lines(path)) == FLUSH_EVERY_LINES + 1
    with pytest.raises(ValueError, match="closed"):
        w.status(9, 3.0, [(0, "R")])


def test_flushes_by_wall_time(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import executive.trace as trace_mod

    now = [1000.0]
    monkeypatch.setattr(trace_mod.time, "monotonic", lambda: now[0])
    path = tmp_path / TRACE_FILE
    w = TraceWriter(path)
    write_meta(w, 0.0)
    assert path.read_text(encoding="utf-8") == ""
    now[0] += 1.5
    w.emit(Event(SAID, 1.0, {"text": "a second later"}))
    assert len(path.read_text(encoding="utf-8").splitlines()) == 2
    w.close()


def test_a_full_disk_stops_recording_and_keeps_a_readable_trace(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A write error used to raise from every later record (and again at close); now the
    writer stops, names the file in ``error``, and the file is a readable prefix."""
    import os

    from executive.trace_reader import load_trace
    from tests.executive.disk_full import FullDisk

    path = tmp_path / TRACE_FILE
    disk = FullDisk(tmp_path, 3000)
    monkeypatch.setattr(os, "write", disk.write)
    w = TraceWriter(path)
    write_meta(w, 0.0)
    w.flush()
    for i in range(3 * FLUSH_EVERY_LINES):  # three flushes' worth, far past the free space
        w.emit(Event(SAID, i * 0.01, {"text": f"line {i}"}))
    assert w.error == (
        f"{path}: No space left on device; recording stopped there, the trace before it is readable"
    )
    assert disk.refused == 1  # nothing was written after the failure
    w.end(t_s=9.0, outcome="SUCCESS", reason=None, summary=summarise(sheet(), {}),
          sim_time_s=9.0, wall_time_s=1.0, ticks=90)  # fmt: skip
    w.close()
    assert w.closed and path.stat().st_size == 3000
    monkeypatch.undo()
    trace = load_trace(path)
    said = [e.data["text"] for e in trace.events_of(SAID)]
    assert said == [f"line {i}" for i in range(len(said))] and len(said) > 10
    assert not trace.complete and "truncated last line" in trace.warnings[0]


def test_never_writes_through_a_symlink(tmp_path: Path) -> None:
    target = tmp_path / "elsewhere.txt"
    target.write_text("precious\n")
    (tmp_path / TRACE_FILE).symlink_to(target)
    with pytest.raises(WriteError, match=r"trace\.jsonl: cannot create it"):
        TraceWriter(tmp_path / TRACE_FILE, overwrite=True)
    assert target.read_text() == "precious\n"


def test_a_file_in_the_way_is_a_write_error(tmp_path: Path) -> None:
    (tmp_path / "run").write_text("a file where the record dir should be")
    with pytest.raises(WriteError, match=r"run/trace\.jsonl: cannot create it \(File exists\)"):
        TraceWriter(tmp_path / "run" / TRACE_FILE)
    with pytest.raises(WriteError, match=r"cannot create it \(Not a directory\)"):
        TraceWriter(tmp_path / "run" / "sub" / TRACE_FILE)
