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

import functools
import itertools
import math
from dataclasses import dataclass

import numpy as np

from skills.perception.camera.body3d import Body3D, finite_median

MAX_TILT_DEG = 60.0
"""Steepest display plane considered (angle from facing the camera) [deg]."""
RELIEF_MIN_CONFIDENCE = 0.3
"""Parts weaker than this are left out of the relief."""
OUTLIER_M = 0.12
TRIM_FROM = 4
"""Parts further than OUTLIER_M from the plane most parts agree on are left out if at least
TRIM_FROM parts remain (:func:`plane_parts`)."""

DEPTH_NOISE_PER_M = 1.5e-3
"""Depth noise of a structured-light RGB-D sensor, sigma = k z^2 [m / m^2]."""


@dataclass(frozen=True, slots=True)
class FlatFilter:
    """Thresholds of the relief test: a candidate is flat when its relief is below
    ``min_relief_m + noise_ratio * depth_noise_per_m * z^2`` at its range ``z`` [m], and, where
    the surround beside the body has depth, when that surround lies on the body's plane."""

    min_relief_m: float = 0.005
    noise_ratio: float = 0.3
    depth_noise_per_m: float = DEPTH_NOISE_PER_M
    min_parts: int = 6
    max_gap_m: float = 0.07
    gap_noise_sigmas: float = 3.0
    relief_factor: float = 3.0
    min_parts_surround: int = 4
    min_surround_points: int = 3
    """With fewer surround points than this (one or two with a reading) the relief must be
    below the threshold itself, not ``relief_factor`` times it: one point is weak evidence (a
    real person 4.4 m away, relief 2.7 times the threshold, whose one surround side read a
    neighbour, was called flat)."""
    max_side_gap_m: float = 0.3
    """One side of the surround (left, right or above) this far behind the body's plane is
    the room behind a real person, whatever the other sides read (a hand or a neighbour at
    the body's depth on one side; a TV's bezel a few cm before the wall is well within it)."""

    def max_gap_at(self, range_m: float) -> float:
        """The surround gap [m] below which the surround lies on the body's plane at range
        ``range_m``: ``max_gap_m`` plus ``gap_noise_sigmas`` times the sensor's depth noise."""
        return self.max_gap_m + self.gap_noise_sigmas * self.depth_noise_per_m * range_m**2

    def threshold_m(self, range_m: float) -> float:
        return self.min_relief_m + self.noise_ratio * self.depth_noise_per_m * range_m**2

    def is_flat(
        self,
        body: Body3D,
        surround_gap_m: float = float("nan"),
        side_gap_m: float = float("nan"),
        surround_points: int = 3,
    ) -> bool:
        """True if ``body`` looks like a picture.

        With the surround's gap (:func:`surround_gaps_m`, finite): flat when the surround lies
        on the body's plane (gap below :meth:`max_gap_at`: a picture's or a screen's surround is the
        picture, the screen or the wall), no side of it (``side_gap_m``, the largest side's
        gap) lies ``max_side_gap_m`` behind, and the relief is below ``relief_factor`` times
        the threshold, on at least ``min_parts_surround`` parts (two cues agreeing need fewer
        parts; with fewer than ``min_surround_points`` surround points, below the threshold).
        Without it (holes, the image's edge): the relief alone, below the threshold on at
        least ``min_parts`` parts. A candidate with too few parts is not called flat. The parts
        counted are those the relief was measured on (outliers left out)."""
        relief, parts = plane_parts(body)
        n = int(parts.sum())
        return self._decide(
            body.range_m, n, relief, surround_gap_m, side_gap_m, surround_points
        )  # fmt: skip

    def _decide(
        self,
        range_m: float,
        n: int,
        relief: float,
        surround_gap_m: float,
        side_gap_m: float,
        surround_points: int,
    ) -> bool:
        """:meth:`is_flat` on a body's range, number of relief parts, relief and gaps."""
        if side_gap_m >= self.max_side_gap_m:
            return False
        if math.isfinite(surround_gap_m):
            if n < self.min_parts_surround or surround_gap_m >= self.max_gap_at(range_m):
                return False
            factor = self.relief_factor if surround_points >= self.min_surround_points else 1.0
            return math.isfinite(relief) and relief < factor * self.threshold_m(range_m)
        if n < self.min_parts or math.isnan(relief):
            return False
        return relief < self.threshold_m(range_m)

    def is_flat_in(
        self,
        body: Body3D,
        keypoints: np.ndarray,
        depth_m: np.ndarray,
        fx_px: float,
    ) -> bool:
        """:meth:`is_flat` with the surround read from the depth image ``(H, W)`` [m] only when
        the relief could make the candidate flat (most real people's relief is far above it,
        and the surround costs about four times the relief)."""
        if int(_relief_parts(body).sum()) < min(self.min_parts, self.min_parts_surround):
            return False
        relief, parts = plane_parts(body)
        if not relief < self.relief_factor * self.threshold_m(body.range_m):
            return False
        gap, side, points = surround_gaps_m(body, keypoints, depth_m, fx_px, parts)
        return self._decide(body.range_m, int(parts.sum()), relief, gap, side, points)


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
    x, y, zc = (pts - pts.sum(axis=0) / pts.shape[0]).T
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


