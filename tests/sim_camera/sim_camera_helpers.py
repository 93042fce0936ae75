"""Helpers for the camera tests: a small room, people's bodies, frames and projections."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from executive.port import CameraFrame
from sim_adapters.sim.body import Aid, ArmPose, Body, Posture
from sim_adapters.sim.perception_scenes import still_body
from sim_adapters.sim.scenario.schema import Scenario
from sim_adapters.sim.sensors.camera import CameraSensor, camera_view
from sim_adapters.sim.world import SimWorld

NECK = 1


def room(
    width_m: float = 8.0,
    depth_m: float = 6.0,
    *,
    lighting: dict[str, Any] | None = None,
    furniture: list[dict[str, Any]] | None = None,
    displays: list[dict[str, Any]] | None = None,
    camera: dict[str, Any] | None = None,
    start: tuple[float, float, float] = (1.0, 3.0, 0.0),
) -> Scenario:
    """A rectangular room ``[0, width] x [0, depth]`` (walls 0.12 m thick) with the robot."""
    w, d = width_m, depth_m
    data = {
        "name": "camera_test_room",
        "arena": {
            "walls": [
                {"from": [0, 0], "to": [w, 0]},
                {"from": [w, 0], "to": [w, d]},
                {"from": [w, d], "to": [0, d]},
                {"from": [0, d], "to": [0, 0]},
            ],
            "rooms": [
                {
                    "name": "room",
                    "polygon": [[0, 0], [w, 0], [w, d], [0, d]],
                    "lighting": lighting or {"brightness": 1.0, "colour_temperature_k": 5500},
                }
            ],
            "furniture": furniture or [],
            "displays": displays or [],
        },
        "robot": {"start": list(start), "camera": camera or {}},
    }
    return Scenario.model_validate(data)


def body(
    x_m: float,
    y_m: float,
    facing_rad: float,
    *,
    height_m: float = 1.75,
    upper: str = "red",
    lower: str = "blue",
    posture: Posture = Posture.STANDING,
    arm: ArmPose = ArmPose.DOWN,
    aid: Aid = Aid.NONE,
    name: str = "p",
) -> Body:
    """A person's body standing still (no gait, no sway)."""
    return still_body(x_m, y_m, facing_rad, height_m=height_m, upper=upper, lower=lower,
                      posture=posture, arm=arm, aid=aid, name=name)  # fmt: skip


def camera_of(scenario: Scenario, seed: int = 1, *, mistakes: bool = True) -> CameraSensor:
    """The scenario's camera; ``mistakes=False``: its pose detector without the network's
    mistakes (swaps, merges, false people...; tests/sim_camera/test_keypoint_errors.py pins
    those), for tests of the geometry."""
    world = SimWorld(scenario, seed)
    assert world.camera is not None, "the scenario's robot has no camera"
    sensor = world.camera.sensor
    assert isinstance(sensor, CameraSensor)
    if not mistakes:
        sensor.detector.config = sensor.detector.config.without_mistakes()
    return sensor


def shoot(
    sensor: CameraSensor,
    bodies: list[Body],
    at: tuple[float, float, float] = (1.0, 3.0, 0.0),
    pan_rad: float = 0.0,
    tilt_rad: float = 0.0,
    t_s: float = 0.1,
) -> CameraFrame:
    """One frame from a robot at ``at`` with the head at pan/tilt."""
    view = camera_view(*at, pan_rad, tilt_rad, sensor.spec.height_m)
    return sensor.frame(view, bodies, [], t_s)


def project(frame: CameraFrame, point_m: np.ndarray) -> tuple[float, float, float]:
    """Pixel (u, v) and optical depth z [m] of a map point in a frame."""
    m = frame.camera_pose.matrix()
    p = m[:3, :3].T @ (np.asarray(point_m, dtype=float) - m[:3, 3])
    k = frame.intrinsics
    return (k.fx_px * p[0] / p[2] + k.cx_px, k.fy_px * p[1] / p[2] + k.cy_px, float(p[2]))


def back_project(frame: CameraFrame, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Map points (N, 3) of pixels (rounded u, v) from their depth readings."""
    k = frame.intrinsics
    ui, vi = np.rint(u).astype(int), np.rint(v).astype(int)
    z = frame.depth_m[vi, ui].astype(float)
    rays = np.stack([(ui - k.cx_px) / k.fx_px * z, (vi - k.cy_px) / k.fy_px * z, z], axis=1)
    m = frame.camera_pose.matrix()
    return rays @ m[:3, :3].T + m[:3, 3]


def patch(img: np.ndarray, u: float, v: float, half: int = 2) -> np.ndarray:
    """The (2 half + 1)^2 pixels around (u, v)."""
    ui, vi = round(u), round(v)
    return img[vi - half : vi + half + 1, ui - half : ui + half + 1]


def facing_toward(x_m: float, y_m: float, target: tuple[float, float]) -> float:
    return math.atan2(target[1] - y_m, target[0] - x_m)
