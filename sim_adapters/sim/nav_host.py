"""The world as the base's navigation sees it (:class:`~sim_adapters.sim.base_control.NavHost`)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from sim_adapters.sim.nav.planner import PlanResult
from sim_adapters.sim.people import PERSON_RADIUS_M

if TYPE_CHECKING:
    from sim_adapters.sim.world import SimWorld


class WorldNavHost:
    """Planning and blockage checks for the simulated Nav2 stand-in."""

    def __init__(self, world: SimWorld) -> None:
        self._w = world

    @property
    def t_s(self) -> float:
        return self._w.t_s

    def robot_xyth(self) -> tuple[float, float, float]:
        """The pose the robot believes it has: Nav2 plans and steers on its localisation."""
        return self._w.believed_xyth()

    def closed_doors(self) -> list[str]:
        return self._w.house.closed_doors()

    def plan_robot(
        self,
        start_xy: tuple[float, float],
        goal_xy: tuple[float, float],
        tolerance_m: float,
        around_people: bool,
    ) -> PlanResult:
        people = None
        if around_people:
            people = np.array(
                [[p.x_m, p.y_m, PERSON_RADIUS_M] for p in self._w.crowd.present()],
                dtype=np.float64,
            ).reshape(-1, 3)
        return self._w.house.geometry.plan_robot(start_xy, goal_xy, tolerance_m, people)

    def person_blocking(self, points_xy: np.ndarray) -> str | None:
        w = self._w
        r = w.robot
        reach = PERSON_RADIUS_M + w.robot_radius_m + 0.05
        for p in w.crowd.near(r.x_m, r.y_m, reach + 1.5):
            d2 = (points_xy[:, 0] - p.x_m) ** 2 + (points_xy[:, 1] - p.y_m) ** 2
            if float(d2.min()) < reach * reach:
                return f"person {p.id}"
        return None

    def grid_blocked(self, points_xy: np.ndarray) -> bool:
        return self._w.house.geometry.robot_grid_blocked(points_xy)
