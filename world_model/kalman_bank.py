"""Constant-velocity Kalman filters of many people at once, as numpy arrays.

The same model and equations as :class:`world_model.person_kalman.PersonKalman` (filterpy's
``KalmanFilter`` with state ``[x, vx, y, vy]`` [m, m/s], piecewise white-acceleration
process noise of standard deviation ``accel_sigma_mps2``, position measurements with a
2x2 covariance [m^2], speeds clipped to :data:`~world_model.person_kalman.MAX_SPEED_MPS`),
but one row per track, so predicting and updating twenty tracks is a handful of array
operations instead of twenty filterpy calls (tests/world_model/test_wm_kalman_bank.py checks
the two agree). The update uses the standard form ``P = (I - K H) P`` as filterpy's does
not (it uses Joseph's form), which is the same in exact arithmetic.
"""

from __future__ import annotations

import numpy as np

from world_model.person_kalman import MAX_SPEED_MPS


class KalmanBank:
    """Filters keyed by track id; rows are reused as tracks come and go."""

    def __init__(self, accel_sigma_mps2: float = 1.0, speed_sigma_mps: float = 0.7) -> None:
        self.accel_var = accel_sigma_mps2**2
        self.speed_var = speed_sigma_mps**2
        self.x = np.zeros((0, 4))
        self.p = np.zeros((0, 4, 4))
        self.t_s = np.zeros(0)
        self._row: dict[int, int] = {}
        self._free: list[int] = []

    def __contains__(self, track_id: int) -> bool:
        return track_id in self._row

    def add(self, track_id: int, xy_m: tuple[float, float], cov_m2: np.ndarray, t_s: float) -> None:
        """Start (or restart) the filter of ``track_id`` at rest at ``xy_m``."""
        row = self._row.get(track_id)
        if row is None:
            if self._free:
                row = self._free.pop()
            else:
                row = self.x.shape[0]
                grow = max(8, row)
                self.x = np.concatenate([self.x, np.zeros((grow, 4))])
                self.p = np.concatenate([self.p, np.zeros((grow, 4, 4))])
                self.t_s = np.concatenate([self.t_s, np.full(grow, np.inf)])
                self._free = list(range(row + grow - 1, row, -1))
            self._row[track_id] = row
        self.x[row] = (xy_m[0], 0.0, xy_m[1], 0.0)
        p = np.zeros((4, 4))
        p[0, 0], p[2, 2], p[0, 2], p[2, 0] = cov_m2[0, 0], cov_m2[1, 1], cov_m2[0, 1], cov_m2[1, 0]
        p[1, 1] = p[3, 3] = self.speed_var
        self.p[row] = p
        self.t_s[row] = t_s

    def remove(self, track_id: int) -> None:
        row = self._row.pop(track_id, None)
        if row is not None:
            self.t_s[row] = np.inf
            self._free.append(row)

    def copy(self, src_id: int, dst_id: int) -> None:
        """Give ``dst_id`` the filter state of ``src_id`` (a track folded into another)."""
        a, b = self._row[src_id], self._row[dst_id]
        self.x[b], self.p[b], self.t_s[b] = self.x[a], self.p[a], self.t_s[a]

    def rows(self, track_ids: list[int]) -> np.ndarray:
        return np.fromiter((self._row[t] for t in track_ids), dtype=np.intp, count=len(track_ids))

    def predict_to(self, t_s: float) -> None:
        """Advance every filter whose time is before ``t_s`` to ``t_s``."""
        dt = t_s - self.t_s
        r = np.flatnonzero((dt > 0.0) & np.isfinite(dt))
        if r.size == 0:
            return
        d = dt[r]
        x, p = self.x[r], self.p[r]
        # x' = F x with F = [[1, dt], [0, 1]] per axis
        x[:, 0] += d * x[:, 1]
        x[:, 2] += d * x[:, 3]
        # P' = F P F^T + Q, F block-diagonal: column then row operations
        p[:, :, 0] += d[:, None] * p[:, :, 1]
        p[:, :, 2] += d[:, None] * p[:, :, 3]
        p[:, 0, :] += d[:, None] * p[:, 1, :]
        p[:, 2, :] += d[:, None] * p[:, 3, :]
        q = self.accel_var
        d2 = d * d
        q00, q01, q11 = 0.25 * d2 * d2 * q, 0.5 * d2 * d * q, d2 * q
        for a, b in ((0, 1), (2, 3)):
            p[:, a, a] += q00
            p[:, a, b] += q01
            p[:, b, a] += q01
            p[:, b, b] += q11
        self.x[r], self.p[r] = x, p
        self.t_s[r] = t_s

    def update(self, track_ids: list[int], z_m: np.ndarray, r_m2: np.ndarray) -> None:
        """Correct the filters of ``track_ids`` with positions ``z_m`` (M, 2) of covariance
        ``r_m2`` (M, 2, 2), at the filters' current times."""
        if not track_ids:
            return
        r = self.rows(track_ids)
        x, p = self.x[r], self.p[r]
        pos = [0, 2]
        y = z_m - x[:, pos]  # innovation (M, 2)
        ph = p[:, :, pos]  # P H^T (M, 4, 2)
        s = ph[:, pos, :] + r_m2  # H P H^T + R (M, 2, 2)
        det = s[:, 0, 0] * s[:, 1, 1] - s[:, 0, 1] * s[:, 1, 0]
        s_inv = np.empty_like(s)
        s_inv[:, 0, 0], s_inv[:, 1, 1] = s[:, 1, 1] / det, s[:, 0, 0] / det
        s_inv[:, 0, 1], s_inv[:, 1, 0] = -s[:, 0, 1] / det, -s[:, 1, 0] / det
        k = ph @ s_inv  # (M, 4, 2)
        x += np.einsum("mij,mj->mi", k, y)
        p -= k @ p[:, pos, :]
        p = 0.5 * (p + p.transpose(0, 2, 1))
        speed = np.hypot(x[:, 1], x[:, 3])
        fast = speed > MAX_SPEED_MPS
        if fast.any():
            scale = MAX_SPEED_MPS / speed[fast]
            x[fast, 1] *= scale
            x[fast, 3] *= scale
        self.x[r], self.p[r] = x, p

    def damp_velocity(self, track_ids: list[int], factor: float) -> None:
        r = self.rows(track_ids)
        self.x[r, 1] *= factor
        self.x[r, 3] *= factor

    def state(self, track_ids: list[int]) -> tuple[np.ndarray, np.ndarray]:
        """Copies of the states (T, 4) and covariances (T, 4, 4) of ``track_ids``."""
        r = self.rows(track_ids)
        return self.x[r], self.p[r]

    def xy_m(self, track_ids: list[int]) -> np.ndarray:
        """Positions (T, 2) [m]."""
        return self.x[self.rows(track_ids)][:, [0, 2]]

    def velocity_mps(self, track_ids: list[int]) -> np.ndarray:
        return self.x[self.rows(track_ids)][:, [1, 3]]

    def position_cov_m2(self, track_ids: list[int]) -> np.ndarray:
        """Position covariances (T, 2, 2) [m^2]."""
        r = self.rows(track_ids)
        return self.p[r][:, [0, 2]][:, :, [0, 2]]
