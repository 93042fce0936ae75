"""Seed 001's approach goal: candidates, constraints, Psi, the FOV fallback, presets."""

from __future__ import annotations

import math

import numpy as np
import pytest
from nav_helpers import walled_rooms

from skills.navigation.approach import (
    DEFAULT,
    FOV_RAD,
    PRESET_A,
    PRESET_B,
    PRESET_C,
    ApproachGoal,
    ApproachWeights,
    NoApproach,
    choose_goal,
    wrap,
)
from skills.navigation.costmap import LayeredCostmap
from skills.navigation.path_checks import planned_space_time
from skills.navigation.proxemics import PersonState


def approach(
    people: list[PersonState], robot: tuple[float, float], weights: ApproachWeights = DEFAULT,
    **room: object,
) -> ApproachGoal:  # fmt: skip
    cm = LayeredCostmap.from_map(walled_rooms(**room))  # type: ignore[arg-type]
    cm.update(people=people)
    goal, _ = choose_goal(cm, robot, people[0], weights)
    assert isinstance(goal, ApproachGoal), goal
    return goal


def in_view(goal: ApproachGoal, p: PersonState) -> bool:
    assert p.heading_rad is not None
    bearing = math.atan2(goal.y_m - p.y_m, goal.x_m - p.x_m)
    return abs(float(wrap(bearing - p.heading_rad))) <= FOV_RAD / 2


def test_default_goal_is_in_view_in_the_band_and_faces_the_person() -> None:
    target = PersonState(1, 3.0, 3.0, heading_rad=0.0)
    goal = approach([target], robot=(1.0, 1.0), split_x_m=None)  # robot behind the person
    d = math.hypot(goal.x_m - 3.0, goal.y_m - 3.0)
    assert 0.46 <= d <= 1.2 and d == pytest.approx(goal.distance_m)
    assert in_view(goal, target) and not goal.out_of_view
    facing = math.atan2(3.0 - goal.y_m, 3.0 - goal.x_m)
    assert abs(float(wrap(goal.theta_rad - facing))) < 1e-9
    assert goal.path_length_m > math.hypot(goal.x_m - 1.0, goal.y_m - 1.0) - 0.05
    assert len(goal.path_m) > 2 and goal.admissible <= goal.candidates
    terms = goal.terms()
    psi = DEFAULT.w_d * goal.distance_m + DEFAULT.w_alpha * goal.alpha_rad
    psi += DEFAULT.w_path * (goal.path_cost_m if DEFAULT.path_cost else goal.path_length_m)
    assert terms["psi"] == pytest.approx(psi, abs=1e-3)


def test_presets_trade_distance_angle_and_path() -> None:
    target = PersonState(1, 4.0, 3.0, heading_rad=0.0)
    robot = (1.0, 3.0)  # behind the person
    a = approach([target], robot, PRESET_A, split_x_m=None)
    b = approach([target], robot, PRESET_B, split_x_m=None)
    c = approach([target], robot, PRESET_C, split_x_m=None)
    assert a.distance_m < 0.65 and a.distance_m <= b.distance_m  # 0.57: body + inscribed
    assert b.alpha_rad < 0.1 and b.alpha_rad <= min(a.alpha_rad, c.alpha_rad)
    assert c.path_length_m <= min(a.path_length_m, b.path_length_m)


def test_no_admissible_goal_in_view_raises_the_minimum_distance() -> None:
    # Facing the right wall from 0.4 m: nothing in view is free.
    target = PersonState(1, 7.5, 3.0, heading_rad=0.0)
    goal = approach([target], (2.0, 3.0), PRESET_A, split_x_m=None)
    assert goal.min_distance_m == 0.70 and goal.distance_m >= 0.70 and goal.out_of_view


def test_goal_stays_out_of_other_peoples_personal_space() -> None:
    target = PersonState(1, 3.0, 3.0, heading_rad=0.0)
    others = [PersonState(2, 4.6, 3.0, math.pi), PersonState(3, 3.0, 4.4, -math.pi / 2)]
    for w in (DEFAULT, PRESET_A, PRESET_B, PRESET_C):
        goal = approach([target, *others], (1.0, 1.0), w, split_x_m=None)
        near = min(math.hypot(goal.x_m - o.x_m, goal.y_m - o.y_m) for o in others)
        assert near >= 1.2, (w.name, near)


@pytest.mark.parametrize("bystander_y_m", [3.6, 3.9, 4.1])
def test_path_keeps_out_of_a_bystanders_personal_space_when_it_can(bystander_y_m: float) -> None:
    # The straight way passes 0.6-1.1 m from the bystander; there is room to pass 1.2 m off.
    target = PersonState(1, 7.0, 3.0, heading_rad=math.pi)
    bystander = PersonState(2, 4.0, bystander_y_m, heading_rad=0.0)
    goal = approach([target, bystander], (1.0, 3.0), split_x_m=None)
    space = planned_space_time(goal.path_m, [bystander])
    assert space.personal_s == 0.0 and space.min_distance_m >= 1.2, space
    assert goal.path_length_m < 7.5  # around them, not far away


def test_unreachable_person_gives_a_reason() -> None:
    target = PersonState(1, 6.0, 3.0, heading_rad=0.0)
    cm = LayeredCostmap.from_map(walled_rooms(door_y_m=(2.9, 3.1)))  # door too narrow
    cm.update(people=[target])
    goal, cands = choose_goal(cm, (1.0, 1.0), target)
    assert isinstance(goal, NoApproach) and "reachable" in goal.reason
    assert goal.candidates == len(cands.rows) > 1000


@pytest.mark.parametrize("seed", range(5))
def test_windowed_choice_equals_the_whole_map_choice(seed: int) -> None:
    rng = np.random.default_rng(seed)
    pieces = tuple(
        (f"t{i}", (x, y, x + rng.uniform(0.4, 1.2), y + rng.uniform(0.4, 1.2)))
        for i, (x, y) in enumerate(rng.uniform(0.5, 6.5, size=(5, 2)))
    )
    rooms = walled_rooms(width_m=12, height_m=8, split_x_m=6, furniture=pieces)
    cm = LayeredCostmap.from_map(rooms)
    xy = rng.uniform([1.0, 1.0], [11.0, 7.0], size=(3, 2))
    people = [PersonState(i + 1, *xy[i], rng.uniform(-3, 3)) for i in range(3)]
    cm.update(people=people)
    for w in (DEFAULT, PRESET_C):
        small, _ = choose_goal(cm, (0.8, 0.8), people[0], w, margin_m=0.3)
        whole, _ = choose_goal(cm, (0.8, 0.8), people[0], w, margin_m=100.0)
        assert type(small) is type(whole)
        if isinstance(small, ApproachGoal) and isinstance(whole, ApproachGoal):
            assert (small.x_m, small.y_m) == (whole.x_m, whole.y_m)
            assert small.psi == pytest.approx(whole.psi)
