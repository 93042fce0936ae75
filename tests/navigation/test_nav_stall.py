"""A navigation skill whose robot stops making progress fails with a reason in time.

The simulator's robot is given a scripted base that takes goals but never drives: its
``follow_path`` goals either fail at once (the social driver replans until it gives up and
hands the goal to the base's planner) or stay active; its ``navigate_to`` goals stay active
for ever (a base whose watchdogs never fire). Every skill must end FAILED, saying why,
within :data:`~skills.driving.NAV_STALL_S` plus a tick or two: before the rulebook's 30 s
no-progress rule would take the robot out.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import pytest
from nav_sim import Sim, sim
from py_trees.common import Status

from executive import events
from executive.port import ActionHandle, Capability, Twist2D
from skills.approach import ApproachSocially
from skills.driving import NAV_STALL_S, StallWatch
from skills.navigate import Guide, NavigateTo
from world_model import PersonObservation, Pose2D

NO_PROGRESS_RULE_S = 30.0


class HungBase:
    """Takes goals, never moves. ``follow``: "fail" (each path fails at once, as a planner
    that gives up) or "hang" (each path stays active)."""

    def __init__(self, pose: Pose2D, follow: str) -> None:
        self._pose = pose
        self.follow = follow
        self.sent: list[str] = []

    def pose(self) -> Pose2D:
        return self._pose

    def velocity(self) -> Twist2D:
        return Twist2D(0.0, 0.0)

    def navigate_to(
        self, goal: Pose2D, tolerance_m: float = 0.15, tolerance_rad: float = 0.3
    ) -> ActionHandle[None]:
        self.sent.append("navigate_to")
        h: ActionHandle[None] = ActionHandle("navigate_to")
        h.feedback("following a 3.4 m path")
        return h

    def follow_path(self, path: Sequence[Pose2D]) -> ActionHandle[None]:
        self.sent.append("follow_path")
        h: ActionHandle[None] = ActionHandle("follow_path")
        if self.follow == "fail":
            h.fail("the robot is stuck: it has not moved for 10 s")
        else:
            h.feedback("driving")
        return h

    def set_velocity(self, cmd: Twist2D) -> None:
        pass

    def stop(self) -> None:
        pass


def hung(scene: str, follow: str, speech: bool = True) -> tuple[Sim, HungBase]:
    s = sim(scene)
    robot = s.session.robot
    base = HungBase(robot.base.pose(), follow)  # type: ignore[union-attr]
    robot.base = base  # type: ignore[assignment]
    if not speech:
        robot.speech_out = None  # type: ignore[assignment]
        robot.capabilities = robot.capabilities - {Capability.SPEECH_OUT}  # type: ignore[misc]
    return s, base


def ended_in_time(s: Sim, t0: float) -> str:
    """The last navigation result's message, after checking it came in time."""
    results = s.sink.of_kind(events.NAV_RESULT)
    assert results, "no navigation result"
    last = results[-1]
    assert last.data["status"] == "FAILED"
    assert NAV_STALL_S <= last.t_s - t0 < NO_PROGRESS_RULE_S - 5.0, last.t_s - t0
    return str(last.data["message"])


def test_the_planner_gives_up_and_the_base_hangs_navigate_to_fails_with_a_reason() -> None:
    s, base = hung("approach_scene1", follow="fail")
    t0 = s.now()
    skill = NavigateTo(s.ctx, Pose2D(4.2, 1.0, 0.0))
    assert s.run(skill, max_s=NO_PROGRESS_RULE_S) is Status.FAILURE
    handed = [e for e in s.sink.of_kind(events.NAV_FEEDBACK) if e.data["state"] == "base_planner"]
    assert handed and "gave up after 5 replans" in handed[0].data["message"]
    assert base.sent.count("follow_path") == 6 and base.sent[-1] == "navigate_to"
    message = ended_in_time(s, t0)
    assert "has not moved" in message and "following a 3.4 m path" in message
    assert "has not moved" in skill.feedback_message


@pytest.mark.parametrize("speech", [True, False])
def test_a_base_that_stops_moving_on_a_path_ends_navigate_to(speech: bool) -> None:
    # With speech the robot asks for the way while held up: asking does not make a goal the
    # base keeps active (and the robot still) count as progress.
    s, _ = hung("approach_scene1", follow="hang", speech=speech)
    t0 = s.now()
    skill = NavigateTo(s.ctx, Pose2D(4.2, 1.0, 0.0))
    assert s.run(skill, max_s=NO_PROGRESS_RULE_S) is Status.FAILURE
    assert "has not moved" in ended_in_time(s, t0)
    asked = [e for e in s.sink.of_kind(events.SAID) if "way is blocked" in e.data["text"]]
    assert bool(asked) is speech


def test_a_base_that_stops_moving_ends_guide() -> None:
    s, _ = hung("approach_office", follow="hang")
    tid = s.add_person(0.8, 1.6, 0.0, name="Blake")
    people = s.world.people

    def follow() -> None:  # stands right behind the robot: following, never the reason
        p = s.session.robot.base.pose()  # type: ignore[union-attr]
        behind = Pose2D(p.x_m - 0.9 * math.cos(p.theta_rad), p.y_m - 0.9 * math.sin(p.theta_rad))
        people.update(tid, PersonObservation(pose=behind), s.now())

    t0 = s.now()
    skill = Guide(s.ctx, "Blake", "next_room_centre")
    assert s.run(skill, max_s=NO_PROGRESS_RULE_S, each_tick=follow) is Status.FAILURE
    assert "has not moved" in ended_in_time(s, t0)
    assert skill.waits == 0


def test_a_base_that_stops_moving_ends_the_approach() -> None:
    s, _ = hung("approach_scene1", follow="hang")
    s.add_person(2.5, 3.55, -math.pi / 2, name="Alex")
    t0 = s.now()
    skill = ApproachSocially(s.ctx, "Alex")
    assert s.run(skill, max_s=NO_PROGRESS_RULE_S) is Status.FAILURE
    assert "has not moved" in ended_in_time(s, t0)


def test_stall_watch_counts_moving_turning_and_noted_progress() -> None:
    w = StallWatch(stall_s=10.0)
    w.restart(Pose2D(0.0, 0.0, 0.0), 0.0)
    w.note_pose(Pose2D(0.05, 0.0, 0.2), 5.0)  # less than 0.1 m and 0.3 rad: not progress
    assert w.stalled(9.9) is None
    assert w.stalled(10.0) == "no progress for 10 s: the robot has not moved"
    w.note_pose(Pose2D(0.0, 0.0, 0.35), 11.0)  # turned 0.35 rad from the start pose
    assert w.since_s == 11.0 and w.stalled(20.9) is None
    w.note_pose(Pose2D(0.12, 0.0, 0.35), 12.0)  # moved 0.12 m
    w.note_progress(13.0)
    assert w.since_s == 13.0 and w.stalled(23.0) is not None
    with pytest.raises(ValueError, match="stall_s must be > 0"):
        StallWatch(stall_s=float("nan"))
