"""Helpers for the body-model tests: bodies built directly, without a world."""

from __future__ import annotations

from dataclasses import replace

from sim_adapters.sim.body import Aid, ArmPose, Body, BodyParams, BodyState, Posture


def params(height_m: float = 1.75, aid: Aid = Aid.NONE, leg_radius_m: float = 0.06) -> BodyParams:
    return BodyParams(
        height_m=height_m,
        shoulder_width_m=0.25 * height_m,
        leg_radius_m=leg_radius_m,
        aid=aid,
        skin_rgb=(216, 163, 124),
        hair_rgb=(25, 20, 20),
        upper_rgb=(255, 0, 0),
        lower_rgb=(0, 0, 255),
        shoes_rgb=(255, 255, 255),
        glasses=False,
    )


STILL = BodyState(
    x_m=0.0,
    y_m=0.0,
    theta_rad=0.0,
    posture=Posture.STANDING,
    arm=ArmPose.DOWN,
    gait_phase_rad=0.0,
    stride_m=0.0,
    sway_m=(0.0, 0.0),
    t_s=0.0,
)


def body(pid: str = "p", p: BodyParams | None = None, **state: object) -> Body:
    """A body with :data:`STILL`'s state, fields overridden by ``state``."""
    return Body(pid, p if p is not None else params(), replace(STILL, **state))  # type: ignore[arg-type]
