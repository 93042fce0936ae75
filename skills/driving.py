"""Driving over the social costmap: plan, send ``base.follow_path``, watch the path, replan.

:class:`SocialDriver` is the part the navigation skills share (not a behaviour itself). It
keeps a :class:`~skills.navigation.costmap.LayeredCostmap` of the prior map, refreshed from
the newest laser scan and the people model, plans with
:func:`~skills.navigation.planner.plan_path` and drives the plan with the base's
``follow_path``. While driving it checks, every ``check_period_s``, the next
``CHECK_AHEAD_M`` of the path against the newest scan and the people; when something
blocks it, or the base gives up, it plans again (at most ``max_replans`` times).

:class:`StallWatch` is what the navigation skills use to end a goal that stopped making
progress (the robot neither moved nor turned for :data:`NAV_STALL_S`) with a reason, as
Nav2's progress checker aborts a goal, well before the rulebook's 30 s no-progress rule.

Trace events: ``nav_plan`` (the waypoints, length, cost and why it was planned) and
``nav_feedback`` (``blocked``, ``replanned``, ``no_path``, ``base``: the base's own
feedback such as waiting for a person).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, Literal

import numpy as np

from executive import events
from executive.port import ActionHandle, GoalStatus
from executive.task import TaskContext
from skills.navigation.costmap import PERSON_BODY_RADIUS_M, LayeredCostmap, scan_points_m
from skills.navigation.people_view import people_states
from skills.navigation.planner import Plan, plan_path, thin_waypoints
from skills.navigation.proxemics import PersonState
from world_model.geometry import Pose2D

CHECK_AHEAD_M = 1.5
"""How far along the path ahead obstacles are looked for [m]."""
CLEARANCE_M = 0.23
"""A scan return this close to the path ahead blocks it [m]: the robot radius (0.25 m, the
costmap's inscribed radius) less a grid cell's slack, so a path planned on a fresh costmap is
never "blocked" by what it was planned around."""

BLOCKED_WAIT_S = 45.0
"""How long the driver waits for a blocked way to clear before it fails [s]."""
RETRY_PERIOD_S = 1.0
"""While waiting, it tries to plan again this often [s]."""

BASE_WAIT_S = 2.0
"""When the base has waited this long on a path it finds blocked, plan again keeping
:data:`BASE_MARGIN_M` further off what the laser sees [s]."""
BASE_MARGIN_M = 0.15
"""How much further off laser obstacles a path is planned once the base refused one [m] (a
base whose obstacle check grows every return, as Nav2's footprint check with a padding does)."""
HELD_UP_S = 5.0
"""A robot driving a goal that has not moved for this long is held up [s] ..."""
MOVED_M = 0.1
TURNED_RAD = 0.3
"""... moving meaning this far [m] or this much turning [rad]."""

NAV_STALL_S = 20.0
"""A navigation skill whose robot has made no progress (:class:`StallWatch`) for this long
fails [s]: 10 s inside the rulebook's 30 s no-progress rule, so the tree's fallback (a
retry, another way, a request for help) acts before the referee takes the robot out."""

ESCAPE_M = 0.02
"""A path counts as getting closer to something the robot is already too close to only by
more than this [m] (scan noise does not shut the way out)."""

DriveState = Literal["running", "arrived"]

NAV_PLAN = events.NAV_PLAN
NAV_FEEDBACK = events.NAV_FEEDBACK


def path_poses(path_m: np.ndarray, final_theta_rad: float) -> list[Pose2D]:
    """Waypoints heading along the path, the last one with the goal's heading."""
    out = []
    for i in range(len(path_m)):
        if i + 1 < len(path_m):
            d = path_m[i + 1] - path_m[i]
            theta = math.atan2(float(d[1]), float(d[0]))
        else:
            theta = final_theta_rad
        out.append(Pose2D(float(path_m[i, 0]), float(path_m[i, 1]), theta))
    return out


class StallWatch:
    """Since when a navigation skill's robot has made no progress.

    Progress is what the rulebook's no-progress rule counts for a moving robot: moving
    :data:`MOVED_M` or turning :data:`TURNED_RAD` from the last pose that counted. A skill
    that waits on purpose (for a blocked way to clear, for a person to follow) notes its own
    progress with :meth:`note_progress` when it asks for what it waits for; a goal the base
    keeps "active" while the robot stands still does not count, whatever the base says.
    """

    def __init__(self, stall_s: float = NAV_STALL_S) -> None:
        if not stall_s > 0:  # also rejects NaN
            raise ValueError(f"StallWatch: stall_s must be > 0, got {stall_s!r}")
        self.stall_s = float(stall_s)
        self.since_s = 0.0
        """When progress was last made [s]."""
        self._anchor: Pose2D | None = None

    def restart(self, pose: Pose2D, t_s: float) -> None:
        """A new run starts at ``t_s`` with the robot at ``pose``."""
        self._anchor, self.since_s = pose, t_s

    def note_pose(self, pose: Pose2D, t_s: float) -> None:
        """The robot is at ``pose`` at ``t_s``: progress if it moved or turned enough."""
        a = self._anchor
        if (
            a is None
            or math.hypot(pose.x_m - a.x_m, pose.y_m - a.y_m) >= MOVED_M
            or abs(math.remainder(pose.theta_rad - a.theta_rad, math.tau)) >= TURNED_RAD
        ):
            self._anchor = pose
            self.note_progress(t_s)

    def note_progress(self, t_s: float) -> None:
        """Something counts as progress at ``t_s`` (e.g. asking for a blocked way)."""
        self.since_s = max(self.since_s, t_s)

    def stalled(self, t_s: float) -> str | None:
        """Why the run has stalled (no progress for :attr:`stall_s`), or None."""
        still_s = t_s - self.since_s
        if still_s < self.stall_s:
            return None
        return f"no progress for {still_s:.0f} s: the robot has not moved"


class SocialDriver:
    """Plans and drives one goal at a time for a skill (see the module docstring)."""

    def __init__(
        self,
        ctx: TaskContext,
        track: Callable[[ActionHandle[Any]], ActionHandle[Any]],
        *,
        check_period_s: float = 0.5,
        max_replans: int = 5,
        blocked_wait_s: float = BLOCKED_WAIT_S,
    ) -> None:
        self.ctx = ctx
        self._track = track
        self.check_period_s = check_period_s
        self.max_replans = max_replans
        self.blocked_wait_s = blocked_wait_s
        self.waiting_since: float | None = None
        """When the driver began waiting for a blocked way to clear (None: not waiting)."""
        self._next_try_s = 0.0
        self._prior: LayeredCostmap | None = None
        self._moved: tuple[float, float, float, float] | None = None
        """``(t_s, x_m, y_m, theta_rad)`` when and where the robot last moved while driving."""
        self._costmap: LayeredCostmap | None = None
        self.handle: ActionHandle[None] | None = None
        self.goal: Pose2D | None = None
        self.path_m = np.zeros((0, 2))
        self.replans = 0
        self._last_check_s = -math.inf
        self._exclude: tuple[int, ...] = ()
        self._base_message = ""
        self._base_message_s = 0.0
        self._kept_off = False

    # ------------------------------------------------------------------ costmap
    @property
    def costmap(self) -> LayeredCostmap:
        if self._costmap is None:
            self._costmap = LayeredCostmap.from_map(self.ctx.world.places)
        return self._costmap

    def people(self) -> list[PersonState]:
        return people_states(self.ctx.world.people, self.ctx.now_s())

    def refresh(self) -> LayeredCostmap:
        """Update the costmap's obstacle layer from the newest scan and its people."""
        laser = self.ctx.robot.laser
        scan = laser.latest_scan() if laser is not None else None
        self.costmap.update([scan] if scan is not None else [], self.people())
        return self.costmap

    # ------------------------------------------------------------------ driving
    def plan(self, goal: Pose2D, exclude_ids: tuple[int, ...] = ()) -> Plan:
        """A path from the robot to ``goal`` on the refreshed costmap."""
        cm = self.refresh()
        factor = cm.traversal(exclude_ids)
        pose = self.ctx.robot.base.pose() if self.ctx.robot.base is not None else None
        if pose is None:
            return Plan(np.zeros((0, 2)), math.inf, math.inf, "the robot has no base")
        return plan_path(factor, cm.spec, (pose.x_m, pose.y_m), (goal.x_m, goal.y_m))

    def drive(
        self, goal: Pose2D, why: str, plan: Plan | None = None, exclude_ids: tuple[int, ...] = ()
    ) -> str | None:
        """Plan (unless ``plan`` is given) and send the path; the failure reason, or None."""
        self.cancel()
        if why == "start":
            self.costmap.obstacle_grow_m, self._kept_off = 0.0, False
        self.goal, self._exclude = goal, exclude_ids
        plan = plan if plan is not None else self.plan(goal, exclude_ids)
        if not plan.ok:
            if self._map_has_path(goal):
                self._wait(plan.reason)
                return None
            self.ctx.emit(NAV_FEEDBACK, {"state": "no_path", "message": plan.reason})
            return plan.reason
        self.waiting_since = None
        self._moved = None
        self.path_m = thin_waypoints(plan.path_m)
        self.ctx.emit(
            NAV_PLAN,
            {"why": why, "length_m": plan.length_m, "cost_m": plan.cost_m,
             "goal": [goal.x_m, goal.y_m, goal.theta_rad], "path": self.path_m.tolist()},
        )  # fmt: skip
        base = self.ctx.robot.base
        assert base is not None  # the skills require BASE
        self.handle = self._track(base.follow_path(path_poses(self.path_m, goal.theta_rad)))
        self._last_check_s = self.ctx.now_s()
        self._base_message = ""
        return None

    def replan(self, why: str) -> str | None:
        """Plan again to the current goal; the failure reason once out of replans."""
        assert self.goal is not None
        if self.replans >= self.max_replans:
            return f"gave up after {self.replans} replans ({why})"
        self.replans += 1
        plan = self.plan(self.goal, self._exclude)
        if not plan.ok:
            if self._map_has_path(self.goal):
                self._wait(f"{why}; {plan.reason}")
                return None
            return f"{why}; no new path: {plan.reason}"
        self.ctx.emit(NAV_FEEDBACK, {"state": "replanned", "message": why})
        return self.drive(self.goal, f"replan: {why}", plan, self._exclude)

    def held_up_since(self, still_s: float = HELD_UP_S) -> float | None:
        """Since when the robot is held up: waiting for a blocked way, or driving without
        having moved (``MOVED_M``, ``TURNED_RAD``) for ``still_s``; None if it is not."""
        if self.waiting_since is not None:
            return self.waiting_since
        if self._moved is None or self.ctx.now_s() - self._moved[0] < still_s:
            return None
        return self._moved[0]

    def _note_motion(self) -> None:
        base = self.ctx.robot.base
        if base is None:
            return
        pose, now = base.pose(), self.ctx.now_s()
        m = self._moved
        if (
            m is None
            or math.hypot(pose.x_m - m[1], pose.y_m - m[2]) >= MOVED_M
            or abs(math.remainder(pose.theta_rad - m[3], math.tau)) >= TURNED_RAD
        ):
            self._moved = (now, pose.x_m, pose.y_m, pose.theta_rad)

    def _map_has_path(self, goal: Pose2D) -> bool:
        """Whether the prior map alone (no laser, no people) has a way to ``goal``."""
        base = self.ctx.robot.base
        if base is None:
            return False
        if self._prior is None:
            self._prior = LayeredCostmap.from_map(self.ctx.world.places)
        prior = self._prior
        pose = base.pose()
        found = plan_path(
            prior.traversal(()), prior.spec, (pose.x_m, pose.y_m), (goal.x_m, goal.y_m)
        )
        return found.ok

    def _wait(self, why: str) -> None:
        """Stop and wait for the way to clear (see the module docstring)."""
        self.cancel()
        now = self.ctx.now_s()
        if self.waiting_since is None:
            self.waiting_since = now
            self.ctx.emit(
                NAV_FEEDBACK, {"state": "waiting", "message": f"the way is blocked: {why}"}
            )
        self._next_try_s = now + RETRY_PERIOD_S

    def _poll_waiting(self) -> DriveState | str:
        assert self.waiting_since is not None and self.goal is not None
        now = self.ctx.now_s()
        if now - self.waiting_since > self.blocked_wait_s:
            return f"the way stayed blocked for {self.blocked_wait_s:.0f} s"
        if now < self._next_try_s:
            return "running"
        plan = self.plan(self.goal, self._exclude)
        if not plan.ok:
            self._next_try_s = now + RETRY_PERIOD_S
            return "running"
        self.ctx.emit(NAV_FEEDBACK, {"state": "replanned", "message": "the way is clear"})
        self.replans = 0
        failed = self.drive(self.goal, "the way is clear", plan, self._exclude)
        return "running" if failed is None else failed

    def poll(self) -> DriveState | str:
        """``running``, ``arrived``, or the failure reason."""
        if self.waiting_since is not None:
            return self._poll_waiting()
        h = self.handle
        if h is None:
            return "not driving"
        if h.status is GoalStatus.ACTIVE:
            now = self.ctx.now_s()
            self._note_motion()
            if h.message and h.message != self._base_message:
                self._base_message = h.message
                self._base_message_s = now
                self.ctx.emit(NAV_FEEDBACK, {"state": "base", "message": h.message})
            if (
                self._base_message.startswith("waiting")
                and now - self._base_message_s >= BASE_WAIT_S
                and not self._kept_off
                and self.goal is not None
            ):
                # the base will not drive this close to what its laser sees: keep further off,
                # if a path does so (else the base waits on, then fails and we plan again)
                self._kept_off = True
                self.costmap.obstacle_grow_m = BASE_MARGIN_M
                plan = self.plan(self.goal, self._exclude)
                if not plan.ok or self.replans >= self.max_replans:
                    self.costmap.obstacle_grow_m = 0.0
                    return "running"
                self.replans += 1
                why = f"the base waits ({self._base_message})"
                self.ctx.emit(NAV_FEEDBACK, {"state": "replanned", "message": why})
                failed = self.drive(self.goal, f"replan: {why}", plan, self._exclude)
                return "running" if failed is None else failed
            if now - self._last_check_s >= self.check_period_s:
                self._last_check_s = now
                blocked = self.blocked_ahead()
                if blocked is not None:
                    self.ctx.emit(NAV_FEEDBACK, {"state": "blocked", "message": blocked})
                    failed = self.replan(blocked)
                    if failed is not None and self.replans >= self.max_replans:
                        return failed
            return "running"
        if h.status is GoalStatus.SUCCEEDED:
            return "arrived"
        failed = self.replan(f"the base stopped: {h.message}")
        return "running" if failed is None else failed

    def blocked_ahead(self) -> str | None:
        """What blocks the next stretch of the path (a scan return or a person), if any.

        Something the robot is already closer to than the clearance blocks only a path that
        gets closer still (the way out stays open: a seated person's feet that came near)."""
        base = self.ctx.robot.base
        if base is None or len(self.path_m) < 2:
            return None
        pose = base.pose()
        here = np.array([pose.x_m, pose.y_m])
        ahead = _path_ahead(self.path_m, here, CHECK_AHEAD_M)
        if len(ahead) < 2:
            return None
        laser = self.ctx.robot.laser
        scan = laser.latest_scan() if laser is not None else None
        if scan is not None:
            pts = scan_points_m(scan)
            if len(pts) and _blocks(here, ahead, pts, CLEARANCE_M):
                return "an obstacle on the path ahead"
        people = [p for p in self.people() if p.id not in self._exclude]
        if people:
            xy = np.array([[p.x_m, p.y_m] for p in people])
            if _blocks(here, ahead, xy, CLEARANCE_M + PERSON_BODY_RADIUS_M):
                return "a person on the path ahead"
        return None

    def cancel(self) -> None:
        if self.handle is not None and self.handle.status is GoalStatus.ACTIVE:
            self.handle.cancel()
        self.handle = None


def point_ahead(path_m: np.ndarray, here: np.ndarray, ahead_m: float) -> np.ndarray | None:
    """The point ``ahead_m`` along the polyline ``path_m`` (N, 2) past the point of it nearest
    to ``here`` (the path's end when less is left), or None for an empty path."""
    if len(path_m) == 0:
        return None
    if len(path_m) == 1:
        return np.asarray(path_m[0], dtype=np.float64)
    a, b = path_m[:-1], path_m[1:]
    ab = b - a
    seg = np.hypot(*ab.T)
    u = np.clip(((here - a) * ab).sum(axis=1) / np.maximum(seg**2, 1e-12), 0.0, 1.0)
    foot = a + u[:, None] * ab
    k = int(np.argmin(np.hypot(*(foot - here).T)))
    s = np.concatenate([[0.0], np.cumsum(seg)])
    at = min(s[k] + u[k] * seg[k] + ahead_m, float(s[-1]))
    return np.array([np.interp(at, s, path_m[:, 0]), np.interp(at, s, path_m[:, 1])])


def _path_ahead(path_m: np.ndarray, here: np.ndarray, ahead_m: float) -> np.ndarray:
    """The path from its point nearest to ``here`` on for ``ahead_m``, sampled every 5 cm."""
    i = int(np.argmin(np.hypot(*(path_m - here).T)))
    rest = np.vstack([here, path_m[i + 1 :]])
    seg = np.hypot(*np.diff(rest, axis=0).T)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    at = np.arange(0.0, min(s[-1], ahead_m), 0.05)[1:]
    if len(at) == 0:
        return rest[:1]
    return np.stack([np.interp(at, s, rest[:, 0]), np.interp(at, s, rest[:, 1])], axis=1)


def _blocks(
    here_m: np.ndarray, ahead_m: np.ndarray, points_m: np.ndarray, clearance_m: float
) -> bool:
    """Whether a point of ``points_m`` (M, 2) comes within ``clearance_m`` of the path
    ``ahead_m`` (N, 2) of a robot at ``here_m`` (2,): one the robot is already that close to
    only if the path gets closer to it than the robot is (by more than :data:`ESCAPE_M`)."""
    along = np.sqrt(((ahead_m[:, None, :] - points_m[None, :, :]) ** 2).sum(axis=2)).min(axis=0)
    here = np.hypot(*(points_m - here_m).T)
    hit = (along < clearance_m) & ((here >= clearance_m) | (along < here - ESCAPE_M))
    return bool(hit.any())
