"""Recording seed 000's limb calibration table in the simulator.

Seed 000: "Record at every meter of an average size person, straight on his legs and facing
the camera, in order to maximize the limbs components on the 2D camera plane". The person
(``height_m``, default 1.70 m) stands still facing a level camera at 1, 2, ... metres
(forward distance of the body's centre line from the optical centre) in an evenly lit room;
each limb's image length is the median over ``frames`` frames of the frames that detect both
its keypoints (limbs outside the image at short range are ``nan``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from sim_adapters.sim.perception_scenes import camera_in, room_scenario, shoot, still_body
from sim_adapters.sim.scenario.schema import CameraSpec
from skills.perception.camera.coco import LIMBS
from skills.perception.camera.position2d import LimbCalibration, limb_lengths_px

ROBOT_X_M = 0.5


def record_limb_table(
    camera: CameraSpec | None = None,
    *,
    height_m: float = 1.70,
    distances_m: Sequence[float] = (1, 2, 3, 4, 5, 6, 7, 8),
    frames: int = 15,
    seed: int = 0,
) -> LimbCalibration:
    """The limb table for ``camera`` (the default robot camera if ``None``)."""
    if frames < 1:
        raise ValueError(f"frames must be >= 1, got {frames}")
    if not 1.0 <= height_m <= 2.2:
        raise ValueError(f"height_m must be in [1.0, 2.2], got {height_m}")
    spec = (camera or CameraSpec()).model_copy(update={"spurious_rate": 0.0, "depth_max_m": 20.0})
    far = max(distances_m)
    sc = room_scenario(ROBOT_X_M + far + 2.0, 6.0, camera=spec.model_dump())
    sensor = camera_in(sc, seed)
    table: dict[str, list[float]] = {name: [] for name in LIMBS}
    for d in distances_m:
        person = still_body(ROBOT_X_M + d, 3.0, math.pi, height_m=height_m)
        seen: dict[str, list[float]] = {name: [] for name in LIMBS}
        for i in range(frames):
            frame = shoot(sensor, [person], (ROBOT_X_M, 3.0, 0.0), t_s=0.1 * (i + 1))
            if frame.keypoints.shape[0] != 1:
                continue
            for name, length in limb_lengths_px(frame.keypoints[0].astype(float)).items():
                seen[name].append(length)
        for name in LIMBS:
            # A limb seen in under half the frames is not reliably in view at that distance.
            ok = len(seen[name]) * 2 >= frames
            table[name].append(float(np.median(seen[name])) if ok else math.nan)
    return LimbCalibration(
        focal_px=sensor.intrinsics.fx_px,
        person_height_m=height_m,
        distances_m=tuple(float(d) for d in distances_m),
        limb_px={k: tuple(v) for k, v in table.items()},
        source=(
            f"athome calibrate-distance --height-m {height_m} --frames {frames} --seed {seed} "
            f"(simulated {spec.width_px}x{spec.height_px} camera, hfov {spec.hfov_deg} deg)"
        ),
    )
