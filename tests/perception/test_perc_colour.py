"""Clothing colour: regions from keypoints, colour constancy, k-means on hue, colour names."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from skills.perception.camera.coco import (
    L_ELBOW,
    L_HIP,
    L_KNEE,
    L_SHOULDER,
    L_WRIST,
    NECK,
    R_ELBOW,
    R_HIP,
    R_KNEE,
    R_SHOULDER,
    R_WRIST,
)
from skills.perception.colour.clothing_colour import dominant_hsv, region_colour
from skills.perception.colour.clothing_regions import clothing_regions
from skills.perception.colour.colour_constancy import (
    ROOM_REFLECTANCE,
    SCENE_REFLECTANCE,
    corrected,
    correction_gain,
    illuminant,
    people_boxes_px,
)
from skills.perception.colour.colour_names import BASIC_COLOURS, basic_name, fine_name, name_colour


@pytest.mark.parametrize(
    ("hsv", "name"),
    [
        ((240, 1.0, 1.0), "blue"),
        ((240, 1.0, 0.3), "dark blue"),
        ((0, 0.0, 0.05), "black"),
        ((30, 0.03, 0.9), "white"),
        ((200, 0.02, 0.5), "grey"),
        ((200, 0.02, 0.35), "dark grey"),
        ((0, 0.745, 0.647), "brown"),
        ((350, 0.25, 1.0), "pink"),
        ((39, 1.0, 1.0), "orange"),
        ((60, 1.0, 1.0), "yellow"),
        ((120, 1.0, 0.5), "green"),
        ((300, 1.0, 0.5), "purple"),
        ((0, 1.0, 1.0), "red"),
        ((120, 0.4, 0.95), "light green"),
        ((25, 0.8, 0.4), "brown"),
    ],
)
def test_colour_names(hsv: tuple[float, float, float], name: str) -> None:
    assert name_colour(*hsv).name == name
    assert basic_name(*hsv)[0] in BASIC_COLOURS


def test_fine_names_are_the_nearest_css_colour() -> None:
    assert fine_name((0, 0, 128)) == "navy"
    assert fine_name((250, 5, 5)) == "red"
    assert fine_name((0, 120, 125)) == "teal"
    assert name_colour(240, 1.0, 0.5).fine == "navy"


def hsv_pixels(hues_deg: list[float], s: float = 1.0, v: float = 1.0) -> np.ndarray:
    hsv = np.array([[[h, s, v] for h in hues_deg]], dtype=np.float32)
    return cv2.cvtColor(hsv, cv2.COLOR_HSV2RGB)[0]


def test_the_main_hue_cluster_wins_and_hue_wraps_at_red() -> None:
    px = np.concatenate([hsv_pixels([230, 235, 240] * 20), hsv_pixels([0] * 25)])
    h, s, v = dominant_hsv(px)
    assert 228 < h < 242 and s == pytest.approx(1.0) and v == pytest.approx(1.0)
    h, _, _ = dominant_hsv(hsv_pixels([355, 5, 358, 2] * 10))
    assert min(h, 360 - h) < 5  # red, not the cyan a plain mean of 355 and 5 would give
    assert region_colour((hsv_pixels([120] * 30, 1.0, 0.3) * 255).astype(np.uint8)).name == (
        "dark green"
    )
    with pytest.raises(ValueError, match="non-empty"):
        dominant_hsv(np.zeros((0, 3), dtype=np.uint8))


def test_grey_world_removes_a_cast_and_the_exposure() -> None:
    rng = np.random.default_rng(0)
    room = np.asarray(SCENE_REFLECTANCE)
    albedo = rng.uniform(0.1, 0.9, size=(240, 320, 3)) * room  # a furnished room's average
    albedo[:40, :40] = 0.9  # a white patch
    cast = np.array([1.3, 1.0, 0.6]) * 0.7  # a warm, dim room
    img = np.clip(albedo * cast * 255, 0, 255).astype(np.uint8)
    est = illuminant(img, p=1.0)
    assert est / est[1] == pytest.approx(room * cast / cast[1], rel=0.05)
    gain = correction_gain(img, p=1.0, target=0.5)
    out = corrected(img, gain)
    assert out.reshape(-1, 3).mean(axis=0) == pytest.approx(0.5 * room, abs=0.02)
    white = out[:40, :40].reshape(-1, 3).mean(axis=0)
    assert white / white[1] == pytest.approx([1.0, 1.0, 1.0], abs=0.03)  # neutral, not blue
    with pytest.raises(ValueError, match="non-empty"):
        illuminant(np.zeros((0, 0, 3), dtype=np.uint8))


def test_without_the_room_prior_a_white_shirt_turns_blue() -> None:
    """The known bias the prior removes: plain grey-world in a furnished (warm) room."""
    rng = np.random.default_rng(1)
    room = np.asarray(SCENE_REFLECTANCE)
    albedo = rng.uniform(0.1, 0.9, size=(120, 160, 3)) * room
    img = np.clip(albedo * 0.8 * 255, 0, 255).astype(np.uint8)  # neutral light
    white = np.full((1, 3), 230, dtype=np.uint8)
    plain = corrected(white, 0.5 / illuminant(img, p=1.0))[0]
    assert plain[2] > plain[0] * 1.08  # blue cast without the prior
    fixed = corrected(white, correction_gain(img, p=1.0, target=0.5))[0]
    assert fixed[2] == pytest.approx(fixed[0], rel=0.03)


def test_people_boxes_cover_their_keypoints_padded() -> None:
    kp = np.zeros((2, 18, 3))
    kp[0, :3] = [[100, 50, 0.9], [120, 90, 0.8], [110, 150, 0.5]]  # 100 px tall
    kp[0, 3] = [300, 10, 0.0]  # not seen: left out
    boxes = people_boxes_px(kp)
    assert boxes[0] == pytest.approx([75.0, 25.0, 145.0, 200.0])  # 0.25 h each side, 0.5 h below
    assert boxes[1] == pytest.approx([0.0, 0.0, 0.0, 0.0])  # nobody seen: an empty box


def test_the_room_estimate_leaves_the_people_out() -> None:
    """A blue-clad person filling a third of a frame under a warm light: the whole frame's
    estimate turns blue (so the correction would turn the room yellow), the estimate without
    the person's box reads the room's light (with its prior: the true cast)."""
    rng = np.random.default_rng(2)
    room = np.asarray(ROOM_REFLECTANCE)
    albedo = rng.uniform(0.1, 0.9, size=(240, 320, 3)) * room
    albedo[60:240, 100:210] = [0.05, 0.1, 0.8]  # the blue shirt and trousers
    cast = np.array([1.25, 1.0, 0.7])
    img = np.clip(albedo * cast * 0.8 * 255, 0, 255).astype(np.uint8)
    kp = np.zeros((1, 18, 3))
    kp[0, :2] = [[155, 80, 0.9], [155, 200, 0.9]]  # 120 px tall: box x 95-215, y 50-260
    kp[0, 2:4] = [[125, 90, 0.9], [185, 90, 0.9]]
    whole = correction_gain(img)
    rooms = correction_gain(img, exclude_px=people_boxes_px(kp))
    want = 1.0 / cast
    assert (rooms / rooms[1]) == pytest.approx(want / want[1], rel=0.04)
    assert (whole[2] / whole[1]) < 0.9 * (want[2] / want[1])  # the blue clothes took the blue
    # Boxes over (nearly) the whole frame: the whole frame is used.
    full = np.array([[-10.0, -10.0, 400.0, 300.0]])
    assert illuminant(img, 2.0, full) == pytest.approx(illuminant(img, 2.0))


def person() -> np.ndarray:
    det = np.zeros((18, 3))
    pts = {NECK: (100, 40), R_SHOULDER: (80, 40), L_SHOULDER: (120, 40), R_HIP: (88, 110),
           L_HIP: (112, 110), R_KNEE: (88, 160), L_KNEE: (112, 160), R_ELBOW: (74, 75),
           R_WRIST: (72, 105), L_ELBOW: (126, 75), L_WRIST: (128, 105)}  # fmt: skip
    for i, uv in pts.items():
        det[i] = (*uv, 0.8)
    return det


def test_regions_lie_on_the_torso_and_thighs_and_avoid_the_arms() -> None:
    shirt, trousers = clothing_regions(person(), (240, 320))
    v, u = np.divmod(shirt, 320)
    assert shirt.size > 200 and 40 <= v.min() and v.max() <= 110 and 80 < u.min() and u.max() < 120
    v, u = np.divmod(trousers, 320)
    assert trousers.size > 100 and v.min() > 110 and v.max() <= 165
    # An arm across the chest takes its pixels out of the shirt.
    across = person()
    across[R_ELBOW, :2], across[R_WRIST, :2] = (100, 70), (120, 70)
    crossed, _ = clothing_regions(across, (240, 320))
    assert crossed.size < shirt.size and not np.isin(70 * 320 + 110, crossed)


def test_depth_keeps_the_body_and_drops_what_is_behind() -> None:
    depth = np.full((240, 320), 4.0, dtype=np.float32)  # the wall
    depth[:, 90:111] = 2.0  # the body is narrower than the shirt polygon
    shirt, _ = clothing_regions(person(), (240, 320), depth)
    u = shirt % 320
    assert shirt.size > 50 and u.min() >= 90 and u.max() <= 110
    assert clothing_regions(np.zeros((18, 3)), (240, 320))[0].size == 0


def test_saturated_pixels_are_left_out_when_enough_others_remain() -> None:
    from skills.perception.colour.colour_constancy import unsaturated

    px = np.array([[255, 200, 0]] * 5 + [[200, 120, 0]] * 5, dtype=np.uint8)
    assert unsaturated(px).tolist() == [[200, 120, 0]] * 5
    white = np.array([[255, 255, 250]] * 9 + [[200, 200, 200]], dtype=np.uint8)
    assert unsaturated(white).shape[0] == 10  # saturated nearly everywhere: keep them all
    # A saturated white under a warm cast does not turn blue once the cast is removed.
    gain = np.array([0.8, 0.9, 1.2], dtype=np.float32)
    out = corrected(np.array([[255, 255, 200]], dtype=np.uint8), gain)[0]
    assert out[0] == pytest.approx(out[2]) and out[1] == pytest.approx(out[2])


def test_a_channel_clipped_all_over_is_named_from_the_darkest_pixels() -> None:
    """Orange (255, 165, 0) under a bright warm light: red is clipped at every shade and then
    blurred below SATURATED, green follows the shading; the plain test named it yellow."""
    from skills.perception.colour.colour_constancy import unsaturated

    rng = np.random.default_rng(2)
    shade = rng.uniform(0.42, 1.15, 400)
    red = np.minimum(255.0 * 2.6 * shade, 255.0) - rng.uniform(6, 15, 400)  # cut, then blurred
    green = np.minimum(165.0 * 1.65 * shade, 245.0)
    px = np.clip(np.stack([red, green, rng.uniform(0, 3, 400)], axis=1), 0, 255).astype(np.uint8)
    assert (px.max(axis=1) < 250).all()  # the per-pixel test sees nothing saturated
    gain = np.ones(3, dtype=np.float32)
    assert region_colour(corrected(px, gain)).basic == "yellow"  # the bias
    kept = unsaturated(px)
    assert kept.shape[0] == pytest.approx(100, abs=5)
    assert kept[:, 1].max() <= np.percentile(px[:, 1], 26)  # the darkest quarter
    assert region_colour(corrected(kept, gain)).basic == "orange"


def test_trousers_named_like_the_shirt_give_way_to_their_second_cluster() -> None:
    shirt = region_colour(hsv_pixels([120] * 40, 1.0, 0.6))
    assert shirt.basic == "green"
    band = np.concatenate([hsv_pixels([120] * 55, 1.0, 0.6), hsv_pixels([0] * 45, 1.0, 0.6)])
    assert region_colour(band).basic == "green"  # the band caught the shirt's hem
    assert region_colour(band, unlike=shirt).basic == "red"
    # A same-colour outfit with a few stray pixels (under SECOND_SHARE) stays as it is.
    same = np.concatenate([hsv_pixels([120] * 90, 1.0, 0.6), hsv_pixels([0] * 10, 1.0, 0.6)])
    assert region_colour(same, unlike=shirt).basic == "green"


def test_the_clipped_channel_count_agrees_with_the_percentile() -> None:
    """unsaturated() counts pixels below CLIPPED_LEVEL before taking the 10th percentile: on
    regions around the boundary (any size, channels near the level) it keeps what the
    percentile alone keeps."""
    from skills.perception.colour.colour_constancy import CLIPPED_LEVEL, unsaturated

    def by_percentile(px: np.ndarray) -> np.ndarray:
        clipped = np.percentile(px, 10, axis=0) >= CLIPPED_LEVEL
        if clipped.any() and not clipped.all():
            rest = px[:, ~clipped].sum(axis=1, dtype=np.int32)
            dark = px[rest <= np.percentile(rest, 25.0)]
            if dark.shape[0] >= 10:
                return dark
        ok = px.max(axis=1) < 250
        return px[ok] if ok.sum() >= max(1, 0.25 * px.shape[0]) else px

    rng = np.random.default_rng(5)
    clipped_seen = 0
    for n in list(range(10, 40)) + [57, 200, 1001]:
        for _ in range(8):
            share = rng.uniform(0.0, 0.25)
            red = np.where(rng.random(n) < share, rng.integers(200, 230, n), 230)
            red = np.minimum(red + rng.integers(0, 3, n), 255)
            px = np.stack([red, rng.integers(0, 256, n), rng.integers(0, 200, n)], axis=1)
            px = px.astype(np.uint8)
            clipped_seen += np.percentile(px[:, 0], 10) >= CLIPPED_LEVEL
            assert np.array_equal(unsaturated(px), by_percentile(px))
    assert clipped_seen > 20  # both sides of the boundary were tried


def seated_profile() -> np.ndarray:
    """A seated person seen from the side: hips overlapping, thighs toward the camera's
    right, the forearm lying along the thigh with the hand on the knee."""
    det = np.zeros((18, 3))
    pts = {NECK: (100, 40), R_SHOULDER: (100, 42), L_SHOULDER: (102, 42), R_HIP: (100, 110),
           L_HIP: (102, 110), R_KNEE: (150, 112), L_KNEE: (152, 112), R_ELBOW: (104, 100),
           R_WRIST: (130, 108)}  # fmt: skip
    for i, uv in pts.items():
        det[i] = (*uv, 0.8)
    return det


def test_a_seated_profiles_hand_on_the_lap_is_not_named_as_the_trousers() -> None:
    """In profile the hips overlap, so an arm mask as wide as their distance (2 px) left the
    forearm and hand on the thigh in the trouser band; at least a fifth of the torso wide it
    takes them out, and a band the arm all but hides is not named at all."""
    from skills.perception.colour.clothing_regions import MIN_ARM

    _, trousers = clothing_regions(seated_profile(), (240, 320))
    v, u = np.divmod(trousers, 320)
    wrist_to_hand = (np.abs(v - 109) <= 0.5 * MIN_ARM * 70 - 1) & (u >= 128) & (u <= 140)
    assert trousers.size > 0 and not wrist_to_hand.any()
    # The forearm along the whole thigh: what is left is slivers, under min_share.
    covered = seated_profile()
    covered[R_ELBOW, :2], covered[R_WRIST, :2] = (108, 110), (138, 111)
    assert clothing_regions(covered, (240, 320))[1].size == 0
