"""FindFreeSeat in the apartment: the host's seat taken, the others free; every seat taken;
a seat left empty seen free on the next look (occupancy is observed, not remembered). And the
three skills in the second house (house_b)."""

from __future__ import annotations

import copy
import math
from pathlib import Path
from typing import Any

from people_sim import apartment_variant, people_sim
from py_trees.common import Status

from athome.testing import load, scenario_data
from skills.navigate import NavigateTo
from skills.people.criteria import PersonCriteria
from skills.people.describe_guest import DescribeGuest
from skills.people.find_person import FindPerson
from skills.people.free_seat import FindFreeSeat, nearest_seat, seat_occupancy
from skills.people.sightings import Sighting
from skills.perception.camera.hand_posture import HandPosture
from world_model.geometry import Pose2D
from world_model.people import PeopleModel, PersonObservation
from world_model.places import Seat

SEATS = {"sofa_left": [5.85, 3.35], "sofa_right": [7.15, 3.35], "armchair_west": [5.55, 2.3],
         "armchair_east": [7.45, 2.3]}  # fmt: skip


def _sitter(
    host: dict[str, Any], i: int, seat: str, script: list[dict[str, Any]]
) -> dict[str, Any]:
    p = copy.deepcopy(host)
    x, y = SEATS[seat]
    p.update(id=f"sitter_{i}", name=f"Sitter{i}", role="passive", start=[x, y, 0.0],
             script=[{"do": "sit", "seat": seat}, *script])  # fmt: skip
    return p


def _host() -> dict[str, Any]:
    return next(p for p in scenario_data(load("apartment"))["people"] if p["id"] == "host")


def _to_living_room(s) -> None:  # type: ignore[no-untyped-def]
    assert s.run(NavigateTo(s.ctx, "living_room", planner="base"), 60) is Status.SUCCESS


def test_the_hosts_seat_is_taken_and_the_nearest_free_one_is_chosen() -> None:
    s = people_sim("apartment", seed=1)
    _to_living_room(s)
    fs = FindFreeSeat(s.ctx, "living_room")
    assert s.run(fs, 60) is Status.SUCCESS, fs.feedback_message
    occ = fs.occupancy
    assert set(occ) == {"sofa_left", "sofa_middle", "sofa_right", "armchair_west",
                        "armchair_east"}  # fmt: skip
    assert [sid for sid, o in occ.items() if o.taken] == ["sofa_middle"]
    assert occ["sofa_middle"].posture == "sitting"
    host = s.world.people.get(occ["sofa_middle"].track_id)
    hx, hy = s.truth_xy("host")
    assert math.hypot(host.pose.x_m - hx, host.pose.y_m - hy) < 0.5
    assert host.seat_id == "sofa_middle"
    assert fs.seat is not None and fs.seat.id == "armchair_west"  # nearest to (4.0, 2.6)


def test_every_seat_taken_fails_naming_the_occupants(tmp_path: Path) -> None:
    host = _host()
    extra = [_sitter(host, i, seat, []) for i, seat in enumerate(SEATS)]
    path = apartment_variant(tmp_path, "apartment_full", lambda p: p if p["id"] == "host"
                             else None, extra)  # fmt: skip
    s = people_sim(path, seed=1)
    _to_living_room(s)
    fs = FindFreeSeat(s.ctx, "living_room")
    assert s.run(fs, 60) is Status.FAILURE
    assert fs.feedback_message.startswith("no free seat seen in living_room: ")
    assert fs.feedback_message.count("taken (person") == 5
    assert fs.seat is None
    assert len({o.track_id for o in fs.occupancy.values()}) == 5