@functools.cache
def _triples(n: int) -> np.ndarray:
    return np.array(list(itertools.combinations(range(n), 3)), dtype=np.intp).reshape(-1, 3)


def _consensus(pts: np.ndarray, limit: float) -> np.ndarray:
    """The points (N,) of ``pts`` (N, 3) within :data:`OUTLIER_M` of the plane through three
    of them (slopes within ``limit``) that has the most such points, ties to the smallest
    median distance: every triple is tried (N <= 18), so up to half the parts may be wrong
    (a least-squares plane tilts toward a part a metre off, hides it, and puts good parts
    beyond the limit instead)."""
    tri = pts[_triples(pts.shape[0])]  # (T, 3, 3)
    d1, d2 = tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]
    normal = np.cross(d1, d2)
    ok = np.abs(normal[:, 2]) > 1e-9
    nz = np.where(ok, normal[:, 2], 1.0)
    b, c = -normal[:, 0] / nz, -normal[:, 1] / nz
    ok &= (np.abs(b) <= limit) & (np.abs(c) <= limit)
    if not ok.any():
        return np.ones(pts.shape[0], dtype=bool)
    tri, b, c = tri[ok], b[ok], c[ok]
    p0 = tri[:, 0]
    dist = np.abs(
        pts[None, :, 2] - p0[:, None, 2]
        - b[:, None] * (pts[None, :, 0] - p0[:, None, 0])
        - c[:, None] * (pts[None, :, 1] - p0[:, None, 1])
    )  # fmt: skip
    count = (dist <= OUTLIER_M).sum(axis=1)
    med = np.median(dist, axis=1)
    best = np.lexsort((med, -count))[0]
    return dist[best] <= OUTLIER_M


def depth_relief_m(body: Body3D, max_tilt_deg: float = MAX_TILT_DEG) -> float:
    """Standard deviation [m] of the parts' depths about their best plane with slopes
    ``|dz/dx|, |dz/dy| <= tan(max_tilt_deg)`` (``nan`` with fewer than 3 parts), over the
    parts :func:`plane_parts` keeps."""
    return plane_parts(body, max_tilt_deg)[0]


def plane_parts(body: Body3D, max_tilt_deg: float = MAX_TILT_DEG) -> tuple[float, np.ndarray]:
    """(relief [m], the parts (18,) it was measured on): the relief parts less the outliers.
    When a part lies further than :data:`OUTLIER_M` from the least-squares plane, the
    outliers are left out and the plane refitted: a picture partly
    hidden by someone in front of it stays flat (its hidden parts, and those whose depth
    window caught the nearer person's edge, read that person), while a body's own relief is
    well within that distance of any plane through it. The parts kept are those near the
    plane most parts agree on (:func:`_consensus`), if at least :data:`TRIM_FROM`."""
    sel = _relief_parts(body)
    idx = np.flatnonzero(sel)
    if idx.size < 3:
        return float("nan"), sel
    limit = math.tan(math.radians(max_tilt_deg))
    pts = body.optical_m[idx]
    resid = _plane_residuals(pts, limit)
    if idx.size > TRIM_FROM and float(np.abs(resid).max()) > OUTLIER_M:
        keep = _consensus(pts, limit)
        if TRIM_FROM <= int(keep.sum()) < idx.size:
            idx, pts = idx[keep], pts[keep]
            resid = _plane_residuals(pts, limit)
    if idx.size < sel.sum():
        sel = np.zeros_like(sel)
        sel[idx] = True
    return math.sqrt(float(resid @ resid) / resid.size), sel


SURROUND_M = 0.25
"""The surround is read this far [m] beside the body's outermost parts (left and right, at the
rows of its parts) and above its highest part."""
NEARER_M = 0.1
"""Surround points more than this nearer than the body's plane (someone or something in front
of the surround) are left out of the gap."""
_SURROUND_HALF_PX = 2


