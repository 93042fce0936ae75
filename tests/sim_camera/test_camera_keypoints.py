"""The pose-keypoint model: projection, the cues seeds 000/001 use, occlusion, pictures."""

from __future__ import annotations

import math

import numpy as np
from sim_camera_helpers import body, camera_of, patch, project, room, shoot

from executive.port import COCO18_KEYPOINTS
from sim_adapters.sim.body import keypoints_3d

KP = {name: i for i, name in enumerate(COCO18_KEYPOINTS)}
FACE = [KP["nose"], KP["r_eye"], KP["l_eye"]]
RIGHT = [KP[n] for n in ("r_eye", "r_ear", "r_shoulder")]
LEFT = [KP[n] for n in ("l_eye", "l_ear", "l_shoulder")]
CAMERA_AT = (1.0, 3.0, 0.0)  # looking along +x


def one_person(frame_kp: np.ndarray) -> np.ndarray:
    assert frame_kp.shape[0] == 1, f"expected one detection, got {frame_kp.shape[0]}"
    return frame_kp[0]


def detections_of(facing_rad: float, distance_m: float = 2.5, frames: int = 1) -> np.ndarray:
    """Detections (F, 18, 3) of one person ``distance_m`` ahead, facing ``facing_rad``."""
    cam = camera_of(room(6.0, 6.0, camera={"spurious_rate": 0.0}), mistakes=False)
    person = body(1.0 + distance_m, 3.0, facing_rad)
    return np.stack([one_person(shoot(cam, [person]).keypoints) for _ in range(frames)])


def test_person_straight_ahead_projects_to_the_centre_column_at_its_distance() -> None:
    cam = camera_of(room(6.0, 6.0, camera={"spurious_rate": 0.0}), mistakes=False)
    person = body(3.0, 3.0, math.pi)  # 2 m ahead, facing the camera
    frame = shoot(cam, [person])
    kp = one_person(frame.keypoints)
    k = frame.intrinsics
    u, v, c = kp[KP["neck"]]
    assert c > 0.5
    assert abs(u - k.cx_px) < 3.0
    # The neck's pixel is where the true neck projects (pixel noise only).
    u_true, v_true, _ = project(frame, keypoints_3d(person)[KP["neck"]])
    assert math.hypot(u - u_true, v - v_true) < 4.0
    # Its depth: 2 m minus the neck's half-depth (about 5 cm), within the noise.
    d = float(np.nanmedian(patch(frame.depth_m, u_true, v_true, 1)))
    assert 1.90 < d < 1.99


def test_seen_from_behind_no_face() -> None:
    dets = detections_of(0.0, frames=20)  # facing away from the camera
    assert (dets[:, FACE, 2] == 0.0).all()
    ears = dets[:, [KP["r_ear"], KP["l_ear"]], 2]
    assert ears.max() < 0.3  # faint at best
    # ... but the body is detected: shoulders and hips are seen from behind.
    assert (dets[:, [KP["r_shoulder"], KP["l_shoulder"], KP["r_hip"], KP["l_hip"]], 2] > 0.4).all()


def test_seen_from_the_side_only_the_near_eye_and_ear() -> None:
    # Facing +y, the person shows the camera (at lower x) their left side.
    dets = detections_of(math.pi / 2, frames=20)
    assert (dets[:, [KP["l_eye"], KP["l_ear"]], 2] > 0.3).all()
    assert (dets[:, [KP["r_eye"], KP["r_ear"]], 2] == 0.0).all()
    assert (dets[:, KP["nose"], 2] > 0.2).all()  # a profile still shows the nose
    mirrored = detections_of(-math.pi / 2, frames=20)
    assert (mirrored[:, [KP["r_eye"], KP["r_ear"]], 2] > 0.3).all()
    assert (mirrored[:, [KP["l_eye"], KP["l_ear"]], 2] == 0.0).all()


