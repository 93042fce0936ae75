"""Typed access to required robot parts (executive.port.Parts, SkillBehaviour.parts)."""

from __future__ import annotations

import pytest

from executive.port import CapabilityMissing, Parts
from tests.executive.fakes import FakeRobot, Idle, bound_ctx


def test_parts_returns_the_part_itself() -> None:
    robot = FakeRobot()
    parts = Parts(robot)
    assert parts.base is robot.base
    assert parts.speech_out is robot.speech_out and parts.signals is robot.signals


@pytest.mark.parametrize(
    ("attr", "named"),
    [
        ("head", "head"),
        ("laser", "laser"),
        ("camera", "camera"),
        ("gestures", "pointing"),
        ("signals", "door_sensor or start_button"),
        ("base", "base"),
    ],
)
def test_a_missing_part_names_its_capability(attr: str, named: str) -> None:
    robot = FakeRobot(parts=("speech_out",))
    with pytest.raises(CapabilityMissing, match=f"robot 'fakebot' lacks: {named}$"):
        getattr(Parts(robot), attr)


def test_a_skill_reaches_its_parts_typed() -> None:
    robot = FakeRobot()
    skill = Idle(bound_ctx(robot))
    assert skill.parts.base is robot.base
    assert skill.parts.speech_in is robot.speech_in


def test_skills_and_tasks_need_no_union_attr_ignores() -> None:
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    found = [
        f"{path.relative_to(root)}:{i}"
        for package in ("skills", "tasks", "athome", "examples")
        for path in sorted((root / package).rglob("*.py"))
        for i, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1)
        if "type: ignore[union-attr]" in line
    ]
    assert not found, f"use self.parts / Parts(robot) instead: {', '.join(found)}"
