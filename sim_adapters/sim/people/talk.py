"""Script steps that wait, signal, gesture, speak or watch the robot (people stay put)."""

from __future__ import annotations

import math
from collections.abc import Sequence

from sim_adapters.sim.body import ArmPose
from sim_adapters.sim.people.host import PeopleHost, StepRunner
from sim_adapters.sim.people.person import (
    STILL_ANGULAR_RADPS,
    STILL_LINEAR_MPS,
    Person,
)
from sim_adapters.sim.scenario.steps import (
    ArriveStep,
    GestureStep,
    KnockStep,
    RingBellStep,
    SayStep,
    WaitForRobotStep,
    WaitForRobotToSayStep,
    WaitStep,
    WaitUntilStep,
)
from skills.matching import contains_phrase


class WaitRunner(StepRunner):
    def __init__(self, step: WaitStep, host: PeopleHost) -> None:
        self.until_s = host.t_s + step.duration_s

    def update(self, p: Person, host: PeopleHost, dt_s: float) -> bool:
        return host.t_s >= self.until_s - 1e-9


class WaitUntilRunner(StepRunner):
    def __init__(self, step: WaitUntilStep, host: PeopleHost) -> None:
        self.until_s = step.t_s

    def update(self, p: Person, host: PeopleHost, dt_s: float) -> bool:
        return host.t_s >= self.until_s - 1e-9


class ArriveRunner(StepRunner):
    def __init__(self, step: ArriveStep, host: PeopleHost) -> None:
        self.step = step

    def update(self, p: Person, host: PeopleHost, dt_s: float) -> bool:
        if self.step.t_s is not None and host.t_s < self.step.t_s - 1e-9:
            return False
        x, y, th = host.place_xyth(self.step.at)
        if host.robot_blocks(x, y):
            return False
        p.x_m, p.y_m, p.theta_rad, p.present, p.seat = x, y, th, True, None
        host.emit("person_arrived", {"person": p.id, "at": self.step.at})
        return True


class RingBellRunner(StepRunner):
    def __init__(self, step: RingBellStep, host: PeopleHost) -> None:
        pass

    def update(self, p: Person, host: PeopleHost, dt_s: float) -> bool:
        host.emit("doorbell", {"person": p.id})
        return True


class KnockRunner(StepRunner):
    def __init__(self, step: KnockStep, host: PeopleHost, doors: Sequence[str]) -> None:
        self.doors = doors

    def update(self, p: Person, host: PeopleHost, dt_s: float) -> bool:
        door = min(self.doors, key=lambda d: host.door(d).distance_m(p.x_m, p.y_m), default=None)
        host.emit("knock", {"person": p.id, "door": door})
        return True


class WaitForRobotRunner(StepRunner):
    def __init__(self, step: WaitForRobotStep, host: PeopleHost) -> None:
        self.step = step
        self.still_since: float | None = None
        self.turn_since: float | None = None

    def update(self, p: Person, host: PeopleHost, dt_s: float) -> bool:
        rx, ry, _ = host.robot_xyth()
        if p.present:
            p.face(rx, ry, dt_s)
        if self.step.near == "me":
            cx, cy = p.x_m, p.y_m
        else:
            cx, cy, _ = host.place_xyth(self.step.near)
        v, w = host.robot_speed()
        d = math.hypot(rx - cx, ry - cy)
        near = d <= self.step.within_m
        still = abs(v) <= STILL_LINEAR_MPS and abs(w) <= STILL_ANGULAR_RADPS
        if near and still and self.step.near == "me" and _robot_busy_with_another(p, host, d):
            if self.turn_since is None:
                self.turn_since = host.t_s
            if host.t_s - self.turn_since < TURN_WAIT_S:
                near = False  # the robot attends to someone standing nearer: wait your turn
        if not (near and still):
            self.still_since = None
            return False
        if self.still_since is None:
            self.still_since = host.t_s
        return host.t_s - self.still_since >= self.step.still_for_s - 1e-9


TURN_WAIT_S = 60.0
"""A person waiting their turn (the robot attends to someone nearer) gives up waiting after
this long and counts the robot as theirs [s]."""


def _robot_busy_with_another(p: Person, host: PeopleHost, distance_m: float) -> bool:
    """Whether another standing person is nearer the robot than ``p`` (``distance_m`` away)."""
    rx, ry, _ = host.robot_xyth()
    for a in host.walk_agents(p.id, rx, ry):
        d = math.hypot(a.x_m - rx, a.y_m - ry)
        if 0.05 < d < distance_m:  # (the robot itself, when listed, is at distance 0)
            return True
    return False


class WaitForRobotToSayRunner(StepRunner):
    def __init__(self, step: WaitForRobotToSayStep, p: Person, host: PeopleHost) -> None:
        self.step = step
        self.seen = len(p.heard)

    def update(self, p: Person, host: PeopleHost, dt_s: float) -> bool:
        if p.present:
            rx, ry, _ = host.robot_xyth()
            p.face(rx, ry, dt_s)
        reach = self.step.within_m if self.step.within_m is not None else host.earshot_m
        heard = p.heard
        while self.seen < len(heard):
            s = heard[self.seen]
            self.seen += 1
            if s.distance_m <= reach and any(contains_phrase(s.text, w) for w in self.step.any_of):
                return True
        return False


class SayRunner(StepRunner):
    def __init__(self, step: SayStep, host: PeopleHost) -> None:
        self.step = step
        self.said = 0
        self.next_s = host.t_s
        self.last_end_s = -math.inf

    def update(self, p: Person, host: PeopleHost, dt_s: float) -> bool:
        if p.present:
            rx, ry, _ = host.robot_xyth()
            p.face(rx, ry, dt_s)
        t = host.t_s
        if self.said < self.step.max_times and t >= self.next_s - 1e-9:
            self.last_end_s = host.person_say(p.id, self.step.text)
            self.said += 1
            if self.step.repeat_every_s is not None:
                self.next_s += self.step.repeat_every_s
        return self.said >= self.step.max_times and t >= self.last_end_s - 1e-9


class GestureRunner(StepRunner):
    """Set the arm pose (for a while) and finish at once."""

    def __init__(self, step: GestureStep, host: PeopleHost) -> None:
        self.step = step

    def update(self, p: Person, host: PeopleHost, dt_s: float) -> bool:
        p.arm = ArmPose(self.step.arm)
        d = self.step.duration_s
        p.arm_until_s = math.inf if d is None else host.t_s + d
        return True
