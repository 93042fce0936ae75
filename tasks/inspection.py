"""Robot Inspection: the RoboCup@Home procedure every robot passes before competing.

The robot waits behind the closed arena door; when the referee opens it, it
drives to the inspection point, introduces itself, waits until the referee
tells it to continue, and leaves through the exit. Scored with athome's own
small sheet (``tasks/scoresheets/inspection.yaml``): entered, stopped at the
inspection point, left; 5 minutes.
"""

from __future__ import annotations

from pathlib import Path

import py_trees
from pydantic import Field

from executive.idioms import retry, sequence
from executive.params import TaskParams
from executive.scoring import sheet_loader
from executive.task import TaskContext, TaskDefinition
from skills.door import WaitForDoorOpen
from skills.navigate import NavigateTo
from skills.speech import Say, WaitForCommand

SHEET = Path(__file__).with_name("scoresheets") / "inspection.yaml"
RULES = ("2019", "2023", "2024", "2025", "2026")


class InspectionParams(TaskParams):
    """What the team tells the robot: its name (``--param robot_name=...``)."""

    robot_name: str = Field(default="Athome", min_length=1)


def introduction(robot_name: str) -> str:
    return f"Hello, my name is {robot_name}. I am a service robot and I am ready for inspection."


GO_WORDS = ("continue", "leave", "exit", "go ahead", "you may go", "passed")
PROMPT = "Please tell me when I may continue."


def build_tree(ctx: TaskContext) -> py_trees.behaviour.Behaviour:
    """The Robot Inspection tree."""
    params = ctx.params_of(InspectionParams)
    return sequence(
        "Robot Inspection",
        WaitForDoorOpen(ctx, name="Wait for the door to open"),
        retry(NavigateTo(ctx, "inspection_point", name="Enter to the inspection point"), 2),
        Say(ctx, introduction(params.robot_name), name="Introduce myself"),
        WaitForCommand(
            ctx, GO_WORDS, prompt=PROMPT, name="Wait for the referee to let me go", timeout_s=120.0
        ),
        Say(ctx, "Thank you. I am leaving the arena now.", name="Announce leaving"),
        retry(NavigateTo(ctx, "exit", name="Leave through the exit"), 2),
    )


score_sheet = sheet_loader(SHEET, RULES)
"""The inspection sheet is the same in every rulebook year."""


TASK = TaskDefinition(
    name="inspection",
    title="Robot Inspection",
    rules=RULES,
    default_scenario="apartment_inspection",
    build_tree=build_tree,
    score_sheet=score_sheet,
    params=InspectionParams,
)
