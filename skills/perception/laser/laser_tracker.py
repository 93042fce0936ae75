"""Multi-person tracking of laser person hypotheses: constant-velocity Kalman filters, a
Mahalanobis gate and optimal (Hungarian) assignment.

Each track holds the state ``(x, y, vx, vy)`` in the scanner frame [m, m/s] and its
covariance; all tracks are predicted at once (batched numpy). Per scan the hypotheses
(positions ``(k, 2)`` [m], scores ``(k,)``) are assigned to the predicted tracks by
:func:`world_model.assignment.gated_assignment` on the squared Mahalanobis distance of the
innovation, gated at :data:`GATE_CHI2` (chi-square with 2 degrees of freedom at p = 0.99).
An assigned track is corrected and its score follows the hypotheses' scores (exponential
average, :data:`SCORE_ALPHA`); an unassigned hypothesis scoring at least ``birth_score``
starts a track; a track unseen for more than :data:`FORGET_S` is dropped. Tracks are
reported once seen in :data:`CONFIRM_HITS` scans and
while unseen for at most :data:`REPORT_UNSEEN_S` (a person briefly hidden, or missed by the
detector, keeps its track).

Noise: white acceleration of :data:`ACCEL_STD_MPS2` (people change pace and turn within a
step), measurement noise :data:`MEAS_STD_M` (a leg pair's centre jitters by the gait).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from world_model.assignment import gated_assignment

ACCEL_STD_MPS2 = 2.0
MEAS_STD_M = 0.1
INIT_SPEED_STD_MPS = 1.0
GATE_CHI2 = 9.21
"""Squared Mahalanobis gate (chi-square, 2 dof, p = 0.99)."""
SCORE_ALPHA = 0.3
"""Weight of the newest hypothesis' score in a track's score."""
CONFIRM_HITS = 2
FORGET_S = 1.0
REPORT_UNSEEN_S = 0.5
MAX_DT_S = 2.0


@dataclass(frozen=True, slots=True)
class TrackReport:
    """Tracks reported at one scan: ``ids`` ``(t,)``, positions ``xy_m`` ``(t, 2)``,
    velocities ``v_mps`` ``(t, 2)``, ``scores`` ``(t,)`` and position covariances ``cov``
    ``(t, 2, 2)``."""

    ids: np.ndarray
    xy_m: np.ndarray
    v_mps: np.ndarray
    scores: np.ndarray
    cov: np.ndarray


class LaserTracker:
    """Tracks person hypotheses over scans; :meth:`step` per scan in time order."""

    def __init__(self, birth_score: float = -np.inf, gate_chi2: float = GATE_CHI2) -> None:
        self.birth_score = float(birth_score)
        self.gate_chi2 = float(gate_chi2)
        self.x = np.zeros((0, 4))
        self.p = np.zeros((0, 4, 4))
        self.ids = np.zeros(0, dtype=np.int64)
        self.score = np.zeros(0)
        self.hits = np.zeros(0, dtype=np.int64)
        self.last_seen_s = np.zeros(0)
        self.t_s: float | None = None
        self._next_id = 1

    def _predict(self, dt: float) -> None:
        f = np.eye(4)
        f[0, 2] = f[1, 3] = dt
        q1 = ACCEL_STD_MPS2**2 * np.array([[dt**4 / 4, dt**3 / 2], [dt**3 / 2, dt**2]])
        q = np.zeros((4, 4))
        q[np.ix_([0, 2], [0, 2])] = q1
        q[np.ix_([1, 3], [1, 3])] = q1
        self.x = self.x @ f.T
        self.p = f @ self.p @ f.T + q

    def step(self, stamp_s: float, xy_m: np.ndarray, scores: np.ndarray) -> TrackReport:
        """Predict to ``stamp_s``, assign, correct, start and drop tracks; the report."""
        z = np.asarray(xy_m, dtype=np.float64).reshape(-1, 2)
        sc = np.asarray(scores, dtype=np.float64).reshape(-1)
        if sc.shape[0] != z.shape[0]:
            raise ValueError(f"{z.shape[0]} positions but {sc.shape[0]} scores")
        dt = 0.0 if self.t_s is None else float(stamp_s) - self.t_s
        if dt < 0:
            raise ValueError(f"scan at {stamp_s} s is older than the last one ({self.t_s} s)")
        self.t_s = float(stamp_s)
        if self.x.shape[0]:
            self._predict(min(dt, MAX_DT_S))
        r = MEAS_STD_M**2 * np.eye(2)
        s = self.p[:, :2, :2] + r  # innovation covariance (t, 2, 2)
        pairs: list[tuple[int, int]] = []
        if self.x.shape[0] and z.shape[0]:
            s_inv = np.linalg.inv(s)
            nu = z[None, :, :] - self.x[:, None, :2]  # (t, k, 2)
            d2 = np.einsum("tki,tij,tkj->tk", nu, s_inv, nu)
            pairs = gated_assignment(d2, self.gate_chi2)
        if pairs:
            ti = np.array([p[0] for p in pairs])
            zi = np.array([p[1] for p in pairs])
            pt = self.p[ti]
            k = pt[:, :, :2] @ np.linalg.inv(s[ti])  # gain (a, 4, 2)
            nu = z[zi] - self.x[ti, :2]
            self.x[ti] = self.x[ti] + np.einsum("aij,aj->ai", k, nu)
            ikh = np.eye(4)[None] - k @ np.eye(4)[None, :2, :]
            self.p[ti] = ikh @ pt @ ikh.transpose(0, 2, 1) + k @ r @ k.transpose(0, 2, 1)
            self.score[ti] = (1 - SCORE_ALPHA) * self.score[ti] + SCORE_ALPHA * sc[zi]
            self.hits[ti] += 1
            self.last_seen_s[ti] = self.t_s
        used = np.zeros(z.shape[0], dtype=bool)
        used[[p[1] for p in pairs]] = True
        born = np.flatnonzero(~used & (sc >= self.birth_score))
        if born.shape[0]:
            nb = born.shape[0]
            p0 = np.zeros((nb, 4, 4))
            p0[:, 0, 0] = p0[:, 1, 1] = MEAS_STD_M**2
            p0[:, 2, 2] = p0[:, 3, 3] = INIT_SPEED_STD_MPS**2
            self.x = np.vstack([self.x, np.c_[z[born], np.zeros((nb, 2))]])
            self.p = np.concatenate([self.p, p0])
            self.ids = np.r_[self.ids, np.arange(self._next_id, self._next_id + nb)]
            self._next_id += nb
            self.score = np.r_[self.score, sc[born]]
            self.hits = np.r_[self.hits, np.ones(nb, dtype=np.int64)]
            self.last_seen_s = np.r_[self.last_seen_s, np.full(nb, self.t_s)]
        keep = self.t_s - self.last_seen_s <= FORGET_S
        if not keep.all():
            self.x, self.p, self.ids = self.x[keep], self.p[keep], self.ids[keep]
            self.score, self.hits = self.score[keep], self.hits[keep]
            self.last_seen_s = self.last_seen_s[keep]
        rep = (self.hits >= CONFIRM_HITS) & (self.t_s - self.last_seen_s <= REPORT_UNSEEN_S)
        return TrackReport(self.ids[rep].copy(), self.x[rep, :2].copy(), self.x[rep, 2:].copy(),
                           self.score[rep].copy(), self.p[rep, :2, :2].copy())  # fmt: skip
