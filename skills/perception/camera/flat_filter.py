"""The flat-"person" test (seed 001, section 2.2.1): pictures and TVs have no depth relief.

Seed 001 computes the variance of the depth values of a candidate's body parts and rejects
candidates below a minimum: a photograph, a painting or a person on a TV is detected by the
pose network like anyone else, but its parts all lie on one plane. Here the relief is the
standard deviation of the parts' depths about the best plane ``z = a + b x + c y`` through
them (optical frame), with the plane's slopes limited to :data:`MAX_TILT_DEG` from
frontal, so that a picture seen obliquely (whose plain depth spread grows with the angle) is
still flat, while a person seen from the side (whose parts are nearly coplanar with the line
of sight, not with a picture's plane) is not. The minimum relief grows with the sensor's depth
noise at the candidate's range: ``min_relief_m + noise_ratio * depth_noise_per_m * z^2``
(the ratio is below 1 because each part's depth is the median of a window, which averages the
per-pixel noise down).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from skills.perception.camera.body3d import Body3D

MAX_TILT_DEG = 60.0
"""Steepest display plane considered (angle from facing the camera) [deg]."""
RELIEF_MIN_CONFIDENCE = 0.3
"""Parts weaker than this are left out of the relief."""
OUTLIER_M = 0.12
TRIM_FROM = 6
"""Parts further than OUTLIER_M from the plane are left out if TRIM_FROM parts remain."""
DEPTH_NOISE_PER_M = 1.5e-3
"""Depth noise of a structured-light RGB-D sensor, sigma = k z^2 [m / m^2]."""


@dataclass(frozen=True, slots=True)
class FlatFilter:
    """Thresholds of the relief test: a candidate is flat when its relief is below
    ``min_relief_m + noise_ratio * depth_noise_per_m * z^2`` at its range ``z`` [m]."""

    min_relief_m: float = 0.005
    noise_ratio: float = 0.3
    depth_noise_per_m: float = DEPTH_NOISE_PER_M
    min_parts: int = 6

    def threshold_m(self, range_m: float) -> float:
        return self.min_relief_m + self.noise_ratio * self.depth_noise_per_m * range_m**2

    def is_flat(self, body: Body3D) -> bool:
        """True if ``body`` looks like a picture (too little relief); a candidate with fewer
        than ``min_parts`` parts with depth cannot be told and is not called flat."""
        if int(_relief_parts(body).sum()) < self.min_parts:
            return False
        relief = depth_relief_m(body)
        if math.isnan(relief):
            return False
        return relief < self.threshold_m(body.range_m)


def depth_spread_m(body: Body3D) -> float:
    """Seed 001's plain statistic: the standard deviation of the parts' depths [m]."""
    z = body.optical_m[body.inliers, 2]
    return float(np.std(z)) if z.size >= 2 else float("nan")


def _relief_parts(body: Body3D) -> np.ndarray:
    """The parts the relief is measured on: inliers seen with at least
    :data:`RELIEF_MIN_CONFIDENCE` (a pose network's weak guesses at hidden joints take the
    depth of whatever hides them)."""
    return body.inliers & (body.confidence >= RELIEF_MIN_CONFIDENCE)


def _plane_residuals(pts: np.ndarray, limit: float) -> np.ndarray:
    """Residuals of ``z`` about the least-squares plane ``z = a + b x + c y`` through ``pts``
    (N, 3), its slopes clipped to ``limit`` (2 x 2 normal equations: no lstsq overhead)."""
    x = pts[:, 0] - pts[:, 0].mean()
    y = pts[:, 1] - pts[:, 1].mean()
    zc = pts[:, 2] - pts[:, 2].mean()
    sxx, syy, sxy = float(x @ x), float(y @ y), float(x @ y)
    sxz, syz = float(x @ zc), float(y @ zc)
    det = sxx * syy - sxy * sxy
    if abs(det) > 1e-12:
        b = (syy * sxz - sxy * syz) / det
        c = (sxx * syz - sxy * sxz) / det
    else:  # the points lie on a line in the image: only the slope along it is defined
        b = sxz / sxx if sxx > 1e-12 else 0.0
        c = syz / syy if syy > 1e-12 and sxx <= 1e-12 else 0.0
    b, c = min(max(b, -limit), limit), min(max(c, -limit), limit)
    resid = zc - b * x - c * y
    return resid - resid.mean()


def depth_relief_m(body: Body3D, max_tilt_deg: float = MAX_TILT_DEG) -> float:
    """Standard deviation [m] of the parts' depths about their best plane with slopes
    ``|dz/dx|, |dz/dy| <= tan(max_tilt_deg)`` (``nan`` with fewer than 3 parts). Parts
    further than :data:`OUTLIER_M` from the first plane are left out and the plane refitted,
    if at least :data:`TRIM_FROM` parts remain: a picture partly hidden by someone in front
    of it stays flat (its hidden parts read the nearer person), while a body's own relief is
    well within that distance of any plane through it."""
    pts = body.optical_m[_relief_parts(body)]
    if pts.shape[0] < 3:
        return float("nan")
    limit = math.tan(math.radians(max_tilt_deg))
    resid = _plane_residuals(pts, limit)
    keep = np.abs(resid) <= OUTLIER_M
    if keep.sum() >= TRIM_FROM and not keep.all():
        resid = _plane_residuals(pts[keep], limit)
    return float(np.sqrt(np.mean(resid**2)))