def four_way(kp: np.ndarray, threshold: float = 0.3) -> str:
    """Seed 001's orientation rule from the eyes and ears present."""
    seen = {n: kp[KP[n], 2] > threshold for n in ("r_eye", "l_eye", "r_ear", "l_ear")}
    if not any(seen.values()):
        return "backward"
    if seen["r_eye"] and seen["l_eye"]:
        return "toward"
    # Only the left side seen: the right is hidden behind the head.
    return "left" if seen["l_eye"] or seen["l_ear"] else "right"


def test_seed_001_four_way_orientation_rule_works() -> None:
    # The camera looks along +x: a person facing -x looks toward it; facing +y they turn
    # to the camera's left... and show their left side (its own left), so "left".
    for facing, expected in ((math.pi, "toward"), (0.0, "backward"), (math.pi / 2, "left"),
                             (-math.pi / 2, "right")):  # fmt: skip
        dets = detections_of(facing, frames=10)
        votes = [four_way(d) for d in dets]
        assert votes.count(expected) >= 9, (facing, votes)


def psi(kp: np.ndarray) -> float:
    """Seed 000's left/right confidence balance over face and shoulders."""
    r, l_ = float(kp[RIGHT, 2].sum()), float(kp[LEFT, 2].sum())
    return (r - l_) / (r + l_)


def test_seed_000_left_right_balance_follows_orientation() -> None:
    # Turning from facing the camera (pi) toward showing the right side (-pi/2, turned
    # through 3 pi / 4): psi grows monotonically from about 0 to clearly positive.
    turns = (math.pi, -0.75 * math.pi, -math.pi / 2)
    values = [float(np.mean([psi(d) for d in detections_of(f, frames=10)])) for f in turns]
    assert abs(values[0]) < 0.15
    assert values[0] < values[1] < values[2]
    assert values[2] > 0.4
    left = float(np.mean([psi(d) for d in detections_of(0.75 * math.pi, frames=10)]))
    assert left < -0.15


def test_confidence_falls_with_distance_and_darkness() -> None:
    near = detections_of(math.pi, 2.0, frames=10)[:, :, 2]
    cam = camera_of(
        room(14.0, 6.0, camera={"spurious_rate": 0.0, "depth_max_m": 15.0}), mistakes=False
    )
    far = np.stack([shoot(cam, [body(11.0, 3.0, math.pi)]).keypoints[0] for _ in range(10)])
    assert far[:, :, 2][far[:, :, 2] > 0].mean() < near[near > 0].mean() - 0.15
    dark = camera_of(
        room(6.0, 6.0, lighting={"brightness": 0.2}, camera={"spurious_rate": 0.0}), mistakes=False
    )
    dim = [shoot(dark, [body(3.0, 3.0, math.pi)]).keypoints for _ in range(10)]
    dim_conf = np.concatenate([d[:, :, 2].ravel() for d in dim])
    assert dim_conf[dim_conf > 0].mean() < near[near > 0].mean() - 0.2


def test_keypoints_outside_the_image_are_missing() -> None:
    dets = detections_of(math.pi, 1.2, frames=5)  # so close the feet are below the image
    assert (dets[:, [KP["r_ankle"], KP["l_ankle"]], :] == 0.0).all()
    assert (dets[:, KP["neck"], 2] > 0.5).all()
    assert (dets[:, :, 0] >= 0).all() and (dets[:, :, 0] <= 319).all()


def test_keypoints_hidden_behind_furniture() -> None:
    cabinet = {"name": "cabinet", "kind": "cabinet", "room": "room", "height_m": 1.15,
               "footprint": {"centre": [2.4, 3.0], "size": [0.4, 1.2]}}  # fmt: skip
    cam = camera_of(
        room(6.0, 6.0, furniture=[cabinet], camera={"spurious_rate": 0.0}), mistakes=False
    )
    person = body(3.2, 3.0, math.pi)
    kp = one_person(shoot(cam, [person]).keypoints)
    lower = [KP[n] for n in ("r_hip", "l_hip", "r_knee", "l_knee")]
    assert (kp[lower, 2] == 0.0).all()
    assert (kp[[KP["neck"], KP["nose"], KP["r_shoulder"], KP["l_shoulder"]], 2] > 0.4).all()


