"""A person who shows the robot the way (``lead_robot``): asked, they stand up and walk to a
place, glancing back and waiting while the robot falls behind."""

from __future__ import annotations

import math

from sim_adapters.sim.people.host import PeopleHost, StepRunner
from sim_adapters.sim.people.person import Person
from sim_adapters.sim.people.resting import StandUpRunner
from sim_adapters.sim.people.walk import Walk
from sim_adapters.sim.scenario.steps import LeadRobotStep, StandUpStep
from skills.matching import contains_phrase

ARRIVED_M = 0.1
"""The leader has arrived within this distance of the place [m]."""


class LeadRobotRunner(StepRunner):
    """Wait (changing nothing) until asked, then stand up and walk to the place; while the
    robot is more than ``wait_beyond_m`` away stand still facing it until it is within
    ``resume_within_m``."""

    def __init__(self, step: LeadRobotStep, p: Person, host: PeopleHost) -> None:
        self.step = step
        self.seen = len(p.heard)
        self.asked = step.when_asked is None
        if isinstance(step.to, str):
            x, y, _ = host.place_xyth(step.to)
        else:
            x, y = step.to
        self.goal = (x, y)
        self.walk: Walk | None = None
        self.waiting = False

    def _heard_request(self, p: Person, host: PeopleHost) -> bool:
        phrases = self.step.when_asked or ()
        reach = self.step.within_m if self.step.within_m is not None else host.earshot_m
        heard = p.heard
        while self.seen < len(heard):
            s = heard[self.seen]
            self.seen += 1
            if s.distance_m <= reach and any(contains_phrase(s.text, w) for w in phrases):
                return True
        return False

    def update(self, p: Person, host: PeopleHost, dt_s: float) -> bool:
        if not self.asked:
            self.asked = self._heard_request(p, host)
            if not self.asked:
                return False
        if self.walk is None:
            StandUpRunner(StandUpStep(do="stand_up"), host).update(p, host, dt_s)
            self.walk = Walk(self.goal, self.step.speed_mps, ARRIVED_M)
        rx, ry, _ = host.robot_xyth()
        gap_m = math.hypot(rx - p.x_m, ry - p.y_m)
        if self.waiting and gap_m <= self.step.resume_within_m:
            self.waiting = False
        elif not self.waiting and gap_m > self.step.wait_beyond_m:
            self.waiting = True
        if self.waiting:
            p.speed_mps = p.vx_mps = p.vy_mps = 0.0
            p.face(rx, ry, dt_s)
            return False
        if self.walk.update(p, host, dt_s):
            p.speed_mps = p.vx_mps = p.vy_mps = 0.0
            return True
        return False

    def doors_changed(self) -> None:
        if self.walk is not None:
            self.walk.replan()
