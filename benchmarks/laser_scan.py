"""laser_scan: wall time of one simulated scan (default profile: 768 beams) in the apartment
with five people.

The robot drives a little between scans (so nothing is reused from the previous scan) while
five people walk in front of it at different gait phases. Two parts are timed: the scan
itself (ray casting against the static arena and the people, mixed pixels, noise, the
REP 117 encoding) and the plane sections of the five bodies it is given
(``body.laser_scene``), which the world computes once per scan. The goal is on their sum;
the same-run baseline is one physics step of the five-people scene with its sensors off
(``ratio_vs_world_step``).
"""

from __future__ import annotations

import math
import time

import numpy as np

from benchmarks.common import Figure, median_of, middle
from benchmarks.sensor_trial import world_step_ms
from sim_adapters.sim.body import Aid, ArmPose, Body, BodyParams, BodyState, Posture, laser_scene
from sim_adapters.sim.doors import DoorState
from sim_adapters.sim.scenario.loader import SCENARIO_DIR, load_scenario
from sim_adapters.sim.sensors.laser import BeamFan, SimLaser

GOAL_MS = 1.0
SCANS = 400


def _bodies(t_s: float) -> list[Body]:
    params = BodyParams(1.72, 0.43, 0.06, Aid.NONE, (200, 160, 130), (60, 40, 20),
                        (200, 30, 30), (30, 30, 200), (240, 240, 240), False)  # fmt: skip
    out = []
    for k in range(5):  # across the living room, 1.3-3.5 m ahead of the robot
        x, y = 5.2 + 0.55 * k, 1.2 + 0.6 * (k % 3)
        state = BodyState(x, y, math.pi / 2, Posture.STANDING, ArmPose.DOWN,
                          7.0 * t_s + k, 0.3, (0.0, 0.0), t_s)  # fmt: skip
        out.append(Body(f"p{k}", params, state))
    return out


def per_scan_ms(repeat: int) -> tuple[float, float]:
    """Mean wall time [ms] of (the scan, the bodies' plane sections) over ``SCANS`` scans."""
    sc = load_scenario(SCENARIO_DIR / "apartment.yaml")
    doors = {d.name: DoorState(d.name, *d.from_, *d.to, d.open, d.rooms) for d in sc.arena.doors}
    laser = SimLaser(sc.robot.laser, sc.arena, doors, np.random.default_rng(repeat))
    scan_s = scene_s = 0.0
    for i in range(SCANS):
        t = 0.1 * i
        pose = (3.9 + 0.002 * i, 2.0, 0.05 * math.sin(0.1 * i))
        bodies = _bodies(t)
        t0 = time.perf_counter()
        people = laser_scene(bodies, sc.robot.laser.height_m)
        t1 = time.perf_counter()
        laser.scan(pose, people, t)
        t2 = time.perf_counter()
        scene_s += t1 - t0
        scan_s += t2 - t1
    return 1e3 * scan_s / SCANS, 1e3 * scene_s / SCANS


def run(repeats: int = 5) -> Figure:
    parts: dict[str, list[float]] = {"scan_ms": [], "people_sections_ms": [], "world_step_ms": []}

    def one(i: int) -> float:
        scan_ms, scene_ms = per_scan_ms(i)
        parts["scan_ms"].append(round(scan_ms, 4))
        parts["people_sections_ms"].append(round(scene_ms, 4))
        parts["world_step_ms"].append(round(world_step_ms(1 + i), 4))
        return scan_ms + scene_ms

    total, samples = median_of(repeats, one)
    beams = BeamFan.from_spec(load_scenario(SCENARIO_DIR / "apartment.yaml").robot.laser).count
    return Figure(
        "laser_scan", total, f"< {GOAL_MS:g}", total < GOAL_MS, "ms per scan",
        {"samples": [round(s, 4) for s in samples], **parts,
         "ratio_vs_world_step": round(total / middle(parts["world_step_ms"]), 1),
         "beams": beams, "people": 5, "scenario": "apartment"},
    )  # fmt: skip


BENCHMARKS = {"laser_scan": run}
