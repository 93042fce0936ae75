"""A 2D grid over the map frame and rasterisation of plain geometry onto it.

Cell ``(row, col)`` covers ``x in [ox + col*res, ox + (col+1)*res)`` and
``y in [oy + row*res, oy + (row+1)*res)`` with ``(ox, oy)`` the grid origin [m]:
rows index y, columns index x. Shapes are rasterised conservatively (a cell is marked
when the shape comes within half a cell of its centre), so thin walls leave no gaps.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

Polygon = Sequence[tuple[float, float]]


@dataclass(frozen=True, slots=True)
class GridSpec:
    """Where a grid lies: origin [m] of cell (0, 0)'s corner, cell size [m], (rows, cols)."""

    origin_xy_m: tuple[float, float]
    resolution_m: float
    shape: tuple[int, int]

    def __post_init__(self) -> None:
        if not (self.resolution_m > 0 and math.isfinite(self.resolution_m)):
            raise ValueError(f"resolution_m must be positive, got {self.resolution_m!r}")
        if self.shape[0] < 1 or self.shape[1] < 1:
            raise ValueError(f"grid shape must be at least 1 x 1, got {self.shape}")

    @classmethod
    def covering(
        cls, bounds_m: tuple[float, float, float, float], resolution_m: float = 0.05
    ) -> GridSpec:
        """The grid of whole cells covering ``(x_min, y_min, x_max, y_max)`` [m]."""
        x0, y0, x1, y1 = (float(v) for v in bounds_m)
        if not (x1 > x0 and y1 > y0 and all(map(math.isfinite, (x0, y0, x1, y1)))):
            raise ValueError(f"bounds_m must be finite (x_min, y_min, x_max, y_max): {bounds_m}")
        cols = max(1, math.ceil((x1 - x0) / resolution_m - 1e-9))
        rows = max(1, math.ceil((y1 - y0) / resolution_m - 1e-9))
        return cls((x0, y0), float(resolution_m), (rows, cols))

    @property
    def bounds_m(self) -> tuple[float, float, float, float]:
        (ox, oy), res = self.origin_xy_m, self.resolution_m
        return (ox, oy, ox + self.shape[1] * res, oy + self.shape[0] * res)

    def centres_x_m(self) -> np.ndarray:
        """x of every column's cell centres [m], shape (cols,)."""
        return self.origin_xy_m[0] + (np.arange(self.shape[1]) + 0.5) * self.resolution_m

    def centres_y_m(self) -> np.ndarray:
        """y of every row's cell centres [m], shape (rows,)."""
        return self.origin_xy_m[1] + (np.arange(self.shape[0]) + 0.5) * self.resolution_m

    def to_cell(
        self, x_m: np.ndarray | float, y_m: np.ndarray | float
    ) -> tuple[np.ndarray, np.ndarray]:
        """(row, col) integer indices of the cells holding the points (may be out of bounds)."""
        (ox, oy), res = self.origin_xy_m, self.resolution_m
        col = np.floor((np.asarray(x_m, dtype=np.float64) - ox) / res)
        row = np.floor((np.asarray(y_m, dtype=np.float64) - oy) / res)
        return row.astype(np.int64), col.astype(np.int64)

    def to_world(
        self, row: np.ndarray | int, col: np.ndarray | int
    ) -> tuple[np.ndarray, np.ndarray]:
        """(x, y) [m] of the centres of the given cells."""
        res = self.resolution_m
        x = self.origin_xy_m[0] + (np.asarray(col, dtype=np.float64) + 0.5) * res
        y = self.origin_xy_m[1] + (np.asarray(row, dtype=np.float64) + 0.5) * res
        return x, y

    def contains(self, row: np.ndarray | int, col: np.ndarray | int) -> np.ndarray:
        """Whether the cells lie inside the grid."""
        r, c = np.asarray(row), np.asarray(col)
        return (r >= 0) & (r < self.shape[0]) & (c >= 0) & (c < self.shape[1])

    def window(
        self, xs_m: np.ndarray, ys_m: np.ndarray, margin_m: float
    ) -> tuple[slice, slice] | None:
        """Row and column slices of the cells within ``margin_m`` of the points' bounding box
        (``None`` if that box misses the grid)."""
        r0, c0 = self.to_cell(np.min(xs_m) - margin_m, np.min(ys_m) - margin_m)
        r1, c1 = self.to_cell(np.max(xs_m) + margin_m, np.max(ys_m) + margin_m)
        rows = slice(max(0, int(r0)), min(self.shape[0], int(r1) + 1))
        cols = slice(max(0, int(c0)), min(self.shape[1], int(c1) + 1))
        if rows.start >= rows.stop or cols.start >= cols.stop:
            return None
        return rows, cols


