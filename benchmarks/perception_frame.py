"""perception_frame_ms: one camera frame with five people through the per-frame pipeline.

The five-people benchmark scene (benchmarks/data/five_people.yaml: the apartment's living
room, five people in the camera's view facing it, away and sideways, one pacing); 40 frames
captured from t = 1 s, then each run through :func:`skills.perception.camera.percept.perceive_frame`
(certainty, 3D body parts, flat test, RGB-D and 2D-only position, both orientations, posture,
hand posture, colour constancy and both clothing colours; no face encoding, no tracking).
The value is the median over repeats of the mean *process CPU time* per frame with the process
on one CPU and OpenCV on one thread (the figure must hold on one core); the same with OpenCV's
default thread pool is in the detail (its idle threads' spinning counts as CPU time). The machine
this runs on is shared (eight engineers on two cores), where wall time measures the queue
for the CPU more than the code; the wall time of the same runs is in the detail, with the
load average, and the simulated camera's own wall time to produce a frame as the same-run
reference.
"""

from __future__ import annotations

import os
import time

import cv2

from benchmarks.common import Figure, median_of
from benchmarks.sensor_trial import _scenario
from sim_adapters.sim.world import SimWorld
from skills.perception.camera.percept import perceive_frame

GOAL_MS = 10.0
FRAMES = 40


def _frames(seed: int) -> tuple[list, float]:  # type: ignore[type-arg]
    world = SimWorld(_scenario(True), seed)
    world.advance_to(1.0)
    cam = world.camera
    assert cam is not None
    frames = []
    t = time.perf_counter()
    for i in range(FRAMES):
        world.advance_to(1.0 + 0.1 * (i + 1))
        frames.append(cam.sensor.capture(world, world.t_s))
    return frames, 1e3 * (time.perf_counter() - t) / FRAMES


def _cpu_ms(frames: list, repeats: int) -> tuple[float, list[float], list[float]]:  # type: ignore[type-arg]
    """Median over ``repeats`` of the mean process CPU ms per frame; samples; wall samples."""
    wall: list[float] = []

    def one(i: int) -> float:
        t, w = time.process_time(), time.perf_counter()
        for f in frames:
            perceive_frame(f)
        wall.append(round(1e3 * (time.perf_counter() - w) / len(frames), 3))
        return 1e3 * (time.process_time() - t) / len(frames)

    ms, samples = median_of(repeats, one)
    return ms, samples, wall


def _one_core(frames: list, repeats: int) -> tuple[float, list[float], list[float]]:  # type: ignore[type-arg]
    """:func:`_cpu_ms` with the process on one CPU and OpenCV on one thread (restored after):
    what a robot that gives perception one core would see. OpenCV's default pool adds its
    threads' CPU time to the process's (the hue k-means runs on 200 points)."""
    threads = cv2.getNumThreads()
    affinity = os.sched_getaffinity(0) if hasattr(os, "sched_getaffinity") else None
    try:
        cv2.setNumThreads(1)
        if affinity:
            os.sched_setaffinity(0, {min(affinity)})
        return _cpu_ms(frames, repeats)
    finally:
        cv2.setNumThreads(threads)
        if affinity:
            os.sched_setaffinity(0, affinity)


def run(repeats: int) -> Figure:
    frames, capture_ms = _frames(1)
    people = [len(perceive_frame(f)) for f in frames]  # warm up (tables, OpenCV)
    ms, samples, wall = _one_core(frames, repeats)
    default_ms, default_samples, default_wall = _cpu_ms(frames, repeats)
    return Figure(
        "perception_frame_ms",
        ms,
        f"<= {GOAL_MS:g}",
        ms <= GOAL_MS,
        "CPU ms per frame (one core, OpenCV one thread)",
        {
            "samples": [round(s, 3) for s in samples],
            "wall_ms_samples": wall,
            "default_threads_cpu_ms": round(default_ms, 3),
            "default_threads_samples": [round(s, 3) for s in default_samples],
            "default_threads_wall_ms_samples": default_wall,
            "opencv_threads_default": cv2.getNumThreads(),
            "load_average_1min": round(os.getloadavg()[0], 2),
            "frames": len(frames),
            "people_per_frame": round(sum(people) / len(people), 2),
            "detections_per_frame": round(
                sum(f.keypoints.shape[0] for f in frames) / len(frames), 2
            ),
            "camera_capture_ms_incl_world": round(capture_ms, 3),
        },
    )


BENCHMARKS = {"perception_frame_ms": run}
