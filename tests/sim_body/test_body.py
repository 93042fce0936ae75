"""The body model: proportions, postures, arms, gait legs in a laser plane, aids, capsules."""

from __future__ import annotations

import math

import numpy as np
import pytest
from sim_body_helpers import body, params

from executive.port import COCO18_KEYPOINTS
from sim_adapters.sim.body import (
    SEAT_HEIGHT_M,
    Aid,
    ArmPose,
    Posture,
    aid_sections,
    body_capsules,
    body_leg_shape,
    body_params,
    effective_posture,
    keypoints_3d,
    laser_scene,
    leg_sections,
)
from sim_adapters.sim.leg_shape import OUTLINE_VERTICES, STANCE_DRIFT_M, STANCE_M
from sim_adapters.sim.scenario.colours import COLOURS, HAIR_COLOURS, SKIN_COLOURS
from sim_adapters.sim.scenario.schema import PersonSpec

K = {name: i for i, name in enumerate(COCO18_KEYPOINTS)}
LASER_Z = 0.3


def kp(b: object) -> dict[str, np.ndarray]:
    pts = keypoints_3d(b)  # type: ignore[arg-type]
    assert pts.shape == (18, 3)
    return {name: pts[i] for name, i in K.items()}


# --------------------------------------------------------------------------- proportions


def test_standing_proportions_of_a_175_m_person() -> None:
    k = kp(body())
    assert k["neck"][2] == pytest.approx(0.818 * 1.75, abs=0.02)
    for eye in ("r_eye", "l_eye"):
        assert k[eye][2] == pytest.approx(0.936 * 1.75, abs=0.02)
    assert k["r_hip"][2] == pytest.approx(0.53 * 1.75, abs=0.02)
    assert k["r_knee"][2] == pytest.approx(0.285 * 1.75, abs=0.02)
    assert k["r_ankle"][2] == pytest.approx(0.039 * 1.75, abs=0.01)
    shoulders = np.linalg.norm(k["r_shoulder"] - k["l_shoulder"])
    assert shoulders == pytest.approx(0.25 * 1.75, abs=0.01)
    assert k["nose"][2] < k["r_eye"][2] < 1.75
    assert k["nose"][0] > k["neck"][0] + 0.05, "the nose is in front of the neck"


def test_keypoints_scale_with_height() -> None:
    short, tall = kp(body(p=params(1.5))), kp(body(p=params(1.9)))
    assert tall["neck"][2] / short["neck"][2] == pytest.approx(1.9 / 1.5, rel=0.01)


def test_right_side_is_the_persons_right() -> None:
    # Facing +x, the person's right is at lower y.
    k = kp(body())
    for part in ("shoulder", "hip", "eye", "ear", "wrist", "ankle"):
        assert k[f"r_{part}"][1] < k[f"l_{part}"][1], part
    # Facing +y, the right is at higher x.
    k = kp(body(theta_rad=math.pi / 2))
    assert k["r_shoulder"][0] > k["l_shoulder"][0]
    assert k["nose"][1] > k["neck"][1]


def test_pose_moves_with_position_and_heading() -> None:
    here = keypoints_3d(body())
    there = keypoints_3d(body(x_m=2.0, y_m=-1.0, theta_rad=math.pi))
    # Turning half round about the pelvis mirrors x and y, then the shift applies.
    assert np.allclose(there[:, 0], 2.0 - here[:, 0])
    assert np.allclose(there[:, 1], -1.0 - here[:, 1])
    assert np.allclose(there[:, 2], here[:, 2])


def test_sitting_hips_and_knees_at_seat_height() -> None:
    k = kp(body(posture=Posture.SITTING))
    for j in ("r_hip", "l_hip", "r_knee", "l_knee"):
        assert k[j][2] == pytest.approx(SEAT_HEIGHT_M, abs=0.01), j
    assert k["r_knee"][0] > 0.35, "thighs point forward"
    assert k["r_ankle"][2] < 0.1, "feet on the floor"
    standing = kp(body())
    assert k["neck"][2] < standing["neck"][2] - 0.3
    # The shins are what a laser sees, in front of the seat.
    legs = leg_sections(body(posture=Posture.SITTING), LASER_Z)
    assert legs.shape[0] == 2 and np.all(legs[:, 0] > 0.35)


def test_sitting_on_a_given_support_height() -> None:
    k = kp(body(posture=Posture.SITTING, support_m=0.6))
    assert k["r_hip"][2] == pytest.approx(0.6)
    assert k["r_knee"][2] == pytest.approx(0.6)


