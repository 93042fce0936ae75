"""Generic distance-invariant features (GDIF) of a 2D laser scan, Weinrich et al. 2014 Sec. III-B.

From each origin point (the first beam of a segment, :mod:`.laser_segments`) a baseline of
fixed width ``w`` starts, orthogonal to the line of sight from the sensor to the baseline's
centre ``C``, and runs towards increasing beam angle. It is split into ``n`` line segments
of equal length. Every valid beam crossing the baseline gives the distance, along the beam,
from its crossing to its reflection point (positive: behind the baseline), clipped to
``[-d/2, d/2]``; per line segment the average, minimum and maximum of those distances are
the features (``3 n`` per origin: all averages, then minima, then maxima). A line segment
that no beam crosses (distant objects: less than one beam per line segment) takes the
distance interpolated, along the baseline, between the nearest crossings on either side
(one beam beyond the baseline's end is used for that). An invalid beam (no return, error
code, NaN) is never a point: it says nothing reflected along it, so it reads ``d/2`` (the
clipped far side), as a beam through free space would. (Interpolating over such beams
instead would draw a ramp from a leg's edge to whatever lies past the gap; the labelled
recordings clear the area around each person to no-returns, and that ramp was what a
classifier learned from.)

Parameters: ``w = 1.0 m`` and ``n = 15`` as in the seed. ``d``: the seed's value lost its
digits ("d = 3. m": 0.3, 1.3 or 3.0 m) and says ``w`` and ``d/2`` should exceed the largest
object to detect; a person with a walker or wheelchair is up to ~1.3 m deep, which rules
out 0.3 m (d/2 = 15 cm clips a single leg), so :data:`DEPTH_M` = 1.3 m (d/2 = 0.65 m holds a
pair of legs and a walker's frame while a wall a few metres behind stays clipped). All of
it is vectorised over the origins of a scan: cost grows with the beams under the baselines.
"""

from __future__ import annotations

import numpy as np

WIDTH_M = 1.0
"""Baseline width w [m]."""
LINE_SEGMENTS = 15
"""Line segments n per baseline."""
DEPTH_M = 1.3
"""Clipping depth d: distances are clipped to [-d/2, d/2] [m]."""


def gdif_features(
    ranges_m: np.ndarray,
    angles_rad: np.ndarray,
    valid: np.ndarray,
    origin_beams: np.ndarray,
    width_m: float = WIDTH_M,
    line_segments: int = LINE_SEGMENTS,
    depth_m: float = DEPTH_M,
) -> tuple[np.ndarray, np.ndarray]:
    """GDIF of each origin beam: features ``(s, 3 n)`` and baseline centres ``C`` ``(s, 2)``
    [m] in the scanner frame. ``angles_rad`` must increase along the scan."""
    r_all = np.asarray(ranges_m, dtype=np.float64)
    a_all = np.asarray(angles_rad, dtype=np.float64)
    ok = np.asarray(valid, dtype=bool)
    o = np.asarray(origin_beams, dtype=np.int64)
    n, half_d = int(line_segments), 0.5 * float(depth_m)
    s_count, beams = o.shape[0], r_all.shape[0]
    if s_count == 0:
        return np.zeros((0, 3 * n)), np.zeros((0, 2))
    if not ok[o].all():
        raise ValueError("every origin beam must be valid")
    inc = float(np.median(np.diff(a_all))) if beams > 1 else 1.0
    if not inc > 0:
        raise ValueError("beam angles must increase along the scan")
    w = float(width_m)
    r0 = r_all[o]
    alpha = np.arcsin(np.minimum(1.0, 0.5 * w / r0))  # half the angle the baseline spans
    psi = a_all[o] + alpha  # direction of the baseline's centre
    rho = r0 * np.cos(alpha)  # sensor to the centre [m]
    centres = np.column_stack([rho * np.cos(psi), rho * np.sin(psi)])

    # every (origin, beam) pair under a baseline, plus one beam beyond its end (ragged, flat)
    span = np.minimum(np.floor(2.0 * alpha / inc).astype(np.int64) + 2, beams - o)
    total = int(span.sum())
    first = np.cumsum(span) - span
    j = np.repeat(np.arange(s_count), span)
    i = np.repeat(o, span) + (np.arange(total) - np.repeat(first, span))
    delta = a_all[i] - psi[j]
    cos_d = np.cos(delta)
    along = np.clip(rho[j] * np.tan(delta), -1.5 * w, 1.5 * w)  # crossing on the baseline [m]
    with np.errstate(divide="ignore"):
        dist = np.clip(r_all[i] - rho[j] / cos_d, -half_d, half_d)
    dist[~ok[i]] = half_d  # no reflection along the beam: nothing within the depth
    k = np.floor((along + 0.5 * w) * (n / w)).astype(np.int64)
    k[np.abs(along - 0.5 * w) < 1e-9] = n - 1  # the baseline's end belongs to the last one
    inside = (k >= 0) & (k < n)

    feats = np.empty((s_count, 3, n))
    # interpolated distance at every line segment's centre (used where no beam falls)
    span_x = 4.0 * w
    first_d = np.full(s_count, half_d)
    last_d = np.full(s_count, half_d)
    if j.shape[0]:
        starts = np.flatnonzero(np.r_[True, j[1:] != j[:-1]])
        ends = np.r_[starts[1:], j.shape[0]] - 1
        first_d[j[starts]] = dist[starts]
        last_d[j[ends]] = dist[ends]
    offs = span_x * np.arange(s_count)
    xp = np.concatenate([offs - 1.6 * w, j * span_x + along, offs + 1.6 * w])
    fp = np.concatenate([first_d, dist, last_d])
    order = np.argsort(xp, kind="stable")
    centre_x = (np.arange(n) + 0.5) * (w / n) - 0.5 * w
    interp = np.interp((offs[:, None] + centre_x[None, :]).ravel(), xp[order], fp[order])
    feats[:] = interp.reshape(s_count, 1, n)

    key = j[inside] * n + k[inside]
    dv = dist[inside]
    if key.shape[0]:
        at = np.flatnonzero(np.r_[True, key[1:] != key[:-1]])  # keys ascend: j, then k
        cell = key[at]
        cnt = np.diff(np.r_[at, key.shape[0]])
        flat = feats.transpose(1, 0, 2).reshape(3, s_count * n)
        flat[0, cell] = np.add.reduceat(dv, at) / cnt
        flat[1, cell] = np.minimum.reduceat(dv, at)
        flat[2, cell] = np.maximum.reduceat(dv, at)
        feats = flat.reshape(3, s_count, n).transpose(1, 0, 2)
    return feats.reshape(s_count, 3 * n), centres
