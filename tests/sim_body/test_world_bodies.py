"""SimWorld.bodies(): postures, gait, sway and gestures of scripted people, per seed."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

from executive.adapter import ScenarioError
from sim_adapters.sim.body import Aid, ArmPose, Body, Posture, keypoints_3d, leg_sections
from sim_adapters.sim.world import SimWorld

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "sim_world"))
from sim_world_helpers import person, run_until, scenario  # noqa: E402

ROBOT_AWAY = {"start": [1.55, 1.4, -1.570796]}


def world_with(people: list[dict], seed: int = 0) -> SimWorld:
    return SimWorld(scenario({"people": people, "robot": ROBOT_AWAY}), seed=seed)


def body_of(world: SimWorld, pid: str) -> Body:
    return next(b for b in world.bodies() if b.id == pid)


def test_bodies_are_the_present_people_where_they_are() -> None:
    world = world_with(
        [
            person("ann", "Ann", [4.0, 1.0, 0.5], [], height_m=1.62, walking_aid="walker"),
            person("bob", "Bob", None, [{"do": "arrive", "at": "entrance", "t_s": 5.0}]),
        ]
    )
    bodies = world.bodies()
    assert [b.id for b in bodies] == ["ann"]
    b = bodies[0]
    assert (b.state.x_m, b.state.y_m, b.state.theta_rad) == (4.0, 1.0, 0.5)
    assert b.state.posture is Posture.STANDING and b.state.arm is ArmPose.DOWN
    assert b.params.height_m == 1.62 and b.params.aid is Aid.WALKER
    assert b.state.stride_m == 0.0
    world.run_for(5.1)
    assert [b.id for b in world.bodies()] == ["ann", "bob"]


def test_walking_swings_the_legs_and_sitting_sits() -> None:
    script = [{"do": "go_to", "target": [8.0, 1.2]}, {"do": "sit", "seat": "armchair_east"}]
    world = world_with([person("ann", "Ann", [4.0, 1.2, 0.0], script)])
    world.run_for(1.5)
    b = body_of(world, "ann")
    assert b.state.stride_m > 0.2
    phases, gaps = [], []
    for _ in range(30):
        world.step()
        b = body_of(world, "ann")
        phases.append(b.state.gait_phase_rad)
        legs = leg_sections(b, 0.3)
        gaps.append(float(np.hypot(*(legs[0, :2] - legs[1, :2]))))
    assert len(set(phases)) == 30, "the phase advances every step"
    assert min(gaps) < 0.12 < 0.3 < max(gaps), "legs merge and separate while walking"
    ann = world.person("ann")
    assert run_until(world, lambda: ann.finished, 20.0)
    world.run_for(1.0)
    b = body_of(world, "ann")
    assert b.state.posture is Posture.SITTING and b.state.stride_m == 0.0
    assert keypoints_3d(b)[9, 2] == pytest.approx(0.45, abs=0.01), "knee at seat height"


def test_standing_people_sway_a_little_and_differently_per_seed() -> None:
    def track(seed: int) -> np.ndarray:
        world = world_with([person("ann", "Ann", [4.0, 1.2, 0.0], [])], seed)
        out = []
        for _ in range(200):
            world.step()
            out.append(body_of(world, "ann").state.sway_m)
        return np.array(out)

    a, a2, b = track(1), track(1), track(2)
    assert np.array_equal(a, a2), "same seed, same sway"
    assert not np.allclose(a, b), "another seed sways otherwise"
    assert np.max(np.hypot(a[:, 0], a[:, 1])) < 0.03
    assert np.ptp(a[:, 0]) > 0.002


def test_pacing_steps_sideways() -> None:
    script = [{"do": "pace", "amplitude_m": 0.5, "period_s": 6.0, "duration_s": 12.0}]
    world = world_with([person("ann", "Ann", [4.0, 1.2, 0.0], script)])
    world.run_for(1.5)  # moving fastest near t = 0, 3, 6 s
    b = body_of(world, "ann")
    assert b.state.stride_m > 0.05
    assert abs(abs(b.state.gait_dir_rad) - math.pi / 2) < 0.1
    k = keypoints_3d(b)
    assert k[10, 1] < k[13, 1], "the feet never cross"


def test_gesture_step_raises_the_arm_for_its_duration_while_the_script_goes_on() -> None:
    script = [
        {"do": "gesture", "arm": "waving", "duration_s": 3.0},
        {"do": "go_to", "target": [5.0, 1.2]},
        {"do": "gesture", "arm": "raised_hand"},
    ]
    world = world_with([person("ann", "Ann", [4.0, 1.2, 0.0], script)])
    world.run_for(0.5)
    b = body_of(world, "ann")
    assert b.state.arm is ArmPose.WAVING
    assert b.state.x_m > 4.2, "she walks while waving"
    world.run_for(3.0)
    assert body_of(world, "ann").state.arm is ArmPose.RAISED_HAND
    world.run_for(30.0)
    assert body_of(world, "ann").state.arm is ArmPose.RAISED_HAND, "no duration: it stays"


def test_waving_ends_after_its_duration() -> None:
    script = [
        {"do": "gesture", "arm": "pointing", "duration_s": 2.0},
        {"do": "wait", "duration_s": 9},
    ]
    world = world_with([person("ann", "Ann", [4.0, 1.2, 0.0], script)])
    world.run_for(1.9)
    assert body_of(world, "ann").state.arm is ArmPose.POINTING
    world.run_for(0.2)
    assert body_of(world, "ann").state.arm is ArmPose.DOWN


def test_lie_down_on_the_sofa_and_stand_up() -> None:
    script = [{"do": "lie_down", "on": "sofa"}, {"do": "wait", "duration_s": 3}, {"do": "stand_up"}]
    world = world_with([person("ann", "Ann", [5.0, 1.2, 0.0], script)])
    ann = world.person("ann")
    assert run_until(world, lambda: ann.lying, 20.0)
    b = body_of(world, "ann")
    assert b.state.posture is Posture.LYING
    assert (b.state.x_m, b.state.y_m) == pytest.approx((6.5, 3.95))
    assert abs(math.cos(b.state.theta_rad)) == pytest.approx(1.0), "along the sofa"
    pts = keypoints_3d(b)
    assert np.all(pts[:, 2] > 0.42) and np.ptp(pts[:, 0]) > 1.2
    assert run_until(world, lambda: ann.finished, 10.0)
    b = body_of(world, "ann")
    assert b.state.posture is Posture.STANDING
    assert world.house.walkable(b.state.x_m, b.state.y_m), "back on the floor beside the sofa"


def test_lie_down_on_the_floor_and_walking_stands_up() -> None:
    script = [
        {"do": "lie_down"},
        {"do": "wait", "duration_s": 2},
        {"do": "go_to", "target": [5.0, 1.2]},
    ]
    world = world_with([person("ann", "Ann", [4.0, 1.2, 0.0], script)])
    world.run_for(1.0)
    b = body_of(world, "ann")
    assert b.state.posture is Posture.LYING
    assert keypoints_3d(b)[:, 2].max() < 0.35
    ann = world.person("ann")
    assert run_until(world, lambda: ann.finished, 10.0)
    assert body_of(world, "ann").state.posture is Posture.STANDING


def test_lie_down_needs_a_sofa_or_bed() -> None:
    with pytest.raises(ScenarioError, match=r"script\[0\]\.on: unknown sofa or bed 'coffee_table'"):
        world_with(
            [person("ann", "Ann", [4.0, 1.2, 0.0], [{"do": "lie_down", "on": "coffee_table"}])]
        )


def test_person_body_fields_are_validated() -> None:
    with pytest.raises(ScenarioError, match="skin_colour"):
        world_with([person("ann", "Ann", [4.0, 1.2, 0.0], [], skin_colour="green")])
    with pytest.raises(ScenarioError, match="leg_radius_m"):
        world_with([person("ann", "Ann", [4.0, 1.2, 0.0], [], leg_radius_m=0.5)])
    world = world_with(
        [person("ann", "Ann", [4.0, 1.2, 0.0], [], shoulder_width_m=0.5, leg_radius_m=0.05)]
    )
    b = body_of(world, "ann")
    assert b.params.shoulder_width_m == 0.5 and b.params.leg_radius_m == 0.05


def test_the_same_seed_gives_the_same_bodies() -> None:
    def run(seed: int) -> list[Body]:
        world = SimWorld(scenario(), seed=seed)
        world.run_for(30.0)
        return world.bodies()

    assert run(7) == run(7)