def test_person_behind_another_person_is_occluded() -> None:
    cam = camera_of(room(6.0, 6.0, camera={"spurious_rate": 0.0}), mistakes=False)
    front = body(2.8, 3.0, math.pi, name="front")
    behind = body(4.3, 3.0, math.pi, height_m=1.6, name="behind")
    both = shoot(cam, [front, behind]).keypoints
    alone = one_person(shoot(cam, [behind]).keypoints)
    seen_alone = int((alone[:, 2] > 0).sum())
    # The person behind is either not detected or shows far fewer keypoints.
    counts = sorted(int((d[:, 2] > 0).sum()) for d in both)
    assert len(counts) == 1 or counts[0] <= seen_alone // 3


def test_picture_people_have_keypoints_but_flat_depth() -> None:
    picture = {"name": "portrait", "kind": "picture", "at": [5.94, 2.2], "facing_rad": math.pi,
               "width_m": 0.6, "height_m": 0.8, "bottom_m": 0.9, "people_shown": 1}  # fmt: skip
    cam = camera_of(
        room(6.0, 6.0, displays=[picture], camera={"spurious_rate": 0.0}), mistakes=False
    )
    real = body(4.0, 3.2, math.pi)
    flat, real_ = [], []  # (std of the keypoints' depths / the depth noise there)
    for _ in range(10):
        frame = shoot(cam, [real], at=(2.5, 2.6, 0.0))
        assert frame.keypoints.shape[0] == 2  # the portrait is taken for a person too
        for det in frame.keypoints:
            ok = det[:, 2] > 0
            d = frame.depth_m[np.rint(det[ok, 1]).astype(int), np.rint(det[ok, 0]).astype(int)]
            d = d[np.isfinite(d)]
            z = float(np.median(d))
            d = d[np.abs(d - z) < 0.5]  # keypoints on the body, not beside it
            ratio = float(np.std(d)) / (1.5e-3 * z * z)
            (flat if abs(z - 3.44) < 0.1 else real_).append(ratio)
    assert len(flat) == 10 and len(real_) == 10
    assert max(flat) < 1.6  # a picture: the noise and nothing else
    assert min(real_) > 3.0  # a body has relief


def test_spurious_detections_are_rare_and_weak() -> None:
    cam = camera_of(room(6.0, 6.0))  # default rate
    counts = [shoot(cam, []).keypoints.shape[0] for _ in range(300)]
    assert 1 <= sum(counts) <= 25
    always = camera_of(room(6.0, 6.0, camera={"spurious_rate": 1.0}))
    for _ in range(20):
        kp = shoot(always, []).keypoints
        assert kp.shape[0] == 1
        conf = kp[0, :, 2][kp[0, :, 2] > 0]
        assert 3 <= conf.size <= 6 and conf.mean() < 0.5  # below seed 001's certainty 0.5


def test_detections_carry_no_identity_and_are_ordered_left_to_right() -> None:
    cam_a = camera_of(room(6.0, 6.0, camera={"spurious_rate": 0.0}), seed=3, mistakes=False)
    cam_b = camera_of(room(6.0, 6.0, camera={"spurious_rate": 0.0}), seed=3, mistakes=False)
    left = body(3.5, 3.8, math.pi, name="anna")
    right = body(3.5, 2.2, math.pi, upper="green", name="bert")
    a = shoot(cam_a, [left, right]).keypoints
    b = shoot(cam_b, [right, left]).keypoints
    assert a.shape == (2, 18, 3) and a.dtype == np.float32
    assert a[0, KP["neck"], 0] < a[1, KP["neck"], 0]
    # The same people in another order: the same output apart from the noise draws.
    assert np.allclose(a[:, :, :2], b[:, :, :2], atol=8.0)
