"""The trial's scripted people as a group: who is present, who is near a point, their bodies.

:meth:`Crowd.near` is the one "is a person near" test of the simulator: every part that looks
for people around a point (collisions, blocked paths, walkers' neighbours, the door sensor)
starts from it and refines the square it returns as it needs.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from sim_adapters.sim.body import Body, BodyParams, BodyState, body_params
from sim_adapters.sim.gait import advance as advance_gait
from sim_adapters.sim.gait import sway_m, sway_phases
from sim_adapters.sim.people import PERSON_RADIUS_M, Person, new_person
from sim_adapters.sim.scenario.schema import PersonSpec


class Crowd:
    """Every scripted person of a trial (present or not), in scenario order."""

    def __init__(self, specs: Sequence[PersonSpec], body_rng: np.random.Generator) -> None:
        self.people = [new_person(p) for p in specs]
        self._by_id = {p.id: p for p in self.people}
        self._body_params: dict[str, BodyParams] = {p.id: body_params(p.spec) for p in self.people}
        self._sway_phases = {p.id: sway_phases(body_rng) for p in self.people}

    def person(self, person_id: str) -> Person:
        return self._by_id[person_id]

    def get(self, person_id: str) -> Person | None:
        return self._by_id.get(person_id)

    def present(self) -> list[Person]:
        return [p for p in self.people if p.present]

    def near(self, x_m: float, y_m: float, reach_m: float) -> list[Person]:
        """Present people whose centre is within ``reach_m`` of (x, y) along both axes (a
        square: cheap, and a superset of the disc of that radius)."""
        return [
            p
            for p in self.people
            if p.present and abs(p.x_m - x_m) <= reach_m and abs(p.y_m - y_m) <= reach_m
        ]

    def taken_seats(self) -> set[str]:
        """Seats someone is sitting on."""
        return {p.seat for p in self.people if p.present and p.seat is not None}

    def advance_gaits(self, dt_s: float) -> None:
        for p in self.people:
            if p.present:
                pr = self._body_params[p.id]
                advance_gait(p.gait, p.x_m, p.y_m, p.theta_rad, dt_s, pr.height_m, pr.aid)

    def bodies(self, t_s: float) -> list[Body]:
        """The present people's bodies at ``t_s`` (ground truth for the sensors)."""
        out = []
        for p in self.people:
            if not p.present:
                continue
            pr = self._body_params[p.id]
            posture = p.posture
            g = p.gait
            state = BodyState(
                p.x_m, p.y_m, p.theta_rad, posture, p.arm_at(t_s), g.phase_rad, g.stride_m,
                sway_m(t_s, self._sway_phases[p.id], posture, g.stride_m, pr.height_m), t_s,
                g.dir_rad, p.support_m,
            )  # fmt: skip
            out.append(Body(p.id, pr, state))
        return out


def footprints(people: Sequence[Person]) -> tuple[np.ndarray, np.ndarray]:
    """The people's footprint circles: centres ``(N, 2)`` [m] and radii ``(N,)`` [m]."""
    xy = np.array([[p.x_m, p.y_m] for p in people], dtype=np.float64).reshape(-1, 2)
    return xy, np.full(len(people), PERSON_RADIUS_M)
