"""Occupancy grid rasterisation, lookups, inflation and distance field."""

import numpy as np
import pytest

from sim_adapters.sim.nav.occupancy import OccupancyGrid

BOUNDS = (0.0, 0.0, 4.0, 3.0)
WALL = np.array([[2.0, 0.0, 2.0, 3.0, 0.1]])  # vertical wall at x = 2, 10 cm thick
TABLE = np.array([[0.5, 0.5], [1.0, 0.5], [1.0, 1.0], [0.5, 1.0]])
POST = np.array([[3.0, 2.0, 0.2]])


@pytest.fixture
def grid() -> OccupancyGrid:
    return OccupancyGrid.from_geometry(BOUNDS, WALL, [TABLE], POST, resolution_m=0.05)


def test_shape_and_cell_conversions(grid):
    assert grid.shape == (60, 80)
    assert grid.bounds_m == pytest.approx(BOUNDS)
    assert grid.world_to_cell(0.07, 0.12) == (2, 1)
    assert grid.cell_to_world(2, 1) == pytest.approx((0.075, 0.125))
    rows, cols = grid.world_to_cell(np.array([0.0, 3.99]), np.array([0.0, 2.99]))
    np.testing.assert_array_equal(rows, [0, 59])
    np.testing.assert_array_equal(cols, [0, 79])


def test_shapes_are_occupied_and_free_space_is_free(grid):
    assert not grid.is_free(2.0, 1.5)  # wall centre line
    assert not grid.is_free(2.04, 1.5)  # inside the wall's thickness
    assert grid.is_free(2.2, 1.5)
    assert not grid.is_free(0.75, 0.75)  # table
    assert not grid.is_free(3.0, 2.15)  # post
    assert grid.is_free(3.0, 2.35)
    assert grid.is_free(1.5, 2.5)


def test_shapes_on_cell_borders_occupy_exactly_their_cells(grid):
    # The 10 cm wall spans x in [1.95, 2.05]: exactly two columns, over the full height.
    assert grid.is_free(1.94, 1.5) and grid.is_free(2.06, 1.5)
    cols = np.flatnonzero(grid.occupied[30])
    _, c_wall = grid.world_to_cell(1.96, 0.0)
    assert set(cols.tolist()) == {c_wall, c_wall + 1}
    # The 0.5 m x 0.5 m table covers exactly 10 x 10 cells.
    table_cells = grid.occupied[:, :30]  # x < 1.5: only the table is there
    assert int(table_cells.sum()) == 100


def test_zero_thickness_wall_on_a_cell_border_blocks_both_sides():
    line = np.array([[1.0, 0.0, 1.0, 2.0, 0.0]])
    g = OccupancyGrid.from_geometry((0.0, 0.0, 2.0, 2.0), line, resolution_m=0.1)
    assert not g.is_free(0.95, 1.0) and not g.is_free(1.05, 1.0)
    assert g.is_free(0.85, 1.0) and g.is_free(1.15, 1.0)


def test_outside_bounds_is_occupied(grid):
    assert not grid.is_free(-0.01, 1.0)
    assert not grid.is_free(1.0, 3.01)
    np.testing.assert_array_equal(
        grid.free_at(np.array([[1.5, 2.5], [5.0, 1.0], [2.0, 1.0]])), [True, False, False]
    )


def test_thin_diagonal_wall_has_no_gaps():
    thin = np.array([[0.3, 0.3, 2.7, 2.1, 0.0]])
    g = OccupancyGrid.from_geometry((0.0, 0.0, 3.0, 3.0), thin, resolution_m=0.1)
    # Sample the wall densely: every point of it lies in an occupied cell.
    t = np.linspace(0.0, 1.0, 500)[:, None]
    pts = np.array([0.3, 0.3]) * (1 - t) + np.array([2.7, 2.1]) * t
    assert not np.any(g.free_at(pts))


def test_inflation_grows_obstacles_by_the_radius(grid):
    inflated = grid.inflated(0.3)
    assert grid.is_free(2.3, 1.5) and not inflated.is_free(2.3, 1.5)
    assert inflated.is_free(2.45, 1.5)
    assert grid.is_free(3.0, 2.4) and not inflated.is_free(3.0, 2.4)  # post grows too
    assert not inflated.is_free(0.2, 1.5)  # map boundary counts as an obstacle
    assert inflated.is_free(0.45, 2.5)
    assert np.all(inflated.occupied[grid.occupied])  # inflation never frees a cell


def test_distance_field(grid):
    dist = grid.distance_field_m()
    assert dist.shape == grid.shape
    assert np.all(dist[grid.occupied] == 0.0)
    row, col = grid.world_to_cell(1.525, 2.0)  # cell centre (1.525, 2.025)
    # Nearest occupied cells: the wall's cells start at x = 1.95 (centre 1.975).
    assert dist[row, col] == pytest.approx(0.45, abs=1e-9)
    with pytest.raises(ValueError):
        dist[0, 0] = 1.0  # cached and read-only


def test_bad_input_errors():
    with pytest.raises(ValueError, match=r"\(N, 5\)"):
        OccupancyGrid.from_geometry(BOUNDS, np.zeros((1, 4)))
    with pytest.raises(ValueError, match="bounds_m"):
        OccupancyGrid.from_geometry((1.0, 0.0, 0.0, 1.0), WALL)
    with pytest.raises(ValueError, match="bool"):
        OccupancyGrid(0.05, (0.0, 0.0), np.zeros((3, 3)))
    with pytest.raises(ValueError, match=r"polygons\[0\]"):
        OccupancyGrid.from_geometry(BOUNDS, WALL, [np.zeros((2, 2))])


def test_bounds_not_a_whole_number_of_cells():
    g = OccupancyGrid.from_geometry((0.0, 0.0, 1.02, 0.5), np.zeros((0, 5)), resolution_m=0.1)
    assert g.shape == (5, 11)
    assert g.is_free(0.95, 0.25)
    assert not g.is_free(1.01, 0.25)  # inside the bounds but in a cell mostly outside them