def test_a_seat_left_is_seen_free_on_the_next_look(tmp_path: Path) -> None:
    host = _host()
    leaves = [{"do": "wait_until", "t_s": 30}, {"do": "stand_up"},
              {"do": "go_to", "target": [8.5, 1.0]}]  # fmt: skip
    extra = [_sitter(host, 0, "armchair_west", leaves)]
    path = apartment_variant(tmp_path, "apartment_leave", lambda p: p if p["id"] == "host"
                             else None, extra)  # fmt: skip
    s = people_sim(path, seed=2)
    _to_living_room(s)
    first = FindFreeSeat(s.ctx, "living_room")
    assert s.run(first, 40) is Status.SUCCESS, first.feedback_message
    assert first.occupancy["armchair_west"].taken and first.seat.id != "armchair_west"
    sitter = first.occupancy["armchair_west"].track_id
    assert s.world.people.get(sitter).seat_id == "armchair_west"
    s.session.robot.clock.sleep_until(45.0)
    again = FindFreeSeat(s.ctx, "living_room")
    assert s.run(again, 40) is Status.SUCCESS, again.feedback_message
    assert not again.occupancy["armchair_west"].taken
    assert again.seat is not None and again.seat.id == "armchair_west"
    assert sitter not in s.world.people or s.world.people.get(sitter).seat_id is None


def test_house_b_find_describe_and_seat_from_its_living_room() -> None:
    """The second house (sofa on the east wall, dimmer warm light): the host Jordan (white
    shirt, black trousers) on the sofa's north seat."""
    s = people_sim("house_b", seed=2)
    assert s.run(NavigateTo(s.ctx, "living_room", planner="base"), 60) is Status.SUCCESS
    fp = FindPerson(s.ctx, PersonCriteria(room="living_room"))
    assert s.run(fp, 60) is Status.SUCCESS, fp.feedback_message
    assert fp.person is not None
    hx, hy = s.truth_xy("host")
    assert math.hypot(fp.person.pose.x_m - hx, fp.person.pose.y_m - hy) < 0.5
    d = DescribeGuest(s.ctx, fp.person.id)
    assert s.run(d, 30) is Status.SUCCESS, d.feedback_message
    assert (
        d.sentence == "The person is wearing a white top and black trousers, sitting on the sofa."
    )  # a white shirt on light skin in the dim warm light: the sleeves' length is not told
    host = s.world.people.get(fp.person.id)
    assert host.clothing is not None  # a type, when told, is the true one (long, trousers)
    assert host.clothing.upper_type in (None, "long-sleeved")
    assert host.clothing.lower_type in (None, "trousers")
    fs = FindFreeSeat(s.ctx, "living_room")
    assert s.run(fs, 60) is Status.SUCCESS, fs.feedback_message
    assert [sid for sid, o in fs.occupancy.items() if o.taken] == ["sofa_north"]
    assert fs.occupancy["sofa_north"].track_id == fp.person.id
    assert fs.seat is not None and fs.seat.id != "sofa_north"


def test_house_b_from_the_hallway_seats_are_not_seen_and_the_host_too_far_to_describe() -> None:
    s = people_sim("house_b", seed=1)
    fp = FindPerson(s.ctx, PersonCriteria(room="living_room"))
    assert s.run(fp, 60) is Status.SUCCESS, fp.feedback_message  # seen through the door
    assert fp.person is not None
    d = DescribeGuest(s.ctx, fp.person.id)
    assert s.run(d, 30) is Status.FAILURE
    assert "could be made out" in d.feedback_message
    fs = FindFreeSeat(s.ctx, "living_room")
    assert s.run(fs, 60) is Status.FAILURE
    assert fs.feedback_message.startswith("no free seat seen in living_room: ")
    assert fs.feedback_message.count("not seen (out of view or past 4.5 m)") == 4


def test_a_person_between_two_sofa_seats_takes_only_the_nearer_one() -> None:
    left = Seat("sofa_left", "sofa", Pose2D(0.0, 0.0, 0.0))
    middle = Seat("sofa_middle", "sofa", Pose2D(0.65, 0.0, 0.0))
    people = PeopleModel()
    # seen 0.2 m off the left seat's centre: within 0.55 m of the middle one too
    track = people.add(PersonObservation(pose=Pose2D(0.2, -0.1, 0.0)), 0.0)
    seen = [Sighting(percept=None, track=track, hand=HandPosture.NONE)]  # type: ignore[arg-type]
    on = nearest_seat(0.2, -0.1, [left, middle])
    assert on is not None and on.id == "sofa_left"
    assert seat_occupancy(left, seen, [left, middle]).track_id == track.id
    assert not seat_occupancy(middle, seen, [left, middle]).taken
    assert seat_occupancy(middle, seen).taken  # without the room's seats: by distance alone
    assert nearest_seat(2.0, 2.0, [left, middle]) is None
