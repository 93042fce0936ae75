"""Optics and sensor: depth blobs on black and shiny surfaces, white-balance error per
room, lens blur, motion blur while the camera turns."""

from __future__ import annotations

import math

import numpy as np
from sim_camera_helpers import body, camera_of, room, shoot

from sim_adapters.sim.scenario.schema import Scenario
from sim_adapters.sim.sensors.scene import white_balance_error

QUIET = {"spurious_rate": 0.0}


def test_black_clothes_and_hair_lose_depth_in_blobs() -> None:
    cam = camera_of(room(6.0, 6.0, camera={**QUIET, "depth_hole_fraction": 0.0}))
    dark = body(3.0, 3.0, math.pi, upper="black", lower="black")
    light = body(3.0, 3.0, math.pi, upper="white", lower="beige")
    for person, lo, hi in ((dark, 0.3, 0.8), (light, 0.0, 0.02)):
        frame = shoot(cam, [person])
        # The middle of the body 2 m ahead (torso and thighs, away from its outline).
        m = np.isnan(frame.depth_m[100:170, 145:176])
        assert lo <= m.mean() <= hi, (person.params.upper_rgb, m.mean())
        if hi > 0.1:
            # Blobs, not salt and pepper: a hole's 4 neighbours are mostly holes too.
            n = m[1:-1, 1:-1] & m[:-2, 1:-1] & m[2:, 1:-1] & m[1:-1, :-2] & m[1:-1, 2:]
            assert n.sum() > 0.5 * m[1:-1, 1:-1].sum()


def test_a_tv_screen_returns_holes() -> None:
    tv = {"name": "tv", "kind": "tv", "at": [5.94, 3.0], "facing_rad": math.pi,
          "width_m": 1.2, "height_m": 0.7, "bottom_m": 0.9, "people_shown": 0}  # fmt: skip
    cam = camera_of(room(6.0, 6.0, displays=[tv], camera={**QUIET, "depth_hole_fraction": 0.0}))
    frame = shoot(cam, [])
    screen = frame.depth_m[105:125, 140:180]
    assert 0.3 < np.isnan(screen).mean() < 0.8


def test_white_balance_errs_differently_per_room() -> None:
    a, b = white_balance_error("kitchen"), white_balance_error("bedroom")
    assert abs(float(a.mean()) - 1.0) < 1e-6 and abs(float(b.mean()) - 1.0) < 1e-6
    assert np.abs(a - b).max() > 0.01
    assert np.array_equal(a, white_balance_error("kitchen"))
    assert np.abs(a - 1.0).max() < 0.15

    def wall_rgb(name: str) -> np.ndarray:
        sc = room(6.0, 6.0, camera={**QUIET, "rgb_noise": 0.0}).model_dump(by_alias=True)
        sc["arena"]["rooms"][0]["name"] = name
        cam = camera_of(Scenario.model_validate(sc))
        return shoot(cam, []).rgb[100:140, 140:180].reshape(-1, 3).mean(axis=0)

    ra, rb = wall_rgb("kitchen"), wall_rgb("bedroom")
    assert abs(ra[0] / ra[2] - rb[0] / rb[2]) > 0.01  # same light, another cast


def test_lens_blur_softens_edges_and_turning_smears() -> None:
    cam = camera_of(room(6.0, 6.0, camera={**QUIET, "rgb_noise": 0.0}))
    person = body(3.0, 3.0, math.pi, upper="black")
    still = shoot(cam, [person], t_s=0.1).rgb.astype(float)
    # Lens blur: the step from the black shirt to the wall takes more than one pixel.
    row = still[120, :, 0]
    steps = np.abs(np.diff(row))
    assert steps.max() < 0.8 * (row.max() - row.min())
    # Turning at 1 rad/s for a 10 ms exposure: about 3 px of horizontal smear.
    cam2 = camera_of(room(6.0, 6.0, camera={**QUIET, "rgb_noise": 0.0}))
    shoot(cam2, [person], pan_rad=-0.05, t_s=0.0)
    turning = shoot(cam2, [person], pan_rad=0.05, t_s=0.1).rgb.astype(float)
    sharp = shoot(camera_of(room(6.0, 6.0, camera={**QUIET, "rgb_noise": 0.0})), [person],
                  pan_rad=0.05).rgb.astype(float)  # fmt: skip

    def edge_width(img: np.ndarray) -> int:
        """Pixels in transition (3-97 %) across the shirt's left edge."""
        r = img[120, 100:160, 0]
        lo, hi = r.min(), r.max()
        return int(((r > lo + 0.03 * (hi - lo)) & (r < hi - 0.03 * (hi - lo))).sum())

    assert edge_width(sharp) <= 2
    assert edge_width(turning) >= edge_width(sharp) + 2
