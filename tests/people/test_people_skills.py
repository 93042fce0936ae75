"""FindPerson, DescribeGuest and FindFreeSeat in the shipped apartment (and variants of it),
perceiving through the simulated camera only; the simulator's ground truth is read by the
test alone, to check what the skills found."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import py_trees
from people_sim import apartment_variant, people_sim
from py_trees.common import Status

from skills.navigate import NavigateTo
from skills.people.criteria import PersonCriteria
from skills.people.describe_guest import DescribeGuest
from skills.people.find_person import FindPerson
from skills.perception.camera.percept import perceive_frame
from world_model import Pose2D
from world_model.face_gallery import FaceGallery

NEAR_M = 0.5


def _dist(a: tuple[float, float], b: tuple[float, float]) -> float:
    return math.hypot(a[0] - b[0], a[1] - b[1])


def _only_host(p: dict[str, Any]) -> dict[str, Any] | None:
    return p if p["id"] == "host" else None


def _guest_1_at(start: list[float], script: list[dict[str, Any]]):  # type: ignore[no-untyped-def]
    def edit(p: dict[str, Any]) -> dict[str, Any] | None:
        if p["id"] == "guest_2":
            return None
        if p["id"] == "guest_1":
            return {**p, "start": start, "script": script}
        return p

    return edit


def test_find_anyone_in_the_living_room_finds_the_host_on_the_sofa() -> None:
    s = people_sim("apartment", seed=1)
    fp = FindPerson(s.ctx, PersonCriteria(room="living_room"), store_as="found")
    assert s.run(fp, 130) is Status.SUCCESS, fp.feedback_message
    assert fp.person is not None and fp.person.id in s.world.people
    assert _dist((fp.person.pose.x_m, fp.person.pose.y_m), s.truth_xy("host")) < NEAR_M
    assert py_trees.blackboard.Blackboard.get("/found") == fp.person.id
    assert s.events("found_person")[-1]["track"] == fp.person.id


def test_find_by_name_after_looking_away_reidentifies_the_named_track() -> None:
    s = people_sim("apartment", seed=2)
    first = FindPerson(s.ctx, PersonCriteria(room="living_room"))
    assert s.run(first, 130) is Status.SUCCESS, first.feedback_message
    assert first.person is not None
    s.world.people.identify(first.person.id, name="Charlie", t_s=s.now())
    assert s.run(NavigateTo(s.ctx, "hallway", planner="base"), 60) is Status.SUCCESS
    again = FindPerson(s.ctx, PersonCriteria(name="charlie", room="living_room"))
    assert s.run(again, 130) is Status.SUCCESS, again.feedback_message
    assert again.person is not None and again.person.name == "Charlie"
    assert _dist((again.person.pose.x_m, again.person.pose.y_m), s.truth_xy("host")) < NEAR_M


def test_find_the_waving_person_not_the_seated_host(tmp_path: Path) -> None:
    waving = _guest_1_at([5.6, 1.4, 2.6], [{"do": "gesture", "arm": "waving"}])
    s = people_sim(apartment_variant(tmp_path, "apartment_waving", waving), seed=1)
    fp = FindPerson(s.ctx, PersonCriteria(waving=True, room="living_room"))
    assert s.run(fp, 130) is Status.SUCCESS, fp.feedback_message
    assert fp.person is not None
    found = (fp.person.pose.x_m, fp.person.pose.y_m)
    assert _dist(found, s.truth_xy("guest_1")) < NEAR_M
    assert _dist(found, s.truth_xy("host")) > 1.0


def test_find_by_description_in_the_kitchen(tmp_path: Path) -> None:
    kitchen = _guest_1_at([6.0, 4.95, 1.570796], [{"do": "sit", "seat": "kitchen_chair_1"}])
    s = people_sim(apartment_variant(tmp_path, "apartment_kitchen", kitchen), seed=1)
    fp = FindPerson(s.ctx, PersonCriteria(upper_colour="red", room="kitchen"))
    assert s.run(fp, 150) is Status.SUCCESS, fp.feedback_message
    assert fp.person is not None and fp.person.clothing is not None
    assert "red" in (fp.person.clothing.upper_colour or "")
    assert _dist((fp.person.pose.x_m, fp.person.pose.y_m), s.truth_xy("guest_1")) < NEAR_M


def test_find_person_fails_with_what_it_saw_when_nobody_matches() -> None:
    s = people_sim("apartment", seed=1)
    fp = FindPerson(s.ctx, PersonCriteria(upper_colour="purple", room="living_room"),
                    pans_rad=(0.0, 0.6, -0.6))  # fmt: skip
    assert s.run(fp, 130) is Status.FAILURE
    reason = fp.feedback_message
    assert reason.startswith("did not find someone in a purple top in the living room")
    assert "searched everywhere planned (12 views" in reason and "sitting" in reason
    assert fp.person is None


def test_find_person_times_out_with_a_reason() -> None:
    s = people_sim("apartment", seed=1)
    fp = FindPerson(s.ctx, PersonCriteria(name="Nobody"), timeout_s=6.0)
    assert s.run(fp, 20) is Status.FAILURE
    assert fp.feedback_message.startswith("did not find Nobody: timed out after 6 s")


def test_describe_guest_says_the_colours_and_the_sofa_and_enrols_the_face() -> None:
    s = people_sim("apartment", seed=3)
    in_front = Pose2D(6.5, 1.5, math.pi / 2)  # facing the sofa across the coffee table
    assert s.run(NavigateTo(s.ctx, in_front, planner="base"), 60) is Status.SUCCESS
    fp = FindPerson(s.ctx, PersonCriteria(room="living_room"))
    assert s.run(fp, 60) is Status.SUCCESS, fp.feedback_message
    assert fp.person is not None
    s.world.people.identify(fp.person.id, name="Charlie", t_s=s.now())
    d = DescribeGuest(s.ctx, "Charlie", frames=6)
    assert s.run(d, 30) is Status.SUCCESS, d.feedback_message
    # the host wears navy and grey and sits on the sofa's middle seat
    assert d.sentence is not None and d.sentence.startswith("Charlie is wearing a ")
    assert "long-sleeved blue shirt" in d.sentence and "grey trousers" in d.sentence  # sweater
    assert d.sentence.endswith("with grey hair, sitting on the sofa.")
    track = s.world.people.by_name("Charlie")
    assert track is not None and track.clothing is not None
    assert track.clothing.lower_colour == "grey" and "blue" in (track.clothing.upper_colour or "")
    assert s.events("description")[-1]["traits"]["posture"] == "sitting"
    # the face: enrolled from the camera's face node, and it names the host in a new frame
    assert d.faces_enrolled >= 3 and len(track.face_embeddings) >= d.faces_enrolled
    gallery = FaceGallery(match_distance=0.6)
    gallery.enrol_all("Charlie", track.face_embeddings)
    s.session.robot.clock.sleep_until(s.now() + 1.0)
    frame = s.session.robot.camera.latest_frame()
    faces = [p.face for p in perceive_frame(frame) if p.face is not None]
    assert faces and gallery.match(faces[0].encoding).name == "Charlie"


def test_describe_guest_far_away_says_so_without_a_face() -> None:
    s = people_sim("apartment", seed=1)
    assert s.run(NavigateTo(s.ctx, "living_room", planner="base"), 60) is Status.SUCCESS
    fp = FindPerson(s.ctx, PersonCriteria(room="living_room"))
    assert s.run(fp, 60) is Status.SUCCESS, fp.feedback_message
    d = DescribeGuest(s.ctx, fp.person.id, frames=4)
    assert s.run(d, 30) is Status.SUCCESS, d.feedback_message
    assert d.sentence is not None and d.sentence.startswith("The person is wearing")
    assert d.faces_enrolled == 0  # seen from the side at 2.7 m: no face to enrol


def test_describe_guest_without_a_track_or_out_of_view_fails_with_a_reason() -> None:
    s = people_sim("apartment", seed=1)
    d = DescribeGuest(s.ctx, "Angel")
    assert s.run(d, 5) is Status.FAILURE
    assert d.feedback_message == "nobody to describe: no track for Angel"
    # a track the camera cannot see (behind the robot, in the bedroom): timeout with counts
    from world_model import PersonObservation

    t = s.world.people.add(PersonObservation(pose=Pose2D(2.0, 6.5, 0.0)), s.now(), ttl_s=1e6)
    d2 = DescribeGuest(s.ctx, t.id, timeout_s=4.0)
    assert s.run(d2, 10) is Status.FAILURE
    assert d2.feedback_message.startswith(f"timed out after 4 s: person {t.id} seen in 0 of")


STANDING = {"host": [5.6, 3.3, math.pi], "guest_1": [6.2, 1.3, math.pi],
            "guest_2": [5.9, 0.6, 2.6]}  # fmt: skip


def test_describe_three_standing_people_hair_and_height(tmp_path: Path) -> None:
    """Host (navy, grey hair, 1.78 m), guest 1 (red, black hair, 1.65 m) and guest 2 (green,
    blond hair, 1.85 m) standing in the living room: each found by the colour of their top,
    then described with the hair colour and the height the camera saw."""

    def stand(p: dict[str, Any]) -> dict[str, Any]:
        return {**p, "start": STANDING[p["id"]], "script": []}

    s = people_sim(apartment_variant(tmp_path, "apartment_standing", stand), seed=1)
    assert s.run(NavigateTo(s.ctx, "living_room", planner="base"), 60) is Status.SUCCESS
    want = {"guest_2": ("green", "blond", 1.85, "tall"), "guest_1": ("red", "black", 1.65, None),
            "host": ("blue", "grey", 1.78, None)}  # fmt: skip
    sides: list[str] = []
    for who, (top, hair, height_m, said) in want.items():
        fp = FindPerson(s.ctx, PersonCriteria(upper_colour=top, room="living_room"))
        assert s.run(fp, 60) is Status.SUCCESS, fp.feedback_message
        assert fp.person is not None
        assert _dist((fp.person.pose.x_m, fp.person.pose.y_m), s.truth_xy(who)) < NEAR_M
        d = DescribeGuest(s.ctx, fp.person.id, frames=5)
        assert s.run(d, 30) is Status.SUCCESS, d.feedback_message
        desc = d.description
        assert desc is not None and d.sentence is not None
        assert desc.hair_colour == hair and f"with {hair} hair" in d.sentence
        assert desc.posture == "standing" and desc.height_m is not None
        assert abs(desc.height_m - height_m) < 0.05
        assert (said is not None and f" is {said}, " in d.sentence) or (
            said is None and desc.height_class not in ("tall", "short")
            and " is tall, " not in d.sentence and " is short, " not in d.sentence
        )  # fmt: skip
        sides.append(d.sentence.split(" is ")[0])
        track = s.world.people.get(d._track_id)
        assert track.clothing is not None and track.clothing.hair_colour == hair
    # seen from the living-room spot, guest 2 is the rightmost and the host the leftmost of
    # those in view with them
    assert sides[0] == "The person on the right" and sides[2] == "The person on the left"


def test_find_someone_not_yet_greeted_skips_the_greeted_host(tmp_path: Path) -> None:
    standing = _guest_1_at([5.6, 1.4, 2.6], [])
    s = people_sim(apartment_variant(tmp_path, "apartment_two", standing), seed=1)
    host = FindPerson(s.ctx, PersonCriteria(upper_colour="blue", room="living_room"))
    assert s.run(host, 130) is Status.SUCCESS, host.feedback_message
    assert host.person is not None
    s.world.people.mark_greeted(host.person.id, s.now())
    other = FindPerson(s.ctx, PersonCriteria(not_greeted=True, room="living_room"))
    assert s.run(other, 130) is Status.SUCCESS, other.feedback_message
    assert other.person is not None and other.person.id != host.person.id
    found = (other.person.pose.x_m, other.person.pose.y_m)
    assert _dist(found, s.truth_xy("guest_1")) < NEAR_M
