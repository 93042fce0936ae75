"""Scripted people: each person runs its scenario script, one step after the other.

Every step kind is a small runner class with ``update(person, host, dt_s) -> bool`` (True when
the step is finished). Runners only talk to the world through :class:`PeopleHost`, so they
can be tested with a fake world. Poses are in the map frame [m, rad]; times in simulated
seconds.

Walking: people follow paths planned on the occupancy grid. While another standing or
walking person, or the robot, is within the social-force range, the walk is a social-force
model (:mod:`.social_force`: driven toward the next waypoint, repelled by the others and by
walls), so people step aside and pass each other; with nobody near, and on the last
:data:`FINAL_APPROACH_M` to the goal, they follow the path exactly at their speed. They never
step into the robot: while it blocks their way they wait, and plan around it after
:data:`DETOUR_AFTER_S`.

Simplifications (documented, deliberate): seated and lying people are not obstacles to
walkers (they are off the floor's walking area); opening or closing a door is instantaneous
once a person is within :data:`DOOR_REACH_M` of it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from sim_adapters.sim.body import ArmPose, Posture
from sim_adapters.sim.doors import DoorState
from sim_adapters.sim.gait import Gait
from sim_adapters.sim.nav.diff_drive import wrap_angle
from sim_adapters.sim.nav.planner import polyline_length_m
from sim_adapters.sim.scenario.schema import PersonSpec
from sim_adapters.sim.scenario.steps import (
    ArriveStep,
    CloseDoorStep,
    FollowRobotStep,
    GestureStep,
    GoToStep,
    KnockStep,
    LeaveStep,
    LieDownStep,
    OpenDoorStep,
    PaceStep,
    RingBellStep,
    SayStep,
    SitStep,
    StandUpStep,
    StepModel,
    SwapSeatsStep,
    WaitForRobotStep,
    WaitForRobotToSayStep,
    WaitStep,
    WaitUntilStep,
)
from sim_adapters.sim.social_force import (
    Agent,
    SocialForceParams,
    agent_force,
    step_velocity,
    wall_force,
)
from skills.matching import contains_phrase

PERSON_RADIUS_M = 0.25
"""A person's footprint as a circle [m] (for planning, collisions, door clearance)."""
DOOR_REACH_M = 1.5
"""A person opens or closes a door only from within this distance of it [m]."""
DOOR_APPROACH_M = 0.7
"""Where a person stands to operate a door: this far from its centre, on their side [m]."""
FOLLOW_GAP_M = 1.0
"""How far behind the robot a following person keeps [m]."""
SEAT_APPROACH_M = 0.5
"""A person walks to this far in front of a seat before sitting down [m]."""
POINT_MEMORY_S = 5.0
"""A ``sit`` without a seat accepts a robot pointing gesture made up to this long before it."""
REPLAN_PERIOD_S = 1.0
"""How often a walk that could not be planned, or a follower, plans again [s]."""
DETOUR_AFTER_S = 2.0
"""A walker the robot has blocked this long plans a way around the robot [s]."""
TURN_RATE_RADPS = 3.0
"""How fast people turn to face the robot [rad/s]."""
STILL_LINEAR_MPS = 0.02
STILL_ANGULAR_RADPS = 0.05
ARRIVED_M = 0.05
"""A walk is over when the person is this close to its end [m]."""
LEAVE_BEYOND_M = 1.0
"""A leaving person walks this far past the door before disappearing [m]."""
SOCIAL = SocialForceParams()
"""The social-force constants people walk with."""
FINAL_APPROACH_M = 0.5
"""On the last this many metres to a walk's goal people follow the path exactly [m]."""
SOCIAL_MIN_MPS2 = 0.1
"""A walker on its path switches to the social-force model once others push this hard
[m/s^2]; below it the path is followed exactly."""
STUCK_S = 2.0
"""A social-force walker this long below :data:`STUCK_FRACTION` of its speed plans around
the people near it [s]."""
STUCK_FRACTION = 0.25
SQUEEZE_S = 3.0
"""With no way around the people in its way, a walker squeezes past them this long [s]."""
DETOUR_MAX_EXTRA_M = 3.0
"""A way around people in the way is taken only if it is at most this much longer [m]."""
WAYPOINT_REACHED_M = 0.3
"""A social-force walker heads for the next waypoint once this close to the current one [m]."""
LIE_BESIDE_M = 0.45
"""A person about to lie down stands this far beyond the furniture's long side [m]."""


