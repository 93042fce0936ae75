"""The camera's pixels: clothing colours, room light, depth noise, determinism, postures."""

from __future__ import annotations

import math

import numpy as np
from sim_camera_helpers import back_project, body, camera_of, patch, project, room, shoot

from executive.port import COCO18_KEYPOINTS
from sim_adapters.sim.body import ArmPose, Posture, keypoints_3d
from sim_adapters.sim.scenario.colours import COLOURS

KP = {name: i for i, name in enumerate(COCO18_KEYPOINTS)}
QUIET = {"spurious_rate": 0.0}


def torso_pixels(frame, person, half: int = 3) -> np.ndarray:  # type: ignore[no-untyped-def]
    """RGB (N, 3) of a patch at the middle of the torso (between neck and hips)."""
    kp = keypoints_3d(person)
    mid = 0.5 * (kp[KP["neck"]] + 0.5 * (kp[KP["r_hip"]] + kp[KP["l_hip"]]))
    u, v, _ = project(frame, mid)
    return patch(frame.rgb, u, v, half=half).reshape(-1, 3).astype(float)


def test_shirt_has_the_scenario_colour_in_neutral_light() -> None:
    cam = camera_of(room(6.0, 6.0, camera=QUIET))  # 5500 K, brightness 1: neutral
    for colour in ("red", "navy", "green", "yellow", "white", "black"):
        person = body(3.0, 3.0, math.pi, upper=colour)
        px = torso_pixels(shoot(cam, [person]), person, half=7)
        # The cloth's lit parts (its folds and shading darken the rest) have the colour.
        lit = px[px.sum(axis=1) >= np.quantile(px.sum(axis=1), 0.8)]
        rgb = np.median(lit, axis=0)
        assert np.abs(rgb - np.array(COLOURS[colour])).max() < 35, (colour, rgb)


def test_cloth_brightness_varies_across_the_garment() -> None:
    cam = camera_of(room(6.0, 6.0, camera={**QUIET, "rgb_noise": 0.0}))
    for colour in ("red", "white", "grey"):
        person = body(3.0, 3.0, math.pi, upper=colour)
        grey = torso_pixels(shoot(cam, [person]), person, half=7).sum(axis=1)
        spread = (np.quantile(grey, 0.9) - np.quantile(grey, 0.1)) / np.quantile(grey, 0.9)
        assert 0.08 < spread < 0.5, (colour, spread)  # folds and shading, not flat paint


def test_trousers_skin_and_hair_are_drawn_where_they_are() -> None:
    cam = camera_of(room(6.0, 6.0, camera=QUIET))
    person = body(3.5, 3.0, math.pi, upper="white", lower="blue")
    frame = shoot(cam, [person])
    kp = keypoints_3d(person)
    knee = np.median(patch(frame.rgb, *project(frame, kp[KP["r_knee"]])[:2], 1).reshape(-1, 3), 0)
    assert knee[2] > 150 and knee[0] < 40  # blue trousers
    nose = np.median(patch(frame.rgb, *project(frame, kp[KP["nose"]])[:2], 1).reshape(-1, 3), 0)
    assert nose[0] > nose[2] + 40  # skin is warm
    assert frame.keypoints.shape[0] == 1


def test_room_light_changes_brightness_and_colour_cast() -> None:
    person = body(3.0, 3.0, math.pi, upper="white")

    def mean_rgb(**light: float) -> np.ndarray:
        cam = camera_of(room(6.0, 6.0, lighting=light, camera=QUIET))
        return shoot(cam, [person]).rgb.reshape(-1, 3).mean(axis=0)

    dim = mean_rgb(brightness=0.3, colour_temperature_k=5500)
    normal = mean_rgb(brightness=1.0, colour_temperature_k=5500)
    bright = mean_rgb(brightness=1.8, colour_temperature_k=5500)
    assert dim.sum() < 0.75 * normal.sum() < 0.75 * 0.8 * bright.sum() + 1e-9
    warm = mean_rgb(brightness=1.0, colour_temperature_k=2700)
    cold = mean_rgb(brightness=1.0, colour_temperature_k=9000)
    assert warm[0] / warm[2] > 1.3 * normal[0] / normal[2]
    assert cold[0] / cold[2] < normal[0] / normal[2]


