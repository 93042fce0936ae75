"""The way out of an obstacle's inflation stays open (a seated person's feet that came near).

Seed 33 with every fault: guest 1 sat down beside the robot and the laser saw their feet
0.2 m from its centre; every path's first step was "blocked", for the sim's base and for the
robot's own driver alike, and the robot stood there for 250 s. Moving away from something
the robot is already too close to must not count as running into it.
"""

from __future__ import annotations

import numpy as np

from sim_adapters.sim.nav.costmap import OBSTACLE_RADIUS_M, LaserCostmap
from sim_adapters.sim.nav.occupancy import OccupancyGrid
from skills.driving import CLEARANCE_M, _blocks

INFLATION_M = 0.3
REACH_M = OBSTACLE_RADIUS_M + INFLATION_M


def costmap(obstacles_xy: list[tuple[float, float]]) -> LaserCostmap:
    free = OccupancyGrid(0.05, (0.0, 0.0), np.zeros((80, 80), dtype=bool))
    cm = LaserCostmap(free, INFLATION_M)
    cm.obstacles_xy = np.array(obstacles_xy, dtype=np.float64)
    return cm


def line(x0: float, x1: float, y: float = 2.0) -> np.ndarray:
    xs = np.linspace(x0, x1, 11)
    return np.column_stack([xs, np.full_like(xs, y)])


def test_the_sim_base_may_move_away_from_an_obstacle_it_is_already_too_close_to() -> None:
    cm = costmap([(2.2, 2.0)])  # 0.2 m east of the robot at (2.0, 2.0): inside the reach
    here = (2.0, 2.0)
    away, towards = line(1.95, 1.0), line(2.05, 2.4)
    assert cm.blocked(away) and cm.blocked(towards)  # without where the robot is: both
    assert not cm.blocked(away, here)
    assert cm.blocked(towards, here)
    # along it at the same distance, a little closer than noise: not blocked either
    assert not cm.blocked(np.array([[2.2 - 0.2 * np.cos(0.3), 2.0 + 0.2 * np.sin(0.3)]]), here)


def test_the_sim_base_still_stops_for_an_obstacle_ahead_it_is_clear_of() -> None:
    cm = costmap([(1.0, 2.0), (2.2, 2.0)])  # one too close behind, one ahead beyond reach
    here = (2.0, 2.0)
    assert 1.0 > REACH_M
    assert cm.blocked(line(1.95, 1.0), here)  # away from the near one, into the far one
    assert not cm.blocked(line(1.95, 1.7), here)


def test_the_driver_may_drive_away_from_a_scan_return_it_is_already_too_close_to() -> None:
    here = np.array([2.0, 2.0])
    feet = np.array([[2.0 + CLEARANCE_M - 0.05, 2.0]])
    assert not _blocks(here, line(1.95, 1.0), feet, CLEARANCE_M)
    assert _blocks(here, line(2.05, 2.5), feet, CLEARANCE_M)
    far = np.array([[1.0, 2.05]])  # an obstacle on the way out still blocks it
    assert _blocks(here, line(1.95, 1.0), np.vstack([feet, far]), CLEARANCE_M)