class ScriptError(RuntimeError):
    """A script cannot go on (e.g. swapping seats with someone who is not seated)."""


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


@dataclass(frozen=True, slots=True)
class LyingPlace:
    """Pelvis position and head direction on a piece of furniture, its surface height, and
    the free spot beside it a person walks to first (map frame [m, rad])."""

    x_m: float
    y_m: float
    theta_rad: float
    surface_m: float
    beside_xy: tuple[float, float]


@dataclass(slots=True)
class HeardSentence:
    """A sentence of the robot as one person heard it."""

    t_s: float
    text: str
    distance_m: float


@dataclass(slots=True)
class Person:
    """Ground-truth state of one scripted person."""

    spec: PersonSpec
    present: bool
    x_m: float = 0.0
    y_m: float = 0.0
    theta_rad: float = 0.0
    speed_mps: float = 0.0
    seat: str | None = None
    heard: list[HeardSentence] = field(default_factory=list)
    step_index: int = 0
    runner: StepRunner | None = None
    held: bool = False
    """True while another person's step moves this one (a seat swap); its own script waits."""
    finished: bool = False
    vx_mps: float = 0.0
    vy_mps: float = 0.0
    """Walking velocity (the social-force state) [m/s]; 0 when not walking."""
    lying: bool = False
    support_m: float | None = None
    """Height of what the person lies on [m] (None: the floor or an ordinary seat)."""
    stand_xy: tuple[float, float] | None = None
    """Where the person got onto their seat or bed from (they step back there to stand)."""
    arm: ArmPose = ArmPose.DOWN
    arm_until_s: float = math.inf
    """The gesture ends (the arm drops) at this time [s]."""
    gait: Gait = field(default_factory=Gait)

    @property
    def id(self) -> str:
        return self.spec.id

    @property
    def sitting(self) -> bool:
        return self.seat is not None

    @property
    def posture(self) -> Posture:
        if self.lying:
            return Posture.LYING
        return Posture.SITTING if self.seat is not None else Posture.STANDING

    @property
    def on_floor(self) -> bool:
        """Standing or walking (an obstacle to walkers), not seated or lying."""
        return self.seat is None and not self.lying

    def stand_up(self) -> None:
        self.seat = None
        self.lying = False
        self.support_m = None
        self.stand_xy = None

    def arm_at(self, t_s: float) -> ArmPose:
        """The arm pose at ``t_s`` (a timed gesture has ended after its duration)."""
        return self.arm if t_s < self.arm_until_s - 1e-9 else ArmPose.DOWN

    def face(self, x_m: float, y_m: float, dt_s: float) -> None:
        """Turn toward a point at :data:`TURN_RATE_RADPS` (a lying person stays as they lie)."""
        if self.lying:
            return
        want = math.atan2(y_m - self.y_m, x_m - self.x_m)
        err = wrap_angle(want - self.theta_rad)
        limit = TURN_RATE_RADPS * dt_s
        self.theta_rad = wrap_angle(self.theta_rad + max(-limit, min(limit, err)))


# --------------------------------------------------------------------------- walking


