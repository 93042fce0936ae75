"""perception_frame_ms: one camera frame with five people through the per-frame pipeline.

The five-people benchmark scene (benchmarks/data/five_people.yaml: the apartment's living
room, five people in the camera's view facing it, away and sideways, one pacing); 40 frames
captured from t = 1 s, then each run through :func:`skills.perception.camera.percept.perceive_frame`
(certainty, 3D body parts, flat test, RGB-D and 2D-only position, both orientations, posture,
hand posture, colour constancy and both clothing colours; no face encoding, no tracking).
The value is the median over repeats of the mean *process CPU time* per frame: the machine
this runs on is shared (eight engineers on two cores), where wall time measures the queue
for the CPU more than the code; the wall time of the same runs is in the detail, with the
load average, and the simulated camera's own wall time to produce a frame as the same-run
reference.
"""

from __future__ import annotations

import os
import time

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


def run(repeats: int) -> Figure:
    frames, capture_ms = _frames(1)
    people = [len(perceive_frame(f)) for f in frames]  # warm up (tables, OpenCV)

    wall: list[float] = []

    def one(i: int) -> float:
        t, w = time.process_time(), time.perf_counter()
        for f in frames:
            perceive_frame(f)
        wall.append(round(1e3 * (time.perf_counter() - w) / len(frames), 3))
        return 1e3 * (time.process_time() - t) / len(frames)

    ms, samples = median_of(repeats, one)
    return Figure(
        "perception_frame_ms",
        ms,
        f"<= {GOAL_MS:g}",
        ms <= GOAL_MS,
        "CPU ms per frame",
        {
            "samples": [round(s, 3) for s in samples],
            "wall_ms_samples": wall,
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
