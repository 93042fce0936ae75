"""What a person's script may read and change in the world, and the runner contract."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Protocol

import numpy as np

from sim_adapters.sim.doors import DoorState
from sim_adapters.sim.people.person import (
    LyingPlace,
    Person,
)
from sim_adapters.sim.social_force import (
    Agent,
)


class PeopleHost(Protocol):
    """What scripts may read and change in the world."""

    @property
    def t_s(self) -> float: ...

    @property
    def earshot_m(self) -> float: ...

    def place_xyth(self, name: str) -> tuple[float, float, float]:
        """Pose of a named location [m, m, rad]."""
        ...

    def seat_xyth(self, seat_id: str) -> tuple[float, float, float]: ...

    def seat_ids(self) -> Sequence[str]: ...

    def taken_seats(self) -> set[str]:
        """Seats someone is sitting on."""
        ...

    def door(self, name: str) -> DoorState: ...

    def set_door(self, name: str, is_open: bool, by: str) -> None: ...

    def door_obstructed(self, name: str) -> bool:
        """Whether the robot or a person stands in the doorway (it cannot close)."""
        ...

    def plan_walk(
        self,
        start_xy: tuple[float, float],
        goal_xy: tuple[float, float],
        around_robot: bool,
        around_people: Sequence[tuple[float, float]] = (),
    ) -> np.ndarray | None:
        """A ``(P, 2)`` walkable path for a person [m], or None if there is none; optionally
        around the robot and around people standing at ``around_people``."""
        ...

    def robot_xyth(self) -> tuple[float, float, float]: ...

    def robot_speed(self) -> tuple[float, float]: ...

    def robot_blocks(self, x_m: float, y_m: float) -> bool:
        """Whether a person centred at (x, y) would touch the robot."""
        ...

    def person_say(self, person_id: str, text: str) -> float:
        """Start saying ``text`` now; returns when the sentence ends [s]."""
        ...

    def emit(self, kind: str, data: dict[str, Any]) -> None: ...

    def last_point_at(self) -> tuple[float, float, float] | None:
        """``(t_s, x_m, y_m)`` of the robot's last finished pointing gesture, if any."""
        ...

    def person(self, person_id: str) -> Person: ...

    def walk_agents(self, person_id: str, x_m: float, y_m: float) -> list[Agent]:
        """Others a walker at (x, y) must avoid within the social-force range: standing or
        walking people and the robot."""
        ...

    def wall_push(self, x_m: float, y_m: float) -> tuple[float, float, float]:
        """``(clearance_m, away_x, away_y)``: distance to the nearest wall, furniture or closed
        door [m] and the unit vector pointing away from it."""
        ...

    def walkable(self, x_m: float, y_m: float) -> bool:
        """Whether a person may stand centred at (x, y) (walls, furniture, closed doors)."""
        ...

    def lying_place(self, furniture: str, near_xy: tuple[float, float]) -> LyingPlace:
        """Where a person lies on a sofa or bed, and where they step up to it from."""
        ...


class StepRunner:
    """One script step in progress."""

    def update(self, p: Person, host: PeopleHost, dt_s: float) -> bool:
        raise NotImplementedError

    def doors_changed(self) -> None:
        """A door opened or closed: walking steps plan again."""
