"""Door skills: wait for the referee to open the arena door (the start signal)."""

from __future__ import annotations

from typing import ClassVar

from executive.events import PERCEPTION
from executive.port import Capability
from executive.skill import ExecutionResult, SkillBehaviour
from executive.task import TaskContext


class WaitForDoorOpen(SkillBehaviour):
    """Succeed once the range straight ahead has been clear for ``stable_s``.

    The door counts as open when the clearance ahead exceeds both
    ``min_clearance_m`` and the closed-door reading at the start plus
    ``jump_m`` (so a robot parked far from the door still needs a jump).
    """

    requires: ClassVar[tuple[Capability, ...]] = (Capability.DOOR_SENSOR,)
    waits_for_people: ClassVar[bool] = True

    def __init__(
        self,
        ctx: TaskContext,
        *,
        min_clearance_m: float = 1.5,
        jump_m: float = 0.5,
        stable_s: float = 0.5,
        name: str = "Wait for the door to open",
        timeout_s: float = 60.0,
    ) -> None:
        super().__init__(name, ctx, timeout_s)
        self.min_clearance_m = min_clearance_m
        self.jump_m = jump_m
        self.stable_s = stable_s
        self._closed_m = 0.0
        self._clear_since: float | None = None

    def start(self) -> None:
        self._closed_m = self.ctx.robot.signals.door_clearance_m()  # type: ignore[union-attr]
        self._clear_since = None
        self.feedback(f"door ahead at {self._closed_m:.2f} m")

    def step(self) -> ExecutionResult | None:
        clearance = self.ctx.robot.signals.door_clearance_m()  # type: ignore[union-attr]
        now = self.ctx.now_s()
        if clearance >= max(self.min_clearance_m, self._closed_m + self.jump_m):
            if self._clear_since is None:
                self._clear_since = now
            elif now - self._clear_since >= self.stable_s:
                self.ctx.emit(
                    PERCEPTION, {"what": "door_open", "clearance_m": min(clearance, 99.0)}
                )
                return ExecutionResult.success("door is open")
        else:
            self._clear_since = None
        return None

    def timeout_reason(self) -> str:
        return f"the door did not open within {self.timeout_s:.0f} s"
