"""What a simulated person's body is: its fixed parameters, its state at one instant, and
the shapes the sensors are given (capsules, plane sections)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import StrEnum
from typing import TYPE_CHECKING

import numpy as np

from sim_adapters.sim.body.proportions import LEG_RADIUS_M, RGB, SHOULDER_WIDTH
from sim_adapters.sim.scenario.colours import COLOURS, HAIR_COLOURS, SKIN_COLOURS
from sim_adapters.sim.scenario.garments import laser_type

if TYPE_CHECKING:
    from sim_adapters.sim.scenario.schema import PersonSpec


class Posture(StrEnum):
    STANDING = "standing"
    SITTING = "sitting"
    LYING = "lying"


class ArmPose(StrEnum):
    DOWN = "down"
    RAISED_HAND = "raised_hand"
    WAVING = "waving"
    POINTING = "pointing"


class Aid(StrEnum):
    NONE = "none"
    CRUTCH = "crutch"
    WALKER = "walker"
    WHEELCHAIR = "wheelchair"


@dataclass(frozen=True, slots=True)
class BodyParams:
    """What stays fixed for one person (from the scenario)."""

    height_m: float
    shoulder_width_m: float
    leg_radius_m: float
    aid: Aid
    skin_rgb: RGB
    hair_rgb: RGB
    upper_rgb: RGB
    lower_rgb: RGB
    shoes_rgb: RGB
    glasses: bool
    lower_type: str = "trousers"
    """The lower garment's name (trousers, jeans, skirt, shorts...): how legs look to a laser."""
    sleeves: str = "long"
    """``long`` or ``short`` (forearms drawn in the skin colour)."""
    cut: str = "trousers"
    """``trousers``, ``shorts`` (shins in skin colour), ``skirt`` (a flared skirt to the knees
    over the thighs, shins in skin colour) or ``long_skirt`` (flared to the ankles)."""


@dataclass(frozen=True, slots=True)
class BodyState:
    """Where a body is and what it does at one instant."""

    x_m: float
    y_m: float
    theta_rad: float
    """Facing [rad]; lying: the direction from the pelvis to the head."""
    posture: Posture
    arm: ArmPose
    gait_phase_rad: float
    stride_m: float
    """Current fore-aft amplitude of each ankle about the pelvis [m] (0 standing still)."""
    sway_m: tuple[float, float]
    """Sway of the shoulders from upright, in the map frame [m]."""
    t_s: float
    gait_dir_rad: float = 0.0
    """Direction of stepping relative to the facing [rad] (0 forward, +-pi/2 side-steps)."""
    support_m: float | None = None
    """Height of the seat or lying surface [m]; None: a chair (sitting), the floor (lying)."""


@dataclass(frozen=True, slots=True)
class Body:
    id: str
    """Ground truth only: sensors must never output it."""
    params: BodyParams
    state: BodyState


@dataclass(frozen=True, slots=True)
class Capsule:
    """A body segment: all points within ``radius_m`` of the segment ``a_m``-``b_m``."""

    a_m: tuple[float, float, float]
    b_m: tuple[float, float, float]
    radius_m: float
    rgb: RGB
    part: str


@dataclass(frozen=True)
class LaserScene:
    """Everything of people a horizontal plane cuts: circles ``[x, y, r]`` and thin segments
    ``[x1, y1, x2, y2]`` [m], each with the id of the person it belongs to (ground truth);
    standing people's legs as closed outlines (``outlines``, edges of counter-clockwise
    polygons, seen from outside only) with their clothing's ``outline_reflectivity`` (0-1)."""

    circles: np.ndarray
    segments: np.ndarray
    circle_owner: tuple[str, ...]
    segment_owner: tuple[str, ...]
    outlines: np.ndarray = field(default_factory=lambda: np.zeros((0, 4)))
    outline_owner: tuple[str, ...] = ()
    outline_reflectivity: np.ndarray = field(default_factory=lambda: np.zeros(0))


def body_params(spec: PersonSpec) -> BodyParams:
    """A person's fixed body from their scenario entry (colour names -> sRGB)."""
    h = spec.height_m
    sw = spec.shoulder_width_m if spec.shoulder_width_m is not None else SHOULDER_WIDTH * h
    leg = spec.leg_radius_m if spec.leg_radius_m is not None else LEG_RADIUS_M
    skin = SKIN_COLOURS[spec.skin_colour]
    hair = skin if spec.hair_colour == "bald" else HAIR_COLOURS[spec.hair_colour]
    c = spec.clothing
    return BodyParams(
        height_m=h,
        shoulder_width_m=sw,
        leg_radius_m=leg,
        aid=Aid(spec.walking_aid),
        skin_rgb=skin,
        hair_rgb=hair,
        upper_rgb=COLOURS[c.upper.colour],
        lower_rgb=COLOURS[c.lower.colour],
        shoes_rgb=COLOURS[c.shoes_colour],
        glasses=spec.glasses,
        lower_type=laser_type(c.lower.type, c.lower.drawn_cut),
        sleeves=c.upper.sleeve_length,
        cut=c.lower.drawn_cut,
    )


def effective_posture(body: Body) -> Posture:
    """The posture the body is drawn in (a wheelchair user never stands)."""
    p = body.state.posture
    if body.params.aid is Aid.WHEELCHAIR and p is Posture.STANDING:
        return Posture.SITTING
    return p


def _to_map(state: BodyState, pts: np.ndarray) -> np.ndarray:
    """Body-frame points ``(..., 3)`` to the map frame."""
    c, s = math.cos(state.theta_rad), math.sin(state.theta_rad)
    out = np.empty_like(pts)
    out[..., 0] = state.x_m + c * pts[..., 0] - s * pts[..., 1]
    out[..., 1] = state.y_m + s * pts[..., 0] + c * pts[..., 1]
    out[..., 2] = pts[..., 2]
    return out
