"""A seeded simulated set built like the real recordings, measured with the same estimator.

Like the positive bags: a still scanner on a robot in a cleared room, one person at a time
1-5 m in front of it, standing (swaying, shifting their stance) or walking across and about,
their legs labelled. Each sequence draws a new person (height, build, clothing) and motion
from the seed; the scanner is the robot's default profile unless another is given. The
labels are the true leg centres where the scan plane cuts the shins, in the scanner's frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from executive.port import LaserScan
from sim_adapters.sim.body import (
    Aid,
    ArmPose,
    Body,
    BodyParams,
    BodyState,
    Posture,
    laser_scene,
    leg_sections,
)
from sim_adapters.sim.gait import Gait, advance, sway_m, sway_phases
from sim_adapters.sim.realism.leg_stats import LabelledScan
from sim_adapters.sim.scenario.colours import COLOURS
from sim_adapters.sim.scenario.schema import LaserSpec, Scenario
from sim_adapters.sim.sensors.laser import SimLaser

ROOM_X_M = (-1.0, 9.0)
ROOM_Y_M = (-4.5, 4.5)
OPENING_Y_M = (-1.0, 3.5)
"""The far wall (x = 9 m) has a wide opening here: beams through it see nothing in range."""
ROBOT = (0.0, 0.0, 0.0)
DISTANCE_M = (0.8, 5.5)
FAR_SHARE = 0.3
NEAR_SCALE_M = 1.2
"""Distances are 0.8 m plus an exponential of this scale (clipped): like the recordings,
where people are most often within 2 m."""
LOWER_TYPES = (("trousers", 0.45), ("jeans", 0.3), ("shorts", 0.08), ("skirt", 0.1),
               ("long skirt", 0.07))  # fmt: skip
LOWER_COLOURS = ("black", "blue", "grey", "brown", "beige", "white", "red", "green")
WALKING_SHARE = 0.65
STEPS_PER_SCAN = 3


@dataclass(frozen=True, slots=True)
class SimSetConfig:
    """How many sequences of how many scans, the seed, and the scanner."""

    sequences: int = 72
    scans_per_sequence: int = 10
    seed: int = 7
    laser: LaserSpec = LaserSpec()


def _arena() -> Scenario:
    x0, x1 = ROOM_X_M
    y0, y1 = ROOM_Y_M
    o0, o1 = OPENING_Y_M
    walls = [((x0, y0), (x1, y0)), ((x1, y0), (x1, o0)), ((x1, o1), (x1, y1)),
             ((x1, y1), (x0, y1)), ((x0, y1), (x0, y0))]  # fmt: skip
    data = {
        "name": "realism_hall",
        "arena": {
            "walls": [{"from": list(a), "to": list(b)} for a, b in walls],
            "rooms": [{"name": "hall", "polygon": [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]}],
        },
        "robot": {"start": list(ROBOT)},
        "people": [],
    }
    return Scenario.model_validate(data)


def _person(rng: np.random.Generator) -> BodyParams:
    h = float(rng.uniform(1.55, 1.95))
    names, weights = zip(*LOWER_TYPES, strict=True)
    lower = str(rng.choice(names, p=np.asarray(weights) / sum(weights)))
    colour = COLOURS[str(rng.choice(LOWER_COLOURS))]
    return BodyParams(
        height_m=h,
        shoulder_width_m=float(rng.uniform(0.22, 0.27)) * h,
        leg_radius_m=float(rng.uniform(0.052, 0.068)),
        aid=Aid.NONE,
        skin_rgb=(int(rng.integers(90, 230)), 150, 120),
        hair_rgb=(40, 30, 20),
        upper_rgb=(int(rng.integers(0, 256)), int(rng.integers(0, 256)), 90),
        lower_rgb=colour,
        shoes_rgb=(30, 30, 30),
        glasses=False,
        lower_type=lower,
    )


def _in_view(rng: np.random.Generator) -> tuple[float, float]:
    """A point 1-5 m ahead of the scanner, within +-60 deg of its axis."""
    if rng.random() < FAR_SHARE:
        d = float(rng.uniform(2.5, DISTANCE_M[1]))
    else:
        d = min(DISTANCE_M[0] + float(rng.exponential(NEAR_SCALE_M)), DISTANCE_M[1])
    a = float(rng.uniform(-1.05, 1.05))
    return ROBOT[0] + 0.15 + d * math.cos(a), ROBOT[1] + d * math.sin(a)


def _to_scanner(xy: np.ndarray, pose: tuple[float, float, float]) -> np.ndarray:
    sx, sy, th = pose
    c, s = math.cos(th), math.sin(th)
    d = xy - np.array([sx, sy])
    return np.column_stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]])


def _sequence(laser: SimLaser, rng: np.random.Generator, k: int, scans: int) -> list[LabelledScan]:
    params = _person(rng)
    walking = bool(rng.random() < WALKING_SHARE)
    x, y = _in_view(rng)
    theta = float(rng.uniform(-math.pi, math.pi))
    speed = float(rng.uniform(0.45, 1.3)) if walking else 0.0
    turn = float(rng.normal(0.0, 0.3))
    phases = sway_phases(rng)
    gait = Gait(phase_rad=float(rng.uniform(0, 2 * math.pi)))
    dt = laser.period_s / STEPS_PER_SCAN
    t0 = float(rng.uniform(0.0, 30.0))
    pose = laser.scanner_pose(ROBOT)
    out: list[LabelledScan] = []
    for i in range(scans * STEPS_PER_SCAN + 1):
        t = t0 + i * dt
        if walking:
            x, y = x + speed * dt * math.cos(theta), y + speed * dt * math.sin(theta)
            theta += turn * dt
            d = math.hypot(x - pose[0], y - pose[1])
            if not DISTANCE_M[0] <= d <= DISTANCE_M[1] or abs(math.atan2(y, x)) > 1.2:
                theta = math.atan2(pose[1] - y, pose[0] + 3.0 - x) + float(rng.normal(0, 0.6))
        advance(gait, x, y, theta, dt, params.height_m, params.aid)
        if i == 0 or i % STEPS_PER_SCAN:
            continue
        sway = sway_m(t, phases, Posture.STANDING, gait.stride_m, params.height_m)
        state = BodyState(x, y, theta, Posture.STANDING, ArmPose.DOWN, gait.phase_rad,
                          gait.stride_m, sway, t, gait.dir_rad)  # fmt: skip
        body = Body("subject", params, state)
        scan: LaserScan = laser.scan(ROBOT, laser_scene([body], laser.spec.height_m), t)
        legs = leg_sections(body, laser.spec.height_m)[:, :2]
        out.append(LabelledScan(scan, (_to_scanner(legs, pose),), f"sim_{k}", still=True))
    return out


def sim_set(config: SimSetConfig = SimSetConfig()) -> list[LabelledScan]:
    """The seeded simulated set: ``sequences`` people of ``scans_per_sequence`` scans each."""
    sc = _arena()
    rng = np.random.default_rng(config.seed)
    laser = SimLaser(config.laser, sc.arena, {}, np.random.default_rng(config.seed + 1))
    out: list[LabelledScan] = []
    for k in range(config.sequences):
        out += _sequence(laser, rng, k, config.scans_per_sequence)
    return out
