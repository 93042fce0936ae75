"""Pure-pursuit path following for a differential-drive base."""

from __future__ import annotations

import math

import numpy as np

from sim_adapters.sim.nav.diff_drive import wrap_angle

_TURN_IN_PLACE_RAD = math.radians(60.0)


class PathFollower:
    """Follows a ``(P, 2)`` polyline [m], then turns to ``goal_theta_rad`` (if given).

    Each :meth:`command` call takes the current pose and returns ``(v_mps, w_radps,
    done)``. The robot's progress along the path only moves forward, so a path that
    passes near itself is not skipped. Near the goal the speed ramps down linearly
    over ``slowdown_m``; once within ``tolerance_m`` of the end the position is
    considered reached for good and the robot rotates in place until its heading is
    within ``tolerance_rad`` of ``goal_theta_rad``.
    """

    def __init__(
        self,
        path_m: np.ndarray,
        goal_theta_rad: float | None,
        *,
        lookahead_m: float = 0.4,
        tolerance_m: float = 0.15,
        tolerance_rad: float = 0.3,
        max_linear_mps: float = 0.6,
        max_angular_radps: float = 1.2,
        slowdown_m: float = 0.6,
        min_linear_mps: float = 0.05,
        heading_gain: float = 2.0,
    ) -> None:
        path = np.asarray(path_m, dtype=np.float64)
        if path.ndim != 2 or path.shape[1] != 2 or path.shape[0] < 1:
            raise ValueError(f"path_m must be a (P, 2) array with P >= 1, got {path.shape}")
        if not np.all(np.isfinite(path)):
            raise ValueError("path_m has non-finite waypoints")
        for name, value in (
            ("lookahead_m", lookahead_m),
            ("tolerance_m", tolerance_m),
            ("tolerance_rad", tolerance_rad),
            ("max_linear_mps", max_linear_mps),
            ("max_angular_radps", max_angular_radps),
            ("slowdown_m", slowdown_m),
            ("heading_gain", heading_gain),
        ):
            if not (value > 0.0 and math.isfinite(value)):
                raise ValueError(f"PathFollower {name} must be positive, got {value}")
        if not 0.0 <= min_linear_mps <= max_linear_mps:
            raise ValueError(f"min_linear_mps must be in [0, max_linear_mps], got {min_linear_mps}")
        if goal_theta_rad is not None and not math.isfinite(goal_theta_rad):
            raise ValueError(f"goal_theta_rad must be finite or None, got {goal_theta_rad}")
        if path.shape[0] == 1:
            path = np.vstack([path, path])
        self._path = path
        self._seg_start = path[:-1]
        self._seg_vec = np.diff(path, axis=0)
        self._seg_len = np.hypot(self._seg_vec[:, 0], self._seg_vec[:, 1])
        self._cum = np.concatenate([[0.0], np.cumsum(self._seg_len)])
        self._total_m = float(self._cum[-1])
        self._goal = path[-1].copy()
        self.goal_theta_rad = goal_theta_rad
        self.lookahead_m = float(lookahead_m)
        self.tolerance_m = float(tolerance_m)
        self.tolerance_rad = float(tolerance_rad)
        self.max_linear_mps = float(max_linear_mps)
        self.max_angular_radps = float(max_angular_radps)
        self.slowdown_m = float(slowdown_m)
        self.min_linear_mps = float(min_linear_mps)
        self.heading_gain = float(heading_gain)
        self._progress_m = 0.0
        self._position_reached = False
        self._done = False

    # ------------------------------------------------------------------ properties

    @property
    def path_m(self) -> np.ndarray:
        """The path being followed, ``(P, 2)`` [m] (a copy)."""
        return self._path.copy()

    @property
    def length_m(self) -> float:
        """Total path length [m]."""
        return self._total_m

    @property
    def progress_m(self) -> float:
        """Arc length travelled along the path so far [m]."""
        return self._progress_m

    @property
    def remaining_m(self) -> float:
        """Arc length left to the end of the path [m]."""
        return self._total_m - self._progress_m

    @property
    def done(self) -> bool:
        """True once the goal position and heading have been reached."""
        return self._done

    def path_ahead(self, distance_m: float, samples: int) -> np.ndarray | None:
        """``samples`` points ``(samples, 2)`` [m] evenly spaced along the path from the
        current progress to ``distance_m`` beyond it (the path's end at most); None once the
        progress has reached the end."""
        s0, cum = self._progress_m, self._cum
        if s0 >= cum[-1]:
            return None
        s = np.linspace(s0, min(cum[-1], s0 + distance_m), samples)
        path = self._path
        return np.column_stack([np.interp(s, cum, path[:, 0]), np.interp(s, cum, path[:, 1])])

    # ------------------------------------------------------------------ control

    def command(self, x_m: float, y_m: float, theta_rad: float) -> tuple[float, float, bool]:
        """Velocity command ``(v_mps, w_radps, done)`` for the current pose."""
        if self._done:
            return 0.0, 0.0, True
        dist_goal = math.hypot(self._goal[0] - x_m, self._goal[1] - y_m)
        self._update_progress(x_m, y_m)
        if not self._position_reached and dist_goal <= self.tolerance_m:
            self._position_reached = True
            self._progress_m = self._total_m
        if self._position_reached:
            return self._rotate_to_goal(theta_rad)

        tx, ty = self._point_at(self._progress_m + self.lookahead_m)
        if self._progress_m + self.lookahead_m >= self._total_m:
            tx, ty = float(self._goal[0]), float(self._goal[1])
        dx, dy = tx - x_m, ty - y_m
        c, s = math.cos(theta_rad), math.sin(theta_rad)
        lx = c * dx + s * dy  # target in the robot frame
        ly = -s * dx + c * dy
        alpha = math.atan2(ly, lx)
        if abs(alpha) > _TURN_IN_PLACE_RAD:
            w = math.copysign(min(self.max_angular_radps, self.heading_gain * abs(alpha)), alpha)
            return 0.0, w, False

        ramp = min(1.0, dist_goal / self.slowdown_m)
        v = max(self.min_linear_mps, self.max_linear_mps * ramp) * math.cos(alpha)
        dist2 = lx * lx + ly * ly
        curvature = 2.0 * ly / dist2 if dist2 > 1e-12 else 0.0
        if abs(curvature) * v > self.max_angular_radps:
            v = self.max_angular_radps / abs(curvature)
        return v, v * curvature, False

    # ------------------------------------------------------------------ internals

    def _rotate_to_goal(self, theta_rad: float) -> tuple[float, float, bool]:
        if self.goal_theta_rad is None:
            self._done = True
            return 0.0, 0.0, True
        err = wrap_angle(self.goal_theta_rad - theta_rad)
        if abs(err) <= self.tolerance_rad:
            self._done = True
            return 0.0, 0.0, True
        w = self.heading_gain * err
        w = math.copysign(min(self.max_angular_radps, max(0.2, abs(w))), err)
        return 0.0, w, False

    def _update_progress(self, x_m: float, y_m: float) -> None:
        """Project the robot onto the path ahead of the current progress (never backward)."""
        window_end = self._progress_m + max(1.0, 2.0 * self.lookahead_m)
        first = int(np.searchsorted(self._cum, self._progress_m, side="right")) - 1
        first = min(max(first, 0), self._seg_len.shape[0] - 1)
        last = int(np.searchsorted(self._cum, window_end, side="right"))
        last = min(max(last, first + 1), self._seg_len.shape[0])
        a = self._seg_start[first:last]
        ab = self._seg_vec[first:last]
        len2 = self._seg_len[first:last] ** 2
        ap = np.array([x_m, y_m]) - a
        t = np.clip(
            np.einsum("ij,ij->i", ap, ab) / np.where(len2 > 0.0, len2, 1.0),
            0.0,
            1.0,
        )
        closest = a + t[:, None] * ab
        d2 = np.einsum("ij,ij->i", closest - (x_m, y_m), closest - (x_m, y_m))
        k = int(np.argmin(d2))
        s = float(self._cum[first + k] + t[k] * self._seg_len[first + k])
        if s > self._progress_m:
            self._progress_m = min(s, self._total_m)

    def _point_at(self, s_m: float) -> tuple[float, float]:
        """The path point at arc length ``s_m`` (clamped to the path)."""
        s = min(max(s_m, 0.0), self._total_m)
        i = int(np.searchsorted(self._cum, s, side="right")) - 1
        i = min(max(i, 0), self._seg_len.shape[0] - 1)
        seg_len = self._seg_len[i]
        frac = 0.0 if seg_len <= 0.0 else (s - self._cum[i]) / seg_len
        p = self._seg_start[i] + frac * self._seg_vec[i]
        return float(p[0]), float(p[1])
