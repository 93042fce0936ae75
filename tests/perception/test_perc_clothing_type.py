"""Clothing type from the keypoint regions: painted people with known garments, and the
simulator's people in every sleeve and bottom kind."""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest

from sim_adapters.sim.perception_scenes import camera_in, room_scenario, shoot, still_body
from skills.perception.camera.coco import (
    L_ANKLE,
    L_EAR,
    L_ELBOW,
    L_EYE,
    L_HIP,
    L_KNEE,
    L_SHOULDER,
    L_WRIST,
    NECK,
    NOSE,
    R_ANKLE,
    R_EAR,
    R_ELBOW,
    R_EYE,
    R_HIP,
    R_KNEE,
    R_SHOULDER,
    R_WRIST,
)
from skills.perception.camera.description import describe_sentence, fuse_description
from skills.perception.camera.percept import PerceptionConfig, perceive_frame
from skills.perception.clothing.clothing_type import clothing_type
from skills.perception.clothing.garment_words import garment_word
from skills.perception.clothing.limb_pixels import band_pixels, skin_share
from skills.perception.colour.clothing_regions import clothing_regions

SKIN, RED, BLUE, BG = (224, 172, 140), (200, 30, 30), (30, 40, 160), (120, 120, 120)
POINTS = {NOSE: (160, 40), NECK: (160, 60), R_SHOULDER: (140, 62), L_SHOULDER: (180, 62),
          R_ELBOW: (132, 95), R_WRIST: (128, 125), L_ELBOW: (188, 95), L_WRIST: (192, 125),
          R_HIP: (150, 130), L_HIP: (170, 130), R_KNEE: (148, 175), L_KNEE: (172, 175),
          R_ANKLE: (147, 220), L_ANKLE: (173, 220), R_EYE: (155, 37), L_EYE: (165, 37),
          R_EAR: (150, 40), L_EAR: (170, 40)}  # fmt: skip


def _keypoints(hidden: tuple[int, ...] = ()) -> np.ndarray:
    kp = np.zeros((18, 3))
    for i, (u, v) in POINTS.items():
        kp[i] = (u, v, 0.0 if i in hidden else 0.9)
    return kp


def _painted(
    sleeves: str, bottom: str, shirt: tuple[int, int, int] = RED, scale: float = 1.0
) -> tuple[np.ndarray, np.ndarray]:
    """A front view of a person painted in flat colours, and their keypoints (scaled about
    the image's top-left corner by ``scale``)."""
    img = np.zeros((240, 320, 3), dtype=np.uint8)
    img[:] = BG
    p = {i: (round(u * scale), round(v * scale)) for i, (u, v) in POINTS.items()}
    s = max(1, round(scale))

    def line(a: int, b: int, colour: tuple[int, int, int], width: int) -> None:
        cv2.line(img, p[a], p[b], colour, max(1, round(width * scale)))

    if bottom == "skirt":
        poly = np.array([(138, 128), (182, 128), (196, 176), (124, 176)], dtype=np.float64)
        cv2.fillConvexPoly(img, np.rint(poly * scale).astype(np.int32), BLUE)
    for hip, knee, ankle in ((R_HIP, R_KNEE, R_ANKLE), (L_HIP, L_KNEE, L_ANKLE)):
        line(hip, knee, BLUE, 14)
        line(knee, ankle, BLUE if bottom == "trousers" else SKIN, 10)
    torso = np.array([p[R_SHOULDER], p[L_SHOULDER], p[L_HIP], p[R_HIP]], dtype=np.int32)
    cv2.fillConvexPoly(img, torso, shirt)
    for sh, el, wr in ((R_SHOULDER, R_ELBOW, R_WRIST), (L_SHOULDER, L_ELBOW, L_WRIST)):
        line(sh, el, shirt, 10)
        line(el, wr, SKIN if sleeves == "short" else shirt, 8)
        hand_end = (2 * p[wr][0] - p[el][0], 2 * p[wr][1] - p[el][1])
        cv2.line(img, p[wr], hand_end, SKIN, 8 * s)
    cv2.circle(img, p[NOSE], round(14 * scale), SKIN, -1)
    kp = _keypoints()
    kp[:, :2] *= scale
    return img, kp


def _type(img: np.ndarray, kp: np.ndarray) -> tuple[str, str]:
    shirt, _ = clothing_regions(kp, img.shape[:2])
    t = clothing_type(kp, img, shirt_px=shirt)
    return t.sleeves.kind, t.bottom.kind


@pytest.mark.parametrize("sleeves", ["long", "short"])
@pytest.mark.parametrize("bottom", ["trousers", "shorts", "skirt"])
def test_painted_people_get_their_garment_kinds(sleeves: str, bottom: str) -> None:
    assert _type(*_painted(sleeves, bottom)) == (sleeves, bottom)


