"""trace_reader: round trip of a synthetic trace, helpers, and the error cases."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from report_trace_fixtures import ARENA, END, event, robot_at, trial_records, write_lines

from executive.trace_reader import MAX_NESTING, TraceError, load_trace


def test_round_trip_records(trial_dir: Path) -> None:
    trace = load_trace(trial_dir)
    assert trace.path == trial_dir / "trace.jsonl"
    assert trace.meta["task"] == "inspection" and trace.meta["seed"] == 7
    assert trace.score_sheet.max_score == 300
    assert trace.arena is not None and trace.arena["name"] == "small flat"
    assert len(trace.trees) == 2
    assert len(trace.statuses) == 4
    assert trace.end == END
    assert trace.complete
    assert trace.warnings == []
    assert trace.last_t == 40.0
    # the file order of events is kept, and every event record was read
    n_events = sum(1 for r in trial_records() if r["k"] == "event")
    assert len(trace.events) == n_events
    assert [e.t for e in trace.events] == sorted(e.t for e in trace.events)


def test_accepts_the_file_itself(trial_dir: Path) -> None:
    assert load_trace(trial_dir / "trace.jsonl").end == END


def test_events_of(trial_dir: Path) -> None:
    trace = load_trace(trial_dir)
    said = trace.events_of("said")
    assert [e.t for e in said] == [1.0, 15.5]
    assert said[1].data["text"].startswith("Hello <script>")
    assert len(trace.events_of("truth")) == 81
    assert trace.events_of("no such kind") == []


def test_robot_path_from_truth(trial_dir: Path) -> None:
    trace = load_trace(trial_dir)
    path = trace.robot_path()
    assert path.shape == (81, 3)
    np.testing.assert_allclose(path[0], robot_at(0.0))
    np.testing.assert_allclose(path[30], robot_at(15.0))
    np.testing.assert_allclose(path[-1], robot_at(40.0))
    track = trace.robot_track()
    np.testing.assert_allclose(track.t, np.arange(81) * 0.5)


def test_robot_path_falls_back_to_robot_pose(tmp_path: Path) -> None:
    recs = [r for r in trial_records() if r.get("e") != "truth"]
    trace = load_trace(write_lines(tmp_path, recs))
    path = trace.robot_path()
    assert path.shape == (1, 3)  # the synthetic trial has a single robot_pose event
    np.testing.assert_allclose(path[0], [2.6, 4.6, 3.1])
    assert trace.people_paths() == {}


def test_robot_pose_at_interpolates(trial_dir: Path) -> None:
    track = load_trace(trial_dir).robot_track()
    p = track.at(10.25)  # between samples at 10.0 and 10.5 on the straight stretch
    assert p is not None
    assert p[0] == pytest.approx((robot_at(10.0)[0] + robot_at(10.5)[0]) / 2)
    assert p[1] == pytest.approx(4.5)
    np.testing.assert_allclose(track.at(-5.0), robot_at(0.0))  # clamped before the start


def test_people_paths_skip_absent_samples(trial_dir: Path) -> None:
    trace = load_trace(trial_dir)
    paths = trace.people_paths()
    assert set(paths) == {"p1", "p2"}
    assert paths["p1"].shape == (81, 3)
    assert paths["p2"].shape == (40, 3)  # Bob is null from t = 20 s on
    np.testing.assert_allclose(paths["p2"][-1], [8.0 - 0.1 * 19.5, 6.5, 0.0])
    tracks = trace.people_tracks()
    assert len(tracks["p2"]) == 81
    assert np.isnan(tracks["p2"].poses[40:]).all()


def test_node_names_from_latest_tree(trial_dir: Path) -> None:
    names = load_trace(trial_dir).node_names()
    assert names == {
        0: "Inspection",
        1: "WaitForDoor",
        2: "GoToInspection",
        3: "NavigateTo",
        4: "Recover",
    }


def test_status_changes_carry_names_and_reasons(trial_dir: Path) -> None:
    trace = load_trace(trial_dir)
    fail = trace.statuses[2]
    assert fail.tick == 380
    assert [(c.name, c.status, c.reason, c.depth) for c in fail.changes] == [
        ("NavigateTo", "F", "exit blocked", 2),
        ("GoToInspection", "F", "exit blocked", 1),
        ("Inspection", "F", "exit blocked", 0),
    ]
    assert trace.statuses[0].changes[0].reason is None


def test_timeline_order_steps_and_failures(trial_dir: Path) -> None:
    timeline = load_trace(trial_dir).timeline()
    times = [e.t for e in timeline]
    assert times == sorted(times)
    kinds = {e.kind for e in timeline}
    assert kinds == {"step", "said", "heard", "score", "collision", "nav_goal", "nav_result",
                     "failure"}  # fmt: skip
    steps = [(e.text, e.t, e.end) for e in timeline if e.kind == "step"]
    assert steps == [
        ("wait for the door", 0.0, 4.0),
        ("go to the inspection point", 4.0, 15.0),
        ("inspection", 15.0, 30.0),
        ("leave the arena", 30.0, 40.0),  # the last step ends with the trial
    ]
    by_text = {e.text: e for e in timeline}
    heard = [e for e in timeline if e.kind == "heard"]
    assert [h.text for h in heard] == ["heard “continue” (confidence 0.91)", "heard nothing"]
    assert all(h.step == "inspection" for h in heard)
    failures = [e for e in timeline if e.kind == "failure"]
    # the cascade of one leaf failure is one entry naming the leaf first
    assert [f.text for f in failures] == [
        "NavigateTo failed: exit blocked (also failed: GoToInspection, Inspection)",
        "Recover failed: no recovery left",
    ]
    assert failures[0].step == "leave the arena"
    assert "score +100 enter_arena: passed the entrance" in by_text
    assert "collision with chair at (3.45, 1.40)" in by_text
    assert "navigation FAILED: exit blocked" in by_text
    # events before the first step have no step
    early = [e for e in timeline if e.t < 0.0 or (e.t == 0.0 and e.kind != "step")]
    assert all(e.step is None for e in early)


def test_timeline_of_incomplete_trace_ends_at_last_record(tmp_path: Path) -> None:
    trace = load_trace(write_lines(tmp_path, trial_records(with_end=False)))
    steps = [e for e in trace.timeline() if e.kind == "step"]
    assert steps[-1].end == 40.0  # the last truth sample


def test_truncated_last_line_is_a_warning(tmp_path: Path) -> None:
    recs = trial_records(with_end=False)
    tail = json.dumps(END)[:37]  # the crash happened while writing the end record
    file = write_lines(tmp_path, recs, tail=tail)
    trace = load_trace(file)
    assert trace.end is None
    assert not trace.complete
    assert len(trace.warnings) == 1
    line = len(recs) + 1
    assert f"trace.jsonl:{line}:" in trace.warnings[0]
    assert "truncated last line" in trace.warnings[0]
    assert len(trace.events_of("truth")) == 81


def test_corrupt_middle_line_names_file_and_line(tmp_path: Path) -> None:
    recs = trial_records()
    file = write_lines(tmp_path, recs)
    lines = file.read_text(encoding="utf-8").splitlines()
    lines[16] = lines[16][:-5]  # line 17 is cut short, later lines are fine
    file.write_text("\n".join(lines) + "\n", encoding="utf-8")
    with pytest.raises(TraceError, match=r"trace\.jsonl:17: not valid JSON"):
        load_trace(file)


def test_missing_file_names_it(tmp_path: Path) -> None:
    with pytest.raises(TraceError, match=r"nowhere[/\\]trace\.jsonl: cannot read trace"):
        load_trace(tmp_path / "nowhere" / "trace.jsonl")
    (tmp_path / "empty_dir").mkdir()
    with pytest.raises(TraceError, match=r"empty_dir[/\\]trace\.jsonl"):
        load_trace(tmp_path / "empty_dir")


def test_a_fifo_or_device_is_refused_without_blocking(tmp_path: Path) -> None:
    """Reading a FIFO (no writer) blocked forever; /dev/zero is one endless line."""
    import os

    os.mkfifo(tmp_path / "trace.jsonl")
    with pytest.raises(TraceError, match=r"trace\.jsonl: cannot read trace: not a regular file"):
        load_trace(tmp_path)
    (tmp_path / "zero").mkdir()
    (tmp_path / "zero" / "trace.jsonl").symlink_to("/dev/zero")
    with pytest.raises(TraceError, match="not a regular file"):
        load_trace(tmp_path / "zero")


def test_missing_meta(tmp_path: Path) -> None:
    recs = trial_records()[1:]
    with pytest.raises(TraceError, match=r":1: first record must be 'meta', got 'arena'"):
        load_trace(write_lines(tmp_path, recs))
    with pytest.raises(TraceError, match="empty trace .*nothing to replay"):
        load_trace(write_lines(tmp_path / "empty", []))


@pytest.mark.parametrize(("version", "shown"), [(99, "99"), (True, "True"), (1.0, "1.0")])
def test_unknown_meta_version(tmp_path: Path, version: object, shown: str) -> None:
    """Only the integer 1: true and 1.0 compare equal to 1 in Python but are not version 1."""
    recs = trial_records()
    recs[0] = {**recs[0], "version": version}
    with pytest.raises(TraceError, match=rf":1: meta: unsupported trace version {shown} "):
        load_trace(write_lines(tmp_path, recs))


@pytest.mark.parametrize("depth", [100_000, 65])
@pytest.mark.parametrize("where", ["middle", "last"])
def test_deeply_nested_line_is_one_clear_error(tmp_path: Path, depth: int, where: str) -> None:
    """Deeper than MAX_NESTING: refused naming the line (100,000 deep was a RecursionError),
    also as the last line, where a truncated record would only be a warning."""
    recs = trial_records()
    deep = {"k": "event", "t": 1.0, "e": "custom", "d": {"x": 0}}
    line = json.dumps(deep).replace("0}}", "[" * depth + "]" * depth + "}}")
    file = write_lines(tmp_path, recs)
    lines = file.read_text(encoding="utf-8").splitlines()
    at = 5 if where == "middle" else len(lines)
    lines.insert(at, line)
    file.write_text("\n".join(lines) + "\n", encoding="utf-8")
    with pytest.raises(TraceError) as err:
        load_trace(file)
    assert str(err.value) == (
        f"{file}:{at + 1}: JSON nested deeper than {MAX_NESTING} levels (not a trace athome wrote)"
    )


def test_nesting_up_to_the_limit_is_read(tmp_path: Path) -> None:
    recs = trial_records()
    recs.insert(5, event(1.0, "custom", x=json.loads("[" * 62 + "]" * 62)))
    trace = load_trace(write_lines(tmp_path, recs))
    assert len(trace.events_of("custom")) == 1


def test_bad_score_sheet_in_meta(tmp_path: Path) -> None:
    recs = trial_records()
    sheet = json.loads(json.dumps(recs[0]["score_sheet"]))
    sheet["items"][1]["kind"] = "extra"
    recs[0] = {**recs[0], "score_sheet": sheet}
    with pytest.raises(TraceError, match=r":1: meta: field score_sheet\.items\.1\.kind"):
        load_trace(write_lines(tmp_path, recs))


@pytest.mark.parametrize(
    ("index", "record", "message"),
    [
        (5, {"k": "bogus", "t": 1.0}, "unknown record kind 'bogus'"),
        (5, {"k": "event", "t": "soon", "e": "said", "d": {"text": "x"}}, "field 't'"),
        (5, {"k": "event", "t": 1.0, "e": "said", "d": {}}, "event 'said': missing field 'text'"),
        (5, {"k": "event", "t": 1.0, "e": "nav_goal", "d": {"x_m": 1, "y_m": "a",
                                                             "theta_rad": 0}}, "'y_m' must be"),
        (5, {"k": "event", "t": 1.0, "e": "truth", "d": {"robot": [1, 2]}}, "'robot' must be"),
        (5, {"k": "status", "t": 1.0, "tick": 3, "c": [[42, "R"]]}, "node 42 is not in the"),
        (5, {"k": "status", "t": 1.0, "tick": 3, "c": [[1, "X"]]}, r"must be \[id, R\|S\|F\|I\]"),
        (2, {"k": "tree", "t": 0.0, "tick": 0, "nodes": [
            {"id": 0, "name": "a", "type": "Sequence", "parent": 7}]}, "unknown parent 7"),
        (1, {**ARENA, "walls": [[0, 0, 1]]}, r"arena: walls\[0\] must be"),
        (-1, {**END, "outcome": "MAYBE"}, "field 'outcome' must be SUCCESS or FAILURE"),
    ],
)  # fmt: skip
def test_malformed_records_name_the_line(
    tmp_path: Path, index: int, record: dict, message: str
) -> None:
    recs = trial_records()
    if index == 5:
        recs.insert(5, record)
    else:
        recs[index] = record
    line = (index if index >= 0 else len(recs) + index) + 1
    with pytest.raises(TraceError, match=rf"trace\.jsonl:{line}: .*{message}"):
        load_trace(write_lines(tmp_path, recs))


def test_record_after_end_is_an_error(tmp_path: Path) -> None:
    recs = [*trial_records(), {"k": "event", "t": 41.0, "e": "said", "d": {"text": "late"}}]
    with pytest.raises(TraceError, match="'event' record after the end record"):
        load_trace(write_lines(tmp_path, recs))


def test_null_heading_becomes_nan(tmp_path: Path) -> None:
    recs = trial_records()
    recs.insert(5, {"k": "event", "t": 0.2, "e": "nav_goal",
                    "d": {"x_m": 1.0, "y_m": 2.0, "theta_rad": None, "kind": "path"}})  # fmt: skip
    recs.insert(5, {"k": "event", "t": 0.1, "e": "truth",
                    "d": {"robot": [0.5, 0.5, None], "people": {}}})  # fmt: skip
    trace = load_trace(write_lines(tmp_path, recs))
    path = trace.robot_path()
    assert path.shape == (82, 3)
    assert math.isnan(path[1, 2]) and path[1, 0] == 0.5
    texts = [e.text for e in trace.timeline() if e.kind == "nav_goal"]
    assert texts[0] == "path goal (1.00, 2.00) m, any heading"


def test_large_trace_loads(tmp_path: Path) -> None:
    """~100k lines (a 10-minute trial) load completely (speed belongs to the benchmarks)."""
    recs = trial_records(with_end=False)
    extra = [
        {"k": "event", "t": 40.0 + i * 0.01, "e": "robot_pose",
         "d": {"x_m": i * 1e-4, "y_m": 1.0, "theta_rad": 0.0}}
        for i in range(100_000)
    ]  # fmt: skip
    file = write_lines(tmp_path, recs + extra)
    trace = load_trace(file)
    assert len(trace.events_of("robot_pose")) == 100_001


def test_step_start_ties_put_results_before_and_actions_after(tmp_path: Path) -> None:
    """The runner writes the step event after the tick that began the step: at the same time,
    speech and goals belong to the new step, results to the old one."""
    recs = trial_records()
    i = next(k for k, r in enumerate(recs) if r.get("e") == "step" and r["t"] == 30.0)
    recs[i:i] = [
        {"k": "event", "t": 30.0, "e": "heard", "d": {"text": "go", "confidence": 0.8}},
        {"k": "event", "t": 30.0, "e": "said", "d": {"text": "leaving now"}},
        {"k": "event", "t": 30.0, "e": "nav_result", "d": {"status": "SUCCEEDED"}},
    ]
    at_30 = [e for e in load_trace(write_lines(tmp_path, recs)).timeline() if e.t == 30.0]
    assert [(e.kind, e.step) for e in at_30] == [
        ("heard", "inspection"),
        ("nav_result", "inspection"),
        ("step", "leave the arena"),
        ("said", "leave the arena"),
    ]


def test_same_time_without_step_keeps_file_order(tmp_path: Path) -> None:
    recs = trial_records()
    i = next(k for k, r in enumerate(recs) if r["t"] > 20.0)
    recs[i:i] = [
        {"k": "event", "t": 20.0, "e": "said", "d": {"text": "first"}},
        {"k": "event", "t": 20.0, "e": "heard", "d": {"text": "second"}},
    ]
    at_20 = [e for e in load_trace(write_lines(tmp_path, recs)).timeline() if e.t == 20.0]
    assert [e.kind for e in at_20] == ["said", "heard"]


def test_reasonless_ancestor_failures_join_the_leaf(tmp_path: Path) -> None:
    recs = trial_records()
    i = next(k for k, r in enumerate(recs) if r["k"] == "status" and r["t"] == 38.0)
    recs[i] = {**recs[i], "c": [[3, "F", "exit blocked"], [2, "F"], [0, "F", None]]}
    failures = [e.text for e in load_trace(write_lines(tmp_path, recs)).timeline()
                if e.kind == "failure"]  # fmt: skip
    assert (
        failures[0] == "NavigateTo failed: exit blocked (also failed: GoToInspection, Inspection)"
    )
    assert len(failures) == 2  # and the later Recover failure
