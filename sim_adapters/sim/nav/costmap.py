"""The Nav2 stand-in's costmap: the prior map plus the obstacles its own laser sees.

Like Nav2's static and obstacle layers: the static layer is the arena's walls and furniture
with every doorway free (a map knows no door states); the obstacle layer holds the latest
scan's returns within :data:`OBSTACLE_RANGE_M` that the map does not explain (farther than
:data:`MAP_EXPLAINS_M` from a static cell), placed with the scan's ``sensor_pose``, i.e.
where the robot believes its scanner is. Obstacles are grown by :data:`OBSTACLE_RADIUS_M`
(Nav2's inflation: a return is the surface of something, a leg is not a whole person) and
then, like the map, by the robot's radius plus margin. Nothing here reads people, doors or
any other ground truth.
"""

from __future__ import annotations

import numpy as np

from executive.port import LaserScan
from sim_adapters.sim.nav.occupancy import OccupancyGrid
from sim_adapters.sim.nav.planner import PlanResult, obstacle_cost_field, plan_path

OBSTACLE_RANGE_M = 2.5
"""Returns farther than this do not mark obstacles [m] (Nav2's ``obstacle_max_range``)."""
MAP_EXPLAINS_M = 0.15
"""A return this close to the map's walls or furniture is the map itself [m] (it allows for
the localisation error and the range noise)."""
OBSTACLE_RADIUS_M = 0.15
"""Each obstacle return is grown by this before the robot's own inflation [m]: with it the
robot keeps its body about as far from a person's legs as from the circle they occupy."""


ESCAPE_M2 = 0.02**2
"""A point ahead counts as closer to an obstacle the robot is already too close to only by
more than this (squared, [m^2]): noise in the scan does not shut the way out."""


class LaserCostmap:
    """Static map plus laser obstacles, for planning and for checking the path ahead."""

    def __init__(self, static: OccupancyGrid, inflation_m: float) -> None:
        self.static = static
        self.inflation_m = inflation_m
        self.grid = static.inflated(inflation_m)
        self.cost = obstacle_cost_field(self.grid)
        self._map_distance_m = static.distance_field_m()
        self._scan: LaserScan | None = None
        self.obstacles_xy = np.zeros((0, 2))
        """The latest scan's obstacle returns in the map frame [m], ``(M, 2)``."""

    def update(self, scan: LaserScan | None) -> None:
        """Take a new scan into the obstacle layer (a scan already seen costs nothing)."""
        if scan is None or scan is self._scan:
            return
        self._scan = scan
        r = np.asarray(scan.ranges_m, dtype=np.float64)
        ok = (
            np.isfinite(r)
            & (r >= scan.range_min_m)
            & (r <= min(scan.range_max_m, OBSTACLE_RANGE_M))
        )
        if not np.any(ok):
            self.obstacles_xy = np.zeros((0, 2))
            return
        a = scan.angles_rad()[ok]
        local = np.column_stack(
            [r[ok] * np.cos(a), r[ok] * np.sin(a), np.zeros(a.size), np.ones(a.size)]
        )
        pts = (scan.sensor_pose.matrix() @ local.T).T[:, :2]
        row, col = self.static.world_to_cell(pts[:, 0], pts[:, 1])
        inside = self.static.in_bounds(row, col)
        near_map = np.ones(pts.shape[0], dtype=bool)
        near_map[inside] = self._map_distance_m[row[inside], col[inside]] <= MAP_EXPLAINS_M
        self.obstacles_xy = pts[~near_map]

    def blocked(self, points_xy: np.ndarray, from_xy: tuple[float, float] | None = None) -> bool:
        """Whether the robot centred at any of the points would be inside an obstacle's
        inflation (the map's own obstacles are not checked: the plan already avoids them).

        With ``from_xy`` (where the robot is), an obstacle the robot is already that close
        to blocks only points closer to it than the robot is: the way out of an inflation
        (a seated person's feet that came near) stays open."""
        obs = self.obstacles_xy
        if obs.shape[0] == 0 or points_xy.shape[0] == 0:
            return False
        reach = OBSTACLE_RADIUS_M + self.inflation_m
        lo, hi = points_xy.min(axis=0) - reach, points_xy.max(axis=0) + reach
        near = obs[np.all((obs >= lo) & (obs <= hi), axis=1)]
        if near.shape[0] == 0:
            return False
        d2 = ((points_xy[:, None, :] - near[None, :, :]) ** 2).sum(axis=2)
        hit = d2 < reach * reach
        if from_xy is not None:
            here2 = ((near - np.asarray(from_xy, dtype=np.float64)) ** 2).sum(axis=1)
            hit &= (here2[None, :] >= reach * reach) | (d2 < here2[None, :] - ESCAPE_M2)
        return bool(hit.any())

    def map_blocked(self, points_xy: np.ndarray) -> bool:
        """Whether any point lies in the inflated static map."""
        return not bool(np.all(self.grid.free_at(points_xy)))

    def plan(
        self,
        start_xy: tuple[float, float],
        goal_xy: tuple[float, float],
        tolerance_m: float,
        with_obstacles: bool,
    ) -> PlanResult:
        """A path for the robot centre on the map, and around the laser's obstacles if asked."""
        if not with_obstacles or self.obstacles_xy.shape[0] == 0:
            return plan_path(self.grid, start_xy, goal_xy, cost_field=self.cost,
                             goal_tolerance_m=tolerance_m)  # fmt: skip
        s = self.static
        row, col = s.world_to_cell(self.obstacles_xy[:, 0], self.obstacles_xy[:, 1])
        ok = s.in_bounds(row, col)
        marks = np.zeros_like(s.occupied)
        marks[row[ok], col[ok]] = True
        grown = OccupancyGrid(s.resolution_m, s.origin_xy_m, marks).inflated(
            OBSTACLE_RADIUS_M + self.inflation_m
        )
        grid = OccupancyGrid(s.resolution_m, s.origin_xy_m, self.grid.occupied | grown.occupied)
        return plan_path(grid, start_xy, goal_xy, cost_field=obstacle_cost_field(grid),
                         goal_tolerance_m=tolerance_m)  # fmt: skip