class Walk:
    """Walks a person along a planned path at a speed.

    While the robot is in the way the person waits; if it stays there for
    :data:`DETOUR_AFTER_S`, the person plans a way around it. A social-force walker that makes
    no headway for :data:`STUCK_S` (someone stands in the way) plans around the people near it;
    if there is no such way, or it is more than :data:`DETOUR_MAX_EXTRA_M` longer, it squeezes
    past them (ignoring them) for :data:`SQUEEZE_S`.
    """

    __slots__ = (
        "goal", "speed_mps", "path", "index", "tolerance_m", "_next_plan_s", "_blocked_since",
        "_around_robot", "_off_path", "_slow_since", "_around_people", "_squeeze_until",
    )  # fmt: skip

    def __init__(
        self, goal_xy: tuple[float, float], speed_mps: float, tolerance_m: float = ARRIVED_M
    ) -> None:
        self.goal = goal_xy
        self.speed_mps = speed_mps
        self.tolerance_m = tolerance_m
        self.path: np.ndarray | None = None
        self.index = 1
        self._next_plan_s = -math.inf
        self._blocked_since: float | None = None
        self._around_robot = False
        self._off_path = False
        self._slow_since: float | None = None
        self._around_people: list[tuple[float, float]] = []
        self._squeeze_until = -math.inf

    def replan(self) -> None:
        """Forget the path (a door changed); the next update plans again."""
        self.path = None
        self._next_plan_s = -math.inf
        self._off_path = False

    def update(self, p: Person, host: PeopleHost, dt_s: float) -> bool:
        """Move one step; True once the goal is reached."""
        p.speed_mps = 0.0
        gx, gy = self.goal
        if math.hypot(gx - p.x_m, gy - p.y_m) <= self.tolerance_m:
            p.vx_mps = p.vy_mps = 0.0
            return True
        if self.path is None:
            p.vx_mps = p.vy_mps = 0.0
            if host.t_s < self._next_plan_s:
                return False
            self._next_plan_s = host.t_s + REPLAN_PERIOD_S
            start = (p.x_m, p.y_m)
            self.path = host.plan_walk(start, self.goal, self._around_robot)
            if self._around_people and self.path is not None:
                around = host.plan_walk(start, self.goal, self._around_robot, self._around_people)
                if around is not None and polyline_length_m(around) <= (
                    polyline_length_m(self.path) + DETOUR_MAX_EXTRA_M
                ):
                    self.path = around
                else:  # no reasonable way around: squeeze past them
                    self._squeeze_until = host.t_s + SQUEEZE_S
            self._around_robot = False
            self._around_people = []
            self.index = 1
            if self.path is None:
                return False
            p.stand_up()
        path = self.path
        step = None
        end_x, end_y = float(path[-1, 0]), float(path[-1, 1])
        if (
            math.hypot(end_x - p.x_m, end_y - p.y_m) > FINAL_APPROACH_M
            and host.t_s >= self._squeeze_until
        ):
            agents = host.walk_agents(p.id, p.x_m, p.y_m)
            if agents:
                step = self._social_step(p, host, dt_s, path, agents)
                if step is not None and self._stuck(p, host, step, dt_s, agents):
                    return False
        if step is None:
            x, y, index = self._path_step(p, dt_s, path)
            if self._off_path:
                if index > self.index:
                    self._off_path = False  # back on the path at a waypoint
                elif not host.walkable(x, y) and host.walkable(p.x_m, p.y_m):
                    self.replan()  # pushed off the path: the straight way back is not free
                    p.vx_mps = p.vy_mps = 0.0
                    return False
        else:
            x, y, index = step
            self._off_path = True
        if host.robot_blocks(x, y):
            p.vx_mps = p.vy_mps = 0.0
            if self._blocked_since is None:
                self._blocked_since = host.t_s
            elif host.t_s - self._blocked_since >= DETOUR_AFTER_S:
                self._blocked_since = None
                self._around_robot = True
                self.replan()
            return False
        self._blocked_since = None
        dx, dy = x - p.x_m, y - p.y_m
        moved = math.hypot(dx, dy)
        p.vx_mps, p.vy_mps = dx / dt_s, dy / dt_s
        if moved > 1e-9:
            p.theta_rad = math.atan2(dy, dx)
            p.speed_mps = moved / dt_s
        p.x_m, p.y_m, self.index = x, y, index
        if index >= path.shape[0]:
            p.vx_mps = p.vy_mps = 0.0
            return True  # at the end of the path (the goal, or the free point nearest to it)
        if math.hypot(gx - x, gy - y) <= self.tolerance_m:
            p.vx_mps = p.vy_mps = 0.0
            return True
        return False

    def _stuck(
        self,
        p: Person,
        host: PeopleHost,
        step: tuple[float, float, int],
        dt_s: float,
        agents: list[Agent],
    ) -> bool:
        """Track headway; after :data:`STUCK_S` without it, plan around the people near."""
        speed = math.hypot(step[0] - p.x_m, step[1] - p.y_m) / dt_s
        if speed >= STUCK_FRACTION * self.speed_mps:
            self._slow_since = None
            return False
        if self._slow_since is None:
            self._slow_since = host.t_s
            return False
        if host.t_s - self._slow_since < STUCK_S:
            return False
        self._slow_since = None
        self._around_people = [(a.x_m, a.y_m) for a in agents if a.person]
        self.replan()
        p.vx_mps = p.vy_mps = 0.0
        return True

    def _path_step(self, p: Person, dt_s: float, path: np.ndarray) -> tuple[float, float, int]:
        """Exactly along the path at the walk's speed: ``(x, y, next waypoint index)``."""
        budget = self.speed_mps * dt_s
        x, y, index = p.x_m, p.y_m, self.index
        while budget > 1e-12 and index < path.shape[0]:
            tx, ty = float(path[index, 0]), float(path[index, 1])
            d = math.hypot(tx - x, ty - y)
            if d <= budget:
                x, y, budget = tx, ty, budget - d
                index += 1
            else:
                f = budget / d
                x, y, budget = x + f * (tx - x), y + f * (ty - y), 0.0
        return x, y, index

    def _social_step(
        self, p: Person, host: PeopleHost, dt_s: float, path: np.ndarray, agents: list[Agent]
    ) -> tuple[float, float, int] | None:
        """One social-force step toward the next waypoint, or None if it would leave the
        walkable area (the caller then follows the path exactly)."""
        x, y, index = p.x_m, p.y_m, self.index
        last = path.shape[0] - 1
        if index > last:
            return None
        while (
            index < last
            and math.hypot(float(path[index, 0]) - x, float(path[index, 1]) - y)
            < WAYPOINT_REACHED_M
        ):
            index += 1
        tx, ty = float(path[index, 0]), float(path[index, 1])
        d = math.hypot(tx - x, ty - y)
        if d < 1e-9:
            return None
        ex, ey = (tx - x) / d, (ty - y) / d
        v0 = self.speed_mps
        vx, vy = p.vx_mps, p.vy_mps
        if vx == 0.0 and vy == 0.0:
            vx, vy = v0 * ex, v0 * ey  # setting off: at once at walking speed, like a path walk
        fx, fy = agent_force(x, y, vx, vy, ex, ey, PERSON_RADIUS_M, agents, SOCIAL)
        if not self._off_path and fx * fx + fy * fy < SOCIAL_MIN_MPS2 * SOCIAL_MIN_MPS2:
            return None  # nobody close enough to matter: follow the path exactly
        clearance, ax, ay = host.wall_push(x, y)
        wx, wy = wall_force(clearance, ax, ay, PERSON_RADIUS_M, SOCIAL)
        vx, vy = step_velocity(
            vx, vy, v0 * ex, v0 * ey, fx + wx, fy + wy, dt_s,
            SOCIAL.max_speed_factor * v0, SOCIAL,
        )  # fmt: skip
        nx, ny = x + vx * dt_s, y + vy * dt_s
        if not host.walkable(nx, ny):
            return None
        return nx, ny, index


