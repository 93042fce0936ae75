"""A* planning on the inflated grid: doorways, optimality, free space and failure reasons."""

import math

import numpy as np
import pytest

from sim_adapters.sim.nav.occupancy import OccupancyGrid
from sim_adapters.sim.nav.planner import obstacle_cost_field, plan_path, polyline_length_m

ROBOT_R = 0.3
OUTER = [
    [0.0, 0.0, 12.0, 0.0, 0.1],
    [12.0, 0.0, 12.0, 10.0, 0.1],
    [12.0, 10.0, 0.0, 10.0, 0.1],
    [0.0, 10.0, 0.0, 0.0, 0.1],
]
# Dividing wall at x = 6 with a 1 m doorway for y in [4, 5].
WALL_WITH_DOOR = [[6.0, 0.0, 6.0, 4.0, 0.1], [6.0, 5.0, 6.0, 10.0, 0.1]]
START, GOAL = (2.0, 8.0), (10.0, 6.0)


def _grid(walls, polygons=()) -> OccupancyGrid:
    raw = OccupancyGrid.from_geometry((0.0, 0.0, 12.0, 10.0), np.array(walls), list(polygons))
    return raw.inflated(ROBOT_R)


@pytest.fixture(scope="module")
def two_rooms() -> OccupancyGrid:
    return _grid(OUTER + WALL_WITH_DOOR)


def _dense(path: np.ndarray, step_m: float = 0.01) -> np.ndarray:
    pts = [path[:1]]
    for a, b in zip(path[:-1], path[1:], strict=True):
        n = max(2, math.ceil(np.hypot(*(b - a)) / step_m) + 1)
        t = np.linspace(0.0, 1.0, n)[1:, None]
        pts.append(a * (1 - t) + b * t)
    return np.vstack(pts)


def _crossing_y(path: np.ndarray, x: float) -> float:
    for a, b in zip(path[:-1], path[1:], strict=True):
        if (a[0] - x) * (b[0] - x) <= 0 and a[0] != b[0]:
            return float(a[1] + (x - a[0]) / (b[0] - a[0]) * (b[1] - a[1]))
    raise AssertionError("path never crosses x")


def test_path_goes_through_the_doorway_and_is_near_shortest(two_rooms):
    result = plan_path(two_rooms, START, GOAL)
    assert result.ok, result.reason
    path = result.path_m
    np.testing.assert_allclose(path[0], START)
    np.testing.assert_allclose(path[-1], GOAL)
    assert 4.0 < _crossing_y(path, 6.0) < 5.0
    # The wall end at y = 5 grows by the robot radius; the taut string bends around
    # it, so this polyline through the bend is a slight under-estimate of the optimum.
    bend_y = 5.0 - ROBOT_R
    reference = polyline_length_m(np.array([START, (5.95, bend_y), (6.05, bend_y), GOAL]))
    assert 0.97 * reference <= result.length_m <= 1.10 * reference
    assert result.length_m == pytest.approx(polyline_length_m(path))
    assert len(path) <= 8  # shortcutting leaves few waypoints


def test_path_stays_in_free_space(two_rooms):
    result = plan_path(two_rooms, START, GOAL, cost_field=obstacle_cost_field(two_rooms))
    assert result.ok, result.reason
    assert np.all(two_rooms.free_at(_dense(result.path_m)))


def test_cost_field_keeps_the_path_away_from_walls():
    corridor = _grid(OUTER + [[0.0, 2.0, 12.0, 2.0, 0.1]])  # corridor 0 < y < 2
    start, goal = (0.8, 0.6), (11.2, 0.6)  # 0.6 m from the bottom wall
    plain = plan_path(corridor, start, goal)
    costed = plan_path(corridor, start, goal, cost_field=obstacle_cost_field(corridor))
    assert plain.ok and costed.ok
    mid_plain = _dense(plain.path_m)[:, 1][np.abs(_dense(plain.path_m)[:, 0] - 6.0) < 0.05]
    mid_costed = _dense(costed.path_m)[:, 1][np.abs(_dense(costed.path_m)[:, 0] - 6.0) < 0.05]
    assert np.all(np.abs(mid_plain - 0.6) < 0.01)  # straight line
    # The default cost field wants 0.5 m clearance from the inflated walls, which
    # end at y = 0.35 (wall face 0.05 + robot radius 0.3): so y >= 0.85 - half a cell.
    assert np.all(mid_costed >= 0.85 - 0.025 - 1e-9) and np.all(mid_costed <= 1.0)
    assert costed.length_m > plain.length_m


def test_unreachable_goal_fails_with_reason():
    closed = _grid(OUTER + [[6.0, 0.0, 6.0, 10.0, 0.1]])
    result = plan_path(closed, START, GOAL)
    assert not result.ok
    assert result.reason == "no path from (2.00, 8.00) to (10.00, 6.00)"
    assert result.path_m.shape == (0, 2)


def test_blocked_goal_fails_or_snaps_within_tolerance(two_rooms):
    result = plan_path(two_rooms, START, (6.0, 7.0))
    assert not result.ok
    assert result.reason == "goal (6.00, 7.00) is inside an obstacle"
    snapped = plan_path(two_rooms, START, (6.0, 7.0), goal_tolerance_m=0.5)
    assert snapped.ok, snapped.reason
    end = snapped.path_m[-1]
    assert two_rooms.is_free(*end)
    assert 0.3 <= np.hypot(end[0] - 6.0, end[1] - 7.0) <= 0.5
    assert end[0] < 6.0  # the near side of the wall
    assert "snapped" in snapped.reason


def test_goal_outside_map_fails(two_rooms):
    result = plan_path(two_rooms, START, (13.0, 5.0))
    assert not result.ok and result.reason == "goal (13.00, 5.00) is outside the map"


def test_blocked_start_escapes_to_free_space(two_rooms):
    start = (5.8, 7.0)  # 0.15 m from the wall: inside the inflated obstacle
    assert not two_rooms.is_free(*start)
    result = plan_path(two_rooms, start, (2.0, 2.0))
    assert result.ok, result.reason
    np.testing.assert_allclose(result.path_m[0], start)
    assert np.all(two_rooms.free_at(_dense(result.path_m[1:])))
    assert "escaped" in result.reason
    assert np.hypot(*(result.path_m[1] - start)) < 0.25


def test_goal_in_the_start_cell(two_rooms):
    result = plan_path(two_rooms, (2.0, 2.0), (2.01, 2.02))
    assert result.ok
    np.testing.assert_allclose(result.path_m, [[2.0, 2.0], [2.01, 2.02]])
    assert result.length_m == pytest.approx(np.hypot(0.01, 0.02))


def test_bad_cost_field_is_rejected(two_rooms):
    with pytest.raises(ValueError, match="cost_field shape"):
        plan_path(two_rooms, START, GOAL, cost_field=np.zeros((3, 3)))
    with pytest.raises(ValueError, match="finite"):
        plan_path(two_rooms, (math.nan, 1.0), GOAL)


def test_planning_a_house_sized_map_with_costs(two_rooms):
    # Speed is measured by the benchmark harness, not asserted here.
    cost = obstacle_cost_field(two_rooms)
    result = plan_path(two_rooms, (1.0, 1.0), (11.0, 9.0), cost_field=cost)
    assert result.ok
