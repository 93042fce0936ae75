"""The planner: scikit-image's MCP against our own Dijkstra, the certified window, paths."""

from __future__ import annotations

import math

import numpy as np
import pytest
from nav_helpers import walled_rooms

from skills.navigation.costmap import INSCRIBED, LayeredCostmap
from skills.navigation.grid import GridSpec
from skills.navigation.planner import (
    distance_field,
    field_in_window,
    plan_path,
    polyline_length_m,
    reference_dijkstra,
    thin_waypoints,
    traversal_factor,
)
from skills.navigation.proxemics import PersonState


def random_factor(seed: int, shape: tuple[int, int] = (40, 50)) -> np.ndarray:
    rng = np.random.default_rng(seed)
    master = rng.integers(0, 200, size=shape).astype(np.uint8)
    master[rng.random(shape) < 0.2] = INSCRIBED
    master[0, 0] = 0
    return traversal_factor(master)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_mcp_field_equals_our_dijkstra(seed: int) -> None:
    factor = random_factor(seed)
    spec = GridSpec((0.0, 0.0), 0.05, factor.shape)
    f = field_in_window(factor, spec, (0, 0), slice(0, factor.shape[0]), slice(0, factor.shape[1]))
    ref = reference_dijkstra(factor, (0, 0)) * spec.resolution_m
    assert f.full
    np.testing.assert_allclose(f.cost_m, ref, rtol=1e-9, atol=1e-12)
    assert np.isinf(f.cost_m).any()  # some cells walled in


def test_path_length_field_matches_the_traced_path() -> None:
    factor = random_factor(5)
    spec = GridSpec((0.0, 0.0), 0.05, factor.shape)
    f = field_in_window(factor, spec, (0, 0), slice(0, 40), slice(0, 50))
    reached = np.argwhere(np.isfinite(f.cost_m))
    for r, c in reached[:: max(1, len(reached) // 25)]:
        path = f.path_to(int(r), int(c))
        assert polyline_length_m(path) == pytest.approx(float(f.length_m[r, c]), abs=1e-9)
        assert float(f.length_m[r, c]) <= float(f.cost_m[r, c]) + 1e-12  # factor >= 1


@pytest.mark.parametrize("seed", range(6))
def test_windowed_field_is_exact_where_certified(seed: int) -> None:
    rng = np.random.default_rng(seed)
    master = np.zeros((160, 160), dtype=np.uint8)
    for _ in range(25):  # random wall pieces
        r, c = rng.integers(0, 150, size=2)
        if rng.random() < 0.5:
            master[r, c : c + rng.integers(5, 60)] = INSCRIBED
        else:
            master[r : r + rng.integers(5, 60), c] = INSCRIBED
    factor = traversal_factor(master)
    spec = GridSpec((0.0, 0.0), 0.05, master.shape)
    start = (80, 80)
    factor[start] = 1.0
    targets = rng.integers(60, 100, size=(20, 2))
    targets = targets[np.isfinite(factor[targets[:, 0], targets[:, 1]])]
    f = distance_field(factor, spec, start, targets, margin_m=0.3)
    full = field_in_window(factor, spec, start, slice(0, 160), slice(0, 160))
    np.testing.assert_allclose(
        f.cost_at(targets[:, 0], targets[:, 1]), full.cost_m[targets[:, 0], targets[:, 1]]
    )


def test_path_goes_through_the_door_and_around_a_person() -> None:
    cm = LayeredCostmap.from_map(walled_rooms())
    factor = traversal_factor(cm.master())
    plan = plan_path(factor, cm.spec, (1.0, 1.0), (7.0, 1.0))
    assert plan.ok
    door = np.hypot(plan.path_m[:, 0] - 4.0, plan.path_m[:, 1] - 3.0).min()
    assert door < 0.3  # through the doorway at (4, 2.5-3.5)
    assert plan.length_m == pytest.approx(polyline_length_m(plan.path_m), abs=0.01)
    assert plan.length_m > math.hypot(3.0, 2.0) * 2  # the wall forces the detour
    # A person standing on the straight line in an open room is passed at a distance.
    open_room = LayeredCostmap.from_map(walled_rooms(split_x_m=None))
    straight = plan_path(traversal_factor(open_room.master()), open_room.spec, (1, 3), (7, 3))
    open_room.update(people=[PersonState(1, 4.0, 3.0, math.pi / 2)])
    social = plan_path(traversal_factor(open_room.master()), open_room.spec, (1, 3), (7, 3))
    assert np.hypot(straight.path_m[:, 0] - 4, straight.path_m[:, 1] - 3).min() < 0.1
    assert np.hypot(social.path_m[:, 0] - 4, social.path_m[:, 1] - 3).min() > 0.9


def test_no_path_says_why() -> None:
    cm = LayeredCostmap.from_map(walled_rooms(door_y_m=(2.9, 3.1)))  # doorway too narrow
    plan = plan_path(traversal_factor(cm.master()), cm.spec, (1.0, 1.0), (7.0, 1.0))
    assert not plan.ok and plan.reason == "no path to the goal"
    snapped = plan_path(traversal_factor(cm.master()), cm.spec, (3.75, 1.0), (1.0, 1.0))
    assert snapped.ok  # a start too close to the wall snaps to the free cell beside it
    tabled = LayeredCostmap.from_map(walled_rooms(furniture=(("t", (1.0, 1.0, 3.0, 3.0)),)))
    inside = plan_path(traversal_factor(tabled.master()), tabled.spec, (2.0, 2.0), (1.0, 4.0))
    assert inside.reason == "the start is inside an obstacle"


def test_thin_waypoints_keeps_ends_and_spacing() -> None:
    path = np.stack([np.linspace(0, 2, 41), np.zeros(41)], axis=1)
    thin = thin_waypoints(path, 0.2)
    assert thin[0].tolist() == [0, 0] and thin[-1].tolist() == [2, 0]
    assert np.all(np.diff(thin[:, 0])[:-1] >= 0.2 - 1e-9) and len(thin) == 11
