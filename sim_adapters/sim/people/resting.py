"""Script steps on seats and beds: sit (where pointed), swap seats, lie down, stand up."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

from sim_adapters.sim.people.host import PeopleHost, StepRunner
from sim_adapters.sim.people.person import (
    Person,
    ScriptError,
)
from sim_adapters.sim.people.walk import Walk
from sim_adapters.sim.scenario.steps import (
    LieDownStep,
    SitStep,
    StandUpStep,
    SwapSeatsStep,
)

SEAT_APPROACH_M = 0.5
"""A person walks to this far in front of a seat before sitting down [m]."""
POINT_MEMORY_S = 5.0
"""A ``sit`` without a seat accepts a robot pointing gesture made up to this long before it."""
TAKEN_WAIT_S = 15.0
"""Pointed at a seat someone sits on, a person waits this long for the robot to point at
another one before taking the free seat nearest to where it pointed [s]."""
LIE_BESIDE_M = 0.45
"""A person about to lie down stands this far beyond the furniture's long side [m]."""


class SitRunner(StepRunner):
    def __init__(self, step: SitStep, host: PeopleHost) -> None:
        self.seat = step.seat
        self.started_s = host.t_s
        self.walk: Walk | None = None

    def _choose_seat(self, p: Person, host: PeopleHost) -> str | None:
        """The seat nearest to where the robot pointed. If someone sits on it, wait up to
        :data:`TAKEN_WAIT_S` for the robot to point again, then take the free seat nearest
        to where it pointed (any seat if all are taken)."""
        pointed = host.last_point_at()
        if pointed is None or pointed[0] < self.started_s - POINT_MEMORY_S:
            return None
        t_point, px, py = pointed
        ids = list(host.seat_ids())
        if not ids:
            raise ScriptError(f"person {p.id!r}: 'sit' but the arena has no seats")
        taken = host.taken_seats()

        def distance(seat: str) -> float:
            x, y, _ = host.seat_xyth(seat)
            return math.hypot(x - px, y - py)

        nearest = min(ids, key=distance)
        if nearest in taken and host.t_s - t_point < TAKEN_WAIT_S:
            return None  # that one is taken: wait for the robot to show another
        free = [s for s in ids if s not in taken] or ids
        return min(free, key=distance)

    def update(self, p: Person, host: PeopleHost, dt_s: float) -> bool:
        if self.seat is None:
            self.seat = self._choose_seat(p, host)
            if self.seat is None:
                return False
        if p.seat == self.seat:
            return True
        return sit_down(p, host, self.seat, self, dt_s)

    def doors_changed(self) -> None:
        if self.walk is not None:
            self.walk.replan()


class HasWalk(Protocol):
    walk: Walk | None


def sit_down(p: Person, host: PeopleHost, seat: str, holder: HasWalk, dt_s: float) -> bool:
    """Walk in front of ``seat`` (the walk kept in ``holder``) and sit; True once seated."""
    sx, sy, facing = host.seat_xyth(seat)
    if holder.walk is None:
        front = (sx + SEAT_APPROACH_M * math.cos(facing), sy + SEAT_APPROACH_M * math.sin(facing))
        holder.walk = Walk(front, 1.0, 0.1)
    if not holder.walk.update(p, host, dt_s):
        return False
    p.stand_xy = (p.x_m, p.y_m)
    p.x_m, p.y_m, p.theta_rad, p.seat, p.speed_mps = sx, sy, facing, seat, 0.0
    p.vx_mps = p.vy_mps = 0.0
    return True


class LieDownRunner(StepRunner):
    """Walk beside a sofa or bed and lie on it, or lie on the floor here."""

    def __init__(self, step: LieDownStep, p: Person, host: PeopleHost) -> None:
        self.place = None if step.on is None else host.lying_place(step.on, (p.x_m, p.y_m))
        self.walk: Walk | None = None

    def update(self, p: Person, host: PeopleHost, dt_s: float) -> bool:
        p.speed_mps = 0.0
        if self.place is None:
            stand = (p.x_m, p.y_m)
            p.stand_up()
            p.lying, p.stand_xy = True, stand
            return True
        if self.walk is None:
            self.walk = Walk(self.place.beside_xy, 1.0, 0.1)
        if not self.walk.update(p, host, dt_s):
            return False
        pl = self.place
        stand = (p.x_m, p.y_m)
        p.stand_up()
        p.x_m, p.y_m, p.theta_rad = pl.x_m, pl.y_m, pl.theta_rad
        p.lying, p.support_m, p.stand_xy = True, pl.surface_m, stand
        p.vx_mps = p.vy_mps = 0.0
        return True

    def doors_changed(self) -> None:
        if self.walk is not None:
            self.walk.replan()


class StandUpRunner(StepRunner):
    def __init__(self, step: StandUpStep, host: PeopleHost) -> None:
        pass

    def update(self, p: Person, host: PeopleHost, dt_s: float) -> bool:
        if p.on_floor:
            return True
        back = p.stand_xy
        was_lying, head = p.lying, p.theta_rad
        p.stand_up()
        if back is not None:
            if was_lying:  # face away from the bed or sofa
                p.theta_rad = math.atan2(back[1] - p.y_m, back[0] - p.x_m)
            p.x_m, p.y_m = back
        elif was_lying:
            p.theta_rad = head
        p.speed_mps = p.vx_mps = p.vy_mps = 0.0
        return True


class SwapSeatsRunner(StepRunner):
    """Both people stand up and walk to each other's seat; the other's script waits."""

    def __init__(self, step: SwapSeatsStep, host: PeopleHost) -> None:
        self.other = step.with_
        self.targets: tuple[str, str] | None = None
        self.mine = SeatWalk()
        self.theirs = SeatWalk()

    def update(self, p: Person, host: PeopleHost, dt_s: float) -> bool:
        q = host.person(self.other)
        if self.targets is None:
            if p.seat is None or q.seat is None or q.held:
                return False  # wait until both are seated
            self.targets = (q.seat, p.seat)
            q.held = True
            p.stand_up()
            q.stand_up()
        mine = p.seat == self.targets[0] or sit_down(p, host, self.targets[0], self.mine, dt_s)
        theirs = q.seat == self.targets[1] or sit_down(q, host, self.targets[1], self.theirs, dt_s)
        if mine and theirs:
            q.held = False
            return True
        return False

    def doors_changed(self) -> None:
        for w in (self.mine, self.theirs):
            if w.walk is not None:
                w.walk.replan()


@dataclass(slots=True)
class SeatWalk:
    walk: Walk | None = None
