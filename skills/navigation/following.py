"""Following a walking person: where to stand behind them, and when they have arrived.

Plain algorithms over map-frame positions [m] and times [s] (no robot, no behaviour tree):

- :func:`spot_behind`: the spot ``gap_m`` behind the person along the way they walked (their
  trail), facing them; a robot driving there goes through the doors they went through;
- :class:`WalkWatch`: from the person's positions over time, whether they have set off
  (moved ``min_travel_m`` from where they stood) and whether they have arrived (after
  setting off, stayed within ``still_radius_m`` for ``still_for_s``).

Used by :class:`skills.follow.FollowPerson`.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, slots=True)
class FollowParams:
    """How a robot follows a person (units in the names)."""

    gap_m: float = 1.2
    """Distance kept behind the person [m] (the brief's 1.0-1.5 m)."""
    slack_m: float = 0.3
    """Within ``gap_m + slack_m`` of the person the robot stops driving [m]."""
    regoal_m: float = 0.4
    """A new drive goal is sent when the wanted spot moved this far from the last one [m]."""
    regoal_period_s: float = 1.0
    """... at most this often [s]."""
    still_radius_m: float = 0.35
    """A person whose positions stay within this radius is standing still [m] (a still
    person's track jitters by about 0.1 m)."""
    still_for_s: float = 3.0
    """A person still this long, after setting off, has arrived [s]."""
    min_travel_m: float = 1.0
    """A person has set off once this far from where the following began [m]."""
    arrive_within_m: float = 1.7
    """Arrival counts only while the robot is this close to the person [m] (a leader who
    waits for the robot to catch up has not arrived)."""
    start_timeout_s: float = 25.0
    """Following fails when the person has not set off within this time [s]."""
    lost_after_s: float = 2.0
    """The person counts as lost when unseen this long; the robot then searches [s]."""
    search_s: float = 12.0
    """A lost person not seen again within this time of searching ends the following [s]."""
    timeout_s: float = 150.0
    """The whole following gives up after this long [s]."""
    trail_step_m: float = 0.1
    """Trail points are kept this far apart [m]."""

    def __post_init__(self) -> None:
        for name in ("gap_m", "still_radius_m", "still_for_s", "trail_step_m", "timeout_s"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"FollowParams.{name} must be finite and > 0, got {value!r}")


def spot_behind(
    trail_xy_m: np.ndarray, robot_xy_m: tuple[float, float], gap_m: float
) -> tuple[float, float, float]:
    """Where to stand to follow: ``(x_m, y_m, theta_rad)``, ``gap_m`` back along the person's
    trail from its last point (the person now), facing the person.

    ``trail_xy_m`` is ``(N, 2)``, oldest first, ``N >= 1``. A trail shorter than ``gap_m``
    (the person has just set off) gives the point ``gap_m`` from the person on the straight
    line toward the robot; a robot already nearer than ``gap_m`` is told to stay where it is
    (turning to face the person).
    """
    trail = np.asarray(trail_xy_m, dtype=np.float64).reshape(-1, 2)
    if trail.shape[0] == 0:
        raise ValueError("spot_behind: the trail is empty")
    px, py = float(trail[-1, 0]), float(trail[-1, 1])
    rx, ry = float(robot_xy_m[0]), float(robot_xy_m[1])
    to_robot = math.hypot(rx - px, ry - py)
    if to_robot <= gap_m:
        return rx, ry, math.atan2(py - ry, px - rx)
    left = gap_m
    for i in range(trail.shape[0] - 1, 0, -1):
        ax, ay = float(trail[i, 0]), float(trail[i, 1])
        bx, by = float(trail[i - 1, 0]), float(trail[i - 1, 1])
        seg = math.hypot(bx - ax, by - ay)
        if seg >= left and seg > 0.0:
            f = left / seg
            x, y = ax + f * (bx - ax), ay + f * (by - ay)
            return x, y, math.atan2(py - y, px - x)
        left -= seg
    f = gap_m / to_robot
    x, y = px + f * (rx - px), py + f * (ry - py)
    return x, y, math.atan2(py - y, px - x)


class Trail:
    """A person's positions as a polyline, a point kept every ``step_m`` [m]."""

    def __init__(self, step_m: float = 0.1, max_points: int = 400) -> None:
        self.step_m = step_m
        self._points: deque[tuple[float, float]] = deque(maxlen=max_points)

    def add(self, x_m: float, y_m: float) -> None:
        if self._points:
            lx, ly = self._points[-1]
            if math.hypot(x_m - lx, y_m - ly) < self.step_m:
                return
        self._points.append((x_m, y_m))

    def xy_m(self, now_xy: tuple[float, float]) -> np.ndarray:
        """The trail ending at the person's position now, ``(N, 2)``."""
        pts = [*self._points, now_xy]
        return np.asarray(pts, dtype=np.float64)

    def __len__(self) -> int:
        return len(self._points)


class WalkWatch:
    """Watches one person's positions: set off? arrived?"""

    def __init__(self, params: FollowParams) -> None:
        self.p = params
        self.origin: tuple[float, float] | None = None
        self.set_off_s: float | None = None
        self._recent: deque[tuple[float, float, float]] = deque()

    def update(self, t_s: float, x_m: float, y_m: float) -> None:
        """Add the person's position at ``t_s`` (times must not go back)."""
        if self.origin is None:
            self.origin = (x_m, y_m)
        if self.set_off_s is None:
            ox, oy = self.origin
            if math.hypot(x_m - ox, y_m - oy) >= self.p.min_travel_m:
                self.set_off_s = t_s
        self._recent.append((t_s, x_m, y_m))
        # keep a little more than the still window, so the window is known to be covered
        while len(self._recent) > 2 and self._recent[1][0] <= t_s - self.p.still_for_s:
            self._recent.popleft()

    @property
    def set_off(self) -> bool:
        return self.set_off_s is not None

    def still_since_s(self) -> float | None:
        """Since when the person has stood within ``still_radius_m`` of where they are now
        (over the kept window), or None without positions."""
        if not self._recent:
            return None
        t_now, x, y = self._recent[-1]
        since = t_now
        for t, px, py in reversed(self._recent):
            if math.hypot(px - x, py - y) > self.p.still_radius_m:
                break
            since = t
        return since

    def arrived(self, t_s: float) -> bool:
        """Set off, and still for at least ``still_for_s`` by ``t_s``."""
        if not self.set_off:
            return False
        since = self.still_since_s()
        return since is not None and t_s - since >= self.p.still_for_s - 1e-9
