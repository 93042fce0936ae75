"""Description fusion and wording, criteria and the search plan, with known answers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from skills.people.criteria import PersonCriteria, colour_matches
from skills.people.search_plan import aim_point, room_viewpoints, search_looks
from skills.perception.camera.description import (
    PersonDescription,
    describe_sentence,
    fuse_colour,
    fuse_description,
)
from skills.perception.camera.hand_posture import HandPosture
from skills.perception.camera.orientation import FourWay
from skills.perception.camera.percept import PersonPercept
from skills.perception.camera.posture import BodyPosture
from skills.perception.colour.colour_names import ColourName
from world_model import Clothing, PeopleModel, PersonObservation, Pose2D, SemanticMap
from world_model.places import NamedLocation, Room

NAVY = ColourName("blue", "dark", "navy", (230.0, 0.8, 0.3))
BLUE = ColourName("blue", "", "royalblue", (225.0, 0.7, 0.7))
GREY = ColourName("grey", "", "grey", (0.0, 0.05, 0.5))
RED = ColourName("red", "", "red", (0.0, 0.9, 0.8))


def percept(posture: BodyPosture, upper: ColourName | None, lower: ColourName | None):  # type: ignore[no-untyped-def]
    return PersonPercept(
        keypoints=np.zeros((18, 3)), certainty=0.9, box_px=(0, 0, 1, 1), body=None, flat=False,
        position_xy_m=(1.0, 1.0), position_source="rgbd", position_2d=None, range_m=2.0,
        heading_rad=0.0, heading_source="rgbd", four_way=FourWay.TOWARD,
        four_way_heading_rad=0.0, posture=posture, hand=HandPosture.NONE,
        upper_colour=upper, lower_colour=lower,
    )  # fmt: skip


def test_fusion_keeps_what_most_frames_saw() -> None:
    s, st = BodyPosture.SITTING, BodyPosture.STANDING
    frames = [percept(s, NAVY, GREY), percept(s, NAVY, None), percept(st, RED, GREY),
              percept(s, NAVY, GREY), percept(BodyPosture.UNKNOWN, None, GREY)]  # fmt: skip
    d = fuse_description(frames)
    assert (d.frames, d.posture, d.upper_colour, d.lower_colour) == (5, "sitting", "dark blue",
                                                                      "grey")  # fmt: skip
    assert d.hair_colour is None and d.glasses is None  # not perceived: not reported


def test_colour_falls_back_to_the_basic_name_and_needs_two_frames() -> None:
    assert fuse_colour([NAVY, BLUE, NAVY, BLUE]) in ("dark blue", "blue")
    assert fuse_colour([NAVY, BLUE, RED]) == "blue"  # no full name has half; basic blue does
    assert fuse_colour([NAVY, RED, GREY]) is None  # no agreement at all
    assert fuse_colour([NAVY, None, None]) is None  # seen once only


def test_sentence_mentions_only_perceived_traits() -> None:
    d = PersonDescription(frames=5, posture="sitting", upper_colour="dark blue",
                          lower_colour="grey")  # fmt: skip
    assert describe_sentence(d, name="Charlie", where="on the sofa") == (
        "Charlie is wearing a dark blue top and grey trousers, sitting on the sofa."
    )
    assert describe_sentence(PersonDescription(3, upper_colour="orange")) == (
        "The person is wearing an orange top."
    )
    assert describe_sentence(PersonDescription(3), where="in the kitchen") == (
        "The person is in the kitchen."
    )
    assert (
        describe_sentence(PersonDescription(3))
        == "I could not make out what the person looks like."
    )


def test_criteria_match_track_and_sighting() -> None:
    room = Room("kitchen", ((0.0, 0.0), (4.0, 0.0), (4.0, 4.0), (0.0, 4.0)))
    places = SemanticMap(rooms=[room])
    people = PeopleModel()
    t = people.add(PersonObservation(pose=Pose2D(1.0, 1.0, 0.0), posture="sitting",
                                     clothing=Clothing(upper_colour="dark blue")), 0.0)  # fmt: skip
    assert PersonCriteria().matches(t, None, places)
    assert PersonCriteria(upper_colour="blue", posture="sitting", room="kitchen").matches(
        t, None, places
    )
    assert not PersonCriteria(upper_colour="light blue").matches(t, None, places)
    assert not PersonCriteria(lower_colour="grey").matches(t, None, places)  # not seen
    assert not PersonCriteria(name="Charlie").matches(t, None, places)
    assert not PersonCriteria(waving=True).matches(t, HandPosture.RAISED, places)
    assert PersonCriteria(waving=True).matches(t, HandPosture.WAVING, places)
    people.mark_greeted(t.id, 1.0)
    assert not PersonCriteria(not_greeted=True).matches(t, None, places)
    people.identify(t.id, name="Charlie", t_s=1.0)
    assert PersonCriteria(name=" charlie ").matches(t, None, places)
    assert colour_matches("dark blue", "dark blue") and not colour_matches("dark", "blue")
    assert PersonCriteria(waving=True, room="living_room").label() == (
        "someone waving in the living room"
    )


def test_search_plan_pans_turns_then_visits_viewpoints_nearest_first() -> None:
    robot = Pose2D(0.0, 0.0, 0.0)
    far, near = Pose2D(5.0, 0.0, 0.0), Pose2D(2.0, 0.0, math.pi)
    looks = search_looks(robot, [far, near], pans_rad=(0.0, 0.6))
    assert [(lk.goal, lk.pan_rad) for lk in looks[:4]] == [
        (None, 0.0), (None, 0.6), (Pose2D(0.0, 0.0, math.pi), 0.0), (None, 0.6)
    ]  # fmt: skip
    assert looks[4].goal == near and looks[8].goal == far and len(looks) == 12
    assert [lk.where for lk in looks[4:8]] == ["viewpoint 1"] * 2 + ["viewpoint 1, turned"] * 2
    assert len(search_looks(robot, [near], pans_rad=(0.0,), turn=False, here=False)) == 1
    x, y = aim_point(Pose2D(1.0, 1.0, math.pi / 2), -math.pi / 2, 3.0)
    assert (x, y) == pytest.approx((4.0, 1.0))


def test_room_viewpoints_are_its_named_locations_else_its_centre() -> None:
    a = Room("a", ((0.0, 0.0), (2.0, 0.0), (2.0, 2.0), (0.0, 2.0)))
    b = Room("b", ((2.0, 0.0), (4.0, 0.0), (4.0, 2.0), (2.0, 2.0)))
    spot = NamedLocation("sofa_view", Pose2D(1.0, 1.5, 0.0), "a")
    places = SemanticMap(rooms=[a, b], locations=[spot])
    assert room_viewpoints(places, "a") == [spot.pose]
    assert room_viewpoints(places, "b") == [Pose2D(3.0, 1.0, 0.0)]


def test_head_traits_height_from_the_eyes_and_hair_words() -> None:
    from skills.perception.camera.body3d import Body3D
    from skills.perception.camera.coco import L_EAR, L_EYE, R_EAR, R_EYE
    from skills.perception.camera.head_traits import hair_word, height_class, stature_m

    parts = np.full((18, 3), np.nan)
    parts[R_EYE] = (1.0, 0.0, 1.685)
    parts[L_EYE] = (1.0, 0.1, 1.685)
    body = Body3D(parts, parts.copy(), np.ones(18, bool), np.zeros(3), np.ones(18))
    assert stature_m(body) == pytest.approx(1.685 / 0.936)  # 1.80 m: tall
    parts[[R_EYE, L_EYE]] = np.nan
    parts[[R_EAR, L_EAR]] = (1.0, 0.0, 1.40)
    assert stature_m(Body3D(parts, parts, np.ones(18, bool), np.zeros(3), np.ones(18))) == (
        pytest.approx(1.40 / 0.936)
    )
    assert [height_class(h) for h in (1.55, 1.7, 1.8, None)] == ["short", "average", "tall",
                                                                 None]  # fmt: skip
    assert hair_word(ColourName("yellow", "", "khaki", (50.0, 0.5, 0.8))) == "blond"
    assert hair_word(ColourName("grey", "dark", "dimgray", (0.0, 0.05, 0.2))) == "black"
    assert hair_word(ColourName("brown", "light", "tan", (30.0, 0.4, 0.7))) == "blond"
    assert hair_word(ColourName("green", "", "green", (120.0, 0.8, 0.5))) is None


def test_fused_hair_and_height_in_the_sentence() -> None:
    st = BodyPosture.STANDING
    frames = [percept(st, RED, GREY)] * 4
    d = fuse_description(frames, hair_colours=["blond", "blond", None, "brown"],
                         statures_m=[1.84, None, 1.86, 1.85])  # fmt: skip
    assert (d.hair_colour, d.height_class, d.height_m) == ("blond", "tall", 1.85)
    assert describe_sentence(d, name="Robin", where="near the sofa") == (
        "Robin is tall, wearing a red top and grey trousers, with blond hair, standing near "
        "the sofa."
    )
    one = fuse_description(frames, hair_colours=["blond"], statures_m=[1.5])
    assert one.hair_colour is None and one.height_class is None  # one frame is not enough


def test_side_among_the_others_and_in_the_sentence() -> None:
    from skills.perception.camera.description import side_of

    assert side_of(0.3, [0.1]) == "on the left" and side_of(0.0, [0.3]) == "on the right"
    assert side_of(0.1, [0.3, -0.2]) == "in the middle"
    assert side_of(0.1, [0.3, -0.2, -0.4]) is None and side_of(0.1, []) is None
    d = PersonDescription(frames=5, posture="sitting", upper_colour="dark blue",
                          lower_colour="grey")  # fmt: skip
    assert describe_sentence(d, name="Charlie", where="on the sofa", side="on the left") == (
        "Charlie is the person on the left, wearing a dark blue top and grey trousers, "
        "sitting on the sofa."
    )
    assert describe_sentence(d, side="on the right").startswith("The person on the right is ")
