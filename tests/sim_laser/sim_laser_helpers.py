"""Helpers for the laser tests: small arenas, people's bodies, scans and jump-distance clusters."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from executive.port import LaserScan
from sim_adapters.sim.body import (
    Aid,
    ArmPose,
    Body,
    BodyParams,
    BodyState,
    LaserScene,
    Posture,
    laser_scene,
)
from sim_adapters.sim.doors import DoorState
from sim_adapters.sim.scenario.schema import LaserSpec, Scenario
from sim_adapters.sim.sensors.laser import SimLaser
from tests.sim_world.sim_world_helpers import person

JUMP_M = 0.1
"""Jump-distance segmentation threshold [m] (as in the laser people-detection literature)."""
NO_PEOPLE = LaserScene(np.zeros((0, 3)), np.zeros((0, 4)), (), ())


def room(
    width_m: float = 6.0,
    depth_m: float = 8.0,
    *,
    furniture: list[dict[str, Any]] | None = None,
    doors: list[dict[str, Any]] | None = None,
    laser: dict[str, Any] | None = None,
    capabilities: list[str] | None = None,
    people: list[dict[str, Any]] | None = None,
    start: tuple[float, float, float] = (1.0, 4.0, 0.0),
) -> Scenario:
    """A rectangular room ``[0, width] x [0, depth]`` (wall centre lines, 0.12 m thick)."""
    w, d = width_m, depth_m
    # The ideal-geometry profile unless a test asks for another (its own tests: test_profiles).
    robot: dict[str, Any] = {
        "start": list(start),
        "laser": {"profile": "generic_772", **(laser or {})},
    }
    if capabilities is not None:
        robot["capabilities"] = capabilities
    data = {
        "name": "laser_test_room",
        "arena": {
            "walls": [
                {"from": [0, 0], "to": [w, 0]},
                {"from": [w, 0], "to": [w, d]},
                {"from": [w, d], "to": [0, d]},
                {"from": [0, d], "to": [0, 0]},
            ],
            "rooms": [
                {"name": "room", "polygon": [[0, 0], [w, 0], [w, d], [0, d]]},
                {
                    "name": "outside",
                    "polygon": [
                        [-3, -3],
                        [w + 3, -3],
                        [w + 3, d + 3],
                        [-3, d + 3],
                        [-3, -3],
                        [0, 0],
                        [0, d],
                        [w, d],
                        [w, 0],
                        [0, 0],
                    ],
                },  # fmt: skip
            ],
            "doors": doors or [],
            "furniture": furniture or [],
        },
        "robot": robot,
        "people": people or [],
    }
    return Scenario.model_validate(data)


def laser_for(sc: Scenario, seed: int = 0, **spec: Any) -> tuple[SimLaser, dict[str, DoorState]]:
    """A SimLaser on the scenario's arena with its own live door states."""
    doors = {d.name: DoorState(d.name, *d.from_, *d.to, d.open, d.rooms) for d in sc.arena.doors}
    laser_spec = LaserSpec.model_validate({**sc.robot.laser.model_dump(), **spec})
    return SimLaser(laser_spec, sc.arena, doors, np.random.default_rng(seed)), doors


def body(
    x_m: float,
    y_m: float,
    theta_rad: float,
    *,
    gait_phase_rad: float = 0.0,
    stride_m: float = 0.0,
    aid: Aid = Aid.NONE,
    posture: Posture = Posture.STANDING,
    pid: str = "p",
) -> Body:
    """A 1.75 m person with 6 cm shins at ``(x, y)`` facing ``theta``."""
    params = BodyParams(
        height_m=1.75,
        shoulder_width_m=0.44,
        leg_radius_m=0.06,
        aid=aid,
        skin_rgb=(200, 160, 130),
        hair_rgb=(60, 40, 20),
        upper_rgb=(200, 30, 30),
        lower_rgb=(30, 30, 200),
        shoes_rgb=(240, 240, 240),
        glasses=False,
    )
    state = BodyState(
        x_m, y_m, theta_rad, posture, ArmPose.DOWN, gait_phase_rad, stride_m, (0.0, 0.0), 0.0
    )
    return Body(pid, params, state)


def scene(*bodies: Body, height_m: float = 0.30) -> LaserScene:
    return laser_scene(list(bodies), height_m)


def points_map(scan: LaserScan) -> tuple[np.ndarray, np.ndarray]:
    """Map-frame points ``(N, 2)`` of the finite returns and their beam indices."""
    ok = np.flatnonzero(np.isfinite(scan.ranges_m))
    r = scan.ranges_m[ok].astype(np.float64)
    a = scan.angles_rad()[ok]
    m = scan.sensor_pose.matrix()
    heading = math.atan2(m[1, 0], m[0, 0])
    x = m[0, 3] + r * np.cos(a + heading)
    y = m[1, 3] + r * np.sin(a + heading)
    return np.column_stack([x, y]), ok


def clusters(scan: LaserScan, jump_m: float = JUMP_M) -> list[np.ndarray]:
    """Jump-distance segmentation: runs of consecutive beams with finite ranges whose
    neighbours differ by at most ``jump_m``; each cluster as its beam indices."""
    r = scan.ranges_m.astype(np.float64)
    out: list[np.ndarray] = []
    current: list[int] = []
    for i in range(r.shape[0]):
        if not math.isfinite(r[i]):
            if current:
                out.append(np.array(current))
            current = []
            continue
        if current and abs(r[i] - r[current[-1]]) > jump_m:
            out.append(np.array(current))
            current = []
        current.append(i)
    if current:
        out.append(np.array(current))
    return out


def clusters_near(scan: LaserScan, xy: tuple[float, float], within_m: float) -> list[np.ndarray]:
    """Clusters with all their map-frame points within ``within_m`` of ``xy``, as points."""
    pts_all = np.full((scan.ranges_m.shape[0], 2), np.nan)
    pts, idx = points_map(scan)
    pts_all[idx] = pts
    out = []
    for c in clusters(scan):
        p = pts_all[c]
        if np.all(np.hypot(p[:, 0] - xy[0], p[:, 1] - xy[1]) <= within_m):
            out.append(p)
    return out


def person_entry(pid: str, start: list[float] | None, script: list[dict[str, Any]]) -> dict:
    """A scenario person with plausible looks, named after its id."""
    return person(pid, pid.capitalize(), start, script)
