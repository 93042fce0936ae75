"""Scripted trial replays of Robot Inspection in the embedded simulator.

Each test runs a whole trial from a shipped scenario and a seed, records its
trace, and asserts what happened from the trace alone: the order of the task's
events, the referee's score events and the outcome.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from executive.adapter import AdapterOptions
from executive.runner import Outcome, RunConfig, Runner, TrialResult
from executive.trace_reader import Trace, load_trace
from sim_adapters.sim.adapter import create_session
from tasks.inspection import TASK

ROOT = Path(__file__).resolve().parents[2]


def run_trial(scenario: str | Path, seed: int, record: Path) -> tuple[TrialResult, Trace]:
    rules = TASK.default_rules
    session = create_session(
        AdapterOptions(
            task=TASK.name,
            rules=rules,
            score_sheet=TASK.score_sheet(rules),
            scenario=scenario
            if isinstance(scenario, Path)
            else ROOT / "scenarios" / f"{scenario}.yaml",
            default_scenario=TASK.default_scenario,
            seed=seed,
        )
    )
    try:
        result = Runner(
            TASK, session, rules=rules, seed=seed, scenario=str(scenario),
            config=RunConfig(record_dir=record),
        ).run()  # fmt: skip
    finally:
        session.close()
    return result, load_trace(record)


def first_time(trace: Trace, kind: str, pred=lambda d: True) -> float:  # type: ignore[no-untyped-def]
    times = [e.t for e in trace.events_of(kind) if pred(e.data)]
    assert times, f"no {kind} event matching"
    return times[0]


@pytest.mark.parametrize("seed", [1, 2, 7])
def test_inspection_succeeds_in_order(seed: int, tmp_path: Path) -> None:
    result, trace = run_trial("apartment_inspection", seed, tmp_path)
    assert result.outcome is Outcome.SUCCESS, result.reason
    assert result.summary.score == result.summary.max_score == 300
    assert trace.end is not None and trace.end["outcome"] == "SUCCESS"

    door_open = first_time(trace, "door", lambda d: d["door"] == "entrance" and d["open"])
    first_goal = first_time(trace, "nav_goal")
    assert door_open < first_goal, "the robot must not start before the door opens"
    assert first_goal - door_open < 5.0, "the robot reacts to the door opening at once"

    intro = first_time(trace, "said", lambda d: "my name is" in d["text"].lower())
    arrived = first_time(trace, "nav_result", lambda d: d["status"] == "SUCCEEDED")
    assert arrived <= intro
    go = first_time(trace, "heard", lambda d: d["text"] and "continue" in d["text"].lower())
    assert intro < go
    exit_goal = first_time(trace, "nav_goal", lambda d: d.get("target") == "exit")
    assert go < exit_goal

    scored = [(e.t, e.data["item"]) for e in trace.events_of("score")]
    assert [item for _, item in scored] == [
        "enter_arena", "stop_at_inspection_point", "leave_arena",
    ]  # fmt: skip
    assert not trace.events_of("collision")

    path = trace.robot_path()
    exit_loc = next(loc for loc in trace.arena["locations"] if loc["name"] == "exit")
    assert np.hypot(path[-1, 0] - exit_loc["x"], path[-1, 1] - exit_loc["y"]) < 0.4
    assert result.sim_time_s < TASK.score_sheet(TASK.default_rules).time_limit_s


def test_door_never_opens_is_a_clean_failure(tmp_path: Path) -> None:
    result, trace = run_trial("apartment_inspection_door_closed", 1, tmp_path)
    limit = TASK.score_sheet(TASK.default_rules).time_limit_s
    assert result.outcome is Outcome.FAILURE
    assert "door did not open" in result.reason
    assert result.sim_time_s < limit
    assert result.summary.score == 0
    assert not trace.events_of("nav_goal")
    assert trace.end is not None and trace.end["outcome"] == "FAILURE"
    path = trace.robot_path()
    assert np.ptp(path[:, 0]) < 0.05 and np.ptp(path[:, 1]) < 0.05, "the robot stayed put"


def test_same_seed_same_trace_events(tmp_path: Path) -> None:
    _, a = run_trial("apartment_inspection", 5, tmp_path / "a")
    _, b = run_trial("apartment_inspection", 5, tmp_path / "b")
    strip = lambda tr: [(e.t, e.kind, dict(e.data)) for e in tr.events]  # noqa: E731
    assert strip(a) == strip(b)


def test_a_noisy_recogniser_makes_the_robot_listen_again(tmp_path: Path) -> None:
    """With 70% of utterances corrupted the robot still leaves, after listening again."""
    noisy = Path(__file__).with_name("data") / "noisy_inspection.yaml"
    listens = []
    for seed in range(1, 7):
        result, trace = run_trial(noisy, seed, tmp_path / str(seed))
        assert result.outcome is Outcome.SUCCESS, (seed, result.reason)
        heard = trace.events_of("heard")
        assert heard[-1].data["text"] is not None
        listens.append(len(heard))
    assert max(listens) > 1, "some trial must have needed a second listening window"
