"""Localisation error: the pose the robot believes it has, as AMCL on a good map gives it.

The error ``e = (ex, ey, eθ)`` (map frame; believed pose = true pose + e) is a bounded
first-order Gauss-Markov process in the robot's *progress* (distance driven plus turning,
turned into metres by :attr:`LocalisationParams.turn_m_per_rad`), not in time: like AMCL,
whose filter only updates after the robot has moved (Nav2's ``update_min_d`` 0.25 m,
``update_min_a`` 0.2 rad), the error stays put while the robot stands still and changes as it
drives. At every :attr:`~LocalisationParams.update_m` of progress a new error is drawn,
``e' = a e + sqrt(1 - a^2) σ n`` with ``a = exp(-update_m / correlation_m)``, clipped to
``bound_sigmas`` σ; between two such updates the error moves linearly with progress from
the old value to the new one, so the believed pose is continuous (real AMCL jumps by its
correction at each update instead). The starting error is drawn from the stationary
distribution (AMCL started from a good initial pose).

Sensors measure from the true pose; every pose the robot is *told* (``base.pose()``, a
scan's ``sensor_pose``, a frame's ``camera_pose``) is mapped through :meth:`to_believed`,
and map-frame targets the robot commands (pointing) through :meth:`to_true`.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Generic, TypeVar

import numpy as np

from executive.port import CameraFrame, LaserScan, Pose3D
from sim_adapters.sim.nav.diff_drive import wrap_angle

if TYPE_CHECKING:
    from sim_adapters.sim.sensors import Scheduled
    from sim_adapters.sim.world import SimWorld

R = TypeVar("R", LaserScan, CameraFrame)


@dataclass(frozen=True, slots=True)
class LocalisationParams:
    """The localisation error model (SI units); ``sigma_*`` 0 turns it off."""

    sigma_xy_m: float = 0.025
    """Stationary standard deviation of the position error, per axis [m]."""
    sigma_theta_rad: float = math.radians(0.9)
    """Stationary standard deviation of the heading error [rad]."""
    correlation_m: float = 2.0
    """Progress over which the error decorrelates to 1/e [m]."""
    update_m: float = 0.25
    """Progress between two filter updates [m] (Nav2 AMCL's ``update_min_d``)."""
    turn_m_per_rad: float = 1.25
    """Turning counted as progress [m/rad]: 0.2 rad (``update_min_a``) = one update."""
    bound_sigmas: float = 3.0
    """Each error component is clipped to this many standard deviations."""

    def __post_init__(self) -> None:
        for name in ("sigma_xy_m", "sigma_theta_rad", "turn_m_per_rad"):
            if not getattr(self, name) >= 0:
                raise ValueError(f"{name} must be >= 0, got {getattr(self, name)}")
        for name in ("correlation_m", "update_m", "bound_sigmas"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be positive, got {getattr(self, name)}")

    @property
    def enabled(self) -> bool:
        return self.sigma_xy_m > 0 or self.sigma_theta_rad > 0


HISTORY_S = 3.0
"""How long past errors are kept, to map sensor readings stamped in the past [s]."""


class Localisation:
    """The error between the robot's believed pose and the truth, advanced per physics step."""

    def __init__(self, params: LocalisationParams, rng: np.random.Generator, dt_s: float) -> None:
        self.params = params
        self._rng = rng
        self._sigma = np.array([params.sigma_xy_m, params.sigma_xy_m, params.sigma_theta_rad])
        self._a = math.exp(-params.update_m / params.correlation_m)
        self._from = self._draw(np.zeros(3), stationary=True)
        self._to = self._draw(self._from, stationary=False)
        self._progress_m = 0.0  # since the last update
        self.error = self._from.copy()
        self._history: deque[tuple[float, float, float, float, float, float]] = deque(
            maxlen=max(2, math.ceil(HISTORY_S / dt_s) + 1)
        )

    def _draw(self, previous: np.ndarray, *, stationary: bool) -> np.ndarray:
        if not self.params.enabled:
            return np.zeros(3)
        n = self._rng.standard_normal(3)
        e = (
            n * self._sigma
            if stationary
            else self._a * previous + math.sqrt(1.0 - self._a * self._a) * self._sigma * n
        )
        bound = self.params.bound_sigmas * self._sigma
        return np.clip(e, -bound, bound)

    def step(self, t_s: float, true_xyth: tuple[float, float, float], moved_m: float,
             turned_rad: float) -> None:  # fmt: skip
        """Advance by one step in which the base moved ``moved_m`` and turned ``turned_rad``
        (absolute values), ending at ``true_xyth`` at ``t_s``."""
        p = self.params
        if p.enabled and (moved_m > 0.0 or turned_rad > 0.0):
            self._progress_m += moved_m + p.turn_m_per_rad * turned_rad
            while self._progress_m >= p.update_m:
                self._progress_m -= p.update_m
                self._from = self._to
                self._to = self._draw(self._from, stationary=False)
            f = self._progress_m / p.update_m
            self.error = (1.0 - f) * self._from + f * self._to
        x, y, th = true_xyth
        e = self.error
        self._history.append((t_s, x, y, float(e[0]), float(e[1]), float(e[2])))

    def believed(self, true_xyth: tuple[float, float, float]) -> tuple[float, float, float]:
        """The believed pose now, for the true pose now."""
        if not self.params.enabled:
            return true_xyth
        x, y, th = true_xyth
        e = self.error
        return (x + float(e[0]), y + float(e[1]), wrap_angle(th + float(e[2])))

    def _at(self, t_s: float) -> tuple[float, float, float, float, float]:
        """``(true x, true y, ex, ey, eθ)`` at the step nearest ``t_s`` (the newest if later)."""
        h = self._history
        if not h:
            return (0.0, 0.0, float(self.error[0]), float(self.error[1]), float(self.error[2]))
        for entry in reversed(h):
            if entry[0] <= t_s + 1e-9:
                return entry[1:]
        return h[0][1:]

    def correction(self, t_s: float) -> np.ndarray:
        """The 4x4 rigid transform that maps the true map frame to the believed one at
        ``t_s``: a point fixed to the robot lands where the robot believes it is."""
        x, y, ex, ey, eth = self._at(t_s)
        c, s = math.cos(eth), math.sin(eth)
        out = np.eye(4)
        out[:2, :2] = [[c, -s], [s, c]]
        # rotate about the robot's true position, then shift by the position error
        out[0, 3] = x + ex - (c * x - s * y)
        out[1, 3] = y + ey - (s * x + c * y)
        return out

    def to_believed(self, pose: Pose3D, t_s: float) -> Pose3D:
        """A sensor's true pose at ``t_s`` as the robot believes it."""
        m = self.correction(t_s) @ pose.matrix()
        rot = tuple(tuple(float(v) for v in row) for row in m[:3, :3])
        return Pose3D((float(m[0, 3]), float(m[1, 3]), float(m[2, 3])), rot)

    def to_true(self, x_m: float, y_m: float, t_s: float) -> tuple[float, float]:
        """Where a point the robot names in its (believed) map frame really is."""
        m = np.linalg.inv(self.correction(t_s))
        return (
            float(m[0, 0] * x_m + m[0, 1] * y_m + m[0, 3]),
            float(m[1, 0] * x_m + m[1, 1] * y_m + m[1, 3]),
        )


class ToldReading(Generic[R]):
    """A sensor's newest reading as the robot is told it: measured from the true pose, with
    its pose field (``pose_field``) where the robot believes the sensor is (one copy per
    reading, made on its first read)."""

    def __init__(self, world: SimWorld, entry: Scheduled[R] | None, pose_field: str) -> None:
        self._world = world
        self._entry = entry
        self._field = pose_field
        self._seen: tuple[R, R] | None = None

    def latest(self) -> R | None:
        w = self._world
        reading = self._entry.read(w, w.t_s) if self._entry is not None else None
        if reading is None:
            return None
        if self._seen is None or self._seen[0] is not reading:
            true_pose = getattr(reading, self._field)
            pose = w.localisation.to_believed(true_pose, reading.stamp_s)
            self._seen = (reading, replace(reading, **{self._field: pose}))
        return self._seen[1]
