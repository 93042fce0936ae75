"""Gated optimal assignment of laser person positions to people tracks (the pose term alone).

A laser hypothesis is a map-frame position ``z`` with a 2x2 covariance ``R`` [m, m^2] and
nothing else (no face, colour or posture), so it can be scored against a track only by the
tracker's pose term: the distance to the track's Kalman prediction ``x`` (covariance ``P``).
A pair is possible when both gates hold:

- the squared Mahalanobis distance of the innovation, ``(z - x)^T (P + R)^-1 (z - x)``, is at
  most ``gate_chi2`` (chi-square with 2 degrees of freedom: 9.21 is p = 0.99);
- the plain distance ``|z - x|`` is at most ``gate_m`` (a track unseen for a while has a
  wide ``P`` that would let the Mahalanobis gate take anything).

Among the possible pairs the cost is the plain distance [m] (as the camera's pose term: a
Mahalanobis cost would favour the track whose uncertainty grew while unseen), and the
pairs are made by :func:`world_model.assignment.gated_assignment` (``inf``: outside a gate).
"""

from __future__ import annotations

import numpy as np


def gated_distances(
    z_m: np.ndarray,
    r_m2: np.ndarray,
    pred_m: np.ndarray,
    p_m2: np.ndarray,
    gate_chi2: float,
    gate_m: float,
) -> np.ndarray:
    """(O x T) distances [m] of observations ``z_m`` (O, 2) with covariances ``r_m2``
    (O, 2, 2) to predictions ``pred_m`` (T, 2) with covariances ``p_m2`` (T, 2, 2); ``inf``
    where a gate fails."""
    z = np.asarray(z_m, dtype=np.float64).reshape(-1, 2)
    x = np.asarray(pred_m, dtype=np.float64).reshape(-1, 2)
    r = np.asarray(r_m2, dtype=np.float64).reshape(-1, 2, 2)
    p = np.asarray(p_m2, dtype=np.float64).reshape(-1, 2, 2)
    diff = z[:, None, :] - x[None, :, :]  # (O, T, 2)
    s = r[:, None] + p[None, :]  # (O, T, 2, 2): closed-form 2x2 inverse
    a, b, c, d = s[..., 0, 0], s[..., 0, 1], s[..., 1, 0], s[..., 1, 1]
    dx, dy = diff[..., 0], diff[..., 1]
    d2 = (d * dx * dx - (b + c) * dx * dy + a * dy * dy) / (a * d - b * c)
    dist = np.hypot(dx, dy)
    return np.where((d2 <= gate_chi2) & (dist <= gate_m), dist, np.inf)
