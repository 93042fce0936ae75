"""Scripted trial replays of Robot Inspection in the embedded simulator, on the public
testing API (athome.testing; docs/testing.md).

Each test runs a whole trial from a shipped or derived scenario and a seed, and asserts what
happened from its trace: the order of the task's events, the referee's score and the outcome.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from athome.testing import (
    door_stays_closed,
    event,
    heard,
    load,
    never_speaks,
    run_trial,
    said,
    scored,
    status,
)

NOISY = Path(__file__).with_name("data") / "noisy_inspection.yaml"


@pytest.mark.parametrize("seed", [1, 2, 7])
def test_inspection_succeeds_in_order(seed: int, tmp_path: Path) -> None:
    trial = run_trial("inspection", "apartment_inspection", seed=seed, record=tmp_path)
    trial.assert_succeeded()
    trial.assert_score(300)
    assert trial.max_score == 300

    door, goal, intro, go, leave = trial.assert_in_order(
        event("door", door="entrance", open=True),
        event("nav_goal", target="inspection_point"),
        said("my name is"),
        heard("continue"),
        event("nav_goal", target="exit"),
    )
    assert goal.t - door.t < 5.0, "the robot reacts to the door opening at once"
    arrived = trial.first("nav_result", status="SUCCEEDED")
    assert arrived is not None and arrived.t <= intro.t
    trial.assert_in_order(scored("enter_arena"), scored("stop_at_inspection_point"))
    assert [e.data["item"] for e in trial.events("score")] == [
        "enter_arena", "stop_at_inspection_point", "leave_arena",
    ]  # fmt: skip
    trial.assert_no_collision()
    trial.assert_never_entered("kitchen")
    trial.assert_never_entered("bedroom")
    trial.assert_reached("inspection_point", tolerance_m=0.3)
    trial.assert_reached("exit", within_s=trial.duration_s, tolerance_m=0.4)
    assert trial.distance_to("exit")[-1] < 0.4, "the trial ends at the exit"
    assert trial.duration_s < 300


def test_the_robot_introduces_itself_by_the_name_it_is_given(athome_trial) -> None:  # type: ignore[no-untyped-def]
    trial = athome_trial("inspection", params={"robot_name": "Robbie"})
    trial.assert_said("my name is robbie")
    trial.assert_succeeded()
    assert trial.params == {"robot_name": "Robbie"}
    assert "--param robot_name=Robbie" in trial.rerun_command


def test_door_never_opens_is_a_clean_failure(tmp_path: Path) -> None:
    trial = run_trial("inspection", "apartment_inspection_door_closed", seed=1, record=tmp_path)
    trial.assert_outcome("FAILURE")
    assert "door did not open" in trial.reason
    assert trial.duration_s < 300
    trial.assert_score(0)
    assert not trial.events("nav_goal")
    trial.assert_in_order(status("Wait for the door to open", "FAILURE"))
    poses = trial.path.poses
    assert np.ptp(poses[:, 0]) < 0.05 and np.ptp(poses[:, 1]) < 0.05, "the robot stayed put"


def test_a_derived_closed_door_fails_like_the_shipped_file(tmp_path: Path) -> None:
    """The Python override and the hand-written scenario file tell the same story."""
    closed = door_stays_closed(load("apartment_inspection"), "entrance")
    trial = run_trial("inspection", closed, seed=1, record=tmp_path)
    trial.assert_outcome("FAILURE")
    assert "door did not open" in trial.reason
    assert (tmp_path / "scenario.yaml").is_file()
    assert "scenario.yaml" in trial.rerun_command


def test_a_referee_who_never_says_continue_keeps_the_robot_waiting(tmp_path: Path) -> None:
    silent = never_speaks(load("apartment_inspection"), "referee")
    trial = run_trial("inspection", silent, seed=1, record=tmp_path)
    trial.assert_outcome("FAILURE")
    trial.assert_in_order(said("my name is"), said("tell me when i may continue"))
    assert not trial.heard
    trial.assert_scored("stop_at_inspection_point")
    assert trial.items["leave_arena"] == 0
    trial.assert_never_said("leaving")


def test_same_seed_same_trace_events(tmp_path: Path) -> None:
    a = run_trial("inspection", seed=5, record=tmp_path / "a")
    b = run_trial("inspection", seed=5, record=tmp_path / "b")
    strip = lambda tr: [(e.t, e.kind, dict(e.data)) for e in tr.events()]  # noqa: E731
    assert strip(a) == strip(b)


def test_a_noisy_recogniser_makes_the_robot_listen_again(tmp_path: Path) -> None:
    """With 70% of utterances corrupted the robot still leaves, after listening again."""
    listens = []
    for seed in range(1, 7):
        trial = run_trial("inspection", NOISY, seed=seed, record=tmp_path / str(seed))
        trial.assert_succeeded()
        heard_events = trial.events("heard")
        assert heard_events[-1].data["text"] is not None
        listens.append(len(heard_events))
    assert max(listens) > 1, "some trial must have needed a second listening window"


GOLDEN = Path(__file__).with_name("data") / "golden" / "inspection_seed1.jsonl"


def test_inspection_makes_the_decisions_of_its_golden_trace(athome_trial) -> None:  # type: ignore[no-untyped-def]
    """Seed 1 as recorded (re-record with --athome-update-golden after an intended change).

    Tolerances wider than the defaults (25 cm, 1 s): navigation is tuned often, and this test
    is about the task's decisions (what it says, hears, aims for and scores, in order)."""
    trial = athome_trial("inspection", "apartment_inspection", seed=1)
    athome_trial.golden(trial, GOLDEN, pose_tol_m=0.25, time_tol_s=1.0)


@pytest.mark.athome_seeds("3-4")  # seeds 1, 2 and 7 are in test_inspection_succeeds_in_order
def test_inspection_sweep_scores_full_marks(athome_trial, athome_seed: int) -> None:  # type: ignore[no-untyped-def]
    trial = athome_trial("inspection")
    assert trial.seed == athome_seed
    trial.assert_score(300)
    trial.assert_said("my name is", within_s=30.0)
