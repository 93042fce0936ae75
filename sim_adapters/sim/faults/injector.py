"""Faults that act during the trial: one :class:`FaultInjector` per faulty world.

It runs after every physics step (``SimWorld.step_hooks``) and acts only on the world, never
on the robot side, and its messages name no fault:

- ``silent_guest``: the guest lets the robot's first questions go unanswered;
- ``guest_walks_away``: right after answering the name question the guest walks away (beyond
  earshot), stays away a while and comes back to where they stood;
- ``blocked_doorway``: when the robot nears a doorway for the planned time, a blocker closes it
  for a while (people and the laser see it; the robot's prior map does not);
- ``nav_failures``: some navigation goals are aborted by the base's controller soon after they
  are sent (never more than a few in a row);
- ``swapped_seats``: after the planned time, once every guest who came is seated, the first
  guest swaps seats with the host;
- ``seat_taken``: when the robot points at a free seat for the planned guest, a visitor sits on
  it at once (a simplification: the visitor appears seated);
- ``camera_dropout``, ``laser_bursts``: sensor wrappers (:mod:`.sensors`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from executive.events import FAULT
from executive.port import ActionHandle, Pose2D
from sim_adapters.sim.faults.plan import (
    NAV_FAIL_AFTER_S,
    NAV_FAIL_MAX_IN_A_ROW,
    WALK_AWAY_M,
    FaultPlan,
)
from sim_adapters.sim.faults.scenario_edits import BLOCKER_SUFFIX, VISITOR_ID, guests
from sim_adapters.sim.faults.sensors import BurstyLaser, FrozenFrames
from sim_adapters.sim.robot import SimBase, SimRobot
from sim_adapters.sim.scenario.schema import PersonSpec
from sim_adapters.sim.scenario.steps import (
    GoToStep,
    SwapSeatsStep,
    WaitForRobotToSayStep,
    WaitStep,
)

if TYPE_CHECKING:
    from sim_adapters.sim.people import Person
    from sim_adapters.sim.world import SimWorld

NAV_ABORT_REASON = "aborted by the controller: it could not follow the path"
"""What an aborted goal says (what a real controller says; no fault named)."""
APPROACH_M = 1.5
"""The robot nears a doorway when, driving toward its middle (within ``TOWARD_RAD`` of its
heading), it comes this close to it [m] ..."""
TOWARD_RAD = math.radians(45.0)
LEAVE_M = 2.5
PASSED_M = 0.4
"""... the first time since it was farther than ``LEAVE_M`` or went through it (closer than
``PASSED_M``) [m]."""
SEAT_NEAR_M = 0.8
"""A pointing gesture lands on the free seat nearest to it within this distance [m]."""
ANSWER_BEFORE_LEAVING_S = 3.0
"""The walking-away guest answers the name question before leaving [s]."""


class FaultInjector:
    """Acts out a :class:`FaultPlan` on one world (see the module docstring)."""

    def __init__(self, world: SimWorld, plan: FaultPlan) -> None:
        self.world, self.plan = world, plan
        self.log: list[dict[str, Any]] = []
        """What the injector did, ``{"t_s", "fault", ...}`` (for tests and the trace)."""
        self._guest_ids = [p.id for p in guests(world.scenario)]
        self._silenced = 0
        self._watch: list[tuple[Person, int, str, dict[str, Any]]] = []
        """``(person, step index, fault, data)``: note the fault once the person's script is
        past that step."""
        self._swap_done = plan.swap_delay_s is None or not self._guest_ids
        arrivals = [
            st.t_s or 0.0 for p in guests(world.scenario) for st in p.script if st.do == "arrive"
        ]
        self._swap_at_s = max(arrivals, default=0.0) + (plan.swap_delay_s or 0.0)
        self._away: tuple[Person, int, int] | None = None
        """The walking-away guest and the script steps (first, last) they are away in."""
        if plan.silent_guest is not None or plan.walk_away_guest is not None:
            world.speech.answer_gate = self._answers
        if plan.walk_away_guest is not None:
            self._plan_walk_away(self._guest_ids[plan.walk_away_guest])
        if plan.camera_dropouts and world.camera is not None:
            world.camera.sensor = FrozenFrames(world.camera.sensor, plan.camera_dropouts)
        if plan.laser_bursts and world.laser is not None:
            world.laser.sensor = BurstyLaser(world.laser.sensor, plan.laser_bursts)
        self._nav_rng = np.random.default_rng(plan.nav_entropy)
        self._nav_in_a_row = 0
        self._aborts: list[tuple[ActionHandle[None], float]] = []
        self._pointed = 0
        self._seat_done = plan.seat_taken_guest is None
        self._doors = {
            name: ((d.ax + d.bx) / 2, (d.ay + d.by) / 2)
            for name, d in world.doors.items()
            if name.endswith(BLOCKER_SUFFIX)
        }
        self._armed: dict[str, bool] = {}
        self._approaches = 0
        self._block: tuple[str, float | None] | None = None
        """The blocker to close (and when it was closed, once it is)."""
        self._block_done = not plan.blocked_doorway
        world.step_hooks.append(self.step)

    def wrap(self, robot: SimRobot) -> None:
        """Put the port parts that fail (the base's goals) into ``robot``."""
        if self.plan.nav_fail_p > 0 and robot.base is not None:
            robot.base = _FlakyBase(self.world, self)

    def _note(self, fault: str, **data: Any) -> None:
        self.log.append({"t_s": round(self.world.t_s, 3), "fault": fault, **data})
        self.world.emit(FAULT, {"fault": fault, **data})

    # ------------------------------------------------------------------ silent guest
    def _answers(self, person: Person) -> bool:
        plan = self.plan
        away = self._away
        if away is not None and away[0] is person and away[1] <= person.step_index <= away[2]:
            return False  # walking away or away: they do not answer
        if plan.silent_guest is None:
            return True
        if (
            person.id != self._guest_ids[plan.silent_guest]
            or self._silenced >= plan.silent_questions
        ):
            return True
        self._silenced += 1
        self._note("silent_guest", person=person.id, ignored=self._silenced)
        return False

    def _step_swap(self, t: float) -> None:
        """Once the swap time has come and every guest who arrived is seated, the first guest
        gets up and swaps seats with the host (a step added to the end of their script)."""
        w, plan = self.world, self.plan
        assert plan.swap_delay_s is not None
        if t < self._swap_at_s:
            return
        gs = [w.person(g) for g in self._guest_ids]
        host = next((p for p in w.people if p.spec.role == "host"), None)
        first = gs[0]
        if host is None or first.seat is None or host.seat is None or not first.finished:
            return
        if any(g.present and g.seat is None for g in gs):
            return
        step = SwapSeatsStep.model_validate({"do": "swap_seats", "with": host.id})
        first.spec = first.spec.model_copy(update={"script": (*first.spec.script, step)})
        first.finished = False
        self._swap_done = True
        self._watch.append((first, len(first.spec.script) - 1, "swapped_seats", {"with": host.id}))

    # ------------------------------------------------------------------ walking away
    def _plan_walk_away(self, guest_id: str) -> None:
        person = self.world.person(guest_id)
        spec = person.spec
        script = list(spec.script)
        wait_at = next((i for i, s in enumerate(script) if s.do == "wait_for_robot"), None)
        arrive = next((s for s in script if s.do == "arrive"), None)
        if wait_at is None or arrive is None:
            return
        x, y, _ = self.world.place_xyth(arrive.at)
        away = self._away_point((x, y))
        if away is None:
            return
        inserted = [
            WaitForRobotToSayStep(do="wait_for_robot_to_say", any_of=("name",)),
            WaitStep(do="wait", duration_s=ANSWER_BEFORE_LEAVING_S),
            GoToStep(do="go_to", target=away, speed_mps=1.0),
            WaitStep(do="wait", duration_s=self.plan.walk_away_s),
            GoToStep(do="go_to", target=(x, y), speed_mps=1.0),
        ]
        script[wait_at + 1 : wait_at + 1] = inserted
        self._away = (person, wait_at + 3, wait_at + 5)
        # noted once the guest has answered and starts walking away
        self._watch.append(
            (person, wait_at + 2, "guest_walks_away", {"away_s": self.plan.walk_away_s})
        )
        person.spec = PersonSpec.model_validate(
            {
                **spec.model_dump(by_alias=True),
                "script": [s.model_dump(by_alias=True) for s in script],
            }
        )

    def _away_point(self, xy: tuple[float, float]) -> tuple[float, float] | None:
        house = self.world.house
        for dist in (WALK_AWAY_M, WALK_AWAY_M - 1.0, WALK_AWAY_M - 2.0):
            for k in range(16):
                a = self.plan.walk_away_bearing_rad + k * math.tau / 16
                p = (xy[0] + dist * math.cos(a), xy[1] + dist * math.sin(a))
                if house.walkable(*p) and house.geometry.plan_person(xy, p) is not None:
                    return p
        return None

    # ------------------------------------------------------------------ navigation
    def maybe_abort(self, handle: ActionHandle[None]) -> None:
        """A goal was just sent: decide whether the controller will abort it."""
        u, after = float(self._nav_rng.random()), float(self._nav_rng.uniform(*NAV_FAIL_AFTER_S))
        if u < self.plan.nav_fail_p and self._nav_in_a_row < NAV_FAIL_MAX_IN_A_ROW:
            self._nav_in_a_row += 1
            self._aborts.append((handle, self.world.t_s + after))
        else:
            self._nav_in_a_row = 0

    def _step_aborts(self, t: float) -> None:
        keep = []
        for handle, at in self._aborts:
            if handle.status.done:
                continue
            if t >= at:
                if self.world.base.handle is handle:
                    self.world.base.abort(NAV_ABORT_REASON)
                    self._note("nav_failures", after_s=round(at, 2))
                continue
            keep.append((handle, at))
        self._aborts = keep

    # ------------------------------------------------------------------ seats
    def _step_seat(self) -> None:
        w = self.world
        pointed = w.gestures.pointed
        if len(pointed) == self._pointed:
            return
        new, self._pointed = pointed[self._pointed :], len(pointed)
        assert self.plan.seat_taken_guest is not None
        guest = w.person(self._guest_ids[self.plan.seat_taken_guest])
        if not guest.present or guest.seat is not None:
            return
        taken = w.crowd.taken_seats()
        for _, x, y, _ in new:
            free = [s for s in w.house.seat_ids() if s not in taken]
            if not free:
                return
            seat = min(free, key=lambda s: math.dist(w.house.seat_xyth(s)[:2], (x, y)))
            sx, sy, facing = w.house.seat_xyth(seat)
            if math.dist((sx, sy), (x, y)) > SEAT_NEAR_M:
                continue
            v = w.person(VISITOR_ID)
            v.present, v.finished = True, True
            v.x_m, v.y_m, v.theta_rad, v.seat = sx, sy, facing, seat
            v.stand_xy = (sx + 0.5 * math.cos(facing), sy + 0.5 * math.sin(facing))
            self._seat_done = True
            self._note("seat_taken", seat=seat, guest=guest.id)
            return

    # ------------------------------------------------------------------ doorways
    def _step_doorways(self, t: float) -> None:
        w = self.world
        if self._block is None:
            r = w.robot
            for n, (mx, my) in self._doors.items():
                d = math.hypot(mx - r.x_m, my - r.y_m)
                if d > LEAVE_M or d < PASSED_M:  # far away, or through it: the next one counts
                    self._armed[n] = True
                    continue
                bearing = math.atan2(my - r.y_m, mx - r.x_m)
                toward = abs(math.remainder(bearing - r.theta_rad, math.tau)) < TOWARD_RAD
                if self._armed.get(n, True) and d < APPROACH_M and toward and r.v_mps > 0.1:
                    self._armed[n] = False
                    self._approaches += 1
                    if self._approaches == self.plan.block_on_approach:
                        self._block = (n, None)
                        return
            return
        name, since = self._block
        if since is None:
            if not w.people_host.door_obstructed(name):
                w.set_door(name, False)
                self._block = (name, t)
                self._note("blocked_doorway", door=name.removesuffix(BLOCKER_SUFFIX), closed=True)
            return
        if t - since >= self.plan.block_s:
            w.set_door(name, True)
            self._block_done = True
            self._note("blocked_doorway", door=name.removesuffix(BLOCKER_SUFFIX), closed=False)

    # ------------------------------------------------------------------ per step
    def step(self) -> None:
        t = self.world.t_s
        if self._watch:
            for item in [w for w in self._watch if w[0].step_index > w[1]]:
                self._watch.remove(item)
                self._note(item[2], person=item[0].id, **item[3])
        if self._aborts:
            self._step_aborts(t)
        if not self._seat_done:
            self._step_seat()
        if not self._swap_done:
            self._step_swap(t)
        if not self._block_done and self._doors:
            self._step_doorways(t)


class _FlakyBase(SimBase):
    """The base whose controller aborts some goals (``nav_failures``)."""

    def __init__(self, world: SimWorld, injector: FaultInjector) -> None:
        super().__init__(world)
        self._injector = injector

    def navigate_to(
        self, goal: Pose2D, tolerance_m: float = 0.15, tolerance_rad: float = 0.3
    ) -> ActionHandle[None]:
        handle = super().navigate_to(goal, tolerance_m, tolerance_rad)
        if not handle.status.done:
            self._injector.maybe_abort(handle)
        return handle

    def follow_path(self, path: Sequence[Pose2D]) -> ActionHandle[None]:
        handle = super().follow_path(path)
        if not handle.status.done:
            self._injector.maybe_abort(handle)
        return handle
