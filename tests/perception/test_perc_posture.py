"""Seed 000's posture scoring (2D, H1) with the 3D criteria, and the hand posture."""

from __future__ import annotations

import math

import numpy as np
import pytest
from perception_helpers import K, level_camera

from executive.port import Pose3D
from skills.perception.camera.coco import (
    L_ANKLE,
    L_ELBOW,
    L_HIP,
    L_KNEE,
    L_SHOULDER,
    L_WRIST,
    NECK,
    NOSE,
    R_ANKLE,
    R_ELBOW,
    R_HIP,
    R_KNEE,
    R_SHOULDER,
    R_WRIST,
)
from skills.perception.camera.hand_posture import HandPosture, WaveDetector, hand_posture
from skills.perception.camera.posture import (
    BodyPosture,
    body_posture,
    horizon_row_px,
    posture_scores,
)

H = K.cy_px  # horizon row of a level camera


def figure(points: dict[int, tuple[float, float]], conf: float = 0.8) -> np.ndarray:
    det = np.zeros((18, 3))
    for i, (u, v) in points.items():
        det[i] = (u, v, conf)
    return det


def standing(u: float = 160.0) -> np.ndarray:
    # A person 3 m away: head above the horizon, long vertical legs.
    return figure({NOSE: (u, H - 40), NECK: (u, H - 25), R_SHOULDER: (u - 12, H - 25),
                   L_SHOULDER: (u + 12, H - 25), R_HIP: (u - 5, H + 25), L_HIP: (u + 5, H + 25),
                   R_KNEE: (u - 5, H + 65), L_KNEE: (u + 5, H + 65), R_ANKLE: (u - 5, H + 105),
                   L_ANKLE: (u + 5, H + 105), R_ELBOW: (u - 14, H), R_WRIST: (u - 14, H + 22),
                   L_ELBOW: (u + 14, H), L_WRIST: (u + 14, H + 22)})  # fmt: skip


def sitting() -> np.ndarray:
    # Seated facing the camera: head just below the horizon, hips far below, thighs short.
    u = 160.0
    return figure({NOSE: (u, H + 5), NECK: (u, H + 15), R_SHOULDER: (u - 12, H + 15),
                   L_SHOULDER: (u + 12, H + 15), R_HIP: (u - 5, H + 62), L_HIP: (u + 5, H + 62),
                   R_KNEE: (u - 6, H + 70), L_KNEE: (u + 6, H + 70), R_ANKLE: (u - 6, H + 105),
                   L_ANKLE: (u + 6, H + 105)})  # fmt: skip


def lying() -> np.ndarray:
    # On the floor, seen from the side: a horizontal body well below the horizon.
    v = H + 60
    return figure({NOSE: (100, v - 5), NECK: (112, v), R_SHOULDER: (112, v - 2),
                   L_SHOULDER: (112, v + 2), R_HIP: (160, v), L_HIP: (160, v + 2),
                   R_KNEE: (200, v), L_KNEE: (200, v + 2), R_ANKLE: (240, v),
                   L_ANKLE: (240, v + 2)})  # fmt: skip


def test_the_three_postures_by_their_scores() -> None:
    assert posture_scores(standing(), H).posture is BodyPosture.STANDING
    s = posture_scores(sitting(), H)
    assert s.posture is BodyPosture.SITTING and s.sitting > s.standing
    assert posture_scores(lying(), H).posture is BodyPosture.LYING
    assert posture_scores(np.zeros((18, 3)), H).posture is BodyPosture.UNKNOWN


def test_the_horizon_follows_the_camera_tilt() -> None:
    assert horizon_row_px(K, None) == K.cy_px
    assert horizon_row_px(K, level_camera()) == pytest.approx(K.cy_px)
    t = math.radians(-20)  # looking down: the horizon moves up the image
    c, s = math.cos(t), math.sin(t)
    # optical axis forward and down; image down = (sin t', 0, -cos t) rotated with it
    rot = ((0.0, -s, c), (-1.0, 0.0, 0.0), (0.0, -c, s))
    assert horizon_row_px(K, Pose3D((0, 0, 1.25), rot)) == pytest.approx(
        K.cy_px + K.fy_px * math.tan(t)
    )


def test_depth_heights_settle_what_the_image_cannot() -> None:
    # A close-up showing only the head and shoulders, just below the horizon: 2D alone
    # cannot tell, the neck's height above the floor can.
    det = figure({NOSE: (160, H + 10), NECK: (160, H + 40), R_SHOULDER: (120, H + 45),
                  L_SHOULDER: (200, H + 45)})  # fmt: skip
    parts = np.full((18, 3), np.nan)
    for z, expected in ((1.40, BodyPosture.STANDING), (0.95, BodyPosture.SITTING),
                        (0.40, BodyPosture.LYING)):  # fmt: skip
        parts[[NECK, R_SHOULDER, L_SHOULDER]] = [[2.0, 0.0, z], [2.0, -0.2, z], [2.0, 0.2, z]]
        assert body_posture(det, K, None, parts_m=parts) is expected
    # A lying torso: neck and hips level in 3D.
    parts[[NECK, R_HIP, L_HIP]] = [[2.0, 0.0, 0.6], [2.6, -0.1, 0.6], [2.6, 0.1, 0.6]]
    assert posture_scores(lying(), H, None, parts).lying >= 5


def arms(right: tuple[tuple[float, float], tuple[float, float]]) -> np.ndarray:
    """A standing figure with the right elbow and wrist moved."""
    det = standing()
    det[R_ELBOW, :2], det[R_WRIST, :2] = right
    return det


def test_hand_postures_of_one_frame() -> None:
    sh = standing()[R_SHOULDER, :2]  # (148, H - 25); torso 50 px
    assert hand_posture(standing()) is HandPosture.NONE
    assert hand_posture(arms(((sh[0] - 5, sh[1] - 25), (sh[0] - 5, sh[1] - 50)))) is (
        HandPosture.RAISED
    )
    # Held out sideways at shoulder height.
    assert hand_posture(arms(((sh[0] - 20, sh[1]), (sh[0] - 40, sh[1] + 3)))) is (
        HandPosture.POINTING
    )
    # Pointing at the camera: foreshortened, but the elbow is level with the shoulder.
    assert hand_posture(arms(((sh[0] - 2, sh[1] + 4), (sh[0] - 3, sh[1] + 6)))) is (
        HandPosture.POINTING
    )
    assert hand_posture(lying()) is HandPosture.NONE  # arms of a lying body are not judged


def test_waving_needs_several_frames_of_a_swinging_raised_hand() -> None:
    sh = standing()[R_SHOULDER, :2]
    wave, still = WaveDetector(), WaveDetector()
    out_w, out_s = [], []
    for i in range(10):
        swing = 15.0 * math.sin(2 * math.pi * 2.0 * 0.1 * i + 0.3)  # 2 Hz seen at 10 Hz
        out_w.append(
            wave.update(arms(((sh[0] - 20, sh[1] - 10), (sh[0] - 20 + swing, sh[1] - 35))))
        )
        out_s.append(still.update(arms(((sh[0] - 5, sh[1] - 25), (sh[0] - 5, sh[1] - 50)))))
    assert out_w[0] is HandPosture.RAISED  # one frame cannot tell
    assert out_w[-1] is HandPosture.WAVING and out_s[-1] is HandPosture.RAISED
    wave.reset()
    assert wave.update(standing()) is HandPosture.NONE
    with pytest.raises(ValueError, match="min_frames"):
        WaveDetector(window=3, min_frames=5)
