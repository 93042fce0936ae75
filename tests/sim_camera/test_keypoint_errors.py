"""The pose network's mistakes, one test per mode: left/right swaps by view, joints lost at
the border and under occlusion, merged and split skeletons, false people on chairs, coats
and pictures, confidence lost to motion blur. Rates are those of docs/simulator.md."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
from sim_camera_helpers import body, camera_of, project, room, shoot

from executive.port import COCO18_KEYPOINTS
from sim_adapters.sim.body import keypoints_3d
from sim_adapters.sim.sensors.keypoint_errors import border_factor, swap_probability

KP = {name: i for i, name in enumerate(COCO18_KEYPOINTS)}
QUIET = {"spurious_rate": 0.0}


def truth_px(frame, person) -> np.ndarray:  # type: ignore[no-untyped-def]
    """True pixels (18, 2) of a person's keypoints."""
    return np.array([project(frame, p)[:2] for p in keypoints_3d(person)])


def swap_kind(det: np.ndarray, truth: np.ndarray) -> str:
    """'none', 'body' or 'legs': which left/right pairs sit at their mirror's true pixel."""

    def swapped(r: int, l_: int) -> bool:
        if det[r, 2] == 0 or det[l_, 2] == 0:
            return False
        own = np.hypot(*(det[r, :2] - truth[r])) + np.hypot(*(det[l_, :2] - truth[l_]))
        other = np.hypot(*(det[r, :2] - truth[l_])) + np.hypot(*(det[l_, :2] - truth[r]))
        return bool(other < own)

    arms = swapped(KP["r_shoulder"], KP["l_shoulder"])
    legs = swapped(KP["r_ankle"], KP["l_ankle"]) or swapped(KP["r_hip"], KP["l_hip"])
    return "body" if arms else ("legs" if legs else "none")


def swap_rate(facing_rad: float, frames: int = 150) -> tuple[float, float]:
    """(swap rate, share of legs-only swaps) for one person 2.5 m ahead."""
    cam = camera_of(room(6.0, 6.0, camera=QUIET))
    cam.detector.config = replace(cam.detector.config, split_base=0.0)
    person = body(3.5, 3.0, facing_rad)
    kinds = []
    for i in range(frames):
        frame = shoot(cam, [person], t_s=0.1 * i)
        assert frame.keypoints.shape[0] == 1
        kinds.append(swap_kind(frame.keypoints[0], truth_px(frame, person)))
    n_swap = sum(k != "none" for k in kinds)
    return n_swap / frames, kinds.count("legs") / max(n_swap, 1)


def test_swap_probability_rises_from_front_to_side_to_back() -> None:
    p = swap_probability(np.array([0.0, 30.0, 60.0, 90.0, 135.0, 180.0]), 0.02, 0.1, 0.3)
    assert np.allclose(p, [0.02, 0.02, 0.06, 0.1, 0.2, 0.3])


def test_left_right_swaps_are_rare_facing_the_camera_and_common_from_behind() -> None:
    front, _ = swap_rate(math.pi)
    side, _ = swap_rate(math.pi / 2)
    back, legs_share = swap_rate(0.0)
    assert front < 0.06
    assert 0.04 < side < 0.2
    assert 0.2 < back < 0.42
    assert front < side < back
    assert 0.2 < legs_share < 0.65  # 40 % of the swaps exchange the legs only


def test_no_swaps_without_mistakes() -> None:
    cam = camera_of(room(6.0, 6.0, camera=QUIET), mistakes=False)
    person = body(3.5, 3.0, 0.0)
    for i in range(30):
        frame = shoot(cam, [person], t_s=0.1 * i)
        assert swap_kind(frame.keypoints[0], truth_px(frame, person)) == "none"


