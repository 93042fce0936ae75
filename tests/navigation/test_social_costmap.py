"""The layered costmap: static, obstacle, inflation and proxemic layers and their master."""

from __future__ import annotations

import math

import numpy as np
import pytest
from nav_helpers import walled_rooms

from executive.port import LaserScan, Pose3D
from skills.navigation.costmap import (
    INSCRIBED,
    LETHAL,
    UNKNOWN,
    InflationParams,
    LayeredCostmap,
    obstacle_layer,
    scan_points_m,
)
from skills.navigation.grid import GridSpec
from skills.navigation.proxemics import PersonState, ProxemicParams, proxemic_layer


def cost_at(cm: LayeredCostmap, layer: np.ndarray, x: float, y: float) -> int:
    r, c = cm.spec.to_cell(x, y)
    return int(layer[int(r), int(c)])


def test_static_layer_walls_furniture_outside_and_doorway() -> None:
    cm = LayeredCostmap.from_map(walled_rooms(furniture=(("table", (1.0, 1.0, 2.0, 1.6)),)))
    s = cm.static.cost
    assert cost_at(cm, s, 4.0, 1.0) == LETHAL  # the dividing wall
    assert cost_at(cm, s, 4.0, 3.0) == 0  # its doorway
    assert cost_at(cm, s, 1.5, 1.3) == LETHAL  # the table
    assert cost_at(cm, s, -0.3, 3.0) == UNKNOWN  # outside every room
    assert cost_at(cm, s, 6.0, 3.0) == 0
    assert (
        cm.static.walls[cm.spec.to_cell(4.0, 1.0)]
        and not cm.static.walls[cm.spec.to_cell(1.5, 1.3)]
    )


def test_inflation_reaches_the_robot_radius_then_decays() -> None:
    params = InflationParams(robot_radius_m=0.25, inflation_m=0.35, decay_per_m=8.0)
    cm = LayeredCostmap.from_map(walled_rooms(split_x_m=None), inflation=params)
    m = cm.master()
    # The outer wall at x = 0 is 0.12 m thick: its face is at x = 0.06.
    assert cost_at(cm, m, 0.06 + 0.2, 3.0) == INSCRIBED
    c1, c2 = cost_at(cm, m, 0.06 + 0.35, 3.0), cost_at(cm, m, 0.06 + 0.5, 3.0)
    assert 0 < c2 < c1 < INSCRIBED
    assert cost_at(cm, m, 0.06 + 0.30 + 0.35 + 0.1, 3.0) == 0


def _scan(ranges_m: list[float]) -> LaserScan:
    """A scan from a sensor at (1, 1) facing +x: beam i at angle 0.1 * i [rad]."""
    r = np.array(ranges_m, dtype=np.float32)
    return LaserScan(0.0, Pose3D((1.0, 1.0, 0.3)), 0.0, 0.1 * (len(r) - 1), 0.1, 0.05, 10.0, r)


def test_obstacle_layer_marks_valid_returns_only() -> None:
    scan = _scan([2.03, 1.5, float("nan"), float("-inf"), float("inf"), 0.01, 12.0])
    pts = scan_points_m(scan)
    assert len(pts) == 2
    np.testing.assert_allclose(pts[1], [1 + 1.5 * math.cos(0.1), 1 + 1.5 * math.sin(0.1)], 1e-6)
    spec = GridSpec.covering((0, 0, 5, 5), 0.05)
    layer = obstacle_layer(spec, [scan])
    assert layer[spec.to_cell(3.03, 1.0)] == LETHAL and layer[spec.to_cell(*pts[1])] == LETHAL
    assert int((layer == LETHAL).sum()) == 2


