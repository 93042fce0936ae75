"""Walking a planned path: exactly along it, or social-force steps when others are near."""

from __future__ import annotations

import math

import numpy as np

from sim_adapters.sim.nav.planner import polyline_length_m
from sim_adapters.sim.people.host import PeopleHost
from sim_adapters.sim.people.person import (
    PERSON_RADIUS_M,
    Person,
)
from sim_adapters.sim.social_force import (
    Agent,
    SocialForceParams,
    agent_force,
    step_velocity,
    wall_force,
)

ARRIVED_M = 0.05
"""A walk is over when the person is this close to its end [m]."""
REPLAN_PERIOD_S = 1.0
"""How often a walk that could not be planned, or a follower, plans again [s]."""
DETOUR_AFTER_S = 2.0
"""A walker the robot has blocked this long plans a way around the robot [s]."""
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
