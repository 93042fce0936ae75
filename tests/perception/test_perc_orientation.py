"""Seed 001's four-way head rule and seed 000's continuous orientation (eq. 1)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from skills.perception.camera.coco import L_EAR, L_EYE, L_SHOULDER, NOSE, R_EAR, R_EYE, R_SHOULDER
from skills.perception.camera.orientation import (
    FourWay,
    continuous_relative_rad,
    four_way,
    four_way_of,
    front_seen,
    heading_in_map,
    line_of_sight_rad,
    side_balance,
)


def head(**conf: float) -> np.ndarray:
    """A detection with the named keypoints at the given confidences; shoulders in frontal
    order (the person's right shoulder at the image's left) unless ``back=1``."""
    idx = {"nose": NOSE, "r_eye": R_EYE, "l_eye": L_EYE, "r_ear": R_EAR, "l_ear": L_EAR,
           "r_sh": R_SHOULDER, "l_sh": L_SHOULDER}  # fmt: skip
    back = conf.pop("back", 0.0)
    det = np.zeros((18, 3))
    det[:, :2] = 150.0
    det[R_SHOULDER, 0], det[L_SHOULDER, 0] = (180.0, 120.0) if back else (120.0, 180.0)
    for name, c in conf.items():
        det[idx[name], 2] = c
    return det


@pytest.mark.parametrize(
    ("conf", "expected"),
    [
        ({"r_eye": 0.8, "l_eye": 0.8, "r_ear": 0.1, "l_ear": 0.1}, FourWay.TOWARD),
        ({"l_eye": 0.7, "l_ear": 0.6}, FourWay.LEFT),
        ({"l_ear": 0.6}, FourWay.LEFT),  # the seed's example: just the left ear
        ({"r_eye": 0.5}, FourWay.RIGHT),
        ({}, FourWay.BACKWARD),  # none of the four: heading backward
        ({"r_ear": 0.2, "l_ear": 0.25}, FourWay.BACKWARD),  # faint ears are absent
        ({"r_ear": 0.5, "l_ear": 0.5}, FourWay.BACKWARD),  # both ears, no eye
        ({"r_eye": 0.6, "l_ear": 0.4}, FourWay.RIGHT),  # mixed: the stronger side
    ],
)
def test_four_way_rule(conf: dict[str, float], expected: FourWay) -> None:
    assert four_way(head(**conf)) is expected


def test_four_way_sectors_and_their_angles() -> None:
    assert four_way_of(math.pi) is FourWay.TOWARD and four_way_of(-2.5) is FourWay.TOWARD
    assert four_way_of(0.3) is FourWay.BACKWARD
    assert four_way_of(1.2) is FourWay.LEFT and four_way_of(-1.2) is FourWay.RIGHT
    for c in FourWay:
        assert four_way_of(c.relative_rad) is c


def test_side_balance_is_eq_1_over_face_and_shoulders() -> None:
    det = head(nose=0.9, r_eye=0.8, l_eye=0.4, r_ear=0.6, r_sh=0.8, l_sh=0.6)
    assert side_balance(det) == pytest.approx((2.2 - 1.0) / 3.2)
    det[NOSE, 2] = 0.1  # the nose is not part of the balance
    assert side_balance(det) == pytest.approx((2.2 - 1.0) / 3.2)
    assert side_balance(head()) == 0.0


@pytest.mark.parametrize(("psi", "front", "expected"), [(0.12, True, 3.33), (0.6, False, -0.94),
                                                        (0.01, True, 3.16)])  # fmt: skip
def test_seed_000_examples(psi: float, front: bool, expected: float) -> None:
    # Right/left sums chosen to give the slide's psi; front from the nose or the shoulders.
    r, lft = 1.0 + psi, 1.0 - psi
    det = head(r_sh=r, l_sh=lft, back=0.0 if front else 1.0)
    assert side_balance(det) == pytest.approx(psi)
    assert front_seen(det) is front
    # The slide's angles are in [0, 2 pi); ours are wrapped to (-pi, pi].
    got = continuous_relative_rad(det)
    assert math.isclose(math.remainder(got - expected, 2 * math.pi), 0.0, abs_tol=0.01)


def test_front_from_the_nose_beats_the_shoulders() -> None:
    assert front_seen(head(nose=0.6, r_sh=0.8, l_sh=0.8, back=1.0))
    assert not front_seen(head(r_sh=0.8, l_sh=0.8, back=1.0))
    assert not front_seen(head())  # nothing to tell: back


def test_relative_heading_into_the_map() -> None:
    los = line_of_sight_rad((1.0, 1.0), (1.0, 3.0))  # the person is north of the camera
    assert los == pytest.approx(math.pi / 2)
    assert heading_in_map(math.pi, los) == pytest.approx(-math.pi / 2)  # facing the camera
    assert heading_in_map(FourWay.LEFT.relative_rad, los) == pytest.approx(math.pi)


def test_heading_from_the_3d_shoulder_line_takes_its_side_from_the_face() -> None:
    from skills.perception.camera.orientation import shoulder_heading_rad

    parts = np.full((18, 3), np.nan)
    parts[R_SHOULDER], parts[L_SHOULDER] = (3.0, -0.2, 1.4), (3.0, 0.2, 1.4)  # across +x
    facing_us = head(nose=0.8, r_eye=0.7, l_eye=0.7, r_sh=0.8, l_sh=0.8)
    away = head(r_sh=0.8, l_sh=0.8, back=1.0)
    cam = (0.0, 0.0)
    assert shoulder_heading_rad(facing_us, parts, cam) == pytest.approx(math.pi)
    assert shoulder_heading_rad(away, parts, cam) == pytest.approx(0.0)
    # A left/right swap of the labels does not turn the answer round.
    swapped = parts.copy()
    swapped[[R_SHOULDER, L_SHOULDER]] = parts[[L_SHOULDER, R_SHOULDER]]
    assert shoulder_heading_rad(facing_us, swapped, cam) == pytest.approx(math.pi)
    # Turned 30 deg: the shoulder line turns with the person.
    c, s = math.cos(math.radians(30)), math.sin(math.radians(30))
    turned = parts.copy()
    turned[R_SHOULDER, :2], turned[L_SHOULDER, :2] = (3 + 0.2 * s, -0.2 * c), (3 - 0.2 * s, 0.2 * c)
    got = shoulder_heading_rad(facing_us, turned, cam)
    assert got is not None and math.degrees(got) == pytest.approx(-150.0)
    # Not usable: a weak shoulder, a missing depth, an implausible span.
    weak = facing_us.copy()
    weak[L_SHOULDER, 2] = 0.2
    assert shoulder_heading_rad(weak, parts, cam) is None
    hole = parts.copy()
    hole[L_SHOULDER] = np.nan
    assert shoulder_heading_rad(facing_us, hole, cam) is None
    wide = parts.copy()
    wide[L_SHOULDER, 1] = 1.5
    assert shoulder_heading_rad(facing_us, wide, cam) is None