def test_a_shirt_of_the_skin_colour_leaves_the_sleeves_unknown() -> None:
    img, kp = _painted("short", "trousers", shirt=(222, 170, 142))
    assert _type(img, kp) == ("unknown", "trousers")


def test_hidden_or_tiny_limbs_are_unknown() -> None:
    img, kp = _painted("short", "shorts")
    hidden = kp.copy()
    hidden[[R_WRIST, L_WRIST, R_ANKLE, L_ANKLE], 2] = 0.0
    assert _type(img, hidden) == ("unknown", "unknown")
    small_img, small_kp = _painted("short", "shorts", scale=0.15)  # a torso of ~10 px
    assert _type(small_img, small_kp) == ("unknown", "unknown")


def test_skin_share_counts_only_pixels_near_either_colour() -> None:
    skin, cloth = np.array([70.0, 10.0, 20.0]), np.array([40.0, 60.0, 40.0])
    px = np.array([[71.0, 11.0, 19.0], [69.0, 9.0, 22.0], [41.0, 59.0, 41.0], [0.0, -80.0, -80.0]])
    share, n = skin_share(px, skin, cloth, max_distance=30.0)
    assert n == 3 and share == pytest.approx(2 / 3)
    assert math.isnan(skin_share(px[:0], skin, cloth, 30.0)[0])
    band = band_pixels(np.array([10.0, 10.0]), np.array([10.0, 30.0]), 0.0, 1.0, 2.0, (40, 40))
    ys, xs = np.divmod(band, 40)
    assert 8 <= xs.min() and xs.max() <= 12 and ys.min() >= 7 and ys.max() <= 33


def test_garment_words() -> None:
    assert garment_word("short", "upper") == "short-sleeved"
    assert garment_word("skirt", "lower") == "skirt" and garment_word(None, "lower") is None
    with pytest.raises(ValueError, match="unknown lower garment kind 'kilt'"):
        garment_word("kilt", "lower")


KINDS = [("long", "trousers"), ("short", "shorts"), ("short", "skirt"), ("long", "skirt"),
         ("short", "trousers")]  # fmt: skip


@pytest.fixture(scope="module")
def sim_people() -> list[object]:
    """Five people 3 m from the camera, facing it, one of each garment pair; several
    frames of them (the sensor noise differs)."""
    sensor = camera_in(room_scenario(8.0, 6.0), 3)
    bodies = [
        still_body(3.5, 3.0 + (i - 2) * 0.75, math.pi, upper=up, lower=lo, sleeves=sl, cut=cut,
                   skin=skin, name=f"p{i}")
        for i, ((sl, cut), up, lo, skin) in enumerate(zip(
            KINDS, ("red", "blue", "green", "white", "purple"),
            ("navy", "grey", "pink", "black", "orange"),
            ("light", "medium", "brown", "olive", "dark"), strict=True))
    ]  # fmt: skip
    frames = [shoot(sensor, bodies, (0.5, 3.0, 0.0), tilt_rad=-0.12, t_s=0.1 * (k + 1))
              for k in range(3)]  # fmt: skip
    keep = PerceptionConfig(keep_flat=True, garments=True)  # a row of five reads as flat
    return [(b, [perceive_frame(f, keep) for f in frames]) for b in bodies]


def test_simulated_people_are_told_by_their_pixels(sim_people: list[object]) -> None:
    for body, frames in sim_people:  # type: ignore[misc]
        y = body.state.y_m
        mine = []
        for percepts in frames:
            # image u grows to the robot's right, i.e. toward lower map y
            p = min(percepts, key=lambda q: abs((q.position_xy_m or (0, 1e9))[1] - y))
            assert abs(p.position_xy_m[1] - y) < 0.3
            mine.append(p)
        want = (body.params.sleeves, body.params.cut)
        seen = {(p.garments.sleeves.kind, p.garments.bottom.kind) for p in mine}
        assert seen == {want}, (want, seen)
        desc = fuse_description(mine)
        assert desc.upper_type == garment_word(want[0], "upper")
        assert desc.lower_type == garment_word(want[1], "lower")
        if want[1] != "trousers":  # the colour of shorts or a skirt is the thighs', not skin
            assert desc.lower_colour is not None and desc.lower_colour.split()[-1] in (
                "grey",
                "pink",
                "black",
                "orange",
                "red",
                "brown",
                "white",
            )
        sentence = describe_sentence(desc, name="Sam")
        assert f"{desc.upper_type} " in sentence
        assert ("skirt" in sentence) == (want[1] == "skirt")
        assert ("shorts" in sentence) == (want[1] == "shorts")
