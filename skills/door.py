"""Door skills: wait for the referee to open the arena door (the start signal)."""

from __future__ import annotations

import math
from typing import ClassVar

from executive.events import PERCEPTION
from executive.port import Capability
from executive.skill import ExecutionResult, SkillBehaviour
from executive.task import TaskContext
from world_model.geometry import Pose2D
from world_model.places import SemanticMap


def mapped_door_ahead_m(places: SemanticMap, pose: Pose2D) -> float | None:
    """Distance [m] from ``pose`` along its heading to the nearest mapped doorway the
    heading passes through, or None if it points at none (prior map only)."""
    ux, uy = math.cos(pose.theta_rad), math.sin(pose.theta_rad)
    best: float | None = None
    for door in places.doors.values():
        (ax, ay), (bx, by) = door.a_m, door.b_m
        dx, dy = bx - ax, by - ay
        denom = ux * dy - uy * dx
        if abs(denom) < 1e-12:
            continue  # heading parallel to the doorway
        rx, ry = ax - pose.x_m, ay - pose.y_m
        t = (rx * dy - ry * dx) / denom  # along the heading [m]
        s = (rx * uy - ry * ux) / denom  # along the doorway [0..1]
        if t > 0.0 and 0.0 <= s <= 1.0 and (best is None or t < best):
            best = t
    return best


class WaitForDoorOpen(SkillBehaviour):
    """Succeed once the range straight ahead shows the door open.

    The door counts as open when the clearance ahead exceeds ``min_clearance_m`` and reaches
    ``jump_m`` beyond the door: beyond the doorway the robot faces in its prior map when it
    knows its pose and faces a mapped door, else beyond the first reading (so a robot parked
    far from a closed door still needs a jump). A reading that has to hold for ``stable_s``
    once the door opens; a door already open when the skill starts is a go at once (the first
    reading is past the mapped doorway, or, with no mapped door ahead, past
    ``min_clearance_m``).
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
        self._open_m = min_clearance_m
        self._open_at_start = False
        self._clear_since: float | None = None

    def _door_ahead_m(self) -> float | None:
        robot = self.ctx.robot
        if Capability.BASE not in robot.capabilities or robot.base is None:
            return None
        return mapped_door_ahead_m(self.ctx.world.places, robot.base.pose())

    def start(self) -> None:
        first = self.parts.signals.door_clearance_m()
        door_m = self._door_ahead_m()
        if door_m is not None:
            self._open_m = max(self.min_clearance_m, door_m + self.jump_m)
        elif first >= self.min_clearance_m:
            self._open_m = self.min_clearance_m
        else:
            self._open_m = max(self.min_clearance_m, first + self.jump_m)
        self._open_at_start = first >= self._open_m
        self._clear_since = None
        self.feedback(f"door ahead at {first:.2f} m; open beyond {self._open_m:.2f} m")

    def step(self) -> ExecutionResult | None:
        clearance = self.parts.signals.door_clearance_m()
        now = self.ctx.now_s()
        if clearance < self._open_m:
            self._clear_since = None
            self._open_at_start = False
            return None
        if self._clear_since is None:
            self._clear_since = now
        if self._open_at_start or now - self._clear_since >= self.stable_s:
            self.ctx.emit(PERCEPTION, {"what": "door_open", "clearance_m": min(clearance, 99.0)})
            return ExecutionResult.success(
                "door was already open" if self._open_at_start else "door is open"
            )
        return None

    def timeout_reason(self) -> str:
        return f"the door did not open within {self.timeout_s:.0f} s"
