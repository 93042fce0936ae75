"""Script steps that move a person: go to, doors, following the robot, pacing, leaving."""

from __future__ import annotations

import math

from sim_adapters.sim.people.host import PeopleHost, StepRunner
from sim_adapters.sim.people.person import (
    Person,
)
from sim_adapters.sim.people.walk import REPLAN_PERIOD_S, Walk
from sim_adapters.sim.scenario.steps import (
    FollowRobotStep,
    GoToStep,
    LeaveStep,
    PaceStep,
)

DOOR_REACH_M = 1.5
"""A person opens or closes a door only from within this distance of it [m]."""
DOOR_APPROACH_M = 0.7
"""Where a person stands to operate a door: this far from its centre, on their side [m]."""
FOLLOW_GAP_M = 1.0
"""How far behind the robot a following person keeps [m]."""
LEAVE_BEYOND_M = 1.0
"""A leaving person walks this far past the door before disappearing [m]."""


class GoToRunner(StepRunner):
    def __init__(self, step: GoToStep, host: PeopleHost) -> None:
        if isinstance(step.target, str):
            x, y, _ = host.place_xyth(step.target)
        else:
            x, y = step.target
        self.walk = Walk((x, y), step.speed_mps)

    def update(self, p: Person, host: PeopleHost, dt_s: float) -> bool:
        return self.walk.update(p, host, dt_s)

    def doors_changed(self) -> None:
        self.walk.replan()


class DoorRunner(StepRunner):
    """Walk within reach of a door (if needed), then open or close it."""

    def __init__(self, door: str, is_open: bool, walk_speed_mps: float = 1.0) -> None:
        self.door = door
        self.is_open = is_open
        self.speed = walk_speed_mps
        self.walk: Walk | None = None

    def update(self, p: Person, host: PeopleHost, dt_s: float) -> bool:
        door = host.door(self.door)
        if door.distance_m(p.x_m, p.y_m) > DOOR_REACH_M:
            if self.walk is None:
                side = door.side_of(p.x_m, p.y_m) or 1.0
                self.walk = Walk(door.approach_point(side, DOOR_APPROACH_M), self.speed, 0.1)
            self.walk.update(p, host, dt_s)
            return False
        p.speed_mps = 0.0
        if door.is_open == self.is_open:
            return True
        if not self.is_open and host.door_obstructed(self.door):
            return False
        cx, cy = door.centre
        p.face(cx, cy, 1.0)
        host.set_door(self.door, self.is_open, p.id)
        return True

    def doors_changed(self) -> None:
        if self.walk is not None:
            self.walk.replan()


class FollowRobotRunner(StepRunner):
    def __init__(self, step: FollowRobotStep, host: PeopleHost) -> None:
        self.until = None if step.until is None else host.place_xyth(step.until)[:2]
        self.walk: Walk | None = None
        self.next_plan_s = -math.inf

    def update(self, p: Person, host: PeopleHost, dt_s: float) -> bool:
        rx, ry, _ = host.robot_xyth()
        if self.until is not None and math.hypot(rx - self.until[0], ry - self.until[1]) <= 0.5:
            p.speed_mps = 0.0
            return True
        gap = math.hypot(rx - p.x_m, ry - p.y_m)
        if gap <= FOLLOW_GAP_M:
            p.speed_mps = 0.0
            p.face(rx, ry, dt_s)
            self.walk = None
            return False
        if self.walk is None or host.t_s >= self.next_plan_s:
            self.walk = Walk((rx, ry), 1.0, FOLLOW_GAP_M)
            self.next_plan_s = host.t_s + REPLAN_PERIOD_S
        self.walk.update(p, host, dt_s)
        return False

    def doors_changed(self) -> None:
        self.walk = None


class PaceRunner(StepRunner):
    def __init__(self, step: PaceStep, p: Person, host: PeopleHost) -> None:
        self.step = step
        self.t0 = host.t_s
        self.cx, self.cy = p.x_m, p.y_m
        self.ax, self.ay = -math.sin(p.theta_rad), math.cos(p.theta_rad)

    def update(self, p: Person, host: PeopleHost, dt_s: float) -> bool:
        t = host.t_s - self.t0
        if t >= self.step.duration_s - 1e-9:
            p.speed_mps = 0.0
            return True
        p.stand_up()
        off = self.step.amplitude_m * math.sin(2.0 * math.pi * t / self.step.period_s)
        x, y = self.cx + off * self.ax, self.cy + off * self.ay
        if host.robot_blocks(x, y):
            p.speed_mps = 0.0
            return False
        p.speed_mps = math.hypot(x - p.x_m, y - p.y_m) / dt_s
        p.x_m, p.y_m = x, y
        return False


class LeaveRunner(StepRunner):
    """Walk to the door (opening it if closed), through it, and disappear."""

    def __init__(self, step: LeaveStep, p: Person, host: PeopleHost) -> None:
        self.door = step.via
        door = host.door(step.via)
        self.side = door.side_of(p.x_m, p.y_m) or 1.0
        self.opener: DoorRunner | None = None
        self.walk: Walk | None = None

    def update(self, p: Person, host: PeopleHost, dt_s: float) -> bool:
        door = host.door(self.door)
        if not door.is_open:
            if self.opener is None:
                self.opener = DoorRunner(self.door, True)
            self.opener.update(p, host, dt_s)
            return False
        if self.walk is None:
            self.walk = Walk(door.approach_point(-self.side, LEAVE_BEYOND_M), 1.0, 0.1)
        if not self.walk.update(p, host, dt_s):
            return False
        p.present, p.seat, p.speed_mps = False, None, 0.0
        host.emit("person_left", {"person": p.id, "via": self.door})
        return True

    def doors_changed(self) -> None:
        if self.walk is not None:
            self.walk.replan()
        if self.opener is not None:
            self.opener.doors_changed()
