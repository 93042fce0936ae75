"""Simulated scans of people with and without walking aids (issue 11's walking-aid classes).

The real recordings hold only legs, so the classes walker and wheelchair (and crutch users,
counted as ``legs`` as in the seed's tree) come from the simulator, in the hall of
:mod:`.sim_set` (walls and a wide opening; the scanner is the robot's default profile): per
sequence one person, 0.5-8 m in front of the scanner (uniform in distance, within +-60 deg),
standing or moving, with an aid drawn uniformly from none / crutch / walker / wheelchair.
Nobody overlaps the robot: the person's footprint with their aid (:data:`FOOTPRINT_M`, a box
in the body frame) keeps :data:`CLEARANCE_M` from the robot's hull (a person placed too close
is drawn again, a moving one turns away), so no wheelchair's footplate reaches into the
scanner.
Each scan's label is the person's class and centre: the mean of everything of the person the
scan plane cuts (legs, crutch tubes, the walker's legs, the wheelchair's wheels and posts),
in the scanner's frame.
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
    BodyState,
    Posture,
    aid_sections,
    laser_scene,
    leg_sections,
)
from sim_adapters.sim.gait import Gait, advance, sway_m, sway_phases
from sim_adapters.sim.realism.sim_set import ROBOT, _arena, _person, _to_scanner
from sim_adapters.sim.scenario.schema import LaserSpec
from sim_adapters.sim.sensors.laser import SimLaser

CLASSES = ("legs", "walker", "wheelchair", "no person")
AIDS = (Aid.NONE, Aid.CRUTCH, Aid.WALKER, Aid.WHEELCHAIR)
DISTANCE_M = (0.5, 8.0)
MOVING_SHARE = 0.6
STEPS_PER_SCAN = 3
ROBOT_RADIUS_M = 0.25
"""The default robot's radius (``RobotSpec.radius_m``) [m]."""
CLEARANCE_M = 0.05
"""Least gap between a person's footprint and the robot's hull [m]."""
FOOTPRINT_M = {Aid.NONE: (-0.35, 0.35, 0.2), Aid.CRUTCH: (-0.25, 0.45, 0.35),
               Aid.WALKER: (-0.25, 0.6, 0.35), Aid.WHEELCHAIR: (-0.4, 0.7, 0.35)}  # fmt: skip
"""Per aid the box (rear, front, half-width) [m] in the body frame that holds the person's
legs and their aid (tests/perception/test_laser_aids.py checks it): a striding leg, a crutch
tip up to 0.4 m ahead, the walker's front legs 0.55 m ahead, the wheelchair's wheels 0.35 m
behind and its footplates 0.65 m ahead of the pelvis."""


@dataclass(frozen=True, slots=True)
class AidScan:
    """One simulated scan, its person's class (in :data:`CLASSES`) and centre ``(2,)`` [m]
    in the scanner's frame, and the sequence it belongs to."""

    scan: LaserScan
    label: str
    centre_m: np.ndarray
    sequence: str


def _class(aid: Aid) -> str:
    return {Aid.WALKER: "walker", Aid.WHEELCHAIR: "wheelchair"}.get(aid, "legs")


def _clear(aid: Aid, x: float, y: float, theta: float) -> bool:
    """Whether the person's footprint box at ``(x, y, theta)`` keeps clear of the robot."""
    rear, front, half = FOOTPRINT_M[aid]
    dx, dy = ROBOT[0] - x, ROBOT[1] - y
    f = math.cos(theta) * dx + math.sin(theta) * dy  # the robot's centre in the body frame
    lat = -math.sin(theta) * dx + math.cos(theta) * dy
    gap = math.hypot(f - min(max(f, rear), front), lat - min(max(lat, -half), half))
    return gap >= ROBOT_RADIUS_M + CLEARANCE_M


def _sequence(laser: SimLaser, rng: np.random.Generator, k: int, scans: int) -> list[AidScan]:
    params = _person(rng)
    aid = AIDS[int(rng.integers(len(AIDS)))]
    params = type(params)(**{**{f: getattr(params, f) for f in params.__dataclass_fields__},
                             "aid": aid})  # fmt: skip
    moving = bool(rng.random() < MOVING_SHARE)
    while True:
        d = float(rng.uniform(*DISTANCE_M))
        a = float(rng.uniform(-1.05, 1.05))
        x, y = ROBOT[0] + d * math.cos(a), ROBOT[1] + d * math.sin(a)
        theta = float(rng.uniform(-math.pi, math.pi))
        if _clear(aid, x, y, theta):
            break
    speed = float(rng.uniform(0.3, 1.0)) if moving else 0.0
    phases = sway_phases(rng)
    gait = Gait(phase_rad=float(rng.uniform(0, 2 * math.pi)))
    dt = laser.period_s / STEPS_PER_SCAN
    t0 = float(rng.uniform(0.0, 30.0))
    pose = laser.scanner_pose(ROBOT)
    h = laser.spec.height_m
    out: list[AidScan] = []
    for i in range(scans * STEPS_PER_SCAN + 1):
        t = t0 + i * dt
        if moving:
            nx, ny = x + speed * dt * math.cos(theta), y + speed * dt * math.sin(theta)
            if _clear(aid, nx, ny, theta):
                x, y = nx, ny
            r = math.hypot(x - pose[0], y - pose[1])
            if (not DISTANCE_M[0] <= r <= DISTANCE_M[1] or abs(math.atan2(y, x)) > 1.1
                    or not _clear(aid, nx, ny, theta)):  # fmt: skip
                turn = math.atan2(-y, 3.0 - x) + float(rng.normal(0, 0.5))
                if _clear(aid, x, y, turn):  # a wheelchair does not turn into the robot
                    theta = turn
        advance(gait, x, y, theta, dt, params.height_m, params.aid)
        if i == 0 or i % STEPS_PER_SCAN:
            continue
        sway = sway_m(t, phases, Posture.STANDING, gait.stride_m, params.height_m)
        state = BodyState(x, y, theta, Posture.STANDING, ArmPose.DOWN, gait.phase_rad,
                          gait.stride_m, sway, t, gait.dir_rad)  # fmt: skip
        body = Body("subject", params, state)
        scan: LaserScan = laser.scan(ROBOT, laser_scene([body], h), t)
        circles, segs = aid_sections(body, h)
        parts = [leg_sections(body, h)[:, :2], circles[:, :2],
                 0.5 * (segs[:, :2] + segs[:, 2:])]  # fmt: skip
        pts = np.concatenate(parts)
        if pts.shape[0] == 0:
            pts = np.array([[x, y]])
        centre = _to_scanner(pts.mean(axis=0, keepdims=True), pose)[0]
        out.append(AidScan(scan, _class(aid), centre, f"aid_{k}"))
    return out


def aid_set(sequences: int, scans_per_sequence: int, seed: int,
            laser: LaserSpec | None = None) -> list[AidScan]:  # fmt: skip
    """The seeded set: ``sequences`` people of ``scans_per_sequence`` scans each."""
    sc = _arena()
    rng = np.random.default_rng(seed)
    sim = SimLaser(laser or LaserSpec(), sc.arena, {}, np.random.default_rng(seed + 1))
    out: list[AidScan] = []
    for k in range(sequences):
        out += _sequence(sim, rng, k, scans_per_sequence)
    return out
