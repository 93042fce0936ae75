"""Vectorised 2D geometry: segments, polygons, circles and ray casting.

Conventions (map frame, metres, radians):

- segments are ``(N, 4)`` float arrays of rows ``[x1, y1, x2, y2]``;
- polygons are ``(K, 2)`` float arrays of vertices (either winding, closed implicitly);
- circles are a centre ``(2,)`` (or centres ``(C, 2)``) plus radius / radii ``(C,)``;
- points are ``(M, 2)`` float arrays.
"""

from __future__ import annotations

import math

import numpy as np

_TWO_PI = 2.0 * math.pi
# Angular slack [rad] added to a segment's visible sector so beams that graze an
# endpoint are still tested exactly (the exact segment-parameter test decides).
_SECTOR_SLACK_RAD = 1e-9


# --------------------------------------------------------------------------- validation


def as_segments(segs: np.ndarray, what: str = "segments") -> np.ndarray:
    """Return ``segs`` as a float64 ``(N, 4)`` array or raise ``ValueError`` naming ``what``."""
    arr = np.asarray(segs, dtype=np.float64)
    if arr.size == 0:
        return np.zeros((0, 4), dtype=np.float64)
    if arr.ndim != 2 or arr.shape[1] != 4:
        raise ValueError(f"{what} must be an (N, 4) array of [x1, y1, x2, y2], got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{what} contain non-finite coordinates")
    return arr


def as_points(points: np.ndarray, what: str = "points") -> np.ndarray:
    """Return ``points`` as a float64 ``(M, 2)`` array; a ``(2,)`` point becomes ``(1, 2)``."""
    arr = np.asarray(points, dtype=np.float64)
    if arr.shape == (2,):
        arr = arr.reshape(1, 2)
    if arr.size == 0:
        return np.zeros((0, 2), dtype=np.float64)
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise ValueError(f"{what} must be an (M, 2) array of [x, y], got {arr.shape}")
    return arr


def as_polygon(poly: np.ndarray, what: str = "polygon") -> np.ndarray:
    """Return ``poly`` as a float64 ``(K, 2)`` array with K >= 3 or raise ``ValueError``."""
    arr = np.asarray(poly, dtype=np.float64)
    if arr.ndim != 2 or arr.shape[1] != 2 or arr.shape[0] < 3:
        raise ValueError(f"{what} must be a (K, 2) array of K >= 3 vertices, got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{what} has non-finite vertices")
    return arr


# --------------------------------------------------------------------------- distances


def polygon_edges(poly: np.ndarray) -> np.ndarray:
    """Edges of a closed polygon ``(K, 2)`` as segments ``(K, 4)``; edge i joins vertex i to i+1."""
    p = as_polygon(poly)
    return np.hstack([p, np.roll(p, -1, axis=0)])


def box_edges(a: tuple[float, float], b: tuple[float, float], thickness_m: float) -> np.ndarray:
    """The 4 edges ``(4, 4)`` of the rectangle a straight piece from ``a`` to ``b`` of this
    thickness covers [m] (none for a piece shorter than 1 nm)."""
    ax, ay = a
    bx, by = b
    length = math.hypot(bx - ax, by - ay)
    if length < 1e-9:
        return np.zeros((0, 4))
    nx, ny = -(by - ay) / length * thickness_m / 2.0, (bx - ax) / length * thickness_m / 2.0
    c = [(ax + nx, ay + ny), (bx + nx, by + ny), (bx - nx, by - ny), (ax - nx, ay - ny)]
    return np.array([[*c[i], *c[(i + 1) % 4]] for i in range(4)], dtype=np.float64)


def closest_points_on_segments(points: np.ndarray, segs: np.ndarray) -> np.ndarray:
    """Closest point on every segment to every point: ``(M, N, 2)`` [m]."""
    p = as_points(points)
    s = as_segments(segs)
    a = s[:, :2]
    ab = s[:, 2:] - a
    len2 = np.einsum("ij,ij->i", ab, ab)
    safe = np.where(len2 > 0.0, len2, 1.0)
    ap = p[:, None, :] - a[None, :, :]
    t = np.clip(np.einsum("mnk,nk->mn", ap, ab) / safe, 0.0, 1.0)
    t = np.where(len2 > 0.0, t, 0.0)
    return a[None, :, :] + t[:, :, None] * ab[None, :, :]


