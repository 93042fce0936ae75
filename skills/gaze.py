"""Gaze skills: look at a point."""

from __future__ import annotations

from typing import ClassVar

from executive import events
from executive.port import ActionHandle, Capability, Point3D
from executive.skill import HandleSkill
from executive.task import TaskContext


class LookAt(HandleSkill):
    """Turn the head to look at a point in the map frame [m]."""

    requires: ClassVar[tuple[Capability, ...]] = (Capability.HEAD,)

    def __init__(
        self, ctx: TaskContext, target: Point3D, *, name: str | None = None, timeout_s: float = 5.0
    ) -> None:
        super().__init__(name or "Look at point", ctx, timeout_s)
        self.target = target

    def send(self) -> ActionHandle[None]:
        t = self.target
        self.ctx.emit(events.LOOK_AT, {"x_m": t.x_m, "y_m": t.y_m, "z_m": t.z_m})
        return self.ctx.robot.head.look_at(t)  # type: ignore[union-attr]
