"""The navigation skills in the simulator: NavigateTo, ApproachSocially, Guide, gaze."""

from __future__ import annotations

import math

import numpy as np
from nav_sim import SCENES, angle_off, sim
from py_trees.common import Status

from executive import events
from skills.approach import ApproachSocially
from skills.gaze import LookAt, LookWhereGoing, PointAt
from skills.navigate import Guide, NavigateTo
from skills.navigation.approach import FOV_RAD
from world_model import PersonObservation, Point3D, Pose2D


def test_navigate_to_plans_around_a_person_and_traces_the_plan() -> None:
    s = sim("approach_scene1")
    # Robot at (0.8, 1.0); goal across the office; a person stands on the straight line.
    s.add_person(2.6, 1.0, math.pi / 2)
    status = s.run(NavigateTo(s.ctx, Pose2D(4.2, 1.0, 0.0)), max_s=60)
    assert status is Status.SUCCESS
    x, y = s.robot_xy()
    assert math.hypot(x - 4.2, y - 1.0) <= 0.2
    plans = s.sink.of_kind(events.NAV_PLAN)
    assert plans and plans[0].data["why"] == "start"
    path = np.array(plans[0].data["path"])
    assert np.hypot(path[:, 0] - 2.6, path[:, 1] - 1.0).min() > 0.8
    assert s.sink.of_kind(events.NAV_RESULT)[-1].data["status"] == "SUCCEEDED"


def test_navigate_to_fails_with_a_reason_when_there_is_no_way() -> None:
    s = sim("approach_scene1")
    status = s.run(NavigateTo(s.ctx, Pose2D(2.5, 3.0, 0.0)), max_s=5)  # inside the desk
    assert status is Status.FAILURE
    skill_reason = s.sink.of_kind(events.NAV_RESULT)[-1].data["message"]
    assert "obstacle" in skill_reason


def test_approach_socially_ends_in_the_band_in_view_and_facing() -> None:
    s = sim("approach_scene1")
    target = s.add_person(2.5, 3.55, -math.pi / 2, name="Alex")
    skill = ApproachSocially(s.ctx, "Alex")
    assert s.run(skill, max_s=60) is Status.SUCCESS, skill.feedback_message
    x, y = s.robot_xy()
    d = math.hypot(x - 2.5, y - 3.55)
    assert 0.46 - 0.15 <= d <= 1.2 + 0.15
    bearing = math.atan2(y - 3.55, x - 2.5)
    assert angle_off(bearing, -math.pi / 2) <= FOV_RAD / 2 + 0.15
    theta = s.session.robot.base.pose().theta_rad  # type: ignore[union-attr]
    assert angle_off(theta, math.atan2(3.55 - y, 2.5 - x)) <= 0.35
    chosen = s.sink.of_kind(events.APPROACH)
    assert chosen and chosen[0].data["person"] == target and chosen[0].data["terms"]["psi"] > 0


def test_approach_follows_a_person_who_moves_and_fails_when_they_are_gone(tmp_path) -> None:  # type: ignore[no-untyped-def]
    scene = tmp_path / "moving.yaml"
    scene.write_text(
        (SCENES / "approach_scene4a.yaml")
        .read_text()
        .replace(
            "    start: [1.8, 3.0, 0.0]\n",
            "    start: [1.8, 3.0, 0.0]\n    script:\n      - {do: wait_until, t_s: 2}\n"
            "      - {do: go_to, target: [1.8, 4.4], speed_mps: 0.5}\n",
        )
        .replace("extends: approach_office", f"extends: {SCENES / 'approach_office.yaml'}")
    )
    s = sim(scene)
    s.mirror()
    skill = ApproachSocially(s.ctx, s.track_of("target"))
    assert s.run(skill, max_s=60, each_tick=s.mirror) is Status.SUCCESS, skill.feedback_message
    assert skill.goals_chosen >= 2
    x, y = s.robot_xy()
    alex = s.sim_world.person("target")
    assert 0.46 <= math.hypot(x - alex.x_m, y - alex.y_m) <= 1.35
    gone = ApproachSocially(s.ctx, 99)
    assert s.run(gone, max_s=2) is Status.FAILURE
    assert "not in the people model" in gone.feedback_message