# --------------------------------------------------------------------------- step runners


class StepRunner:
    """One script step in progress."""

    def update(self, p: Person, host: PeopleHost, dt_s: float) -> bool:
        raise NotImplementedError

    def doors_changed(self) -> None:
        """A door opened or closed: walking steps plan again."""


class _Wait(StepRunner):
    def __init__(self, step: WaitStep, host: PeopleHost) -> None:
        self.until_s = host.t_s + step.duration_s

    def update(self, p: Person, host: PeopleHost, dt_s: float) -> bool:
        return host.t_s >= self.until_s - 1e-9


class _WaitUntil(StepRunner):
    def __init__(self, step: WaitUntilStep, host: PeopleHost) -> None:
        self.until_s = step.t_s

    def update(self, p: Person, host: PeopleHost, dt_s: float) -> bool:
        return host.t_s >= self.until_s - 1e-9


class _Arrive(StepRunner):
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


class _RingBell(StepRunner):
    def __init__(self, step: RingBellStep, host: PeopleHost) -> None:
        pass

    def update(self, p: Person, host: PeopleHost, dt_s: float) -> bool:
        host.emit("doorbell", {"person": p.id})
        return True


class _Knock(StepRunner):
    def __init__(self, step: KnockStep, host: PeopleHost, doors: Sequence[str]) -> None:
        self.doors = doors

    def update(self, p: Person, host: PeopleHost, dt_s: float) -> bool:
        door = min(self.doors, key=lambda d: host.door(d).distance_m(p.x_m, p.y_m), default=None)
        host.emit("knock", {"person": p.id, "door": door})
        return True


