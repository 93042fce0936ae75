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


class PersonKalmanBank:
    """:class:`~world_model.kalman_bank.KalmanBank`'s interface over one filterpy
    :class:`PersonKalman` per track: the reference the batched bank is tested and timed
    against (``PeopleTracker(model, kalman=PersonKalmanBank())``)."""

    def __init__(self, accel_sigma_mps2: float = 1.0, speed_sigma_mps: float = 0.7) -> None:
        self.accel_sigma_mps2 = accel_sigma_mps2
        self.speed_sigma_mps = speed_sigma_mps
        self._f: dict[int, PersonKalman] = {}

    def __contains__(self, track_id: int) -> bool:
        return track_id in self._f

    def add(self, track_id: int, xy_m: tuple[float, float], cov_m2: np.ndarray, t_s: float) -> None:
        self._f[track_id] = PersonKalman(
            xy_m, cov_m2, t_s, self.accel_sigma_mps2, self.speed_sigma_mps
        )

    def remove(self, track_id: int) -> None:
        self._f.pop(track_id, None)

    def copy(self, src_id: int, dst_id: int) -> None:
        import copy

        self._f[dst_id] = copy.deepcopy(self._f[src_id])

    def predict_to(self, t_s: float) -> None:
        for f in self._f.values():
            f.predict_to(t_s)

    def update(self, track_ids: list[int], z_m: np.ndarray, r_m2: np.ndarray) -> None:
        for j, tid in enumerate(track_ids):
            self._f[tid].update((float(z_m[j, 0]), float(z_m[j, 1])), r_m2[j])

    def damp_velocity(self, track_ids: list[int], factor: float) -> None:
        for tid in track_ids:
            self._f[tid].damp_velocity(factor)

    def state(self, track_ids: list[int]) -> tuple[np.ndarray, np.ndarray]:
        fs = [self._f[t]._kf for t in track_ids]
        return np.array([f.x for f in fs]), np.array([f.P for f in fs])

    def xy_m(self, track_ids: list[int]) -> np.ndarray:
        return np.array([self._f[t].xy_m for t in track_ids]).reshape(-1, 2)

    def velocity_mps(self, track_ids: list[int]) -> np.ndarray:
        return np.array([self._f[t].velocity_mps for t in track_ids]).reshape(-1, 2)

    def position_cov_m2(self, track_ids: list[int]) -> np.ndarray:
        return np.array([self._f[t].position_cov_m2 for t in track_ids]).reshape(-1, 2, 2)