def test_guide_waits_and_calls_when_the_person_stops_following() -> None:
    s = sim("approach_office")
    tid = s.add_person(0.8, 1.6, 0.0, name="Blake")
    people = s.world.people
    stop_at = {"t": None}

    def follow() -> None:  # walks 0.9 m behind the robot, but stands still from 4 s to 8 s
        base = s.session.robot.base  # type: ignore[union-attr]
        p = base.pose()
        if 4.0 <= s.now() < 8.0:
            stop_at["t"] = stop_at["t"] or s.now()
            people.update(tid, PersonObservation(pose=people.get(tid).pose), s.now())
            return
        behind = Pose2D(p.x_m - 0.9 * math.cos(p.theta_rad), p.y_m - 0.9 * math.sin(p.theta_rad))
        people.update(tid, PersonObservation(pose=behind), s.now())

    skill = Guide(s.ctx, "Blake", "next_room_centre")
    assert s.run(skill, max_s=120, each_tick=follow) is Status.SUCCESS, skill.feedback_message
    assert skill.waits >= 1
    said = [e.data["text"] for e in s.sink.of_kind(events.SAID)]
    assert "Please follow me." in said
    states = [e.data["state"] for e in s.sink.of_kind(events.NAV_FEEDBACK)]
    assert "waiting" in states and "resumed" in states
    x, y = s.robot_xy()
    assert math.hypot(x - 6.5, y - 3.0) <= 0.2


def test_guide_gives_up_on_a_person_who_never_comes() -> None:
    s = sim("approach_office")
    s.add_person(0.8, 4.5, 0.0, name="Casey")  # far away and never moving
    skill = Guide(s.ctx, "Casey", "next_room_centre", wait_timeout_s=5.0)
    assert s.run(skill, max_s=30) is Status.FAILURE
    assert "stopped following" in skill.feedback_message


def test_look_at_keeps_the_head_on_a_pacing_person() -> None:
    s = sim("approach_office")
    tid = s.add_person(3.0, 1.0, math.pi)
    people = s.world.people
    errors = []

    def pace() -> None:
        y = 1.0 + 0.8 * math.sin(2 * math.pi * s.now() / 6.0)
        vy = 0.8 * 2 * math.pi / 6.0 * math.cos(2 * math.pi * s.now() / 6.0)
        obs = PersonObservation(pose=Pose2D(3.0, y, math.pi), velocity_mps=(0.0, vy))
        people.update(tid, obs, s.now())
        head = s.sim_world.head
        r = s.sim_world.robot
        want = math.atan2(y - r.y_m, 3.0 - r.x_m) - r.theta_rad
        if s.now() > 1.0:
            errors.append(angle_off(head.pan_rad, want))

    skill = LookAt(s.ctx, tid, duration_s=12.0)
    assert s.run(skill, max_s=20, each_tick=pace) is Status.SUCCESS
    assert np.mean(np.array(errors) < math.radians(10)) >= 0.95


def test_look_at_a_point_and_where_going_and_point_at() -> None:
    s = sim("approach_office")
    assert s.run(LookAt(s.ctx, Point3D(0.8, 3.0, 1.0)), max_s=5) is Status.SUCCESS
    assert s.sim_world.head.pan_rad > 1.0  # the point is to the robot's left
    s.session.robot.base.set_velocity(  # type: ignore[union-attr]
        __import__("executive.port", fromlist=["Twist2D"]).Twist2D(0.3, -0.4)
    )
    look = LookWhereGoing(s.ctx)
    assert s.run(look, max_s=2.0) is Status.RUNNING
    assert s.sim_world.head.pan_rad < -0.1  # turning right: looks right of straight ahead
    tid = s.add_person(3.0, 1.0, math.pi)
    assert s.run(PointAt(s.ctx, tid), max_s=8) is Status.SUCCESS
    pointed = s.sink.of_kind(events.POINT_AT)[-1].data
    assert (pointed["x_m"], pointed["y_m"]) == (3.0, 1.0)