class _GoTo(StepRunner):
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


class _Door(StepRunner):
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


class _WaitForRobot(StepRunner):
    def __init__(self, step: WaitForRobotStep, host: PeopleHost) -> None:
        self.step = step
        self.still_since: float | None = None

    def update(self, p: Person, host: PeopleHost, dt_s: float) -> bool:
        rx, ry, _ = host.robot_xyth()
        if p.present:
            p.face(rx, ry, dt_s)
        if self.step.near == "me":
            cx, cy = p.x_m, p.y_m
        else:
            cx, cy, _ = host.place_xyth(self.step.near)
        v, w = host.robot_speed()
        near = math.hypot(rx - cx, ry - cy) <= self.step.within_m
        still = abs(v) <= STILL_LINEAR_MPS and abs(w) <= STILL_ANGULAR_RADPS
        if not (near and still):
            self.still_since = None
            return False
        if self.still_since is None:
            self.still_since = host.t_s
        return host.t_s - self.still_since >= self.step.still_for_s - 1e-9


class _WaitForRobotToSay(StepRunner):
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


class _Say(StepRunner):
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


class _FollowRobot(StepRunner):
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


class _Sit(StepRunner):
    def __init__(self, step: SitStep, host: PeopleHost) -> None:
        self.seat = step.seat
        self.started_s = host.t_s
        self.walk: Walk | None = None

    def _choose_seat(self, p: Person, host: PeopleHost) -> str | None:
        """The free seat nearest to where the robot pointed (any seat if all are taken)."""
        pointed = host.last_point_at()
        if pointed is None or pointed[0] < self.started_s - POINT_MEMORY_S:
            return None
        _, px, py = pointed
        ids = list(host.seat_ids())
        if not ids:
            raise ScriptError(f"person {p.id!r}: 'sit' but the arena has no seats")
        taken = host.taken_seats()
        free = [s for s in ids if s not in taken] or ids

        def distance(seat: str) -> float:
            x, y, _ = host.seat_xyth(seat)
            return math.hypot(x - px, y - py)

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


class _HasWalk(Protocol):
    walk: Walk | None


def sit_down(p: Person, host: PeopleHost, seat: str, holder: _HasWalk, dt_s: float) -> bool:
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


class _Pace(StepRunner):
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


