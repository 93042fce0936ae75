"""Sensor benchmarks: camera frame generation with five people in view, and the real-time
factor of a 5-minute trial with the laser and the camera both on at 10 Hz.

Baselines, measured in the same run:
- ``camera_frame``: one physics step of the same world with its sensors off (the frame's cost
  is reported as a multiple of it, besides milliseconds);
- ``sim_realtime_factor_sensors``: the same 5-minute trial with the sensors off (the ratio
  on/off says what the sensors cost) and, for the goal, real time itself.

The trial: the robot patrols the apartment (living room, kitchen, hallway, beverage table,
round and round) through the robot port while the five people of
``benchmarks/data/five_people.yaml`` stand and pace in the living room. The time spent in each
sensor is measured by timing its ``capture`` calls, which tells what dominates.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from benchmarks.common import Figure, median_of, middle
from executive.port import Capability, GoalStatus
from sim_adapters.sim.robot import SimRobot
from sim_adapters.sim.scenario import Scenario, load_scenario
from sim_adapters.sim.world import SimWorld

SCENE = Path(__file__).with_name("data") / "five_people.yaml"
TRIAL_S = 300.0
PATROL = ("living_room", "kitchen", "hallway", "beverage_table")
GOAL_RTF = 20.0
SENSORS = frozenset({Capability.LASER, Capability.CAMERA})


def _scenario(sensors: bool) -> Scenario:
    sc = load_scenario(SCENE)
    caps = tuple(c for c in sc.robot.capabilities if sensors or c not in SENSORS)
    return sc.model_copy(update={"robot": sc.robot.model_copy(update={"capabilities": caps})})


class _Timed:
    """Wraps a sensor's capture to add up the wall time spent in it."""

    def __init__(self, capture: Callable[..., Any]) -> None:
        self.capture = capture
        self.spent_s = 0.0
        self.calls = 0

    def __call__(self, *args: Any) -> Any:
        t = time.perf_counter()
        out = self.capture(*args)
        self.spent_s += time.perf_counter() - t
        self.calls += 1
        return out


def patrol_trial(seed: int, sensors: bool) -> dict[str, float]:
    """Run the 5-minute patrol; wall time [s] in total and per sensor, and frames captured."""
    t_start = time.perf_counter()
    world = SimWorld(_scenario(sensors), seed)
    timers: dict[str, _Timed] = {}
    for name in ("laser", "camera"):
        entry = getattr(world, name)
        if entry is not None:
            timers[name] = _Timed(entry.sensor.capture)
            entry.sensor.capture = timers[name]  # type: ignore[method-assign]
    robot = SimRobot(world)
    base = robot.base
    assert base is not None
    places = world.scenario.semantic_map()
    k = 0
    handle = base.navigate_to(places.pose_of(PATROL[0]))
    while world.t_s < TRIAL_S:
        robot.clock.sleep_until(world.t_s + 0.1)
        if handle.status is not GoalStatus.ACTIVE:
            k += 1
            handle = base.navigate_to(places.pose_of(PATROL[k % len(PATROL)]))
    out = {"wall_s": time.perf_counter() - t_start, "goals": float(k)}
    for name, timer in timers.items():
        out[f"{name}_s"] = timer.spent_s
        out[f"{name}_captures"] = float(timer.calls)
    return out


def run_realtime(repeats: int = 3) -> Figure:
    rows: list[dict[str, float]] = []

    def one(i: int) -> float:
        off = patrol_trial(1 + i, sensors=False)
        on = patrol_trial(1 + i, sensors=True)
        rows.append({"on_wall_s": on["wall_s"], "off_wall_s": off["wall_s"],
                     "laser_s": on.get("laser_s", 0.0), "camera_s": on.get("camera_s", 0.0),
                     "camera_captures": on.get("camera_captures", 0.0),
                     "goals": on["goals"]})  # fmt: skip
        return TRIAL_S / on["wall_s"]

    rtf, samples = median_of(max(1, min(repeats, 3)), one)
    mid = middle(rows, key=lambda r: r["on_wall_s"])
    on_s = mid["on_wall_s"]
    return Figure(
        "sim_realtime_factor_sensors", rtf, f">= {GOAL_RTF:g}", rtf >= GOAL_RTF, "sim s / wall s",
        {
            "trial_s": TRIAL_S,
            "samples": [round(s, 1) for s in samples],
            "ratio_vs_sensors_off": round(on_s / mid["off_wall_s"], 2),
            "rtf_sensors_off": round(TRIAL_S / mid["off_wall_s"], 1),
            "share_camera": round(mid["camera_s"] / on_s, 3),
            "share_laser": round(mid["laser_s"] / on_s, 3),
            "share_rest": round(1 - (mid["camera_s"] + mid["laser_s"]) / on_s, 3),
            "camera_frames": int(mid["camera_captures"]),
            "patrol_goals": int(mid["goals"]),
        },
    )  # fmt: skip


def camera_frame_ms(seed: int, frames: int = 200) -> tuple[float, float, int]:
    """(ms per camera frame, ms per physics step with sensors off, people detected)."""
    world = SimWorld(_scenario(True), seed)
    world.advance_to(1.0)
    cam = world.camera
    assert cam is not None
    t = time.perf_counter()
    for i in range(frames):
        frame = cam.sensor.capture(world, world.t_s + 1e-3 * i)
    frame_ms = 1e3 * (time.perf_counter() - t) / frames
    return frame_ms, world_step_ms(seed), int(frame.keypoints.shape[0])


def world_step_ms(seed: int, steps: int = 400) -> float:
    """The same-run baseline of the sensor figures: one physics step [ms] of the five-people
    scene with its sensors off (people pacing and swaying, the robot still)."""
    quiet = SimWorld(_scenario(False), seed)
    quiet.advance_to(1.0)
    t = time.perf_counter()
    for _ in range(steps):
        quiet.step()
    return 1e3 * (time.perf_counter() - t) / steps


def run_camera(repeats: int = 5) -> Figure:
    detail: dict[str, list[float]] = {"frame_ms": [], "world_step_ms": []}
    people: list[int] = []

    def one(i: int) -> float:
        frame_ms, step_ms, n = camera_frame_ms(1 + i)
        detail["frame_ms"].append(round(frame_ms, 3))
        detail["world_step_ms"].append(round(step_ms, 4))
        people.append(n)
        return frame_ms

    ms, _ = median_of(repeats, one)
    step = middle(detail["world_step_ms"])
    return Figure(
        "camera_frame", ms, "< 10", ms < 10.0, "ms per RGB-D frame + keypoints (320x240)",
        {**detail, "ratio_vs_world_step": round(ms / step, 1), "people_detected": people},
    )  # fmt: skip


BENCHMARKS = {"camera_frame": run_camera, "sim_realtime_factor_sensors": run_realtime}
