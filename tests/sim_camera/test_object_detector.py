"""The camera's simulated object detector: it finds what is in view and big enough, misses
what is hidden or far, and is wrong at a realistic rate (never handed the truth)."""

from __future__ import annotations

import math
from collections import Counter

from athome.testing.scenarios import derive, scenario_data
from sim_adapters.sim.perception_scenes import camera_in, shoot
from sim_adapters.sim.scenario.loader import load_scenario, resolve_scenario

SPOT = (4.0, 1.35, -math.pi / 2)  # the apartment's beverage-table spot, facing the drinks


def _labels(cam, at, n=60, tilt=-0.5):  # noqa: ANN001, ANN202
    got: Counter[str] = Counter()
    for t in range(n):
        for d in shoot(cam, [], at, tilt_rad=tilt, t_s=0.1 * (t + 1)).objects:
            got[d.label] += 1
    return got


def test_drinks_in_front_of_the_camera_are_found_mostly_with_the_right_label() -> None:
    cam = camera_in(load_scenario(resolve_scenario("apartment")), seed=3)
    got = _labels(cam, SPOT)
    for drink in ("water", "cola", "orange juice", "milk"):
        assert got[drink] >= 0.6 * 60, got
    wrong = sum(v for k, v in got.items() if k not in ("water", "cola", "orange juice", "milk"))
    assert 0 < wrong < 0.15 * sum(got.values()), got


def test_nothing_is_found_looking_away_and_a_table_without_drinks_shows_none() -> None:
    base = load_scenario(resolve_scenario("apartment"))
    cam = camera_in(base, seed=3)
    assert sum(_labels(cam, (4.0, 1.35, math.pi / 2), n=30, tilt=0.0).values()) == 0
    data = scenario_data(base)
    empty = derive(base, {"arena": {**data["arena"], "drinks": []}}, name="no-drinks")
    assert sum(_labels(camera_in(empty, seed=3), SPOT, n=30).values()) == 0


def test_far_drinks_are_found_less_often_than_near_ones() -> None:
    cam = camera_in(load_scenario(resolve_scenario("apartment")), seed=4)
    near = sum(_labels(cam, SPOT, n=40).values())
    far = sum(_labels(cam, (4.0, 4.2, -math.pi / 2), n=40, tilt=-0.2).values())  # 3.75 m
    assert 0 < far < 0.6 * near, (near, far)