def test_lying_is_horizontal_on_its_support() -> None:
    b = body(posture=Posture.LYING, support_m=0.42, theta_rad=math.pi / 2)
    pts = keypoints_3d(b)
    assert np.ptp(pts[:, 2]) < 0.3, "all keypoints near one height"
    assert np.all(pts[:, 2] > 0.42)
    k = {n: pts[i] for n, i in K.items()}
    # Head toward theta (+y), feet the other way, about a body length apart.
    assert k["nose"][1] - k["r_ankle"][1] == pytest.approx(0.9 * 1.75, abs=0.15)
    assert k["nose"][2] > k["neck"][2], "lying on the back, face up"
    assert leg_sections(b, LASER_Z).shape[0] == 0, "nothing at laser height on a sofa"


def test_arm_poses() -> None:
    down = kp(body())
    assert down["r_wrist"][2] < down["r_elbow"][2] < down["r_shoulder"][2]
    raised = kp(body(arm=ArmPose.RAISED_HAND))
    assert raised["r_wrist"][2] > raised["nose"][2] + 0.1
    assert raised["l_wrist"][2] < raised["l_shoulder"][2], "only the right arm is raised"
    point = kp(body(arm=ArmPose.POINTING))
    assert point["r_wrist"][2] == pytest.approx(point["r_shoulder"][2], abs=0.02)
    reach = point["r_wrist"][0] - point["r_shoulder"][0]
    assert reach == pytest.approx((0.818 - 0.485) * 1.75, abs=0.01)


def test_waving_forearm_oscillates_at_about_2_hz() -> None:
    ts = np.arange(0.0, 2.0, 0.025)
    ys = np.array([kp(body(arm=ArmPose.WAVING, t_s=float(t)))["r_wrist"][1] for t in ts])
    zs = np.array([kp(body(arm=ArmPose.WAVING, t_s=float(t)))["r_wrist"][2] for t in ts])
    assert np.all(zs > kp(body())["r_shoulder"][2]), "the hand is up"
    assert np.ptp(ys) > 0.15, "the hand moves side to side"
    centred = ys - ys.mean()
    crossings = int(np.sum(np.signbit(centred[1:]) != np.signbit(centred[:-1])))
    assert 7 <= crossings <= 9, "4 periods in 2 s cross the middle 8 times"


# --------------------------------------------------------------------------- legs in a laser


def leg_gap(phase: float, stride: float = 0.32) -> float:
    legs = leg_sections(body(gait_phase_rad=phase, stride_m=stride), LASER_Z)
    assert legs.shape == (2, 3)
    return float(np.hypot(*(legs[0, :2] - legs[1, :2])))


def test_standing_legs_stand_at_the_person_stance_which_drifts() -> None:
    b = body()
    legs = leg_sections(b, LASER_Z)
    assert legs.shape == (2, 3)
    assert np.allclose(legs[:, 2], 0.06)
    stance = body_leg_shape(b)
    gap = float(np.hypot(*(legs[0, :2] - legs[1, :2])))
    # The shins lean in a little from the feet to the hips.
    assert gap == pytest.approx(stance.stance_at_m(b.state.t_s), abs=0.03)
    lo, hi = STANCE_M
    assert lo - STANCE_DRIFT_M <= stance.stance_at_m(0.0) <= hi + STANCE_DRIFT_M
    later = [stance.stance_at_m(t) for t in np.linspace(0.0, 20.0, 41)]
    assert max(later) - min(later) > STANCE_DRIFT_M, "the stance shifts over time"
    other = body_leg_shape(body(p=params(height_m=1.6)))
    assert other.stance_m != stance.stance_m, "and differs between people"


def test_walking_legs_separate_at_the_extremes_and_cross_at_mid_stance() -> None:
    r = 0.06
    extremes = [leg_gap(p) for p in (math.pi / 2, 3 * math.pi / 2)]
    assert min(extremes) > 2 * r + 0.2
    phases = np.linspace(0.0, 2.0 * math.pi, 145)
    gaps = np.array([leg_gap(float(p)) for p in phases])
    assert gaps.min() < 2 * r, "the legs merge into one blob around mid-stance"
    merged = phases[gaps < 2 * r]
    # Merging happens near mid-stance (phase near 0 or pi), never near the extremes.
    dist_to_mid = np.minimum(np.abs(np.sin(merged)), 1.0)
    assert np.all(dist_to_mid < 0.5)


