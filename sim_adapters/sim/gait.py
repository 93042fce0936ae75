"""How bodies move over time: gait phase and stride from the distance walked, standing sway.

The gait phase advances with the distance walked, ``pi`` per step, so cadence follows speed:
a step is :data:`~sim_adapters.sim.body.STEP_LENGTH` x height at normal speed
(:data:`~sim_adapters.sim.body.NORMAL_SPEED_MPS`), shorter when slower (``~sqrt(speed)``) and
shorter with crutches or a walker. The stride amplitude (half a step) follows the speed with a
short lag; when the person stops, the phase runs on to the next mid-stance so the feet come
together instead of freezing apart. Sway is a sum of two slow sines per axis with phases drawn
once per person from the world's seeded body stream.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sim_adapters.sim.body import NORMAL_SPEED_MPS, STEP_LENGTH, Aid, Posture
from sim_adapters.sim.nav.diff_drive import wrap_angle

STRIDE_TAU_S = 0.25
"""Time constant of the stride amplitude following the walking speed [s]."""
TELEPORT_MPS = 4.0
"""A displacement faster than this is a jump (arriving, sitting down), not walking [m/s]."""
MOVING_MPS = 0.03
"""Below this speed a person is standing still [m/s]."""
SETTLE_RADPS = 2.0 * math.pi
"""How fast the phase runs on to mid-stance after stopping [rad/s]."""
AID_STEP_SCALE = {Aid.NONE: 1.0, Aid.CRUTCH: 0.6, Aid.WALKER: 0.6, Aid.WHEELCHAIR: 0.0}
SWAY_PERIODS_S = (7.3, 3.1)
"""Periods of the two sway components [s]."""
SWAY_AMPLITUDES_M = (0.012, 0.006)
"""Amplitudes of the two sway components at the shoulders, per axis [m]."""
SITTING_SWAY = 0.4
"""Sway of a seated person relative to a standing one."""


def step_length_m(speed_mps: float, height_m: float, aid: Aid) -> float:
    """Length of one step [m] at ``speed_mps``."""
    if speed_mps <= 0.0:
        return 0.0
    scale = AID_STEP_SCALE[aid]
    return STEP_LENGTH * height_m * scale * min(1.0, math.sqrt(speed_mps / NORMAL_SPEED_MPS))


@dataclass(slots=True)
class Gait:
    """One person's gait state; :func:`advance` updates it once per physics step."""

    phase_rad: float = 0.0
    stride_m: float = 0.0
    dir_rad: float = 0.0
    """Stepping direction relative to the facing [rad]."""
    x_m: float = math.nan
    y_m: float = math.nan
    """Where the person was at the last update."""


def advance(
    g: Gait, x_m: float, y_m: float, theta_rad: float, dt_s: float, height_m: float, aid: Aid
) -> None:
    """Update the gait from the person's new position after a step of ``dt_s``."""
    dx, dy = x_m - g.x_m, y_m - g.y_m
    g.x_m, g.y_m = x_m, y_m
    d = math.hypot(dx, dy)
    if not d <= TELEPORT_MPS * dt_s:  # also nan: the first update
        d = 0.0
        g.stride_m = 0.0
    speed = d / dt_s
    target = 0.0
    if speed >= MOVING_MPS:
        step = step_length_m(speed, height_m, aid)
        if step > 0.0:
            g.phase_rad = (g.phase_rad + math.pi * d / step) % (2.0 * math.pi)
            g.dir_rad = wrap_angle(math.atan2(dy, dx) - theta_rad)
            target = 0.5 * step
    elif g.stride_m > 0.0:
        # Run on to the next mid-stance (phase a multiple of pi).
        nxt = math.ceil(g.phase_rad / math.pi - 1e-9) * math.pi
        g.phase_rad = min(nxt, g.phase_rad + SETTLE_RADPS * dt_s) % (2.0 * math.pi)
    g.stride_m += (target - g.stride_m) * (1.0 - math.exp(-dt_s / STRIDE_TAU_S))
    if target == 0.0 and g.stride_m < 1e-3:
        g.stride_m = 0.0


def sway_phases(rng: np.random.Generator) -> tuple[float, float, float, float]:
    """Random phases [rad] of one person's sway (x slow, x fast, y slow, y fast)."""
    p = rng.uniform(0.0, 2.0 * math.pi, size=4)
    return (float(p[0]), float(p[1]), float(p[2]), float(p[3]))


def sway_m(
    t_s: float,
    phases: tuple[float, float, float, float],
    posture: Posture,
    stride_m: float,
    height_m: float,
) -> tuple[float, float]:
    """Shoulder sway in the map frame [m] at ``t_s``; fades out while walking, none lying."""
    if posture is Posture.LYING:
        return (0.0, 0.0)
    full = 0.5 * STEP_LENGTH * height_m
    k = max(0.0, 1.0 - stride_m / full) if full > 0 else 1.0
    if posture is Posture.SITTING:
        k *= SITTING_SWAY
    if k == 0.0:
        return (0.0, 0.0)
    (p1, p2), (a1, a2) = SWAY_PERIODS_S, SWAY_AMPLITUDES_M
    w1, w2 = 2.0 * math.pi / p1, 2.0 * math.pi / p2
    sx = a1 * math.sin(w1 * t_s + phases[0]) + a2 * math.sin(w2 * t_s + phases[1])
    sy = a1 * math.sin(w1 * t_s + phases[2]) + a2 * math.sin(w2 * t_s + phases[3])
    return (k * sx, k * sy)
