"""Issue 6: a blocked path and its replan are traced (``nav_feedback``, ``nav_plan``)."""

from __future__ import annotations

import math

from nav_sim import sim
from py_trees.common import Status

from executive import events
from skills.navigate import NavigateTo
from world_model import PersonObservation, Pose2D


def test_blocked_path_is_traced_with_the_replan() -> None:
    s = sim("approach_office")
    skill = NavigateTo(s.ctx, Pose2D(4.2, 1.0, 0.0))
    people = s.world.people

    def step_in() -> None:  # at 2 s someone steps onto the path 1 m ahead of the robot
        if 2.0 <= s.now() < 2.1:
            x, y = s.robot_xy()
            people.add(PersonObservation(pose=Pose2D(x + 1.0, y, math.pi)), s.now(), ttl_s=1e6)

    assert s.run(skill, max_s=60, each_tick=step_in) is Status.SUCCESS
    fb = [e.data for e in s.sink.of_kind(events.NAV_FEEDBACK)]
    assert any(d["state"] == "blocked" and "person" in d["message"] for d in fb)
    assert any(d["state"] == "replanned" for d in fb)
    whys = [e.data["why"] for e in s.sink.of_kind(events.NAV_PLAN)]
    assert whys[0] == "start" and any(w.startswith("replan: a person") for w in whys[1:])
