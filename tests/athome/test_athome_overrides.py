"""Scenario overrides that change what people do: a guest who never answers, who never
speaks; checked with a small task that asks a question (built on the public API)."""

from __future__ import annotations

import pytest

from athome import Say, ScoreSheet, TaskContext, TaskDefinition, WaitForCommand, sequence
from athome.testing import Scenario, derive, heard, load, never_answers, never_speaks


def _build(ctx: TaskContext):  # type: ignore[no-untyped-def]
    return sequence(
        "Ask the guest",
        Say(ctx, "What is your name?", name="Ask the name"),
        WaitForCommand(ctx, ["angel"], name="Listen for the name", timeout_s=8.0),
    )


ASK = TaskDefinition(
    name="ask_name",
    title="Ask the guest's name",
    rules=("2026",),
    default_scenario="apartment",
    build_tree=_build,
    score_sheet=lambda rules: ScoreSheet(task="ask_name", rules=rules, time_limit_s=30, items=()),
)


@pytest.fixture(scope="module")
def guest_in_front() -> Scenario:
    """Angel (guest_1) stands in the hallway in front of the robot from the start; a perfect
    recogniser; nobody else."""
    base = load("apartment")
    angel = next(p for p in base.people if p.id == "guest_1")
    person = angel.model_dump(mode="json", by_alias=True, warnings=False)
    person.update(start=[1.55, 0.5, 1.570796], script=[])
    return derive(base, {"speech": {"error_rate": 0.0}, "people": [person]}, name="ask")


def test_a_guest_answers_by_default(athome_trial, guest_in_front: Scenario) -> None:  # type: ignore[no-untyped-def]
    trial = athome_trial(ASK, guest_in_front)
    trial.assert_succeeded()
    trial.assert_in_order(heard("my name is angel"))
    assert "must be installed under the athome.tasks entry points" in trial.rerun_command


def test_a_guest_who_never_answers(athome_trial, guest_in_front: Scenario) -> None:  # type: ignore[no-untyped-def]
    shy = never_answers(guest_in_front, "guest_1")
    assert not shy.person("guest_1").answers_questions
    trial = athome_trial(ASK, shy)
    trial.assert_outcome("FAILURE")
    assert "timed out after 8 s" in trial.reason
    assert not trial.heard


def test_never_speaks_also_answers_nothing(athome_trial, guest_in_front: Scenario) -> None:  # type: ignore[no-untyped-def]
    trial = athome_trial(ASK, never_speaks(guest_in_front, "guest_1"))
    trial.assert_outcome("FAILURE")
    assert not trial.heard
