"""The simulated pan/tilt head: joint limits, a constant slew rate, one goal at a time."""

from __future__ import annotations

import math

from executive.port import ActionHandle
from sim_adapters.sim.nav.diff_drive import wrap_angle

HEAD_HEIGHT_M = 1.2
"""Height of the head's pan/tilt centre above the floor [m] (for ``look_at``)."""
REACHED_RAD = 1e-3
"""Both joints within this of the goal: reached [rad]."""


class HeadController:
    """Pan/tilt joints [rad] moving at ``speed_radps`` toward a goal within the limits."""

    def __init__(self, max_pan_rad: float, max_tilt_rad: float, speed_radps: float) -> None:
        self.max_pan_rad = max_pan_rad
        self.max_tilt_rad = max_tilt_rad
        self.speed_radps = speed_radps
        self.pan_rad = 0.0
        self.tilt_rad = 0.0
        self._goal: tuple[float, float] | None = None
        self._handle: ActionHandle[None] | None = None

    def check(self, pan_rad: float, tilt_rad: float) -> str | None:
        """Why the joint goal cannot be reached, or None if it is within the limits."""
        if not (math.isfinite(pan_rad) and math.isfinite(tilt_rad)):
            return f"pan/tilt must be finite, got ({pan_rad}, {tilt_rad})"
        if abs(pan_rad) > self.max_pan_rad + 1e-9:
            return f"pan {pan_rad:.2f} rad is beyond the limit of +-{self.max_pan_rad:.2f} rad"
        if abs(tilt_rad) > self.max_tilt_rad + 1e-9:
            return f"tilt {tilt_rad:.2f} rad is beyond the limit of +-{self.max_tilt_rad:.2f} rad"
        return None

    def move_to(
        self, pan_rad: float, tilt_rad: float, kind: str = "set_pan_tilt"
    ) -> ActionHandle[None]:
        """Start moving to the goal; a goal outside the limits fails at once."""
        handle: ActionHandle[None] = ActionHandle(kind, on_cancel=self._cancelled)
        problem = self.check(pan_rad, tilt_rad)
        if problem is not None:
            handle.fail(problem)
            return handle
        if self._handle is not None:
            self._handle.fail("preempted by a new head goal")
        self._goal = (pan_rad, tilt_rad)
        self._handle = handle
        return handle

    def _cancelled(self) -> None:
        self._goal = None
        self._handle = None

    def step(self, dt_s: float) -> None:
        """Slew toward the goal; succeed the goal's handle once reached."""
        goal = self._goal
        if goal is None:
            return
        limit = self.speed_radps * dt_s
        dp = goal[0] - self.pan_rad
        dt = goal[1] - self.tilt_rad
        self.pan_rad += max(-limit, min(limit, dp))
        self.tilt_rad += max(-limit, min(limit, dt))
        if (
            abs(goal[0] - self.pan_rad) <= REACHED_RAD
            and abs(goal[1] - self.tilt_rad) <= REACHED_RAD
        ):
            self.pan_rad, self.tilt_rad = goal
            handle, self._goal, self._handle = self._handle, None, None
            if handle is not None:
                handle.succeed()


def look_at_angles(
    robot_x_m: float, robot_y_m: float, robot_theta_rad: float, x_m: float, y_m: float, z_m: float
) -> tuple[float, float]:
    """Pan (left positive) and tilt (up positive) [rad] that point the head at a map point."""
    dx, dy = x_m - robot_x_m, y_m - robot_y_m
    pan = math.atan2(dy, dx) - robot_theta_rad
    pan = wrap_angle(pan)
    tilt = math.atan2(z_m - HEAD_HEIGHT_M, math.hypot(dx, dy))
    return pan, tilt