def test_legs_swing_in_antiphase() -> None:
    legs = leg_sections(body(gait_phase_rad=math.pi / 2, stride_m=0.3), LASER_Z)
    right, left = legs[np.argmin(legs[:, 1])], legs[np.argmax(legs[:, 1])]
    assert right[0] > 0.1 and left[0] < -0.1, "right foot forward, left back"
    legs = leg_sections(body(gait_phase_rad=3 * math.pi / 2, stride_m=0.3), LASER_Z)
    right, left = legs[np.argmin(legs[:, 1])], legs[np.argmax(legs[:, 1])]
    assert right[0] < -0.1 and left[0] > 0.1


def test_side_steps_move_the_feet_sideways_without_crossing() -> None:
    for phase in np.linspace(0.0, 2.0 * math.pi, 25):
        k = kp(body(gait_phase_rad=float(phase), stride_m=0.2, gait_dir_rad=math.pi / 2))
        assert k["r_ankle"][1] < k["l_ankle"][1]
        assert abs(k["r_ankle"][0]) < 1e-9, "no fore-aft swing when stepping sideways"


def test_sway_moves_the_upper_body_more_than_the_legs() -> None:
    still, swayed = kp(body()), kp(body(sway_m=(0.0, 0.03)))
    assert swayed["neck"][1] - still["neck"][1] == pytest.approx(0.03, abs=0.001)
    assert swayed["r_ankle"][1] == pytest.approx(still["r_ankle"][1])
    legs0 = leg_sections(body(), LASER_Z)
    legs1 = leg_sections(body(sway_m=(0.0, 0.03)), LASER_Z)
    assert 0.0 < float(np.max(np.abs(legs1[:, 1] - legs0[:, 1]))) < 0.01


# --------------------------------------------------------------------------- aids


def test_crutch_tips_are_thin_and_beside_the_person() -> None:
    b = body(p=params(aid=Aid.CRUTCH))
    circles, segments = aid_sections(b, LASER_Z)
    assert circles.shape == (2, 3) and segments.shape == (0, 4)
    assert np.allclose(circles[:, 2], 0.0125)
    assert np.all(np.abs(circles[:, 1]) > 0.2), "outside the legs"
    tips, _ = aid_sections(b, 0.005)
    assert np.all((tips[:, 0] > 0.2) & (tips[:, 0] < 0.4)), "tips ~0.3 m ahead"
    walking = [
        aid_sections(body(p=params(aid=Aid.CRUTCH), stride_m=0.2, gait_phase_rad=ph), LASER_Z)[0]
        for ph in (math.pi / 2, 3 * math.pi / 2)
    ]
    assert not np.allclose(walking[0], walking[1]), "the crutches move with the gait"


def test_walker_frame_footprint() -> None:
    b = body(p=params(aid=Aid.WALKER))
    circles, segments = aid_sections(b, LASER_Z)
    assert circles.shape == (4, 3), "four frame legs"
    assert np.ptp(circles[:, 1]) == pytest.approx(0.6, abs=0.02)
    assert np.ptp(circles[:, 0]) == pytest.approx(0.5, abs=0.02)
    assert np.all(circles[:, 0] > 0.0), "in front of the person"
    # The side braces at 30 cm show as two bars from the rear to the front legs.
    assert segments.shape == (2, 4)
    assert np.allclose(
        np.hypot(segments[:, 2] - segments[:, 0], segments[:, 3] - segments[:, 1]), 0.5
    )
    # The person's legs are inside the frame.
    legs = leg_sections(b, LASER_Z)
    assert np.all(np.abs(legs[:, 1]) < 0.3)


def test_wheelchair_outline_and_seated_user() -> None:
    b = body(p=params(aid=Aid.WHEELCHAIR))
    assert effective_posture(b) is Posture.SITTING
    circles, segments = aid_sections(b, LASER_Z)
    # At 30 cm the big rear wheels show their full diameter as two thin segments.
    lengths = np.hypot(segments[:, 2] - segments[:, 0], segments[:, 3] - segments[:, 1])
    wheels = segments[lengths > 0.5]
    assert wheels.shape[0] == 2
    assert np.ptp(wheels[:, 1]) == pytest.approx(0.62, abs=0.02), "0.65 m wide over the tyres"
    everything = np.vstack([segments[:, :2], segments[:, 2:], circles[:, :2]])
    for h in (0.05, 0.1, 0.2, 0.5, 0.8):
        c, s = aid_sections(b, h)
        everything = np.vstack([everything, s[:, :2], s[:, 2:], c[:, :2]])
    length = np.ptp(everything[:, 0])
    assert length == pytest.approx(1.0, abs=0.06), "1.0 m long with the footrest"
    # Footplates and casters near the floor.
    _, low = aid_sections(b, 0.05)
    assert np.any(low[:, 2] > 0.6), "footplates"
    assert np.sum(np.abs(low[:, 0] - 0.3) < 0.1) >= 2, "casters"
    k = kp(b)
    assert k["r_hip"][2] == pytest.approx(0.48, abs=0.01)
    assert 0.47 < k["r_ankle"][0] < 0.63, "feet on the footplates"
    assert 0.05 < k["r_ankle"][2] < 0.15


