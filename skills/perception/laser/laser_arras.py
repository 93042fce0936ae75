"""The segment features of Arras, Mozos and Burgard (ICRA 2007), the baseline GDIF is compared with.

Computed for every segment of a scan at once (:class:`.laser_segments.Segments`), in the
order of :data:`ARRAS_FEATURES`: number of points; standard deviation of the points from
their centroid; mean distance from the (coordinate-wise) median; jump distance to the
preceding and to the succeeding segment (between neighbouring end points; :data:`NO_JUMP_M`
at the scan's ends); width (first to last point); linearity (sum of squared residuals of the
total-least-squares line); circularity (sum of squared residuals of the least-squares
circle) and that circle's radius; boundary length (summed point-to-point steps) and
regularity (their standard deviation); mean curvature (Menger curvature of consecutive
point triples); mean angular difference (absolute turn between consecutive steps).
Segments of fewer than three points get 0 for the circle, curvature and angle features.
"""

from __future__ import annotations

import numpy as np

from skills.perception.laser.laser_segments import Segments

ARRAS_FEATURES = (
    "points", "std_m", "median_dev_m", "jump_prev_m", "jump_next_m", "width_m",
    "linearity_m2", "circularity_m2", "radius_m", "boundary_length_m",
    "boundary_regularity_m", "mean_curvature_per_m", "mean_angle_diff_rad",
)  # fmt: skip
NO_JUMP_M = 10.0
"""Jump distance recorded where a segment has no neighbour (the scan's first or last) [m]."""


def _per(owner: np.ndarray, values: np.ndarray, count: int) -> np.ndarray:
    return np.bincount(owner, weights=values, minlength=count)


def arras_features(seg: Segments) -> tuple[np.ndarray, np.ndarray]:
    """Features ``(s, 13)`` (see the module docstring) and centroids ``(s, 2)`` [m]."""
    s = seg.count
    if s == 0:
        return np.zeros((0, len(ARRAS_FEATURES))), np.zeros((0, 2))
    xy, start, stop = seg.xy, seg.start, seg.stop
    m = (stop - start).astype(np.float64)
    own = seg.owner
    x, y = xy[:, 0], xy[:, 1]
    cx, cy = _per(own, x, s) / m, _per(own, y, s) / m
    dx, dy = x - cx[own], y - cy[own]
    sq = dx * dx + dy * dy
    std = np.sqrt(_per(own, sq, s) / np.maximum(m - 1.0, 1.0))

    lo, hi = start + (stop - start - 1) // 2, start + (stop - start) // 2
    xs = x[np.lexsort((x, own))]
    ys = y[np.lexsort((y, own))]
    mx, my = 0.5 * (xs[lo] + xs[hi]), 0.5 * (ys[lo] + ys[hi])
    med_dev = _per(own, np.hypot(x - mx[own], y - my[own]), s) / m

    first, last = xy[start], xy[stop - 1]
    gap = np.hypot(*(first[1:] - last[:-1]).T)
    jump_prev = np.r_[NO_JUMP_M, gap]
    jump_next = np.r_[gap, NO_JUMP_M]
    width = np.hypot(*(last - first).T)

    sxx, syy, sxy = _per(own, dx * dx, s), _per(own, dy * dy, s), _per(own, dx * dy, s)
    tr, det = sxx + syy, sxx * syy - sxy * sxy
    linearity = np.maximum(0.5 * tr - np.sqrt(np.maximum(0.25 * tr * tr - det, 0.0)), 0.0)

    # Kasa circle in centred coordinates: [2dx 2dy 1] [a b c]^T = dx^2 + dy^2
    ones = np.ones_like(dx)
    cols = (2.0 * dx, 2.0 * dy, ones)
    ata = np.empty((s, 3, 3))
    atb = np.empty((s, 3))
    for p in range(3):
        atb[:, p] = _per(own, cols[p] * sq, s)
        for q in range(p, 3):
            ata[:, p, q] = ata[:, q, p] = _per(own, cols[p] * cols[q], s)
    circle = m >= 3
    ata[~circle] = np.eye(3)
    atb[~circle] = 0.0
    scale = np.maximum(np.abs(ata).max(axis=(1, 2)), 1e-300)
    ata += (1e-12 * scale)[:, None, None] * np.eye(3)
    sol = np.linalg.solve(ata, atb[:, :, None])[:, :, 0]
    radius = np.sqrt(np.maximum(sol[:, 2] + sol[:, 0] ** 2 + sol[:, 1] ** 2, 0.0))
    res = radius[own] - np.hypot(dx - sol[own, 0], dy - sol[own, 1])
    circularity = _per(own, res * res, s)
    radius[~circle] = 0.0
    circularity[~circle] = 0.0

    step_xy = np.diff(xy, axis=0)
    step = np.hypot(*step_xy.T)
    same = own[1:] == own[:-1]
    so = own[1:][same]
    n_steps = np.maximum(m - 1.0, 1.0)
    length = _per(so, step[same], s)
    mean_step = length / n_steps
    regularity = np.sqrt(np.maximum(_per(so, step[same] ** 2, s) / n_steps - mean_step**2, 0.0))

    tri = same[1:] & same[:-1]  # (q-1, q, q+1) all in one segment, q = 1..m-2
    to = own[1:-1][tri]
    u, v = step_xy[:-1][tri], step_xy[1:][tri]
    lu, lv = step[:-1][tri], step[1:][tri]
    cross = u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]
    dot = (u * v).sum(axis=1)
    chord = np.hypot(*(u + v).T)
    with np.errstate(divide="ignore", invalid="ignore"):
        curv = np.where(lu * lv * chord > 0, 2.0 * np.abs(cross) / (lu * lv * chord), 0.0)
    turn = np.abs(np.arctan2(cross, dot))
    n_tri = np.maximum(m - 2.0, 1.0)
    curvature = _per(to, curv, s) / n_tri
    angle = _per(to, turn, s) / n_tri

    feats = np.column_stack([
        m, std, med_dev, jump_prev, jump_next, width, linearity, circularity, radius,
        length, regularity, curvature, angle,
    ])  # fmt: skip
    return feats, np.column_stack([cx, cy])