def _window_centres(spec: GridSpec, rows: slice, cols: slice) -> tuple[np.ndarray, np.ndarray]:
    """Cell-centre coordinate grids (X, Y) [m] of a window, each (len(rows), len(cols))."""
    xs = spec.centres_x_m()[cols]
    ys = spec.centres_y_m()[rows]
    return np.meshgrid(xs, ys)


def _segment_distance(
    px: np.ndarray, py: np.ndarray, ax: float, ay: float, bx: float, by: float
) -> np.ndarray:
    """Distance [m] from points to the segment a-b."""
    dx, dy = bx - ax, by - ay
    length2 = dx * dx + dy * dy
    if length2 <= 0.0:
        return np.hypot(px - ax, py - ay)
    t = np.clip(((px - ax) * dx + (py - ay) * dy) / length2, 0.0, 1.0)
    return np.hypot(px - (ax + t * dx), py - (ay + t * dy))


def mark_segments(spec: GridSpec, segments: np.ndarray, out: np.ndarray) -> None:
    """Mark (in place, in the bool array ``out``) the cells within half the thickness plus
    half a cell of each ``[x1, y1, x2, y2, thickness_m]`` row of ``segments``."""
    segs = np.asarray(segments, dtype=np.float64).reshape(-1, 5)
    half_cell = 0.5 * spec.resolution_m
    for x1, y1, x2, y2, thick in segs:
        reach = 0.5 * thick + half_cell
        win = spec.window(np.array([x1, x2]), np.array([y1, y2]), reach)
        if win is None:
            continue
        X, Y = _window_centres(spec, *win)
        out[win] |= _segment_distance(X, Y, x1, y1, x2, y2) <= reach


def polygon_mask(x_m: np.ndarray, y_m: np.ndarray, polygon: Polygon) -> np.ndarray:
    """Even-odd point-in-polygon for arrays of points (same shape as ``x_m``)."""
    inside = np.zeros(np.shape(x_m), dtype=bool)
    pts = list(polygon)
    n = len(pts)
    for i in range(n):
        x1, y1 = pts[i]
        x2, y2 = pts[(i + 1) % n]
        if y1 == y2:
            continue
        crosses = (y1 > y_m) != (y2 > y_m)
        x_cross = x1 + (y_m - y1) * (x2 - x1) / (y2 - y1)
        inside ^= crosses & (x_cross > x_m)
    return inside


def mark_polygon(spec: GridSpec, polygon: Polygon, out: np.ndarray, grow_m: float = 0.0) -> None:
    """Mark (in place) the cells whose centre lies in ``polygon`` or within ``grow_m`` of its
    outline. ``grow_m = resolution / 2`` makes the raster conservative."""
    pts = np.asarray(polygon, dtype=np.float64)
    win = spec.window(pts[:, 0], pts[:, 1], grow_m + spec.resolution_m)
    if win is None:
        return
    X, Y = _window_centres(spec, *win)
    hit = polygon_mask(X, Y, polygon)
    if grow_m > 0.0:
        n = len(pts)
        for i in range(n):
            a, b = pts[i], pts[(i + 1) % n]
            hit |= _segment_distance(X, Y, a[0], a[1], b[0], b[1]) <= grow_m
    out[win] |= hit


def mark_disks(spec: GridSpec, centres_xy_m: np.ndarray, radius_m: float, out: np.ndarray) -> None:
    """Mark (in place) the cells whose centre lies within ``radius_m`` of any centre."""
    for x, y in np.asarray(centres_xy_m, dtype=np.float64).reshape(-1, 2):
        win = spec.window(np.array([x]), np.array([y]), radius_m + spec.resolution_m)
        if win is None:
            continue
        X, Y = _window_centres(spec, *win)
        out[win] |= np.hypot(X - x, Y - y) <= radius_m
