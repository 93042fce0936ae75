"""The world as the base's navigation sees it (:class:`~sim_adapters.sim.base_control.NavHost`).

Like Nav2 on a robot: it steers and plans from the pose the robot believes it has, on the
prior map (walls and furniture, every doorway free) plus what the robot's own laser sees
(:mod:`.nav.costmap`). It reads no person, door state or other ground truth, and it reads
the laser only while a goal is active (like a subscriber, it keeps a lazy laser capturing).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from executive.port import LaserScan
from sim_adapters.sim.localisation import ToldReading
from sim_adapters.sim.nav.costmap import LaserCostmap
from sim_adapters.sim.nav.planner import PlanResult

if TYPE_CHECKING:
    from sim_adapters.sim.world import SimWorld


class WorldNavHost:
    """Planning and blockage checks for the simulated Nav2 stand-in."""

    def __init__(self, world: SimWorld) -> None:
        self._w = world
        g = world.house.geometry
        self.costmap = LaserCostmap(g.static_grid, g.robot_inflation_m)
        self._laser: ToldReading[LaserScan] = ToldReading(world, world.laser, "sensor_pose")

    @property
    def t_s(self) -> float:
        return self._w.t_s

    def robot_xyth(self) -> tuple[float, float, float]:
        """The pose the robot believes it has: Nav2 plans and steers on its localisation."""
        return self._w.believed_xyth()

    def _see(self) -> LaserCostmap:
        self.costmap.update(self._laser.latest())
        return self.costmap

    def plan_robot(
        self,
        start_xy: tuple[float, float],
        goal_xy: tuple[float, float],
        tolerance_m: float,
        around_obstacles: bool,
    ) -> PlanResult:
        return self._see().plan(start_xy, goal_xy, tolerance_m, around_obstacles)

    def obstacle_blocking(
        self, points_xy: np.ndarray, from_xy: tuple[float, float] | None = None
    ) -> bool:
        return self._see().blocked(points_xy, from_xy)

    def map_blocked(self, points_xy: np.ndarray) -> bool:
        return self.costmap.map_blocked(points_xy)
