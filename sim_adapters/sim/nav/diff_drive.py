"""Differential-drive kinematics with speed and acceleration limits."""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class DiffDriveLimits:
    """Speed [m/s, rad/s] and acceleration [m/s^2, rad/s^2] limits of the base."""

    max_linear_mps: float = 0.6
    max_angular_radps: float = 1.2
    max_linear_accel_mps2: float = 0.8
    max_angular_accel_radps2: float = 2.5

    def __post_init__(self) -> None:
        for name in (
            "max_linear_mps",
            "max_angular_radps",
            "max_linear_accel_mps2",
            "max_angular_accel_radps2",
        ):
            value = getattr(self, name)
            if not (value > 0.0 and math.isfinite(value)):
                raise ValueError(f"DiffDriveLimits.{name} must be positive and finite, got {value}")


@dataclass(frozen=True, slots=True)
class DiffDriveState:
    """Pose [m, rad] and current velocities [m/s, rad/s] of the base in the map frame."""

    x_m: float
    y_m: float
    theta_rad: float
    v_mps: float = 0.0
    w_radps: float = 0.0


def wrap_angle(theta_rad: float) -> float:
    """Wrap an angle to (-pi, pi] [rad]."""
    return math.pi - (math.pi - theta_rad) % (2.0 * math.pi)


def _approach(current: float, target: float, max_delta: float) -> float:
    if target > current + max_delta:
        return current + max_delta
    if target < current - max_delta:
        return current - max_delta
    return target


def step(
    state: DiffDriveState, cmd_v: float, cmd_w: float, dt_s: float, limits: DiffDriveLimits
) -> DiffDriveState:
    """Advance the base by ``dt_s`` toward the commanded velocities [m/s, rad/s].

    The command is clamped to the speed limits, the velocity change to the
    acceleration limits over ``dt_s``; the resulting (v, w) is held constant over
    the step and integrated exactly along the arc.
    """
    if not (dt_s > 0.0 and math.isfinite(dt_s)):
        raise ValueError(f"dt_s must be positive and finite, got {dt_s}")
    if not (math.isfinite(cmd_v) and math.isfinite(cmd_w)):
        raise ValueError(f"velocity command must be finite, got v={cmd_v}, w={cmd_w}")
    v_target = max(-limits.max_linear_mps, min(limits.max_linear_mps, cmd_v))
    w_target = max(-limits.max_angular_radps, min(limits.max_angular_radps, cmd_w))
    v = _approach(state.v_mps, v_target, limits.max_linear_accel_mps2 * dt_s)
    w = _approach(state.w_radps, w_target, limits.max_angular_accel_radps2 * dt_s)
    th0 = state.theta_rad
    dth = w * dt_s
    if abs(dth) < 1e-9:
        # Straight line (second-order term keeps it accurate for tiny turns).
        mid = th0 + 0.5 * dth
        x = state.x_m + v * dt_s * math.cos(mid)
        y = state.y_m + v * dt_s * math.sin(mid)
    else:
        radius = v / w
        th1 = th0 + dth
        x = state.x_m + radius * (math.sin(th1) - math.sin(th0))
        y = state.y_m - radius * (math.cos(th1) - math.cos(th0))
    return DiffDriveState(x, y, wrap_angle(th0 + dth), v, w)
