"""Social-force walking (Helbing & Molnar 1995; circular form of Helbing, Farkas & Vicsek 2000).

A walker's acceleration [m/s^2] is the sum of

- a driving term ``(v0 * e - v) / tau`` toward its next waypoint (desired speed ``v0``,
  direction ``e``, relaxation time ``tau`` ~0.5 s);
- for every other agent ``j`` (people standing or walking, the robot) an exponential
  repulsion ``A * exp((r_ij - b_ij) / B) * w(phi) * (g_ij + k t_ij)``: ``r_ij`` the sum of the
  radii; ``b_ij`` the semi-minor axis of Helbing & Molnar's ellipse through the walker with
  foci at ``j`` and at ``j``'s relative step ``(v_j - v_i) dt`` ahead (Johansson et al. 2007's
  elliptical specification II: it equals the centre distance ``d_ij`` when nobody moves and
  shrinks for agents that close in), ``g_ij`` its gradient direction; ``w`` the anisotropy
  (agents behind count ``lambda`` as much as agents ahead) and ``t_ij`` a sideways share
  toward the walker's right for agents ahead, so that two people meeting head on both step
  to their right and pass (a pure radial force leaves a head-on pair stuck);
- a wall term ``A_w * exp((r - d_w) / B_w)`` along the gradient of the arena's distance field.

The velocity is integrated explicitly and capped at ``max_speed_factor * v0``.

Why not the ``pysocialforce`` package: it pulls in numba and its own TOML config system, steps
all agents as one group with its own wall representation (point obstacles), and has no notion
of our planned paths, seats or the robot. Our people are a handful of scripted agents that
follow grid-planned paths and only need the interaction terms when someone is near, so a few
plain functions on floats are simpler, faster per step and deterministic by construction.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class SocialForceParams:
    """Model constants (accelerations per unit mass)."""

    relaxation_s: float = 0.5
    """``tau``: how fast a walker returns to its desired velocity [s]."""
    agent_a_mps2: float = 3.0
    """``A``: repulsion between agents at contact [m/s^2]."""
    agent_b_m: float = 0.3
    """``B``: range of the agent repulsion [m]."""
    step_s: float = 0.5
    """Look-ahead of the elliptical specification: the relative step ``(v_j - v_i) * dt`` [s]."""
    anisotropy: float = 0.35
    """``lambda``: weight of an agent straight behind (1 = isotropic)."""
    keep_right: float = 0.8
    """Sideways share of the repulsion from an agent straight ahead (passing on the right)."""
    wall_a_mps2: float = 3.0
    wall_b_m: float = 0.08
    max_speed_factor: float = 1.3
    range_m: float = 3.0
    """Agents farther than this [m] exert no force."""

    def __post_init__(self) -> None:
        for name in ("relaxation_s", "agent_b_m", "wall_b_m", "range_m", "max_speed_factor"):
            if not getattr(self, name) > 0:
                raise ValueError(f"SocialForceParams.{name} must be positive")


@dataclass(frozen=True, slots=True)
class Agent:
    """Another agent as a walker sees it: position [m], velocity [m/s], radius [m]."""

    x_m: float
    y_m: float
    vx_mps: float
    vy_mps: float
    radius_m: float
    person: bool = True
    """False for the robot."""


def agent_force(
    x_m: float,
    y_m: float,
    vx_mps: float,
    vy_mps: float,
    ex: float,
    ey: float,
    radius_m: float,
    others: Sequence[Agent],
    params: SocialForceParams,
) -> tuple[float, float]:
    """Repulsion [m/s^2] on a walker at (x, y) moving at (vx, vy) with desired direction
    (ex, ey) from ``others``."""
    fx = fy = 0.0
    a, b, lam, k_right = params.agent_a_mps2, params.agent_b_m, params.anisotropy, params.keep_right
    dt = params.step_s
    rx, ry = ey, -ex  # the walker's right
    for o in others:
        dx, dy = x_m - o.x_m, y_m - o.y_m
        d = math.hypot(dx, dy)
        if d > params.range_m:
            continue
        if d < 1e-9:
            dx, dy, d = -rx * 1e-6, -ry * 1e-6, 1e-6  # exactly on top: step left
        # Elliptical specification: the distance shrinks by the relative step y = (v_j - v_i) dt.
        yx, yy = (o.vx_mps - vx_mps) * dt, (o.vy_mps - vy_mps) * dt
        ux, uy = dx - yx, dy - yy
        du = math.hypot(ux, uy)
        ys = math.hypot(yx, yy)
        bb = 0.5 * math.sqrt(max(0.0, (d + du) ** 2 - ys * ys))
        if du > 1e-9 and bb > 1e-9:
            gx, gy = 0.5 * (dx / d + ux / du), 0.5 * (dy / d + uy / du)
            scale = (d + du) / (2.0 * bb)
        else:
            gx, gy, scale, bb = dx / d, dy / d, 1.0, d
        mag = a * math.exp((radius_m + o.radius_m - bb) / b) * scale
        nx, ny = dx / d, dy / d
        cos_phi = -(nx * ex + ny * ey)  # 1: the other is straight ahead
        w = lam + (1.0 - lam) * 0.5 * (1.0 + cos_phi)
        tx, ty = -ny, nx
        if tx * rx + ty * ry < 0.0:
            tx, ty = -tx, -ty
        side = k_right * max(0.0, cos_phi)
        fx += mag * w * (gx + side * tx)
        fy += mag * w * (gy + side * ty)
    return fx, fy


def wall_force(
    clearance_m: float, away_x: float, away_y: float, radius_m: float, params: SocialForceParams
) -> tuple[float, float]:
    """Repulsion [m/s^2] from the nearest wall or furniture ``clearance_m`` away, along the
    unit vector ``(away_x, away_y)`` pointing away from it."""
    mag = params.wall_a_mps2 * math.exp((radius_m - clearance_m) / params.wall_b_m)
    return mag * away_x, mag * away_y


def step_velocity(
    vx: float,
    vy: float,
    desired_vx: float,
    desired_vy: float,
    fx: float,
    fy: float,
    dt_s: float,
    max_speed_mps: float,
    params: SocialForceParams,
) -> tuple[float, float]:
    """The velocity after ``dt_s`` of driving term plus ``(fx, fy)``, capped at the max speed."""
    tau = params.relaxation_s
    vx += dt_s * ((desired_vx - vx) / tau + fx)
    vy += dt_s * ((desired_vy - vy) / tau + fy)
    speed = math.hypot(vx, vy)
    if speed > max_speed_mps:
        f = max_speed_mps / speed
        vx, vy = vx * f, vy * f
    return vx, vy
