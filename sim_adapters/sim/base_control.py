"""The simulated base's controller: velocity commands, navigation goals and given paths.

Like Nav2 in miniature: ``navigate`` plans on the costmap (the prior map plus what the laser
sees, :mod:`.nav.costmap`) and follows the path with pure pursuit; when the laser sees
something in the way it waits, and after a while plans around what it sees; ``follow`` drives
along given waypoints without planning. One goal at a time: a new goal or a velocity command
pre-empts the old goal (it fails, saying so). Its messages say only what a robot can know
("path blocked by an obstacle", "no path to the goal"). Whatever happens on the way, a goal
during which the robot has not moved for :data:`PROGRESS_TIMEOUT_S` fails, as Nav2's
progress checker aborts it: the way clearing for a moment, a turn on the spot or a new plan
do not count as progress.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Literal, Protocol

import numpy as np

from executive.port import ActionHandle
from sim_adapters.sim.nav.diff_drive import DiffDriveLimits, wrap_angle
from sim_adapters.sim.nav.path_follower import PathFollower
from sim_adapters.sim.nav.planner import PlanResult
from world_model.geometry import Pose2D

BLOCKED_REPLAN_S = 2.0
"""After the path has been blocked this long, plan around the obstacles the laser sees [s]."""
BLOCKED_TIMEOUT_S = 20.0
"""A goal whose path stays blocked this long fails [s]."""
STUCK_S = 10.0
"""A goal during which the robot has not moved for this long is re-planned, then fails [s]."""
PROGRESS_TIMEOUT_S = 25.0
"""A goal during which the robot has not moved :data:`PROGRESS_M` for this long fails [s]
(longer than :data:`BLOCKED_TIMEOUT_S`, which ends a way that stays blocked first)."""
PROGRESS_M = 0.1
"""How far the robot must move for progress [m] (turning on the spot is not progress)."""
CHECK_AHEAD_M = 1.0
"""How far along the path ahead obstacles are looked for [m]."""
AHEAD_SAMPLES = 11
MOVED_M = 0.05
TURNED_RAD = 0.1

Mode = Literal["idle", "velocity", "navigate", "path"]


class NavHost(Protocol):
    """What the controller needs from the world."""

    @property
    def t_s(self) -> float: ...

    def robot_xyth(self) -> tuple[float, float, float]: ...

    def plan_robot(
        self,
        start_xy: tuple[float, float],
        goal_xy: tuple[float, float],
        tolerance_m: float,
        around_obstacles: bool,
    ) -> PlanResult:
        """A path on the map, and around the obstacles the laser sees if asked."""
        ...  # fmt: skip

    def obstacle_blocking(
        self, points_xy: np.ndarray, from_xy: tuple[float, float] | None = None
    ) -> bool:
        """Whether the robot at any of the points would run into an obstacle the laser sees
        (moving away from one it is already too close to, from ``from_xy``, does not)."""
        ...

    def map_blocked(self, points_xy: np.ndarray) -> bool:
        """Whether any point lies in an occupied cell of the robot's inflated prior map."""
        ...