def test_scan_obstacle_is_inflated_in_the_master() -> None:
    cm = LayeredCostmap.from_map(walled_rooms(split_x_m=None))
    cm.update(scans=[_scan([2.03])])
    assert cost_at(cm, cm.master(), 3.03 - 0.2, 1.0) == INSCRIBED
    cm.update(scans=[])  # no memory: the obstacle is gone with the next scan
    assert cost_at(cm, cm.master(), 3.03 - 0.2, 1.0) == 0


def test_grown_scan_obstacles_keep_the_inscribed_zone_further_off_but_not_the_walls() -> None:
    cm = LayeredCostmap.from_map(walled_rooms(split_x_m=None))
    cm.update(scans=[_scan([2.03])])
    assert cost_at(cm, cm.master(), 3.03 - 0.38, 1.0) < INSCRIBED
    wall = cost_at(cm, cm.master(), 0.06 + 0.35, 3.0)
    cm.obstacle_grow_m = 0.15
    cm.update(scans=[_scan([2.03])])
    assert cost_at(cm, cm.master(), 3.03 - 0.38, 1.0) == INSCRIBED
    assert cost_at(cm, cm.master(), 0.06 + 0.35, 3.0) == wall  # the map is not grown


def test_proxemic_gaussian_reaches_1_2_m_and_stretches_ahead() -> None:
    spec = GridSpec.covering((0, 0, 6, 6), 0.05)
    p = PersonState(1, 3.0, 3.0, heading_rad=0.0)
    flat = proxemic_layer(spec, [p], ProxemicParams())
    ahead = [int(flat[spec.to_cell(3.0 + d, 3.0)]) for d in (0.0, 0.4, 0.8, 1.15, 1.3)]
    assert ahead[0] > ahead[1] > ahead[2] > ahead[3] > 0 and ahead[4] == 0
    assert flat[spec.to_cell(3.0 - 0.8, 3.0)] == flat[spec.to_cell(3.0 + 0.8, 3.0)]  # symmetric
    long = proxemic_layer(spec, [p], ProxemicParams(front_stretch=1.5))
    assert long[spec.to_cell(3.0 + 1.5, 3.0)] > 0 and long[spec.to_cell(3.0 - 1.3, 3.0)] == 0
    walking = PersonState(2, 3.0, 3.0, heading_rad=0.0, vx_mps=0.0, vy_mps=1.0)
    moving = proxemic_layer(spec, [walking], ProxemicParams())
    assert moving[spec.to_cell(3.0, 3.0 + 1.6)] > 0 and moving[spec.to_cell(3.0, 3.0 - 1.3)] == 0


def test_master_leaves_out_the_target_layer_but_not_its_body() -> None:
    cm = LayeredCostmap.from_map(walled_rooms(split_x_m=None))
    cm.update(people=[PersonState(7, 3.0, 3.0, 0.0), PersonState(8, 6.0, 3.0, 0.0)])
    full, without = cm.master(), cm.master(exclude_ids=[7])
    assert cost_at(cm, full, 4.0, 3.0) > 0 and cost_at(cm, without, 4.0, 3.0) == 0
    assert cost_at(cm, without, 3.5, 3.0) == INSCRIBED  # body 0.27 m + inscribed 0.30 m
    assert cost_at(cm, without, 6.8, 3.0) > 0  # the other person's layer stays


def test_proxemic_params_are_checked() -> None:
    with pytest.raises(ValueError, match="peak"):
        ProxemicParams(peak=253)


def test_shipped_apartment_map_has_walls_with_doorways_cut() -> None:
    from sim_adapters.sim.scenario import load_scenario, resolve_scenario

    places = load_scenario(resolve_scenario("apartment")).semantic_map()
    assert places.walls
    cm = LayeredCostmap.from_map(places)
    for door in places.doors.values():
        assert cost_at(cm, cm.static.cost, *door.centre_m) == 0, door.name
    assert cost_at(cm, cm.static.cost, 3.0, 0.5) == LETHAL  # hallway | living room wall
    assert cost_at(cm, cm.static.cost, 6.5, 3.95) == LETHAL  # the sofa
