"""The ``lead_robot`` step: a host asked to show the way stands up, walks there, glances back
and waits while the robot lags, and stops there; not asked, they stay seated."""

from __future__ import annotations

import dataclasses
import math

import pytest
from sim_world_helpers import person, run_until, scenario, wait

from executive.adapter import ScenarioError
from sim_adapters.sim.world import SimWorld

LEAD = {"do": "lead_robot", "to": "bag_drop", "when_asked": ["drop area"], "speed_mps": 0.7}


def _host_world(robot_xy: tuple[float, float]) -> SimWorld:
    host = person(
        "h", "Hal", [6.5, 3.35, -1.57], [{"do": "sit", "seat": "sofa_middle"}, LEAD],
        role="host", drink="milk",
    )  # fmt: skip
    return SimWorld(scenario({"people": [host], "robot": {"start": [*robot_xy, 1.57]}}), seed=0)


def _put_robot(world: SimWorld, x_m: float, y_m: float) -> None:
    """Stand the robot at (x, y) (a stand-in follower; the base is not what is tested)."""
    world.motion.state = dataclasses.replace(world.motion.state, x_m=x_m, y_m=y_m)


def _gap(world: SimWorld) -> float:
    h = world.person("h")
    return math.hypot(h.x_m - world.robot.x_m, h.y_m - world.robot.y_m)


def test_not_asked_the_host_stays_seated() -> None:
    world = _host_world((4.4, 3.0))
    assert run_until(world, lambda: world.person("h").seat == "sofa_middle", 10.0)
    wait(world, world.speech.say("Please take a seat there."), 10.0)
    world.run_for(20.0)
    h = world.person("h")
    assert h.seat == "sofa_middle" and not h.finished


def test_asked_the_host_walks_to_the_drop_area_and_waits_for_a_lagging_robot() -> None:
    world = _host_world((4.4, 3.0))
    h = world.person("h")
    assert run_until(world, lambda: h.seat == "sofa_middle", 10.0)
    wait(world, world.speech.say("Please show me the way to the bag drop area."), 15.0)
    speeds = []
    assert run_until(world, lambda: (speeds.append(h.speed_mps) or False) or _gap(world) > 3.5, 30)
    assert h.on_floor and max(speeds) <= 0.7 * 1.5  # walking, at about its speed
    world.run_for(5.0)
    assert h.speed_mps == 0.0 and not h.finished  # waits, the robot is too far behind
    assert _gap(world) == pytest.approx(3.5, abs=0.3)
    # the robot catches up (teleported within 2 m behind the host): the host walks on
    _put_robot(world, h.x_m - 1.0, h.y_m - 1.0)
    drop = world.place_xyth("bag_drop")
    for _ in range(60):  # keep the robot 1.5 m behind, as a follower would
        world.run_for(0.5)
        d = _gap(world)
        if d > 1.5:
            f = (d - 1.5) / d
            r = world.robot
            _put_robot(world, r.x_m + f * (h.x_m - r.x_m), r.y_m + f * (h.y_m - r.y_m))
        if h.finished:
            break
    assert h.finished
    assert math.hypot(h.x_m - drop[0], h.y_m - drop[1]) <= 0.15


def test_lead_robot_to_an_unknown_place_is_a_scenario_error() -> None:
    bad = person("h", "Hal", [6.5, 3.35, 0.0], [{**LEAD, "to": "nowhere"}], role="host",
                 drink="milk")  # fmt: skip
    with pytest.raises(ScenarioError, match="nowhere"):
        scenario({"people": [bad]})


def test_lead_robot_resume_must_be_inside_wait() -> None:
    bad = person("h", "Hal", [6.5, 3.35, 0.0], [{**LEAD, "resume_within_m": 4.0}])
    with pytest.raises(ScenarioError, match="resume_within_m"):
        scenario({"people": [bad]})
