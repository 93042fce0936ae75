"""The ``greet_visitor`` task: wait where told, welcome whoever says hello, tell the time.

Written only against athome's public API (``from athome import ...``). The robot has no
doorbell sensor, so it listens for the visitor's greeting at the door.
"""

from __future__ import annotations

import datetime as dt
from pathlib import Path
from typing import ClassVar

import py_trees
from pydantic import Field

from athome import (
    ActionHandle,
    Capability,
    HandleSkill,
    NavigateTo,
    Say,
    TaskContext,
    TaskDefinition,
    TaskParams,
    WaitForCommand,
    events,
    sequence,
    sheet_loader,
    speaking_time_s,
)

HERE = Path(__file__).parent
RULES = ("2026",)
GREETINGS = ("hello", "hi", "anybody home", "good evening")


class GreeterParams(TaskParams):
    """What the team tells the robot before the trial (scenario ``trial.params``, ``--param``)."""

    robot_name: str = Field(default="Athome", min_length=1)
    wait_at: str = "hallway"
    """Named place where the robot waits for visitors."""
    clock_at_start: dt.time = dt.time(18, 0)
    """The time of day when the robot's clock reads 0 s."""
    patience_s: float = Field(default=60.0, gt=0)
    """How long to wait for a visitor [s]."""


def time_of_day(clock_at_start: dt.time, clock_s: float) -> dt.time:
    """The time of day ``clock_s`` seconds after ``clock_at_start`` (wrapping at midnight)."""
    start = dt.datetime.combine(dt.date(2000, 1, 1), clock_at_start)
    return (start + dt.timedelta(seconds=clock_s)).time()


class TellTheTime(HandleSkill):
    """Say the time of day, read from the robot's clock when the skill starts."""

    requires: ClassVar[tuple[Capability, ...]] = (Capability.SPEECH_OUT,)

    def __init__(self, ctx: TaskContext, clock_at_start: dt.time) -> None:
        super().__init__("Tell the time", ctx, timeout_s=2 * speaking_time_s("The time is 00:00."))
        self.clock_at_start = clock_at_start

    def send(self) -> ActionHandle[None]:
        now = time_of_day(self.clock_at_start, self.ctx.now_s())
        text = f"The time is {now:%H:%M}."
        self.ctx.emit(events.SAID, {"text": text})
        return self.parts.speech_out.say(text)


def build_tree(ctx: TaskContext) -> py_trees.behaviour.Behaviour:
    p = ctx.params_of(GreeterParams)
    return sequence(
        "Greet the visitor",
        NavigateTo(ctx, p.wait_at, name="Go to the door"),
        WaitForCommand(
            ctx,
            GREETINGS,
            prompt="Hello? Is someone at the door?",
            name="Wait for a visitor",
            timeout_s=p.patience_s,
        ),  # fmt: skip
        Say(ctx, f"Hello, welcome! My name is {p.robot_name}.", name="Welcome the visitor"),
        TellTheTime(ctx, p.clock_at_start),
    )


TASK = TaskDefinition(
    name="greet_visitor",
    title="Greet the visitor and tell them the time",
    rules=RULES,
    default_scenario=str(HERE / "doorbell.yaml"),
    build_tree=build_tree,
    score_sheet=sheet_loader(HERE / "greet_visitor.yaml", RULES),
    params=GreeterParams,
)
