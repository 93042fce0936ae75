"""Navigation skills: drive to a named place or a pose."""

from __future__ import annotations

from typing import ClassVar

from executive import events
from executive.port import ActionHandle, Capability, GoalStatus, Pose2D
from executive.skill import ExecutionResult, HandleSkill
from executive.task import TaskContext


class NavigateTo(HandleSkill):
    """Drive to ``target``: a name from the semantic map, or a pose [m, rad].

    The goal is resolved when the skill starts, so a place learned during the
    trial can be a target. Pre-emption cancels the navigation goal.
    """

    requires: ClassVar[tuple[Capability, ...]] = (Capability.BASE,)

    def __init__(
        self,
        ctx: TaskContext,
        target: str | Pose2D,
        *,
        name: str | None = None,
        timeout_s: float = 90.0,
        tolerance_m: float = 0.2,
        tolerance_rad: float = 0.35,
    ) -> None:
        label = target if isinstance(target, str) else f"({target.x_m:.1f}, {target.y_m:.1f})"
        super().__init__(name or f"Navigate to {label}", ctx, timeout_s)
        self.target = target
        self.tolerance_m = tolerance_m
        self.tolerance_rad = tolerance_rad
        self.goal: Pose2D | None = None

    def on_setup(self) -> None:
        if isinstance(self.target, str):
            self.ctx.world.places.pose_of(self.target)  # unknown names fail at setup, clearly

    def send(self) -> ActionHandle[None]:
        goal = (
            self.ctx.world.places.pose_of(self.target)
            if isinstance(self.target, str)
            else self.target
        )
        self.goal = goal
        self.ctx.emit(
            events.NAV_GOAL,
            {"x_m": goal.x_m, "y_m": goal.y_m, "theta_rad": goal.theta_rad, "kind": "navigate",
             "target": self.target if isinstance(self.target, str) else None},
        )  # fmt: skip
        return self.parts.base.navigate_to(goal, self.tolerance_m, self.tolerance_rad)

    def on_result(self, handle: ActionHandle[None]) -> ExecutionResult:
        self.ctx.emit(events.NAV_RESULT, {"status": handle.status.value, "message": handle.message})
        if handle.status is GoalStatus.SUCCEEDED:
            return ExecutionResult.success("arrived")
        return ExecutionResult.failure(f"navigation failed: {handle.message}")
