"""The per-frame pipeline on simulated frames: people kept, pictures dropped, their traits."""

from __future__ import annotations

import math

import numpy as np
import pytest

from executive.port import CameraFrame
from sim_adapters.sim.body import ArmPose, Posture
from sim_adapters.sim.perception_scenes import camera_in, room_scenario, shoot, still_body
from skills.perception.camera.orientation import FourWay, wrap_rad
from skills.perception.camera.percept import PerceptionConfig, perceive_frame
from skills.perception.camera.posture import BodyPosture

PICTURE = {"name": "portrait", "kind": "picture", "at": [6.94, 5.0], "facing_rad": math.pi,
           "width_m": 0.6, "height_m": 0.8, "bottom_m": 0.9, "people_shown": 1}  # fmt: skip


def scene() -> tuple[CameraFrame, list]:  # type: ignore[type-arg]
    sc = room_scenario(7.0, 7.0, displays=[PICTURE], camera={"spurious_rate": 0.0})
    cam = camera_in(sc, seed=4)
    people = [
        still_body(5.0, 3.6, math.pi, upper="blue", lower="black", name="a"),  # facing us
        still_body(
            5.5, 2.9, math.pi / 2, upper="yellow", lower="grey", posture=Posture.SITTING, name="b"
        ),  # fmt: skip
    ]
    return shoot(cam, people, (3.5, 3.5, 0.0), t_s=0.2), people


def test_two_people_found_and_the_picture_dropped() -> None:
    frame, people = scene()
    assert frame.keypoints.shape[0] == 3  # the detector takes the portrait for a person
    found = perceive_frame(frame, PerceptionConfig(min_certainty=0.3))
    assert len(found) == 2
    # The portrait is small: seed 001's certainty alone drops it at 0.5; at 0.3 the depth
    # relief test does.
    kept = perceive_frame(frame, PerceptionConfig(min_certainty=0.3, keep_flat=True))
    assert len(kept) == 3 and sum(p.flat for p in kept) == 1
    flat = next(p for p in kept if p.flat)
    assert flat.position_xy_m == pytest.approx((6.93, 5.0), abs=0.1)
    by_x = sorted(found, key=lambda p: p.position_xy_m[1], reverse=True)  # a is at larger y
    a, b = by_x
    assert a.position_source == "rgbd" and b.position_source == "rgbd"
    # RGB-D centres: the body centre lies a few cm in front of the pose point.
    assert a.position_xy_m == pytest.approx((5.0, 3.6), abs=0.15)
    assert b.position_xy_m == pytest.approx((5.5, 2.9), abs=0.2)
    assert a.position_2d is not None and a.position_2d.xy_m == pytest.approx((5.0, 3.6), abs=0.4)
    assert a.posture is BodyPosture.STANDING and b.posture is BodyPosture.SITTING
    assert a.four_way is FourWay.TOWARD
    assert abs(wrap_rad(a.heading_rad - math.pi)) < math.radians(30)
    assert a.upper_colour is not None and a.upper_colour.basic == "blue"
    assert a.lower_colour is not None and a.lower_colour.basic == "black"
    assert b.upper_colour is not None and b.upper_colour.basic == "yellow"
    assert a.hand.value == "none"
    obs = a.observation()
    assert obs is not None and obs.posture is not None and obs.posture.value == "standing"
    assert obs.clothing is not None and obs.clothing.upper_colour == a.upper_colour.name
    # the tracker's colours: a blue shirt has b* < 0 in CIELAB, black trousers a low L*
    assert obs.upper_lab is not None and obs.upper_lab[2] < -20
    assert obs.lower_lab is not None and obs.lower_lab[0] < 30


def test_a_raised_hand_is_seen() -> None:
    cam = camera_in(room_scenario(7.0, 7.0, camera={"spurious_rate": 0.0}), seed=2)
    body = still_body(3.0, 3.5, math.pi, arm=ArmPose.RAISED_HAND)
    (p,) = perceive_frame(shoot(cam, [body], (0.5, 3.5, 0.0)))
    assert p.hand.value == "raised_hand"


def test_weak_candidates_are_dropped_and_bad_frames_refused() -> None:
    frame, _ = scene()
    weak = frame.keypoints.copy()
    weak[:, :, 2] *= 0.3
    from dataclasses import replace

    assert perceive_frame(replace(frame, keypoints=weak)) == []
    assert len(perceive_frame(frame, PerceptionConfig(max_people=1, keep_flat=True))) == 1
    with pytest.raises(ValueError, match="do not match"):
        perceive_frame(replace(frame, rgb=np.zeros((10, 10, 3), dtype=np.uint8)))
    with pytest.raises(ValueError, match="keypoints"):
        perceive_frame(replace(frame, keypoints=np.zeros((1, 17, 3), dtype=np.float32)))
    bad = frame.keypoints.copy()
    bad[0, 0, 0] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        perceive_frame(replace(frame, keypoints=bad))
