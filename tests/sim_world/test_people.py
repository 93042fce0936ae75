"""Scripted people: every step kind, and the shipped inspection referee's script."""

from __future__ import annotations

import math

import numpy as np
import pytest
from sim_world_helpers import person, run_until, scenario, wait

from executive.events import DOOR, TRUTH, ListSink
from executive.port import GoalStatus
from sim_adapters.sim.world import SimWorld
from world_model.geometry import Pose2D


def world_with(people: list[dict], sink: ListSink | None = None, **overrides: object) -> SimWorld:
    robot = overrides.pop("robot", {"start": [1.55, 2.6, 0.0]})
    return SimWorld(scenario({"people": people, "robot": robot, **overrides}), seed=0, sink=sink)


# --------------------------------------------------------------------------- the referee


def inspection(sink: ListSink) -> SimWorld:
    return SimWorld(scenario(base="apartment_inspection"), seed=0, sink=sink)


def test_referee_opens_the_entrance_at_3_s_and_the_clearance_jumps() -> None:
    sink = ListSink()
    world = inspection(sink)
    closed = world.door_clearance_m()
    assert closed == pytest.approx(1.2 - world.robot_radius_m, abs=0.01)  # the door at y = 0
    world.run_for(2.9)
    assert world.door_clearance_m() == closed
    world.run_for(0.2)
    opened = world.door_clearance_m()
    assert opened > closed + 2.0
    doors = sink.of_kind(DOOR)
    assert [(e.t_s, e.data["door"], e.data["open"]) for e in doors] == [(3.0, "entrance", True)]
    assert doors[0].data["by"] == "referee"


def test_referee_script_runs_through() -> None:
    world = inspection(ListSink())
    world.run_for(3.5)
    goal = world.place_xyth("inspection_point")
    nav = wait(world, world.base.navigate(world.nav, Pose2D(*goal), 0.15, 0.3), 30.0)
    assert nav.status is GoalStatus.SUCCEEDED
    wait(world, world.speech.say("Hello, my name is Athome."), 10.0)
    said_at = world.t_s
    first = wait(world, world.speech.listen(8.0), 20.0)
    assert first.result is not None and "continue" in first.result.text.lower()
    # The referee waited 5 s for the inspection, then spoke (13 words at 2.5 words/s).
    assert first.result.stamp_s - said_at == pytest.approx(5.0 + 13 / 2.5, abs=0.11)
    second = wait(world, world.speech.listen(10.0), 20.0)
    assert second.result is not None
    assert second.result.stamp_s - first.result.stamp_s == pytest.approx(8.0, abs=0.06)


def test_referee_keeps_waiting_while_the_robot_is_elsewhere() -> None:
    world = inspection(ListSink())
    world.run_for(20.0)
    ref = world.person("referee")
    assert ref.step_index == 2  # wait_for_robot at the inspection point


# --------------------------------------------------------------------------- step kinds


def test_arrive_ring_bell_and_wait_until() -> None:
    sink = ListSink()
    script = [
        {"do": "arrive", "at": "entrance", "t_s": 2.0},
        {"do": "ring_bell"},
        {"do": "wait_until", "t_s": 4.0},
        {"do": "knock"},
    ]
    world = world_with([person("g", "Gina", None, script)], sink)
    g = world.person("g")
    world.run_for(1.9)
    assert not g.present
    truth = sink.of_kind(TRUTH)[-1].data
    assert truth["people"] == {"g": None}
    world.run_for(0.2)
    assert g.present and (g.x_m, g.y_m) == world.place_xyth("entrance")[:2]
    bells = sink.of_kind("doorbell")
    assert len(bells) == 1 and bells[0].t_s == pytest.approx(2.0)
    world.run_for(2.0)
    knocks = sink.of_kind("knock")
    assert len(knocks) == 1 and knocks[0].data["door"] == "entrance"
    assert knocks[0].t_s == pytest.approx(4.0)


def test_go_to_walks_at_its_speed_around_walls() -> None:
    script = [{"do": "go_to", "target": "living_room", "speed_mps": 0.5}]
    world = world_with(
        [person("w", "Walt", [1.0, 1.0, 0.0], script)], robot={"start": [1.55, 3.0, 0.0]}
    )
    w = world.person("w")
    path = world.people_host.plan_walk((1.0, 1.0), world.place_xyth("living_room")[:2], False)
    assert path is not None
    length = float(np.sum(np.hypot(*np.diff(path, axis=0).T)))
    assert run_until(world, lambda: w.finished, 60.0)
    assert world.t_s == pytest.approx(length / 0.5, abs=0.2)
    assert math.hypot(w.x_m - 4.0, w.y_m - 2.6) < 0.06


def test_open_door_walks_within_reach_first() -> None:
    sink = ListSink()
    script = [{"do": "open_door", "door": "entrance"}]
    world = SimWorld(
        scenario(
            {"people": [person("o", "Otto", [4.5, 3.0, 0.0], script)]}, base="apartment_inspection"
        ),
        seed=0,
        sink=sink,
    )
    o = world.person("o")
    assert run_until(world, lambda: o.finished, 30.0)
    door = world.door("entrance")
    assert door.is_open
    assert door.distance_m(o.x_m, o.y_m) <= 1.5
    assert sink.of_kind(DOOR)[0].t_s > 2.0, "he had to walk from the living room"


def test_close_door_waits_until_the_doorway_is_free() -> None:
    script = [{"do": "close_door", "door": "hallway_living_room"}]
    robot_in_door = {"start": [3.0, 1.75, 0.0]}
    world = world_with([person("c", "Cleo", [2.2, 1.0, 0.0], script)], robot=robot_in_door)
    world.run_for(3.0)
    assert world.door("hallway_living_room").is_open
    world.base.set_velocity(0.4, 0.0)
    world.run_for(1.5)
    world.base.stop()
    assert run_until(world, lambda: not world.door("hallway_living_room").is_open, 3.0)