class _Gesture(StepRunner):
    """Set the arm pose (for a while) and finish at once."""

    def __init__(self, step: GestureStep, host: PeopleHost) -> None:
        self.step = step

    def update(self, p: Person, host: PeopleHost, dt_s: float) -> bool:
        p.arm = ArmPose(self.step.arm)
        d = self.step.duration_s
        p.arm_until_s = math.inf if d is None else host.t_s + d
        return True


class _LieDown(StepRunner):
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


class _StandUp(StepRunner):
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


class _SwapSeats(StepRunner):
    """Both people stand up and walk to each other's seat; the other's script waits."""

    def __init__(self, step: SwapSeatsStep, host: PeopleHost) -> None:
        self.other = step.with_
        self.targets: tuple[str, str] | None = None
        self.mine = _SeatWalk()
        self.theirs = _SeatWalk()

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
class _SeatWalk:
    walk: Walk | None = None


class _Leave(StepRunner):
    """Walk to the door (opening it if closed), through it, and disappear."""

    def __init__(self, step: LeaveStep, p: Person, host: PeopleHost) -> None:
        self.door = step.via
        door = host.door(step.via)
        self.side = door.side_of(p.x_m, p.y_m) or 1.0
        self.opener: _Door | None = None
        self.walk: Walk | None = None

    def update(self, p: Person, host: PeopleHost, dt_s: float) -> bool:
        door = host.door(self.door)
        if not door.is_open:
            if self.opener is None:
                self.opener = _Door(self.door, True)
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


# --------------------------------------------------------------------------- dispatch


def make_runner(step: StepModel, p: Person, host: PeopleHost, doors: Sequence[str]) -> StepRunner:
    """The runner for one script step (the schema guarantees the kind is one of these)."""
    match step:
        case WaitStep():
            return _Wait(step, host)
        case WaitUntilStep():
            return _WaitUntil(step, host)
        case ArriveStep():
            return _Arrive(step, host)
        case RingBellStep():
            return _RingBell(step, host)
        case KnockStep():
            return _Knock(step, host, doors)
        case GoToStep():
            return _GoTo(step, host)
        case OpenDoorStep():
            return _Door(step.door, True)
        case CloseDoorStep():
            return _Door(step.door, False)
        case WaitForRobotStep():
            return _WaitForRobot(step, host)
        case WaitForRobotToSayStep():
            return _WaitForRobotToSay(step, p, host)
        case SayStep():
            return _Say(step, host)
        case FollowRobotStep():
            return _FollowRobot(step, host)
        case SitStep():
            return _Sit(step, host)
        case PaceStep():
            return _Pace(step, p, host)
        case SwapSeatsStep():
            return _SwapSeats(step, host)
        case GestureStep():
            return _Gesture(step, host)
        case LieDownStep():
            return _LieDown(step, p, host)
        case StandUpStep():
            return _StandUp(step, host)
        case LeaveStep():
            return _Leave(step, p, host)
    raise ScriptError(f"person {p.id!r}: no runner for step kind {type(step).__name__}")


def new_person(spec: PersonSpec) -> Person:
    """A person at its scenario start (absent if it has none)."""
    if spec.start is None:
        return Person(spec, present=False)
    x, y, th = spec.start
    return Person(spec, present=True, x_m=x, y_m=y, theta_rad=th)


def run_script(p: Person, host: PeopleHost, dt_s: float, doors: Sequence[str]) -> None:
    """Advance one person's script by one physics step (several instant steps may finish)."""
    if p.held or p.finished:
        return
    script = p.spec.script
    for _ in range(len(script) + 1):  # instant steps chain within one physics step
        if p.runner is None:
            if p.step_index >= len(script):
                p.finished = True
                p.speed_mps = 0.0
                return
            step = script[p.step_index]
            p.runner = make_runner(step, p, host, doors)
        if not p.runner.update(p, host, dt_s):
            return
        p.runner = None
        p.step_index += 1
