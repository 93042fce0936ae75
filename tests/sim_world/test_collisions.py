"""Contacts: recorded once per contact onset, the robot never passes through, penalties capped."""

from __future__ import annotations

import math

from sim_world_helpers import person, scenario

from executive.adapter import AdapterOptions
from executive.events import COLLISION, SCORE, ListSink
from sim_adapters.sim.adapter import SimSession
from sim_adapters.sim.world import SimWorld
from tasks.inspection import TASK

WALL_FACE_Y = 3.5 - 0.06  # the hallway's north wall, inner face [m]


def pushing_world(**overrides: object) -> tuple[SimWorld, ListSink]:
    sink = ListSink()
    sc = scenario({"people": [], "robot": {"start": [2.5, 2.8, 1.570796]}, **overrides})
    return SimWorld(sc, seed=0, sink=sink), sink


def test_wall_contact_is_recorded_once_and_not_penetrated() -> None:
    world, sink = pushing_world()
    world.base.set_velocity(0.3, 0.0)
    world.run_for(5.0)  # reaches the wall after ~1.5 s, then keeps pushing
    events = sink.of_kind(COLLISION)
    assert len(events) == 1
    assert events[0].data["kind"] == "wall" and events[0].data["with"].startswith("wall:")
    assert abs(events[0].data["y_m"] - 3.5) < 0.02  # on the wall's centre line
    assert world.robot.y_m + world.robot_radius_m <= WALL_FACE_Y + 0.011
    assert world.robot.v_mps == 0.0


def test_backing_off_and_touching_again_is_a_new_contact() -> None:
    world, sink = pushing_world()
    for _ in range(3):
        world.base.set_velocity(0.3, 0.0)
        world.run_for(3.0)
        world.base.set_velocity(-0.3, 0.0)
        world.run_for(1.0)
    assert len(sink.of_kind(COLLISION)) == 3
    assert [w for _, w in world.collisions] == [sink.of_kind(COLLISION)[0].data["with"]] * 3


def test_turning_in_contact_is_not_a_new_contact() -> None:
    world, sink = pushing_world()
    world.base.set_velocity(0.3, 0.0)
    world.run_for(3.0)
    world.base.set_velocity(0.3, 0.4)  # keeps pushing while turning along the wall
    world.run_for(1.0)
    assert len(sink.of_kind(COLLISION)) == 1


def test_driving_into_a_person() -> None:
    bob = person("bob", "Bob", [2.5, 2.0, 0.0], [{"do": "wait", "duration_s": 100}])
    world, sink = pushing_world(people=[bob], robot={"start": [2.5, 1.0, 1.570796]})
    world.base.set_velocity(0.4, 0.0)
    world.run_for(4.0)
    events = sink.of_kind(COLLISION)
    assert [e.data["with"] for e in events] == ["person:bob"]
    gap = 2.0 - world.robot.y_m
    assert gap >= world.robot_radius_m + 0.25 - 0.011


def test_driving_into_a_closed_door() -> None:
    sink = ListSink()
    sc = scenario(
        {"people": [person("ref", "Ref", [2.45, 0.55, 2.19], [{"do": "wait", "duration_s": 99}])]},
        base="apartment_inspection",
    )
    world = SimWorld(sc, seed=0, sink=sink)
    world.base.set_velocity(0.3, 0.0)
    world.run_for(6.0)
    assert [e.data["with"] for e in sink.of_kind(COLLISION)] == ["door:entrance"]
    assert world.robot.y_m < 0.0 - world.robot_radius_m + 0.03


def test_people_wait_for_the_robot_then_walk_around_it() -> None:
    walker = person("ann", "Ann", [2.5, 0.6, 1.570796], [{"do": "go_to", "target": [2.5, 3.0]}])
    world, sink = pushing_world(people=[walker], robot={"start": [2.5, 1.8, 0.0]})
    ann = world.person("ann")
    closest = []
    waited = []
    for _ in range(200):  # 10 s
        world.step()
        closest.append(math.hypot(ann.x_m - world.robot.x_m, ann.y_m - world.robot.y_m))
        waited.append(ann.speed_mps == 0.0)
    assert ann.finished and math.hypot(ann.x_m - 2.5, ann.y_m - 3.0) < 0.1
    assert min(closest) >= world.robot_radius_m + 0.25
    assert sum(waited) * world.dt_s >= 1.5, "she first waits for the robot to move"
    assert not sink.of_kind(COLLISION)


def test_collision_penalty_is_scored_and_capped() -> None:
    sheet = TASK.score_sheet("2025")
    sc = scenario({"people": [], "robot": {"start": [2.5, 2.8, 1.570796]}})
    options = AdapterOptions("inspection", "2025", sheet, None, "apartment_inspection", 0)
    session = SimSession(sc, options)
    sink = ListSink()
    session.attach(sink)
    world = session.world
    for _ in range(5):
        world.base.set_velocity(0.3, 0.0)
        world.run_for(3.0)
        world.base.set_velocity(-0.3, 0.0)
        world.run_for(1.0)
    assert len(sink.of_kind(COLLISION)) == 5
    penalties = [e for e in sink.of_kind(SCORE) if e.data["item"] == "collision"]
    assert len(penalties) == 3 and all(e.data["points"] == -30 for e in penalties)
    assert session.referee.summary().score == -90
