"""The no-progress rule: what counts as progress and when the robot has stalled."""

from __future__ import annotations

import math

import pytest

from executive.events import HEARD, NAV_RESULT, ROBOT_POSE, SAID, SCORE, STEP, Event
from executive.progress import ProgressMonitor
from world_model.geometry import Pose2D


def test_stalls_after_no_progress_s() -> None:
    m = ProgressMonitor(no_progress_s=30.0)
    m.reset(100.0)
    assert m.last_progress_s == 100.0
    assert not m.stalled(129.9)
    assert m.stalled(130.0)


def test_pose_progress_needs_move_or_turn() -> None:
    m = ProgressMonitor(30.0, move_m=0.1, turn_rad=0.3)
    m.reset(0.0)
    m.observe_pose(Pose2D(0.0, 0.0, 0.0), 1.0)  # the reference pose
    assert m.last_progress_s == 0.0
    m.observe_pose(Pose2D(0.06, 0.0, 0.2), 5.0)  # small drift and turn
    m.observe_pose(Pose2D(0.09, 0.0, 0.25), 10.0)
    assert m.last_progress_s == 0.0
    m.observe_pose(Pose2D(0.0, 0.1, 0.0), 12.0)  # 0.1 m from the reference
    assert m.last_progress_s == 12.0
    m.observe_pose(Pose2D(0.0, 0.1, 0.31), 20.0)  # turned on the spot
    assert m.last_progress_s == 20.0
    assert m.stalled(50.0) and not m.stalled(49.9)


def test_turn_is_measured_across_the_wrap() -> None:
    m = ProgressMonitor(turn_rad=0.3)
    m.reset(0.0)
    m.observe_pose(Pose2D(0.0, 0.0, math.pi - 0.05), 1.0)
    m.observe_pose(Pose2D(0.0, 0.0, -math.pi + 0.05), 2.0)  # only 0.1 rad apart
    assert m.last_progress_s == 0.0
    m.observe_pose(Pose2D(0.0, 0.0, -math.pi + 0.3), 3.0)
    assert m.last_progress_s == 3.0


@pytest.mark.parametrize(("event", "counts"), [
    (Event(SAID, 7.0, {"text": "hello"}), True),
    (Event(HEARD, 7.0, {"text": "go", "confidence": 0.9}), True),
    (Event(NAV_RESULT, 7.0, {"status": "SUCCEEDED", "message": ""}), True),
    (Event(SCORE, 7.0, {"item": "enter", "points": 100}), True),
    (Event(SCORE, 7.0, {"item": "bump", "points": -50}), False),
    (Event(ROBOT_POSE, 7.0, {"x_m": 0.0, "y_m": 0.0, "theta_rad": 0.0}), False),
    (Event(STEP, 7.0, {"step": "Wait"}), False),
])  # fmt: skip
def test_events_that_count(event: Event, counts: bool) -> None:
    m = ProgressMonitor()
    m.reset(0.0)
    m.emit(event)
    assert m.last_progress_s == (7.0 if counts else 0.0)


def test_completion_and_waiting_count_and_time_never_goes_back() -> None:
    m = ProgressMonitor(no_progress_s=30.0)
    m.reset(0.0)
    m.observe_completion(10.0)
    assert m.last_progress_s == 10.0
    m.waiting(35.0)
    assert not m.stalled(64.0) and m.stalled(65.0)
    m.observe_event(Event(SAID, 20.0, {"text": "late event"}))
    assert m.last_progress_s == 35.0


def test_first_stalled_call_starts_the_count() -> None:
    m = ProgressMonitor(no_progress_s=5.0)
    assert m.last_progress_s is None
    assert not m.stalled(3.0)
    assert m.stalled(8.0)


@pytest.mark.parametrize("kw", [{"no_progress_s": 0}, {"move_m": -1}, {"turn_rad": math.nan}])
def test_bad_limits(kw: dict[str, float]) -> None:
    with pytest.raises(ValueError, match="must be > 0"):
        ProgressMonitor(**kw)
