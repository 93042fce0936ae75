"""Nothing scenario-only reaches the robot: every string the robot side received or produced in
whole trials is searched for the scenario's person ids and names (except where a person said
them aloud), its name, and door states."""

from __future__ import annotations

import json
import re
from typing import Any

import pytest
from sim_world_helpers import person, scenario

from athome.testing import derive, load, run_trial
from executive import events as ev
from executive.port import ActionHandle
from sim_adapters.sim.robot import SimRobot
from sim_adapters.sim.speech_room import SpeechRoom
from sim_adapters.sim.world import SimWorld
from world_model.geometry import Pose2D

SIM_KINDS = {ev.TRUTH, ev.SCORE, ev.COLLISION, ev.DOOR, "person_arrived", "person_left",
             "doorbell", "knock"}  # fmt: skip
"""Events the simulator and referee write to the trace (ground truth, not robot side)."""


def _blocker(base: Any) -> Any:
    """The Inspection arena with a stranger standing between the entrance and the inspection
    point, so the base reports a blocked path."""
    stranger = {
        "id": "stranger_zed", "name": "Zelda", "role": "passive", "height_m": 1.7,
        "age_range": [30, 40], "hair_colour": "black", "start": [1.55, 0.9, 0.0],
        "clothing": {"upper": {"colour": "red", "type": "t-shirt"},
                     "lower": {"colour": "blue", "type": "jeans"}, "shoes_colour": "white"},
        "script": [{"do": "wait", "duration_s": 12.0}, {"do": "go_to", "target": [0.5, 2.5]}],
    }  # fmt: skip
    people = [p.model_dump(by_alias=True, exclude_none=True) for p in base.people]
    return derive(base, {"people": [*people, stranger]}, name="inspection_blocked_corridor")


def _strings(monkeypatch: pytest.MonkeyPatch, scenario: Any, seed: int) -> tuple[list, list]:
    """(every string the robot side got or wrote, every sentence a person said)."""
    got: list[str] = []
    spoken: list[str] = []
    feedback, succeed, fail = ActionHandle.feedback, ActionHandle.succeed, ActionHandle.fail

    def on_feedback(self: ActionHandle[Any], message: str) -> None:
        got.append(message)
        feedback(self, message)

    def on_succeed(self: ActionHandle[Any], result: Any = None, message: str = "") -> None:
        got.append(message)
        got.append(repr(result))
        succeed(self, result, message)

    def on_fail(self: ActionHandle[Any], reason: str) -> None:
        got.append(reason)
        fail(self, reason)

    person_say = SpeechRoom.person_say

    def on_person_say(self: SpeechRoom, pid: str, text: str, start_s: float | None = None) -> float:
        spoken.append(text)
        return person_say(self, pid, text, start_s)

    monkeypatch.setattr(ActionHandle, "feedback", on_feedback)
    monkeypatch.setattr(ActionHandle, "succeed", on_succeed)
    monkeypatch.setattr(ActionHandle, "fail", on_fail)
    monkeypatch.setattr(SpeechRoom, "person_say", on_person_say)
    trial = run_trial("inspection", scenario, seed=seed, time_limit_s=90.0)
    for e in trial.trace.events:
        if e.kind not in SIM_KINDS:
            got.append(json.dumps(e.data))
    for s in trial.trace.statuses:
        got.append(json.dumps(s, default=str))
    monkeypatch.undo()
    return got, spoken


@pytest.mark.parametrize(
    ("name", "seed"),
    [("apartment_inspection", 1), ("apartment_inspection_door_closed", 2), ("blocked", 3)],
)
def test_no_scenario_only_string_reaches_the_robot(
    monkeypatch: pytest.MonkeyPatch, name: str, seed: int
) -> None:
    base = load("apartment_inspection")
    scenario = _blocker(base) if name == "blocked" else load(name)
    got, spoken = _strings(monkeypatch, scenario, seed)
    assert len(got) > 50, "the trial gave the robot messages to check"
    said_aloud = " ".join(spoken).lower()
    secrets = {scenario.name}
    for p in scenario.people:  # a person called by their role ("referee") is no secret
        secrets |= {s for s in (p.id, p.name) if s.lower() != str(p.role).lower()}
    doors = [d.name for d in scenario.arena.doors]
    door_state = re.compile(
        r"\b(" + "|".join(map(re.escape, doors)) + r")\b.{0,20}\b(open|closed)\b"
        r"|\b(open|closed)\b.{0,20}\b(" + "|".join(map(re.escape, doors)) + r")\b"
    )
    leaks = []
    for text in got:
        low = text.lower()
        for s in secrets:
            if re.search(rf"\b{re.escape(s.lower())}\b", low) and s.lower() not in said_aloud:
                leaks.append((s, text[:160]))
        if "closed doors" in low or door_state.search(low):
            leaks.append(("door state", text[:160]))
    assert not leaks, leaks


def test_the_base_says_what_blocks_it_without_naming_anyone() -> None:
    sc = scenario({"people": [person("guest_alice", "Alice", [2.6, 1.75, 0.0], [])]})
    world = SimWorld(sc, seed=4)
    robot = SimRobot(world)
    assert robot.base is not None
    handle = robot.base.navigate_to(Pose2D(4.0, 2.6, 0.0))
    messages = {handle.message}
    while not handle.status.done and world.t_s < 40.0:
        world.step()
        messages.add(handle.message)
    assert "waiting: path blocked by an obstacle" in messages, messages
    assert not any("alice" in m.lower() for m in messages), messages
