"""WaitForDoorOpen: a door opening is a go, and so is a door already open at the start."""

from __future__ import annotations

from pathlib import Path

import pytest
from py_trees.common import Status

from executive.adapter import AdapterOptions
from executive.events import NullSink
from executive.runner import Outcome, RunConfig, Runner
from executive.task import TaskContext
from executive.trace_reader import load_trace
from sim_adapters.sim.adapter import TRIAL_CONFIG, SimSession
from sim_adapters.sim.scenario import Scenario, load_scenario, resolve_scenario
from skills.door import WaitForDoorOpen, mapped_door_ahead_m
from tasks.inspection import TASK
from tests.executive.fakes import FakeRobot
from world_model import WorldModel
from world_model.geometry import Pose2D
from world_model.places import Door, SemanticMap

DOOR_2M = SemanticMap(doors=[Door("entrance", (1.5, -0.5), (1.5, 0.5))])
"""One mapped doorway 2 m ahead of a robot at (-0.5, 0) facing +x."""


def _skill(robot: FakeRobot, places: SemanticMap) -> WaitForDoorOpen:
    ctx = TaskContext("t", "2026")
    ctx.bind(robot, WorldModel.create(places), NullSink())
    skill = WaitForDoorOpen(ctx)
    skill.setup()
    return skill


def _ticks_until_done(robot: FakeRobot, skill: WaitForDoorOpen, n: int = 20) -> int:
    for i in range(n):
        skill.tick_once()
        if skill.status is not Status.RUNNING:
            return i
        robot.clock.advance(0.1)
    return n


def test_mapped_door_ahead_is_found_along_the_heading() -> None:
    assert mapped_door_ahead_m(DOOR_2M, Pose2D(-0.5, 0.0, 0.0)) == pytest.approx(2.0)
    assert mapped_door_ahead_m(DOOR_2M, Pose2D(-0.5, 0.0, 3.14159)) is None  # facing away
    assert mapped_door_ahead_m(DOOR_2M, Pose2D(-0.5, 2.0, 0.0)) is None  # beside it


def test_a_door_open_at_the_start_is_a_go_at_once_without_a_map() -> None:
    robot = FakeRobot()
    robot.signals.clearance_m = 4.0  # type: ignore[union-attr]
    skill = _skill(robot, SemanticMap())
    assert _ticks_until_done(robot, skill) == 0
    assert skill.status is Status.SUCCESS and skill.feedback_message == "door was already open"


def test_a_door_open_at_the_start_is_a_go_at_once_with_a_map() -> None:
    robot = FakeRobot()
    robot.base.set_pose(Pose2D(-0.5, 0.0, 0.0))  # type: ignore[union-attr]
    robot.signals.clearance_m = 4.0  # type: ignore[union-attr]
    skill = _skill(robot, DOOR_2M)
    assert _ticks_until_done(robot, skill) == 0
    assert skill.status is Status.SUCCESS


def test_a_closed_door_beyond_min_clearance_still_needs_the_jump() -> None:
    robot = FakeRobot()
    robot.base.set_pose(Pose2D(-0.5, 0.0, 0.0))  # type: ignore[union-attr]
    robot.signals.clearance_m = 1.75  # the closed door, 2 m from the centre, past 1.5 m
    skill = _skill(robot, DOOR_2M)
    assert _ticks_until_done(robot, skill, n=10) == 10
    assert skill.status is Status.RUNNING
    robot.signals.clearance_m = 3.5  # type: ignore[union-attr]  # opened
    assert _ticks_until_done(robot, skill) == 5  # held for stable_s = 0.5 s
    assert skill.status is Status.SUCCESS and skill.feedback_message == "door is open"


def test_a_closed_door_near_the_robot_opens_with_a_jump() -> None:
    robot = FakeRobot()
    robot.signals.clearance_m = 0.5  # type: ignore[union-attr]
    skill = _skill(robot, SemanticMap())
    assert _ticks_until_done(robot, skill, n=10) == 10
    robot.signals.clearance_m = 3.0  # type: ignore[union-attr]
    assert _ticks_until_done(robot, skill) == 5
    assert skill.status is Status.SUCCESS


def _entrance_open(scenario: Scenario) -> Scenario:
    data = scenario.model_dump(by_alias=True)
    for door in data["arena"]["doors"]:
        door["open"] = True
    data["people"] = []  # nobody opens it: it is open from the start
    return Scenario.model_validate(data)


def test_inspection_with_the_door_open_from_the_start_goes_at_once(tmp_path: Path) -> None:
    scenario = _entrance_open(load_scenario(resolve_scenario("apartment_inspection")))
    rules = TASK.default_rules
    options = AdapterOptions(
        task=TASK.name, rules=rules, score_sheet=TASK.score_sheet(rules), scenario=None,
        default_scenario=TASK.default_scenario, seed=1,
    )  # fmt: skip
    session = SimSession(scenario, options, config=TRIAL_CONFIG)
    result = Runner(
        TASK, session, rules=rules, seed=1, scenario="open", config=RunConfig(record_dir=tmp_path)
    ).run()
    trace = load_trace(tmp_path)
    # nobody says "continue" in this copy, so the trial cannot finish; the robot must enter
    assert [e.data["item"] for e in trace.events_of("score")][:1] == ["enter_arena"], result
    first_goal = trace.events_of("nav_goal")[0].t
    assert first_goal < 1.0, f"the robot waited {first_goal:.1f} s at an open door"
    assert result.outcome is not Outcome.SUCCESS or result.summary.score > 0
