"""Small simulated scenes for perception: a lit room, still bodies and camera frames.

Used by ``athome calibrate-distance`` (seed 000's limb table) and by the perception
benchmarks, which generate their datasets from a seed with these. Bodies are placed directly
(no scripts, no walking), so a frame shows exactly the posture, arm pose and heading asked for.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from executive.port import CameraFrame
from sim_adapters.sim.body import Aid, ArmPose, Body, BodyParams, BodyState, Posture
from sim_adapters.sim.scenario.colours import COLOURS, HAIR_COLOURS, SKIN_COLOURS
from sim_adapters.sim.scenario.garments import CUT_WORDS
from sim_adapters.sim.scenario.schema import Scenario
from sim_adapters.sim.sensors.camera import CameraSensor, camera_view
from sim_adapters.sim.world import SimWorld


def room_scenario(
    width_m: float,
    depth_m: float,
    *,
    brightness: float = 1.0,
    colour_temperature_k: float = 5500.0,
    camera: dict[str, Any] | None = None,
    displays: Sequence[dict[str, Any]] = (),
    furniture: Sequence[dict[str, Any]] = (),
) -> Scenario:
    """An empty rectangular room ``[0, width] x [0, depth]`` with one light and the robot."""
    w, d = width_m, depth_m
    corners = [[0, 0], [w, 0], [w, d], [0, d]]
    data = {
        "name": "perception_room",
        "arena": {
            "walls": [{"from": corners[i], "to": corners[(i + 1) % 4]} for i in range(4)],
            "rooms": [{"name": "room", "polygon": corners,
                       "lighting": {"brightness": brightness,
                                    "colour_temperature_k": colour_temperature_k}}],
            "furniture": list(furniture),
            "displays": list(displays),
        },
        "robot": {"start": [0.5, d / 2, 0.0], "camera": camera or {}},
    }  # fmt: skip
    return Scenario.model_validate(data)


def still_body(
    x_m: float,
    y_m: float,
    facing_rad: float,
    *,
    height_m: float = 1.70,
    upper: str = "red",
    lower: str = "blue",
    posture: Posture = Posture.STANDING,
    arm: ArmPose = ArmPose.DOWN,
    aid: Aid = Aid.NONE,
    t_s: float = 0.0,
    support_m: float | None = None,
    skin: str = "medium",
    hair: str = "brown",
    name: str = "p",
    sleeves: str = "long",
    cut: str = "trousers",
) -> Body:
    """A body at rest (no gait, no sway); ``t_s`` drives a waving arm. ``sleeves`` and ``cut``
    as in a scenario (:mod:`sim_adapters.sim.scenario.garments`)."""
    params = BodyParams(
        height_m=height_m,
        shoulder_width_m=0.25 * height_m,
        leg_radius_m=0.06,
        aid=aid,
        skin_rgb=SKIN_COLOURS[skin],
        hair_rgb=HAIR_COLOURS[hair],
        upper_rgb=COLOURS[upper],
        lower_rgb=COLOURS[lower],
        shoes_rgb=COLOURS["black"],
        glasses=False,
        lower_type=CUT_WORDS[cut],
        sleeves=sleeves,
        cut=cut,
    )
    state = BodyState(x_m, y_m, facing_rad, posture, arm, 0.0, 0.0, (0.0, 0.0), t_s, 0.0,
                      support_m)  # fmt: skip
    return Body(name, params, state)


def camera_in(scenario: Scenario, seed: int = 0) -> CameraSensor:
    """The scenario's camera sensor (its noise seeded from ``seed``)."""
    world = SimWorld(scenario, seed)
    if world.camera is None or not isinstance(world.camera.sensor, CameraSensor):
        raise ValueError("the scenario's robot has no camera")
    return world.camera.sensor


def shoot(
    sensor: CameraSensor,
    bodies: Sequence[Body],
    at: tuple[float, float, float],
    *,
    pan_rad: float = 0.0,
    tilt_rad: float = 0.0,
    t_s: float = 0.1,
) -> CameraFrame:
    """One frame from a robot at ``at`` = (x, y, heading) with the head at pan/tilt."""
    view = camera_view(*at, pan_rad, tilt_rad, sensor.spec.height_m)
    return sensor.frame(view, list(bodies), [], t_s)


def facing(from_xy: tuple[float, float], to_xy: tuple[float, float]) -> float:
    """Heading [rad] from one point toward another."""
    return math.atan2(to_xy[1] - from_xy[1], to_xy[0] - from_xy[0])