def point_segment_distance(points: np.ndarray, segs: np.ndarray) -> np.ndarray:
    """Euclidean distance from each point ``(M, 2)`` to each segment ``(N, 4)``: ``(M, N)`` [m]."""
    p = as_points(points)
    closest = closest_points_on_segments(p, segs)
    diff = p[:, None, :] - closest
    return np.sqrt(np.einsum("mnk,mnk->mn", diff, diff))


def circle_hits_segments(centre: np.ndarray, radius_m: float, segs: np.ndarray) -> bool:
    """True if any segment comes within ``radius_m`` of ``centre`` (touching counts)."""
    s = as_segments(segs)
    if s.shape[0] == 0:
        return False
    return bool(np.any(point_segment_distance(centre, s)[0] <= radius_m))


def point_in_polygon(points: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Even-odd inside test of each point against one polygon: ``(M,)`` bool.

    Points exactly on an edge may fall either way.
    """
    p = as_points(points)
    v = as_polygon(poly)
    x1, y1 = v[:, 0], v[:, 1]
    x2, y2 = np.roll(x1, -1), np.roll(y1, -1)
    px, py = p[:, 0:1], p[:, 1:2]
    straddles = (y1 > py) != (y2 > py)  # (M, K)
    dy = y2 - y1
    safe_dy = np.where(dy != 0.0, dy, 1.0)
    x_cross = x1 + (py - y1) * (x2 - x1) / safe_dy
    crossings = np.count_nonzero(straddles & (px < x_cross), axis=1)
    return (crossings % 2) == 1


def signed_distance_to_polygon(points: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Distance from each point to the polygon boundary, negative inside: ``(M,)`` [m]."""
    p = as_points(points)
    d = point_segment_distance(p, polygon_edges(poly)).min(axis=1)
    return np.where(point_in_polygon(p, poly), -d, d)


def circle_polygon_distance(centre: np.ndarray, radius_m: float, poly: np.ndarray) -> float:
    """Gap between a circle and a filled polygon [m]; negative is the penetration depth."""
    return float(signed_distance_to_polygon(centre, poly)[0] - radius_m)


# --------------------------------------------------------------------------- ray casting


def _sector_pairs(
    angles_rad: np.ndarray, lo_rad: np.ndarray, hi_rad: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """All (shape, beam) index pairs whose beam angle lies in the shape's CCW sector.

    ``lo_rad`` is in [0, 2 pi) and ``hi_rad`` in [lo, lo + 2 pi); sectors that pass 2 pi wrap.
    """
    wrapped = np.mod(angles_rad, _TWO_PI)
    order = np.argsort(wrapped, kind="stable")
    sorted_ang = wrapped[order]
    i0 = np.searchsorted(sorted_ang, lo_rad, side="left")
    i1 = np.searchsorted(sorted_ang, np.minimum(hi_rad, _TWO_PI), side="right")
    wraps = hi_rad > _TWO_PI
    j1 = np.searchsorted(sorted_ang, hi_rad[wraps] - _TWO_PI, side="right")
    ids = np.arange(lo_rad.shape[0])
    starts = np.concatenate([i0, np.zeros(j1.shape[0], dtype=i0.dtype)])
    ends = np.concatenate([i1, j1])
    owners = np.concatenate([ids, ids[wraps]])
    counts = np.maximum(ends - starts, 0)
    total = int(counts.sum())
    pair_owner = np.repeat(owners, counts)
    offsets = np.repeat(starts - (np.cumsum(counts) - counts), counts)
    pair_beam = order[np.arange(total) + offsets]
    return pair_owner, pair_beam


def ray_cast_segments(
    origin: np.ndarray, angles_rad: np.ndarray, segs: np.ndarray, max_range_m: float
) -> np.ndarray:
    """Range along each ray to the first segment hit, ``(B,)`` [m]; ``inf`` if none within range.

    Rays start at ``origin`` ``(2,)`` in the directions ``angles_rad`` ``(B,)`` (any order).
    Each segment is intersected only with the beams inside the angular sector it
    subtends from the origin, so the work is proportional to the beam/segment pairs
    that can actually hit rather than ``B x N``. Segments collinear with the origin
    are invisible (zero angular width).
    """
    o = np.asarray(origin, dtype=np.float64).reshape(2)
    ang = np.asarray(angles_rad, dtype=np.float64).reshape(-1)
    s = as_segments(segs)
    n_beams = ang.shape[0]
    out = np.full(n_beams, np.inf)
    if n_beams == 0 or s.shape[0] == 0 or not max_range_m > 0.0:
        return out

    p1 = s[:, :2] - o
    p2 = s[:, 2:] - o
    e = p2 - p1
    cross12 = p1[:, 0] * p2[:, 1] - p1[:, 1] * p2[:, 0]
    # Drop segments collinear with the origin and those wholly beyond max range.
    keep = cross12 != 0.0
    len2 = np.einsum("ij,ij->i", e, e)
    t_near = np.clip(-np.einsum("ij,ij->i", p1, e) / np.where(len2 > 0, len2, 1.0), 0.0, 1.0)
    near = p1 + t_near[:, None] * e
    keep &= np.einsum("ij,ij->i", near, near) <= max_range_m * max_range_m
    if not np.any(keep):
        return out
    p1, p2, e, cross12 = p1[keep], p2[keep], e[keep], cross12[keep]

    # Angular sector [lo, lo + span] (CCW) that each segment covers, span in (0, pi).
    phi1 = np.arctan2(p1[:, 1], p1[:, 0])
    phi2 = np.arctan2(p2[:, 1], p2[:, 0])
    ccw = cross12 > 0.0
    lo = np.where(ccw, phi1, phi2)
    span = np.mod(np.where(ccw, phi2 - phi1, phi1 - phi2), _TWO_PI)
    lo = np.mod(lo - _SECTOR_SLACK_RAD, _TWO_PI)
    hi = lo + span + 2.0 * _SECTOR_SLACK_RAD

    pair_seg, pair_beam = _sector_pairs(ang, lo, hi)
    if pair_seg.shape[0] == 0:
        return out

    cos_b = np.cos(ang)
    sin_b = np.sin(ang)
    dx = cos_b[pair_beam]
    dy = sin_b[pair_beam]
    ex = e[pair_seg, 0]
    ey = e[pair_seg, 1]
    wx = p1[pair_seg, 0]
    wy = p1[pair_seg, 1]
    denom = dx * ey - dy * ex
    with np.errstate(divide="ignore", invalid="ignore"):
        u = (wx * ey - wy * ex) / denom  # range along the beam
        t = (wx * dy - wy * dx) / denom  # parameter along the segment
    hit = (u >= 0.0) & (u <= max_range_m) & (t >= 0.0) & (t <= 1.0)
    np.minimum.at(out, pair_beam[hit], u[hit])
    return out


def ray_cast_circles(
    origin: np.ndarray,
    angles_rad: np.ndarray,
    centres: np.ndarray,
    radii_m: np.ndarray,
    max_range_m: float = math.inf,
) -> np.ndarray:
    """Range along each ray to the first circle hit, ``(B,)`` [m]; ``inf`` if none.

    A ray whose origin lies inside a circle reports range 0 (the sensor is occluded).
    """
    o = np.asarray(origin, dtype=np.float64).reshape(2)
    ang = np.asarray(angles_rad, dtype=np.float64).reshape(-1)
    c = as_points(centres, "circle centres")
    r = np.asarray(radii_m, dtype=np.float64).reshape(-1)
    if r.shape[0] != c.shape[0]:
        raise ValueError(f"got {c.shape[0]} circle centres but {r.shape[0]} radii")
    out = np.full(ang.shape[0], np.inf)
    if ang.shape[0] == 0 or c.shape[0] == 0:
        return out
    if np.any(r <= 0.0):
        raise ValueError("circle radii must be positive")
    f = c - o  # (C, 2)
    dist2 = np.einsum("ij,ij->i", f, f)
    if np.any(dist2 < r * r):
        # Origin inside a circle: every beam is occluded at range 0.
        out[:] = 0.0
        return out
    dist = np.sqrt(dist2)
    keep = dist - r <= max_range_m
    if not np.any(keep):
        return out
    f, r, dist, dist2 = f[keep], r[keep], dist[keep], dist2[keep]
    half_width = np.arcsin(np.minimum(r / dist, 1.0)) + _SECTOR_SLACK_RAD
    lo = np.mod(np.arctan2(f[:, 1], f[:, 0]) - half_width, _TWO_PI)
    pair_c, pair_beam = _sector_pairs(ang, lo, lo + 2.0 * half_width)
    if pair_c.shape[0] == 0:
        return out
    along = np.cos(ang)[pair_beam] * f[pair_c, 0] + np.sin(ang)[pair_beam] * f[pair_c, 1]
    half_chord2 = (r * r)[pair_c] - (dist2[pair_c] - along * along)
    hit = half_chord2 >= 0.0
    entry = along[hit] - np.sqrt(half_chord2[hit])
    in_range = entry <= max_range_m
    np.minimum.at(out, pair_beam[hit][in_range], entry[in_range])
    return out