def test_keypoints_at_the_image_border_are_often_lost() -> None:
    f = border_factor(np.array([0.0, 4.0, 9.6, 160.0]), np.full(4, 120.0), 320, 240, 9.6, 0.35)
    assert f[0] < 0.4 and 0.55 < f[1] < 0.7 and f[2] == 1.0 and f[3] == 1.0
    # A person at the image's right border: the keypoints within 5 px of it are weaker (and
    # more often missing) than the same keypoints away from it.
    cam = camera_of(room(6.0, 6.0, camera=QUIET))
    person = body(3.0, 3.0, math.pi)
    centre_cam = camera_of(room(6.0, 6.0, camera=QUIET))  # (its own: no pan, no motion blur)
    clean = camera_of(room(6.0, 6.0, camera=QUIET), mistakes=False)
    pan = 0.45  # left leg and ear 4-5 px inside the right border
    near, away, near_clean = [], [], []
    for i in range(40):
        at_border = shoot(cam, [person], pan_rad=pan, t_s=0.1 * i)
        centred = shoot(centre_cam, [person], t_s=0.1 * i)
        ref = shoot(clean, [person], pan_rad=pan, t_s=0.1 * i)
        truth = truth_px(at_border, person)
        edge = (truth[:, 0] > 314.5) & (truth[:, 0] < 319.5)
        assert edge.sum() >= 2
        for kp, out in ((at_border, near), (centred, away), (ref, near_clean)):
            det = kp.keypoints[int(np.argmax(kp.keypoints[:, :, 2].sum(1)))]
            out.append(det[edge, 2])
    assert np.mean(near) < 0.75 * np.mean(away)
    assert np.mean(near) < 0.75 * np.mean(near_clean)


def test_hidden_keypoints_are_mostly_lost_and_guessed_weakly() -> None:
    cabinet = {"name": "cabinet", "kind": "cabinet", "room": "room", "height_m": 1.15,
               "footprint": {"centre": [2.4, 3.0], "size": [0.4, 1.2]}}  # fmt: skip
    cam = camera_of(room(6.0, 6.0, furniture=[cabinet], camera=QUIET))
    cam.detector.config = replace(cam.detector.config, split_base=0.0)
    person = body(3.2, 3.0, math.pi)
    lower = [KP[n] for n in ("r_hip", "l_hip", "r_knee", "l_knee", "r_ankle", "l_ankle")]
    conf = np.array([shoot(cam, [person], t_s=0.1 * i).keypoints[0, lower, 2] for i in range(60)])
    reported = conf > 0
    assert 0.15 < reported.mean() < 0.45  # 30 % guessed
    assert conf[reported].max() <= 0.36  # and weakly


def test_overlapping_people_get_merged_and_split_skeletons() -> None:
    cam = camera_of(room(6.0, 6.0, camera=QUIET))
    # Two people facing the camera, the second half hidden behind the first.
    people = [body(3.0, 3.0, math.pi, name="front"),
              body(4.0, 3.45, math.pi, upper="green", name="behind")]  # fmt: skip
    frames, merges, splits, legs_only = 200, 0, 0, 0
    mixed = 0  # detections with keypoints at both people's true pixels
    for i in range(frames):
        frame = shoot(cam, people, t_s=0.1 * i)
        err = cam.detector.last_errors
        merges += err["merges"]
        splits += err["splits"]
        ta, tb = truth_px(frame, people[0]), truth_px(frame, people[1])
        for det in frame.keypoints:
            ok = det[:, 2] > 0
            da = np.hypot(*(det[:, :2] - ta).T) < 6
            db = np.hypot(*(det[:, :2] - tb).T) < 6
            only_a, only_b = ok & da & ~db, ok & db & ~da
            mixed += int(only_a.sum() >= 3 and only_b.sum() >= 1)
            legs_only += int(ok.sum() >= 4 and not ok[[KP["neck"], KP["nose"]]].any())
    assert 0.04 < merges / frames < 0.3
    assert mixed >= 0.5 * merges  # a merged skeleton has the other person's limb
    assert 0.03 < splits / frames < 0.3
    assert legs_only >= 0.5 * splits  # a split leaves a skeleton of legs alone
    # People apart are never merged, and rarely split (the base rate).
    apart = [body(3.0, 2.0, math.pi, name="a"), body(3.0, 4.0, math.pi, name="b")]
    merges = splits = 0
    for i in range(100):
        shoot(cam, apart, t_s=0.1 * i)
        merges += cam.detector.last_errors["merges"]
        splits += cam.detector.last_errors["splits"]
    assert merges == 0 and splits <= 6


def clutter_room() -> dict:  # type: ignore[type-arg]
    chair = {
        "name": "chair",
        "kind": "chair",
        "room": "room",
        "height_m": 0.9,
        "legs": True,
        "footprint": {"centre": [3.5, 2.0], "size": [0.45, 0.45]},
        "seats": [{"id": "s", "at": [3.5, 2.0], "facing_rad": math.pi}],
    }
    coat = {
        "name": "coat_stand",
        "kind": "other",
        "room": "room",
        "height_m": 1.75,
        "footprint": {"centre": [3.8, 4.0], "size": [0.4, 0.4]},
    }
    picture = {
        "name": "art",
        "kind": "picture",
        "at": [5.94, 3.0],
        "facing_rad": math.pi,
        "width_m": 0.6,
        "height_m": 0.8,
        "bottom_m": 1.0,
        "people_shown": 0,
    }
    return {"furniture": [chair, coat], "displays": [picture]}  # fmt: skip


