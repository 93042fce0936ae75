"""A person's floor position under a constant-velocity Kalman filter (filterpy).

State ``[x, vx, y, vy]`` [m, m/s] in the map frame; the process noise is a piecewise white
acceleration of standard deviation ``accel_sigma_mps2`` (a walking person turns and stops);
measurements are positions with a 2x2 covariance [m^2]. This is seed 000's pose score input:
the distance of an observation to the predicted state.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from filterpy.common import Q_discrete_white_noise
from filterpy.kalman import KalmanFilter

_H = np.array([[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]])
MAX_SPEED_MPS = 2.0
"""Estimated speeds are clipped to this (people walk at ~1.4 m/s)."""


@lru_cache(maxsize=64)
def _transition(dt_s: float, accel_sigma_mps2: float) -> tuple[np.ndarray, np.ndarray]:
    """(F, Q) for a time step (cached: a camera's steps repeat; read-only arrays)."""
    f = np.array(
        [[1.0, dt_s, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, dt_s], [0.0, 0.0, 0.0, 1.0]]
    )
    q = Q_discrete_white_noise(dim=2, dt=dt_s, var=accel_sigma_mps2**2, block_size=2)
    f.setflags(write=False)
    q.setflags(write=False)
    return f, q


class PersonKalman:
    """Constant-velocity filter of one person's position; times in seconds."""

    __slots__ = ("_kf", "accel_sigma_mps2", "t_s")

    def __init__(
        self,
        xy_m: tuple[float, float],
        cov_m2: np.ndarray,
        t_s: float,
        accel_sigma_mps2: float = 1.0,
        speed_sigma_mps: float = 0.7,
    ) -> None:
        kf = KalmanFilter(dim_x=4, dim_z=2)
        kf.x = np.array([xy_m[0], 0.0, xy_m[1], 0.0])
        kf.P = np.diag([cov_m2[0, 0], speed_sigma_mps**2, cov_m2[1, 1], speed_sigma_mps**2])
        kf.P[0, 2] = kf.P[2, 0] = cov_m2[0, 1]
        kf.H = _H
        self._kf = kf
        self.accel_sigma_mps2 = accel_sigma_mps2
        self.t_s = t_s

    def predict_to(self, t_s: float) -> None:
        """Advance the state to ``t_s`` (no-op for times not after the filter's)."""
        dt = t_s - self.t_s
        if dt <= 0.0:
            return
        kf = self._kf
        kf.F, kf.Q = _transition(round(dt, 6), self.accel_sigma_mps2)
        kf.predict()
        self.t_s = t_s

    def update(self, xy_m: tuple[float, float], cov_m2: np.ndarray) -> None:
        """Correct the state with a measured position (at the filter's current time)."""
        kf = self._kf
        kf.update(np.array(xy_m), R=cov_m2)
        speed = float(np.hypot(kf.x[1], kf.x[3]))
        if speed > MAX_SPEED_MPS:
            kf.x[1] *= MAX_SPEED_MPS / speed
            kf.x[3] *= MAX_SPEED_MPS / speed

    def damp_velocity(self, factor: float) -> None:
        """Scale the velocity estimate by ``factor`` in [0, 1] (an unseen person slows down)."""
        self._kf.x[1] *= factor
        self._kf.x[3] *= factor

    @property
    def xy_m(self) -> tuple[float, float]:
        return float(self._kf.x[0]), float(self._kf.x[2])

    @property
    def velocity_mps(self) -> tuple[float, float]:
        return float(self._kf.x[1]), float(self._kf.x[3])

    @property
    def position_cov_m2(self) -> np.ndarray:
        """The 2x2 covariance of the position estimate [m^2]."""
        return self._kf.P[::2, ::2].copy()  # rows and columns 0 and 2
