"""The world as the people's scripts see it (:class:`~sim_adapters.sim.people.PeopleHost`)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from sim_adapters.sim.doors import DoorState
from sim_adapters.sim.people import PERSON_RADIUS_M, SOCIAL, STILL_LINEAR_MPS, LyingPlace, Person
from sim_adapters.sim.social_force import Agent

if TYPE_CHECKING:
    from sim_adapters.sim.world import SimWorld


class WorldPeopleHost:
    """What scripts may read and change in a :class:`SimWorld` (ground truth: people are
    scripted, they see everything)."""

    def __init__(self, world: SimWorld) -> None:
        self._w = world
        self._house = world.house

    @property
    def t_s(self) -> float:
        return self._w.t_s

    @property
    def earshot_m(self) -> float:
        return self._w.speech.earshot_m

    def place_xyth(self, name: str) -> tuple[float, float, float]:
        return self._house.place_xyth(name)

    def seat_xyth(self, seat_id: str) -> tuple[float, float, float]:
        return self._house.seat_xyth(seat_id)

    def seat_ids(self) -> Sequence[str]:
        return self._house.seat_ids()

    def taken_seats(self) -> set[str]:
        return self._w.crowd.taken_seats()

    def door(self, name: str) -> DoorState:
        return self._house.door(name)

    def set_door(self, name: str, is_open: bool, by: str) -> None:
        self._w.set_door(name, is_open, by)

    def door_obstructed(self, name: str) -> bool:
        """Whether the robot or a person stands in the doorway (it cannot close)."""
        w = self._w
        door = self._house.doors[name]
        r = w.robot
        if door.distance_m(r.x_m, r.y_m) < w.robot_radius_m:
            return True
        return any(
            p.present and door.distance_m(p.x_m, p.y_m) < PERSON_RADIUS_M for p in w.crowd.people
        )

    def plan_walk(
        self,
        start_xy: tuple[float, float],
        goal_xy: tuple[float, float],
        around_robot: bool,
        around_people: Sequence[tuple[float, float]] = (),
    ) -> np.ndarray | None:
        rows = [[x, y, PERSON_RADIUS_M + 0.05] for x, y in around_people]
        if around_robot:
            r = self._w.robot
            rows.append([r.x_m, r.y_m, self._w.robot_radius_m + 0.05])
        obstacles = np.array(rows, dtype=np.float64) if rows else None
        return self._house.geometry.plan_person(start_xy, goal_xy, obstacles=obstacles)

    def robot_xyth(self) -> tuple[float, float, float]:
        return self._w.robot_xyth()

    def robot_speed(self) -> tuple[float, float]:
        return self._w.robot_speed()

    def robot_blocks(self, x_m: float, y_m: float) -> bool:
        """Whether a person centred at (x, y) would touch the robot."""
        r = self._w.robot
        reach = PERSON_RADIUS_M + self._w.robot_radius_m + 0.02
        dx, dy = x_m - r.x_m, y_m - r.y_m
        return dx * dx + dy * dy < reach * reach

    def person_say(self, person_id: str, text: str) -> float:
        return self._w.speech.person_say(person_id, text)

    def emit(self, kind: str, data: dict[str, Any]) -> None:
        self._w.emit(kind, data)

    def last_point_at(self) -> tuple[float, float, float] | None:
        return self._w.gestures.last_point_at()

    def person(self, person_id: str) -> Person:
        return self._w.crowd.person(person_id)

    def walk_agents(self, person_id: str, x_m: float, y_m: float) -> list[Agent]:
        """Standing or walking people and the moving robot within the social-force range."""
        reach = SOCIAL.range_m
        out = [
            Agent(q.x_m, q.y_m, q.vx_mps, q.vy_mps, PERSON_RADIUS_M)
            for q in self._w.crowd.near(x_m, y_m, reach)
            if q.on_floor and q.id != person_id
        ]
        r = self._w.robot
        moving = abs(r.v_mps) > STILL_LINEAR_MPS
        if moving and abs(r.x_m - x_m) <= reach and abs(r.y_m - y_m) <= reach:
            c, s = math.cos(r.theta_rad), math.sin(r.theta_rad)
            out.append(
                Agent(r.x_m, r.y_m, r.v_mps * c, r.v_mps * s, self._w.robot_radius_m, person=False)
            )
        return out

    def wall_push(self, x_m: float, y_m: float) -> tuple[float, float, float]:
        return self._house.wall_push(x_m, y_m)

    def walkable(self, x_m: float, y_m: float) -> bool:
        return self._house.walkable(x_m, y_m)

    def lying_place(self, furniture: str, near_xy: tuple[float, float]) -> LyingPlace:
        return self._house.lying_place(furniture, near_xy)