def surround_gap_m(
    body: Body3D,
    keypoints: np.ndarray,
    depth_m: np.ndarray,
    fx_px: float,
    parts: np.ndarray | None = None,
) -> float:
    """The overall gap of :func:`surround_gaps_m` [m]."""
    return surround_gaps_m(body, keypoints, depth_m, fx_px, parts)[0]


def surround_gaps_m(
    body: Body3D,
    keypoints: np.ndarray,
    depth_m: np.ndarray,
    fx_px: float,
    parts: np.ndarray | None = None,
) -> tuple[float, float, int]:
    """(gap, largest side's gap [m], number of surround points they were read on).

    The gap is the median depth of what lies beside the body beyond the body's own depth
    there (the least-squares plane of the parts' depths over their pixels, extended
    sideways): about 0 for a person on a picture or a TV, whose surround is the picture, the
    screen or the wall they hang on; the gap to the wall or furniture behind for a real
    person. The side's gap is the same median over the points of one side (left, right,
    above), the largest of those: a real person whose probes on one side hit their own hand
    or a neighbour still shows the room behind on another. Points more than
    :data:`NEARER_M` nearer than the plane (someone in front) are left out; ``nan`` when no
    surround point has a depth reading (holes, the image's edge) or lies behind. The body's
    plane is fitted on ``parts`` (18,) (default: :func:`plane_parts`' outliers left out)."""
    nan2 = (float("nan"), float("nan"), 0)
    sel = plane_parts(body)[1] if parts is None else parts
    if int(sel.sum()) < 3:
        return nan2
    pts = body.optical_m[sel]
    uv = keypoints[sel, :2]
    z_body = body.range_m
    if not (math.isfinite(z_body) and z_body > 0):
        return nan2
    margin_px = fx_px * SURROUND_M / z_body
    h, w = depth_m.shape
    n = uv.shape[0]
    pu = np.empty(2 * n + 1)
    pv = np.empty(2 * n + 1)
    pu[:n], pu[n : 2 * n] = uv[:, 0].min() - margin_px, uv[:, 0].max() + margin_px
    pv[:n], pv[n : 2 * n] = uv[:, 1], uv[:, 1]
    side = np.repeat(np.array([0, 1, 2]), (n, n, 1))
    top = int(np.argmin(uv[:, 1]))
    pu[-1], pv[-1] = uv[top, 0], uv[top, 1] - margin_px
    r = _SURROUND_HALF_PX
    ui, vi = np.rint(pu).astype(np.intp), np.rint(pv).astype(np.intp)
    inside = (ui >= r) & (ui < w - r) & (vi >= r) & (vi < h - r)
    if not inside.any():
        return nan2
    ui, vi, pu, pv, side = ui[inside], vi[inside], pu[inside], pv[inside], side[inside]
    off = np.arange(-r, r + 1)
    win = depth_m[
        vi[:, None, None] + off[None, :, None], ui[:, None, None] + off[None, None, :]
    ].reshape(ui.size, -1)
    k = np.isfinite(win).sum(axis=1)
    seen = k > 0
    if not seen.any():
        return nan2
    srt = np.sort(win[seen], axis=1)  # nan last: the median of each window's readings
    z_probe = srt[np.arange(srt.shape[0]), (k[seen] - 1) // 2]
    # The body's plane z = a + b u + c v through its parts (least squares, 2 x 2 normal
    # equations on centred pixels; a line of parts in the image: its slope only).
    um, vm = (float(m) for m in uv.sum(axis=0) / n)
    zm = float(pts[:, 2].sum() / n)
    x, y, zc = uv[:, 0] - um, uv[:, 1] - vm, pts[:, 2] - zm
    sxx, syy, sxy, sxz, syz = float(x @ x), float(y @ y), float(x @ y), float(x @ zc), float(y @ zc)
    det = sxx * syy - sxy * sxy
    if abs(det) > 1e-9 * max(sxx * syy, 1e-12):
        b, c = (syy * sxz - sxy * syz) / det, (sxx * syz - sxy * sxz) / det
    else:
        b, c = (sxz / sxx if sxx > 1e-12 else 0.0), 0.0
    gaps = z_probe - (zm + b * (pu[seen] - um) + c * (pv[seen] - vm))
    back = gaps > -NEARER_M  # what is nearer (someone beside) tells nothing
    if not back.any():
        return nan2
    side = side[seen][back]
    gaps = gaps[back]
    sides = [finite_median(gaps[side == k]) for k in range(3) if (side == k).any()]
    return finite_median(gaps), max(sides), int(gaps.size)