def test_false_people_on_chairs_coats_and_pictures_are_skeleton_shaped() -> None:
    cam = camera_of(room(6.0, 6.0, camera=QUIET, **clutter_room()))
    cam.detector.config = replace(
        cam.detector.config, false_positive_rates=(("chair", 0.3), ("coat", 0.3), ("display", 0.3))
    )
    kinds = {a.kind for a in cam.detector.anchors}
    assert kinds == {"chair", "coat", "display"}
    on, both_frames, n, conf, where = [], 0, 300, [], set()
    previous = None
    states = []
    for i in range(n):
        frame = shoot(cam, [], t_s=0.1 * i)
        states.append(cam.detector._anchor_on.copy())
        k = frame.keypoints.shape[0]
        on.append(k)
        if previous is not None and previous > 0 and k > 0:
            both_frames += 1
        previous = k
        for det in frame.keypoints:
            ok = det[:, 2] > 0
            assert ok.sum() >= 4  # several keypoints in a body layout, not scatter
            assert not ok[[KP["r_ankle"], KP["l_ankle"]]].any()
            conf.append(float(det[ok, 2].mean()))
            where.add(int(det[ok, 0].mean() // 40))
            if ok[KP["neck"]] and ok[KP["r_hip"]]:
                assert det[KP["neck"], 1] < det[KP["r_hip"], 1]  # neck above the hips
    mean_count = float(np.mean(on))
    # Three anchors firing 30 % of the time; a firing is reported only if it passes the
    # detector's thresholds (the small picture 5 m away rarely does).
    assert 0.3 < mean_count < 0.9
    assert len(where) >= 3  # on the chair, the coat stand and the picture
    # Persistent like a real network's: an object firing stays on with probability 0.6
    # (its long-run share 0.3), so a false person tends to stay the next frame.
    st = np.array(states)
    stay = (st[1:] & st[:-1]).sum() / st[:-1].sum()
    assert 0.5 < stay < 0.7 and 0.24 < st.mean() < 0.36
    with_any = sum(c > 0 for c in on)
    assert both_frames / max(1, with_any) > with_any / n + 0.05
    conf_a = np.array(conf)
    assert 0.2 < conf_a.mean() < 0.5 and (conf_a > 0.5).mean() < 0.35


def test_false_people_at_the_default_rates_are_rare() -> None:
    cam = camera_of(room(6.0, 6.0, camera=QUIET, **clutter_room()))
    count = sum(shoot(cam, [], t_s=0.1 * i).keypoints.shape[0] for i in range(400))
    assert 10 < count < 80  # firing 0.03 + 0.08 + 0.03 per frame, most of it reported
    clean = camera_of(room(6.0, 6.0, camera=QUIET, **clutter_room()), mistakes=False)
    assert sum(shoot(clean, [], t_s=0.1 * i).keypoints.shape[0] for i in range(50)) == 0


def test_confidence_falls_with_motion_blur() -> None:
    def mean_conf(pan_rate: float, brightness: float = 1.0) -> float:
        light = {"brightness": brightness}
        cam = camera_of(room(6.0, 6.0, lighting=light, camera=QUIET))
        cam.detector.config = replace(cam.detector.config, split_base=0.0, swap_front=0.0)
        person = body(3.0, 3.0, math.pi)
        out = []
        for i in range(20):
            pan = pan_rate * 0.1 * ((i % 2) - 0.5)  # back and forth at pan_rate [rad/s]
            kp = shoot(cam, [person], pan_rad=pan, t_s=0.1 * i).keypoints
            if i > 0:
                out.append(float(kp[0, kp[0, :, 2] > 0, 2].mean()))
        return float(np.mean(out))

    still, panning = mean_conf(0.0), mean_conf(1.0)  # 1 rad/s: about 30 px of motion
    assert panning < still - 0.15
    dark_pan = mean_conf(1.0, brightness=0.5)  # twice the exposure
    assert dark_pan < panning - 0.05