class BaseController:
    """Turns the current goal into a velocity command each physics step."""

    def __init__(self, limits: DiffDriveLimits) -> None:
        self.limits = limits
        self.mode: Mode = "idle"
        self.handle: ActionHandle[None] | None = None
        self._cmd = (0.0, 0.0)
        self._follower: PathFollower | None = None
        self._goal: Pose2D | None = None
        self._tol = (0.15, 0.3)
        self._blocked_since: float | None = None
        self._blocked_by = ""
        self._planned_around_obstacles = False
        self._still_since = 0.0
        self._anchor = (0.0, 0.0, 0.0)
        self._stuck_replans = 0
        self._progress_since = 0.0
        self._progress_xy = (0.0, 0.0)

    # ------------------------------------------------------------------ commands
    def _preempt(self, why: str) -> None:
        if self.handle is not None:
            self.handle.fail(why)
        self.handle = None
        self._follower = None

    def _new_handle(self, kind: str) -> ActionHandle[None]:
        # The hook runs only on cancel, when ``handle`` is bound (closures bind late).
        handle: ActionHandle[None] = ActionHandle(kind, on_cancel=lambda: self._cancelled(handle))
        return handle

    def _cancelled(self, handle: ActionHandle[None]) -> None:
        if handle is self.handle:
            self.handle = None
            self._follower = None
            self.mode = "idle"
            self._cmd = (0.0, 0.0)

    def navigate(
        self, host: NavHost, goal: Pose2D, tolerance_m: float, tolerance_rad: float
    ) -> ActionHandle[None]:
        self._preempt("preempted by a new navigation goal")
        handle = self._new_handle("navigate_to")
        if not (
            math.isfinite(goal.x_m) and math.isfinite(goal.y_m) and math.isfinite(goal.theta_rad)
        ):
            handle.fail(f"goal must be finite, got {goal}")
            return handle
        if not (tolerance_m > 0 and tolerance_rad > 0):
            handle.fail(f"tolerances must be positive, got {tolerance_m} m, {tolerance_rad} rad")
            return handle
        self.handle, self.mode, self._goal = handle, "navigate", goal
        self._tol = (tolerance_m, tolerance_rad)
        self._reset_watchdogs(host)
        self._plan(host, around_obstacles=False)
        return handle

    def follow(self, host: NavHost, path: Sequence[Pose2D]) -> ActionHandle[None]:
        self._preempt("preempted by a new path")
        handle = self._new_handle("follow_path")
        if len(path) == 0:
            handle.fail("empty path")
            return handle
        pts = np.array([[p.x_m, p.y_m] for p in path], dtype=np.float64)
        if not np.all(np.isfinite(pts)):
            handle.fail("path has non-finite waypoints")
            return handle
        x, y, _ = host.robot_xyth()
        self.handle, self.mode, self._goal = handle, "path", path[-1]
        self._tol = (0.15, 0.3)
        self._reset_watchdogs(host)
        self._start_following(np.vstack([[x, y], pts]))
        return handle

    def set_velocity(self, v_mps: float, w_radps: float) -> None:
        if not (math.isfinite(v_mps) and math.isfinite(w_radps)):
            raise ValueError(f"velocity command must be finite, got ({v_mps}, {w_radps})")
        self._preempt("preempted by a velocity command")
        self.mode = "velocity"
        self._cmd = (v_mps, w_radps)

    def stop(self) -> None:
        if self.handle is not None:
            self.handle.cancel()
        self.handle = None
        self._follower = None
        self.mode = "idle"
        self._cmd = (0.0, 0.0)

    def abort(self, reason: str) -> None:
        """Fail the current goal now and stop, as a controller that gives up does."""
        self._finish_failed(reason)
        self._cmd = (0.0, 0.0)

    # ------------------------------------------------------------------ per step
    def command(self, host: NavHost) -> tuple[float, float]:
        """The velocity command [m/s, rad/s] for this step."""
        if self.mode == "velocity":
            return self._cmd
        if self.mode == "idle" or self.handle is None:
            self.mode = "idle"
            return (0.0, 0.0)
        follower = self._follower
        if follower is None:
            return (0.0, 0.0)
        x, y, th = host.robot_xyth()
        t = host.t_s
        # Progress checker: however the goal went on, the robot has not moved for too long.
        px, py = self._progress_xy
        if math.hypot(x - px, y - py) >= PROGRESS_M:
            self._progress_xy, self._progress_since = (x, y), t
        elif t - self._progress_since > PROGRESS_TIMEOUT_S:
            why = (
                f" (path blocked by {self._blocked_by})" if self._blocked_since is not None else ""
            )
            self._finish_failed(
                f"no progress: the robot has not moved for {PROGRESS_TIMEOUT_S:.0f} s{why}"
            )
            return (0.0, 0.0)
        # Watchdog: the robot has not moved for a long time (pushing into something).
        ax, ay, ath = self._anchor
        if math.hypot(x - ax, y - ay) > MOVED_M or abs(wrap_angle(th - ath)) > TURNED_RAD:
            self._anchor, self._still_since = (x, y, th), t
        elif t - self._still_since > STUCK_S and self._blocked_since is None:
            if self.mode == "navigate" and self._stuck_replans < 1:
                self._stuck_replans += 1
                self._still_since = t
                if not self._plan(host, around_obstacles=True):
                    return (0.0, 0.0)
            else:
                self._finish_failed(f"the robot is stuck: it has not moved for {STUCK_S:.0f} s")
                return (0.0, 0.0)
        # Something the laser sees (or, on a given path, the map) in the way: wait, then plan
        # around what the laser sees.
        blocker = self._blocked(host, (x, y))
        if blocker is not None:
            if self._blocked_since is None:
                self._blocked_since, self._blocked_by = t, blocker
                self.handle.feedback(f"waiting: path blocked by {blocker}")
            waited = t - self._blocked_since
            if waited >= BLOCKED_TIMEOUT_S:
                self._finish_failed(f"path blocked by {self._blocked_by} for {waited:.0f} s")
                return (0.0, 0.0)
            if (
                self.mode == "navigate"
                and waited >= BLOCKED_REPLAN_S
                and not self._planned_around_obstacles
            ):
                self._plan(host, around_obstacles=True)
            return (0.0, 0.0)
        if self._blocked_since is not None:
            self._blocked_since = None
            self.handle.feedback("driving")
        v, w, done = follower.command(x, y, th)
        if done:
            handle, self.handle = self.handle, None
            self._follower = None
            self.mode = "idle"
            handle.succeed(message="goal reached")
            return (0.0, 0.0)
        return (v, w)

    # ------------------------------------------------------------------ internals
    def _reset_watchdogs(self, host: NavHost) -> None:
        self._blocked_since = None
        self._planned_around_obstacles = False
        self._still_since = host.t_s
        self._anchor = host.robot_xyth()
        self._stuck_replans = 0
        self._progress_since = host.t_s
        self._progress_xy = self._anchor[:2]

    def _finish_failed(self, reason: str) -> None:
        handle, self.handle = self.handle, None
        self._follower = None
        self.mode = "idle"
        if handle is not None:
            handle.fail(reason)

    def _plan(self, host: NavHost, around_obstacles: bool) -> bool:
        goal = self._goal
        assert goal is not None
        x, y, _ = host.robot_xyth()
        tol_m = self._tol[0]
        result = host.plan_robot((x, y), (goal.x_m, goal.y_m), tol_m + 0.1, around_obstacles)
        if not result.ok and around_obstacles:
            return False  # people may move; keep waiting on the old path
        if not result.ok:
            self._finish_failed(f"no path to the goal: {result.reason}")
            return False
        self._planned_around_obstacles = around_obstacles
        self._blocked_since = None
        self._start_following(result.path_m)
        if self.handle is not None:
            self.handle.feedback(f"following a {result.length_m:.1f} m path")
        return True

    def _start_following(self, path: np.ndarray) -> None:
        goal = self._goal
        assert goal is not None
        lim = self.limits
        self._follower = PathFollower(
            path,
            goal.theta_rad,
            tolerance_m=self._tol[0],
            tolerance_rad=self._tol[1],
            max_linear_mps=lim.max_linear_mps,
            max_angular_radps=lim.max_angular_radps,
        )

    def _blocked(self, host: NavHost, here_xy: tuple[float, float]) -> str | None:
        follower = self._follower
        pts = follower.path_ahead(CHECK_AHEAD_M, AHEAD_SAMPLES) if follower is not None else None
        if pts is None:
            return None
        if host.obstacle_blocking(pts[1:], here_xy):
            return "an obstacle"
        if self.mode == "path" and host.map_blocked(pts[1:]):
            return "the map's walls or furniture"
        return None