def test_leave_walks_out_and_disappears() -> None:
    sink = ListSink()
    script = [{"do": "leave", "via": "exit"}]
    world = world_with([person("l", "Leo", [8.5, 2.0, 0.0], script)], sink)
    l_ = world.person("l")
    assert run_until(world, lambda: l_.finished, 30.0)
    assert not l_.present
    assert sink.of_kind("person_left")[0].data == {"person": "l", "via": "exit"}
    world.run_for(0.5)
    assert sink.of_kind(TRUTH)[-1].data["people"]["l"] is None


def test_leave_opens_a_closed_door() -> None:
    script = [{"do": "leave", "via": "entrance"}]
    world = SimWorld(
        scenario(
            {"people": [person("l", "Leo", [2.45, 0.55, 0.0], script)]}, base="apartment_inspection"
        ),
        seed=0,
    )
    assert run_until(world, lambda: world.person("l").finished, 30.0)
    assert world.door("entrance").is_open and not world.person("l").present


def test_sit_on_a_given_seat() -> None:
    script = [{"do": "sit", "seat": "armchair_east"}]
    world = world_with([person("s", "Sam", [6.5, 1.2, 0.0], script)])
    s = world.person("s")
    assert run_until(world, lambda: s.finished, 30.0)
    assert s.seat == "armchair_east" and s.sitting
    assert (s.x_m, s.y_m, s.theta_rad) == world.house.seat_xyth("armchair_east")


def test_sit_without_seat_waits_for_the_robot_to_point() -> None:
    script = [{"do": "sit"}]
    world = world_with(
        [person("s", "Sam", [4.0, 1.5, 0.0], script)], robot={"start": [4.0, 2.6, 0.0]}
    )
    s = world.person("s")
    world.run_for(5.0)
    assert not s.sitting and s.speed_mps == 0.0
    point = world.gestures.point_at(7.1, 3.9, 0.5)  # at the right end of the sofa
    world.run_for(1.0)
    assert point.status is GoalStatus.ACTIVE, "pointing takes about 1.5 s"
    world.run_for(0.6)
    assert point.status is GoalStatus.SUCCEEDED
    assert world.gestures.pointed[-1][1:] == (7.1, 3.9, 0.5)
    assert run_until(world, lambda: s.finished, 30.0)
    assert s.seat == "sofa_right"


def test_pace_oscillates_sideways() -> None:
    script = [{"do": "pace", "amplitude_m": 0.5, "period_s": 4.0, "duration_s": 8.0}]
    world = world_with(
        [person("p", "Pia", [5.5, 1.5, 0.0], script)], robot={"start": [4.0, 2.6, 0.0]}
    )
    p = world.person("p")
    ys, xs = [], []
    for _ in range(int(8.0 / world.dt_s)):
        world.step()
        xs.append(p.x_m)
        ys.append(p.y_m)
    assert max(ys) == pytest.approx(2.0, abs=0.01) and min(ys) == pytest.approx(1.0, abs=0.01)
    assert np.ptp(xs) < 1e-9, "facing +x, pacing is along y"
    world.step()
    assert p.finished


def test_swap_seats() -> None:
    a = person(
        "a",
        "Ann",
        [5.6, 3.2, 0.0],
        [
            {"do": "sit", "seat": "sofa_left"},
            {"do": "wait", "duration_s": 2},
            {"do": "swap_seats", "with": "b"},
        ],
    )
    b = person("b", "Ben", [7.4, 3.2, 0.0], [{"do": "sit", "seat": "sofa_right"}])
    world = world_with([a, b], robot={"start": [4.0, 1.2, 0.0]})
    assert run_until(world, lambda: world.person("a").finished, 60.0)
    assert world.person("a").seat == "sofa_right" and world.person("b").seat == "sofa_left"
    assert not world.person("b").held


def test_follow_robot_keeps_a_metre_behind_until_the_place() -> None:
    script = [{"do": "follow_robot", "until": "living_room"}]
    world = world_with(
        [person("f", "Fay", [1.55, 0.6, 1.57], script)], robot={"start": [1.55, 1.6, 0.0]}
    )
    f = world.person("f")
    handle = world.base.navigate(world.nav, Pose2D(*world.place_xyth("living_room")), 0.15, 0.3)
    gaps = []
    while not handle.status.done and world.t_s < 60.0:
        world.step()
        gaps.append(math.hypot(f.x_m - world.robot.x_m, f.y_m - world.robot.y_m))
    assert handle.status is GoalStatus.SUCCEEDED
    assert min(gaps) >= 0.5
    assert max(gaps[40:]) < 2.5
    assert run_until(world, lambda: f.finished, 5.0)
    assert math.hypot(f.x_m - world.robot.x_m, f.y_m - world.robot.y_m) < 2.0


def test_sit_prefers_a_free_seat_near_where_the_robot_points() -> None:
    host = person("h", "Hal", [6.5, 3.3, 0.0], [{"do": "sit", "seat": "sofa_middle"}])
    guest = person("g", "Gus", [4.5, 1.5, 0.0], [{"do": "wait", "duration_s": 5}, {"do": "sit"}])
    world = world_with([host, guest], robot={"start": [4.0, 2.6, 0.0]})
    world.run_for(5.0)
    assert world.person("h").seat == "sofa_middle"
    world.gestures.point_at(6.5, 3.9, 0.5)  # at the host
    assert run_until(world, lambda: world.person("g").finished, 30.0)
    assert world.person("g").seat in ("sofa_left", "sofa_right")
    assert world.person("h").seat == "sofa_middle"