def test_a_dark_room_seen_from_a_lit_one_is_darker() -> None:
    # Two rooms side by side (x < 4 lit, x > 4 dark), open between them.
    from sim_adapters.sim.scenario.schema import Scenario

    data = {
        "name": "two_rooms",
        "arena": {
            "walls": [{"from": [0, 0], "to": [8, 0]}, {"from": [8, 0], "to": [8, 6]},
                      {"from": [8, 6], "to": [0, 6]}, {"from": [0, 6], "to": [0, 0]}],
            "rooms": [
                {"name": "lit", "polygon": [[0, 0], [4, 0], [4, 6], [0, 6]],
                 "lighting": {"brightness": 1.2}},
                {"name": "dark", "polygon": [[4, 0], [8, 0], [8, 6], [4, 6]],
                 "lighting": {"brightness": 0.2}},
            ],
        },
        "robot": {"start": [1.0, 3.0, 0.0], "camera": QUIET},
    }  # fmt: skip
    cam = camera_of(Scenario.model_validate(data))
    frame = shoot(cam, [], at=(1.0, 3.0, 0.0), tilt_rad=-0.3)
    grey = frame.rgb.astype(float).mean(axis=2)
    u, v = np.meshgrid(np.arange(100, 220, 4), np.arange(100, 240, 4))
    pts = back_project(frame, u.ravel(), v.ravel())
    on_floor = np.abs(pts[:, 2]) < 0.05
    lit, dark = on_floor & (pts[:, 0] < 3.8), on_floor & (pts[:, 0] > 4.2)
    assert lit.sum() > 50 and dark.sum() > 50
    level = grey[v.ravel(), u.ravel()]
    assert level[dark].mean() < 0.6 * level[lit].mean()


def test_depth_noise_grows_with_distance_as_k_z_squared() -> None:
    def wall_noise(distance_m: float) -> tuple[float, float]:
        width = distance_m + 1.0 + 0.06
        cam = camera_of(room(width, 6.0, camera={"depth_hole_fraction": 0.0, **QUIET}))
        frame = shoot(cam, [], at=(1.0, 3.0, 0.0))
        k = frame.intrinsics
        wall = patch(frame.depth_m, k.cx_px, k.cy_px, half=12).astype(float)
        return float(np.mean(wall)), float(np.std(wall))

    (z1, s1), (z2, s2), (z3, s3) = wall_noise(1.5), wall_noise(3.0), wall_noise(5.0)
    assert abs(z1 - 1.5) < 0.02 and abs(z3 - 5.0) < 0.05
    assert s1 < s2 < s3
    for z, s in ((z1, s1), (z2, s2), (z3, s3)):
        assert 0.8 < s / (1.5e-3 * z * z) < 1.2, (z, s)


def test_same_seed_same_frames_other_seed_other_noise() -> None:
    person = body(3.0, 3.0, math.pi)
    frames = []
    for seed in (7, 7, 8):
        cam = camera_of(room(6.0, 6.0, camera={"spurious_rate": 0.5}), seed=seed)
        frames.append([shoot(cam, [person], t_s=0.1 * i) for i in range(5)])
    same, other = frames[0], frames[2]
    for a, b in zip(same, frames[1], strict=True):
        assert np.array_equal(a.rgb, b.rgb)
        assert np.array_equal(a.depth_m, b.depth_m, equal_nan=True)
        assert np.array_equal(a.keypoints, b.keypoints)
    assert not np.array_equal(same[0].depth_m, other[0].depth_m, equal_nan=True)
    assert not np.array_equal(same[0].rgb, other[0].rgb)
    # The noise differs, the scene does not: same person, same place.
    diff = np.nanmedian(np.abs(same[0].depth_m - other[0].depth_m))
    assert diff < 0.06

    def person_of(kp: np.ndarray) -> np.ndarray:  # the real one, not a spurious detection
        return kp[int(np.argmax(kp[:, :, 2].sum(axis=1)))]

    a, b = person_of(same[0].keypoints), person_of(other[0].keypoints)
    both = (a[:, 2] > 0) & (b[:, 2] > 0)
    assert both.sum() >= 8 and np.abs(a[both, :2] - b[both, :2]).max() < 25


def test_postures_arm_poses_and_aids_render() -> None:
    from sim_adapters.sim.body import Aid

    cam = camera_of(room(6.0, 6.0, camera=QUIET))
    empty = shoot(cam, [], tilt_rad=-0.35)
    for kw in ({"posture": Posture.SITTING}, {"posture": Posture.LYING},
               {"arm": ArmPose.POINTING}, {"arm": ArmPose.RAISED_HAND},
               {"aid": Aid.WHEELCHAIR}, {"aid": Aid.WALKER}, {"aid": Aid.CRUTCH}):  # fmt: skip
        person = body(3.2, 3.0, math.pi, **kw)  # type: ignore[arg-type]
        frame = shoot(cam, [person], tilt_rad=-0.35)
        changed = np.abs(frame.depth_m - empty.depth_m) > 0.3
        assert np.nansum(changed) > 300, kw
    # A raised hand: the wrist is above the head in the image.
    kp = shoot(cam, [body(3.5, 3.0, math.pi, arm=ArmPose.RAISED_HAND)]).keypoints[0]
    raised = min(kp[KP["r_wrist"], 1] if kp[KP["r_wrist"], 2] else 999,
                 kp[KP["l_wrist"], 1] if kp[KP["l_wrist"], 2] else 999)  # fmt: skip
    assert raised < kp[KP["nose"], 1]