def test_no_aid_has_no_sections() -> None:
    c, s = aid_sections(body(), LASER_Z)
    assert c.shape == (0, 3) and s.shape == (0, 4)


# --------------------------------------------------------------------------- scene, capsules


def test_laser_scene_owners() -> None:
    bodies = [body("ann", x_m=1.0), body("bob", p=params(aid=Aid.WALKER), x_m=3.0, y_m=1.0)]
    scene = laser_scene(bodies, LASER_Z)
    assert len(scene.circle_owner) == scene.circles.shape[0]
    assert len(scene.segment_owner) == scene.segments.shape[0]
    assert scene.outline_owner.count("ann") == 2 * OUTLINE_VERTICES, "two shaped legs"
    assert scene.outline_owner.count("bob") == 2 * OUTLINE_VERTICES
    assert scene.circle_owner.count("bob") == 4, "walker legs"
    assert len(scene.outline_reflectivity) == scene.outlines.shape[0]
    assert set(scene.segment_owner) == {"bob"}
    ann = scene.outlines[np.array(scene.outline_owner) == "ann"]
    assert np.abs(ann[:, 0] - 1.0).max() < 0.1
    empty = laser_scene([], LASER_Z)
    assert empty.circles.shape == (0, 3) and empty.segments.shape == (0, 4)


def test_laser_scene_at_chest_height_sees_the_torso() -> None:
    scene = laser_scene([body()], 1.2)
    assert scene.circles.shape[0] >= 2
    assert np.all(np.abs(scene.circles[:, 0]) < 0.2)


def test_capsules_cover_the_body_in_its_colours() -> None:
    b = body()
    caps = body_capsules(b)
    parts = {c.part for c in caps}
    for part in ("head", "hair", "neck", "torso", "upper_arm_l", "upper_arm_r", "forearm_l",
                 "hand_r", "thigh_l", "shin_r", "shoe_l", "shoe_r"):  # fmt: skip
        assert part in parts, part
    head = next(c for c in caps if c.part == "head")
    assert head.a_m == head.b_m and head.rgb == b.params.skin_rgb
    assert head.a_m[2] + head.radius_m == pytest.approx(1.75, abs=0.005)
    assert next(c for c in caps if c.part == "torso").rgb == (255, 0, 0)
    assert next(c for c in caps if c.part == "shin_l").rgb == (0, 0, 255)
    assert next(c for c in caps if c.part == "shoe_r").rgb == (255, 255, 255)
    assert all(c.a_m[2] - c.radius_m >= -1e-9 for c in caps), "nothing below the floor"
    assert not any(c.part == "aid" for c in caps)
    aided = body_capsules(body(p=params(aid=Aid.WHEELCHAIR)))
    assert sum(c.part == "aid" for c in aided) > 10


def test_body_params_from_the_scenario() -> None:
    spec = PersonSpec.model_validate(
        {
            "id": "ann",
            "name": "Ann",
            "role": "guest",
            "drink": "tea",
            "clothing": {
                "upper": {"colour": "red", "type": "t-shirt"},
                "lower": {"colour": "navy", "type": "jeans"},
                "shoes_colour": "white",
            },
            "height_m": 1.6,
            "age_range": [20, 30],
            "hair_colour": "blond",
            "glasses": True,
            "walking_aid": "crutch",
            "skin_colour": "dark",
            "start": None,
        }
    )
    p = body_params(spec)
    assert p.height_m == 1.6 and p.aid is Aid.CRUTCH and p.glasses
    assert p.shoulder_width_m == pytest.approx(0.4) and p.leg_radius_m == pytest.approx(0.06)
    assert p.upper_rgb == COLOURS["red"] and p.lower_rgb == COLOURS["navy"]
    assert p.hair_rgb == HAIR_COLOURS["blond"] and p.skin_rgb == SKIN_COLOURS["dark"]
    bald = body_params(spec.model_copy(update={"hair_colour": "bald", "leg_radius_m": 0.05}))
    assert bald.hair_rgb == bald.skin_rgb and bald.leg_radius_m == 0.05
