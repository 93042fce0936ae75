"""Context features of each segment of a scan: its range, its edges and its neighbours.

A single segment's shape says little at range or beside furniture (a chair leg is as round
as a person's), so each segment also gets, in the order of :data:`CONTEXT_FEATURES`: the
range of its centroid; the invalid beams (no return, error codes) just before and just after
it (capped at :data:`MAX_GAP_BEAMS`); the range step to the valid beam before and after it
(positive: the neighbour is farther; :data:`NO_NEIGHBOUR_M` at the scan's ends); the
centroid distance to the nearest other segment, that segment's width (first to last point)
and number of points; the number of other segments within :data:`NEAR_M`; the distance to
the second nearest segment. Issue 11 measured that neighbour features matter (a boosted
classifier on Arras-like shape features plus the nearest segment's distance, width and size:
max F1 0.61 against well under half without).
"""

from __future__ import annotations

import numpy as np

from skills.perception.laser.laser_segments import Segments

CONTEXT_FEATURES = (
    "range_m", "invalid_before", "invalid_after", "step_before_m", "step_after_m",
    "nearest_m", "nearest_width_m", "nearest_points", "within_1m", "second_nearest_m",
)  # fmt: skip
MAX_GAP_BEAMS = 50
NO_NEIGHBOUR_M = 10.0
NEAR_M = 1.0


def context_features(seg: Segments, ranges_m: np.ndarray) -> np.ndarray:
    """Features ``(s, 10)`` of every segment (see the module docstring); ``ranges_m`` the
    scan's ranges ``(N,)`` the segments were cut from."""
    s = seg.count
    out = np.zeros((s, len(CONTEXT_FEATURES)))
    if s == 0:
        return out
    r = np.asarray(ranges_m, dtype=np.float64)
    beams, start, stop = seg.beams, seg.start, seg.stop
    m = (stop - start).astype(np.float64)
    own = seg.owner
    cx = np.bincount(own, weights=seg.xy[:, 0], minlength=s) / m
    cy = np.bincount(own, weights=seg.xy[:, 1], minlength=s) / m
    first_b, last_b = beams[start], beams[stop - 1]
    prev_b = np.r_[-1, beams[stop[:-1] - 1]]  # last valid beam before each segment
    next_b = np.r_[beams[start[1:]], r.shape[0]]
    out[:, 0] = np.hypot(cx, cy)
    out[:, 1] = np.minimum(first_b - prev_b - 1, MAX_GAP_BEAMS)
    out[:, 2] = np.minimum(next_b - last_b - 1, MAX_GAP_BEAMS)
    step_b = np.full(s, NO_NEIGHBOUR_M)
    step_a = np.full(s, NO_NEIGHBOUR_M)
    step_b[1:] = r[prev_b[1:]] - r[first_b[1:]]
    step_a[:-1] = r[next_b[:-1]] - r[last_b[:-1]]
    out[:, 3] = np.clip(step_b, -NO_NEIGHBOUR_M, NO_NEIGHBOUR_M)
    out[:, 4] = np.clip(step_a, -NO_NEIGHBOUR_M, NO_NEIGHBOUR_M)
    first, last = seg.xy[start], seg.xy[stop - 1]
    width = np.hypot(*(last - first).T)
    d = np.hypot(cx[:, None] - cx[None, :], cy[:, None] - cy[None, :])
    np.fill_diagonal(d, np.inf)
    order = np.argsort(d, axis=1)
    rows = np.arange(s)
    if s > 1:
        nn = order[:, 0]
        out[:, 5] = d[rows, nn]
        out[:, 6] = width[nn]
        out[:, 7] = m[nn]
    else:
        out[:, 5] = NO_NEIGHBOUR_M
        out[:, 6] = width
        out[:, 7] = m
    out[:, 8] = (d < NEAR_M).sum(axis=1)
    out[:, 9] = d[rows, order[:, 1]] if s > 2 else NO_NEIGHBOUR_M
    return out
