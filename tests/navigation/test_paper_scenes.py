"""Seed 001's four scenes (its Figure 6) as scenario files: what the paper reports for the
presets A (close), B (in front) and C (short path), checked qualitatively."""

from __future__ import annotations

import math
from functools import cache

import pytest
from nav_sim import SCENES, angle_off, sim
from py_trees.common import Status

from sim_adapters.sim.scenario import load_scenario
from skills.approach import ApproachSocially
from skills.navigation.approach import (
    DEFAULT,
    PRESET_A,
    PRESET_B,
    PRESET_C,
    ApproachGoal,
    ApproachWeights,
    choose_goal,
)
from skills.navigation.costmap import LayeredCostmap
from skills.navigation.path_checks import planned_space_time
from skills.navigation.proxemics import PersonState
from world_model.places import SemanticMap

PRESETS = (PRESET_A, PRESET_B, PRESET_C, DEFAULT)


@cache
def scene(name: str) -> tuple[SemanticMap, LayeredCostmap, list[PersonState], tuple[float, float]]:
    sc = load_scenario(SCENES / f"{name}.yaml")
    places = sc.semantic_map()
    cm = LayeredCostmap.from_map(places)
    people = [PersonState(i + 1, *p.start) for i, p in enumerate(sc.people) if p.start]
    cm.update(people=people)
    return places, cm, people, (sc.robot.start[0], sc.robot.start[1])


def goal(name: str, w: ApproachWeights) -> ApproachGoal:
    _, cm, people, start = scene(name)
    g, _ = choose_goal(cm, start, people[0], w)
    assert isinstance(g, ApproachGoal), g
    return g


@pytest.mark.parametrize("name", ["approach_scene1", "approach_scene2", "approach_scene3",
                                  "approach_scene4a", "approach_scene4b"])  # fmt: skip
def test_every_preset_finds_a_goal_in_the_band_facing_the_target(name: str) -> None:
    target = scene(name)[2][0]
    for w in PRESETS:
        g = goal(name, w)
        d = math.hypot(g.x_m - target.x_m, g.y_m - target.y_m)
        assert 0.46 <= d <= 1.2, (w.name, d)
        assert angle_off(g.theta_rad, math.atan2(target.y_m - g.y_m, target.x_m - g.x_m)) < 1e-6


def test_scene1_a_gets_close_out_of_view_b_goes_in_front_across_the_table() -> None:
    a, b = goal("approach_scene1", PRESET_A), goal("approach_scene1", PRESET_B)
    assert a.out_of_view and a.admissible > 0  # in-view goals existed: B found one
    assert not b.out_of_view and b.alpha_rad < 0.2
    assert a.distance_m < b.distance_m
    assert b.y_m < 2.75  # beyond the desk's near edge, the person sits behind it


def test_scene2_the_l_table_leaves_fewer_goals_and_none_on_its_side() -> None:
    for w in PRESETS:
        one, two = goal("approach_scene1", w), goal("approach_scene2", w)
        assert two.admissible < one.admissible
        assert two.x_m < 3.2  # the table's side leg covers the target's left
    assert goal("approach_scene2", PRESET_A).out_of_view
    assert not goal("approach_scene2", PRESET_B).out_of_view


def test_scene3_b_may_pick_the_other_room_and_c_does_not() -> None:
    places = scene("approach_scene3")[0]

    def room(g: ApproachGoal) -> str:
        r = places.room_at(g.x_m, g.y_m)
        assert r is not None
        return r.name

    b, c = goal("approach_scene3", PRESET_B), goal("approach_scene3", PRESET_C)
    assert room(b) == "next_room" and not b.out_of_view  # "in front", behind the wall
    assert room(c) == "office" and c.path_length_m < b.path_length_m
    assert room(goal("approach_scene3", DEFAULT)) == "office"  # ours wants a line of sight


def test_scene4_no_goal_in_the_talkers_personal_space_and_c_follows_the_start() -> None:
    for name in ("approach_scene4a", "approach_scene4b"):
        talkers = scene(name)[2][1:]
        for w in PRESETS:
            g = goal(name, w)
            assert min(math.hypot(g.x_m - t.x_m, g.y_m - t.y_m) for t in talkers) >= 1.2
            assert planned_space_time(g.path_m, talkers).intimate_s == 0.0
    ca, cb = goal("approach_scene4a", PRESET_C), goal("approach_scene4b", PRESET_C)
    sa, sb = scene("approach_scene4a")[3], scene("approach_scene4b")[3]
    assert math.hypot(ca.x_m - cb.x_m, ca.y_m - cb.y_m) > 1.0
    assert math.hypot(ca.x_m - sa[0], ca.y_m - sa[1]) < math.hypot(cb.x_m - sa[0], cb.y_m - sa[1])
    assert math.hypot(cb.x_m - sb[0], cb.y_m - sb[1]) < math.hypot(ca.x_m - sb[0], ca.y_m - sb[1])


def test_scene3_preset_b_drives_into_the_other_room_in_the_simulator() -> None:
    s = sim("approach_scene3")
    s.mirror()
    skill = ApproachSocially(s.ctx, s.track_of("target"), weights=PRESET_B)
    assert s.run(skill, max_s=60) is Status.SUCCESS, skill.feedback_message
    x, y = s.robot_xy()
    room = s.world.places.room_at(x, y)
    assert room is not None and room.name == "next_room"
